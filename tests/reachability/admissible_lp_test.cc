// Tests of reachability/admissible_lp.h: hand examples with known margins, random polytopes
// where the fast and the exact verdicts must agree (Farkas certificates re-checked here in
// GMP rationals), zero-margin polytopes that only the exact path may decide, and minimality
// of every reported conflict.
#include "reachability/admissible_lp.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Kind = ConflictMember::Kind;

// A polytope a u ≤ b owned by the test.
struct Rows {
  int n = 0;
  std::vector<double> a;
  std::vector<double> b;
  std::vector<constraints::Truth> active;
  void Add(std::vector<double> row, double rhs) {
    a.insert(a.end(), row.begin(), row.end());
    b.push_back(rhs);
  }
  int m() const { return static_cast<int>(b.size()); }
  AdmissibleRowsView View() const { return AdmissibleRowsView{n, a, b, active}; }
};

FastLpResult Fast(const Rows& rows, const LpBounds& bounds = {}) {
  LpWorkspace workspace(rows.n, std::max(rows.m(), 1));
  return ChebyshevMargin(rows.View(), bounds, &workspace);
}

// The conflict as explicit rows (box faces become rows), with no box.
Rows ConflictRows(const Rows& rows, const LpBounds& bounds, const ExactLpResult& exact,
                  int skip = -1) {
  Rows out;
  out.n = rows.n;
  const size_t n = static_cast<size_t>(rows.n);
  for (size_t k = 0; k < exact.conflict.size(); ++k) {
    if (static_cast<int>(k) == skip) continue;
    const ConflictMember& c = exact.conflict[k];
    if (c.kind == Kind::kRow) {
      const size_t i = static_cast<size_t>(c.index);
      out.Add(std::vector<double>(rows.a.begin() + static_cast<long>(i * n),
                                  rows.a.begin() + static_cast<long>((i + 1) * n)),
              rows.b[i]);
    } else {
      std::vector<double> row(n, 0.0);
      row[static_cast<size_t>(c.index)] = c.kind == Kind::kUpperBound ? 1.0 : -1.0;
      out.Add(row, bounds.u_bound[static_cast<size_t>(c.index)]);
    }
  }
  return out;
}

// Σλ a = 0, Σλ b < 0, λ > 0 in exact rationals over the conflict's rows.
::testing::AssertionResult FarkasCertifies(const Rows& rows, const LpBounds& bounds,
                                           const ExactLpResult& exact) {
  if (exact.conflict.empty()) return ::testing::AssertionFailure() << "no conflict";
  const Rows c = ConflictRows(rows, bounds, exact);
  const size_t n = static_cast<size_t>(rows.n);
  std::vector<mpq_class> sum_a(n, mpq_class(0));
  mpq_class sum_b = 0;
  for (size_t k = 0; k < exact.conflict.size(); ++k) {
    const mpq_class lambda(exact.conflict[k].multiplier);
    if (sgn(lambda) <= 0) return ::testing::AssertionFailure() << "λ_" << k << " ≤ 0";
    for (size_t j = 0; j < n; ++j) sum_a[j] += lambda * mpq_class(c.a[k * n + j]);
    sum_b += lambda * mpq_class(c.b[k]);
  }
  for (size_t j = 0; j < n; ++j)
    if (sgn(sum_a[j]) != 0) return ::testing::AssertionFailure() << "Σλa_" << j << " ≠ 0";
  if (sgn(sum_b) >= 0) return ::testing::AssertionFailure() << "Σλb = " << sum_b << " ≥ 0";
  return ::testing::AssertionSuccess();
}

// The conflict is infeasible and dropping any one member makes it feasible (exact).
::testing::AssertionResult ConflictIsMinimal(const Rows& rows, const LpBounds& bounds,
                                             const ExactLpResult& exact) {
  if (!ExactEmptiness(ConflictRows(rows, bounds, exact).View(), {}).empty)
    return ::testing::AssertionFailure() << "the conflict alone is feasible";
  for (size_t k = 0; k < exact.conflict.size(); ++k) {
    if (ExactEmptiness(ConflictRows(rows, bounds, exact, static_cast<int>(k)).View(), {}).empty)
      return ::testing::AssertionFailure() << "still empty without member " << k;
  }
  return ::testing::AssertionSuccess();
}

