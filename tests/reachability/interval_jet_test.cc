// IntervalJet's smoothness bookkeeping: which gradient enclosures may be used where.
#include "reachability/interval_jet.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace ccert::reachability {
namespace {

TEST(IntervalJetSmoothness, SqrtAtZeroIsRoughOnlyInTheVariablesOfItsArgument) {
  const IntervalJet x = IntervalJet::Variable(Interval(-1e-3, 1e-3), 0);
  const IntervalJet y = IntervalJet::Variable(Interval(1.0, 2.0), 1);
  const IntervalJet f = sqrt(fmax(x, IntervalJet(0.0))) + y * y;
  EXPECT_FALSE(f.smooth());
  EXPECT_FALSE(f.smooth_in(0));
  EXPECT_TRUE(f.smooth_in(1));
  EXPECT_LE(f.grad(1).lower(), 2.0);
  EXPECT_GE(f.grad(1).upper(), 4.0);
  // Away from 0 the same expression is smooth everywhere.
  const IntervalJet z = IntervalJet::Variable(Interval(0.5, 1.0), 0);
  EXPECT_TRUE((sqrt(z) + y * y).smooth());
}

TEST(IntervalJetSmoothness, ValuesFromBoundsAreRoughEverywhereUntilASeedIsAdded) {
  IntervalJet hull(0.0, 1.0);
  EXPECT_FALSE(hull.smooth_in(0));
  EXPECT_FALSE(hull.smooth_in(5));
  EXPECT_TRUE(IntervalJet(0.5, 0.5).smooth());
  // A seed declares an exact partial derivative: along it the value is smooth again.
  hull.SetGradient(3, Interval(1.0));
  EXPECT_TRUE(hull.smooth_in(3));
  EXPECT_FALSE(hull.smooth_in(2));
  const IntervalJet g = hull * IntervalJet(2.0);
  EXPECT_TRUE(g.smooth_in(3));
  EXPECT_TRUE(g.grad(3).Contains(2.0));
  EXPECT_LT(g.grad(3).width(), 1e-15);
}

TEST(IntervalJetSmoothness, DivisionByAnIntervalHoldingZeroIsRoughInItsVariables) {
  const IntervalJet x = IntervalJet::Variable(Interval(-1.0, 1.0), 0);
  const IntervalJet y = IntervalJet::Variable(Interval(1.0, 2.0), 1);
  const IntervalJet q = y / x;
  EXPECT_FALSE(q.smooth_in(0));
  EXPECT_FALSE(q.smooth_in(1));
  EXPECT_TRUE(q.smooth_in(2));
}

// F_P' near its limit (r = sqrt(d) small, e = 0.1): the sum r − 1.5e + 1.5e²/(r + e) and the
// product r (1 − 1.5e/(r + e)) are one function. The product encloses the value 5× tighter,
// and the sum's derivative 1 − 1.5e²/(r + e)² reads r once: the intersection keeps both.
TEST(IntervalJetForms, EqualFormsKeepTheTighterValueAndGradient) {
  const double e = 0.1;
  const IntervalJet r = IntervalJet::Variable(Interval(2.8e-6, 1.5e-5), 0);
  const IntervalJet sum =
      r - IntervalJet(1.5 * e) + IntervalJet(1.5 * e * e) / (r + IntervalJet(e));
  const IntervalJet product = r * (IntervalJet(1.0) - IntervalJet(1.5 * e) / (r + IntervalJet(e)));
  const IntervalJet both = IntersectForms(sum, product);
  EXPECT_LT(product.value().width(), 0.25 * sum.value().width());
  EXPECT_EQ(both.value().lower(), std::max(sum.lower(), product.lower()));
  EXPECT_EQ(both.value().upper(), std::min(sum.upper(), product.upper()));
  // The true range, −r/2 + O(r²) at both ends, is inside.
  EXPECT_LE(both.lower(), 2.8e-6 * (2.8e-6 - 0.5 * e) / (2.8e-6 + e));
  EXPECT_GE(both.upper(), 1.5e-5 * (1.5e-5 - 0.5 * e) / (1.5e-5 + e));
  EXPECT_TRUE(both.smooth());
  EXPECT_LE(both.grad(0).width(), sum.grad(0).width());
  EXPECT_LE(both.grad(0).width(), product.grad(0).width());
  // g'(r) = (r² + 2er − 0.5e²)/(r + e)² runs from −0.49992 to −0.49970 on this box.
  EXPECT_TRUE(both.grad(0).Contains(Interval(-0.49991, -0.49971)));
}

TEST(IntervalJetForms, AGradientValidInOneFormIsValidInTheIntersection) {
  const IntervalJet x = IntervalJet::Variable(Interval(-1e-3, 1e-3), 0);
  const IntervalJet rough = sqrt(x * x);  // |x|: not smooth at 0 in this form
  ASSERT_FALSE(rough.smooth_in(0));
  const IntervalJet both = IntersectForms(rough, IntervalJet(0.0, 1e-3));
  EXPECT_FALSE(both.smooth_in(0));  // neither form's gradient is valid
  const IntervalJet seeded = IntersectForms(rough, IntervalJet::Variable(Interval(0.0, 1e-3), 0));
  EXPECT_TRUE(seeded.smooth_in(0));
  EXPECT_EQ(seeded.grad(0).lower(), 1.0);
  // Disjoint enclosures cannot both be sound: the first is kept.
  EXPECT_EQ(IntersectForms(Interval(0.0, 1.0), Interval(2.0, 3.0)).upper(), 1.0);
}

}  // namespace
}  // namespace ccert::reachability
