// Intervals whose +, −, ×, ÷ keep exact bounds where the operation is exact: a bound is
// rounded to nearest and moved one ulp outward only when its rounding error, computed exactly
// by an error-free transformation (TwoSum; FMA for × and ÷), says the exact result lies
// beyond it. So 1 − 1 is [0, 0] (Interval gives [−ε, ε]) and a bound that is 0 in real
// arithmetic, such as F_P's (q_M − q)/δt at q = q_M, is proved ≥ 0. sqrt, pow, abs, floor,
// ceil, min and max are Interval's. A constraints::SetScalar for the zero-control proof
// (reachability/zero_control_proof.cc); the joint induction keeps Interval, whose box counts
// and bisection were tuned with it.
#pragma once

#include <cmath>

#include "reachability/interval.h"

namespace ccert::reachability {

namespace tight {

/// Largest double ≤ (Down) and smallest double ≥ (Up) the exact x + y, x · y, x / y. FMA
/// residuals are trusted only in the normal range (|operands|, |result| in [2^-900, 2^900]);
/// elsewhere the bound moves one ulp outward. Infinite operands give their limits.
inline double SumDown(double x, double y) {
  const double s = x + y;
  if (!std::isfinite(s)) return std::isinf(x) || std::isinf(y) ? s : internal::NextDown(s);
  const double bb = s - x;
  const double err = (x - (s - bb)) + (y - bb);  // exact: x + y = s + err
  return err < 0.0 ? internal::NextDown(s) : s;
}
inline double SumUp(double x, double y) {
  const double s = x + y;
  if (!std::isfinite(s)) return std::isinf(x) || std::isinf(y) ? s : internal::NextUp(s);
  const double bb = s - x;
  const double err = (x - (s - bb)) + (y - bb);
  return err > 0.0 ? internal::NextUp(s) : s;
}
inline bool SafeForResidual(double result, double x, double y) {
  constexpr double kTiny = 0x1p-900, kHuge = 0x1p900;
  const double r = std::abs(result), ax = std::abs(x), ay = std::abs(y);
  return r >= kTiny && r <= kHuge && ax >= kTiny && ax <= kHuge && ay >= kTiny && ay <= kHuge;
}
inline double ProductDown(double x, double y) {
  if (x == 0.0 || y == 0.0) return 0.0;
  const double p = x * y;
  if (!SafeForResidual(p, x, y))
    return std::isinf(p) && (std::isinf(x) || std::isinf(y)) ? p : internal::NextDown(p);
  return std::fma(x, y, -p) < 0.0 ? internal::NextDown(p) : p;  // x·y − p, exact
}
inline double ProductUp(double x, double y) {
  if (x == 0.0 || y == 0.0) return 0.0;
  const double p = x * y;
  if (!SafeForResidual(p, x, y))
    return std::isinf(p) && (std::isinf(x) || std::isinf(y)) ? p : internal::NextUp(p);
  return std::fma(x, y, -p) > 0.0 ? internal::NextUp(p) : p;
}
// x / y − q has the sign of (x − q·y) / y, and x − q·y is exact by FMA in the normal range.
inline double QuotientDown(double x, double y) {
  if (x == 0.0) return 0.0;
  const double q = x / y;
  if (!SafeForResidual(q, x, y)) return internal::NextDown(q);
  const double r = std::fma(-q, y, x);
  return (y > 0.0 ? r < 0.0 : r > 0.0) ? internal::NextDown(q) : q;
}
inline double QuotientUp(double x, double y) {
  if (x == 0.0) return 0.0;
  const double q = x / y;
  if (!SafeForResidual(q, x, y)) return internal::NextUp(q);
  const double r = std::fma(-q, y, x);
  return (y > 0.0 ? r > 0.0 : r < 0.0) ? internal::NextUp(q) : q;
}

}  // namespace tight

class TightInterval {
 public:
  TightInterval() = default;
  TightInterval(double x) : v_(x) {}  // NOLINT(runtime/explicit): a point interval
  TightInterval(double lower, double upper) : v_(lower, upper) {}
  explicit TightInterval(const Interval& v) : v_(v) {}
  double lower() const { return v_.lower(); }
  double upper() const { return v_.upper(); }
  const Interval& interval() const { return v_; }

 private:
  Interval v_;
};

inline TightInterval MakeTight(double lower, double upper) {
  return TightInterval(internal::FromBounds(lower, upper));
}
inline TightInterval operator+(const TightInterval& a, const TightInterval& b) {
  return MakeTight(tight::SumDown(a.lower(), b.lower()), tight::SumUp(a.upper(), b.upper()));
}
inline TightInterval operator-(const TightInterval& a, const TightInterval& b) {
  return MakeTight(tight::SumDown(a.lower(), -b.upper()), tight::SumUp(a.upper(), -b.lower()));
}
inline TightInterval operator-(const TightInterval& a) { return TightInterval(-a.interval()); }
/// The hull of the four endpoint products, each rounded by its exact error.
inline TightInterval operator*(const TightInterval& a, const TightInterval& b) {
  const double al = a.lower(), au = a.upper(), bl = b.lower(), bu = b.upper();
  const double lo = std::fmin(std::fmin(tight::ProductDown(al, bl), tight::ProductDown(al, bu)),
                              std::fmin(tight::ProductDown(au, bl), tight::ProductDown(au, bu)));
  const double hi = std::fmax(std::fmax(tight::ProductUp(al, bl), tight::ProductUp(al, bu)),
                              std::fmax(tight::ProductUp(au, bl), tight::ProductUp(au, bu)));
  return MakeTight(lo, hi);
}
/// Division by an interval containing 0 gives the entire line.
inline TightInterval operator/(const TightInterval& a, const TightInterval& b) {
  if (b.interval().ContainsZero()) return TightInterval(Interval::Entire());
  const double al = a.lower(), au = a.upper(), bl = b.lower(), bu = b.upper();
  if ((std::isinf(al) || std::isinf(au)) && (std::isinf(bl) || std::isinf(bu)))
    return TightInterval(Interval::Entire());
  const double lo = std::fmin(std::fmin(tight::QuotientDown(al, bl), tight::QuotientDown(al, bu)),
                              std::fmin(tight::QuotientDown(au, bl), tight::QuotientDown(au, bu)));
  const double hi = std::fmax(std::fmax(tight::QuotientUp(al, bl), tight::QuotientUp(al, bu)),
                              std::fmax(tight::QuotientUp(au, bl), tight::QuotientUp(au, bu)));
  return MakeTight(lo, hi);
}
inline TightInterval sqrt(const TightInterval& x) { return TightInterval(sqrt(x.interval())); }
inline TightInterval abs(const TightInterval& x) { return TightInterval(abs(x.interval())); }
inline TightInterval floor(const TightInterval& x) { return TightInterval(floor(x.interval())); }
inline TightInterval ceil(const TightInterval& x) { return TightInterval(ceil(x.interval())); }
inline TightInterval fmin(const TightInterval& a, const TightInterval& b) {
  return TightInterval(fmin(a.interval(), b.interval()));
}
inline TightInterval fmax(const TightInterval& a, const TightInterval& b) {
  return TightInterval(fmax(a.interval(), b.interval()));
}
inline TightInterval pow(const TightInterval& x, int n) {
  return TightInterval(pow(x.interval(), n));
}

}  // namespace ccert::reachability