// Largest violation of a_i u + r‖a_i‖ ≤ b_i, relative to ‖a_i‖ + |b_i| + 1.
double WorstViolation(const Rows& rows, const FastLpResult& fast, double r) {
  double worst = -kInf;
  const size_t n = static_cast<size_t>(rows.n);
  for (size_t i = 0; i < static_cast<size_t>(rows.m()); ++i) {
    if (rows.b[i] == kInf) continue;
    double au = 0.0;
    double norm = 0.0;
    for (size_t j = 0; j < n; ++j) {
      au += rows.a[i * n + j] * fast.u[j];
      norm += rows.a[i * n + j] * rows.a[i * n + j];
    }
    norm = std::sqrt(norm);
    worst = std::max(worst, (au + r * norm - rows.b[i]) / (norm + std::abs(rows.b[i]) + 1.0));
  }
  return worst;
}

Rows Box(int n, double half_width) {
  Rows rows;
  rows.n = n;
  for (int j = 0; j < n; ++j) {
    std::vector<double> e(static_cast<size_t>(n), 0.0);
    e[static_cast<size_t>(j)] = 1.0;
    rows.Add(e, half_width);
    e[static_cast<size_t>(j)] = -1.0;
    rows.Add(e, half_width);
  }
  return rows;
}

TEST(ChebyshevMargin, OfTheUnitBoxIsOneAtTheCentre) {
  const Rows box = Box(3, 1.0);
  const FastLpResult fast = Fast(box);
  EXPECT_EQ(fast.status, FastLpStatus::kOptimal);
  EXPECT_NEAR(fast.margin, 1.0, 1e-12);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(fast.u[static_cast<size_t>(j)], 0.0, 1e-12);
  const ExactLpResult exact = ExactEmptiness(box.View(), {});
  EXPECT_FALSE(exact.empty);
  EXPECT_EQ(exact.shape, ExactShape::kFullDimensional);
  EXPECT_EQ(exact.dimension, 3);
}

// DESIGN.md §2: q = 0.99, q_M = 1, δt = 0.01, q̇ = 1.5, |q̈| = 2: F_P needs u ≤ 1.0 and F_A
// needs u ≥ 1.48, so C_A is empty with margin (1.0 − 1.48)/2 = −0.24 rad/s.
TEST(ExactEmptiness, NamesFPAndFAOfTheNaiveWitnessAsTheMinimalConflict) {
  const double q = 0.99, q_max = 1.0, q_min = -1.0, dt = 0.01, qd = 1.5, qdd = 2.0, v = 1.5;
  Rows rows;
  rows.n = 1;
  rows.Add({1.0}, (q_max - q) / dt);    // 0: F_P upper
  rows.Add({-1.0}, -(q_min - q) / dt);  // 1: F_P lower
  rows.Add({1.0}, v);                   // 2: F_V upper
  rows.Add({-1.0}, v);                  // 3: F_V lower
  rows.Add({1.0}, qd + qdd * dt);       // 4: F_A upper
  rows.Add({-1.0}, -(qd - qdd * dt));   // 5: F_A lower
  const FastLpResult fast = Fast(rows, LpBounds{{v}, 1e3});
  EXPECT_EQ(fast.status, FastLpStatus::kOptimal);
  EXPECT_NEAR(fast.margin, -0.24, 1e-12);
  EXPECT_TRUE(fast.empty());
  EXPECT_NEAR(fast.u[0], 1.24, 1e-12);
  const LpBounds bounds{{v}, 1e3};
  const ExactLpResult exact = ExactEmptiness(rows.View(), bounds);
  EXPECT_TRUE(exact.empty);
  EXPECT_EQ(exact.conflicting_rows, (std::vector<int>{0, 5}));
  EXPECT_TRUE(FarkasCertifies(rows, bounds, exact));
  EXPECT_TRUE(ConflictIsMinimal(rows, bounds, exact));
}

