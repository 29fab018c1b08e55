#include "reachability/joint_induction.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <type_traits>

#include "reachability/interval_jet.h"
#include "reachability/proof_cache.h"

namespace ccert::reachability {
namespace {

using constraints::Truth;
constexpr double kInf = std::numeric_limits<double>::infinity();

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
std::vector<int> StaticSides(const constraints::ConstraintSet& set, const JointSystem& system) {
  std::vector<int> sides;
  for (int r : system.rows) {
    const constraints::RowProgram& p = set.row_programs()[static_cast<size_t>(r)];
    int side = 0;
    bool is_static = p.guard.size == 0;
    for (int c = p.coefficient_begin; c < p.coefficient_end; ++c) {
      const constraints::RowCoefficient& co = set.coefficients()[static_cast<size_t>(c)];
      if (co.joint != system.joint) continue;
      if (!co.is_constant) is_static = false;
      side = co.value > 0.0 ? 1 : co.value < 0.0 ? -1 : 0;
    }
    sides.push_back(is_static ? side : 2);
  }
  return sides;
}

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
    const auto& values = rows_.Evaluate(s);
    const int forced_lo = cases.lower[static_cast<size_t>(step)];
    const int forced_hi = cases.upper[static_cast<size_t>(step)];
    bool have_lo = false, have_hi = false, ok = true;
    bool lo_undecided = false, hi_undecided = false;
    bool any_unknown_lo = false, any_unknown_hi = false;
    double hi_unknown_lower = kInf, lo_unknown_upper = -kInf;
    for (size_t k = 0; k < values.size(); ++k) {
      const JointRowValue<T>& v = values[k];
      bounds_[k].valid = false;
      if (v.active == Truth::kFalse) continue;
      if (v.active == Truth::kUnknown) certain = false;
      const double al = v.a.lower(), au = v.a.upper();
      if (al == 0.0 && au == 0.0) {
        if (v.b.upper() < 0.0 && v.active == Truth::kTrue) pruned = true;
        if (!(v.b.lower() >= 0.0)) certain = false;
        continue;
      }
      if (!(al > 0.0) && !(au < 0.0)) {
        ok = false;
        continue;
      }
      const T bound = v.b / v.a;
      bounds_[k] = {true, al > 0.0, bound};
      if (al > 0.0) {
        if (v.active == Truth::kTrue) {
          if (have_hi && !(bound.upper() <= hi->lower() || hi->upper() <= bound.lower()))
            hi_undecided = true;
          if (forced_hi < 0) *hi = have_hi ? fmin(*hi, bound) : bound;
          have_hi = true;
        } else {
          any_unknown_hi = true;
          hi_unknown_lower = std::min(hi_unknown_lower, bound.lower());
        }
      } else {
        if (v.active == Truth::kTrue) {
          if (have_lo && !(bound.lower() >= lo->upper() || lo->lower() >= bound.upper()))
            lo_undecided = true;
          if (forced_lo < 0) *lo = have_lo ? fmax(*lo, bound) : bound;
          have_lo = true;
        } else {
          any_unknown_lo = true;
          lo_unknown_upper = std::max(lo_unknown_upper, bound.upper());
        }
      }
    }
    // Forced cases: the bound is the forced row's; the others lie beyond it (hypotheses).
    if (forced_lo >= 0) {
      const auto& f = bounds_[static_cast<size_t>(forced_lo)];
      if (!f.valid || f.upper) return false;
      *lo = f.value;
      for (const auto& b : bounds_)
        if (b.valid && !b.upper && &b != &f) gaps_.push_back(b.value - *lo);
    }
    if (forced_hi >= 0) {
      const auto& f = bounds_[static_cast<size_t>(forced_hi)];
      if (!f.valid || !f.upper) return false;
      *hi = f.value;
      for (const auto& b : bounds_)
        if (b.valid && b.upper && &b != &f) gaps_.push_back(*hi - b.value);
    }
    if (any_unknown_hi && have_hi) *hi = T(std::min(hi->lower(), hi_unknown_lower), hi->upper());
    if (any_unknown_lo && have_lo) *lo = T(lo->lower(), std::max(lo->upper(), lo_unknown_upper));
    if (!ok || !have_lo || !have_hi) return false;
    if (!std::isfinite(lo->lower()) || !std::isfinite(hi->upper())) return false;
    if (undecided_step < 0 && splittable_) {
      if (lo_undecided && forced_lo < 0) {
        undecided_step = step;
        undecided_side = -1;
      } else if (hi_undecided && forced_hi < 0) {
        undecided_step = step;
        undecided_side = 1;
      }
    }
    gaps_.push_back(*lo - *hi);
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
      if (v.active == Truth::kFalse) continue;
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

struct Box {
  std::array<Interval, kMaxJetDims> x;
  Cases cases;
  int depth = 0;
};

struct Engine {
  Engine(const constraints::ConstraintSet& set, const JointSystem& system, int m)
      : jet(set, system, m), point(set, system, m) {
    n = jet.num_state_vars() + m;
  }
  PathEvaluator<IntervalJet> jet;
  PathEvaluator<Interval> point;
  int n = 0;

  // The evaluation is a function of (box, cases, mode): the bounds of one box often ask for
  // the same face again (one per conclusion and multiplier), which is then not re-evaluated.
  void RunJet(const Box& box) {
    if (jet_valid_ && jet_free_ == jet.free_last && box.cases == jet_cases_ && SameBox(box)) return;
    IntervalJet vars[kMaxJetDims];
    for (int i = 0; i < n; ++i) {
      const Interval& x = box.x[static_cast<size_t>(i)];
      vars[i] = x.IsPoint() ? IntervalJet::Constant(x) : IntervalJet::Variable(x, i);
    }
    jet.Run(vars, box.cases);
    jet_valid_ = true;
    jet_free_ = jet.free_last;
    jet_cases_ = box.cases;
    for (int i = 0; i < n; ++i) jet_box_[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)];
  }
  void RunPoint(const std::array<double, kMaxJetDims>& p, const Cases& cases,
                double last_u = std::numeric_limits<double>::quiet_NaN()) {
    Interval vars[kMaxJetDims];
    for (int i = 0; i < n; ++i) vars[i] = Interval(p[static_cast<size_t>(i)]);
    point.fixed_last_u = last_u;
    point.Run(vars, cases);
    point.fixed_last_u = std::numeric_limits<double>::quiet_NaN();
  }
  void RunJetFree(const Box& box) {
    jet.free_last = true;
    RunJet(box);
    jet.free_last = false;
  }

