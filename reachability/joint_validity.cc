#include "reachability/joint_validity.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

#include "reachability/interval_jet.h"

namespace ccert::reachability {

namespace {

using constraints::ExecutionModel;
using constraints::Truth;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every violation is computed in mirrored coordinates: for side s (+1 upper, −1 lower) the
// state is s·σ, the control w = s·u and the limit s·limit, so that "worst" is always "largest"
// and every function below is non-decreasing in w (the analysis' key fact: the worst control
// is the admissible interval's end, U for the upper side, L for the lower).

// φ(v, w) = max over τ ∈ [0, 1] of v τ + (w − v) τ² / 2: the position gain of a linear
// velocity ramp from v to w, in units of δt. p'(τ) = v + (w − v) τ is linear, so: v, w ≥ 0:
// p(1) = (v + w)/2; v, w ≤ 0: p(0) = 0; v < 0 < w: max(0, p(1)); v > 0 > w: the interior
// maximum at τ* = v/(v − w), v² / (2 (v − w)). The first three are max(0, (v + w)/2). On a
// box straddling the cases, v² / (2 (v − w)) ≤ v / 2 for v > 0 > w gives the sound
// max(0, (v + w)/2, v/2). Non-decreasing in v and in w.
// Which formula of RampGain serves a box: 0 max(0, (v + w)/2), 1 the interior maximum, 2 the
// straddling bound. A mean-value form must evaluate the box's formula at the centre too.
int RampCase(const Interval& v, const Interval& w) {
  if (w.lower() >= 0.0 || v.upper() <= 0.0) return 0;
  if (v.lower() > 0.0 && w.upper() < 0.0) return 1;
  return 2;
}
template <typename T>
T RampGain(const T& v, const T& w, int ramp_case) {
  using std::fmax;
  const T zero(0.0);
  if (ramp_case < 0)
    ramp_case = RampCase(Interval(v.lower(), v.upper()), Interval(w.lower(), w.upper()));
  if (ramp_case == 0) return fmax(zero, (v + w) * T(0.5));
  if (ramp_case == 1) return v * v / ((v - w) * T(2.0));
  return fmax(zero, fmax((v + w) * T(0.5), v * T(0.5)));
}
double RampGain(double v, double w, int /*ramp_case*/) {
  if (v > 0.0 && w < 0.0) return v * v / (2.0 * (v - w));
  return std::max(0.0, 0.5 * (v + w));
}
// The τ of RampGain's maximum.
double RampArgMax(double v, double w) {
  if (v > 0.0 && w < 0.0) return v / (v - w);
  return 0.5 * (v + w) > 0.0 ? 1.0 : 0.0;
}

template <typename T>
T Max(const T& a, const T& b) {
  using std::fmax;
  return fmax(a, b);
}
double Max(double a, double b) { return std::max(a, b); }

// What an obligation bounds: the violation at the next sample (for the invariant) or the
// largest over the period (for validity).
enum class Horizon { kNextSample, kPeriod };

// The mirrored violation s·(f − limit) for mirrored state m = s·σ, mirrored control w and
// mirrored limit; non-decreasing in w.
// `ramp_case`: RampGain's formula, −1 to choose it from the operands' ranges.
template <typename T>
T Violation(ValidityQuantity quantity, Horizon horizon, ExecutionModel execution,
            const std::array<T, kNumStateDims>& m, const T& w, double limit, double dt,
            int ramp_case = -1) {
  const T lim(limit), h(dt);
  const bool ramp = execution == ExecutionModel::kLinearRamp;
  switch (quantity) {
    case ValidityQuantity::kPosition:
      if (horizon == Horizon::kNextSample) return m[0] + h * (ramp ? (m[1] + w) * T(0.5) : w) - lim;
      // Linear in τ under exact and ZOH: the larger end, q (τ = 0) or q + w δt (τ = 1).
      return m[0] - lim + h * (ramp ? RampGain(m[1], w, ramp_case) : Max(T(0.0), w));
    case ValidityQuantity::kVelocity:
      // Under exact and ZOH q̇ = u for τ > 0; under the ramp between q̇ and u.
      if (horizon == Horizon::kPeriod && ramp) return Max(m[1], w) - lim;
      return w - lim;
    case ValidityQuantity::kAcceleration:
      return (w - m[1]) / h - lim;
    case ValidityQuantity::kJerk:
      return ((w - m[1]) / h - m[2]) / h - lim;
  }
  return T(kInf);
}

// The τ at which Violation's period maximum is reached, at a point.
double WorstTime(ValidityQuantity quantity, ExecutionModel execution,
                 const std::array<double, kNumStateDims>& m, double w) {
  if (quantity == ValidityQuantity::kPosition) {
    if (execution == ExecutionModel::kLinearRamp) return RampArgMax(m[1], w);
    return w > 0.0 ? 1.0 : 0.0;
  }
  if (quantity == ValidityQuantity::kVelocity && execution == ExecutionModel::kLinearRamp)
    return m[1] > w ? 0.0 : 1.0;
  return 1.0;
}

// The state dimensions a violation reads.
int QuantityDims(ValidityQuantity quantity, ExecutionModel execution) {
  const int q = 1 << 0, qd = 1 << 1, qdd = 1 << 2;
  switch (quantity) {
    case ValidityQuantity::kPosition:
      return execution == ExecutionModel::kLinearRamp ? (q | qd) : q;
    case ValidityQuantity::kVelocity:
      return execution == ExecutionModel::kLinearRamp ? qd : 0;
    case ValidityQuantity::kAcceleration:
      return qd;
    case ValidityQuantity::kJerk:
      return qd | qdd;
  }
  return 0;
}

using Box = std::array<Interval, kNumStateDims>;

struct Node {
  Box box;
  double upper = kInf;
  bool operator<(const Node& o) const { return upper < o.upper; }
};

// One obligation: sup of the violation over `domain` (σ in unmirrored coordinates) and the
// admissible controls. Instant-safe points (inside `safe`) give `attained`.
class Obligation {
 public:
  Obligation(const constraints::ConstraintSet& set, const JointSystem& system,
             ValidityQuantity quantity, int side, double limit, Horizon horizon,
             const JointValidityOptions& options, int variable_dims, const Box& domain,
             const Box& safe, double tolerance, double target = -kInf)
      : system_(system),
        quantity_(quantity),
        side_(side),
        limit_(limit),
        horizon_(horizon),
        options_(options),
        domain_(domain),
        safe_(safe),
        tolerance_(tolerance),
        target_(target),
        jets_(set, system),
        intervals_(set, system),
        points_(set, system) {
    for (int d = 0; d < kNumStateDims; ++d)
      if ((variable_dims >> d) & 1) variables_.push_back(d);
  }