TEST(ChebyshevMargin, OfARightTriangleIsItsInradius) {
  Rows rows;
  rows.n = 2;
  rows.Add({-1.0, 0.0}, 0.0);
  rows.Add({0.0, -1.0}, 0.0);
  rows.Add({1.0, 1.0}, 1.0);
  const FastLpResult fast = Fast(rows, LpBounds{{10.0, 10.0}, 1e3});
  const double inradius = 1.0 / (2.0 + std::sqrt(2.0));
  EXPECT_EQ(fast.status, FastLpStatus::kOptimal);
  EXPECT_NEAR(fast.margin, inradius, 1e-12);
  EXPECT_NEAR(fast.u[0], inradius, 1e-12);
  EXPECT_NEAR(fast.u[1], inradius, 1e-12);
  EXPECT_EQ(ExactEmptiness(rows.View(), {}).shape, ExactShape::kFullDimensional);
}

TEST(ChebyshevMargin, IgnoresRedundantInactiveAndUnboundedRows) {
  Rows rows = Box(2, 1.0);
  rows.Add({1.0, 0.0}, 1.0);     // duplicate face
  rows.Add({2.0, 0.0}, 2.0);     // the same face scaled
  rows.Add({1.0, 1.0}, 5.0);     // redundant
  rows.Add({1.0, 0.0}, kInf);    // no bound
  rows.Add({0.0, 0.0}, 0.5);     // a = 0, b ≥ 0: always holds
  rows.Add({1.0, 0.0}, -100.0);  // would empty the set, but inactive
  rows.active.assign(static_cast<size_t>(rows.m()), constraints::Truth::kTrue);
  rows.active.back() = constraints::Truth::kFalse;
  const FastLpResult fast = Fast(rows);
  EXPECT_EQ(fast.status, FastLpStatus::kOptimal);
  EXPECT_NEAR(fast.margin, 1.0, 1e-12);
  EXPECT_EQ(ExactEmptiness(rows.View(), {}).shape, ExactShape::kFullDimensional);
}

TEST(ChebyshevMargin, CallsARowWithZeroCoefficientsAndNegativeBoundInfeasible) {
  Rows rows = Box(2, 1.0);
  rows.Add({0.0, 0.0}, -1e-300);
  const FastLpResult fast = Fast(rows);
  EXPECT_EQ(fast.status, FastLpStatus::kInfeasible);
  EXPECT_TRUE(fast.empty());
  const ExactLpResult exact = ExactEmptiness(rows.View(), {});
  EXPECT_TRUE(exact.empty);
  EXPECT_EQ(exact.conflicting_rows, (std::vector<int>{4}));
  EXPECT_TRUE(FarkasCertifies(rows, {}, exact));
}

TEST(ChebyshevMargin, ReachesTheCapOnAnUnboundedSetAndTheBoxOtherwise) {
  Rows rows;
  rows.n = 2;
  rows.Add({1.0, 0.0}, 0.0);  // u_0 ≤ 0 only
  const FastLpResult capped = Fast(rows, LpBounds{{}, 7.0});
  EXPECT_EQ(capped.status, FastLpStatus::kCapped);
  EXPECT_EQ(capped.margin, 7.0);
  EXPECT_FALSE(capped.empty());
  const FastLpResult boxed = Fast(rows, LpBounds{{2.0, 2.0}, 1e3});
  EXPECT_EQ(boxed.status, FastLpStatus::kOptimal);
  EXPECT_NEAR(boxed.margin, 2.0, 1e-12);  // the centre u_0 = −2 sits on the box face
  EXPECT_NEAR(boxed.u[0], -2.0, 1e-12);
}

