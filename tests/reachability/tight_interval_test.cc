// TightInterval encloses the exact result of +, −, ×, ÷ (checked against GMP rationals on
// random inputs, endpoints included) and keeps exact bounds where the operation is exact.
#include "reachability/tight_interval.h"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double RandomDouble(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30), kind(0, 9);
  const int k = kind(rng);
  if (k == 0) return 0.0;
  if (k <= 2) return static_cast<double>(std::uniform_int_distribution<int>(-8, 8)(rng));
  return std::ldexp(mantissa(rng), exponent(rng));
}

::testing::AssertionResult Encloses(const TightInterval& r, const mpq_class& exact) {
  const bool above =
      r.lower() == -kInf || (std::isfinite(r.lower()) && mpq_class(r.lower()) <= exact);
  const bool below =
      r.upper() == kInf || (std::isfinite(r.upper()) && exact <= mpq_class(r.upper()));
  if (above && below) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "[" << r.lower() << ", " << r.upper() << "] misses " << exact.get_d();
}

TEST(TightInterval, EnclosesExactRationalResultsAtEveryEndpointCombination) {
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 40000; ++trial) {
    const double v[4] = {RandomDouble(rng), RandomDouble(rng), RandomDouble(rng),
                         RandomDouble(rng)};
    const TightInterval a(std::min(v[0], v[1]), std::max(v[0], v[1]));
    const TightInterval b(std::min(v[2], v[3]), std::max(v[2], v[3]));
    for (double x : {a.lower(), a.upper()}) {
      for (double y : {b.lower(), b.upper()}) {
        const mpq_class qx(x), qy(y);
        EXPECT_TRUE(Encloses(a + b, qx + qy));
        EXPECT_TRUE(Encloses(a - b, qx - qy));
        EXPECT_TRUE(Encloses(a * b, qx * qy));
        if (!b.interval().ContainsZero()) {
          EXPECT_TRUE(Encloses(a / b, qx / qy)) << x << " / " << y;
        }
      }
    }
  }
}

// Never wider than Interval's one-ulp-outward rounding.
TEST(TightInterval, IsNeverWiderThanInterval) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20000; ++trial) {
    const double v[4] = {RandomDouble(rng), RandomDouble(rng), RandomDouble(rng),
                         RandomDouble(rng)};
    const Interval a(std::min(v[0], v[1]), std::max(v[0], v[1]));
    const Interval b(std::min(v[2], v[3]), std::max(v[2], v[3]));
    const TightInterval ta(a), tb(b);
    EXPECT_TRUE((a + b).Contains((ta + tb).interval()));
    EXPECT_TRUE((a - b).Contains((ta - tb).interval()));
    EXPECT_TRUE((a * b).Contains((ta * tb).interval()));
    if (!b.ContainsZero()) {
      EXPECT_TRUE((a / b).Contains((ta / tb).interval()));
    }
  }
}

TEST(TightInterval, ExactOperationsKeepExactBounds) {
  const TightInterval one(1.0), q(-1.0, 1.0);
  EXPECT_EQ((one - one).lower(), 0.0);
  EXPECT_EQ((one - one).upper(), 0.0);
  // F_P's bound (q_M − q)/δt over q in [−1, 1] starts at exactly 0.
  EXPECT_EQ(((one - q) / TightInterval(0.002)).lower(), 0.0);
  EXPECT_EQ((TightInterval(0.5) * TightInterval(4.0)).lower(), 2.0);
  EXPECT_EQ((TightInterval(3.0) / TightInterval(4.0)).upper(), 0.75);
  const TightInterval third = TightInterval(1.0) / TightInterval(3.0);
  EXPECT_EQ(third.upper(), std::nextafter(third.lower(), kInf));
  EXPECT_TRUE(Encloses(third, mpq_class(1, 3)));
  const TightInterval sum = TightInterval(0.1) + TightInterval(0.2);
  EXPECT_EQ(sum.upper(), std::nextafter(sum.lower(), kInf));  // one ulp, on one side only
  EXPECT_TRUE(Encloses(sum, mpq_class(0.1) + mpq_class(0.2)));
  EXPECT_EQ((TightInterval(0.0, kInf) / TightInterval(0.002)).lower(), 0.0);
  EXPECT_EQ((TightInterval(0.0) * TightInterval(-kInf, kInf)).upper(), 0.0);
}

}  // namespace
}  // namespace ccert::reachability
