// The composite functions of one k-induction obligation (joint_induction.h): the path
// σ_0 … σ_m under the θ control map, its hypotheses (gaps g ≤ 0) and conclusions at σ_m, at a
// box (IntervalJet) or a point (Interval), and the Engine that caches the box evaluation.
// Private to reachability/; depends on constraints/ and reachability/ only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "constraints/constraint_set.h"
#include "reachability/interval.h"
#include "reachability/interval_jet.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability::internal {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

using Coords = std::array<Interval, kMaxJetDims>;
using Point = std::array<double, kMaxJetDims>;

template <typename T>
struct Conclusion {
  ConclusionId id;
  T value;
};

// Forced binding rows per step (joint-local row index, −1: free), for case splits.
struct Cases {
  std::array<std::int8_t, kMaxJetDims> lower, upper;
  Cases() {
    lower.fill(-1);
    upper.fill(-1);
  }
  bool operator==(const Cases&) const = default;
};

// Side of each joint row when it is static (constant coefficient, no guard): +1 an upper
// bound, −1 a lower bound, 0 a row with a = 0; 2 when not static. Case splits are used only
// when every row is static.
std::vector<int> StaticSides(const constraints::ConstraintSet& set, const JointSystem& system);

template <typename T>
bool IsPointValue(const T& x, double v) {
  return x.lower() == v && x.upper() == v;
}
// The composite functions of one obligation at a box (T = IntervalJet) or a point
// (T = Interval): hypotheses along the path (as gaps g ≤ 0) and the conclusions at σ_m.
template <typename T>
class PathEvaluator {
 public:
  PathEvaluator(const constraints::ConstraintSet& set, const JointSystem& system, int m)
      : system_(&system), rows_(set, system), m_(m), sides_(StaticSides(set, system)) {
    for (int d = 0; d < kNumStateDims; ++d)
      if (system.tracked[static_cast<size_t>(d)]) dims_.push_back(d);
    splittable_ = std::all_of(sides_.begin(), sides_.end(), [](int s) { return s != 2; });
    conclusions_.reserve(64);
    bounds_.resize(system.rows.size());
  }

  int num_state_vars() const { return static_cast<int>(dims_.size()); }
  const std::vector<int>& dims() const { return dims_; }
  bool splittable() const { return splittable_; }
  const std::vector<int>& sides() const { return sides_; }

  bool pruned = false;         // some hypothesis certainly fails
  bool certain = true;         // every hypothesis certainly holds (meaningful at points)
  bool indeterminate = false;  // the control map could not be formed
  /// First step whose lower (side −1) or upper (+1) binding row is undecided and free.
  int undecided_step = -1, undecided_side = 0;
  bool has_width = false;
  T width;
  const std::vector<Conclusion<T>>& conclusions() const { return conclusions_; }
  /// Hypotheses g ≤ 0: L(σ_i) − U(σ_i), and for forced cases L_t − L_s, U_r − U_t.
  const std::vector<T>& gaps() const { return gaps_; }

  /// Free-control mode: the last control is replaced by a fresh variable over its range
  /// (seed dimension n + m − 1), or by `fixed_last_u` at a point; the conclusions are then
  /// functions of (σ0, θ_<m−1, u_{m−1}) evaluated over a superset of the real ones.
  bool free_last = false;
  double fixed_last_u = std::numeric_limits<double>::quiet_NaN();
  Interval last_u_range;

