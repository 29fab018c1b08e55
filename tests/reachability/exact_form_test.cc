// The exact forms behind the exact decisions (reachability/internal/exact_form.h): their
// polynomials are exact where intervals widen, undecided branches record the hypothesis that
// selects them, and the multiplier LP (internal/exact_lp.h) finds what a hand computation does.
#include "reachability/internal/exact_form.h"

#include <gtest/gtest.h>

#include <vector>

#include "reachability/internal/exact_lp.h"

namespace ccert::reachability::internal {
namespace {

TEST(ExactForm, CancellationIsExactWhereIntervalsWiden) {
  const ExactForm x = ExactForm::Variable(Interval(0.25, 0.75), 0);
  // (x + 0.1) − x: an interval keeps the width of x twice; the polynomial is the constant 0.1.
  const ExactForm d = (x + ExactForm(0.1)) - x;
  ASSERT_TRUE(d.polynomial());
  ASSERT_TRUE(d.polynomial()->IsConstant());
  EXPECT_EQ(d.polynomial()->ConstantValue(), mpq_class(0.1));
  EXPECT_LE(d.upper() - d.lower(), 2e-17);
  const Interval widened = (Interval(0.25, 0.75) + Interval(0.1)) - Interval(0.25, 0.75);
  EXPECT_GT(widened.upper() - widened.lower(), 0.99);
}

TEST(ExactForm, ProductsStayMultilinearOrDropThePolynomial) {
  const ExactForm x = ExactForm::Variable(Interval(0.0, 1.0), 0);
  const ExactForm y = ExactForm::Variable(Interval(-1.0, 2.0), 1);
  const ExactForm xy = x * y - ExactForm(3.0) * x;
  ASSERT_TRUE(xy.polynomial());
  const std::vector<mpq_class> at{mpq_class(1, 2), mpq_class(2)};
  EXPECT_EQ(xy.polynomial()->At(at), mpq_class(1, 2) * 2 - 3 * mpq_class(1, 2));
  EXPECT_FALSE((x * x).polynomial());  // x² is not multilinear
  EXPECT_FALSE((x / y).polynomial());  // a quotient by a variable
  ASSERT_TRUE((x / ExactForm(3.0)).polynomial());
  EXPECT_EQ((x / ExactForm(3.0)).polynomial()->At({mpq_class(1), mpq_class(0)}), mpq_class(1, 3));
}

TEST(ExactForm, AnUndecidedMinBranchesWithTheHypothesisThatSelectsIt) {
  const std::vector<mpq_class> lo{mpq_class(0)}, hi{mpq_class(1)};
  BranchChoices choices(lo, hi);
  const ScopedBranchChoices scope(&choices);
  const ExactForm x = ExactForm::Variable(Interval(0.0, 1.0), 0);
  const ExactForm half(0.5);
  std::vector<mpq_class> values;  // min(x, 0.5) at x = 1 on each branch
  int runs = 0;
  do {
    choices.BeginRun();
    const ExactForm m = fmin(x, half);
    ASSERT_TRUE(m.polynomial());
    ASSERT_EQ(choices.hypotheses().size(), 1u);
    const Multilinear& g = *choices.hypotheses()[0].polynomial();
    // Branch x: x − 0.5 ≤ 0; branch 0.5: 0.5 − x ≤ 0.
    values.push_back(m.polynomial()->At({mpq_class(1)}));
    EXPECT_EQ(g.At({mpq_class(1)}), runs == 0 ? mpq_class(1, 2) : mpq_class(-1, 2));
    ++runs;
  } while (choices.Advance());
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(values, (std::vector<mpq_class>{mpq_class(1), mpq_class(1, 2)}));
  // Decided on the box by its vertices: no branch.
  choices.BeginRun();
  const ExactForm decided = fmin(x, ExactForm(1.0));
  EXPECT_EQ(choices.decisions(), 0);
  EXPECT_EQ(*decided.polynomial(), *x.polynomial());
}

TEST(ExactForm, AFloorWhoseArgumentHasNoPolynomialTakesEachIntegerOfItsRange) {
  const std::vector<mpq_class> lo{mpq_class(3)}, hi{mpq_class(5)};
  BranchChoices choices(lo, hi);
  const ScopedBranchChoices scope(&choices);
  const ExactForm x = ExactForm::Variable(Interval(3.0, 5.0), 0);
  std::vector<mpq_class> seen;
  do {
    choices.BeginRun();
    const ExactForm f = floor(sqrt(x));  // sqrt(x) ∈ [1.73, 2.24]: floor 1 or 2
    ASSERT_TRUE(f.polynomial());
    seen.push_back(f.polynomial()->ConstantValue());
    EXPECT_TRUE(choices.hypotheses().empty());
  } while (choices.Advance());
  EXPECT_EQ(seen, (std::vector<mpq_class>{mpq_class(1), mpq_class(2)}));
}

// c = x − y on [0, 1]², hypothesis g = y − x ≤ 0: c + 1·g = 0 ≥ 0 at every vertex.
TEST(ExactLp, FindsTheMultiplierOfAHandExample) {
  // Vertices (0,0), (1,0), (0,1), (1,1).
  const std::vector<mpq_class> c{0, 1, -1, 0};
  const std::vector<std::vector<mpq_class>> g{{0, -1, 1, 0}};
  std::vector<mpq_class> mu;
  ASSERT_TRUE(FindNonNegativeMultipliers(c, g, &mu));
  ASSERT_EQ(mu.size(), 1u);
  EXPECT_GE(mu[0], 1);
  // Without the hypothesis c is negative at (0, 1).
  EXPECT_FALSE(FindNonNegativeMultipliers(c, {}, &mu));
  // A hypothesis that holds where c < 0 does not help.
  EXPECT_FALSE(FindNonNegativeMultipliers(c, {{0, 0, -1, 0}}, &mu));
}

}  // namespace
}  // namespace ccert::reachability::internal