TEST(ExactEmptiness, PutsABoxFaceIntoTheConflictWhenTheBoxEmptiesTheSet) {
  Rows rows;
  rows.n = 2;
  rows.Add({-1.0, 0.0}, -2.0);  // u_0 ≥ 2
  rows.Add({0.0, 1.0}, 1.0);
  const LpBounds bounds{{1.5, 1.5}, 1e3};
  EXPECT_TRUE(Fast(rows, bounds).empty());
  const ExactLpResult exact = ExactEmptiness(rows.View(), bounds);
  ASSERT_TRUE(exact.empty);
  ASSERT_EQ(exact.conflict.size(), 2u);
  EXPECT_EQ(exact.conflicting_rows, (std::vector<int>{0}));
  const bool has_upper_face = std::any_of(
      exact.conflict.begin(), exact.conflict.end(),
      [](const ConflictMember& c) { return c.kind == Kind::kUpperBound && c.index == 0; });
  EXPECT_TRUE(has_upper_face);
  EXPECT_TRUE(FarkasCertifies(rows, bounds, exact));
  EXPECT_TRUE(ConflictIsMinimal(rows, bounds, exact));
}

TEST(ChebyshevMargin, ReportsBadInputInsteadOfThrowing) {
  const Rows box = Box(2, 1.0);
  LpWorkspace small(2, 3);
  EXPECT_EQ(ChebyshevMargin(box.View(), {}, &small).status, FastLpStatus::kBadInput);
  LpWorkspace other(3, 10);
  EXPECT_EQ(ChebyshevMargin(box.View(), {}, &other).status, FastLpStatus::kBadInput);
  LpWorkspace fine(2, 10);
  EXPECT_EQ(ChebyshevMargin(box.View(), LpBounds{{1.0}, 1e3}, &fine).status,
            FastLpStatus::kBadInput);
  Rows nan = box;
  nan.b[0] = std::nan("");
  EXPECT_EQ(ChebyshevMargin(nan.View(), {}, &fine).status, FastLpStatus::kNumericalTrouble);
  EXPECT_THROW(ExactEmptiness(nan.View(), {}), std::invalid_argument);
}

// Zero margin: u ≤ c and u ≥ c with c a double is exactly the point {c}. Only the exact path
// may decide; the fast margin is only asked to be within its tolerance of 0.
TEST(ExactEmptiness, DecidesThatTwoOpposedRowsThroughOneDoubleMeetInAPoint) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double c = value(rng);
    Rows rows;
    rows.n = 1;
    rows.Add({1.0}, c);
    rows.Add({-1.0}, -c);
    const ExactLpResult exact = ExactEmptiness(rows.View(), LpBounds{{5.0}, 1e3});
    EXPECT_FALSE(exact.empty) << c;
    EXPECT_EQ(exact.shape, ExactShape::kNoInterior) << c;
    EXPECT_EQ(exact.dimension, 0) << c;
    const FastLpResult fast = Fast(rows, LpBounds{{5.0}, 1e3});
    EXPECT_EQ(fast.status, FastLpStatus::kOptimal);
    EXPECT_LE(std::abs(fast.margin), 1e-12 * (1.0 + std::abs(c))) << c;
    // One ulp apart: exactly empty, and the conflict is the two rows.
    rows.b[1] = -std::nextafter(c, kInf);
    const ExactLpResult apart = ExactEmptiness(rows.View(), {});
    EXPECT_TRUE(apart.empty) << c;
    EXPECT_EQ(apart.conflicting_rows, (std::vector<int>{0, 1}));
    EXPECT_TRUE(FarkasCertifies(rows, {}, apart));
  }
}

