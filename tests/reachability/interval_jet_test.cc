// IntervalJet's smoothness bookkeeping: which gradient enclosures may be used where.
#include "reachability/interval_jet.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ccert::reachability
