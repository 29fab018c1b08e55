// The braking (IVS) region the HTML phase plane still computes from the joint limits, pinned
// down before it moves into the analysis' phase_plane payload: its boundary, where it stops
// and where a witness enters it.
#include "reports/internal/html_phase_plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ccert::reports::internal {
namespace {

JointLimits PaperLimits() {  // ±1 rad, ±1.5 rad/s, ±2 rad/s²
  JointLimits l;
  l.q_min = -1.0;
  l.q_max = 1.0;
  l.qd_min = -1.5;
  l.qd_max = 1.5;
  l.qdd_min = -2.0;
  l.qdd_max = 2.0;
  return l;
}

Range Span(double lo, double hi) {
  Range r;
  r.Include(lo);
  r.Include(hi);
  return r;
}

TEST(ContinuousIvsRegion, IsBoundedByTheStopDistanceTowardsEachLimit) {
  const ContinuousIvsRegion ivs =
      ComputeContinuousIvsRegion(PaperLimits(), Span(-2, 2), Span(-2, 2), {}, {});
  ASSERT_EQ(ivs.polygons.size(), 2u);
  const std::vector<PhasePoint>& up = ivs.polygons[0];
  ASSERT_EQ(up.size(), 123u);  // (q_M, 0), 121 boundary points, (q_M, q̇_M)
  EXPECT_EQ(up.front().q, 1.0);
  EXPECT_EQ(up.front().qd, 0.0);
  EXPECT_EQ(up.back().q, 1.0);
  EXPECT_EQ(up.back().qd, 1.5);
  // At q̇ = 1.5 rad/s the joint needs 0.5625 rad to stop at 2 rad/s² (DESIGN.md §2).
  EXPECT_DOUBLE_EQ(up[121].qd, 1.5);
  EXPECT_DOUBLE_EQ(up[121].q, 1.0 - 0.5625);
  const std::vector<PhasePoint>& down = ivs.polygons[1];
  EXPECT_EQ(down.back().q, -1.0);
  EXPECT_EQ(down.back().qd, -1.5);
  EXPECT_DOUBLE_EQ(down[121].q, -1.0 + 0.5625);
  EXPECT_FALSE(ivs.witness_entry);
}

TEST(ContinuousIvsRegion, StopsAtTheOtherLimitAndUsesTheExtentWhereALimitIsMissing) {
  JointLimits l = PaperLimits();
  l.q_min = 0.9;  // the braking curve at q̇_M reaches q = 0.4375, beyond this
  l.qd_max.reset();
  const ContinuousIvsRegion ivs = ComputeContinuousIvsRegion(l, Span(-2, 2), Span(-3, 1.5), {}, {});
  ASSERT_FALSE(ivs.polygons.empty());
  for (const PhasePoint& pt : ivs.polygons[0]) EXPECT_GE(pt.q, 0.9);
  EXPECT_EQ(ivs.polygons[0].back().qd, 1.5);  // the extent's top, not a limit
}

TEST(ContinuousIvsRegion, IsEmptyWithoutAPositionLimitOrABrakingAcceleration) {
  JointLimits l = PaperLimits();
  l.qdd_min.reset();
  l.qdd_max = -1.0;  // no braking towards q_min
  EXPECT_TRUE(ComputeContinuousIvsRegion(l, Span(-2, 2), Span(-2, 2), {}, {}).polygons.empty());
  EXPECT_TRUE(
      ComputeContinuousIvsRegion(JointLimits{}, Span(-2, 2), Span(-2, 2), {}, {}).polygons.empty());
}

TEST(ContinuousIvsRegion, FindsTheFirstWitnessStateThatCannotStopInTime) {
  // q + q̇²/4 > 1: false at (0, 1.5) (0.5625), true at (0.5, 1.5) (1.0625).
  const std::vector<double> q = {0.0, NAN, 0.5, 0.9}, qd = {1.5, 1.5, 1.5, 0.0};
  const ContinuousIvsRegion ivs =
      ComputeContinuousIvsRegion(PaperLimits(), Span(-2, 2), Span(-2, 2), q, qd);
  ASSERT_TRUE(ivs.witness_entry);
  EXPECT_EQ(*ivs.witness_entry, 2u);
}

}  // namespace
}  // namespace ccert::reports::internal