// A tilted hyperplane a·u = b (rows a u ≤ b and −a u ≤ −b: negation is exact) inside a box,
// and a point fixed by n pairs plus random rows through it: non-empty without interior.
TEST(ExactEmptiness, GivesTheDimensionOfHyperplanesAndPointsWithoutInterior) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + trial % 5;
    Rows rows = Box(n, 2.0);
    std::vector<double> a(static_cast<size_t>(n));
    for (double& x : a) x = normal(rng);
    const double b = 0.1 * normal(rng);
    rows.Add(a, b);
    std::vector<double> minus_a = a;
    for (double& x : minus_a) x = -x;
    rows.Add(minus_a, -b);
    const ExactLpResult exact = ExactEmptiness(rows.View(), {});
    EXPECT_FALSE(exact.empty);
    EXPECT_EQ(exact.shape, ExactShape::kNoInterior);
    EXPECT_EQ(exact.dimension, n - 1);
    const FastLpResult fast = Fast(rows);
    EXPECT_LE(std::abs(fast.margin), 1e-9);
  }
  // A point with integer coordinates: n opposed pairs and integer rows through it (a·p is
  // exact in doubles), plus rows that keep a positive slack there.
  std::uniform_int_distribution<int> small(-3, 3);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 6;
    std::vector<double> point(static_cast<size_t>(n));
    for (double& x : point) x = small(rng);
    Rows rows;
    rows.n = n;
    for (int i = 0; i < 3 * n; ++i) {
      std::vector<double> a(static_cast<size_t>(n));
      double ap = 0.0;
      for (size_t j = 0; j < a.size(); ++j) {
        a[j] = small(rng);
        ap += a[j] * point[j];
      }
      rows.Add(a, ap + (i % 3 == 0 ? 1.0 : 0.0));
    }
    for (int j = 0; j < n; ++j) {
      std::vector<double> e(static_cast<size_t>(n), 0.0);
      e[static_cast<size_t>(j)] = 1.0;
      rows.Add(e, point[static_cast<size_t>(j)]);
      e[static_cast<size_t>(j)] = -1.0;
      rows.Add(e, -point[static_cast<size_t>(j)]);
    }
    const ExactLpResult exact = ExactEmptiness(rows.View(), {});
    EXPECT_FALSE(exact.empty) << trial;
    EXPECT_EQ(exact.dimension, 0) << trial;
  }
}

// A random polytope in R^n (n in [1, 7], m up to 30): rows around a random centre with
// offsets that make about half of them empty; u in a box of half-width 10.
Rows RandomPolytope(std::mt19937& rng) {
  std::uniform_int_distribution<int> dim(1, 7);
  std::uniform_int_distribution<int> count(1, 30);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Rows rows;
  rows.n = dim(rng);
  const int m = count(rng);
  const double lowest_offset = unit(rng) < 0.5 ? 0.05 : -0.6;
  std::vector<double> centre(static_cast<size_t>(rows.n));
  for (double& x : centre) x = 2.0 * normal(rng);
  for (int i = 0; i < m; ++i) {
    std::vector<double> a(static_cast<size_t>(rows.n));
    double norm = 0.0, ac = 0.0;
    for (size_t j = 0; j < a.size(); ++j) {
      a[j] = unit(rng) < 0.3 ? 0.0 : normal(rng) * (unit(rng) < 0.2 ? 50.0 : 1.0);
      norm += a[j] * a[j];
      ac += a[j] * centre[j];
    }
    norm = std::sqrt(norm);
    const double offset = lowest_offset + (1.0 - lowest_offset) * unit(rng);
    rows.Add(a, ac + offset * norm);
  }
  return rows;
}

