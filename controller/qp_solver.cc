// Goldfarb–Idnani dual active-set method (Math. Programming 27, 1983), written for the
// inequality form A u ≤ b. Internally every row is normalised and negated into the paper's
// form n_iᵀu ≥ c_i with n_i = −a_i/‖a_i‖, c_i = −b_i/‖a_i‖. With H = L Lᵀ and N the active
// normals, L⁻¹N = Q [R; 0] (Q orthogonal, R upper triangular); the solver keeps J = L⁻ᵀQ,
// split J = [J₁ J₂] after the q active columns, and R. For an entering row p, d = Jᵀn_p:
//   primal direction z = J₂d₂ (keeps the active rows tight, raises n_pᵀu),
//   dual direction   r = R⁻¹d₁ (how the active multipliers fall per unit of p's multiplier).
// Only the hot loop's arithmetic is here, in plain loops over the preallocated workspace: no
// Eigen expression that could create a temporary.
#include "controller/qp_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ccert::controller {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// (c, s) with [c s; −s c] [a; b] = [√(a² + b²); 0]; the identity when a = b = 0. Not
// std::hypot (several times slower): a and b are entries of Jᵀn̂ or R, bounded by ‖L⁻¹‖ on
// unit rows, whose squares overflow only far beyond where the Cholesky check fails.
struct Givens {
  double c = 1.0;
  double s = 0.0;
};

Givens MakeGivens(double a, double b) {
  const double h = std::sqrt(a * a + b * b);
  if (h == 0.0) return {};
  return {a / h, b / h};
}

// Columns i and k of m (first `rows` entries) ← (c m_i + s m_k, −s m_i + c m_k).
void RotateColumns(Eigen::MatrixXd& m, int rows, int i, int k, Givens gv) {
  for (int row = 0; row < rows; ++row) {
    const double a = m(row, i);
    const double b = m(row, k);
    m(row, i) = gv.c * a + gv.s * b;
    m(row, k) = -gv.s * a + gv.c * b;
  }
}

// Σ a(k) b(k) for k < n as if in twice the working precision (Ogita, Rump and Oishi's Dot2:
// error-free transformations of each product, with fma, and of each sum).
template <typename A, typename B>
double Dot2(int n, A a, B b) {
  double sum = 0.0;
  double error = 0.0;
  for (int k = 0; k < n; ++k) {
    const double ak = a(k);
    const double bk = b(k);
    const double product = ak * bk;
    const double product_error = std::fma(ak, bk, -product);
    const double t = sum + product;
    const double z = t - sum;
    error += ((sum - (t - z)) + (product - z)) + product_error;
    sum = t;
  }
  return sum + error;
}

bool AllFinite(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      if (!std::isfinite(m(r, c))) return false;
  return true;
}

}  // namespace

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration_limit";
    case QpStatus::kNotPositiveDefinite:
      return "not_positive_definite";
    case QpStatus::kBadInput:
      return "bad_input";
  }
  return "unknown";
}

void TaskObjective(const Eigen::Ref<const Eigen::MatrixXd>& task_jacobian,
                   const Eigen::Ref<const Eigen::VectorXd>& desired_task_velocity,
                   double regularisation, Eigen::Ref<Eigen::MatrixXd> hessian,
                   Eigen::Ref<Eigen::VectorXd> gradient) noexcept {
  const Eigen::Index rows = task_jacobian.rows();
  const Eigen::Index n = task_jacobian.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k <= i; ++k) {
      double sum = 0.0;
      for (Eigen::Index t = 0; t < rows; ++t) sum += task_jacobian(t, i) * task_jacobian(t, k);
      hessian(i, k) = sum;
      hessian(k, i) = sum;
    }
    hessian(i, i) += regularisation;
    double gi = 0.0;
    for (Eigen::Index t = 0; t < rows; ++t) gi += task_jacobian(t, i) * desired_task_velocity(t);
    gradient(i) = -gi;
  }
}