 private:
  bool SameBox(const Box& box) const {
    for (int i = 0; i < n; ++i) {
      const Interval& a = box.x[static_cast<size_t>(i)];
      const Interval& b = jet_box_[static_cast<size_t>(i)];
      // Bitwise, so that −0 and +0 are not taken for the same bound.
      if (std::bit_cast<std::uint64_t>(a.lower()) != std::bit_cast<std::uint64_t>(b.lower()) ||
          std::bit_cast<std::uint64_t>(a.upper()) != std::bit_cast<std::uint64_t>(b.upper()))
        return false;
    }
    return true;
  }
  bool jet_valid_ = false, jet_free_ = false;
  Cases jet_cases_;
  std::array<Interval, kMaxJetDims> jet_box_;
};

using Coords = std::array<Interval, kMaxJetDims>;
using Point = std::array<double, kMaxJetDims>;

double MeanValueLower(const IntervalJet& f, const Interval& at_centre, const Coords& box,
                      const Point& centre, int n) {
  Interval acc = at_centre;
  for (int i = 0; i < f.dims() && i < n; ++i) {
    const Interval& x = box[static_cast<size_t>(i)];
    if (x.IsPoint()) continue;
    acc = acc + f.grad(i) * (x - Interval(centre[static_cast<size_t>(i)]));
  }
  return acc.lower();
}

// Lower bound of c + λ g over the box by the mean-value form, for the Lagrangian relaxation
// of a conclusion c ≥ 0 under a hypothesis g ≤ 0 (λ ≥ 0: where g ≤ 0, c ≥ c + λ g).
double RelaxedMeanValueLower(const IntervalJet& c, const Interval& c_centre, const IntervalJet& g,
                             const Interval& g_centre, double lambda, const Coords& box,
                             const Point& centre, int n) {
  const Interval l(lambda);
  Interval acc = c_centre + l * g_centre;
  const int dims = std::max(c.dims(), g.dims());
  for (int i = 0; i < dims && i < n; ++i) {
    const Interval& x = box[static_cast<size_t>(i)];
    if (x.IsPoint()) continue;
    const Interval gc = i < c.dims() ? c.grad(i) : Interval(0.0);
    const Interval gg = i < g.dims() ? g.grad(i) : Interval(0.0);
    acc = acc + (gc + l * gg) * (x - Interval(centre[static_cast<size_t>(i)]));
  }
  return acc.lower();
}

// The multipliers worth trying in RelaxedMeanValueLower. Over a box centred at its midpoint
// the bound is, up to rounding, λ·g(centre) + c(centre) − Σ_i (w_i / 2)·mag(∇c_i + λ ∇g_i):
// concave and piecewise linear in λ, each magnitude turning where the midpoint of
// ∇c_i + λ ∇g_i crosses 0. Its maximum over λ > 0 is at one of those turns, so they are the
// candidates (any λ ≥ 0 gives a sound bound; these give the best one). Returns their number.
int CandidateMultipliers(const IntervalJet& c, const IntervalJet& g, const Coords& box, int n,
                         double* out) {
  int count = 0;
  const int dims = std::min(std::max(c.dims(), g.dims()), n);
  for (int i = 0; i < dims; ++i) {
    if (box[static_cast<size_t>(i)].IsPoint()) continue;
    const Interval gc = i < c.dims() ? c.grad(i) : Interval(0.0);
    const Interval gg = i < g.dims() ? g.grad(i) : Interval(0.0);
    const double den = gg.lower() + gg.upper();
    if (den == 0.0) continue;
    const double lambda = -(gc.lower() + gc.upper()) / den;
    if (lambda > 0.0 && lambda < 1e12) out[count++] = lambda;
  }
  return count;
}

// The best first-order lower bound of a smooth conclusion c ≥ 0 over the box: its natural
// extension, its mean-value form, and its Lagrangian relaxation with each smooth hypothesis
// at that one's candidate multipliers (gap_centres: the hypotheses at the centre). With
// `until_proved`, stops at the first non-negative bound. `lambda` and `gap` name the
// relaxation that gave it (0 and −1: none did).
struct FirstOrderBound {
  double lower = -kInf;
  double lambda = 0.0;
  int gap = -1;
};
FirstOrderBound BestFirstOrderBound(const IntervalJet& c, const Interval& c_centre,
                                    const std::vector<IntervalJet>& gaps,
                                    const std::vector<Interval>& gap_centres, const Coords& box,
                                    const Point& centre, int n, bool until_proved) {
  FirstOrderBound best;
  best.lower = std::max(c.lower(), MeanValueLower(c, c_centre, box, centre, n));
  for (size_t i = 0; i < gaps.size() && !(until_proved && best.lower >= 0.0); ++i) {
    if (!gaps[i].smooth()) continue;
    double lambdas[kMaxJetDims];
    const int count = CandidateMultipliers(c, gaps[i], box, n, lambdas);
    for (int j = 0; j < count && !(until_proved && best.lower >= 0.0); ++j) {
      const double lower =
          RelaxedMeanValueLower(c, c_centre, gaps[i], gap_centres[i], lambdas[j], box, centre, n);
      if (lower > best.lower) best = {lower, lambdas[j], static_cast<int>(i)};
    }
  }
  return best;
}

}  // namespace

std::string DescribeConclusion(const constraints::ConstraintSet& set, const ConclusionId& id) {
  auto label = [&](int row) {
    return row >= 0 && row < set.num_rows() ? set.rows()[static_cast<size_t>(row)].label
                                            : std::string("?");
  };
  switch (id.kind) {
    case ConclusionId::kDomainLower:
      return std::string(StateDimName(id.a)) + " >= its lower limit";
    case ConclusionId::kDomainUpper:
      return std::string(StateDimName(id.a)) + " <= its upper limit";
    case ConclusionId::kPair:
      return label(id.a) + " (upper bound) >= " + label(id.b) + " (lower bound)";
    case ConclusionId::kConstantRow:
      return label(id.a) + " holds (it does not depend on u)";
    case ConclusionId::kIndeterminate:
      return label(id.a) + " has a coefficient of u of undecided sign";
  }
  return "?";
}

const char* BnbStatusName(BnbStatus status) {
  switch (status) {
    case BnbStatus::kProved:
      return "proved";
    case BnbStatus::kCounterexample:
      return "counterexample";
    case BnbStatus::kTight:
      return "tight";
    case BnbStatus::kUndecided:
      return "undecided";
    case BnbStatus::kBudget:
      return "budget";
  }
  return "?";
}

const char* InductionStatusName(InductionStatus status) {
  switch (status) {
    case InductionStatus::kProved:
      return "proved";
    case InductionStatus::kBaseViolation:
      return "base_violation";
    case InductionStatus::kNotInductive:
      return "not_inductive";
    case InductionStatus::kTight:
      return "tight";
    case InductionStatus::kInconclusive:
      return "inconclusive";
  }
  return "?";
}

