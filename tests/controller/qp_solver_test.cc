// Tests of controller/qp_solver.h: small problems with known answers, statuses, that Solve
// never allocates, and a cross-check against CGAL's exact QP solver (rational arithmetic) on
// a few thousand random problems. This is the only test file that includes CGAL.
#include "controller/qp_solver.h"

#include <CGAL/Exact_rational.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <new>
#include <random>
#include <set>
#include <vector>

#include <Eigen/Dense>

// Counting allocator. Every global operator new is replaced; on glibc without sanitizers
// malloc, calloc and realloc are also interposed (Eigen allocates with std::malloc), forwarding
// to glibc's implementation. Sanitizers own malloc, so there only operator new is counted.
namespace {
bool g_counting = false;
long g_allocations = 0;
void Count() {
  if (g_counting) ++g_allocations;
}
}  // namespace

// GCC sees the replaced operator delete's free() inlined where CGAL's new expressions were, and
// calls it a mismatch; it is the matching deallocation of the replaced operator new.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  Count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  Count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  Count();
  const std::size_t a = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (std::max<std::size_t>(size, 1) + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// GCC defines __SANITIZE_ADDRESS__; clang has __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CCERT_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define CCERT_TEST_SANITIZED 1
#endif
#endif
#if defined(__GLIBC__) && !defined(CCERT_TEST_SANITIZED)
#define CCERT_TEST_COUNTS_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* malloc(std::size_t size) noexcept {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  Count();
  return __libc_realloc(p, size);
}
}
#endif

namespace ccert::controller {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(QpSolver, ReturnsTheUnconstrainedMinimumWithoutRows) {
  MatrixXd h(2, 2);
  h << 4.0, 1.0, 1.0, 2.0;
  VectorXd g(2);
  g << 1.0, -1.0;
  QpSolver solver(2, 4);
  VectorXd u(2);
  ASSERT_EQ(solver.Solve(h, g, MatrixXd(0, 2), VectorXd(0), u), QpStatus::kOptimal);
  const VectorXd expected = -h.ldlt().solve(g);
  EXPECT_NEAR((u - expected).norm(), 0.0, 1e-14);
  EXPECT_TRUE(solver.active_set().empty());
  EXPECT_NEAR(solver.objective(), 0.5 * u.dot(h * u) + g.dot(u), 1e-15);
}

TEST(QpSolver, ProjectsOntoABoxCorner) {
  // min ½‖u − (2, 3)‖² s.t. u ≤ 1 componentwise: u = (1, 1), λ = (1, 2).
  const MatrixXd h = MatrixXd::Identity(2, 2);
  VectorXd g(2);
  g << -2.0, -3.0;
  MatrixXd a(4, 2);
  a << 1, 0, 0, 1, -1, 0, 0, -1;
  VectorXd b(4);
  b << 1, 1, 1, 1;
  QpSolver solver(2, 4);
  VectorXd u(2);
  ASSERT_EQ(solver.Solve(h, g, a, b, u), QpStatus::kOptimal);
  EXPECT_NEAR(u(0), 1.0, 1e-15);
  EXPECT_NEAR(u(1), 1.0, 1e-15);
  const std::set<int> active(solver.active_set().begin(), solver.active_set().end());
  EXPECT_EQ(active, (std::set<int>{0, 1}));
  // Hu + g + Σλ a = 0.
  VectorXd residual = h * u + g;
  for (size_t k = 0; k < solver.active_set().size(); ++k)
    residual += solver.multipliers()[k] * a.row(solver.active_set()[k]).transpose();
  EXPECT_NEAR(residual.norm(), 0.0, 1e-14);
}

TEST(QpSolver, ReportsMultipliersOfUnnormalisedRows) {
  // min ½u² − 3u s.t. 2u ≤ 2: u = 1, λ = (3 − 1)/2 = 1.
  QpSolver solver(1, 1);
  VectorXd u(1);
  ASSERT_EQ(solver.Solve(MatrixXd::Ones(1, 1), VectorXd::Constant(1, -3.0),
                         MatrixXd::Constant(1, 1, 2.0), VectorXd::Constant(1, 2.0), u),
            QpStatus::kOptimal);
  EXPECT_NEAR(u(0), 1.0, 1e-15);
  ASSERT_EQ(solver.multipliers().size(), 1u);
  EXPECT_NEAR(solver.multipliers()[0], 1.0, 1e-15);
}

TEST(QpSolver, FindsOppositeRowsWithAGapInfeasible) {
  // u₁ ≤ −1 and −u₁ ≤ −1 (u₁ ≥ 1).
  MatrixXd a(3, 2);
  a << 0, 1, 1, 0, -1, 0;
  VectorXd b(3);
  b << 5, -1, -1;
  QpSolver solver(2, 3);
  VectorXd u(2);
  EXPECT_EQ(solver.Solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), a, b, u),
            QpStatus::kInfeasible);
  EXPECT_GE(solver.infeasible_row(), 1);
}