TEST(AdmissibleLp, FastAndExactVerdictsAgreeOnThousandsOfRandomPolytopes) {
  std::mt19937 rng(42);
  const LpBounds bounds{std::vector<double>(7, 10.0), 1e3};
  int empty = 0, non_empty = 0, near_zero = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Rows rows = RandomPolytope(rng);
    LpBounds b = bounds;
    b.u_bound.resize(static_cast<size_t>(rows.n));
    LpWorkspace workspace(rows.n, 30);
    const FastLpResult fast = ChebyshevMargin(rows.View(), b, &workspace);
    // kCapped: every row has a = 0 (the set is the whole box).
    ASSERT_TRUE(fast.status == FastLpStatus::kOptimal || fast.status == FastLpStatus::kInfeasible ||
                fast.status == FastLpStatus::kCapped)
        << "trial " << trial << " status " << static_cast<int>(fast.status);
    if (fast.status != FastLpStatus::kInfeasible) {
      // The maximiser keeps the ball of radius r* inside every row, and it lies in the box.
      EXPECT_LE(WorstViolation(rows, fast, fast.margin), 1e-9) << "trial " << trial;
      for (int j = 0; j < rows.n; ++j) EXPECT_LE(std::abs(fast.u[static_cast<size_t>(j)]), 10.0);
    }
    if (std::abs(fast.margin) <= 1e-6) {
      ++near_zero;
      continue;
    }
    const ExactLpResult exact = ExactEmptiness(rows.View(), b);
    ASSERT_EQ(fast.empty(), exact.empty) << "trial " << trial << " margin " << fast.margin;
    if (exact.empty) {
      ++empty;
      EXPECT_TRUE(FarkasCertifies(rows, b, exact)) << "trial " << trial;
      EXPECT_TRUE(ConflictIsMinimal(rows, b, exact)) << "trial " << trial;
    } else {
      ++non_empty;
      EXPECT_EQ(exact.shape, ExactShape::kFullDimensional) << "trial " << trial;
    }
  }
  EXPECT_GT(empty, 500);
  EXPECT_GT(non_empty, 500);
  RecordProperty("empty", empty);
  RecordProperty("non_empty", non_empty);
  RecordProperty("near_zero", near_zero);
}

// Independent check of optimality in one and two dimensions: r* is attained at a vertex of
// the (n + 1)-dimensional LP, so enumerate every choice of n + 1 tight constraints.
double VertexEnumerationMargin(const Rows& rows, double u_bound, double cap) {
  const int n = rows.n;
  const int d = n + 1;
  std::vector<std::vector<double>> g;  // rows (â, 1), box faces (±e_j, 0), cap (0, 1)
  std::vector<double> h;
  for (int i = 0; i < rows.m(); ++i) {
    double norm = 0.0;
    for (int j = 0; j < n; ++j)
      norm += rows.a[static_cast<size_t>(i * n + j)] * rows.a[static_cast<size_t>(i * n + j)];
    norm = std::sqrt(norm);
    if (norm == 0.0) continue;
    std::vector<double> row(static_cast<size_t>(d), 1.0);
    for (int j = 0; j < n; ++j)
      row[static_cast<size_t>(j)] = rows.a[static_cast<size_t>(i * n + j)] / norm;
    g.push_back(row);
    h.push_back(rows.b[static_cast<size_t>(i)] / norm);
  }
  for (int j = 0; j < n; ++j) {
    for (double s : {1.0, -1.0}) {
      std::vector<double> row(static_cast<size_t>(d), 0.0);
      row[static_cast<size_t>(j)] = s;
      g.push_back(row);
      h.push_back(u_bound);
    }
  }
  std::vector<double> cap_row(static_cast<size_t>(d), 0.0);
  cap_row.back() = 1.0;
  g.push_back(cap_row);
  h.push_back(cap);
  const int k = static_cast<int>(g.size());
  double best = -kInf;
  std::vector<int> pick(static_cast<size_t>(d));
  // Enumerate d-subsets by nested index vectors.
  for (int i = 0; i < d; ++i) pick[static_cast<size_t>(i)] = i;
  for (;;) {
    // Solve the d × d system by Gaussian elimination.
    std::vector<double> m(static_cast<size_t>(d * (d + 1)));
    for (int r = 0; r < d; ++r) {
      for (int c = 0; c < d; ++c)
        m[static_cast<size_t>(r * (d + 1) + c)] =
            g[static_cast<size_t>(pick[static_cast<size_t>(r)])][static_cast<size_t>(c)];
      m[static_cast<size_t>(r * (d + 1) + d)] =
          h[static_cast<size_t>(pick[static_cast<size_t>(r)])];
    }
    bool singular = false;
    for (int c = 0; c < d && !singular; ++c) {
      int p = c;
      for (int r = c + 1; r < d; ++r)
        if (std::abs(m[static_cast<size_t>(r * (d + 1) + c)]) >
            std::abs(m[static_cast<size_t>(p * (d + 1) + c)]))
          p = r;
      if (std::abs(m[static_cast<size_t>(p * (d + 1) + c)]) < 1e-12) {
        singular = true;
        break;
      }
      for (int j = 0; j <= d; ++j)
        std::swap(m[static_cast<size_t>(c * (d + 1) + j)], m[static_cast<size_t>(p * (d + 1) + j)]);
      for (int r = 0; r < d; ++r) {
        if (r == c) continue;
        const double f =
            m[static_cast<size_t>(r * (d + 1) + c)] / m[static_cast<size_t>(c * (d + 1) + c)];
        for (int j = 0; j <= d; ++j)
          m[static_cast<size_t>(r * (d + 1) + j)] -= f * m[static_cast<size_t>(c * (d + 1) + j)];
      }
    }
    if (!singular) {
      std::vector<double> x(static_cast<size_t>(d));
      for (int r = 0; r < d; ++r)
        x[static_cast<size_t>(r)] =
            m[static_cast<size_t>(r * (d + 1) + d)] / m[static_cast<size_t>(r * (d + 1) + r)];
      bool feasible = true;
      for (int q = 0; q < k && feasible; ++q) {
        double s = 0.0;
        for (int c = 0; c < d; ++c)
          s += g[static_cast<size_t>(q)][static_cast<size_t>(c)] * x[static_cast<size_t>(c)];
        feasible = s <= h[static_cast<size_t>(q)] + 1e-9;
      }
      if (feasible) best = std::max(best, x.back());
    }
    int i = d - 1;
    while (i >= 0 && pick[static_cast<size_t>(i)] == k - d + i) --i;
    if (i < 0) break;
    ++pick[static_cast<size_t>(i)];
    for (int j = i + 1; j < d; ++j)
      pick[static_cast<size_t>(j)] = pick[static_cast<size_t>(j - 1)] + 1;
  }
  return best;
}

