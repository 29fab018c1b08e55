#include "reachability/joint_bmc.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace ccert::reachability {
namespace {

using constraints::Truth;

// A control strictly inside [L, U] by a relative hair, so that interval replay can confirm it.
double Inside(double u, const AdmissibleInterval& ai) {
  const double eta = 1e-12 * std::max({1.0, std::fabs(ai.lower), std::fabs(ai.upper)});
  if (ai.upper - ai.lower <= 2.0 * eta) return 0.5 * (ai.lower + ai.upper);
  return std::clamp(u, ai.lower + eta, ai.upper - eta);
}

// The controls the interval replay (ReplayWitness) accepts at the interval state `is`: the
// bounds of every row that may be active, as outward-rounded enclosures, i.e. [max of the
// lower bounds' upper ends, min of the upper bounds' lower ends]; lower > upper when the
// enclosures overlap (or a row with a zero coefficient may fail).
AdmissibleInterval CertifiedInterval(const std::vector<JointRowValue<Interval>>& rows) {
  AdmissibleInterval c;
  c.lower = -std::numeric_limits<double>::infinity();
  c.upper = std::numeric_limits<double>::infinity();
  for (const JointRowValue<Interval>& v : rows) {
    if (v.active == Truth::kFalse) continue;
    if (v.a.lower() > 0.0) {
      c.upper = std::min(c.upper, (v.b / v.a).lower());
    } else if (v.a.upper() < 0.0) {
      c.lower = std::max(c.lower, (v.b / v.a).upper());
    } else if (!(v.a.lower() == 0.0 && v.a.upper() == 0.0 && v.b.lower() >= 0.0)) {
      c.lower = std::numeric_limits<double>::infinity();  // no control is certain
    }
  }
  return c;
}

// The report's sentence on how a witness was confirmed whose controls were placed `scale`
// hairs inside the rows' enclosures (Confirmable), or, for `scale` 0, a hair inside [L, U].
std::string ConfirmationText(double scale) {
  char margin[32];
  std::snprintf(margin, sizeof margin, "%.0e", std::max(scale, 1.0) * 1e-12);
  const std::string where = scale > 0.0 ? " relative inside the rows' outward-rounded enclosures"
                                        : " relative inside the admissible interval [L, U]";
  return "replayed in outward-rounded interval arithmetic: every control (placed " +
         std::string(margin) + where +
         ") satisfies every row's enclosure at every step, and the final admissible set is "
         "empty for certain";
}

// `u` (a control in the point interval) moved inside the certified interval by `scale`
// relative hairs (1e-12 relative each), so that the replay's rounded row check passes; the
// point interval's Inside when the certified one is too narrow for that (the replay then
// decides).
double Confirmable(double u, const AdmissibleInterval& point, const AdmissibleInterval& certified,
                   double scale) {
  const double eta =
      scale * 1e-12 * std::max({1.0, std::fabs(point.lower), std::fabs(point.upper)});
  const double lo = std::max(point.lower, certified.lower) + eta;
  const double hi = std::min(point.upper, certified.upper) - eta;
  if (!(lo <= hi)) return Inside(u, point);
  return std::clamp(u, lo, hi);
}

struct Strategy {
  enum Kind { kUpper, kLower, kBangBang, kRandom } kind = kUpper;
  int a = 0, m = 0;
  bool mirror = false;
  std::uint64_t seed = 0;
  std::string Name() const {
    switch (kind) {
      case kUpper:
        return "always the upper bound";
      case kLower:
        return "always the lower bound";
      case kBangBang:
        return std::string(mirror ? "lower" : "upper") + " bound, then " + std::to_string(m) +
               " steps at the " + (mirror ? "upper" : "lower") + " bound from step " +
               std::to_string(a) + ", then back";
      case kRandom:
        return "random admissible controls (seed " + std::to_string(seed) + ")";
    }
    return "?";
  }
};

}  // namespace