namespace {

// The branch-and-bound of one obligation. With `replay`, it searches nothing: it follows the
// given proof tree from the root box it builds itself, checks that every split cuts inside
// its box and every case split lists every row of its side, and re-analyses every leaf
// (status kProved only when every leaf is re-proved or re-pruned and the tree is consumed
// exactly; otherwise kUndecided with `replay_error`).
BnbOutcome RunObligation(const constraints::ConstraintSet& set, const JointSystem& system,
                         const std::array<Interval, kNumStateDims>& x0, int m,
                         const InductionOptions& options, const std::vector<ProofNode>* replay,
                         std::string* replay_error) {
  BnbOutcome out;
  out.steps = m;
  out.min_margin_proved = kInf;
  out.min_width_sampled = kInf;
  Engine engine(set, system, m);
  const int n = engine.n;
  if (n > kMaxJetDims) {
    out.status = BnbStatus::kUndecided;
    return out;
  }
  Box root;
  for (int i = 0; i < engine.jet.num_state_vars(); ++i)
    root.x[static_cast<size_t>(i)] =
        x0[static_cast<size_t>(engine.jet.dims()[static_cast<size_t>(i)])];
  for (int i = engine.jet.num_state_vars(); i < n; ++i)
    root.x[static_cast<size_t>(i)] = Interval(0.0, 1.0);
  Point min_width{};
  for (int i = 0; i < n; ++i) {
    const Interval& x = root.x[static_cast<size_t>(i)];
    min_width[static_cast<size_t>(i)] =
        std::max(x.width() * std::ldexp(1.0, -42), 1e-15 * std::max(1.0, std::fabs(x.mid())));
  }
  auto to_vector = [n](const Point& p) { return std::vector<double>(p.begin(), p.begin() + n); };
  auto centre_of = [n](const Box& box) {
    Point c{};
    for (int i = 0; i < n; ++i) c[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)].mid();
    return c;
  };
  const int num_state = engine.jet.num_state_vars();
  // The derivative whose sign decides monotonicity in box dimension i: for θ_i, that of
  // ∂/∂u_i when the jet carries it (same sign, tighter enclosure).
  auto monotone_dim = [n, num_state](const IntervalJet& h, int i) {
    const int seed = i >= num_state ? n + (i - num_state) : -1;
    return seed >= 0 && seed < h.dims() ? seed : i;
  };
  auto monotone_grad = [&](const IntervalJet& h, int i) -> const Interval& {
    return h.grad(monotone_dim(h, i));
  };
  // The sign of ∂h/∂x_i over the box: +1 non-decreasing, −1 non-increasing, 0 unknown. Needs
  // only the partial derivative along x_i to be valid, not h smooth in every variable.
  auto monotone_sign = [&](const IntervalJet& h, int i) {
    const int d = monotone_dim(h, i);
    if (d >= h.dims()) return 0;
    if (!h.smooth_in(d)) return 0;
    const Interval& g = h.grad(d);
    return g.lower() >= 0.0 ? 1 : g.upper() <= 0.0 ? -1 : 0;
  };
  auto find_conclusion = [](const std::vector<Conclusion<IntervalJet>>& cs,
                            const ConclusionId& id) -> const IntervalJet* {
    for (const auto& c : cs)
      if (c.id == id) return &c.value;
    return nullptr;
  };
  // Lower bound over `box` of h = c_id + λ g_gap (λ = 0: the conclusion alone; λ > 0: its
  // Lagrangian relaxation with the hypothesis g ≤ 0, valid where the hypotheses hold), by the
  // natural extension, the mean-value form, and the monotonicity test: where ∂h/∂x_i has a
  // fixed sign on the box, the minimum over the box lies on a face, bounded recursively.
  // `at` is the evaluation of the box itself when the caller has it (the jet, and at the
  // centre the point evaluation), so that the first level does not evaluate it again.
  struct Evaluated {
    const std::vector<Conclusion<IntervalJet>>* conclusions;
    const std::vector<IntervalJet>* gaps;
    const std::vector<Conclusion<Interval>>* centre_conclusions;
    const std::vector<Interval>* centre_gaps;
  };
  std::function<double(const Box&, const ConclusionId&, double, size_t, int, const Evaluated*)>
      bound_on = [&](const Box& box, const ConclusionId& id, double lambda, size_t gap, int depth,
                     const Evaluated* at) -> double {
    if (at == nullptr) {
      engine.RunJet(box);
      if (engine.jet.indeterminate) return -kInf;
    }
    const std::vector<IntervalJet>& jet_gaps = at ? *at->gaps : engine.jet.gaps();
    const IntervalJet* c = find_conclusion(at ? *at->conclusions : engine.jet.conclusions(), id);
    if (c == nullptr) return -kInf;
    IntervalJet h = *c;
    const double requested = lambda;
    if (lambda < 0.0) {
      // Automatic multiplier: the λ ≥ 0 that best cancels the first-order variation of c
      // along g over the box (least squares on gradient midpoints, weighted by widths).
      if (gap >= jet_gaps.size()) return -kInf;
      const IntervalJet& g = jet_gaps[gap];
      double num = 0.0, den = 0.0;
      for (int i = 0; i < n; ++i) {
        const double w =
            box.x[static_cast<size_t>(i)].upper() - box.x[static_cast<size_t>(i)].lower();
        const double gc = i < c->dims() ? c->grad(i).mid() : 0.0;
        const double gg = i < g.dims() ? g.grad(i).mid() : 0.0;
        num += gc * gg * w * w;
        den += gg * gg * w * w;
      }
      lambda = den > 0.0 && std::isfinite(num) ? std::max(0.0, -num / den) : 0.0;
    }
    if (lambda > 0.0) {
      if (gap >= jet_gaps.size()) return -kInf;
      h = h + IntervalJet(lambda) * jet_gaps[gap];
    }
    double lower = h.lower();
    if (lower >= 0.0) return lower;
    if (h.smooth()) {
      const Point centre = centre_of(box);
      if (at == nullptr || at->centre_conclusions == nullptr) engine.RunPoint(centre, box.cases);
      const auto& point_conclusions =
          at && at->centre_conclusions ? *at->centre_conclusions : engine.point.conclusions();
      const auto& point_gaps = at && at->centre_gaps ? *at->centre_gaps : engine.point.gaps();
      const Conclusion<Interval>* pc = nullptr;
      for (const auto& x : point_conclusions)
        if (x.id == id) pc = &x;
      if (pc == nullptr) return lower;
      Interval hc = pc->value;
      if (lambda > 0.0) {
        if (gap >= point_gaps.size()) return lower;
        hc = hc + Interval(lambda) * point_gaps[gap];
      }
      lower = std::max(lower, MeanValueLower(h, hc, box.x, centre, n));
    }
    if (lower >= 0.0 || depth >= 3) return lower;
    Box face = box;
    bool reduced = false;
    for (int i = 0; i < n; ++i) {
      const Interval& x = box.x[static_cast<size_t>(i)];
      if (x.IsPoint()) continue;
      const int sign = monotone_sign(h, i);
      if (sign > 0) {
        face.x[static_cast<size_t>(i)] = Interval(x.lower());
        reduced = true;
      } else if (sign < 0) {
        face.x[static_cast<size_t>(i)] = Interval(x.upper());
        reduced = true;
      }
    }
    if (reduced) lower = std::max(lower, bound_on(face, id, requested, gap, depth + 1, nullptr));
    return lower;
  };

