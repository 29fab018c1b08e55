// Forward-mode automatic differentiation over intervals: a value enclosure and an enclosure
// of the (generalised) gradient over a box, for mean-value forms f(X) ⊆ f(c) + ∇f(X)·(X − c).
// Usable as the scalar T of constraints/expression.h (it models constraints::SetScalar).
// Standard library and reachability/interval.h only.
//
// Soundness: `smooth` says the gradient enclosure is valid for the mean-value theorem on the
// box; `smooth_in(i)` says it for the partial derivative along box variable i alone (the
// value depends on x_i through C¹ or Lipschitz operations only), which is what a
// monotonicity test along x_i needs. Sums, products, quotients, integer powers and sqrt away
// from 0 are C¹; min, max and abs at a kink are Lipschitz and get the hull of both one-sided
// gradients (an enclosure of Clarke's generalised gradient, for which Lebourg's mean-value
// theorem holds). floor and ceil stay smooth (gradient 0) only where they are constant over
// the box; sqrt whose argument reaches 0, a division by an interval holding 0 and a value
// built from bounds (T(lower, upper) with lower < upper, e.g. a min_over hull) are not smooth
// in the variables their arguments vary with (in all variables, for a value from bounds):
// only the value enclosure may be used along those.
#pragma once

#include <algorithm>
#include <cstdint>

#include "reachability/interval.h"

namespace ccert::reachability {

/// Largest number of box variables an IntervalJet differentiates by.
inline constexpr int kMaxJetDims = 8;

class IntervalJet {
 public:
  /// The constant 0.
  IntervalJet() = default;
  /// A constant (zero gradient).
  IntervalJet(double x) : value_(x) {}  // NOLINT(runtime/explicit): numbers are constants
  /// A constant known by its bounds: smooth with zero gradient when lower == upper (a point
  /// is a constant), otherwise not smooth (nothing is known of its gradient).
  IntervalJet(double lower, double upper)
      : value_(lower, upper), rough_(lower == upper ? 0 : kAllDims) {}
  /// A constant interval (zero gradient): used for quantities that do not vary over the box.
  static IntervalJet Constant(const Interval& v) {
    IntervalJet r;
    r.value_ = v;
    return r;
  }
  /// Box variable `dim` ranging over `range`: gradient e_dim.
  static IntervalJet Variable(const Interval& range, int dim) {
    IntervalJet r;
    r.value_ = range;
    r.n_ = static_cast<std::uint8_t>(dim + 1);
    r.grad_[dim] = Interval(1.0);
    return r;
  }

  /// Adds the seed of an extra variable: ∂/∂x_dim of this value is g (used to differentiate
  /// by an intermediate quantity as if it were free; nothing computed before depends on it,
  /// so the partial derivative is exactly g).
  void SetGradient(int dim, const Interval& g) {
    if (dim >= kMaxJetDims) return;
    for (int i = n_; i < dim; ++i) grad_[i] = Interval(0.0);
    if (dim >= n_) n_ = static_cast<std::uint8_t>(dim + 1);
    grad_[dim] = g;
    rough_ = static_cast<std::uint16_t>(rough_ & ~(1u << dim));
  }

  double lower() const { return value_.lower(); }
  double upper() const { return value_.upper(); }
  const Interval& value() const { return value_; }
  /// Intersects the value enclosure with `v`, another enclosure of the same function over the
  /// same box (the gradient is unchanged).
  void NarrowValue(const Interval& v) { value_ = IntersectForms(value_, v); }
  /// Enclosure of ∂f/∂x_dim over the box; meaningful only when smooth().
  const Interval& grad(int dim) const { return grad_[dim]; }
  int dims() const { return n_; }
  bool smooth() const { return rough_ == 0; }
  bool smooth_in(int dim) const { return ((rough_ >> dim) & 1u) == 0; }

  friend IntervalJet operator+(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r = Combine(a, b, a.value_ + b.value_);
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = a.grad_[i] + b.grad_[i];
    return r;
  }
  friend IntervalJet operator-(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r = Combine(a, b, a.value_ - b.value_);
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = a.grad_[i] - b.grad_[i];
    return r;
  }
  friend IntervalJet operator*(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r = Combine(a, b, a.value_ * b.value_);
    for (int i = 0; i < r.n_; ++i) {
      const bool za = a.grad_[i].IsPoint() && a.grad_[i].lower() == 0.0;
      const bool zb = b.grad_[i].IsPoint() && b.grad_[i].lower() == 0.0;
      if (za && zb) continue;
      if (za) {
        r.grad_[i] = a.value_ * b.grad_[i];
      } else if (zb) {
        r.grad_[i] = a.grad_[i] * b.value_;
      } else {
        r.grad_[i] = a.grad_[i] * b.value_ + a.value_ * b.grad_[i];
      }
    }
    return r;
  }
  friend IntervalJet operator/(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r = Combine(a, b, a.value_ / b.value_);
    if (b.value_.ContainsZero()) {
      r.rough_ |= a.Varying() | b.Varying();
      return r;
    }
    for (int i = 0; i < r.n_; ++i) {
      const bool za = a.grad_[i].IsPoint() && a.grad_[i].lower() == 0.0;
      const bool zb = b.grad_[i].IsPoint() && b.grad_[i].lower() == 0.0;
      if (za && zb) continue;
      if (zb) {
        r.grad_[i] = a.grad_[i] / b.value_;
      } else if (za) {
        r.grad_[i] = -(r.value_ * b.grad_[i]) / b.value_;
      } else {
        r.grad_[i] = (a.grad_[i] - r.value_ * b.grad_[i]) / b.value_;
      }
    }
    return r;
  }
  friend IntervalJet operator-(const IntervalJet& a) {
    IntervalJet r = a;
    r.value_ = -a.value_;
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = -a.grad_[i];
    return r;
  }
  IntervalJet& operator+=(const IntervalJet& b) { return *this = *this + b; }
  IntervalJet& operator-=(const IntervalJet& b) { return *this = *this - b; }
  IntervalJet& operator*=(const IntervalJet& b) { return *this = *this * b; }
  IntervalJet& operator/=(const IntervalJet& b) { return *this = *this / b; }

