#include "reachability/interval.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace ccert::reachability {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One ulp outward of a round-to-nearest result: the exact value lies within half an ulp,
// so the neighbour encloses it (and ±∞ stays put, or steps back to ±max on overflow).
double Down(double x) { return internal::NextDown(x); }
double Up(double x) { return internal::NextUp(x); }

Interval FromRaw(double lower, double upper) { return internal::FromBounds(lower, upper); }

// Positive power of a non-negative bound with directed rounding.
double PowDown(double x, int n) {
  double r = x;
  for (int k = 1; k < n; ++k) r = std::max(0.0, Down(r * x));
  return r;
}
double PowUp(double x, int n) {
  double r = x;
  for (int k = 1; k < n; ++k) r = Up(r * x);
  return r;
}

}  // namespace

void Interval::ThrowInvalid(double lower, double upper) {
  throw std::invalid_argument("Interval: invalid bounds [" + std::to_string(lower) + ", " +
                              std::to_string(upper) + "]");
}

Interval Interval::Entire() { return Interval(-kInf, kInf); }

double Interval::width() const { return Up(upper_ - lower_); }

double Interval::mid() const {
  if (std::isfinite(lower_) && std::isfinite(upper_)) {
    const double m = lower_ + 0.5 * (upper_ - lower_);
    return std::clamp(m, lower_, upper_);
  }
  if (std::isfinite(lower_)) return lower_;
  if (std::isfinite(upper_)) return upper_;
  return 0.0;
}

std::string Interval::ToString() const {
  char a[64], b[64];
  const auto ra = std::to_chars(a, a + sizeof(a), lower_, std::chars_format::general, 17);
  const auto rb = std::to_chars(b, b + sizeof(b), upper_, std::chars_format::general, 17);
  return "[" + std::string(a, ra.ptr) + ", " + std::string(b, rb.ptr) + "]";
}

Interval& Interval::operator+=(const Interval& b) { return *this = *this + b; }
Interval& Interval::operator-=(const Interval& b) { return *this = *this - b; }
Interval& Interval::operator*=(const Interval& b) { return *this = *this * b; }
Interval& Interval::operator/=(const Interval& b) { return *this = *this / b; }

Interval sqrt(const Interval& x) {
  const double lo = std::max(x.lower(), 0.0), hi = std::max(x.upper(), 0.0);
  const double l = lo == 0.0 ? 0.0 : std::max(0.0, Down(std::sqrt(lo)));
  const double h = hi == 0.0 ? 0.0 : Up(std::sqrt(hi));
  return Interval(l, h);
}

Interval abs(const Interval& x) {
  if (x.lower() >= 0.0) return x;
  if (x.upper() <= 0.0) return -x;
  return Interval(0.0, std::max(-x.lower(), x.upper()));
}

Interval floor(const Interval& x) { return FromRaw(std::floor(x.lower()), std::floor(x.upper())); }
Interval ceil(const Interval& x) { return FromRaw(std::ceil(x.lower()), std::ceil(x.upper())); }

Interval fmin(const Interval& a, const Interval& b) {
  return Interval(std::min(a.lower(), b.lower()), std::min(a.upper(), b.upper()));
}

Interval fmax(const Interval& a, const Interval& b) {
  return Interval(std::max(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}

Interval pow(const Interval& x, int n) {
  if (n == 0) return Interval(1.0);
  if (n < 0) return Interval(1.0) / pow(x, -n);
  if (n == 1) return x;
  if (n % 2 == 1) {
    // Odd: monotone increasing.
    const double lo = x.lower() >= 0.0 ? PowDown(x.lower(), n) : -PowUp(-x.lower(), n);
    const double hi = x.upper() >= 0.0 ? PowUp(x.upper(), n) : -PowDown(-x.upper(), n);
    return FromRaw(lo, hi);
  }
  const Interval m = abs(x);
  return FromRaw(PowDown(m.lower(), n), PowUp(m.upper(), n));
}

Interval Hull(const Interval& a, const Interval& b) {
  return Interval(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}

Interval IntersectForms(const Interval& a, const Interval& b) {
  const double lo = std::max(a.lower(), b.lower()), hi = std::min(a.upper(), b.upper());
  return lo <= hi ? Interval(lo, hi) : a;
}

bool CertainlyLess(const Interval& a, const Interval& b) { return a.upper() < b.lower(); }
bool CertainlyLessEqual(const Interval& a, const Interval& b) { return a.upper() <= b.lower(); }
bool PossiblyLess(const Interval& a, const Interval& b) { return a.lower() < b.upper(); }
bool PossiblyLessEqual(const Interval& a, const Interval& b) { return a.lower() <= b.upper(); }

}  // namespace ccert::reachability