  // Lower bound with the last control as a free variable over its range (mean-value form in
  // (σ0, θ_<m−1, u_{m−1})): loses the link between u and σ but cancels u where the conclusion
  // depends on it only through a difference (e.g. F_A's two sides).
  auto free_bound = [&](const Box& box, const ConclusionId& id) -> double {
    engine.RunJetFree(box);
    if (engine.jet.indeterminate) return -kInf;
    const IntervalJet* c = find_conclusion(engine.jet.conclusions(), id);
    if (c == nullptr) return -kInf;
    const IntervalJet h = *c;
    const Interval range = engine.jet.last_u_range;
    double lower = h.lower();
    if (lower >= 0.0 || !h.smooth() || !std::isfinite(range.lower()) ||
        !std::isfinite(range.upper()))
      return lower;
    const Point centre = centre_of(box);
    const double u_mid = range.mid();
    engine.RunPoint(centre, box.cases, u_mid);
    const Conclusion<Interval>* pc = nullptr;
    for (const auto& x : engine.point.conclusions())
      if (x.id == id) pc = &x;
    if (pc == nullptr) return lower;
    Interval acc = pc->value;
    for (int i = 0; i < n && i < h.dims(); ++i) {
      const Interval& x = box.x[static_cast<size_t>(i)];
      if (i >= num_state + m - 1 || x.IsPoint()) continue;  // θ_{m−1} is replaced by u
      acc = acc + h.grad(i) * (x - Interval(centre[static_cast<size_t>(i)]));
    }
    const int seed = n + m - 1;
    if (seed < h.dims()) acc = acc + h.grad(seed) * (range - Interval(u_mid));
    return std::max(lower, acc.lower());
  };

