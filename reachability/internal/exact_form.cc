#include "reachability/internal/exact_form.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ccert::reachability::internal {
namespace {

thread_local BranchChoices* g_choices = nullptr;

// Adds c · x^mask to sorted terms, dropping a coefficient that becomes 0.
void AddTerm(std::vector<Multilinear::Term>* terms, std::uint16_t mask, const mpq_class& c) {
  auto it =
      std::lower_bound(terms->begin(), terms->end(), mask,
                       [](const Multilinear::Term& t, std::uint16_t m) { return t.mask < m; });
  if (it != terms->end() && it->mask == mask) {
    it->c += c;
    if (it->c == 0) terms->erase(it);
  } else if (c != 0) {
    terms->insert(it, {mask, c});
  }
}

mpz_class Floor(const mpq_class& q) {
  mpz_class r;
  mpz_fdiv_q(r.get_mpz_t(), q.get_num_mpz_t(), q.get_den_mpz_t());
  return r;
}

bool IsPerfectSquare(const mpz_class& z) { return z >= 0 && mpz_perfect_square_p(z.get_mpz_t()); }

}  // namespace

// ---- Multilinear ----

Multilinear Multilinear::Constant(const mpq_class& c) {
  Multilinear p;
  if (c != 0) p.terms_.push_back({0, c});
  return p;
}

Multilinear Multilinear::Variable(int dim) {
  Multilinear p;
  p.terms_.push_back({static_cast<std::uint16_t>(1u << dim), mpq_class(1)});
  return p;
}

mpq_class Multilinear::ConstantValue() const { return terms_.empty() ? mpq_class(0) : terms_[0].c; }

bool Multilinear::operator==(const Multilinear& o) const {
  if (terms_.size() != o.terms_.size()) return false;
  for (size_t i = 0; i < terms_.size(); ++i)
    if (terms_[i].mask != o.terms_[i].mask || terms_[i].c != o.terms_[i].c) return false;
  return true;
}

Multilinear operator+(const Multilinear& a, const Multilinear& b) {
  Multilinear r = a;
  for (const auto& t : b.terms_) AddTerm(&r.terms_, t.mask, t.c);
  return r;
}

Multilinear operator-(const Multilinear& a, const Multilinear& b) {
  Multilinear r = a;
  for (const auto& t : b.terms_) AddTerm(&r.terms_, t.mask, -t.c);
  return r;
}

Multilinear Multilinear::operator-() const {
  Multilinear r = *this;
  for (auto& t : r.terms_) t.c = -t.c;
  return r;
}

Multilinear Multilinear::Scaled(const mpq_class& k) const {
  if (k == 0) return Multilinear();
  Multilinear r = *this;
  for (auto& t : r.terms_) t.c *= k;
  return r;
}

std::optional<Multilinear> Multilinear::Product(const Multilinear& a, const Multilinear& b) {
  Multilinear r;
  for (const auto& s : a.terms_)
    for (const auto& t : b.terms_) {
      if ((s.mask & t.mask) != 0) return std::nullopt;
      AddTerm(&r.terms_, static_cast<std::uint16_t>(s.mask | t.mask), s.c * t.c);
    }
  return r;
}

mpq_class Multilinear::At(const std::vector<mpq_class>& x) const {
  mpq_class sum = 0;
  for (const auto& t : terms_) {
    mpq_class v = t.c;
    for (int i = 0; i < 16; ++i)
      if ((t.mask >> i) & 1u) v *= x[static_cast<size_t>(i)];
    sum += v;
  }
  return sum;
}

// ---- BranchChoices ----

BranchChoices::BranchChoices(const std::vector<mpq_class>& lower,
                             const std::vector<mpq_class>& upper) {
  vertices_.push_back(lower);
  for (size_t i = 0; i < lower.size(); ++i) {
    if (lower[i] == upper[i]) continue;
    const size_t count = vertices_.size();
    for (size_t k = 0; k < count; ++k) {
      std::vector<mpq_class> v = vertices_[k];
      v[i] = upper[i];
      vertices_.push_back(std::move(v));
    }
  }
}

void BranchChoices::BeginRun() {
  taken_.clear();
  counts_.clear();
  hypotheses_.clear();
}

int BranchChoices::Choose(int count) {
  const size_t i = taken_.size();
  int c = i < prefix_.size() ? prefix_[i] : 0;
  c = std::clamp(c, 0, count - 1);
  taken_.push_back(c);
  counts_.push_back(count);
  return c;
}