  void Run(const T* vars, const Cases& cases) {
    pruned = false;
    certain = true;
    indeterminate = false;
    undecided_step = -1;
    undecided_side = 0;
    has_width = false;
    conclusions_.clear();
    gaps_.clear();
    std::array<T, kNumStateDims> s{T(0.0), T(0.0), T(0.0)};
    for (size_t i = 0; i < dims_.size(); ++i) s[static_cast<size_t>(dims_[i])] = vars[i];
    for (int i = 0; i < m_; ++i) {
      if (i > 0) ClampToDomain(&s);
      T lo, hi;
      if (!ControlRange(s, i, cases, &lo, &hi)) {
        indeterminate = true;
        certain = false;
        return;
      }
      const T& theta = vars[dims_.size() + static_cast<size_t>(i)];
      // u = L + θ W. Wherever the hypothesis L ≤ U holds this is L + θ (U − L). For steps
      // before the last, W = max(U − L, 0) keeps u at L where the hypothesis fails, so
      // ∂u/∂θ_i ≥ 0 everywhere (monotonicity in θ_i follows the sign of ∂/∂u_i). For the last
      // step W = U − L: along a change of θ_{m−1} alone, W is constant and ≥ 0 on every point
      // where the hypotheses hold, which is all the monotonicity test needs there; keeping W
      // smooth lets the Lagrangian relaxation with g = L − U handle the rest linearly.
      const T w = i + 1 < m_ ? fmax(hi - lo, T(0.0)) : hi - lo;
      // On the faces θ = 0 and θ = 1 the same map is written without L − L: the value is
      // the same real function, and the enclosure does not carry the width of L twice.
      T u = IsPointValue(theta, 0.0)   ? lo
            : IsPointValue(theta, 1.0) ? (i + 1 < m_ ? fmax(lo, hi) : hi)
                                       : lo + theta * w;
      // On the last step (W = U − L) the map is also (1 − θ) L + θ U, which carries L once:
      // near a square-root singularity of L its enclosure is far tighter. Both enclose the
      // same real function, so their intersection does.
      if (i + 1 == m_) NarrowToConvexCombination(theta, lo, hi, &u);
      if constexpr (std::is_same_v<T, IntervalJet>) {
        // Extra seed: ∂/∂u_i with the path before it fixed (dimension n + i), whose sign is
        // that of ∂/∂θ_i (θ_i enters only through u_i, with factor max(U − L, 0) ≥ 0).
        const int seed = static_cast<int>(dims_.size()) + m_ + i;
        if (seed < kMaxJetDims) u.SetGradient(seed, Interval(1.0));
        if (free_last && i + 1 == m_) {
          last_u_range = u.value();
          u = seed < kMaxJetDims ? IntervalJet::Variable(u.value(), seed)
                                 : IntervalJet::Constant(u.value());
        }
      } else {
        if (i + 1 == m_ && !std::isnan(fixed_last_u)) u = T(fixed_last_u);
      }
      s = Step(s, u, system_->dt);
    }
    for (const T& g : gaps_) {
      if (g.lower() > 0.0) pruned = true;
      if (!(g.upper() <= 0.0)) certain = false;
    }
    Conclude(s);
  }

 private:
  static void NarrowToConvexCombination(const T& theta, const T& lo, const T& hi, T* u) {
    if constexpr (std::is_same_v<T, Interval> || std::is_same_v<T, IntervalJet>) {
      const Interval l = Value(lo), h = Value(hi), t = Value(theta);
      if (!std::isfinite(l.lower()) || !std::isfinite(l.upper()) || !std::isfinite(h.lower()) ||
          !std::isfinite(h.upper()))
        return;
      const Interval alt = (Interval(1.0) - t) * l + t * h;
      if (!(alt.width() < kNarrowRatio * Value(*u).width())) return;
      if constexpr (std::is_same_v<T, Interval>) {
        *u = IntersectForms(*u, alt);
      } else {
        u->NarrowValue(alt);
      }
    }
  }
  // Narrowing only where it gains much: elsewhere the tighter value changes the search's
  // cuts for the worse (the paper's limits at 10 kHz: 2.3× the boxes when always narrowed).
  static constexpr double kNarrowRatio = 0.25;
  static Interval Value(const Interval& x) { return x; }
  static Interval Value(const IntervalJet& x) { return x.value(); }

  void ClampToDomain(std::array<T, kNumStateDims>* s) {
    for (int d : dims_) {
      const Interval& D = system_->domain[static_cast<size_t>(d)];
      T& x = (*s)[static_cast<size_t>(d)];
      if (x.lower() > D.upper() || x.upper() < D.lower()) pruned = true;
      if (!(x.lower() >= D.lower() && x.upper() <= D.upper())) {
        certain = false;
        x = fmin(fmax(x, T(D.lower())), T(D.upper()));
      }
    }
  }