TEST(QpSolver, SolvesAnEqualityWrittenAsTwoOppositeRows) {
  // u₁ + u₂ ≤ 1 and −u₁ − u₂ ≤ −1: the line u₁ + u₂ = 1; min ½‖u‖² there is (½, ½).
  MatrixXd a(2, 2);
  a << 1, 1, -1, -1;
  VectorXd b(2);
  b << 1, -1;
  QpSolver solver(2, 2);
  VectorXd u(2);
  ASSERT_EQ(solver.Solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), a, b, u), QpStatus::kOptimal);
  EXPECT_NEAR(u(0), 0.5, 1e-15);
  EXPECT_NEAR(u(1), 0.5, 1e-15);
}

TEST(QpSolver, IgnoresZeroRowsThatHoldAndRejectsThoseThatCannot) {
  QpSolver solver(2, 2);
  VectorXd u(2);
  const MatrixXd h = MatrixXd::Identity(2, 2);
  const VectorXd g = VectorXd::Constant(2, -1.0);
  MatrixXd a = MatrixXd::Zero(2, 2);
  a(1, 0) = 1.0;
  VectorXd b(2);
  b << 0.0, 0.5;  // 0 ≤ 0 holds
  ASSERT_EQ(solver.Solve(h, g, a, b, u), QpStatus::kOptimal);
  EXPECT_NEAR(u(0), 0.5, 1e-15);
  EXPECT_NEAR(u(1), 1.0, 1e-15);
  b(0) = -1e-300;  // 0 ≤ −1e-300 does not
  EXPECT_EQ(solver.Solve(h, g, a, b, u), QpStatus::kInfeasible);
  EXPECT_EQ(solver.infeasible_row(), 0);
}

TEST(QpSolver, CallsASetEmptyByLessThanTheToleranceFeasible) {
  // u ≤ 1 and u ≥ 1 + 4.4e-16: empty in exact arithmetic, within feasibility_tolerance.
  MatrixXd a(2, 1);
  a << 1.0, -1.0;
  VectorXd b(2);
  b << 1.0, -std::nextafter(std::nextafter(1.0, 2.0), 2.0);
  QpSolver solver(1, 2);
  VectorXd u(1);
  EXPECT_EQ(solver.Solve(MatrixXd::Ones(1, 1), VectorXd::Zero(1), a, b, u), QpStatus::kOptimal);
  b(1) = -(1.0 + 1e-9);  // empty by 1e-9: beyond the tolerance
  EXPECT_EQ(solver.Solve(MatrixXd::Ones(1, 1), VectorXd::Zero(1), a, b, u), QpStatus::kInfeasible);
}

TEST(QpSolver, GivesTheSameAnswerForRowsScaledBy1e200Or1eMinus200) {
  const MatrixXd h = MatrixXd::Identity(2, 2);
  VectorXd g(2);
  g << -2.0, -3.0;
  MatrixXd a(3, 2);
  a << 1, 1, 1, -2, -1, 0.5;
  VectorXd b(3);
  b << 1, 0.5, 0.25;
  QpSolver solver(2, 3);
  VectorXd reference(2);
  ASSERT_EQ(solver.Solve(h, g, a, b, reference), QpStatus::kOptimal);
  ASSERT_FALSE(solver.active_set().empty());
  for (double scale : {1e200, 1e-200}) {
    VectorXd u(2);
    const MatrixXd scaled_a = scale * a;
    const VectorXd scaled_b = scale * b;
    ASSERT_EQ(solver.Solve(h, g, scaled_a, scaled_b, u), QpStatus::kOptimal) << scale;
    EXPECT_NEAR((u - reference).norm(), 0.0, 1e-14) << scale;
  }
}

