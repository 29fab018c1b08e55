#include "reachability/coupled_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "reachability/coupled_optimise.h"

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kUBox = 1e6;  // |u_j| bound of the LP [rad/s]; see CoupledLpBounds
// Landing factors of the approach runs: aim at d ≈ factor · δt · (approach speed − what one
// step of deceleration absorbs), inside the region where the obstacle row and the joints'
// acceleration rows cannot both hold (d < δt · (approach − absorbable)).
constexpr double kLandings[] = {0.5, 0.25, 0.8};
// A run that makes no progress for this many steps (joints stopped at their limits) ends.
constexpr int kStallSteps = 50;

double RowSlack(double b) { return kWitnessRowMargin * (1.0 + std::abs(b)); }

const constraints::JointParameters& Limits(const constraints::RobotEvaluator& e, size_t j) {
  return e.loaded().schema.joint_limits[j];
}

// The most J·u can drop in one step within the acceleration limits [m/s].
double Absorbable(const constraints::RobotEvaluator& e, std::span<const double> jab, double dt) {
  double sum = 0.0;
  for (size_t j = 0; j < jab.size(); ++j) {
    const constraints::JointParameters& lim = Limits(e, j);
    const double decel = jab[j] > 0.0 ? -lim.qdd_min : lim.qdd_max;
    sum += std::abs(jab[j]) * decel * dt;
  }
  return sum;
}

ApproachSample SampleOf(const constraints::RobotEvaluator& e, int pair,
                        const constraints::RobotState& s, double margin) {
  const double dt = e.loaded().schema.dt;
  ApproachSample out;
  out.distance = e.distance(pair);
  const std::span<const double> jab = e.jab(pair);
  for (size_t j = 0; j < jab.size(); ++j) out.approach_speed += jab[j] * s.qd[j];
  out.absorbable = Absorbable(e, jab, dt);
  out.allowed_speed = kInf;
  const auto& infos = e.loaded().constraints.rows();
  const auto& rows = e.rows();
  for (size_t r = 0; r < infos.size(); ++r) {
    if (infos[r].pair != pair || (infos[r].builtin != "F_O" && infos[r].builtin != "F_C")) continue;
    if (rows.active[r] == constraints::Truth::kFalse) continue;
    out.allowed_speed = std::min(out.allowed_speed, rows.b[r]);
  }
  out.margin = margin;
  return out;
}

// True when every active row holds at u with the witness margin.
bool HoldsWithMargin(const constraints::ControlRows<double>& rows, std::span<const double> u) {
  const size_t n = static_cast<size_t>(rows.num_joints);
  for (int r = 0; r < rows.num_rows(); ++r) {
    if (rows.active[static_cast<size_t>(r)] == constraints::Truth::kFalse) continue;
    const double b = rows.b[static_cast<size_t>(r)];
    if (b == kInf) continue;
    const double* a = rows.a.data() + static_cast<size_t>(r) * n;
    double s = 0.0;
    for (size_t j = 0; j < n; ++j) s += a[j] * u[j];
    if (!(s <= b - RowSlack(b))) return false;
  }
  return true;
}

int StepsFromProblem(const constraints::EStateSchema& schema) {
  double steps = 1.0;
  for (const constraints::JointParameters& lim : schema.joint_limits) {
    const double range = lim.q_max - lim.q_min;
    const double speed = std::min(lim.qd_max, -lim.qd_min);
    const double decel = std::min(lim.qdd_max, -lim.qdd_min);
    double s = 0.0;
    if (std::isfinite(range) && std::isfinite(speed) && speed > 0.0)
      s += range / (speed * schema.dt);
    if (std::isfinite(speed) && std::isfinite(decel) && decel > 0.0)
      s += speed / (decel * schema.dt);
    steps = std::max(steps, s);
  }
  return static_cast<int>(std::min(2.0 * steps + 10.0, 1e6));
}