  ValidityBound Run() {
    ValidityBound out;
    out.quantity = quantity_;
    out.side = side_;
    out.limit = limit_;
    std::priority_queue<Node> queue;
    Node root{domain_, kInf};
    if (!Bound(&root)) {  // no admissible control anywhere
      out.bound = -kInf;
      return out;
    }
    queue.push(root);
    long boxes = 1, splits = 0;
    double bound = -kInf;
    while (!queue.empty()) {
      const Node top = queue.top();
      if (top.upper <= std::max(best_lower_ + tolerance_, target_)) {
        bound = top.upper;
        break;
      }
      if (top.upper == kInf && !HasUpperRow(top.box)) {  // nothing bounds w: unbounded
        bound = kInf;
        break;
      }
      if (boxes >= options_.max_boxes ||
          (++splits % 64 == 0 && std::chrono::steady_clock::now() > options_.deadline)) {
        bound = top.upper;
        out.complete = false;
        break;
      }
      queue.pop();
      // Look ahead: cut along the dimension whose halves bound best (the dimensions a bound
      // depends on differ by row and by region: the square root of a braking bound at its
      // limit wants q cut, a velocity ramp q̇).
      bool cut = false;
      Node best_halves[2];
      bool best_kept[2] = {false, false};
      double best_worse = kInf, best_sum = kInf, best_relative = 0.0;
      for (int dim : variables_) {
        const Interval& x = top.box[dim];
        const double at = x.mid();
        if (!(at > x.lower() && at < x.upper())) continue;
        Node halves[2] = {top, top};
        halves[0].box[dim] = Interval(x.lower(), at);
        halves[1].box[dim] = Interval(at, x.upper());
        bool kept[2];
        // The score is the sum of the halves' bounds (a pruned half counts as the best value
        // found): the worse half alone misleads where one half keeps a singularity (the
        // square root of a braking bound at its limit improves only as √width) while the other
        // becomes smooth.
        double worse = -kInf, sum = 0.0;
        for (int h = 0; h < 2; ++h) {
          kept[h] = Bound(&halves[h]);
          const double floor = best_lower_ > -kInf ? best_lower_ : 0.0;
          if (kept[h]) worse = std::max(worse, halves[h].upper);
          sum += kept[h] ? std::max(halves[h].upper, floor) : floor;
        }
        boxes += 2;
        const double relative = domain_[dim].width() > 0.0 ? x.width() / domain_[dim].width() : 0.0;
        // The worse half decides when some cut lowers it; when none does by a thousandth of
        // the gap, the sum.
        const double gap = top.upper - (best_lower_ > -kInf ? best_lower_ : 0.0);
        const bool stalled = !(worse < top.upper - 1e-6 * gap);
        const double score = stalled ? kInf : worse;
        // Stalled, a cut that makes one half much better (by a tenth of the gap) beats the
        // relatively wider one.
        const double gain = 2.0 * top.upper - sum > 0.1 * gap ? sum : kInf;
        if (!cut || score < best_worse ||
            (score == best_worse &&
             (gain < best_sum || (gain == best_sum && relative > best_relative)))) {
          cut = true;
          best_worse = score;
          best_sum = gain;
          best_relative = relative;
          for (int h = 0; h < 2; ++h) {
            best_halves[h] = halves[h];
            best_kept[h] = kept[h];
          }
        }
      }
      if (!cut) {  // a point box: its bound is final
        bound = std::max(bound, top.upper);
        continue;
      }
      for (int h = 0; h < 2; ++h)
        if (best_kept[h]) queue.push(best_halves[h]);
    }
    Polish();
    if (queue.empty()) bound = std::max(bound, best_lower_);
    out.bound = std::max(bound, best_lower_);
    out.boxes = boxes;
    out.attained = attained_;
    out.state = attained_state_;
    out.control = attained_control_;
    out.time_fraction = attained_time_;
    out.binding_row = attained_row_;
    return out;
  }