TEST(QpSolver, StopsAtTheIterationLimit) {
  // The box corner of ProjectsOntoABoxCorner needs two additions.
  MatrixXd a(4, 2);
  a << 1, 0, 0, 1, -1, 0, 0, -1;
  VectorXd b = VectorXd::Ones(4);
  VectorXd g(2);
  g << -2.0, -3.0;
  QpSettings settings;
  settings.max_iterations = 1;
  QpSolver solver(2, 4, settings);
  VectorXd u(2);
  EXPECT_EQ(solver.Solve(MatrixXd::Identity(2, 2), g, a, b, u), QpStatus::kIterationLimit);
  EXPECT_EQ(std::string(ToString(solver.status())), "iteration_limit");
}

TEST(QpSolver, IgnoresRowsWithoutBound) {
  QpSolver solver(1, 2);
  VectorXd u(1);
  MatrixXd a(2, 1);
  a << 1.0, -1.0;
  VectorXd b(2);
  b << std::numeric_limits<double>::infinity(), 3.0;
  ASSERT_EQ(solver.Solve(MatrixXd::Ones(1, 1), VectorXd::Constant(1, -5.0), a, b, u),
            QpStatus::kOptimal);
  EXPECT_NEAR(u(0), 5.0, 1e-15);
  b(1) = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(solver.Solve(MatrixXd::Ones(1, 1), VectorXd::Constant(1, -5.0), a, b, u),
            QpStatus::kInfeasible);
}

TEST(QpSolver, RejectsAHessianThatIsNotPositiveDefinite) {
  MatrixXd h(2, 2);
  h << 1.0, 2.0, 2.0, 1.0;
  QpSolver solver(2, 0);
  VectorXd u = VectorXd::Constant(2, 7.0);
  EXPECT_EQ(solver.Solve(h, VectorXd::Zero(2), MatrixXd(0, 2), VectorXd(0), u),
            QpStatus::kNotPositiveDefinite);
  EXPECT_EQ(u(0), 7.0);
  EXPECT_EQ(std::string(ToString(solver.status())), "not_positive_definite");
}

TEST(QpSolver, RejectsSizesBeyondTheWorkspaceAndNaN) {
  QpSolver solver(2, 1);
  VectorXd u3(3);
  EXPECT_EQ(
      solver.Solve(MatrixXd::Identity(3, 3), VectorXd::Zero(3), MatrixXd(0, 3), VectorXd(0), u3),
      QpStatus::kBadInput);
  VectorXd u(2);
  EXPECT_EQ(solver.Solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), MatrixXd::Ones(2, 2),
                         VectorXd::Ones(2), u),
            QpStatus::kBadInput);
  EXPECT_EQ(solver.Solve(MatrixXd::Identity(2, 2), VectorXd::Constant(2, std::nan("")),
                         MatrixXd::Ones(1, 2), VectorXd::Ones(1), u),
            QpStatus::kBadInput);
  EXPECT_EQ(solver.Solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), MatrixXd::Ones(1, 2),
                         VectorXd::Ones(1), u3),
            QpStatus::kBadInput);
  EXPECT_THROW(QpSolver(0, 3), std::invalid_argument);
  EXPECT_THROW(QpSolver(2, -1), std::invalid_argument);
}

TEST(TaskObjective, HalvesTheTaskErrorWithRegularisation) {
  MatrixXd jt(2, 3);
  jt << 1, 2, 0, 0, 1, -1;
  VectorXd xd(2);
  xd << 0.3, -0.2;
  MatrixXd h(3, 3);
  VectorXd g(3);
  TaskObjective(jt, xd, 1e-6, h, g);
  EXPECT_NEAR((h - (jt.transpose() * jt + 1e-6 * MatrixXd::Identity(3, 3))).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g + jt.transpose() * xd).norm(), 0.0, 1e-15);
}

// A problem in the solver's form with rows A u ≤ b.
struct Problem {
  MatrixXd h;
  VectorXd g;
  MatrixXd a;
  VectorXd b;
};

MatrixXd RandomSpd(int n, double shift, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) m(i, k) = normal(rng);
  MatrixXd h = m.transpose() * m + shift * MatrixXd::Identity(n, n);
  // Exactly symmetric, as CGAL reads it.
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < i; ++k) h(k, i) = h(i, k);
  return h;
}