// The control of one approach step: from the Chebyshev centre c toward the extreme u* of the
// joints' intervals in the direction of J·u, as far as every row (with the witness margin)
// and the landing row J·u ≤ (d − d_goal)/δt allow. Nullopt when c itself is not inside
// every row by the margin (the set is too thin to step robustly).
std::optional<std::vector<double>> ApproachControl(const constraints::RobotEvaluator& e, int pair,
                                                   double landing, const FastLpResult& fast,
                                                   const ApproachSample& sample) {
  const constraints::ControlRows<double>& rows = e.rows();
  const size_t n = static_cast<size_t>(rows.num_joints);
  std::vector<double> lo, hi;
  constraints::OneJointIntervals(rows, kUBox, &lo, &hi);
  const std::span<const double> jab = e.jab(pair);
  std::vector<double> c(fast.u.begin(), fast.u.begin() + static_cast<long>(n));
  std::vector<double> dir(n);
  for (size_t j = 0; j < n; ++j) {
    const double target = jab[j] > 0.0 ? hi[j] : jab[j] < 0.0 ? lo[j] : c[j];
    dir[j] = target - c[j];
  }
  double t = 1.0;
  auto limit = [&](const double* a, double b) {
    double ac = 0.0, ad = 0.0;
    for (size_t j = 0; j < n; ++j) {
      ac += a[j] * c[j];
      ad += a[j] * dir[j];
    }
    const double room = b - RowSlack(b) - ac;
    if (room < 0.0) return false;
    if (ad > 0.0) t = std::min(t, room / ad);
    return true;
  };
  for (int r = 0; r < rows.num_rows(); ++r) {
    if (rows.active[static_cast<size_t>(r)] == constraints::Truth::kFalse) continue;
    const double b = rows.b[static_cast<size_t>(r)];
    if (b == kInf) continue;
    if (!limit(rows.a.data() + static_cast<size_t>(r) * n, b)) return std::nullopt;
  }
  const double dt = e.loaded().schema.dt;
  const double goal = landing * dt * std::max(sample.approach_speed - sample.absorbable, 0.0);
  limit(jab.data(), (sample.distance - goal) / dt);  // skipped where the centre violates it
  std::vector<double> u(n);
  for (size_t j = 0; j < n; ++j) u[j] = c[j] + std::max(t, 0.0) * dir[j];
  if (!HoldsWithMargin(rows, u)) return std::nullopt;
  return u;
}

// From σ_N, every joint brakes at full rate until it stops: the smallest distance of `pair`.
void BrakeFrom(constraints::RobotEvaluator* e, int pair, CoupledWitness* w) {
  const double dt = e->loaded().schema.dt;
  constraints::RobotState s = w->states.back();
  const size_t n = s.q.size();
  w->braking_min_distance = e->distance(pair);
  std::vector<double> u(n);
  for (int step = 0; step < 1000000; ++step) {
    bool moving = false;
    for (size_t j = 0; j < n; ++j) {
      const constraints::JointParameters& lim = Limits(*e, j);
      u[j] = std::clamp(0.0, s.qd[j] + lim.qdd_min * dt, s.qd[j] + lim.qdd_max * dt);
      moving = moving || s.qd[j] != 0.0;
    }
    if (!moving) break;
    s = constraints::StepRobot(s, u, dt);
    w->braking_steps = step + 1;
    if (!e->Evaluate(s)) break;
    w->braking_min_distance = std::min(w->braking_min_distance, e->distance(pair));
  }
}

struct RunOutcome {
  std::optional<CoupledWitness> witness;
  long states = 0;
  double min_margin = kInf;
};