  struct Analysis {
    bool pruned = false, proved = false;
    double worst = kInf, margin = kInf;
    int worst_index = -1;
    int undecided_step = -1, undecided_side = 0;
  };
  std::vector<Conclusion<IntervalJet>> cs;
  std::vector<IntervalJet> gaps;
  std::vector<Conclusion<Interval>> pcs;
  std::vector<Interval> pgaps;
  IntervalJet box_width;  // the admissible-interval width at σ_m over the analysed box
  bool box_has_width = false;
  auto analyse = [&](const Box& box, bool thorough) {
    Analysis a;
    engine.RunJet(box);
    if (engine.jet.pruned) {
      a.pruned = true;
      return a;
    }
    a.undecided_step = engine.jet.undecided_step;
    a.undecided_side = engine.jet.undecided_side;
    const bool indeterminate = engine.jet.indeterminate;
    cs = engine.jet.conclusions();
    box_has_width = engine.jet.has_width;
    if (box_has_width) box_width = engine.jet.width;
    gaps = engine.jet.gaps();
    const Point centre = centre_of(box);
    bool centre_done = false;
    auto ensure_centre = [&] {
      if (centre_done) return;
      engine.RunPoint(centre, box.cases);
      pcs = engine.point.conclusions();
      pgaps = engine.point.gaps();
      centre_done = true;
    };
    // Hypotheses by mean-value form: prune where some g > 0 on the whole box.
    for (size_t i = 0; i < gaps.size(); ++i) {
      const IntervalJet& g = gaps[i];
      if (g.upper() < 0.0 || !g.smooth()) continue;
      ensure_centre();
      if (pgaps.size() != gaps.size()) break;
      if (MeanValueLower(g, pgaps[i], box.x, centre, n) > 0.0) {
        a.pruned = true;
        return a;
      }
    }
    if (indeterminate) return a;
    // Pass 1: natural, mean-value and cheap relaxations for every conclusion.
    std::vector<double> lowers(cs.size());
    for (size_t k = 0; k < cs.size(); ++k) {
      const IntervalJet& c = cs[k].value;
      double lower = c.lower();
      if (lower < 0.0 && c.smooth() && cs[k].id.kind != ConclusionId::kIndeterminate) {
        ensure_centre();
        if (pcs.size() == cs.size() && pcs[k].id == cs[k].id && pgaps.size() == gaps.size()) {
          lower = BestFirstOrderBound(c, pcs[k].value, gaps, pgaps, box.x, centre, n, true).lower;
        }
      }
      lowers[k] = lower;
    }
    // Pass 2: the expensive bounds (monotonicity test, automatic relaxation, free control)
    // on the failing conclusions, worst first, while the box may still be proved.
    std::vector<size_t> order(cs.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](size_t x, size_t y) { return lowers[x] < lowers[y]; });
    a.proved = true;
    for (size_t k : order) {
      double lower = lowers[k];
      if (lower < 0.0 && thorough && a.proved && cs[k].id.kind != ConclusionId::kIndeterminate) {
        const ConclusionId id = cs[k].id;
        ensure_centre();
        const Evaluated here{&cs, &gaps, &pcs, &pgaps};
        lower = std::max(lower, bound_on(box, id, 0.0, 0, 0, &here));
        if (cs[k].value.smooth()) {
          for (size_t i = 0; lower < 0.0 && i < gaps.size(); ++i)
            if (gaps[i].upper() >= 0.0)
              lower = std::max(lower, bound_on(box, id, -1.0, i, 0, &here));
        }
        if (lower < 0.0 && m > 0) lower = std::max(lower, free_bound(box, id));
        lowers[k] = lower;
      }
      if (lower < 0.0) a.proved = false;
    }
    for (size_t k = 0; k < cs.size(); ++k) {
      if (cs[k].id.kind == ConclusionId::kPair) a.margin = std::min(a.margin, lowers[k]);
      if (lowers[k] < a.worst) {
        a.worst = lowers[k];
        a.worst_index = static_cast<int>(k);
      }
    }
    return a;
  };
  // The gradient that decides where a failing box is cut. The bound that fails is, at its
  // best, the mean-value form of the conclusion on the face of the θ in which it is monotone,
  // relaxed with a hypothesis: its error is Σ_i mag(∂_i(c + λ g))·w_i/2, so cutting the
  // dimension with the largest term helps it most. The raw gradient of c would over-weight a
  // dimension whose variation the relaxation cancels (q̇ along a braking curve).
  auto split_gradient = [&](const Box& box, const ConclusionId& id, const IntervalJet& c_box) {
    std::array<Interval, kMaxJetDims> out_grad{};
    for (int i = 0; i < n; ++i)
      out_grad[static_cast<size_t>(i)] = i < c_box.dims() ? c_box.grad(i) : Interval(0.0);
    Box face = box;
    for (int i = num_state; i < n; ++i) {
      const int sign = monotone_sign(c_box, i);
      const Interval& x = box.x[static_cast<size_t>(i)];
      if (sign != 0) face.x[static_cast<size_t>(i)] = Interval(sign > 0 ? x.lower() : x.upper());
    }
    engine.RunJet(face);
    if (engine.jet.indeterminate) return out_grad;
    const IntervalJet* c = find_conclusion(engine.jet.conclusions(), id);
    if (c == nullptr || !c->smooth()) return out_grad;
    const Point centre = centre_of(face);
    engine.RunPoint(centre, face.cases);
    const Conclusion<Interval>* pc = nullptr;
    for (const auto& x : engine.point.conclusions())
      if (x.id == id) pc = &x;
    const auto& jet_gaps = engine.jet.gaps();
    const auto& point_gaps = engine.point.gaps();
    if (pc == nullptr || point_gaps.size() != jet_gaps.size()) return out_grad;
    const FirstOrderBound best =
        BestFirstOrderBound(*c, pc->value, jet_gaps, point_gaps, face.x, centre, n, false);
    const IntervalJet* gap = best.gap >= 0 ? &jet_gaps[static_cast<size_t>(best.gap)] : nullptr;
    for (int i = 0; i < num_state; ++i) {
      Interval g = i < c->dims() ? c->grad(i) : Interval(0.0);
      if (gap != nullptr && i < gap->dims()) g = g + Interval(best.lambda) * gap->grad(i);
      out_grad[static_cast<size_t>(i)] = g;
    }
    return out_grad;
  };
  // Samples the admissible-interval width at σ_m at a point where every hypothesis holds;
  // false when one does not hold there.
  auto sample_width = [&](const Point& p, const Cases& cases) {
    engine.RunPoint(p, cases);
    const PathEvaluator<Interval>& pt = engine.point;
    if (!pt.certain || pt.pruned || pt.indeterminate || !pt.has_width) return false;
    if (pt.width.mid() < out.min_width_sampled) {
      out.min_width_sampled = pt.width.mid();
      out.min_width_point = to_vector(p);
    }
    return true;
  };
  // Checks a point: a counterexample or a tight spot ends the search.
  auto check_point = [&](const Point& p, const Cases& cases) -> bool {
    engine.RunPoint(p, cases);
    const PathEvaluator<Interval>& pt = engine.point;
    if (!pt.certain || pt.pruned || pt.indeterminate) return false;
    if (pt.has_width && pt.width.mid() < out.min_width_sampled) {
      out.min_width_sampled = pt.width.mid();
      out.min_width_point = to_vector(p);
    }
    for (int pass = 0; pass < 2; ++pass) {
      for (const Conclusion<Interval>& c : pt.conclusions()) {
        if (c.id.kind == ConclusionId::kIndeterminate) continue;
        const bool fails = pass == 0 ? c.value.upper() < 0.0 : c.value.lower() < 0.0;
        if (!fails) continue;
        // pass 0: certainly negative; pass 1: encloses 0 (zero within rounding).
        out.status = pass == 0 ? BnbStatus::kCounterexample : BnbStatus::kTight;
        out.point = to_vector(p);
        out.failing = c.id;
        out.failing_value = c.value.mid();
        return true;
      }
    }
    return false;
  };
  auto splittable = [&](const Box& box, int i) {
    const Interval& x = box.x[static_cast<size_t>(i)];
    return x.upper() - x.lower() > min_width[static_cast<size_t>(i)];
  };
  auto halves = [](const Box& box, int i) {
    const Interval& x = box.x[static_cast<size_t>(i)];
    const double mid = x.mid();
    std::pair<Box, Box> h{box, box};
    h.first.x[static_cast<size_t>(i)] = Interval(x.lower(), mid);
    h.second.x[static_cast<size_t>(i)] = Interval(mid, x.upper());
    h.first.depth = h.second.depth = box.depth + 1;
    return h;
  };
  auto emit = [&](ProofNode node) {
    if (!options.keep_tree) return;
    if (static_cast<long>(out.tree.size()) >= options.max_kept_nodes) {
      out.tree_complete = false;
      return;
    }
    out.tree.push_back(std::move(node));
  };
  out.tree_complete = options.keep_tree;
  const std::vector<int>& sides = engine.jet.sides();

  std::vector<Box> stack;
  stack.push_back(root);
  size_t next_node = 0;
  auto replay_fail = [&](const std::string& why) {
    *replay_error = "node " + std::to_string(next_node) + ": " + why;
    out.status = BnbStatus::kUndecided;
    return out;
  };
  while (!stack.empty()) {
    const Box box = stack.back();
    stack.pop_back();
    ++out.boxes;
    if (replay != nullptr) {
      if ((out.boxes & 1023) == 0) {
        if (std::chrono::steady_clock::now() > options.deadline) {
          out.status = BnbStatus::kBudget;
          return out;
        }
        if (options.progress && out.boxes % 20480 == 0) options.progress(0, m, out.boxes);
      }
      if (next_node >= replay->size()) return replay_fail("the tree ends before the box does");
      const ProofNode& node = (*replay)[next_node];
      switch (node.kind) {
        case ProofNode::kSplit: {
          if (node.dim < 0 || node.dim >= n) return replay_fail("split dimension out of range");
          const Interval& x = box.x[static_cast<size_t>(node.dim)];
          if (!(x.lower() < node.at && node.at < x.upper()))
            return replay_fail("split point outside its box");
          Box lo_half = box, hi_half = box;
          lo_half.x[static_cast<size_t>(node.dim)] = Interval(x.lower(), node.at);
          hi_half.x[static_cast<size_t>(node.dim)] = Interval(node.at, x.upper());
          stack.push_back(hi_half);
          stack.push_back(lo_half);
          break;
        }
        case ProofNode::kCases: {
          if (!engine.jet.splittable()) return replay_fail("case split on non-static rows");
          if (node.step < 0 || node.step >= m || (node.side != 1 && node.side != -1))
            return replay_fail("case split step or side out of range");
          const auto& slot = node.side < 0 ? box.cases.lower : box.cases.upper;
          if (slot[static_cast<size_t>(node.step)] >= 0)
            return replay_fail("case split on a bound already fixed");
          std::vector<int> expected;
          for (size_t k = 0; k < sides.size(); ++k)
            if (sides[k] == node.side) expected.push_back(system.rows[k]);
          if (node.rows != expected)
            return replay_fail("case split does not list every row of its side");
          std::vector<Box> children;
          for (size_t k = 0; k < sides.size(); ++k) {
            if (sides[k] != node.side) continue;
            Box child = box;
            auto& child_slot = node.side < 0 ? child.cases.lower : child.cases.upper;
            child_slot[static_cast<size_t>(node.step)] = static_cast<std::int8_t>(k);
            children.push_back(child);
          }
          for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
          break;
        }
        case ProofNode::kProved:
        case ProofNode::kPruned: {
          const Analysis a = analyse(box, true);
          if (node.kind == ProofNode::kPruned && !a.pruned)
            return replay_fail("a pruned leaf is not pruned on re-analysis");
          if (node.kind == ProofNode::kProved && !a.pruned) {
            if (!a.proved) return replay_fail("a proved leaf is not proved on re-analysis");
            out.min_margin_proved = std::min(out.min_margin_proved, a.margin);
          }
          ++out.leaves;
          break;
        }
      }
      ++next_node;
      continue;
    }
    if ((out.boxes & 1023) == 0) {
      if (std::chrono::steady_clock::now() > options.deadline || out.boxes > options.max_boxes) {
        out.status = BnbStatus::kBudget;
        out.tree.clear();
        return out;
      }
      if (options.progress && out.boxes % 20480 == 0) options.progress(0, m, out.boxes);
    }
    const Analysis a = analyse(box, true);
    if (a.pruned || a.proved) {
      ++out.leaves;
      ProofNode leaf;
      leaf.kind = a.pruned ? ProofNode::kPruned : ProofNode::kProved;
      if (a.proved) {
        leaf.margin = a.margin;
        out.min_margin_proved = std::min(out.min_margin_proved, a.margin);
        // The leaves are smallest where the width is: its corner of least linearised width
        // is a sample (the reported width is then nearly independent of where cuts fell).
        if (box_has_width) {
          Point corner = centre_of(box);
          for (int i = 0; i < n && i < box_width.dims(); ++i) {
            // A heuristic (the sample is checked at its point): the width is a min − max, so
            // its gradient is a hull whose sign is rarely certain; the midpoint's is used.
            const double g = monotone_grad(box_width, i).mid();
            const Interval& x = box.x[static_cast<size_t>(i)];
            if (g > 0.0) corner[static_cast<size_t>(i)] = x.lower();
            if (g < 0.0) corner[static_cast<size_t>(i)] = x.upper();
          }
          // The narrowest states often sit on a hypothesis' boundary (where a binding row
          // changes): when the corner is outside, try points towards the centre.
          const Point centre = centre_of(box);
          for (int tries = 0; tries < 4 && !sample_width(corner, box.cases); ++tries)
            for (int i = 0; i < n; ++i)
              corner[static_cast<size_t>(i)] =
                  0.5 * (corner[static_cast<size_t>(i)] + centre[static_cast<size_t>(i)]);
        }
      }
      emit(std::move(leaf));
      continue;
    }
    const bool have_failing = a.worst_index >= 0;
    IntervalJet failing;
    ConclusionId failing_id{ConclusionId::kIndeterminate};
    if (have_failing) {
      failing = cs[static_cast<size_t>(a.worst_index)].value;
      failing_id = cs[static_cast<size_t>(a.worst_index)].id;
    }
    const bool smooth = have_failing && failing.smooth();
    // Look for a counterexample or a tight spot: the centre, and the corner where the
    // failing conclusion's linearisation is smallest (every corner when not smooth).
    const Point centre = centre_of(box);
    if (check_point(centre, box.cases)) return out;
    if (smooth) {
      Point corner = centre;
      for (int i = 0; i < n && i < failing.dims(); ++i) {
        const Interval& g = monotone_grad(failing, i);
        if (g.lower() >= 0.0)
          corner[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)].lower();
        if (g.upper() <= 0.0)
          corner[static_cast<size_t>(i)] = box.x[static_cast<size_t>(i)].upper();
      }
      if (corner != centre && check_point(corner, box.cases)) return out;
    } else if (n <= 4) {
      for (int mask = 0; mask < (1 << n); ++mask) {
        Point corner = centre;
        for (int i = 0; i < n; ++i)
          corner[static_cast<size_t>(i)] = (mask >> i) & 1 ? box.x[static_cast<size_t>(i)].upper()
                                                           : box.x[static_cast<size_t>(i)].lower();
        if (check_point(corner, box.cases)) return out;
      }
    }
    // Case split on the binding row where the bound of the admissible interval is a kink.
    if (a.undecided_step >= 0) {
      ProofNode node;
      node.kind = ProofNode::kCases;
      node.step = a.undecided_step;
      node.side = a.undecided_side;
      std::vector<Box> children;
      for (size_t k = 0; k < sides.size(); ++k) {
        if (sides[k] != node.side) continue;
        node.rows.push_back(system.rows[k]);
        Box child = box;
        child.depth = box.depth + 1;
        auto& slot = node.side < 0 ? child.cases.lower : child.cases.upper;
        slot[static_cast<size_t>(node.step)] = static_cast<std::int8_t>(k);
        children.push_back(child);
      }
      emit(std::move(node));
      for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
      continue;
    }
    // Bisect: where the bound of the failing conclusion loses most (split_gradient); when it
    // is not smooth, the dimension whose halving improves its worst lower bound most.
    int split = -1;
    double best = -kInf;
    if (smooth) {
      const std::array<Interval, kMaxJetDims> variation = split_gradient(box, failing_id, failing);
      for (int i = 0; i < n; ++i) {
        if (!splittable(box, i)) continue;
        const Interval& x = box.x[static_cast<size_t>(i)];
        const Interval& g = variation[static_cast<size_t>(i)];
        if (i >= num_state) {
          // Never cut a θ in which the failing conclusion is monotone: the monotonicity test
          // reduces it to a face (u = L or u = U) exactly.
          const Interval& gm = monotone_grad(failing, i);
          if (gm.lower() >= 0.0 || gm.upper() <= 0.0) continue;
        }
        const double score =
            std::max(std::fabs(g.lower()), std::fabs(g.upper())) * (x.upper() - x.lower());
        if (score > best) {
          best = score;
          split = i;
        }
      }
      if (best <= 0.0) split = -1;
    }
    if (split < 0) {
      best = -kInf;
      double state_rel = 0.0;  // largest relative width of a splittable state dimension
      for (int i = 0; i < num_state; ++i)
        if (splittable(box, i))
          state_rel = std::max(state_rel, box.x[static_cast<size_t>(i)].width() /
                                              root.x[static_cast<size_t>(i)].width());
      for (int i = 0; i < n; ++i) {
        if (!splittable(box, i)) continue;
        // Without gradient information, cut the state first: the controls θ are reduced to
        // faces by the monotonicity test wherever the conclusions are monotone in u.
        if (i >= num_state && state_rel * 1024.0 >= box.x[static_cast<size_t>(i)].width()) continue;
        const auto [lo_half, hi_half] = halves(box, i);
        const Analysis al = analyse(lo_half, false);
        const Analysis ah = analyse(hi_half, false);
        // The score is the sum of the halves' deficits (a settled half counts 0, one that
        // could not be bounded −1e300): a cut that settles one half beats one that improves
        // both a little, which at a kink no cut of that dimension removes repeats for ever.
        const auto deficit = [](const Analysis& h) {
          if (h.pruned || h.proved) return 0.0;
          return std::isfinite(h.worst) ? std::min(h.worst, 0.0) : -1e300;
        };
        const double w0 = root.x[static_cast<size_t>(i)].width();
        const double score =
            deficit(al) + deficit(ah) + 1e-12 * (box.x[static_cast<size_t>(i)].width() / w0);
        if (score > best) {
          best = score;
          split = i;
        }
      }
    }
    if (split < 0) {
      // At the resolution limit: zero within resolution is tight, anything else undecided.
      out.point = to_vector(centre);
      out.failing = failing_id;
      out.failing_value = a.worst;
      out.status = a.worst >= -1e-9 ? BnbStatus::kTight : BnbStatus::kUndecided;
      out.tree.clear();
      return out;
    }
    auto [lo_half, hi_half] = halves(box, split);
    ProofNode node;
    node.kind = ProofNode::kSplit;
    node.dim = split;
    node.at = lo_half.x[static_cast<size_t>(split)].upper();
    emit(std::move(node));
    stack.push_back(hi_half);
    stack.push_back(lo_half);
  }
  if (replay != nullptr && next_node != replay->size())
    return replay_fail("the tree has nodes beyond the box");
  out.status = BnbStatus::kProved;
  if (!std::isfinite(out.min_width_sampled)) out.min_width_sampled = out.min_margin_proved;
  return out;
}