// x rounded to a multiple of 2⁻¹⁶: sums and products of a few such numbers are exact.
double Dyadic(double x) { return std::ldexp(std::round(std::ldexp(x, 16)), -16); }

// Random problems of several kinds, n ≤ 7, m ≤ 40: generic, controller-like (H = JᵀJ + εI,
// velocity and acceleration bounds, obstacle rows), infeasible by a Farkas combination with a
// gap, degenerate (duplicated, scaled, zero and redundant rows, many rows through one vertex),
// thin sets (a row and its opposite), nearly parallel rows, and ill-conditioned H (condition
// number up to 1e10).
constexpr int kKinds = 8;
Problem RandomProblem(int index, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> dim(1, 7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int kind = index % kKinds;
  const int n = dim(rng);
  int m = std::uniform_int_distribution<int>(0, 40)(rng);
  Problem p;
  auto random_row = [&]() {
    VectorXd row(n);
    for (int k = 0; k < n; ++k) row(k) = normal(rng);
    return VectorXd(row * std::pow(10.0, 4.0 * unit(rng) - 2.0));
  };
  std::vector<VectorXd> rows;
  std::vector<double> rhs;
  VectorXd center(n);
  for (int k = 0; k < n; ++k) center(k) = normal(rng);
  // A random row with slack in [lo, hi)·‖a‖ at the centre. Row first, then slack: one
  // statement each, so that every compiler draws them in the same order.
  auto add_around_center = [&](double lo, double hi) {
    const VectorXd row = random_row();
    const double slack = lo + (hi - lo) * unit(rng);
    rows.push_back(row);
    rhs.push_back(row.dot(center) + slack * row.norm());
  };

  if (kind == 1) {
    // H = J_TᵀJ_T + εI for a task of 1..6 dimensions; velocity box, acceleration band around
    // q̇, obstacle rows; a desired task velocity that pushes against them.
    const int task = std::uniform_int_distribution<int>(1, 6)(rng);
    MatrixXd jt(task, n);
    for (int t = 0; t < task; ++t)
      for (int k = 0; k < n; ++k) jt(t, k) = 0.5 * normal(rng);
    VectorXd xd(task);
    for (int t = 0; t < task; ++t) xd(t) = 3.0 * normal(rng);
    const double eps = std::pow(10.0, -6.0 + 4.0 * unit(rng));
    p.h.resize(n, n);
    p.g.resize(n);
    TaskObjective(jt, xd, eps, p.h, p.g);
    for (int k = 0; k < n; ++k) {
      const double qd = 1.4 * (2.0 * unit(rng) - 1.0);
      VectorXd e = VectorXd::Zero(n);
      e(k) = 1.0;
      rows.push_back(e), rhs.push_back(1.5);
      rows.push_back(-e), rhs.push_back(1.5);
      rows.push_back(e), rhs.push_back(qd + 0.02);
      rows.push_back(-e), rhs.push_back(-(qd - 0.02));
      center(k) = qd;
    }
    const int obstacles = std::uniform_int_distribution<int>(0, 40 - 4 * n)(rng);
    for (int o = 0; o < obstacles; ++o) add_around_center(-0.01, 0.04);
  } else if (kind == 7) {
    // H = Q diag(σ) Qᵀ with σ spread over 10 decades.
    const MatrixXd q = RandomSpd(n, 1.0, rng).householderQr().householderQ();
    VectorXd sigma(n);
    for (int k = 0; k < n; ++k) sigma(k) = std::pow(10.0, -8.0 + 10.0 * unit(rng));
    p.h = q * sigma.asDiagonal() * q.transpose();
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < i; ++k) p.h(k, i) = p.h(i, k);
    p.g.resize(n);
    for (int k = 0; k < n; ++k) p.g(k) = normal(rng);
    for (int i = 0; i < m; ++i) add_around_center(-0.1, 1.9);
  } else {
    const double shift = std::pow(10.0, -3.0 + 3.0 * unit(rng));
    p.h = RandomSpd(n, shift, rng);
    p.g.resize(n);
    for (int k = 0; k < n; ++k) p.g(k) = 3.0 * normal(rng);
    for (int i = 0; i < m; ++i) add_around_center(-0.1, 1.9);
  }
  if (kind == 2 && !rows.empty()) {
    // −Σ w_i a_i u ≤ −Σ w_i b_i − gap contradicts Σ w_i (a_i u ≤ b_i). The rows combined are
    // first rounded to multiples of 2⁻¹⁶ and the weights are small integers, so that the sum
    // is exact: a rounded combination would be feasible, far away (|u| ~ 1e15).
    const int k = std::uniform_int_distribution<int>(1, std::min<int>(n + 1, rows.size()))(rng);
    VectorXd combined = VectorXd::Zero(n);
    double combined_b = 0.0;
    for (int t = 0; t < k; ++t) {
      const size_t i = static_cast<size_t>(
          std::uniform_int_distribution<int>(0, static_cast<int>(rows.size()) - 1)(rng));
      for (int c = 0; c < n; ++c) rows[i](c) = Dyadic(rows[i](c));
      rhs[i] = Dyadic(rhs[i]);
      const double w = std::uniform_int_distribution<int>(1, 4)(rng);
      combined -= w * rows[i];
      combined_b -= w * rhs[i];
    }
    if (combined.norm() > 0.0) {
      rows.push_back(combined);
      rhs.push_back(combined_b - (0.05 + unit(rng)) * combined.norm());
    }
  }
  if (kind == 3 && !rows.empty()) {
    // Many rows through one vertex v, plus copies, scaled copies (exact: powers of two), zero
    // rows and redundant combinations. v and the rows through it are multiples of 2⁻¹⁶ of
    // at most 26 bits, so that b = a·v is exact: with a rounded b the rows would miss each
    // other by ~1e-16 and the set could be empty by that much (feasible within tolerance).
    VectorXd v = center;
    for (int k = 0; k < n; ++k) v(k) = Dyadic(v(k) + 0.05 * normal(rng));
    const int through = std::uniform_int_distribution<int>(1, n + 3)(rng);
    for (int t = 0; t < through; ++t) {
      VectorXd row = random_row();
      for (int c = 0; c < n; ++c) row(c) = Dyadic(row(c));
      rows.push_back(row);
      rhs.push_back(row.dot(v));
    }
    const int copies = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int t = 0; t < copies; ++t) {
      const int i = std::uniform_int_distribution<int>(0, static_cast<int>(rows.size()) - 1)(rng);
      const double s = t % 2 == 0 ? 1.0 : 0.25;
      rows.push_back(s * rows[i]);
      rhs.push_back(s * rhs[i]);
    }
    rows.push_back(VectorXd::Zero(n));
    rhs.push_back(unit(rng) < 0.5 ? 0.0 : 1.0);
    if (rows.size() >= 3) {
      const VectorXd row = rows[0] + rows[1];
      rows.push_back(row);
      rhs.push_back(rhs[0] + rhs[1] + (unit(rng) < 0.5 ? 0.0 : 0.5));
    }
  }
  if (kind == 4) {
    // A thin slab: a row and its opposite, |gap| small; sometimes an empty zero row.
    const VectorXd row = random_row();
    const double bb = row.dot(center);
    const double gap = unit(rng) < 0.5 ? 0.0 : 1e-3 * row.norm() * (2.0 * unit(rng) - 0.5);
    rows.push_back(row), rhs.push_back(bb);
    rows.push_back(-row), rhs.push_back(-bb + gap);
    if (unit(rng) < 0.2) rows.push_back(VectorXd::Zero(n)), rhs.push_back(-1.0);
  }
  if (kind == 5) {
    // A small box around the centre, far from the unconstrained minimum: several active rows.
    for (int k = 0; k < n && rows.size() + 2 <= 40; ++k) {
      VectorXd e = VectorXd::Zero(n);
      e(k) = 1.0;
      rows.push_back(e), rhs.push_back(center(k) + 0.1);
      rows.push_back(-e), rhs.push_back(-center(k) + 0.1);
    }
    p.g *= 10.0;
  }
  if (kind == 6 && !rows.empty()) {
    // Rows within 1e-9 to 1e-4 (relative) of another row, with nearly the same bound.
    const int copies = std::uniform_int_distribution<int>(1, 6)(rng);
    for (int t = 0; t < copies; ++t) {
      const size_t i = static_cast<size_t>(
          std::uniform_int_distribution<int>(0, static_cast<int>(rows.size()) - 1)(rng));
      const double delta = std::pow(10.0, -9.0 + 5.0 * unit(rng)) * rows[i].norm();
      VectorXd row = rows[i];
      for (int k = 0; k < n; ++k) row(k) += delta * normal(rng);
      rows.push_back(row);
      rhs.push_back(rhs[i] + delta * normal(rng));
    }
  }
  // Shuffle, keep at most 40 rows.
  std::vector<int> order(rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), rng);
  m = std::min<int>(40, static_cast<int>(rows.size()));
  p.a.resize(m, n);
  p.b.resize(m);
  for (int i = 0; i < m; ++i) {
    p.a.row(i) = rows[static_cast<size_t>(order[static_cast<size_t>(i)])].transpose();
    p.b(i) = rhs[static_cast<size_t>(order[static_cast<size_t>(i)])];
  }
  return p;
}