  // [L, U] at step i; adds the hypotheses to gaps_. False when it cannot be formed (a
  // coefficient of undecided sign, or a side unbounded).
  bool ControlRange(const std::array<T, kNumStateDims>& s, int step, const Cases& cases, T* lo,
                    T* hi) {
    const int forced_lo = cases.lower[static_cast<size_t>(step)];
    const int forced_hi = cases.upper[static_cast<size_t>(step)];
    const RangeScan scan = ScanRows(rows_.Evaluate(s), forced_lo, forced_hi, lo, hi);
    // Forced cases: the bound is the forced row's; the others lie beyond it (hypotheses).
    if (forced_lo >= 0 && !ForceBindingRow(forced_lo, false, lo)) return false;
    if (forced_hi >= 0 && !ForceBindingRow(forced_hi, true, hi)) return false;
    if (scan.any_unknown_hi && scan.have_hi)
      *hi = T(std::min(hi->lower(), scan.hi_unknown_lower), hi->upper());
    if (scan.any_unknown_lo && scan.have_lo)
      *lo = T(lo->lower(), std::max(lo->upper(), scan.lo_unknown_upper));
    if (!scan.ok || !scan.have_lo || !scan.have_hi) return false;
    if (!std::isfinite(lo->lower()) || !std::isfinite(hi->upper())) return false;
    if (undecided_step < 0 && splittable_) {
      if (scan.lo_undecided && forced_lo < 0) {
        undecided_step = step;
        undecided_side = -1;
      } else if (scan.hi_undecided && forced_hi < 0) {
        undecided_step = step;
        undecided_side = 1;
      }
    }
    gaps_.push_back(*lo - *hi);
    return true;
  }

  // What the scan of one step's rows found besides the running bounds *lo, *hi (the bounds of
  // the rows certainly active; a side whose row is forced is left to ForceBindingRow).
  struct RangeScan {
    bool have_lo = false, have_hi = false, ok = true;
    bool lo_undecided = false, hi_undecided = false;  // two active bounds overlap: a kink
    bool any_unknown_lo = false, any_unknown_hi = false;
    double hi_unknown_lower = kInf, lo_unknown_upper = -kInf;  // rows of undecided guard
  };
  // Fills bounds_ (b / a of every row with a coefficient of decided sign) and the scan.
  RangeScan ScanRows(const std::vector<JointRowValue<T>>& values, int forced_lo, int forced_hi,
                     T* lo, T* hi) {
    RangeScan scan;
    for (size_t k = 0; k < values.size(); ++k) {
      const JointRowValue<T>& v = values[k];
      bounds_[k].valid = false;
      if (v.active == constraints::Truth::kFalse) continue;
      if (v.active == constraints::Truth::kUnknown) certain = false;
      const double al = v.a.lower(), au = v.a.upper();
      if (al == 0.0 && au == 0.0) {
        if (v.b.upper() < 0.0 && v.active == constraints::Truth::kTrue) pruned = true;
        if (!(v.b.lower() >= 0.0)) certain = false;
        continue;
      }
      if (!(al > 0.0) && !(au < 0.0)) {
        scan.ok = false;
        continue;
      }
      const T bound = v.b / v.a;
      bounds_[k] = {true, al > 0.0, bound};
      if (al > 0.0) {
        if (v.active == constraints::Truth::kTrue) {
          if (scan.have_hi && !(bound.upper() <= hi->lower() || hi->upper() <= bound.lower()))
            scan.hi_undecided = true;
          if (forced_hi < 0) *hi = scan.have_hi ? fmin(*hi, bound) : bound;
          scan.have_hi = true;
        } else {
          scan.any_unknown_hi = true;
          scan.hi_unknown_lower = std::min(scan.hi_unknown_lower, bound.lower());
        }
      } else {
        if (v.active == constraints::Truth::kTrue) {
          if (scan.have_lo && !(bound.lower() >= lo->upper() || lo->lower() >= bound.upper()))
            scan.lo_undecided = true;
          if (forced_lo < 0) *lo = scan.have_lo ? fmax(*lo, bound) : bound;
          scan.have_lo = true;
        } else {
          scan.any_unknown_lo = true;
          scan.lo_unknown_upper = std::max(scan.lo_unknown_upper, bound.upper());
        }
      }
    }
    return scan;
  }

  // The bound of side `upper` is the forced row's: *bound = its b / a, and every other row of
  // that side lying beyond it becomes a hypothesis. False when the row is not of that side.
  bool ForceBindingRow(int forced, bool upper, T* bound) {
    const auto& f = bounds_[static_cast<size_t>(forced)];
    if (!f.valid || f.upper != upper) return false;
    *bound = f.value;
    for (const auto& b : bounds_)
      if (b.valid && b.upper == upper && &b != &f)
        gaps_.push_back(upper ? *bound - b.value : b.value - *bound);
    return true;
  }

