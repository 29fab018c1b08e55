// Closed real intervals [lower, upper] with outward rounding: every operation returns an
// interval that contains the exact real result for every point of its operands (each
// computed bound is moved one ulp outward, as std::nextafter would, except where the
// operation is exact: abs, min, max, floor, ceil, negation, a product with a zero factor).
// Never NaN. Standard library only; usable as the scalar T of constraints/expression.h (it
// models constraints::SetScalar). The four arithmetic operations are inline: they are the
// inner loop of the branch-and-bound (reachability/joint_induction.cc).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace ccert::reachability {

class Interval {
 public:
  /// [0, 0].
  Interval() = default;
  /// The point [x, x] (±∞ allowed: an inactive row's b is [+∞, +∞]). Throws
  /// std::invalid_argument when x is NaN.
  Interval(double x) : lower_(x), upper_(x) {  // NOLINT(runtime/explicit): a point interval
    if (std::isnan(x)) ThrowInvalid(x, x);
  }
  /// [lower, upper] of the extended reals. Throws std::invalid_argument when a bound is NaN
  /// or lower > upper.
  Interval(double lower, double upper) : lower_(lower), upper_(upper) {
    if (!(lower <= upper)) ThrowInvalid(lower, upper);
  }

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
  [[noreturn]] static void ThrowInvalid(double lower, double upper);

  double lower_ = 0.0;
  double upper_ = 0.0;
};

namespace internal {

/// std::nextafter(x, −∞) and std::nextafter(x, +∞) without the library call: the
/// neighbouring double in the binary encoding (±∞ and NaN map as nextafter maps them).
inline double NextDown(double x) {
  if (!(x > -std::numeric_limits<double>::infinity())) return x;  // −∞ or NaN
  if (x == 0.0) return -std::numeric_limits<double>::denorm_min();
  const auto bits = std::bit_cast<std::int64_t>(x);
  return std::bit_cast<double>(x > 0.0 ? bits - 1 : bits + 1);
}
inline double NextUp(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;  // +∞ or NaN
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  const auto bits = std::bit_cast<std::int64_t>(x);
  return std::bit_cast<double>(x > 0.0 ? bits + 1 : bits - 1);
}
/// An interval from computed bounds: Entire() when a bound is NaN (∞ − ∞, 0 · ∞).
inline Interval FromBounds(double lower, double upper) {
  if (std::isnan(lower) || std::isnan(upper)) return Interval::Entire();
  return Interval(lower, upper);
}

}  // namespace internal

inline Interval operator+(const Interval& a, const Interval& b) {
  return internal::FromBounds(internal::NextDown(a.lower() + b.lower()),
                              internal::NextUp(a.upper() + b.upper()));
}
inline Interval operator-(const Interval& a, const Interval& b) {
  return internal::FromBounds(internal::NextDown(a.lower() - b.upper()),
                              internal::NextUp(a.upper() - b.lower()));
}
inline Interval operator-(const Interval& a) { return Interval(-a.upper(), -a.lower()); }
inline Interval operator*(const Interval& a, const Interval& b) {
  // A zero factor gives an exact 0 (also against ±∞: the factor is a real 0); every other
  // product is rounded outward. The signs of the operands say which endpoint products are
  // the extremes (rounding to nearest is monotone, so the rounded extremes are the extremes
  // of the rounded products).
  const auto down = [](double x, double y) {
    return x == 0.0 || y == 0.0 ? 0.0 : internal::NextDown(x * y);
  };
  const auto up = [](double x, double y) {
    return x == 0.0 || y == 0.0 ? 0.0 : internal::NextUp(x * y);
  };
  const double al = a.lower(), au = a.upper(), bl = b.lower(), bu = b.upper();
  if (al >= 0.0) {
    if (bl >= 0.0) return internal::FromBounds(down(al, bl), up(au, bu));
    if (bu <= 0.0) return internal::FromBounds(down(au, bl), up(al, bu));
    return internal::FromBounds(down(au, bl), up(au, bu));
  }
  if (au <= 0.0) {
    if (bl >= 0.0) return internal::FromBounds(down(al, bu), up(au, bl));
    if (bu <= 0.0) return internal::FromBounds(down(au, bu), up(al, bl));
    return internal::FromBounds(down(al, bu), up(al, bl));
  }
  if (bl >= 0.0) return internal::FromBounds(down(al, bu), up(au, bu));
  if (bu <= 0.0) return internal::FromBounds(down(au, bl), up(al, bl));
  return internal::FromBounds(std::min(down(al, bu), down(au, bl)),
                              std::max(up(al, bl), up(au, bu)));
}
/// Division by an interval containing 0 gives Entire().
inline Interval operator/(const Interval& a, const Interval& b) {
  const double al = a.lower(), au = a.upper(), bl = b.lower(), bu = b.upper();
  if (b.ContainsZero()) return Interval::Entire();
  // b has one sign; ∞/∞ has no limit.
  if ((std::isinf(al) || std::isinf(au)) && (std::isinf(bl) || std::isinf(bu)))
    return Interval::Entire();
  double lo, hi;
  if (bl > 0.0) {
    lo = al >= 0.0 ? al / bu : al / bl;
    hi = au >= 0.0 ? au / bl : au / bu;
  } else {
    lo = au >= 0.0 ? au / bu : au / bl;
    hi = al >= 0.0 ? al / bl : al / bu;
  }
  return internal::FromBounds(internal::NextDown(lo), internal::NextUp(hi));
}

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
/// Two enclosures of one real value (the DSL's equal_forms): their intersection. Sound
/// enclosures always meet; disjoint ones (a caller's error) give `a`.
Interval IntersectForms(const Interval& a, const Interval& b);

/// Comparisons of sets: "certainly" holds for every pair of points, "possibly" for some.
bool CertainlyLess(const Interval& a, const Interval& b);       // a.upper < b.lower
bool CertainlyLessEqual(const Interval& a, const Interval& b);  // a.upper <= b.lower
bool PossiblyLess(const Interval& a, const Interval& b);        // a.lower < b.upper
bool PossiblyLessEqual(const Interval& a, const Interval& b);   // a.lower <= b.upper

}  // namespace ccert::reachability