 private:
  // The mirrored jets of a box: variable dims are jet variables, the others constants.
  std::array<IntervalJet, kNumStateDims> Jets(const Box& box) const {
    std::array<IntervalJet, kNumStateDims> s;
    for (int d = 0; d < kNumStateDims; ++d) s[d] = IntervalJet::Constant(box[d]);
    for (size_t k = 0; k < variables_.size(); ++k) {
      const int d = variables_[k];
      s[d] = IntervalJet::Variable(box[d], static_cast<int>(k));
    }
    return s;
  }

  bool HasUpperRow(const Box& box) {
    const auto& rows = intervals_.Evaluate(box);
    for (const auto& r : rows) {
      if (r.active != Truth::kTrue) continue;
      const Interval a = r.a * Interval(static_cast<double>(side_));
      if (a.lower() > 0.0) return true;
    }
    return false;
  }

  // The w bound of a row over the box (jet) and at the centre (interval, or unusable).
  struct RowBound {
    IntervalJet w;
    Interval centre;
    bool centre_ok = false;
  };

  // Sets node->upper to a sound upper bound of the violation over the box; false when the
  // admissible set is empty at every state of the box. Also tries the box's points.
  //
  // For a state σ the worst admissible control is w_hi(σ) = min_i w_i(σ) over the rows
  // bounding w from above (w_i = b_i / a_i), the violation is non-decreasing in w, so
  // v_i(σ) = V(σ, w_i(σ)) bounds it for each such row i. Only states with a non-empty set
  // count: g_ik(σ) = w_k(σ) − w_i(σ) ≤ 0 for every lower row k. Where the worst states lie
  // on that boundary (F_P meets F_A: q̇ = (q_M − q)/δt + |q̈| δt), a box straddling it
  // over-estimates in proportion to its width all along the curve; the Lagrangian bound
  // sup_X (v_i − λ g_ik) ≥ sup_{X, g_ik ≤ 0} v_i for any λ ≥ 0 removes that: with λ chosen to
  // cancel the gradient of v_i along one dimension the first-order term vanishes.
  bool Bound(Node* node) {
    const Box& box = node->box;
    const double s = side_;
    const std::array<IntervalJet, kNumStateDims> sigma = Jets(box);
    const auto& jet_rows = jets_.Evaluate(sigma);
    Box centre = box;
    for (int d : variables_) centre[d] = Interval(box[d].mid());
    const auto& centre_rows = intervals_.Evaluate(centre);
    std::array<IntervalJet, kNumStateDims> m;
    std::array<Interval, kNumStateDims> mc, mi;
    for (int d = 0; d < kNumStateDims; ++d) {
      m[d] = sigma[d] * IntervalJet(s);
      mc[d] = centre[d] * Interval(s);
      mi[d] = box[d] * Interval(s);
    }
    uppers_.clear();
    lowers_.clear();
    double w_hi = kInf, w_lo = -kInf;
    for (size_t k = 0; k < jet_rows.size(); ++k) {
      const auto& r = jet_rows[k];
      if (r.active != Truth::kTrue) continue;
      const IntervalJet a = r.a * IntervalJet(s);
      if (a.lower() == 0.0 && a.upper() == 0.0) {
        if (r.b.upper() < 0.0) return false;  // 0 · u ≤ b < 0 holds for no u
        continue;
      }
      if (!(a.lower() > 0.0) && !(a.upper() < 0.0)) continue;  // sign unknown: left out
      RowBound rb;
      rb.w = r.b / a;
      const auto& rc = centre_rows[k];
      const Interval ac = rc.a * Interval(s);
      rb.centre_ok =
          rc.active == Truth::kTrue && (a.lower() > 0.0 ? ac.lower() > 0.0 : ac.upper() < 0.0);
      if (rb.centre_ok) rb.centre = rc.b / ac;
      if (a.lower() > 0.0) {
        w_hi = std::min(w_hi, rb.w.upper());
        uppers_.push_back(rb);
      } else {
        w_lo = std::max(w_lo, rb.w.lower());
        lowers_.push_back(rb);
      }
    }
    if (w_lo > w_hi) return false;
    double upper = kInf;
    if (w_hi < kInf) {
      // Every admissible w is ≤ w_hi: the natural extension at w_hi combines the rows.
      upper = Violation(quantity_, horizon_, options_.execution, mi, Interval(w_hi), limit_s(),
                        system_.dt)
                  .upper();
    }
    for (const RowBound& ui : uppers_) {
      const int ramp_case = RampCase(m[1].value(), ui.w.value());
      const IntervalJet v = Violation(quantity_, horizon_, options_.execution, m, ui.w, limit_s(),
                                      system_.dt, ramp_case);
      upper = std::min(upper, v.upper());
      if (!ui.centre_ok || !v.smooth()) continue;
      const Interval vc = Violation(quantity_, horizon_, options_.execution, mc, ui.centre,
                                    limit_s(), system_.dt, ramp_case);
      upper = std::min(upper, MeanValue(box, v, vc));
      for (const RowBound& lk : lowers_) {
        if (!lk.centre_ok) continue;
        const IntervalJet g = lk.w - ui.w;
        const Interval gc = lk.centre - ui.centre;
        if (!g.smooth()) continue;
        for (size_t k = 0; k < variables_.size(); ++k) {
          const double gv = v.grad(static_cast<int>(k)).mid(),
                       gg = g.grad(static_cast<int>(k)).mid();
          if (!(gg != 0.0)) continue;
          const double lambda = gv / gg;
          if (!(lambda > 0.0) || !std::isfinite(lambda)) continue;
          const IntervalJet h = v - IntervalJet(lambda) * g;
          const Interval hc = vc - Interval(lambda) * gc;
          upper = std::min(upper, std::min(h.upper(), MeanValue(box, h, hc)));
        }
      }
    }
    node->upper = upper;
    TryPoint(box, /*corner=*/false);
    if (quantity_ == ValidityQuantity::kPosition) TryPoint(box, /*corner=*/true);
    return true;
  }