QpSolver::QpSolver(int max_variables, int max_rows, QpSettings settings)
    : max_n_(max_variables), max_m_(max_rows), settings_(settings) {
  if (max_variables < 1) throw std::invalid_argument("QpSolver: max_variables must be >= 1");
  if (max_rows < 0) throw std::invalid_argument("QpSolver: max_rows must be >= 0");
  auto in_unit = [](double t) { return t >= 0.0 && t < 1.0; };
  if (!in_unit(settings.feasibility_tolerance) || !in_unit(settings.dependence_tolerance))
    throw std::invalid_argument("QpSolver: tolerances must be in [0, 1)");
  if (settings.max_iterations < 0)
    throw std::invalid_argument("QpSolver: max_iterations must be >= 0");
  l_.setZero(max_n_, max_n_);
  j_.setZero(max_n_, max_n_);
  r_.setZero(max_n_, max_n_);
  x_.setZero(max_n_);
  d_.setZero(max_n_);
  z_.setZero(max_n_);
  dual_step_.setZero(max_n_);
  lambda_.setZero(max_n_);
  inverse_norm_.setZero(std::max(max_m_, 1));
  rows_.setZero(max_n_, std::max(max_m_, 1));
  ax_.setZero(std::max(max_m_, 1));
  b_hat_.setZero(std::max(max_m_, 1));
  row_state_.assign(static_cast<size_t>(std::max(max_m_, 1)), kIgnored);
  active_.assign(static_cast<size_t>(max_n_), -1);
  multipliers_.assign(static_cast<size_t>(max_n_), 0.0);
}

QpStatus QpSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                         const Eigen::Ref<const Eigen::VectorXd>& g,
                         const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& b,
                         Eigen::Ref<Eigen::VectorXd> u) noexcept {
  status_ = QpStatus::kBadInput;
  objective_ = std::numeric_limits<double>::quiet_NaN();
  iterations_ = 0;
  num_active_ = 0;
  infeasible_row_ = -1;
  const Eigen::Index n = H.rows();
  const Eigen::Index m = A.rows();
  if (n < 1 || n > max_n_ || H.cols() != n || g.size() != n || u.size() != n) return status_;
  if (m > max_m_ || b.size() != m || (m > 0 && A.cols() != n)) return status_;
  if (!AllFinite(H) || !AllFinite(g) || !AllFinite(A)) return status_;
  for (Eigen::Index i = 0; i < m; ++i)
    if (std::isnan(b(i))) return status_;
  status_ = Run(H, g, A, b, static_cast<int>(n), static_cast<int>(m));
  if (status_ == QpStatus::kBadInput || status_ == QpStatus::kNotPositiveDefinite) return status_;
  for (int i = 0; i < n; ++i) u(i) = x_(i);
  // Multipliers of the rows as given: λ_i = λ̂_i/‖a_i‖.
  for (int k = 0; k < num_active_; ++k)
    multipliers_[static_cast<size_t>(k)] =
        lambda_(k) * inverse_norm_(active_[static_cast<size_t>(k)]);
  if (status_ == QpStatus::kOptimal) {
    // ½uᵀHu + gᵀu with compensated sums: for an ill-conditioned H, Hu cancels heavily.
    for (int i = 0; i < n; ++i)
      d_(i) = Dot2(
          n, [&](int k) { return k <= i ? H(i, k) : H(k, i); }, [&](int k) { return x_(k); });
    objective_ = Dot2(
        n, [&](int k) { return x_(k); }, [&](int k) { return 0.5 * d_(k) + g(k); });
  }
  return status_;
}