RunOutcome ApproachRun(constraints::RobotEvaluator* e, const constraints::RobotState& start,
                       int pair, double landing, int max_steps,
                       const CoupledSearchOptions& options) {
  RunOutcome out;
  const constraints::ControlRows<double>& rows = e->rows();
  const int n = e->num_joints();
  const double dt = e->loaded().schema.dt;
  LpWorkspace workspace(n, e->loaded().constraints.num_rows());
  const LpBounds bounds = CoupledLpBounds(n);
  CoupledWitness w;
  w.pair = pair;
  w.states.push_back(start);
  int stalled = 0;
  for (int k = 0; k <= max_steps; ++k) {
    if ((k & 63) == 0 && std::chrono::steady_clock::now() > options.deadline) return out;
    const constraints::RobotState& s = w.states.back();
    if (!e->Evaluate(s) || !constraints::InstantSafe(e->checks())) return out;
    ++out.states;
    const FastLpResult fast = ChebyshevMargin(ViewOf(rows), bounds, &workspace);
    if (fast.status == FastLpStatus::kNumericalTrouble || fast.status == FastLpStatus::kBadInput)
      return out;
    w.samples.push_back(SampleOf(*e, pair, s, fast.margin));
    out.min_margin = std::min(out.min_margin, fast.margin);
    if (fast.empty()) {
      if (!(fast.margin < -kWitnessMinCrossing)) return out;  // rounding-level: no claim
      w.exact = ExactEmptiness(ViewOf(rows), bounds);
      if (!w.exact.empty || w.exact.ConflictUsesBox()) return out;
      w.strategy = "approach " + e->PairLabel(pair) +
                   " at the largest approach speed J_AB·u the rows admit, landing at d ≈ " +
                   std::to_string(landing).substr(0, 4) +
                   " · δt · (approach speed − one step of deceleration)";
      BrakeFrom(e, pair, &w);
      out.witness = std::move(w);
      return out;
    }
    const std::optional<std::vector<double>> u =
        ApproachControl(*e, pair, landing, fast, w.samples.back());
    if (!u || k == max_steps) return out;
    double change = 0.0;
    for (int j = 0; j < n; ++j)
      change =
          std::max(change, std::abs((*u)[static_cast<size_t>(j)] - s.qd[static_cast<size_t>(j)]));
    stalled = (change < 1e-12 && w.samples.back().approach_speed <= 1e-12) ? stalled + 1 : 0;
    if (stalled > kStallSteps) return out;
    w.controls.push_back(*u);
    w.states.push_back(constraints::StepRobot(s, *u, dt));
  }
  return out;
}

constraints::RobotState InitialState(const constraints::Case& c) {
  constraints::RobotState s;
  const auto& in = c.initial;
  const int n = c.schema.num_joints();
  for (int j = 0; j < n; ++j) {
    auto mid = [j](const auto& lo, const auto& hi) {
      const double a = j < lo.size() ? lo[j] : 0.0, b = j < hi.size() ? hi[j] : 0.0;
      return 0.5 * a + 0.5 * b;
    };
    s.q.push_back(mid(in.q_min, in.q_max));
    s.qd.push_back(mid(in.qd_min, in.qd_max));
    s.qdd.push_back(mid(in.qdd_min, in.qdd_max));
  }
  return s;
}

// States of the joint-limit box, collision-free and instant-safe: emptiness candidates.
void Sample(constraints::RobotEvaluator* e, const CoupledSearchOptions& options,
            CoupledSearchResult* out) {
  const int n = e->num_joints();
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LpWorkspace workspace(n, e->loaded().constraints.num_rows());
  const LpBounds bounds = CoupledLpBounds(n);
  out->min_margin_sampled = kInf;
  constraints::RobotState s;
  s.q.resize(static_cast<size_t>(n));
  s.qd.resize(static_cast<size_t>(n));
  s.qdd.resize(static_cast<size_t>(n));
  auto draw = [&](double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return 0.0;
    return lo + (hi - lo) * unit(rng);
  };
  for (int i = 0; i < options.samples; ++i) {
    if ((i & 63) == 0 && std::chrono::steady_clock::now() > options.deadline) {
      out->deadline_hit = true;
      return;
    }
    for (size_t j = 0; j < static_cast<size_t>(n); ++j) {
      const constraints::JointParameters& lim = Limits(*e, j);
      s.q[j] = draw(lim.q_min, lim.q_max);
      s.qd[j] = draw(lim.qd_min, lim.qd_max);
      s.qdd[j] = draw(lim.qdd_min, lim.qdd_max);
    }
    ++out->samples_drawn;
    if (!e->Evaluate(s) || !constraints::InstantSafe(e->checks()) || OutsideJointReach(*e, s))
      continue;
    ++out->samples_kept;
    const FastLpResult fast = ChebyshevMargin(ViewOf(e->rows()), bounds, &workspace);
    if (fast.status == FastLpStatus::kNumericalTrouble || fast.status == FastLpStatus::kBadInput)
      continue;
    out->min_margin_sampled = std::min(out->min_margin_sampled, fast.margin);
    if (fast.empty()) {
      const ExactLpResult exact = ExactEmptiness(ViewOf(e->rows()), bounds);
      if (exact.empty && !exact.ConflictUsesBox() &&
          IsCoupledConflict(e->loaded().constraints, exact.conflicting_rows))
        ++out->candidates;
    }
  }
}