bool ReplayWitness(const constraints::ConstraintSet& set, const JointSystem& system,
                   JointWitness* w) {
  w->confirmed = false;
  if (w->states.empty()) return false;
  JointRowEvaluator<double> rows(set, system);
  JointRowEvaluator<Interval> irows(set, system);
  const JointState s0 = w->states[0];
  w->states.assign(1, s0);
  w->intervals.clear();
  JointState s = s0;
  std::array<Interval, kNumStateDims> is{Interval(s0[0]), Interval(s0[1]), Interval(s0[2])};
  bool ok = true;
  for (double u : w->controls) {
    const AdmissibleInterval ai = PointAdmissibleInterval(system, rows.Evaluate(s));
    w->intervals.push_back(ai);
    if (ai.empty() || u < ai.lower || u > ai.upper) ok = false;
    for (const JointRowValue<Interval>& v : irows.Evaluate(is)) {
      if (v.active == Truth::kFalse) continue;
      if (!((v.a * Interval(u) - v.b).upper() <= 0.0)) ok = false;
    }
    s = Step(s, u, system.dt);
    is = Step(is, Interval(u), system.dt);
    w->states.push_back(s);
  }
  const AdmissibleInterval last = PointAdmissibleInterval(system, rows.Evaluate(s));
  w->intervals.push_back(last);
  if (!last.empty()) ok = false;
  w->lower_row = last.lower_row;
  w->upper_row = last.upper_row;
  w->crossing = last.lower - last.upper;
  // Certain emptiness at the final state (interval arithmetic).
  bool empty = false;
  std::vector<Interval> lowers, uppers;
  for (const JointRowValue<Interval>& v : irows.Evaluate(is)) {
    if (v.active != Truth::kTrue) continue;
    if (v.a.lower() == 0.0 && v.a.upper() == 0.0) {
      if (v.b.upper() < 0.0) empty = true;
      continue;
    }
    if (v.a.lower() > 0.0) uppers.push_back(v.b / v.a);
    if (v.a.upper() < 0.0) lowers.push_back(v.b / v.a);
  }
  for (const Interval& l : lowers)
    for (const Interval& h : uppers)
      if (l.lower() > h.upper()) empty = true;
  w->confirmed = ok && empty;
  return w->confirmed;
}

bool WitnessFromControlFractions(const constraints::ConstraintSet& set, const JointSystem& system,
                                 const JointState& start, const std::vector<double>& thetas,
                                 const std::string& strategy, JointWitness* out) {
  JointWitness w;
  w.strategy = strategy;
  w.states = {start};
  JointRowEvaluator<double> rows(set, system);
  JointRowEvaluator<Interval> irows(set, system);
  JointState s = start;
  std::array<Interval, kNumStateDims> is{Interval(s[0]), Interval(s[1]), Interval(s[2])};
  for (double theta : thetas) {
    const AdmissibleInterval ai = PointAdmissibleInterval(system, rows.Evaluate(s));
    if (ai.empty()) break;  // the path ends early: the replay says it is not a witness
    const double u =
        Confirmable(ai.lower + theta * ai.width(), ai, CertifiedInterval(irows.Evaluate(is)), 1);
    w.controls.push_back(u);
    s = Step(s, u, system.dt);
    is = Step(is, Interval(u), system.dt);
  }
  // A path that meets an empty set before its last fraction is a (shorter) witness too.
  const bool confirmed = ReplayWitness(set, system, &w);
  if (confirmed) ComputeBestEffort(set, system, &w);
  if (confirmed) w.confirmation = ConfirmationText(1);
  *out = std::move(w);
  return confirmed;
}

int BrakingStepCap(const JointSystem& system, double qd) {
  // Twice the steps to stop from the fastest speed that matters (|q̇| at σ_N or q̇_M) at the
  // weakest acceleration limit, plus a slack; without a finite acceleration limit, the slack.
  auto magnitude = [](double x) { return std::isfinite(x) ? std::fabs(x) : 0.0; };
  const double speed =
      std::max({std::fabs(qd), magnitude(system.limit_upper[1]), magnitude(system.limit_lower[1])});
  const double decel = std::min(std::fabs(system.limit_lower[2]), std::fabs(system.limit_upper[2]));
  double steps = kBrakingSlackSteps;
  if (std::isfinite(decel) && decel > 0.0 && system.dt > 0.0)
    steps += 2.0 * std::ceil(speed / (decel * system.dt));
  if (!std::isfinite(steps) || steps > kMaxBrakingSteps) return kMaxBrakingSteps;
  return static_cast<int>(steps);
}