  friend IntervalJet sqrt(const IntervalJet& a) {
    IntervalJet r = a;
    r.value_ = sqrt(a.value_);
    if (!(a.value_.lower() > 0.0)) {
      // Constant 0 when the argument is certainly ≤ 0 (clamped); else not Lipschitz at 0.
      if (a.value_.upper() <= 0.0) return IntervalJet(0.0);
      r.rough_ |= a.Varying();
      return r;
    }
    const Interval twice = Interval(2.0) * r.value_;
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = a.grad_[i] / twice;
    return r;
  }
  friend IntervalJet abs(const IntervalJet& a) {
    if (a.value_.lower() >= 0.0) return a;
    if (a.value_.upper() <= 0.0) return -a;
    IntervalJet r = a;
    r.value_ = abs(a.value_);
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = Hull(a.grad_[i], -a.grad_[i]);
    return r;
  }
  friend IntervalJet floor(const IntervalJet& a) { return Step(a, floor(a.value_)); }
  friend IntervalJet ceil(const IntervalJet& a) { return Step(a, ceil(a.value_)); }
  friend IntervalJet fmin(const IntervalJet& a, const IntervalJet& b) {
    if (a.value_.upper() <= b.value_.lower()) return a;
    if (b.value_.upper() <= a.value_.lower()) return b;
    IntervalJet r = Combine(a, b, fmin(a.value_, b.value_));
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = Hull(a.grad_[i], b.grad_[i]);
    return r;
  }
  friend IntervalJet fmax(const IntervalJet& a, const IntervalJet& b) {
    if (a.value_.lower() >= b.value_.upper()) return a;
    if (b.value_.lower() >= a.value_.upper()) return b;
    IntervalJet r = Combine(a, b, fmax(a.value_, b.value_));
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = Hull(a.grad_[i], b.grad_[i]);
    return r;
  }
  /// Two jets of one real function over the same box (the DSL's equal_forms): the values
  /// intersected, and per variable the gradient enclosures intersected where both are valid,
  /// the valid one where only one is.
  friend IntervalJet IntersectForms(const IntervalJet& a, const IntervalJet& b) {
    IntervalJet r = a;
    r.value_ = IntersectForms(a.value_, b.value_);
    r.n_ = std::max(a.n_, b.n_);
    r.rough_ = static_cast<std::uint16_t>(a.rough_ & b.rough_);
    for (int i = 0; i < r.n_; ++i) {
      const bool valid_a = a.smooth_in(i), valid_b = b.smooth_in(i);
      if (valid_a && valid_b) {
        r.grad_[i] = IntersectForms(a.grad_[i], b.grad_[i]);
      } else if (valid_b) {
        r.grad_[i] = b.grad_[i];
      }
    }
    return r;
  }
  friend IntervalJet pow(const IntervalJet& a, int n) {
    IntervalJet r = a;
    r.value_ = pow(a.value_, n);
    if (n == 0) return IntervalJet(1.0);
    if (n < 0 && a.value_.ContainsZero()) {
      r.rough_ |= a.Varying();
      return r;
    }
    const Interval factor = Interval(static_cast<double>(n)) * pow(a.value_, n - 1);
    for (int i = 0; i < r.n_; ++i) r.grad_[i] = factor * a.grad_[i];
    return r;
  }

 private:
  static IntervalJet Combine(const IntervalJet& a, const IntervalJet& b, const Interval& v) {
    IntervalJet r;
    r.value_ = v;
    r.n_ = std::max(a.n_, b.n_);
    r.rough_ = a.rough_ | b.rough_;
    return r;
  }
  static IntervalJet Step(const IntervalJet& a, const Interval& v) {
    if (v.IsPoint()) return Constant(v);  // constant over the box
    IntervalJet r = a;
    r.value_ = v;
    r.rough_ |= a.Varying();
    return r;
  }
  // The variables this value may depend on: a gradient not exactly 0, or an invalid one.
  std::uint16_t Varying() const {
    std::uint16_t mask = rough_;
    for (int i = 0; i < n_; ++i)
      if (!(grad_[i].IsPoint() && grad_[i].lower() == 0.0))
        mask = static_cast<std::uint16_t>(mask | (1u << i));
    return mask;
  }
  static constexpr std::uint16_t kAllDims = 0xFFFF;

  Interval value_;
  std::uint8_t n_ = 0;
  std::uint16_t rough_ = 0;  // bit i: the gradient enclosure along x_i is not valid
  Interval grad_[kMaxJetDims];
};

}  // namespace ccert::reachability
