// The decoupled joint problem of one joint (DESIGN.md §3.2): the control rows that read only
// this joint's q, q̇, q̈ and bound only its u, the state dimensions they read, the domain box
// D from the e-state limits, the exact-execution step, and the admissible interval [L, U]
// evaluated for any scalar (double, Interval, IntervalJet). Depends on constraints/ and
// reachability/interval*.h only.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "constraints/estate_schema.h"
#include "reachability/interval.h"

namespace ccert::reachability {

/// State dimensions of a joint: position q [rad], velocity q̇ [rad/s], acceleration q̈
/// [rad/s²].
enum class StateDim { kQ = 0, kQd = 1, kQdd = 2 };
inline constexpr int kNumStateDims = 3;
/// "q", "qd", "qdd".
const char* StateDimName(int dim);

/// One joint's decoupled problem.
struct JointSystem {
  int joint = -1;
  std::string joint_name;
  double dt = 0.0;  // δt [s]
  /// Indices into ConstraintSet::rows() of the rows this joint's analysis owns.
  std::vector<int> rows;
  /// Which of q, q̇, q̈ the analysis tracks: those the rows read, plus q̇ when q̈ is read
  /// (q̈(k+1) = (u − q̇(k))/δt needs it).
  std::array<bool, kNumStateDims> tracked{false, false, false};
  /// The e-state limits per dimension (±∞ when absent).
  std::array<double, kNumStateDims> limit_lower{}, limit_upper{};
  /// The domain D per dimension: the limits widened by kDomainSlack of their range, so that
  /// an invariant reached with equality (q̇(k+1) = q̇_M under F_V) is proved with a margin.
  std::array<Interval, kNumStateDims> domain;
  int num_tracked() const;
  /// True when every tracked dimension has a finite domain.
  bool HasFiniteDomain() const;
};

/// Relative widening of D beyond the e-state limits. Any widening is sound (Q is proved
/// invariant on D); too little costs boxes: at a position limit the braking bound F_P' has a
/// square-root singularity (no mean-value form), so "q(k+1) ≤ q_M + slack" is decided by the
/// natural extension on boxes whose width shrinks with the slack squared. Measured on case
/// study 2 with F_P': 1e-9 hits the resolution limit, 3e-9 needs 72k boxes, 1e-7 45k.
inline constexpr double kDomainSlack = 1e-7;

/// A row of the constraint set left out of every joint analysis, with the reason.
struct CoupledRow {
  int row = -1;
  std::string reason;  // "couples joints 0 and 2", "reads geometry"
};

struct JointExtraction {
  std::vector<JointSystem> joints;  // one per active joint, in order
  std::vector<CoupledRow> coupled;
};

/// Splits the control rows of `set` into per-joint problems: a row belongs to joint j when
/// every joint whose u it bounds and every joint whose state it reads is j and it reads no
/// geometry; a row reading no state and bounding no u belongs to every joint. Every other
/// row is coupled. Exact (structural, from the compiled programs).
JointExtraction ExtractJointSystems(const constraints::ConstraintSet& set,
                                    const constraints::EStateSchema& schema);

/// Bit mask (1 << StateDim) of the state dimensions the programs of control row `row`
/// read (bound, guard, coefficients, min_over bodies).
int RowReadDims(const constraints::ConstraintSet& set, int row);

/// The exact-execution step (paper's model): q' = q + u δt, q̇' = u, q̈' = (u − q̇)/δt.
template <typename T>
std::array<T, kNumStateDims> Step(const std::array<T, kNumStateDims>& s, const T& u, double dt) {
  return {s[0] + u * T(dt), u, (u - s[1]) / T(dt)};
}

/// a(σ), b(σ) and the guard of one joint row at σ.
template <typename T>
struct JointRowValue {
  constraints::Truth active = constraints::Truth::kTrue;
  T a{}, b{};
};

/// Evaluates the joint's rows at a state of the joint. Workspace per scalar type; the
/// evaluation does not allocate after construction.
template <typename T>
class JointRowEvaluator {
 public:
  JointRowEvaluator(const constraints::ConstraintSet& set, const JointSystem& system)
      : set_(&set), system_(&system) {
    const size_t n = static_cast<size_t>(set.num_joints());
    q_.assign(n, T(0.0));
    qd_.assign(n, T(0.0));
    qdd_.assign(n, T(0.0));
    values_.resize(system.rows.size());
  }

  /// Rows at σ = (q, q̇, q̈) of the joint (other joints read as 0: no row of the joint reads
  /// them). For a set-valued T every entry encloses its values over the box.
  const std::vector<JointRowValue<T>>& Evaluate(const std::array<T, kNumStateDims>& s) {
    const size_t j = static_cast<size_t>(system_->joint);
    q_[j] = s[0];
    qd_[j] = s[1];
    qdd_[j] = s[2];
    constraints::EStateView<T> view{q_, qd_, qdd_, {}, {}};
    const constraints::ProgramStore& store = set_->store();
    for (size_t k = 0; k < system_->rows.size(); ++k) {
      const int r = system_->rows[k];
      const constraints::RowProgram& p = set_->row_programs()[static_cast<size_t>(r)];
      JointRowValue<T>& v = values_[k];
      v.active = constraints::Truth::kTrue;
      if (p.guard.size > 0)
        v.active = constraints::IsNonPositive(constraints::Evaluate(store, p.guard, view));
      v.a = T(0.0);
      if (v.active == constraints::Truth::kFalse) continue;
      for (int c = p.coefficient_begin; c < p.coefficient_end; ++c) {
        const constraints::RowCoefficient& co = set_->coefficients()[static_cast<size_t>(c)];
        if (co.joint != system_->joint) continue;
        v.a = co.is_constant ? T(co.value) : constraints::Evaluate(store, co.program, view);
      }
      v.b = constraints::Evaluate(store, p.b, view);
    }
    return values_;
  }

 private:
  const constraints::ConstraintSet* set_;
  const JointSystem* system_;
  std::vector<T> q_, qd_, qdd_;
  std::vector<JointRowValue<T>> values_;
};

/// The admissible interval of a joint at one point state, in double precision.
struct AdmissibleInterval {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double lower = -kInf, upper = kInf;  // [rad/s]
  int lower_row = -1, upper_row = -1;  // binding rows (ConstraintSet row index), -1: none
  /// A row with a = 0 and b < 0 (holds for no u), or -1.
  int violated_constant_row = -1;
  bool empty() const { return violated_constant_row >= 0 || lower > upper; }
  double width() const { return upper - lower; }
};

/// [L(σ), U(σ)] from row values at a point (double evaluation; a = 0 rows are checked).
AdmissibleInterval PointAdmissibleInterval(const JointSystem& system,
                                           const std::vector<JointRowValue<double>>& rows);

}  // namespace ccert::reachability