TEST(QpSolver, DoesNotAllocateInSolve) {
  QpSolver solver(7, 40);
  std::mt19937_64 rng(20261217);
  std::vector<Problem> problems;
  for (int i = 0; i < 60; ++i) problems.push_back(RandomProblem(i, rng));
  VectorXd u(7);
  long allocations = 0;
  for (const Problem& p : problems) {
    Eigen::Ref<VectorXd> out = u.head(p.h.rows());
    g_allocations = 0;
    g_counting = true;
    const QpStatus status = solver.Solve(p.h, p.g, p.a, p.b, out);
    g_counting = false;
    allocations += g_allocations;
    EXPECT_NE(status, QpStatus::kBadInput);
  }
  EXPECT_EQ(allocations, 0);
#if !defined(CCERT_TEST_COUNTS_MALLOC)
  std::printf("note: sanitizer build: only operator new was counted, not malloc\n");
#endif
}

// The counter itself works (so that the test above can fail).
TEST(QpSolver, AllocationCounterSeesEigenAndNew) {
  g_allocations = 0;
  g_counting = true;
  {
    std::vector<int> v(10);
    VectorXd w(100);
    w.setZero();
    EXPECT_EQ(v.size() + static_cast<size_t>(w.size()), 110u);
  }
  g_counting = false;
#if defined(CCERT_TEST_COUNTS_MALLOC)
  EXPECT_GE(g_allocations, 2);  // operator new (counted, then its malloc) and Eigen's malloc
#else
  EXPECT_GE(g_allocations, 1);
#endif
}