  void Conclude(const std::array<T, kNumStateDims>& s) {
    for (int d : dims_) {
      const Interval& D = system_->domain[static_cast<size_t>(d)];
      const T& x = s[static_cast<size_t>(d)];
      conclusions_.push_back({{ConclusionId::kDomainUpper, d, -1}, T(D.upper()) - x});
      conclusions_.push_back({{ConclusionId::kDomainLower, d, -1}, x - T(D.lower())});
    }
    const auto& values = rows_.Evaluate(s);
    uppers_.clear();
    lowers_.clear();
    for (size_t k = 0; k < values.size(); ++k) {
      const JointRowValue<T>& v = values[k];
      const int row = system_->rows[k];
      if (v.active == constraints::Truth::kFalse) continue;
      const double al = v.a.lower(), au = v.a.upper();
      if (al == 0.0 && au == 0.0) {
        conclusions_.push_back({{ConclusionId::kConstantRow, row, -1}, v.b});
        continue;
      }
      if (!(al > 0.0) && !(au < 0.0)) {
        conclusions_.push_back({{ConclusionId::kIndeterminate, row, -1}, T(-kInf, kInf)});
        continue;
      }
      const T bound = v.b / v.a;
      if (al > 0.0) {
        uppers_.push_back({row, bound});
      } else {
        lowers_.push_back({row, bound});
      }
    }
    for (const auto& [r, ub] : uppers_)
      for (const auto& [l, lb] : lowers_)
        conclusions_.push_back({{ConclusionId::kPair, r, l}, ub - lb});
    if (!uppers_.empty() && !lowers_.empty()) {
      T u = uppers_[0].second, l = lowers_[0].second;
      for (size_t k = 1; k < uppers_.size(); ++k) u = fmin(u, uppers_[k].second);
      for (size_t k = 1; k < lowers_.size(); ++k) l = fmax(l, lowers_[k].second);
      width = u - l;
      has_width = true;
    }
  }

  struct Bound {
    bool valid = false;
    bool upper = false;
    T value;
  };
  const JointSystem* system_;
  JointRowEvaluator<T> rows_;
  int m_;
  std::vector<int> sides_;
  bool splittable_ = false;
  std::vector<int> dims_;
  std::vector<Conclusion<T>> conclusions_;
  std::vector<T> gaps_;
  std::vector<Bound> bounds_;
  std::vector<std::pair<int, T>> uppers_, lowers_;
};

// A box of an obligation: state dims of σ0 then θ_0 … θ_{m−1}, with the forced binding rows.
struct Box {
  Coords x;
  Cases cases;
  int depth = 0;
  /// The worst failing lower bound of the box this one was cut from (the search's own
  /// bookkeeping: it tells a bound that stopped improving under cuts), −∞ at the root.
  double parent_worst = -kInf;
};

// The evaluators of one obligation, box and point, over the n = tracked dims + m coordinates.
class Engine {
 public:
  Engine(const constraints::ConstraintSet& set, const JointSystem& system, int m);
  PathEvaluator<IntervalJet> jet;
  PathEvaluator<Interval> point;
  int n = 0;
  // What the evaluators were built from (for the exact decisions, exact_decision.h).
  const constraints::ConstraintSet* set_of_rows;
  const JointSystem* joint_system;
  int path_steps;

  // The evaluation is a function of (box, cases, mode): the bounds of one box often ask for
  // the same face again (one per conclusion and multiplier), which is then not re-evaluated.
  void RunJet(const Box& box);
  void RunPoint(const Point& p, const Cases& cases,
                double last_u = std::numeric_limits<double>::quiet_NaN());
  void RunJetFree(const Box& box);

 private:
  bool SameBox(const Box& box) const;
  bool jet_valid_ = false, jet_free_ = false;
  Cases jet_cases_;
  Coords jet_box_;
};

// The centre of a box over its first n coordinates.
Point CentreOf(const Box& box, int n);

// The first conclusion with id `id` of a box evaluation, or null.
const IntervalJet* FindConclusion(const std::vector<Conclusion<IntervalJet>>& cs,
                                  const ConclusionId& id);
// The last conclusion with id `id` of a point evaluation, or null.
const Conclusion<Interval>* FindPointConclusion(const std::vector<Conclusion<Interval>>& cs,
                                                const ConclusionId& id);

}  // namespace ccert::reachability::internal