// The admissible-interval width at σ_m of a point of an obligation's box, or +∞ when some
// hypothesis is not certain there.
double SampledWidthAt(const constraints::ConstraintSet& set, const JointSystem& system, int m,
                      const std::vector<double>& point) {
  Engine engine(set, system, m);
  if (engine.n > kMaxJetDims || static_cast<int>(point.size()) != engine.n) return kInf;
  Point p{};
  std::copy(point.begin(), point.end(), p.begin());
  engine.RunPoint(p, Cases());
  const PathEvaluator<Interval>& pt = engine.point;
  if (!pt.certain || pt.pruned || pt.indeterminate || !pt.has_width) return kInf;
  return pt.width.mid();
}

}  // namespace

BnbOutcome ProveObligation(const constraints::ConstraintSet& set, const JointSystem& system,
                           const std::array<Interval, kNumStateDims>& x0, int m,
                           const InductionOptions& options) {
  if (options.cache == nullptr) return RunObligation(set, system, x0, m, options, nullptr, nullptr);
  const std::string key = ObligationKey(set, system, x0, m);
  bool owner = false;
  if (const auto shared = options.cache->Claim(key, &owner)) {
    std::vector<ProofNode> tree = RemapTreeRows(shared->tree, shared->rows, system.rows);
    std::string error;
    BnbOutcome out = RunObligation(set, system, x0, m, options, &tree, &error);
    if (out.status == BnbStatus::kProved) {
      // The replay samples no point: the width at the other joint's narrowest point, when
      // every hypothesis holds there for this joint too, is this joint's sampled width.
      if (!shared->min_width_point.empty()) {
        const double w = SampledWidthAt(set, system, m, shared->min_width_point);
        if (std::isfinite(w)) {
          out.min_width_sampled = w;
          out.min_width_point = shared->min_width_point;
        }
      }
      out.tree_complete = options.keep_tree;
      if (options.keep_tree) out.tree = std::move(tree);
      return out;
    }
    // Not a proof for this joint (the key matched, the rows did not): search as usual.
  }
  // The owner keeps its tree for the others, and publishes whatever happens.
  struct Publisher {
    ProofCache* cache;
    const std::string* key;
    std::shared_ptr<const ProofCache::Proof> proof;
    ~Publisher() {
      if (cache != nullptr) cache->Publish(*key, std::move(proof));
    }
  } publisher{owner ? options.cache : nullptr, &key, nullptr};
  InductionOptions search = options;
  search.keep_tree = options.keep_tree || owner;
  BnbOutcome out = RunObligation(set, system, x0, m, search, nullptr, nullptr);
  if (owner && out.status == BnbStatus::kProved && out.tree_complete)
    publisher.proof = std::make_shared<const ProofCache::Proof>(
        ProofCache::Proof{out.tree, system.rows, out.min_width_point});
  if (!options.keep_tree) {
    out.tree = {};
    out.tree_complete = false;
  }
  return out;
}