// The pair of the conflict's obstacle row (F_O, F_C or a user row on a pair), or `fallback`.
int ConflictPair(const constraints::RobotEvaluator& e, const CoupledWitness& w, int fallback) {
  const auto& infos = e.loaded().constraints.rows();
  for (const ConflictMember& m : w.exact.conflict)
    if (m.kind == ConflictMember::Kind::kRow && infos[static_cast<size_t>(m.index)].pair >= 0)
      return infos[static_cast<size_t>(m.index)].pair;
  return fallback;
}

// Recomputes the samples and the braking run of `w` for `pair` along the same path.
void AnnotateFor(constraints::RobotEvaluator* e, int pair, CoupledWitness* w) {
  LpWorkspace workspace(e->num_joints(), e->loaded().constraints.num_rows());
  const LpBounds bounds = CoupledLpBounds(e->num_joints());
  w->pair = pair;
  w->samples.clear();
  for (const constraints::RobotState& s : w->states) {
    e->Evaluate(s);
    const FastLpResult fast = ChebyshevMargin(ViewOf(e->rows()), bounds, &workspace);
    w->samples.push_back(SampleOf(*e, pair, s, fast.margin));
  }
  w->braking_steps = 0;
  BrakeFrom(e, pair, w);
}

}  // namespace

LpBounds CoupledLpBounds(int num_joints) {
  LpBounds b;
  b.u_bound.assign(static_cast<size_t>(num_joints), kUBox);
  return b;
}