TEST(ChebyshevMargin, EqualsVertexEnumerationInOneAndTwoDimensions) {
  std::mt19937 rng(1234);
  int checked = 0;
  for (int trial = 0; trial < 5000 && checked < 300; ++trial) {
    Rows rows = RandomPolytope(rng);
    if (rows.n > 2 || rows.m() > 14) continue;
    const LpBounds bounds{std::vector<double>(static_cast<size_t>(rows.n), 10.0), 1e3};
    const FastLpResult fast = Fast(rows, bounds);
    if (fast.status != FastLpStatus::kOptimal) continue;
    EXPECT_NEAR(fast.margin, VertexEnumerationMargin(rows, 10.0, 1e3), 1e-9) << "trial " << trial;
    ++checked;
  }
  EXPECT_GE(checked, 100);
}

// Degenerate vertices: many rows through one point (a cone of 30 rows at the origin) and
// duplicated rows must not make the simplex cycle.
TEST(ChebyshevMargin, TerminatesOnHighlyDegenerateVertices) {
  std::mt19937 rng(99);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Rows rows;
    rows.n = 6;
    for (int i = 0; i < 30; ++i) {
      std::vector<double> a(6);
      for (double& x : a) x = std::round(2.0 * normal(rng));
      rows.Add(a, 0.0);
      if (i % 3 == 0) rows.Add(a, 0.0);
    }
    LpWorkspace workspace(6, 60);
    const FastLpResult fast =
        ChebyshevMargin(rows.View(), LpBounds{std::vector<double>(6, 1.0), 1e3}, &workspace);
    ASSERT_EQ(fast.status, FastLpStatus::kOptimal) << trial;
    EXPECT_GE(fast.margin, -1e-12);  // u = 0 is feasible
    // The exact side tests every tight row for an implicit equality here (~40 solves): a
    // quarter of the trials suffice.
    if (trial % 4 != 0) continue;
    const ExactLpResult exact =
        ExactEmptiness(rows.View(), LpBounds{std::vector<double>(6, 1.0), 1e3});
    EXPECT_FALSE(exact.empty);
    if (fast.margin > 1e-6) {
      EXPECT_EQ(exact.shape, ExactShape::kFullDimensional);
    }
  }
}

}  // namespace
}  // namespace ccert::reachability