TreeCheck CheckProofTree(const constraints::ConstraintSet& set, const JointSystem& system,
                         const std::array<Interval, kNumStateDims>& x0, int m,
                         const std::vector<ProofNode>& tree) {
  TreeCheck check;
  InductionOptions options;
  options.keep_tree = false;
  const BnbOutcome out = RunObligation(set, system, x0, m, options, &tree, &check.error);
  check.ok = out.status == BnbStatus::kProved;
  if (!check.ok && check.error.empty()) check.error = BnbStatusName(out.status);
  check.leaves = out.leaves;
  check.min_margin = out.min_margin_proved;
  return check;
}

namespace {

// The verdict of a base obligation that was not proved.
void SetBaseFailure(const constraints::ConstraintSet& set, int m_base, BnbOutcome base,
                    InductionResult* result) {
  result->failure_in_base = true;
  if (base.status == BnbStatus::kCounterexample &&
      base.failing.kind != ConclusionId::kDomainLower &&
      base.failing.kind != ConclusionId::kDomainUpper) {
    result->status = InductionStatus::kBaseViolation;
    result->reason = "a state reachable in " + std::to_string(m_base) +
                     " steps from the initial set has an empty admissible set";
  } else if (base.status == BnbStatus::kCounterexample) {
    result->status = InductionStatus::kInconclusive;
    result->reason = "a state reachable in " + std::to_string(m_base) +
                     " steps from the initial set leaves the e-state limits (" +
                     DescribeConclusion(set, base.failing) + " fails)";
  } else if (base.status == BnbStatus::kTight) {
    result->status = InductionStatus::kTight;
    result->reason = "tight: margin 0 within rounding (" + DescribeConclusion(set, base.failing) +
                     ") on a state reachable from the initial set";
  } else {
    result->status = InductionStatus::kInconclusive;
    result->reason = std::string("base case ") + BnbStatusName(base.status);
  }
  result->last_failure = std::move(base);
}

// The complete bounded check after an induction that did not prove the set: base
// obligations from the one after the last proved, up to options.bounded_steps (and the
// jet's dimensions). Only a real violation changes the verdict; a tight, undecided or
// budget-limited depth ends the check and keeps the induction's reason.
void ExtendBoundedCheck(const constraints::ConstraintSet& set, const JointSystem& system,
                        const JointInitialBox& initial, const InductionOptions& options,
                        InductionResult* result) {
  const int deepest = std::min(options.bounded_steps, kMaxJetDims - system.num_tracked());
  for (int m = result->bounded_steps + 1; m >= 1 && m <= deepest; ++m) {
    InductionOptions base_options = options;
    base_options.progress = options.progress
                                ? std::function<void(int, int, long)>(
                                      [&](int, int step, long b) { options.progress(0, step, b); })
                                : nullptr;
    BnbOutcome base = ProveObligation(set, system, initial.box, m, base_options);
    result->total_boxes += base.boxes;
    if (base.status == BnbStatus::kProved) {
      result->bounded_steps = m;
      continue;
    }
    if (base.status == BnbStatus::kCounterexample &&
        base.failing.kind != ConclusionId::kDomainLower &&
        base.failing.kind != ConclusionId::kDomainUpper)
      SetBaseFailure(set, m, std::move(base), result);
    return;
  }
}

}  // namespace