int WitnessDepth(const JointSystem& system) {
  auto magnitude = [](double lo, double hi) { return std::min(std::fabs(lo), std::fabs(hi)); };
  const double range = system.limit_upper[0] - system.limit_lower[0];
  const double speed = magnitude(system.limit_lower[1], system.limit_upper[1]);
  const double decel = magnitude(system.limit_lower[2], system.limit_upper[2]);
  const auto usable = [](double x) { return std::isfinite(x) && x > 0.0; };
  double steps = 0.0;
  if (system.dt > 0.0 && usable(range)) {
    if (usable(speed))
      steps += range / (speed * system.dt);
    else if (usable(decel))
      steps += 2.0 * std::sqrt(range / decel) / system.dt;  // half the range up, half down
  }
  if (system.dt > 0.0 && usable(speed) && usable(decel)) steps += speed / (decel * system.dt);
  const double depth = 2.0 * std::ceil(steps) + kBrakingSlackSteps;
  if (!std::isfinite(depth) || depth > kMaxBrakingSteps) return kMaxBrakingSteps;
  return std::max(kMinWitnessDepth, static_cast<int>(depth));
}

void ComputeBestEffort(const constraints::ConstraintSet& set, const JointSystem& system,
                       JointWitness* w) {
  w->overshoot = 0.0;
  w->best_effort_steps = 0;
  w->overshoot_note.clear();
  if (w->states.empty()) return;
  std::vector<bool> physical;
  for (int r : system.rows) physical.push_back((RowReadDims(set, r) & 1) == 0);
  JointRowEvaluator<double> rows(set, system);
  JointState s = w->states.back();
  w->best_effort_final = s;
  const double q_lo = system.limit_lower[0], q_hi = system.limit_upper[0];
  auto violation = [&](double q) {
    double v = 0.0;
    if (std::isfinite(q_hi)) v = std::max(v, q - q_hi);
    if (std::isfinite(q_lo)) v = std::max(v, q_lo - q);
    return v;
  };
  const bool at_rest = s[1] == 0.0;
  const int cap = BrakingStepCap(system, s[1]);
  double worst = violation(s[0]);
  int steps = 0;
  bool stopped = false;
  for (; steps < cap; ++steps) {
    const auto& values = rows.Evaluate(s);
    double lo = -AdmissibleInterval::kInf, hi = AdmissibleInterval::kInf;
    for (size_t k = 0; k < values.size(); ++k) {
      if (!physical[k] || values[k].active == Truth::kFalse || values[k].a == 0.0) continue;
      const double bound = values[k].b / values[k].a;
      if (values[k].a > 0.0) hi = std::min(hi, bound);
      if (values[k].a < 0.0) lo = std::max(lo, bound);
    }
    if (lo > hi) {
      // The rows that do not read q admit no control: there is no braking to follow.
      w->overshoot_note =
          steps == 0 ? "the velocity, acceleration and jerk rows admit no control at the final "
                       "state: there is no braking to measure an overshoot by"
                     : "braking reached a state where the velocity, acceleration and jerk rows "
                       "admit no control after " +
                           std::to_string(steps) + " steps";
      stopped = steps == 0;
      break;
    }
    double u = std::clamp(0.0, lo, hi);
    if (!std::isfinite(u)) u = 0.0;
    if (u == 0.0 && s[1] == 0.0) {
      stopped = true;
      break;
    }
    s = Step(s, u, system.dt);
    worst = std::max(worst, violation(s[0]));
    if (u == 0.0) {
      ++steps;
      stopped = true;
      break;
    }
  }
  if (!stopped && w->overshoot_note.empty())
    w->overshoot_note = "braking did not stop within " + std::to_string(cap) +
                        " steps (twice the time to stop from full speed at the acceleration "
                        "limit, plus " +
                        std::to_string(kBrakingSlackSteps) + "): the overshoot is a lower bound";
  if (at_rest && steps == 0 && w->overshoot_note.empty())
    w->overshoot_note = "the joint is at rest at the final state: no braking, no overshoot";
  w->overshoot = worst;
  w->best_effort_steps = steps;
  w->best_effort_final = s;
}

