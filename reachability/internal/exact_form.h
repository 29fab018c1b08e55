// A scalar for exact decisions where intervals cannot decide a sign (joint_induction.h,
// kTight): an interval enclosure over the box, and, while the value is a multilinear
// polynomial of the box variables, that polynomial with exact rational coefficients (GMP).
// Usable as the scalar T of constraints/expression.h and of the path evaluator.
//
// Why multilinear: a multilinear function of x ∈ box takes its extremes at the box's
// vertices, so "p ≥ 0 on the box" is decided exactly by evaluating p at the 2^n vertices
// in rational arithmetic (every vertex coordinate is a double, hence a rational).
//
// Branches. A min, max, abs, floor or ceil whose outcome the box does not decide has no
// single polynomial. Under a BranchChoices (installed for the current thread by
// ScopedBranchChoices) it takes one of its outcomes, chosen by the caller's enumeration, and
// records the hypothesis that selects it (e.g. min(a, b) = a where a − b ≤ 0); every point of
// the box satisfies the hypotheses of at least one branch, so a claim proved on every branch
// under its hypotheses holds on the box. A floor whose argument has no polynomial takes each
// integer of its range without a hypothesis (sound: the true value is one of them). Without
// BranchChoices, or when an operand has no polynomial, the result keeps only its enclosure.
//
// Private to reachability/.
#pragma once

#include <gmpxx.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "reachability/interval.h"
#include "reachability/interval_jet.h"

namespace ccert::reachability::internal {

// Σ c_S Π_{i ∈ S} x_i over subsets S (bit masks) of the box variables, each c_S ≠ 0.
class Multilinear {
 public:
  struct Term {
    std::uint16_t mask;
    mpq_class c;
  };
  Multilinear() = default;
  static Multilinear Constant(const mpq_class& c);
  static Multilinear Variable(int dim);

  bool IsConstant() const { return terms_.empty() || (terms_.size() == 1 && terms_[0].mask == 0); }
  mpq_class ConstantValue() const;  // precondition: IsConstant()
  const std::vector<Term>& terms() const { return terms_; }
  bool operator==(const Multilinear& o) const;

  friend Multilinear operator+(const Multilinear& a, const Multilinear& b);
  friend Multilinear operator-(const Multilinear& a, const Multilinear& b);
  Multilinear operator-() const;
  Multilinear Scaled(const mpq_class& k) const;
  // The product, or nothing when some variable would appear squared.
  static std::optional<Multilinear> Product(const Multilinear& a, const Multilinear& b);

  // The value at a point given per variable (only the variables of the terms are read).
  mpq_class At(const std::vector<mpq_class>& x) const;

 private:
  std::vector<Term> terms_;  // sorted by mask
};

class ExactForm;

// The box whose vertices decide signs, and the enumeration of branches of one run.
class BranchChoices {
 public:
  // Box bounds per variable (a point coordinate has lower == upper).
  BranchChoices(const std::vector<mpq_class>& lower, const std::vector<mpq_class>& upper);

  // Starts a run that follows `prefix_` and then takes outcome 0 at every new decision.
  void BeginRun();
  // The outcome (0 … count − 1) at the next decision of this run.
  int Choose(int count);
  void AddHypothesis(const ExactForm& g);  // g ≤ 0 selects this run's branch
  const std::vector<ExactForm>& hypotheses() const { return hypotheses_; }
  int decisions() const { return static_cast<int>(taken_.size()); }
  // Moves to the next branch (depth first); false when every branch was run.
  bool Advance();

  // Exact range of a polynomial over the box: minimum and maximum over its vertices.
  void Range(const Multilinear& p, mpq_class* lo, mpq_class* hi) const;
  // Every vertex of the box (2^k for k non-point variables), as coordinates per variable.
  const std::vector<std::vector<mpq_class>>& vertices() const { return vertices_; }

 private:
  std::vector<std::vector<mpq_class>> vertices_;
  std::vector<int> prefix_, taken_, counts_;
  std::vector<ExactForm> hypotheses_;
};

// Installs `choices` for the current thread for its lifetime (not re-entrant).
class ScopedBranchChoices {
 public:
  explicit ScopedBranchChoices(BranchChoices* choices);
  ~ScopedBranchChoices();
  ScopedBranchChoices(const ScopedBranchChoices&) = delete;
  ScopedBranchChoices& operator=(const ScopedBranchChoices&) = delete;

 private:
  BranchChoices* previous_;
};

class ExactForm {
 public:
  /// Tells constraints/expression.h to fold a min_over with point bounds term by term (the
  /// interval hull of the terms would lose their polynomials).
  static constexpr bool kTracksForms = true;

  ExactForm() : ExactForm(0.0) {}
  ExactForm(double x);  // NOLINT(runtime/explicit): numbers are constants
  ExactForm(double lower, double upper);
  static ExactForm Variable(const Interval& range, int dim);
  static ExactForm FromPolynomial(Multilinear p, const Interval& enclosure);
  static ExactForm FromEnclosure(const Interval& enclosure);

  double lower() const { return enc_.lower(); }
  double upper() const { return enc_.upper(); }
  const Interval& value() const { return enc_; }
  const std::optional<Multilinear>& polynomial() const { return poly_; }

  friend ExactForm operator+(const ExactForm& a, const ExactForm& b);
  friend ExactForm operator-(const ExactForm& a, const ExactForm& b);
  friend ExactForm operator*(const ExactForm& a, const ExactForm& b);
  friend ExactForm operator/(const ExactForm& a, const ExactForm& b);
  friend ExactForm operator-(const ExactForm& a);
  friend ExactForm sqrt(const ExactForm& x);
  friend ExactForm abs(const ExactForm& x);
  friend ExactForm floor(const ExactForm& x);
  friend ExactForm ceil(const ExactForm& x);
  friend ExactForm fmin(const ExactForm& a, const ExactForm& b);
  friend ExactForm fmax(const ExactForm& a, const ExactForm& b);
  friend ExactForm pow(const ExactForm& x, int n);

 private:
  Interval enc_;
  std::optional<Multilinear> poly_;
};

// The tightest interval of doubles that contains q.
Interval EnclosureOf(const mpq_class& q);

}  // namespace ccert::reachability::internal