// ---------------------------------------------------------------------------------------
// Cross-check against CGAL's exact QP solver.

using Rational = CGAL::Exact_rational;
using Program = CGAL::Quadratic_program<double>;
using Solution = CGAL::Quadratic_program_solution<Rational>;

struct ExactAnswer {
  bool infeasible = false;
  std::vector<Rational> u;
  Rational objective;
  std::vector<int> active;     // rows with a_i·u* = b_i exactly
  std::vector<double> lambda;  // per row (0 for inactive), from CGAL's certificate
};

Rational ExactObjective(const Problem& p, const std::vector<Rational>& u) {
  const int n = static_cast<int>(p.h.rows());
  Rational f = 0;
  for (int i = 0; i < n; ++i) {
    Rational hu = 0;
    for (int k = 0; k < n; ++k) hu += Rational(p.h(i, k)) * u[static_cast<size_t>(k)];
    f += u[static_cast<size_t>(i)] * (hu / 2 + Rational(p.g(i)));
  }
  return f;
}

ExactAnswer SolveExactly(const Problem& p) {
  const int n = static_cast<int>(p.h.rows());
  const int m = static_cast<int>(p.a.rows());
  Program qp(CGAL::SMALLER, false, 0.0, false, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k <= i; ++k)
      if (p.h(i, k) != 0.0) qp.set_d(i, k, p.h(i, k));  // 2D = H: objective uᵀDu + gᵀu
    qp.set_c(i, p.g(i));
  }
  for (int r = 0; r < m; ++r) {
    for (int k = 0; k < n; ++k)
      if (p.a(r, k) != 0.0) qp.set_a(k, r, p.a(r, k));
    qp.set_b(r, p.b(r));
    qp.set_r(r, CGAL::SMALLER);
  }
  const Solution s = CGAL::solve_quadratic_program(qp, Rational());
  ExactAnswer answer;
  if (s.is_infeasible()) {
    answer.infeasible = true;
    return answer;
  }
  EXPECT_TRUE(s.is_optimal());
  for (auto it = s.variable_values_begin(); it != s.variable_values_end(); ++it)
    answer.u.push_back(Rational(it->numerator()) / Rational(it->denominator()));
  answer.u.resize(static_cast<size_t>(n), Rational(0));
  answer.objective = ExactObjective(p, answer.u);
  const auto cgal_objective = s.objective_value();
  EXPECT_EQ(answer.objective,
            Rational(cgal_objective.numerator()) / Rational(cgal_objective.denominator()));
  answer.lambda.assign(static_cast<size_t>(m), 0.0);
  int r = 0;
  for (auto it = s.optimality_certificate_begin(); it != s.optimality_certificate_end() && r < m;
       ++it, ++r)
    answer.lambda[static_cast<size_t>(r)] =
        std::abs(CGAL::to_double(it->numerator()) / CGAL::to_double(it->denominator()));
  for (int i = 0; i < m; ++i) {
    Rational lhs = 0;
    for (int k = 0; k < n; ++k) lhs += Rational(p.a(i, k)) * answer.u[static_cast<size_t>(k)];
    if (lhs == Rational(p.b(i))) answer.active.push_back(i);
  }
  return answer;
}