namespace {

// Initial points: the centre of the initial box, and every corner over the tracked dimensions
// it does not fix (when at most three).
std::vector<JointState> StartPoints(const JointSystem& system, const JointInitialBox& initial) {
  std::vector<JointState> starts;
  std::vector<int> dims;
  for (int d = 0; d < kNumStateDims; ++d)
    if (system.tracked[static_cast<size_t>(d)] && !initial.box[static_cast<size_t>(d)].IsPoint())
      dims.push_back(d);
  JointState centre;
  for (int d = 0; d < kNumStateDims; ++d)
    centre[static_cast<size_t>(d)] = initial.box[static_cast<size_t>(d)].mid();
  starts.push_back(centre);
  for (int mask = 0; mask < (1 << dims.size()) && dims.size() <= 3; ++mask) {
    JointState c = centre;
    for (size_t i = 0; i < dims.size(); ++i) {
      const Interval& x = initial.box[static_cast<size_t>(dims[i])];
      c[static_cast<size_t>(dims[i])] = (mask >> i) & 1 ? x.upper() : x.lower();
    }
    starts.push_back(c);
  }
  return starts;
}

// The simulated control strategies from each start, keeping the confirmed witness with the
// largest overshoot (then the shortest).
class WitnessSearch {
 public:
  WitnessSearch(const constraints::ConstraintSet& set, const JointSystem& system,
                const BmcOptions& options, BmcResult* result)
      : set_(set),
        system_(system),
        options_(options),
        result_(result),
        rows_(set, system),
        irows_(set, system),
        rng_(options.seed) {}

  // The extremal runs from s0, each with its bang-bang variations, then the random runs.
  void SearchFrom(const JointState& s0) {
    for (Strategy::Kind kind : {Strategy::kUpper, Strategy::kLower}) {
      if (std::chrono::steady_clock::now() > options_.deadline) return;
      Strategy st;
      st.kind = kind;
      const int n = Try(s0, st);
      BangBangAround(s0, kind, n >= 0 ? n : std::min(options_.max_depth, 2000));
    }
    for (int r = 0; r < options_.random_runs; ++r) {
      if (std::chrono::steady_clock::now() > options_.deadline) break;
      Strategy st;
      st.kind = Strategy::kRandom;
      st.seed = rng_();
      Try(s0, st);
    }
  }

 private:
  // Bang-bang variations around an extremal run of `length` steps (phase adjustments of the
  // approach).
  void BangBangAround(const JointState& s0, Strategy::Kind kind, int length) {
    for (int part = 0; part < 8; ++part) {
      for (int m = 1; m <= 40; ++m) {
        if (std::chrono::steady_clock::now() > options_.deadline) break;
        Strategy bb;
        bb.kind = Strategy::kBangBang;
        bb.mirror = kind == Strategy::kLower;
        bb.a = length * part / 8;
        bb.m = m;
        Try(s0, bb);
      }
    }
  }

  // Runs one strategy and considers its path when it meets an empty set; returns its
  // number of steps, or −1. A path that meets an empty set is run first with controls a hair inside
  // [L, U] (no interval arithmetic: most paths meet none); one the replay rejects (its controls too
  // close to a bound whose enclosure is wide) is run again with controls inside the certified
  // bounds, further inside each time, before it is dropped.
  int Try(const JointState& s0, const Strategy& st) {
    const bool extremal = st.kind == Strategy::kUpper || st.kind == Strategy::kLower;
    if (!extremal && result_->total_steps >= options_.max_total_steps) {
      result_->variations_cut = true;
      return -1;
    }
    ++result_->runs;
    const int n = Run(s0, st, 0.0);
    if (n < 0 || Consider(s0, st, 0.0)) return n;
    for (const double scale : {1.0, 1e3, 1e6}) {
      if (Run(s0, st, scale) >= 0 && Consider(s0, st, scale)) break;
    }
    return n;
  }

