// Dense strictly convex QP of the reference online controller (eq 2–3): a dual active-set
// solver (Goldfarb–Idnani 1983) on a workspace allocated once, so that the control step never
// allocates. Depends on Eigen only (no constraints/ or model/ type is needed here); no other
// third-party type may appear in this header.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

namespace ccert::controller {

/// Outcome of QpSolver::Solve.
enum class QpStatus {
  kOptimal,              // u is the minimiser (within the tolerances of QpSettings)
  kInfeasible,           // the rows admit no u: the admissible set C_A is empty
  kIterationLimit,       // QpSettings::max_iterations reached (cycling or bad conditioning)
  kNotPositiveDefinite,  // the Cholesky factorisation of H failed (H not positive definite)
  kBadInput,             // sizes do not match each other or the workspace, or NaN/∞ input
};

/// Name of a status for logs and reports ("optimal", "infeasible", …).
const char* ToString(QpStatus status);

/// Tolerances of QpSolver. Rows are normalised internally (â_i = a_i/‖a_i‖₂, b̂_i =
/// b_i/‖a_i‖₂), so both tolerances are relative, independent of how a row is scaled.
struct QpSettings {
  /// A row counts as violated when â_i·u − b̂_i > feasibility_tolerance · (|b̂_i| + ‖u‖₂), i.e.
  /// relative to the size of the terms the rounding of â_i·u − b̂_i comes from. The returned u
  /// satisfies every row up to this (and the rounding of the last step).
  double feasibility_tolerance = 1e-11;
  /// The entering row is treated as linearly dependent on the active rows (no primal step)
  /// when the part of L⁻¹â_p orthogonal to the active rows' L⁻¹â is at most this fraction
  /// of ‖L⁻¹â_p‖ (H = L Lᵀ): the sine of the angle in the metric of H.
  double dependence_tolerance = 1e-10;
  /// Additions plus removals of active rows before kIterationLimit; 0 means
  /// 50 + 10 (n + m) for n variables and m rows.
  int max_iterations = 0;
};

/// Builds the objective of eq 2 in the solver's form: minimising ‖ẋ_des − J_T u‖² + ε‖u‖² is
/// minimising ½uᵀHu + gᵀu with H = J_TᵀJ_T + εI and g = −J_Tᵀẋ_des (the objective halved; same
/// minimiser). ε > 0 [unit of J_T squared, e.g. m²/rad²] makes H positive definite where J_T
/// is rank deficient (a task of fewer than n dimensions, a singular configuration) and picks,
/// among controls equally good for the task, the one of least ‖u‖; ε = 1e-6 moves the
/// optimum by about ε/σ_min² relative to the unregularised one. H must be n × n and g of n
/// entries (n = J_T.cols()), preallocated; no allocation.
void TaskObjective(const Eigen::Ref<const Eigen::MatrixXd>& task_jacobian,
                   const Eigen::Ref<const Eigen::VectorXd>& desired_task_velocity,
                   double regularisation, Eigen::Ref<Eigen::MatrixXd> hessian,
                   Eigen::Ref<Eigen::VectorXd> gradient) noexcept;

/// Workspace and solver of min ½uᵀHu + gᵀu s.t. A u ≤ b, for up to max_variables variables and
/// max_rows rows. One solver per thread; every Solve overwrites the previous results.
///
/// Dual active-set method of Goldfarb and Idnani: starts at the unconstrained minimum
/// −H⁻¹g, repeatedly adds the most violated row (violation measured on the normalised row)
/// and steps in primal and dual space, dropping active rows whose multiplier would become
/// negative; the products J = L⁻ᵀQ and R of the active rows' factorisation are kept up to
/// date by Givens rotations. Every iterate is dual feasible, so the first row that cannot be
/// satisfied without losing dual feasibility proves infeasibility (up to the tolerances).
///
/// Soundness: double precision, not a proof. The feasibility verdict can be wrong when C_A is
/// empty, or non-empty, by less than about feasibility_tolerance (relative): a set empty by
/// rounding (1e-16) is solved as feasible. The analyzer's exact LP decides such sets.
/// Accuracy (tests/controller/qp_solver_test.cc, against CGAL's exact QP on 2400 random
/// problems, n ≤ 7, m ≤ 40, cond(H) up to 1e10, degenerate and infeasible ones included):
/// objective within 1e-14 relative, the same feasibility verdict and, away from
/// degeneracy, the same active set in every case.
class QpSolver {
 public:
  /// Allocates the workspace. Throws std::invalid_argument unless max_variables ≥ 1,
  /// max_rows ≥ 0 and the settings' tolerances are in [0, 1) and max_iterations ≥ 0.
  QpSolver(int max_variables, int max_rows, QpSettings settings = {});