void BranchChoices::AddHypothesis(const ExactForm& g) { hypotheses_.push_back(g); }

bool BranchChoices::Advance() {
  for (size_t i = taken_.size(); i-- > 0;) {
    if (taken_[i] + 1 < counts_[i]) {
      prefix_.assign(taken_.begin(), taken_.begin() + static_cast<std::ptrdiff_t>(i));
      prefix_.push_back(taken_[i] + 1);
      return true;
    }
  }
  return false;
}

void BranchChoices::Range(const Multilinear& p, mpq_class* lo, mpq_class* hi) const {
  bool first = true;
  for (const auto& v : vertices_) {
    const mpq_class x = p.At(v);
    if (first || x < *lo) *lo = x;
    if (first || x > *hi) *hi = x;
    first = false;
  }
}

ScopedBranchChoices::ScopedBranchChoices(BranchChoices* choices) : previous_(g_choices) {
  g_choices = choices;
}
ScopedBranchChoices::~ScopedBranchChoices() { g_choices = previous_; }

// ---- ExactForm ----

Interval EnclosureOf(const mpq_class& q) {
  const double d = q.get_d();  // rounds toward zero
  if (!std::isfinite(d)) return Interval::Entire();
  const mpq_class back(d);
  if (back == q) return Interval(d);
  return q > back ? Interval(d, internal::NextUp(d)) : Interval(internal::NextDown(d), d);
}

ExactForm::ExactForm(double x) : enc_(x) {
  if (std::isfinite(x)) poly_ = Multilinear::Constant(mpq_class(x));
}

ExactForm::ExactForm(double lower, double upper) : enc_(lower, upper) {
  if (lower == upper && std::isfinite(lower)) poly_ = Multilinear::Constant(mpq_class(lower));
}

ExactForm ExactForm::Variable(const Interval& range, int dim) {
  if (range.IsPoint()) return ExactForm(range.lower());
  ExactForm r = FromEnclosure(range);
  r.poly_ = Multilinear::Variable(dim);
  return r;
}

ExactForm ExactForm::FromPolynomial(Multilinear p, const Interval& enclosure) {
  ExactForm r;
  r.enc_ = p.IsConstant() ? EnclosureOf(p.ConstantValue()) : enclosure;
  r.poly_ = std::move(p);
  return r;
}

ExactForm ExactForm::FromEnclosure(const Interval& enclosure) {
  ExactForm r;
  r.enc_ = enclosure;
  r.poly_.reset();
  return r;
}

ExactForm operator+(const ExactForm& a, const ExactForm& b) {
  if (a.poly_ && b.poly_) return ExactForm::FromPolynomial(*a.poly_ + *b.poly_, a.enc_ + b.enc_);
  return ExactForm::FromEnclosure(a.enc_ + b.enc_);
}

ExactForm operator-(const ExactForm& a, const ExactForm& b) {
  if (a.poly_ && b.poly_) return ExactForm::FromPolynomial(*a.poly_ - *b.poly_, a.enc_ - b.enc_);
  return ExactForm::FromEnclosure(a.enc_ - b.enc_);
}

ExactForm operator-(const ExactForm& a) {
  if (a.poly_) return ExactForm::FromPolynomial(-*a.poly_, -a.enc_);
  return ExactForm::FromEnclosure(-a.enc_);
}

ExactForm operator*(const ExactForm& a, const ExactForm& b) {
  const Interval enc = a.enc_ * b.enc_;
  if (a.poly_ && b.poly_) {
    if (a.poly_->IsConstant())
      return ExactForm::FromPolynomial(b.poly_->Scaled(a.poly_->ConstantValue()), enc);
    if (b.poly_->IsConstant())
      return ExactForm::FromPolynomial(a.poly_->Scaled(b.poly_->ConstantValue()), enc);
    if (auto p = Multilinear::Product(*a.poly_, *b.poly_))
      return ExactForm::FromPolynomial(std::move(*p), enc);
  }
  return ExactForm::FromEnclosure(enc);
}

ExactForm operator/(const ExactForm& a, const ExactForm& b) {
  const Interval enc = a.enc_ / b.enc_;
  if (a.poly_ && b.poly_ && b.poly_->IsConstant() && b.poly_->ConstantValue() != 0)
    return ExactForm::FromPolynomial(a.poly_->Scaled(1 / b.poly_->ConstantValue()), enc);
  return ExactForm::FromEnclosure(enc);
}