// Away from degeneracy: the exactly active rows are linearly independent with multipliers
// clearly positive, and no inactive row is nearly active.
bool NonDegenerate(const Problem& p, const ExactAnswer& exact) {
  const int n = static_cast<int>(p.h.rows());
  const int m = static_cast<int>(p.a.rows());
  VectorXd u(n);
  for (int k = 0; k < n; ++k) u(k) = CGAL::to_double(exact.u[static_cast<size_t>(k)]);
  double lambda_max = 0.0;
  for (double l : exact.lambda) lambda_max = std::max(lambda_max, l);
  std::vector<char> is_active(static_cast<size_t>(m), 0);
  for (int i : exact.active) {
    is_active[static_cast<size_t>(i)] = 1;
    const double norm = p.a.row(i).norm();
    if (norm == 0.0 || exact.lambda[static_cast<size_t>(i)] * norm <= 1e-7 * (1.0 + lambda_max))
      return false;
  }
  if (!exact.active.empty()) {
    MatrixXd normals(static_cast<Eigen::Index>(exact.active.size()), n);
    for (size_t r = 0; r < exact.active.size(); ++r)
      normals.row(static_cast<Eigen::Index>(r)) =
          p.a.row(exact.active[r]) / p.a.row(exact.active[r]).norm();
    Eigen::JacobiSVD<MatrixXd> svd(normals);
    if (svd.singularValues().minCoeff() < 1e-6 || normals.rows() > n) return false;
  }
  for (int i = 0; i < m; ++i) {
    const double norm = p.a.row(i).norm();
    if (is_active[static_cast<size_t>(i)] || norm == 0.0) continue;
    const double slack = (p.b(i) - p.a.row(i).dot(u)) / norm;
    if (slack < 1e-7 * (1.0 + std::abs(p.b(i)) / norm + u.norm())) return false;
  }
  return true;
}

