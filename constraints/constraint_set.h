// A compiled constraint set: every control constraint F lowered to rows a(σ)·u ≤ b(σ) of
// J_C u ≤ b, every e-state constraint f to a test g(σ) ≤ 0, each with its name, joint or
// pair, side and source location. CompileConstraints is the one entry point from the case
// file's ConstraintSpecs (built-ins and user expressions take the same path); lowering and
// evaluation are templates over the scalar type (double, Interval, ceres::Jet) that never
// allocate. Standard library and model/diagnostics only.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "constraints/constraint_spec.h"
#include "constraints/estate_schema.h"
#include "constraints/expression.h"
#include "model/diagnostics.h"

namespace ccert::constraints {

/// Which inequality of a constraint instance a row is. Built-ins with a lower and an upper
/// bound (F_P, F_V, …) give two rows; a user expression gives one (kSingle).
enum class RowSide { kSingle, kUpper, kLower };

/// Returns "single", "upper" or "lower".
const char* RowSideName(RowSide side);

/// Where a compiled row (or e-state check) comes from, for reports and `ccert lint`.
struct RowInfo {
  int spec_index = -1;      // index in the spec vector it was compiled from
  std::string name;         // display name: ConstraintSpec::name, or the built-in's name
  std::string builtin;      // e.g. "F_P'"; empty for a user expression
  std::string equation;     // paper equation(s), e.g. "26–29"; empty for user expressions
  std::string description;  // one line; empty for user expressions
  RowSide side = RowSide::kSingle;
  int joint = -1;                 // joint of a `for_each: joint` instance, else -1
  int pair = -1;                  // pair of a `for_each: pair` instance, else -1
  std::string label;              // e.g. "F_P'(j2, upper)", "F_O(link6, wheel)", "my_limit"
  model::SourceLocation where;    // the spec's entry in the case file
  std::string expanded;           // the inequality with every index resolved, e.g.
                                  // "u[2] <= (q_max[2] - q[2]) / dt"
  std::string guard;              // the expanded `when` guard, empty when none
  std::vector<int> u_joints;      // joints whose coefficient a_i is not identically 0
  std::vector<int> state_joints;  // joints whose q, q̇ or q̈ the row reads
  bool reads_geometry = false;    // reads a distance or a J_AB entry
};

/// A non-zero coefficient a_joint(σ) of a control row: a constant or a program.
struct RowCoefficient {
  int joint = 0;
  bool is_constant = true;
  double value = 0.0;  // when is_constant
  ProgramRef program;  // otherwise
};

/// The programs of one control row (or one e-state check: no coefficients, b is g).
struct RowProgram {
  ProgramRef b;      // control row: b(σ); e-state check: g(σ) (satisfied iff g ≤ 0)
  ProgramRef guard;  // size 0 when there is no guard; else h(σ), active iff h ≤ 0
  int coefficient_begin = 0, coefficient_end = 0;  // into ConstraintSet::coefficients()
};

/// Control rows a u ≤ b at one σ, in a workspace allocated once by MakeControlRows.
/// a is dense, row-major (num_rows × num_joints); entries outside a row's coefficient
/// pattern are 0 and are never written by LowerControlConstraints.
template <typename T>
struct ControlRows {
  int num_joints = 0;
  std::vector<T> a;
  std::vector<T> b;
  /// kFalse: the guard does not hold, the row is inactive (a = 0, b = +∞); kUnknown: a
  /// set-valued σ where the guard may or may not hold (a, b are those of the active row).
  std::vector<Truth> active;
  int num_rows() const { return static_cast<int>(b.size()); }
};

/// Values of the e-state checks g(σ) ≤ 0 at one σ.
template <typename T>
struct EStateValues {
  std::vector<T> value;          // g(σ): satisfied iff ≤ 0 [unit of the constraint]
  std::vector<Truth> satisfied;  // kTrue when inactive (guard false)
  std::vector<Truth> active;
};

class ConstraintSet {
 public:
  ConstraintSet();
  ~ConstraintSet();
  ConstraintSet(const ConstraintSet&);
  ConstraintSet& operator=(const ConstraintSet&);
  ConstraintSet(ConstraintSet&&) noexcept;
  ConstraintSet& operator=(ConstraintSet&&) noexcept;

  int num_joints() const { return num_joints_; }
  int num_pairs() const { return num_pairs_; }
  int num_rows() const { return static_cast<int>(row_programs_.size()); }
  int num_checks() const { return static_cast<int>(check_programs_.size()); }
  const std::vector<RowInfo>& rows() const { return rows_; }
  const std::vector<RowInfo>& checks() const { return checks_; }

  const ProgramStore& store() const { return store_; }
  const std::vector<RowProgram>& row_programs() const { return row_programs_; }
  const std::vector<RowProgram>& check_programs() const { return check_programs_; }
  const std::vector<RowCoefficient>& coefficients() const { return coefficients_; }

  /// g(σ, u) = lhs − rhs of control row `row` (oriented so that the row holds iff g ≤ 0),
  /// by walking the bound expression tree as written (before differentiation and lowering):
  /// the reference the lowered row a·u − b must equal. `active` is the guard's value.
  struct DirectValue {
    double residual = 0.0;
    bool active = true;
  };
  DirectValue EvaluateRowDirect(int row, const EStateView<double>& sigma,
                                std::span<const double> u) const;
  /// g(σ) of e-state check `check` by walking its tree.
  DirectValue EvaluateCheckDirect(int check, const EStateView<double>& sigma) const;