  int max_variables() const { return max_n_; }
  int max_rows() const { return max_m_; }
  const QpSettings& settings() const { return settings_; }

  /// Solves min ½uᵀHu + gᵀu s.t. A u ≤ b and writes the minimiser to u.
  /// H (n × n) must be symmetric positive definite; only its lower triangle is read, and a
  /// Cholesky pivot below 1e-14 of its diagonal entry (a condition number beyond ~1e14) is
  /// kNotPositiveDefinite. g has n entries, A is m × n, b has m entries, u has n entries,
  /// 1 ≤ n ≤ max_variables, m ≤ max_rows (A may have 0 rows). Entries of b may be +∞ (the row is
  /// ignored) or −∞ (infeasible); every other entry must be finite. A row of A that is exactly 0 is
  /// ignored when b_i ≥ 0 and makes the problem kInfeasible when b_i < 0.
  /// Pass column-major matrices with unit inner stride (Eigen::MatrixXd or its blocks):
  /// anything else makes Eigen::Ref copy, which allocates.
  /// Never throws and never allocates. u receives the minimiser for kOptimal and the last
  /// iterate for kInfeasible and kIterationLimit; it is untouched for kBadInput and
  /// kNotPositiveDefinite.
  QpStatus Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                 const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b,
                 Eigen::Ref<Eigen::VectorXd> u) noexcept;

  /// Results of the last Solve.
  QpStatus status() const { return status_; }
  /// ½uᵀHu + gᵀu at the returned u (kOptimal only; NaN otherwise).
  double objective() const { return objective_; }
  /// Additions plus removals of active rows.
  int iterations() const { return iterations_; }
  /// Row indices (into A) of the active set at the solution, in the order they entered.
  /// With kInfeasible, the active rows when the entering row was found infeasible, which
  /// together with infeasible_row() form an infeasible subset.
  std::span<const int> active_set() const {
    return {active_.data(), static_cast<size_t>(num_active_)};
  }
  /// Lagrange multiplier λ_i ≥ 0 of each active row, in the order of active_set(), for the
  /// rows as given (not normalised): Hu + g + Σ λ_i a_i = 0.
  std::span<const double> multipliers() const {
    return {multipliers_.data(), static_cast<size_t>(num_active_)};
  }
  /// With kInfeasible, the row that could not be added (−1 otherwise).
  int infeasible_row() const { return infeasible_row_; }

 private:
  enum RowState : char { kInactive, kActive, kIgnored };

  QpStatus Run(const Eigen::Ref<const Eigen::MatrixXd>& H,
               const Eigen::Ref<const Eigen::VectorXd>& g,
               const Eigen::Ref<const Eigen::MatrixXd>& A,
               const Eigen::Ref<const Eigen::VectorXd>& b, int n, int m) noexcept;
  void AddActive(int row, double multiplier, int n) noexcept;
  void ComputeRowProducts(int n, int m) noexcept;
  bool CorrectActiveResiduals(int n, double x_norm) noexcept;
  void DropActive(int position, int n) noexcept;

  int max_n_;
  int max_m_;
  QpSettings settings_;

  Eigen::MatrixXd l_;                // Cholesky factor of H (lower), max_n × max_n
  Eigen::MatrixXd j_;                // J = L⁻ᵀQ, max_n × max_n
  Eigen::MatrixXd r_;                // R (upper triangular, num_active_ × num_active_ used)
  Eigen::VectorXd x_;                // primal iterate
  Eigen::VectorXd d_;                // Jᵀn_p of the entering row
  Eigen::VectorXd z_;                // primal step direction
  Eigen::VectorXd dual_step_;        // R⁻¹d₁: change of the active multipliers per unit step
  Eigen::VectorXd lambda_;           // multipliers of the normalised active rows, max_n
  Eigen::VectorXd inverse_norm_;     // 1/‖a_i‖₂ per row, max_m
  Eigen::MatrixXd rows_;             // normalised rows â_i as columns, max_n × max_m
  Eigen::VectorXd b_hat_;            // b_i/‖a_i‖ per row, max_m
  Eigen::VectorXd ax_;               // â_i·x per row, max_m
  std::vector<char> row_state_;      // RowState per row, max_m
  std::vector<int> active_;          // row index per active position, max_n
  std::vector<double> multipliers_;  // λ of the rows as given, max_n

  QpStatus status_ = QpStatus::kBadInput;
  double objective_ = 0.0;
  int iterations_ = 0;
  int num_active_ = 0;
  int infeasible_row_ = -1;
};

}  // namespace ccert::controller