TEST(QpSolver, AgreesWithCgalsExactSolverOnRandomProblems) {
  constexpr int kProblems = 2400;
  QpSolver solver(7, 40);
  std::mt19937_64 rng(14);
  int feasibility_agreements = 0;
  int infeasible = 0;
  int conflicts_confirmed = 0;
  int infeasible_by_kind[kKinds] = {};
  int compared_active_sets = 0;
  int active_set_agreements = 0;
  double max_relative_error = 0.0;
  double max_violation = 0.0;
  int max_iterations = 0;
  for (int index = 0; index < kProblems; ++index) {
    const Problem p = RandomProblem(index, rng);
    const int n = static_cast<int>(p.h.rows());
    VectorXd u(n);
    const QpStatus status = solver.Solve(p.h, p.g, p.a, p.b, u);
    const ExactAnswer exact = SolveExactly(p);
    max_iterations = std::max(max_iterations, solver.iterations());
    ASSERT_TRUE(status == QpStatus::kOptimal || status == QpStatus::kInfeasible)
        << "problem " << index << ": " << ToString(status);
    const bool agree = (status == QpStatus::kInfeasible) == exact.infeasible;
    EXPECT_TRUE(agree) << "problem " << index << " (kind " << index % kKinds << ", n " << n
                       << ", m " << p.a.rows() << "): solver says " << ToString(status);
    feasibility_agreements += agree ? 1 : 0;
    if (!agree && std::getenv("QP_DEBUG")) {  // QP_DEBUG=1: print the problem that disagrees
      std::cout.precision(17);
      std::cout << "H=\n"
                << p.h << "\ng=" << p.g.transpose() << "\nA=\n"
                << p.a << "\nb=" << p.b.transpose() << "\nactive:";
      for (int i : solver.active_set()) std::cout << " " << i;
      std::cout << " infeasible_row " << solver.infeasible_row() << " iters " << solver.iterations()
                << "\nexact u:";
      for (auto& v : exact.u) std::cout << " " << CGAL::to_double(v);
      std::cout << "\n";
    }
    if (exact.infeasible) ++infeasible, ++infeasible_by_kind[index % kKinds];
    if (agree && exact.infeasible) {
      // The reported conflict (active rows and the row that could not enter) is itself
      // infeasible, exactly.
      Problem subset{p.h, p.g, MatrixXd(0, n), VectorXd(0)};
      std::vector<int> conflict(solver.active_set().begin(), solver.active_set().end());
      conflict.push_back(solver.infeasible_row());
      subset.a.resize(static_cast<Eigen::Index>(conflict.size()), n);
      subset.b.resize(static_cast<Eigen::Index>(conflict.size()));
      for (size_t r = 0; r < conflict.size(); ++r) {
        subset.a.row(static_cast<Eigen::Index>(r)) = p.a.row(conflict[r]);
        subset.b(static_cast<Eigen::Index>(r)) = p.b(conflict[r]);
      }
      const bool conflict_infeasible = SolveExactly(subset).infeasible;
      EXPECT_TRUE(conflict_infeasible) << "problem " << index << ": the conflict is feasible";
      conflicts_confirmed += conflict_infeasible ? 1 : 0;
    }
    if (!agree || exact.infeasible) continue;
    // Objective of the returned u, evaluated exactly, against the exact optimum; the scale is
    // the larger of |f*| and |f_unconstrained| = ½gᵀH⁻¹g.
    std::vector<Rational> ur;
    for (int k = 0; k < n; ++k) ur.emplace_back(u(k));
    const double difference = CGAL::to_double(ExactObjective(p, ur) - exact.objective);
    const double f_star = CGAL::to_double(exact.objective);
    const double f_free = 0.5 * p.g.dot(p.h.ldlt().solve(p.g));
    const double scale = std::max(std::abs(f_star), std::abs(f_free));
    const double relative = scale > 0.0 ? std::abs(difference) / scale : std::abs(difference);
    EXPECT_LE(relative, 1e-9) << "problem " << index;
    max_relative_error = std::max(max_relative_error, relative);
    EXPECT_NEAR(solver.objective(), f_star, 1e-9 * std::max(scale, 1e-300)) << "problem " << index;
    for (int i = 0; i < p.a.rows(); ++i) {
      const double norm = p.a.row(i).norm();
      if (norm == 0.0) continue;
      const double violation = (p.a.row(i).dot(u) - p.b(i)) / norm;
      max_violation =
          std::max(max_violation, violation / (1.0 + std::abs(p.b(i)) / norm + u.norm()));
    }
    if (NonDegenerate(p, exact)) {
      ++compared_active_sets;
      std::vector<int> ours(solver.active_set().begin(), solver.active_set().end());
      std::sort(ours.begin(), ours.end());
      const bool same = ours == exact.active;
      EXPECT_TRUE(same) << "problem " << index << ": active sets differ";
      active_set_agreements += same ? 1 : 0;
    }
  }
  EXPECT_LE(max_violation, 1e-9);
  EXPECT_GE(infeasible, kProblems / 10);
  EXPECT_GE(compared_active_sets, (kProblems - infeasible) / 2);
  std::printf(
      "%d problems (%d infeasible): feasibility verdicts agree on %d; max relative objective "
      "error %.3g; active sets compared %d, agree %d; max relative violation %.3g; max "
      "iterations %d\n",
      kProblems, infeasible, feasibility_agreements, max_relative_error, compared_active_sets,
      active_set_agreements, max_violation, max_iterations);
  std::printf("infeasible: the reported conflict is exactly infeasible in %d of %d\n",
              conflicts_confirmed, infeasible);
  std::printf("infeasible per kind (of %d each):", kProblems / kKinds);
  for (int k : infeasible_by_kind) std::printf(" %d", k);
  std::printf("\n");
}

}  // namespace
}  // namespace ccert::controller