CoupledSearchResult SearchCoupledWitness(constraints::RobotEvaluator* evaluator,
                                         const CoupledSearchOptions& options) {
  CoupledSearchResult out;
  const constraints::Case& loaded = evaluator->loaded();
  out.max_steps = options.max_steps > 0 ? options.max_steps : StepsFromProblem(loaded.schema);
  out.min_margin_seen = kInf;
  const constraints::RobotState start = InitialState(loaded);
  // Pairs in order of their distance at σ0 (closest first), ties by index.
  std::vector<int> pairs(static_cast<size_t>(evaluator->num_pairs()));
  std::iota(pairs.begin(), pairs.end(), 0);
  if (evaluator->Evaluate(start)) {
    std::vector<double> d0(pairs.size());
    for (int p : pairs) d0[static_cast<size_t>(p)] = evaluator->distance(p);
    std::stable_sort(pairs.begin(), pairs.end(), [&d0](int a, int b) {
      return d0[static_cast<size_t>(a)] < d0[static_cast<size_t>(b)];
    });
  }
  const int total = static_cast<int>(pairs.size() * std::size(kLandings));
  for (double landing : kLandings) {
    for (int pair : pairs) {
      if (std::chrono::steady_clock::now() > options.deadline) {
        out.deadline_hit = true;
        break;
      }
      ++out.runs;
      if (options.progress)
        options.progress("coupled: approach run " + std::to_string(out.runs) + "/" +
                         std::to_string(total) + " toward " + evaluator->PairLabel(pair));
      RunOutcome run = ApproachRun(evaluator, start, pair, landing, out.max_steps, options);
      out.states_visited += run.states;
      out.min_margin_seen = std::min(out.min_margin_seen, run.min_margin);
      if (run.witness && ReplayCoupledWitness(evaluator, *run.witness).empty()) {
        const int conflict_pair = ConflictPair(*evaluator, *run.witness, pair);
        if (conflict_pair != pair) {
          AnnotateFor(evaluator, conflict_pair, &*run.witness);
          run.witness->strategy +=
              "; the conflicting obstacle row is that of " + evaluator->PairLabel(conflict_pair);
        }
        out.found = true;
        out.witness = std::move(*run.witness);
        break;
      }
    }
    if (out.found || out.deadline_hit) break;
  }
  const std::string runs = std::to_string(out.runs) + " approach runs (every pair, landing " +
                           "factors 0.5, 0.25, 0.8) of up to " + std::to_string(out.max_steps) +
                           " steps from the initial state";
  if (out.found) {
    out.description = runs;
    return out;
  }
  if (options.progress) options.progress("coupled: NLopt margin search over the joint-limit box");
  MarginSearchOptions mo;
  mo.seed = options.seed;
  mo.deadline = options.deadline;
  const MarginSearchResult margin = SearchMinimumMargin(evaluator, mo);
  out.optimiser_evaluations = margin.evaluations;
  out.optimiser_min_margin = margin.min_margin;
  if (margin.candidate) {
    out.optimiser_candidate = margin.best;
    out.optimiser_conflict = margin.candidate->conflicting_rows;
  }
  if (options.progress) options.progress("coupled: sampling the joint-limit box");
  Sample(evaluator, options, &out);
  out.description =
      runs + ", an NLopt search of the margin (CRS2 then BOBYQA, " +
      std::to_string(out.optimiser_evaluations) + " evaluations) and " +
      std::to_string(out.samples_kept) +
      " instant-safe states sampled in the joint-limit box within the joints' reach (" +
      std::to_string(out.samples_drawn) + " drawn, seed " + std::to_string(options.seed) + ")";
  return out;
}

std::string ReplayCoupledWitness(constraints::RobotEvaluator* evaluator,
                                 const CoupledWitness& witness) {
  const constraints::Case& loaded = evaluator->loaded();
  const double dt = loaded.schema.dt;
  if (witness.states.size() != witness.controls.size() + 1) return "states and controls differ";
  for (size_t k = 0; k < witness.states.size(); ++k) {
    const constraints::RobotState& s = witness.states[k];
    if (k > 0) {
      const constraints::RobotState expected =
          constraints::StepRobot(witness.states[k - 1], witness.controls[k - 1], dt);
      if (expected.q != s.q || expected.qd != s.qd || expected.qdd != s.qdd)
        return "state " + std::to_string(k) + " does not follow from the previous one";
    }
    if (!evaluator->Evaluate(s))
      return "the rows cannot be evaluated at state " + std::to_string(k);
    if (!constraints::InstantSafe(evaluator->checks()))
      return "state " + std::to_string(k) + " violates an e-state constraint";
    if (k + 1 < witness.states.size()) {
      if (!HoldsWithMargin(evaluator->rows(), witness.controls[k]))
        return "control " + std::to_string(k) + " is not inside every row by the margin";
      continue;
    }
    const LpBounds bounds = CoupledLpBounds(evaluator->num_joints());
    LpWorkspace workspace(evaluator->num_joints(), loaded.constraints.num_rows());
    const FastLpResult fast = ChebyshevMargin(ViewOf(evaluator->rows()), bounds, &workspace);
    if (!(fast.empty() && fast.margin < -kWitnessMinCrossing))
      return "the final admissible set is not empty by more than rounding in double precision";
    const ExactLpResult exact = ExactEmptiness(ViewOf(evaluator->rows()), bounds);
    if (!exact.empty) return "the final admissible set is not empty in exact arithmetic";
    if (exact.ConflictUsesBox()) return "the final conflict needs the LP's bounding box";
  }
  return "";
}

}  // namespace ccert::reachability