  double limit_s() const { return side_ * limit_; }

  // f(X) ⊆ f(c) + ∇f(X)·(X − c): its upper end, from the jet over X and the value at c.
  double MeanValue(const Box& box, const IntervalJet& f, const Interval& at_centre) const {
    Interval sum = at_centre;
    for (size_t k = 0; k < variables_.size(); ++k) {
      const int d = variables_[k];
      const Interval r = box[d] - Interval(box[d].mid());
      sum += f.grad(static_cast<int>(k)) * r;
    }
    return sum.upper();
  }

  // The violation at a point with its worst admissible control; −∞ where the set is empty.
  double PointValue(const std::array<double, kNumStateDims>& p, double* u, int* row) {
    const AdmissibleInterval adm = PointAdmissibleInterval(system_, points_.Evaluate(p));
    if (adm.empty()) return -kInf;
    *u = side_ > 0 ? adm.upper : adm.lower;
    *row = side_ > 0 ? adm.upper_row : adm.lower_row;
    if (!std::isfinite(*u) || adm.width() < 2.0 * ConfirmMargin(*u)) return -kInf;
    std::array<double, kNumStateDims> m;
    for (int d = 0; d < kNumStateDims; ++d) m[d] = side_ * p[d];
    return Violation(quantity_, horizon_, options_.execution, m, side_ * *u, limit_s(), system_.dt);
  }