QpStatus QpSolver::Run(const Eigen::Ref<const Eigen::MatrixXd>& H,
                       const Eigen::Ref<const Eigen::VectorXd>& g,
                       const Eigen::Ref<const Eigen::MatrixXd>& A,
                       const Eigen::Ref<const Eigen::VectorXd>& b, int n, int m) noexcept {
  // Cholesky H = L Lᵀ from the lower triangle. A pivot that is not clearly positive (below
  // 1e-14 of its diagonal entry, where the factor would have lost every digit) fails.
  for (int c = 0; c < n; ++c) {
    double pivot = H(c, c);
    for (int k = 0; k < c; ++k) pivot -= l_(c, k) * l_(c, k);
    if (!(pivot > 1e-14 * std::abs(H(c, c)))) return QpStatus::kNotPositiveDefinite;
    const double diagonal = std::sqrt(pivot);
    l_(c, c) = diagonal;
    for (int i = c + 1; i < n; ++i) {
      double sum = H(i, c);
      for (int k = 0; k < c; ++k) sum -= l_(i, k) * l_(c, k);
      l_(i, c) = sum / diagonal;
    }
  }
  // J = L⁻ᵀ (Q = I while no row is active): row k of J is column k of L⁻¹, found by forward
  // substitution L y = e_k; J is upper triangular.
  for (int k = 0; k < n; ++k) {
    // Column k of L⁻¹: y with L y = e_k (y_i = 0 for i < k), stored as row k of J.
    for (int i = 0; i < k; ++i) j_(k, i) = 0.0;
    for (int i = k; i < n; ++i) {
      double sum = i == k ? 1.0 : 0.0;
      for (int t = k; t < i; ++t) sum -= l_(i, t) * j_(k, t);
      j_(k, i) = sum / l_(i, i);  // J(k, i) = L⁻¹(i, k)
    }
  }
  // Unconstrained minimum x = −H⁻¹g = −J Jᵀ g.
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += j_(k, i) * g(k);
    d_(i) = sum;
  }
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += j_(i, k) * d_(k);
    x_(i) = -sum;
  }

  // Rows: normalised copies â_i = a_i/‖a_i‖ (as columns of rows_, contiguous for the dot
  // products of every iteration) and b̂_i = b_i/‖a_i‖. A zero row is ignored when 0 ≤ b_i and
  // infeasible otherwise.
  for (int i = 0; i < m; ++i) {
    double norm2 = 0.0;
    for (int k = 0; k < n; ++k) norm2 += A(i, k) * A(i, k);
    double norm = std::sqrt(norm2);
    if (!(norm2 >= 1e-290 && norm2 < kInfinity)) {
      // Entries beyond ~1e154 or below ~1e-145: the squares overflow or underflow; scale by
      // the largest entry first.
      double largest = 0.0;
      for (int k = 0; k < n; ++k) largest = std::max(largest, std::abs(A(i, k)));
      double scaled2 = 0.0;
      if (largest > 0.0)
        for (int k = 0; k < n; ++k) scaled2 += (A(i, k) / largest) * (A(i, k) / largest);
      norm = largest * std::sqrt(scaled2);
    }
    const double inverse = norm > 0.0 ? 1.0 / norm : 0.0;
    inverse_norm_(i) = inverse;
    row_state_[static_cast<size_t>(i)] = kInactive;
    if (b(i) == kInfinity) {
      row_state_[static_cast<size_t>(i)] = kIgnored;
      continue;
    }
    if (b(i) == -kInfinity) {
      infeasible_row_ = i;
      return QpStatus::kInfeasible;
    }
    if (norm == 0.0 || !std::isfinite(inverse)) {
      // ‖a_i‖ = 0 with b_i ≥ 0: holds for every u. A row so small (subnormal) that 1/‖a_i‖
      // overflows is treated as zero too: it could only bind at |u| beyond 1e300.
      if (b(i) < 0.0) {
        infeasible_row_ = i;
        return QpStatus::kInfeasible;
      }
      row_state_[static_cast<size_t>(i)] = kIgnored;
      continue;
    }
    for (int k = 0; k < n; ++k) rows_(k, i) = A(i, k) * inverse;
    b_hat_(i) = b(i) * inverse;
  }

  const int limit = settings_.max_iterations > 0 ? settings_.max_iterations : 50 + 10 * (n + m);
  const double feasibility_tolerance = settings_.feasibility_tolerance;
  const double dependence_tolerance = settings_.dependence_tolerance;
  num_active_ = 0;
  for (;;) {
    // The most violated inactive row, on the normalised rows.
    ComputeRowProducts(n, m);
    double x_norm2 = 0.0;
    for (int k = 0; k < n; ++k) x_norm2 += x_(k) * x_(k);
    double x_norm = std::sqrt(x_norm2);
    if (num_active_ > 0 && CorrectActiveResiduals(n, x_norm)) {
      ComputeRowProducts(n, m);
      x_norm2 = 0.0;
      for (int k = 0; k < n; ++k) x_norm2 += x_(k) * x_(k);
      x_norm = std::sqrt(x_norm2);
    }
    int p = -1;
    double worst = 0.0;
    for (int i = 0; i < m; ++i) {
      if (row_state_[static_cast<size_t>(i)] != kInactive) continue;
      const double ax = ax_(i);
      const double bi = b_hat_(i);
      const double violation = ax - bi;
      if (violation > feasibility_tolerance * (std::abs(bi) + x_norm) && violation > worst) {
        worst = violation;
        p = i;
      }
    }
    if (p < 0) return QpStatus::kOptimal;

    // Add row p: its multiplier starts at 0 and grows while the active ones adapt.
    const double* row_p = rows_.col(p).data();
    double lambda_p = 0.0;
    for (;;) {
      if (++iterations_ > limit) return QpStatus::kIterationLimit;
      const int q = num_active_;
      // d = Jᵀ n_p with n_p = −a_p/‖a_p‖.
      double d_norm2 = 0.0;
      double d2_norm2 = 0.0;
      for (int i = 0; i < n; ++i) {
        double sum = 0.0;
        const double* column = j_.col(i).data();
        for (int k = 0; k < n; ++k) sum += column[k] * row_p[k];
        d_(i) = -sum;
        d_norm2 += d_(i) * d_(i);
        if (i >= q) d2_norm2 += d_(i) * d_(i);
      }
      // Dependent on the active rows: no primal step is possible.
      const bool dependent = d2_norm2 <= dependence_tolerance * dependence_tolerance * d_norm2;
      // r = R⁻¹ d₁ by back substitution.
      double r_max = 0.0;
      for (int i = q - 1; i >= 0; --i) {
        double sum = d_(i);
        for (int k = i + 1; k < q; ++k) sum -= r_(i, k) * dual_step_(k);
        dual_step_(i) = sum / r_(i, i);
        r_max = std::max(r_max, std::abs(dual_step_(i)));
      }
      // Partial (dual) step: the first active multiplier to reach zero. Entries of r below
      // 1e-12 of the largest are rounding noise of a zero entry.
      double t1 = kInfinity;
      int drop = -1;
      for (int k = 0; k < q; ++k) {
        if (dual_step_(k) > 1e-12 * r_max) {
          const double t = lambda_(k) / dual_step_(k);
          if (t < t1) {
            t1 = t;
            drop = k;
          }
        }
      }
      // Full (primal) step: row p becomes tight. violation = a_p·x/‖a_p‖ − b̂_p ≥ 0, and
      // zᵀn_p = ‖d₂‖².
      double t2 = kInfinity;
      if (!dependent) {
        double ax = 0.0;
        for (int k = 0; k < n; ++k) ax += row_p[k] * x_(k);
        const double violation = std::max(0.0, ax - b_hat_(p));
        t2 = violation / d2_norm2;
      }
      if (t1 == kInfinity && t2 == kInfinity) {
        // No primal step and no active multiplier limits the dual step: the dual is
        // unbounded, the rows are infeasible.
        infeasible_row_ = p;
        return QpStatus::kInfeasible;
      }
      const double t = std::min(t1, t2);
      if (!dependent) {
        // z = J₂ d₂.
        for (int i = 0; i < n; ++i) {
          double sum = 0.0;
          for (int k = q; k < n; ++k) sum += j_(i, k) * d_(k);
          z_(i) = sum;
        }
        for (int i = 0; i < n; ++i) x_(i) += t * z_(i);
      }
      for (int k = 0; k < q; ++k) lambda_(k) -= t * dual_step_(k);
      lambda_p += t;
      if (t2 <= t1) {
        AddActive(p, lambda_p, n);
        break;
      }
      lambda_(drop) = 0.0;
      DropActive(drop, n);
    }
  }
}