ExactForm pow(const ExactForm& x, int n) {
  if (n == 0) return ExactForm(1.0);
  if (n < 0) return ExactForm(1.0) / pow(x, -n);
  ExactForm r = x;
  for (int k = 1; k < n; ++k) r = r * x;
  // The enclosure of a repeated product is wider than the power's (even powers are ≥ 0).
  const Interval p = pow(x.enc_, n);
  if (r.poly_ && r.poly_->IsConstant()) return r;
  return r.poly_ ? ExactForm::FromPolynomial(*r.poly_, p) : ExactForm::FromEnclosure(p);
}

ExactForm sqrt(const ExactForm& x) {
  // The language's sqrt is sqrt(max(x, 0)) (constraints/expression.h).
  if (x.enc_.upper() <= 0.0) return ExactForm(0.0);
  if (x.poly_ && x.poly_->IsConstant()) {
    const mpq_class q = x.poly_->ConstantValue();
    if (q <= 0) return ExactForm(0.0);
    if (IsPerfectSquare(q.get_num()) && IsPerfectSquare(q.get_den())) {
      mpz_class num, den;
      mpz_sqrt(num.get_mpz_t(), q.get_num_mpz_t());
      mpz_sqrt(den.get_mpz_t(), q.get_den_mpz_t());
      return ExactForm::FromPolynomial(Multilinear::Constant(mpq_class(num, den)), Interval(0.0));
    }
  }
  return ExactForm::FromEnclosure(sqrt(x.enc_));
}

namespace {

// The sign of a − b over the box when it is decided: −1 (a ≤ b everywhere), +1 (a ≥ b), 0.
int DecidedOrder(const ExactForm& a, const ExactForm& b) {
  if (a.upper() <= b.lower()) return -1;
  if (b.upper() <= a.lower()) return 1;
  if (!a.polynomial() || !b.polynomial()) return 0;
  if (*a.polynomial() == *b.polynomial()) return -1;
  if (g_choices == nullptr) return 0;
  mpq_class lo, hi;
  g_choices->Range(*a.polynomial() - *b.polynomial(), &lo, &hi);
  if (hi <= 0) return -1;
  if (lo >= 0) return 1;
  return 0;
}

}  // namespace

ExactForm fmin(const ExactForm& a, const ExactForm& b) {
  const int order = DecidedOrder(a, b);
  if (order < 0) return a;
  if (order > 0) return b;
  if (g_choices == nullptr || !a.poly_ || !b.poly_)
    return ExactForm::FromEnclosure(fmin(a.enc_, b.enc_));
  if (g_choices->Choose(2) == 0) {
    g_choices->AddHypothesis(a - b);
    return a;
  }
  g_choices->AddHypothesis(b - a);
  return b;
}

ExactForm fmax(const ExactForm& a, const ExactForm& b) { return -fmin(-a, -b); }

ExactForm abs(const ExactForm& x) {
  if (x.lower() >= 0.0) return x;
  if (x.upper() <= 0.0) return -x;
  return fmax(x, -x);
}

ExactForm floor(const ExactForm& x) {
  const double lo = std::floor(x.lower()), hi = std::floor(x.upper());
  if (lo == hi) return ExactForm(lo);
  if (x.poly_ && g_choices != nullptr) {
    mpq_class qlo, qhi;
    g_choices->Range(*x.poly_, &qlo, &qhi);
    const mpz_class flo = Floor(qlo), fhi = Floor(qhi);
    if (flo == fhi)
      return ExactForm::FromPolynomial(Multilinear::Constant(mpq_class(flo)), Interval(0.0));
  }
  constexpr double kMaxFloorBranches = 4;
  if (g_choices == nullptr || !std::isfinite(lo) || !std::isfinite(hi) ||
      hi - lo + 1 > kMaxFloorBranches)
    return ExactForm::FromEnclosure(floor(x.enc_));
  const double k = lo + g_choices->Choose(static_cast<int>(hi - lo) + 1);
  if (x.poly_) {
    // floor(x) = k where k ≤ x < k + 1; the closed relaxation k ≤ x ≤ k + 1 is enough.
    g_choices->AddHypothesis(ExactForm(k) - x);
    g_choices->AddHypothesis(x - ExactForm(k + 1.0));
  }
  return ExactForm(k);
}

ExactForm ceil(const ExactForm& x) { return -floor(-x); }

}  // namespace ccert::reachability::internal