  // Records a point as attained (after Confirm) when it is instant-safe and beats the best.
  void Record(const std::array<double, kNumStateDims>& p, double value, double u, int row) {
    if (value > best_lower_) best_lower_ = value;
    if (!InSafe(p) || !(value > attained_)) return;
    const double confirmed = Confirm(p, u);
    if (!(confirmed > attained_)) return;
    std::array<double, kNumStateDims> m;
    for (int d = 0; d < kNumStateDims; ++d) m[d] = side_ * p[d];
    attained_ = confirmed;
    attained_state_ = p;
    attained_control_ = u;
    attained_time_ =
        horizon_ == Horizon::kPeriod ? WorstTime(quantity_, options_.execution, m, side_ * u) : 1.0;
    attained_row_ = row;
  }

  // The violation at a point of the box (its centre, or for a position the corner nearest the
  // limit): a lower bound of the sup when the point's admissible set is not empty.
  void TryPoint(const Box& box, bool corner) {
    std::array<double, kNumStateDims> p;
    for (int d = 0; d < kNumStateDims; ++d) p[d] = box[d].mid();
    if (corner) p[0] = side_ > 0 ? box[0].upper() : box[0].lower();
    double u = 0.0;
    int row = -1;
    const double v = PointValue(p, &u, &row);
    if (v > -kInf) Record(p, v, u, row);
  }

