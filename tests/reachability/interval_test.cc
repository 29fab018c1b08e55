// Interval arithmetic encloses the exact result: checked against GMP rationals (mpq_class)
// on random inputs, plus the special cases (division by 0, infinities, clamped sqrt).
#include "reachability/interval.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Random doubles over many magnitudes and both signs, with exact small values mixed in.
double RandomDouble(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30), kind(0, 9);
  const int k = kind(rng);
  if (k == 0) return 0.0;
  if (k == 1) return static_cast<double>(std::uniform_int_distribution<int>(-8, 8)(rng));
  return std::ldexp(mantissa(rng), exponent(rng));
}

Interval RandomInterval(std::mt19937_64& rng) {
  double a = RandomDouble(rng), b = RandomDouble(rng);
  if (std::uniform_int_distribution<int>(0, 4)(rng) == 0) b = a;  // points too
  return Interval(std::min(a, b), std::max(a, b));
}

double PointIn(const Interval& x, std::mt19937_64& rng) {
  const int k = std::uniform_int_distribution<int>(0, 2)(rng);
  if (k == 0) return x.lower();
  if (k == 1) return x.upper();
  return std::clamp(
      x.lower() + std::uniform_real_distribution<double>(0, 1)(rng) * (x.upper() - x.lower()),
      x.lower(), x.upper());
}

::testing::AssertionResult Encloses(const Interval& r, const mpq_class& exact) {
  const bool above_lower =
      r.lower() == -kInf || (std::isfinite(r.lower()) && mpq_class(r.lower()) <= exact);
  const bool below_upper =
      r.upper() == kInf || (std::isfinite(r.upper()) && exact <= mpq_class(r.upper()));
  if (above_lower && below_upper) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << r.ToString() << " misses " << exact.get_d();
}

TEST(IntervalArithmetic, EnclosesExactRationalResultsOfTheFourOperations) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 20000; ++trial) {
    const Interval a = RandomInterval(rng), b = RandomInterval(rng);
    const double x = PointIn(a, rng), y = PointIn(b, rng);
    const mpq_class qx(x), qy(y);
    EXPECT_TRUE(Encloses(a + b, qx + qy));
    EXPECT_TRUE(Encloses(a - b, qx - qy));
    EXPECT_TRUE(Encloses(a * b, qx * qy));
    if (y != 0.0) {
      EXPECT_TRUE(Encloses(a / b, qx / qy));
    }
    EXPECT_TRUE(Encloses(-a, -qx));
  }
}

// The product and quotient pick their extreme endpoint combination from the signs: the result
// lies within the hull of the four outward-rounded endpoint results (equal to it except where
// an endpoint product underflows to 0) and encloses every exact endpoint result.
TEST(IntervalArithmetic, ProductAndQuotientAreAsTightAsTheHullOfTheEndpointResults) {
  std::mt19937_64 rng(7);
  const double specials[] = {0.0, -0.0, 1.0, -1.0, kInf, -kInf, 1e-310, -3.5};
  std::uniform_int_distribution<int> which(0, 15);
  auto pick = [&] {
    const int i = which(rng);
    return i < 8 ? specials[i] : RandomDouble(rng);
  };
  auto within = [](const Interval& r, double lo, double hi) {
    return lo <= r.lower() && r.upper() <= hi;
  };
  auto encloses_endpoint = [&](const Interval& r, double x, double y, bool divide) {
    if (std::isinf(x) || std::isinf(y)) return true;  // limits: the hull test covers them
    const mpq_class exact =
        divide ? mpq_class(mpq_class(x) / mpq_class(y)) : mpq_class(mpq_class(x) * mpq_class(y));
    return static_cast<bool>(Encloses(r, exact));
  };
  for (int trial = 0; trial < 50000; ++trial) {
    const double v[4] = {pick(), pick(), pick(), pick()};
    const Interval a(std::min(v[0], v[1]), std::max(v[0], v[1]));
    const Interval b(std::min(v[2], v[3]), std::max(v[2], v[3]));
    double lo = kInf, hi = -kInf;
    for (double x : {a.lower(), a.upper()}) {
      for (double y : {b.lower(), b.upper()}) {
        const bool zero = x == 0.0 || y == 0.0;
        lo = std::min(lo, zero ? 0.0 : std::nextafter(x * y, -kInf));
        hi = std::max(hi, zero ? 0.0 : std::nextafter(x * y, kInf));
      }
    }
    const Interval product = a * b;
    EXPECT_TRUE(within(product, lo, hi)) << a.ToString() << " * " << b.ToString();
    for (double x : {a.lower(), a.upper()})
      for (double y : {b.lower(), b.upper()})
        EXPECT_TRUE(encloses_endpoint(product, x, y, false))
            << a.ToString() << " * " << b.ToString();
    if (b.ContainsZero()) continue;
    bool no_limit = false;
    lo = kInf, hi = -kInf;
    for (double x : {a.lower(), a.upper()}) {
      for (double y : {b.lower(), b.upper()}) {
        if (std::isinf(x) && std::isinf(y)) no_limit = true;
        lo = std::min(lo, std::nextafter(x / y, -kInf));
        hi = std::max(hi, std::nextafter(x / y, kInf));
      }
    }
    const Interval quotient = a / b;
    if (no_limit) {
      EXPECT_EQ(quotient.lower(), -kInf);
      EXPECT_EQ(quotient.upper(), kInf);
      continue;
    }
    EXPECT_TRUE(within(quotient, lo, hi)) << a.ToString() << " / " << b.ToString();
    for (double x : {a.lower(), a.upper()})
      for (double y : {b.lower(), b.upper()})
        EXPECT_TRUE(encloses_endpoint(quotient, x, y, true))
            << a.ToString() << " / " << b.ToString();
  }
}