InductionResult ProveJointCompatibility(const constraints::ConstraintSet& set,
                                        const JointSystem& system, const JointInitialBox& initial,
                                        const InductionOptions& options) {
  InductionResult result;
  if (!system.HasFiniteDomain()) {
    result.status = InductionStatus::kInconclusive;
    result.reason = "a tracked state dimension of joint " + system.joint_name +
                    " has no finite limit, so the domain D is unbounded";
    return result;
  }
  const int max_k = std::min(options.max_k, kMaxJetDims - system.num_tracked());
  // Proved base obligations m = 0, 1, …: the one of iteration k is m = k − 1; the earlier
  // ones were proved by the earlier iterations.
  std::vector<BnbOutcome> bases;
  for (int k = 1; k <= max_k; ++k) {
    result.k = k;
    // Base: Q on every state reachable in fewer than k steps from the initial set.
    const int m_base = k - 1;
    InductionOptions base_options = options;
    base_options.progress = options.progress
                                ? std::function<void(int, int, long)>(
                                      [&](int, int m, long b) { options.progress(k, m, b); })
                                : nullptr;
    BnbOutcome base = ProveObligation(set, system, initial.box, m_base, base_options);
    result.total_boxes += base.boxes;
    if (base.status != BnbStatus::kProved) {
      SetBaseFailure(set, m_base, std::move(base), &result);
      return result;
    }
    result.bounded_steps = m_base;
    bases.push_back(std::move(base));
    InductionOptions step_options = options;
    step_options.progress = base_options.progress;
    BnbOutcome step = ProveObligation(set, system, system.domain, k, step_options);
    result.total_boxes += step.boxes;
    if (step.status == BnbStatus::kProved) {
      result.status = InductionStatus::kProved;
      result.step = std::move(step);
      result.base = std::move(bases);
      return result;
    }
    result.last_failure = step;
    result.failure_in_base = false;
    if (step.status == BnbStatus::kCounterexample) {
      result.status = InductionStatus::kNotInductive;
      result.reason = "counterexample to induction at k = " + std::to_string(k) + " (" +
                      DescribeConclusion(set, step.failing) + " fails)";
      continue;
    }
    if (step.status == BnbStatus::kTight) {
      result.status = InductionStatus::kTight;
      result.reason = "tight: margin 0 within rounding (" + DescribeConclusion(set, step.failing) +
                      " is 0 at a state of the induction step)";
    } else if (step.status == BnbStatus::kBudget) {
      result.status = InductionStatus::kInconclusive;
      result.reason =
          "time or box budget exhausted in the induction step at k = " + std::to_string(k);
    } else {
      result.status = InductionStatus::kInconclusive;
      result.reason = "undecided box at the resolution limit in the induction step at k = " +
                      std::to_string(k) + " (" + DescribeConclusion(set, step.failing) + ")";
    }
    break;
  }
  ExtendBoundedCheck(set, system, initial, options, &result);
  return result;
}

std::array<double, kNumStateDims> StartOfPoint(const JointSystem& system,
                                               const std::vector<double>& point,
                                               const std::array<double, kNumStateDims>& untracked) {
  std::array<double, kNumStateDims> s = untracked;
  size_t v = 0;
  for (int d = 0; d < kNumStateDims; ++d)
    if (system.tracked[static_cast<size_t>(d)] && v < point.size())
      s[static_cast<size_t>(d)] = point[v++];
  return s;
}

PointPath PathOfPoint(const constraints::ConstraintSet& set, const JointSystem& system, int m,
                      const std::vector<double>& point) {
  PointPath path;
  JointRowEvaluator<double> rows(set, system);
  std::array<double, kNumStateDims> s = StartOfPoint(system, point);
  const auto v = static_cast<size_t>(system.num_tracked());
  path.states.push_back(s);
  for (int i = 0; i < m; ++i) {
    const AdmissibleInterval ai = PointAdmissibleInterval(system, rows.Evaluate(s));
    const double theta = point[v + static_cast<size_t>(i)];
    const double w = ai.upper - ai.lower;
    const double u = ai.lower + theta * (i + 1 < m ? std::fmax(w, 0.0) : w);
    path.controls.push_back(u);
    s = Step(s, u, system.dt);
    path.states.push_back(s);
  }
  return path;
}

}  // namespace ccert::reachability