  // Compass search from the best instant-safe point: the worst states often lie where two rows
  // meet (the admissible set about to close), which box centres approach only slowly. Only
  // improves `attained` (a lower bound); the bound does not depend on it.
  void Polish() {
    if (!(attained_ > -kInf) || !std::isfinite(attained_)) return;
    std::array<double, kNumStateDims> p = attained_state_;
    double u = 0.0;
    int row = -1;
    double best = PointValue(p, &u, &row);
    std::array<double, kNumStateDims> step{};
    for (int d : variables_) step[d] = safe_[d].width() / 16.0;
    for (int round = 0, halvings = 0; round < 400 && halvings < 64; ++round) {
      bool improved = false;
      for (int d : variables_) {
        for (double dir : {+1.0, -1.0}) {
          std::array<double, kNumStateDims> c = p;
          c[d] = std::clamp(p[d] + dir * step[d], safe_[d].lower(), safe_[d].upper());
          double cu = 0.0;
          int crow = -1;
          const double v = PointValue(c, &cu, &crow);
          if (v > best) {
            best = v;
            p = c;
            improved = true;
          }
        }
      }
      if (!improved) {
        for (int d : variables_) step[d] /= 2.0;
        ++halvings;
      }
    }
    const double v = PointValue(p, &u, &row);
    if (v > -kInf) Record(p, v, u, row);
  }

  // How far inside its interval Confirm moves a control: far above the rounding of the rows
  // at a point (a few ulps), far below any violation that matters.
  static double ConfirmMargin(double u) { return 1e-12 * (1.0 + std::fabs(u)); }

  bool InSafe(const std::array<double, kNumStateDims>& p) const {
    for (int d = 0; d < kNumStateDims; ++d)
      if (!safe_[d].Contains(p[d])) return false;
    return true;
  }

  // Re-checks a point in interval arithmetic with the control moved inside its interval by a
  // margin: every row must hold for the moved control; returns the violation's certain lower
  // bound at it (−∞ when a row fails), so that a reported violation is never a rounding
  // artefact.
  double Confirm(const std::array<double, kNumStateDims>& p, double u) {
    const double moved = u - side_ * ConfirmMargin(u);
    Box point;
    for (int d = 0; d < kNumStateDims; ++d) point[d] = Interval(p[d]);
    const auto& rows = intervals_.Evaluate(point);
    for (const auto& r : rows) {
      if (r.active == Truth::kFalse) continue;
      if (r.active == Truth::kUnknown) return -kInf;
      if ((r.a * Interval(moved) - r.b).upper() > 0.0) return -kInf;
    }
    std::array<Interval, kNumStateDims> m;
    for (int d = 0; d < kNumStateDims; ++d) m[d] = Interval(side_ * p[d]);
    return Violation(quantity_, horizon_, options_.execution, m, Interval(side_ * moved), limit_s(),
                     system_.dt)
        .lower();
  }

  int SplitDim(const Box& box) const {
    int best = -1;
    double best_score = 0.0;
    for (int d : variables_) {
      const double root = domain_[d].width();
      if (!(box[d].width() > 0.0) || box[d].mid() == box[d].lower() ||
          box[d].mid() == box[d].upper())
        continue;
      const double score = root > 0.0 ? box[d].width() / root : 0.0;
      if (score > best_score) {
        best_score = score;
        best = d;
      }
    }
    return best;
  }