TEST(IntervalArithmetic, EnclosesExactPowersAbsMinMaxFloorCeil) {
  std::mt19937_64 rng(43);
  for (int trial = 0; trial < 5000; ++trial) {
    const Interval a = RandomInterval(rng), b = RandomInterval(rng);
    const double x = PointIn(a, rng), y = PointIn(b, rng);
    const mpq_class qx(x);
    mpq_class power = 1;
    for (int n = 1; n <= 7; ++n) {
      power *= qx;
      EXPECT_TRUE(Encloses(pow(a, n), power)) << "n = " << n;
      if (x != 0.0) {
        EXPECT_TRUE(Encloses(pow(a, -n), 1 / power)) << "n = " << -n;
      }
    }
    EXPECT_TRUE(Encloses(pow(a, 0), 1));
    EXPECT_TRUE(Encloses(abs(a), abs(qx)));
    EXPECT_TRUE(Encloses(fmin(a, b), std::min(qx, mpq_class(y))));
    EXPECT_TRUE(Encloses(fmax(a, b), std::max(qx, mpq_class(y))));
    EXPECT_TRUE(Encloses(floor(a), mpq_class(std::floor(x))));
    EXPECT_TRUE(Encloses(ceil(a), mpq_class(std::ceil(x))));
  }
}

TEST(IntervalArithmetic, EvenPowerOfAnIntervalAroundZeroStartsAtZero) {
  const Interval r = pow(Interval(-1.0, 2.0), 2);
  EXPECT_EQ(r.lower(), 0.0);
  EXPECT_TRUE(r.Contains(4.0));
  EXPECT_LT(r.upper(), 4.0 + 1e-14);
}

TEST(IntervalSqrt, EnclosesTheExactRootOfEveryNonNegativePoint) {
  std::mt19937_64 rng(44);
  for (int trial = 0; trial < 20000; ++trial) {
    Interval a = abs(RandomInterval(rng));
    const double x = PointIn(a, rng);
    const Interval r = sqrt(a);
    // lower² ≤ x ≤ upper², exactly.
    EXPECT_LE(mpq_class(r.lower()) * mpq_class(r.lower()), mpq_class(x));
    EXPECT_GE(mpq_class(r.upper()) * mpq_class(r.upper()), mpq_class(x));
    EXPECT_GE(r.lower(), 0.0);
  }
}

TEST(IntervalSqrt, ClampsNegativeInputsToZero) {
  EXPECT_EQ(sqrt(Interval(-4.0, -1.0)).lower(), 0.0);
  EXPECT_EQ(sqrt(Interval(-4.0, -1.0)).upper(), 0.0);
  const Interval r = sqrt(Interval(-4.0, 4.0));
  EXPECT_EQ(r.lower(), 0.0);
  EXPECT_TRUE(r.Contains(2.0));
}

TEST(IntervalDivision, ByAnIntervalContainingZeroIsTheEntireLine) {
  const Interval r = Interval(1.0, 2.0) / Interval(-1.0, 1.0);
  EXPECT_EQ(r.lower(), -kInf);
  EXPECT_EQ(r.upper(), kInf);
  EXPECT_EQ((Interval(1.0) / Interval(0.0)).upper(), kInf);
}

TEST(IntervalArithmetic, NeverProducesNaNWithInfiniteBounds) {
  const Interval e = Interval::Entire();
  const Interval zero(0.0);
  const Interval checks[] = {e + e,
                             e - e,
                             e * zero,
                             zero * e,
                             e * e,
                             Interval(1.0, kInf) / Interval(1.0, kInf),
                             Interval(kInf) - Interval(kInf),
                             sqrt(e),
                             pow(e, 3),
                             pow(e, -2),
                             floor(e)};
  for (const Interval& r : checks) {
    EXPECT_FALSE(std::isnan(r.lower()));
    EXPECT_FALSE(std::isnan(r.upper()));
  }
  EXPECT_EQ((e * zero).lower(), 0.0);
  EXPECT_EQ((e * zero).upper(), 0.0);
}

TEST(IntervalComparisons, DistinguishCertainlyFromPossibly) {
  const Interval a(0.0, 1.0), b(0.5, 2.0), c(1.0, 3.0);
  EXPECT_FALSE(CertainlyLess(a, b));
  EXPECT_TRUE(PossiblyLess(a, b));
  EXPECT_TRUE(CertainlyLessEqual(a, c));
  EXPECT_FALSE(CertainlyLess(a, c));
  EXPECT_FALSE(PossiblyLess(c, a));
  EXPECT_TRUE(PossiblyLessEqual(c, a));
}

TEST(IntervalRounding, NeighboursMatchNextafter) {
  const double inf = std::numeric_limits<double>::infinity();
  const double samples[] = {0.0,
                            -0.0,
                            1.0,
                            -1.0,
                            0.1,
                            -3.5e-300,
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            inf,
                            -inf,
                            12345.678};
  for (double x : samples) {
    EXPECT_EQ(internal::NextDown(x), std::nextafter(x, -inf)) << x;
    EXPECT_EQ(internal::NextUp(x), std::nextafter(x, inf)) << x;
  }
  EXPECT_TRUE(std::isnan(internal::NextDown(std::nan(""))));
  EXPECT_TRUE(std::isnan(internal::NextUp(std::nan(""))));
}

TEST(IntervalConstruction, RejectsNaNAndReversedBounds) {
  EXPECT_THROW(Interval(std::nan("")), std::invalid_argument);
  EXPECT_THROW(Interval(2.0, 1.0), std::invalid_argument);
  EXPECT_EQ(Interval(1.0, 3.0).ToString(), "[1, 3]");
}

}  // namespace
}  // namespace ccert::reachability
