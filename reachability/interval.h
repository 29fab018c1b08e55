// Closed real intervals [lower, upper] with outward rounding: every operation returns an
// interval that contains the exact real result for every point of its operands (each
// computed bound is moved one ulp outward with std::nextafter, except where the operation is
// exact: abs, min, max, floor, ceil, negation). Never NaN. Standard library only; usable as
// the scalar T of constraints/expression.h (it models constraints::SetScalar).
#pragma once

#include <cmath>
#include <limits>
#include <string>

namespace ccert::reachability {

class Interval {
 public:
  /// [0, 0].
  Interval() = default;
  /// The point [x, x] (±∞ allowed: an inactive row's b is [+∞, +∞]). Throws
  /// std::invalid_argument when x is NaN.
  Interval(double x);  // NOLINT(runtime/explicit): a number is a point interval
  /// [lower, upper] of the extended reals. Throws std::invalid_argument when a bound is NaN
  /// or lower > upper.
  Interval(double lower, double upper);

  /// (−∞, +∞).
  static Interval Entire();

  double lower() const { return lower_; }
  double upper() const { return upper_; }
  /// upper − lower, rounded up [unit of the interval].
  double width() const;
  /// A point inside (the midpoint when both bounds are finite).
  double mid() const;
  bool Contains(double x) const { return lower_ <= x && x <= upper_; }
  bool Contains(const Interval& x) const { return lower_ <= x.lower_ && x.upper_ <= upper_; }
  bool ContainsZero() const { return lower_ <= 0.0 && 0.0 <= upper_; }
  bool IsPoint() const { return lower_ == upper_; }

  /// "[lower, upper]" with 17 significant digits.
  std::string ToString() const;

  Interval& operator+=(const Interval& b);
  Interval& operator-=(const Interval& b);
  Interval& operator*=(const Interval& b);
  Interval& operator/=(const Interval& b);

 private:
  double lower_ = 0.0;
  double upper_ = 0.0;
};

Interval operator+(const Interval& a, const Interval& b);
Interval operator-(const Interval& a, const Interval& b);
Interval operator*(const Interval& a, const Interval& b);
/// Division by an interval containing 0 gives Entire().
Interval operator/(const Interval& a, const Interval& b);
Interval operator-(const Interval& a);

/// Square root over the clamped domain: sqrt([l, u]) = [√max(l, 0), √max(u, 0)]; an
/// interval entirely below 0 gives [0, 0] (the DSL's sqrt treats negatives as 0).
Interval sqrt(const Interval& x);
Interval abs(const Interval& x);
Interval floor(const Interval& x);
Interval ceil(const Interval& x);
Interval fmin(const Interval& a, const Interval& b);
Interval fmax(const Interval& a, const Interval& b);
/// x^n for an integer n (tight for even n: [0, …] when x contains 0); x^0 = [1, 1];
/// negative n is 1 / x^|n|.
Interval pow(const Interval& x, int n);
/// Smallest interval containing both.
Interval Hull(const Interval& a, const Interval& b);

/// Comparisons of sets: "certainly" holds for every pair of points, "possibly" for some.
bool CertainlyLess(const Interval& a, const Interval& b);       // a.upper < b.lower
bool CertainlyLessEqual(const Interval& a, const Interval& b);  // a.upper <= b.lower
bool PossiblyLess(const Interval& a, const Interval& b);        // a.lower < b.upper
bool PossiblyLessEqual(const Interval& a, const Interval& b);   // a.lower <= b.upper

}  // namespace ccert::reachability