  const JointSystem& system_;
  ValidityQuantity quantity_;
  int side_;
  double limit_;
  Horizon horizon_;
  const JointValidityOptions& options_;
  Box domain_, safe_;
  double tolerance_;
  double target_;  // enough to stop: every box's bound at most this
  std::vector<int> variables_;
  JointRowEvaluator<IntervalJet> jets_;
  JointRowEvaluator<Interval> intervals_;
  JointRowEvaluator<double> points_;
  std::vector<RowBound> uppers_, lowers_;  // Bound's workspace
  double best_lower_ = -kInf;
  double attained_ = -kInf;
  std::array<double, kNumStateDims> attained_state_{};
  double attained_control_ = 0.0;
  double attained_time_ = 1.0;
  int attained_row_ = -1;
};

int RowDims(const constraints::ConstraintSet& set, const JointSystem& system) {
  int dims = 0;
  for (int r : system.rows) dims |= RowReadDims(set, r);
  return dims;
}

}  // namespace

const char* ValidityQuantityName(ValidityQuantity quantity) {
  switch (quantity) {
    case ValidityQuantity::kPosition:
      return "position";
    case ValidityQuantity::kVelocity:
      return "velocity";
    case ValidityQuantity::kAcceleration:
      return "acceleration";
    case ValidityQuantity::kJerk:
      return "jerk";
  }
  return "?";
}

const char* ValidityUnitKey(ValidityQuantity quantity) {
  switch (quantity) {
    case ValidityQuantity::kPosition:
      return "rad";
    case ValidityQuantity::kVelocity:
      return "rad_per_s";
    case ValidityQuantity::kAcceleration:
      return "rad_per_s2";
    case ValidityQuantity::kJerk:
      return "rad_per_s3";
  }
  return "?";
}

double ValiditySlack(const JointSystem& system, int dim) {
  const double range = system.limit_upper[dim] - system.limit_lower[dim];
  return std::isfinite(range) ? kDomainSlack * range : 0.0;
}

double ValidityResolution(const JointSystem& system, int dim) {
  return 2.0 * ValiditySlack(system, dim);
}

JointValidityResult AnalyseJointValidity(const constraints::ConstraintSet& set,
                                         const JointSystem& system,
                                         const std::vector<ValidityAsk>& asked,
                                         const JointValidityOptions& options) {
  JointValidityResult out;
  const int row_dims = RowDims(set, system);
  int dims = row_dims;
  for (const ValidityAsk& a : asked) dims |= QuantityDims(a.quantity, options.execution);
  // The samples the invariant tracks: q̇ and q̈ at k+1 are u and (u − q̇)/δt under every model,
  // so only the dimensions the rows or the limits read need a box.
  for (int d = 0; d < kNumStateDims; ++d) {
    if (!((dims >> d) & 1)) continue;
    if (!std::isfinite(system.limit_lower[d]) || !std::isfinite(system.limit_upper[d])) {
      out.reason = std::string("the joint has no ") +
                   (d == 0   ? "position"
                    : d == 1 ? "velocity"
                             : "acceleration") +
                   " limit, which the rows or the limits analysed read: no finite state box";
      return out;
    }
  }
  Box safe;
  for (int d = 0; d < kNumStateDims; ++d)
    safe[d] =
        (dims >> d) & 1 ? Interval(system.limit_lower[d], system.limit_upper[d]) : Interval(0.0);
  const auto widened = [&](const std::array<double, kNumStateDims>& e) {
    Box b = safe;
    for (int d = 0; d < kNumStateDims; ++d)
      if ((dims >> d) & 1)
        b[d] = Interval(system.limit_lower[d] - e[d], system.limit_upper[d] + e[d]);
    return b;
  };
  const auto quantity_of = [](int d) { return static_cast<ValidityQuantity>(d); };

  // The invariant: widen each dimension until no admissible control leaves the box.
  // It starts from the compatibility proofs' own domain D (the limits widened by the slack).
  std::array<double, kNumStateDims> e{};
  for (int d = 0; d < kNumStateDims; ++d)
    if ((dims >> d) & 1) e[d] = ValiditySlack(system, d);
  constexpr int kMaxIterations = 8;
  for (int it = 0; it < kMaxIterations; ++it) {
    out.iterations = it + 1;
    bool holds = true;
    std::array<double, kNumStateDims> next = e;
    for (int d = 0; d < kNumStateDims; ++d) {
      if (!((dims >> d) & 1)) continue;
      for (int side : {+1, -1}) {
        const double limit = side > 0 ? system.limit_upper[d] : system.limit_lower[d];
        Obligation o(set, system, quantity_of(d), side, limit, Horizon::kNextSample, options, dims,
                     widened(e), safe, ValiditySlack(system, d) / 4.0, e[d]);
        const ValidityBound b = o.Run();
        if (!(b.bound <= e[d])) {
          holds = false;
          next[d] = std::max(next[d], b.bound * (1.0 + 1e-3) + ValiditySlack(system, d));
        }
      }
    }
    if (holds) {
      out.invariant_proved = true;
      break;
    }
    if (std::chrono::steady_clock::now() > options.deadline) {
      out.reason = "time budget exhausted while proving the invariant box";
      break;
    }
    e = next;
    if (!std::isfinite(e[0]) || !std::isfinite(e[1]) || !std::isfinite(e[2])) {
      out.reason = "no row bounds the next sample: the state leaves every box";
      break;
    }
  }
  if (!out.invariant_proved && out.reason.empty())
    out.reason = "the state's box grows at every step of " + std::to_string(kMaxIterations) +
                 ": no envelope is proved invariant";
  out.invariant_widening = e;
  const Box domain = out.invariant_proved ? widened(e) : safe;

  for (const ValidityAsk& a : asked) {
    ValidityBound b;
    if (options.execution == ExecutionModel::kZohVelocity &&
        a.quantity != ValidityQuantity::kPosition && a.quantity != ValidityQuantity::kVelocity) {
      // A velocity step: any admissible u ≠ q̇ is an unbounded acceleration (and jerk).
      b.quantity = a.quantity;
      b.side = a.side;
      b.limit = a.limit;
      b.impulsive = true;
      JointRowEvaluator<double> points(set, system);
      std::array<double, kNumStateDims> p;
      for (int d = 0; d < kNumStateDims; ++d) p[d] = safe[d].mid();
      const AdmissibleInterval adm = PointAdmissibleInterval(system, points.Evaluate(p));
      if (!adm.empty() && adm.lower < adm.upper) {
        b.attained = kInf;
        b.state = p;
        b.control = std::isfinite(adm.upper) && adm.upper != p[1] ? adm.upper : adm.lower;
        b.time_fraction = 0.0;
      }
      out.bounds.push_back(b);
      continue;
    }
    const int d = std::min(static_cast<int>(a.quantity), kNumStateDims - 1);
    const double tolerance = a.quantity == ValidityQuantity::kJerk
                                 ? kDomainSlack * std::fabs(a.limit) / 2.0
                                 : ValiditySlack(system, d) / 4.0;
    // Enough to stop: a bound within half the resolution is as good as 0 for every decision
    // made of it (the square root of a braking bound at its limit makes the last digits costly).
    const double enough = a.quantity == ValidityQuantity::kJerk
                              ? kDomainSlack * (std::fabs(a.limit) + std::fabs(a.limit))
                              : ValiditySlack(system, d);
    Obligation o(set, system, a.quantity, a.side, a.limit, Horizon::kPeriod, options, dims, domain,
                 safe, tolerance, enough);
    b = o.Run();
    // Def. 2 itself: one period from an instant-safe state (the box of the limits).
    Obligation one(set, system, a.quantity, a.side, a.limit, Horizon::kPeriod, options, dims, safe,
                   safe, tolerance, enough);
    const ValidityBound first = one.Run();
    b.one_period_bound = first.bound;
    b.complete = b.complete && first.complete;
    b.boxes += first.boxes;
    if (first.attained > b.attained) {
      b.attained = first.attained;
      b.state = first.state;
      b.control = first.control;
      b.time_fraction = first.time_fraction;
      b.binding_row = first.binding_row;
    }
    out.bounds.push_back(b);
  }
  return out;
}

std::vector<double> InPeriodMotion(ValidityQuantity quantity, ExecutionModel execution,
                                   const std::array<double, kNumStateDims>& state, double control,
                                   double dt, int samples) {
  std::vector<double> out;
  const int n = std::max(samples, 2);
  for (int i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) / (n - 1);
    const double q = state[0], v = state[1], u = control;
    const bool ramp = execution == ExecutionModel::kLinearRamp;
    switch (quantity) {
      case ValidityQuantity::kPosition:
        out.push_back(ramp ? q + dt * (v * tau + (u - v) * tau * tau / 2.0) : q + u * tau * dt);
        break;
      case ValidityQuantity::kVelocity:
        out.push_back(ramp ? v + (u - v) * tau : (i == 0 ? v : u));
        break;
      case ValidityQuantity::kAcceleration:
        out.push_back((u - v) / dt);
        break;
      case ValidityQuantity::kJerk:
        out.push_back(((u - v) / dt - state[2]) / dt);
        break;
    }
  }
  return out;
}

}  // namespace ccert::reachability