// â_i·x for every row into ax_, four rows at a time: four independent sums hide the latency
// of the additions (one row's sum alone is a chain of n dependent additions).
void QpSolver::ComputeRowProducts(int n, int m) noexcept {
  const double* x = x_.data();
  int i0 = 0;
  for (; i0 + 4 <= m; i0 += 4) {
    const double* r0 = rows_.col(i0).data();
    const double* r1 = rows_.col(i0 + 1).data();
    const double* r2 = rows_.col(i0 + 2).data();
    const double* r3 = rows_.col(i0 + 3).data();
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (int k = 0; k < n; ++k) {
      s0 += r0[k] * x[k];
      s1 += r1[k] * x[k];
      s2 += r2[k] * x[k];
      s3 += r3[k] * x[k];
    }
    ax_(i0) = s0;
    ax_(i0 + 1) = s1;
    ax_(i0 + 2) = s2;
    ax_(i0 + 3) = s3;
  }
  for (; i0 < m; ++i0) {
    const double* row = rows_.col(i0).data();
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += row[k] * x[k];
    ax_(i0) = sum;
  }
}

// One step of iterative refinement of the active rows: rounding lets x drift off them (z is
// orthogonal to the active normals only up to the conditioning of H). With s = N₁ᵀx − c the
// residuals (n_iᵀx ≥ c_i form), the smallest correction in the metric of H with N₁ᵀδ = −s is
// δ = −J₁R⁻ᵀs (N₁ᵀH⁻¹N₁ = RᵀR and H⁻¹N₁ = J₁R).
bool QpSolver::CorrectActiveResiduals(int n, double x_norm) noexcept {
  const int q = num_active_;
  // Residuals within rounding (8 ulp of the terms) are left alone.
  constexpr double kRounding = 8.0 * std::numeric_limits<double>::epsilon();
  bool needed = false;
  for (int k = 0; k < q; ++k) {
    const int row = active_[static_cast<size_t>(k)];
    const double bk = b_hat_(row);
    needed |= std::abs(ax_(row) - bk) > kRounding * (std::abs(bk) + x_norm);
  }
  if (!needed) return false;
  // y = R⁻ᵀ(−s) by forward substitution (Rᵀ is lower triangular); y in z_. With n_k = −â_k
  // and c_k = −b̂_k, −s_k = â_k·x − b̂_k.
  for (int k = 0; k < q; ++k) {
    const int row = active_[static_cast<size_t>(k)];
    double sum = ax_(row) - b_hat_(row);
    for (int t = 0; t < k; ++t) sum -= r_(t, k) * z_(t);
    z_(k) = sum / r_(k, k);
  }
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int k = 0; k < q; ++k) sum += j_(i, k) * z_(k);
    x_(i) += sum;
  }
  return true;
}