  /// One block per row and check: location, label, equation and description, expanded text
  /// and guard, for `ccert lint`. Deterministic.
  std::string Describe() const;

 private:
  friend model::LoadResult<ConstraintSet> CompileConstraints(const EStateSchema&,
                                                             const std::vector<ConstraintSpec>&,
                                                             const std::vector<ConstraintSpec>&);
  struct Trees;  // bound expression trees, for direct evaluation
  int num_joints_ = 0;
  int num_pairs_ = 0;
  std::vector<RowInfo> rows_, checks_;
  ProgramStore store_;
  std::vector<RowProgram> row_programs_, check_programs_;
  std::vector<RowCoefficient> coefficients_;
  std::unique_ptr<Trees> trees_;
};

/// Compiles the case's constraints against `schema`: parses each user expression (or the
/// built-in's prelude text), binds names (limits, dt, params, joints, links, obstacles),
/// expands `for_each`, folds constants, checks that control constraints are affine in u and
/// e-state constraints do not read u, and derives a(σ), b(σ) symbolically. Every problem is
/// a diagnostic `FILE:LINE:COL: error: …` with the caret under the offending sub-expression;
/// all are collected. The value is set only when there is no error. Never throws.
model::LoadResult<ConstraintSet> CompileConstraints(
    const EStateSchema& schema, const std::vector<ConstraintSpec>& control_constraints,
    const std::vector<ConstraintSpec>& estate_constraints);

/// Allocates the rows workspace for `set` (every entry 0, every row active).
template <typename T>
ControlRows<T> MakeControlRows(const ConstraintSet& set) {
  ControlRows<T> rows;
  rows.num_joints = set.num_joints();
  rows.a.assign(static_cast<size_t>(set.num_rows()) * static_cast<size_t>(set.num_joints()),
                T(0.0));
  rows.b.assign(static_cast<size_t>(set.num_rows()), T(0.0));
  rows.active.assign(static_cast<size_t>(set.num_rows()), Truth::kTrue);
  return rows;
}

template <typename T>
EStateValues<T> MakeEStateValues(const ConstraintSet& set) {
  EStateValues<T> values;
  values.value.assign(static_cast<size_t>(set.num_checks()), T(0.0));
  values.satisfied.assign(static_cast<size_t>(set.num_checks()), Truth::kTrue);
  values.active.assign(static_cast<size_t>(set.num_checks()), Truth::kTrue);
  return values;
}

/// Whether h ≤ 0 holds: for a point scalar kTrue/kFalse, for a SetScalar kUnknown when the
/// set straddles 0.
template <typename T>
Truth IsNonPositive(const T& h) {
  if constexpr (SetScalar<T>) {
    if (h.upper() <= 0.0) return Truth::kTrue;
    if (h.lower() > 0.0) return Truth::kFalse;
    return Truth::kUnknown;
  } else {
    return PointValue(h) <= 0.0 ? Truth::kTrue : Truth::kFalse;
  }
}

/// Fills `rows` (from MakeControlRows(set)) with a(σ), b(σ) of every control row at σ.
/// For a SetScalar σ (a box), every entry encloses its value over the box. Does not
/// allocate. Precondition: σ has set.num_joints() joints and set.num_pairs() pairs.
template <typename T>
void LowerControlConstraints(const ConstraintSet& set, const EStateView<T>& sigma,
                             ControlRows<T>* rows) {
  const ProgramStore& store = set.store();
  const auto& programs = set.row_programs();
  const auto& coefficients = set.coefficients();
  const size_t n = static_cast<size_t>(set.num_joints());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t r = 0; r < programs.size(); ++r) {
    const RowProgram& p = programs[r];
    Truth active = Truth::kTrue;
    if (p.guard.size > 0) active = IsNonPositive(Evaluate(store, p.guard, sigma));
    rows->active[r] = active;
    T* a = rows->a.data() + r * n;
    if (active == Truth::kFalse) {
      for (int c = p.coefficient_begin; c < p.coefficient_end; ++c)
        a[coefficients[static_cast<size_t>(c)].joint] = T(0.0);
      rows->b[r] = T(kInf);
      continue;
    }
    for (int c = p.coefficient_begin; c < p.coefficient_end; ++c) {
      const RowCoefficient& k = coefficients[static_cast<size_t>(c)];
      a[k.joint] = k.is_constant ? T(k.value) : Evaluate(store, k.program, sigma);
    }
    rows->b[r] = Evaluate(store, p.b, sigma);
  }
}

/// Fills `values` (from MakeEStateValues(set)) with g(σ) of every e-state check. Does not
/// allocate. Same soundness as LowerControlConstraints.
template <typename T>
void EvaluateEStateConstraints(const ConstraintSet& set, const EStateView<T>& sigma,
                               EStateValues<T>* values) {
  const ProgramStore& store = set.store();
  const auto& programs = set.check_programs();
  for (size_t r = 0; r < programs.size(); ++r) {
    const RowProgram& p = programs[r];
    Truth active = Truth::kTrue;
    if (p.guard.size > 0) active = IsNonPositive(Evaluate(store, p.guard, sigma));
    values->active[r] = active;
    values->value[r] = Evaluate(store, p.b, sigma);
    if (active == Truth::kFalse) {
      values->satisfied[r] = Truth::kTrue;
    } else {
      const Truth s = IsNonPositive(values->value[r]);
      values->satisfied[r] =
          (active == Truth::kUnknown && s == Truth::kFalse) ? Truth::kUnknown : s;
    }
  }
}

}  // namespace ccert::constraints