  // Runs one strategy into controls_; returns the number of steps to an empty set, or -1.
  // `scale`: how far inside the certified bounds the controls go (Confirmable); 0: inside
  // [L, U] by a hair only (Inside), without interval arithmetic.
  int Run(const JointState& s0, const Strategy& st, double scale) {
    controls_.clear();
    JointState s = s0;
    std::array<Interval, kNumStateDims> is{Interval(s0[0]), Interval(s0[1]), Interval(s0[2])};
    std::mt19937_64 local(st.seed);
    int still = 0;
    for (int k = 0; k <= options_.max_depth; ++k) {
      // A run is up to max_depth steps (tens of thousands at small δt): check the deadline.
      if ((k & 1023) == 1023 && std::chrono::steady_clock::now() > options_.deadline) return -1;
      const AdmissibleInterval ai = PointAdmissibleInterval(system_, rows_.Evaluate(s));
      if (ai.empty()) return k;
      if (k == options_.max_depth) break;
      double u = Control(st, k, ai, &local);
      if (!std::isfinite(u)) return -1;
      if (scale > 0.0) {
        u = Confirmable(u, ai, CertifiedInterval(irows_.Evaluate(is)), scale);
        is = Step(is, Interval(u), system_.dt);
      } else {
        u = Inside(u, ai);
      }
      controls_.push_back(u);
      ++result_->total_steps;
      const JointState next = Step(s, u, system_.dt);
      still = (next == s) ? still + 1 : 0;
      if (still >= 3) return -1;  // stationary: nothing more happens on this path
      s = next;
    }
    return -1;
  }

  // The control of strategy `st` at step k in [L, U] (before Inside).
  double Control(const Strategy& st, int k, const AdmissibleInterval& ai, std::mt19937_64* local) {
    switch (st.kind) {
      case Strategy::kUpper:
        return ai.upper;
      case Strategy::kLower:
        return ai.lower;
      case Strategy::kBangBang: {
        const bool at_upper = (k >= st.a && k < st.a + st.m) ? st.mirror : !st.mirror;
        return at_upper ? ai.upper : ai.lower;
      }
      case Strategy::kRandom: {
        const double r = uniform_(*local);
        return r < 0.35 ? ai.lower : r < 0.7 ? ai.upper : ai.lower + uniform_(*local) * ai.width();
      }
    }
    return 0.0;
  }

  // True when the path replays as a witness.
  bool Consider(const JointState& s0, const Strategy& st, double scale) {
    JointWitness w;
    w.states = {s0};
    w.controls = controls_;
    w.strategy = st.Name();
    if (!ReplayWitness(set_, system_, &w)) return false;
    w.confirmation = ConfirmationText(scale);
    ComputeBestEffort(set_, system_, &w);
    const bool better = !result_->found || w.overshoot > result_->witness.overshoot ||
                        (w.overshoot == result_->witness.overshoot &&
                         w.controls.size() < result_->witness.controls.size());
    if (better) {
      result_->found = true;
      result_->witness = std::move(w);
    }
    return true;
  }

  const constraints::ConstraintSet& set_;
  const JointSystem& system_;
  const BmcOptions& options_;
  BmcResult* result_;
  JointRowEvaluator<double> rows_;
  JointRowEvaluator<Interval> irows_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::vector<double> controls_;
};

}  // namespace

BmcResult SearchJointWitness(const constraints::ConstraintSet& set, const JointSystem& system,
                             const JointInitialBox& initial, const BmcOptions& options) {
  BmcResult result;
  result.max_depth = options.max_depth;
  const std::vector<JointState> starts = StartPoints(system, initial);
  WitnessSearch search(set, system, options, &result);
  for (const JointState& s0 : starts) {
    if (std::chrono::steady_clock::now() > options.deadline) break;
    search.SearchFrom(s0);
  }
  result.description =
      std::to_string(result.runs) +
      " control sequences (extremal, bang-bang with two switches, seeded "
      "random) of up to " +
      std::to_string(options.max_depth) + " steps from " + std::to_string(starts.size()) +
      " initial points" +
      (result.variations_cut ? " (the variations stopped after " +
                                   std::to_string(options.max_total_steps) + " steps in all)"
                             : "");
  return result;
}

}  // namespace ccert::reachability