// Appends row p (its d = Jᵀn_p is in d_) to the active set: Givens rotations from the bottom
// reduce d₂ to (‖d₂‖, 0, …, 0), applied to the columns q.. of J; R gains the column d₀..d_q.
void QpSolver::AddActive(int row, double multiplier, int n) noexcept {
  const int q = num_active_;
  for (int k = n - 1; k > q; --k) {
    const Givens gv = MakeGivens(d_(k - 1), d_(k));
    if (gv.s == 0.0 && gv.c == 1.0) continue;
    d_(k - 1) = gv.c * d_(k - 1) + gv.s * d_(k);
    d_(k) = 0.0;
    RotateColumns(j_, n, k - 1, k, gv);
  }
  for (int i = 0; i <= q; ++i) r_(i, q) = d_(i);
  active_[static_cast<size_t>(q)] = row;
  lambda_(q) = multiplier;
  row_state_[static_cast<size_t>(row)] = kActive;
  num_active_ = q + 1;
}

// Removes the active row at `position`: R loses that column and becomes upper Hessenberg from
// there; Givens rotations on rows (k, k+1) restore the triangle, applied to columns k, k+1 of J.
void QpSolver::DropActive(int position, int n) noexcept {
  const int q = num_active_;
  row_state_[static_cast<size_t>(active_[static_cast<size_t>(position)])] = kInactive;
  for (int k = position; k < q - 1; ++k) {
    active_[static_cast<size_t>(k)] = active_[static_cast<size_t>(k + 1)];
    lambda_(k) = lambda_(k + 1);
    for (int i = 0; i <= k + 1; ++i) r_(i, k) = r_(i, k + 1);
  }
  for (int k = position; k < q - 1; ++k) {
    const Givens gv = MakeGivens(r_(k, k), r_(k + 1, k));
    for (int c = k; c < q - 1; ++c) {
      const double top = r_(k, c);
      const double bottom = r_(k + 1, c);
      r_(k, c) = gv.c * top + gv.s * bottom;
      r_(k + 1, c) = -gv.s * top + gv.c * bottom;
    }
    r_(k + 1, k) = 0.0;
    RotateColumns(j_, n, k, k + 1, gv);
  }
  for (int i = 0; i < q; ++i) r_(i, q - 1) = 0.0;
  num_active_ = q - 1;
}

}  // namespace ccert::controller
