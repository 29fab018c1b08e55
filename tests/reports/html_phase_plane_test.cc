// The braking (IVS) region on the HTML phase plane is drawn from what the analysis gives in
// phase_plane (ivs_towards_max, ivs_towards_min, witness_ivs_entry_step): closed along the
// limit it starts at, left out when the report has none or a point is not finite.
#include "reports/internal/html_phase_plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ccert::reports::internal {
namespace {

// Three points of a boundary towards q_M = 1 up to q̇_M = 1.5 (|q̈| = 2) and its mirror.
AnalysisView WithBoundaries() {
  AnalysisView a;
  PhasePlaneData plane;
  plane.ivs_towards_max = PhaseCurveData{{1.0, 0.859375, 0.4375}, {0.0, 0.75, 1.5}};
  plane.ivs_towards_min = PhaseCurveData{{-1.0, -0.859375, -0.4375}, {0.0, -0.75, -1.5}};
  a.phase_plane = plane;
  return a;
}

TEST(IvsRegionOf, ClosesEachBoundaryAlongItsLimit) {
  const ContinuousIvsRegion ivs = IvsRegionOf(WithBoundaries());
  ASSERT_EQ(ivs.polygons.size(), 2u);
  const std::vector<PhasePoint>& up = ivs.polygons[0];
  ASSERT_EQ(up.size(), 5u);  // (q_M, 0), the 3 boundary points, (q_M, q̇_M)
  EXPECT_EQ(up.front().q, 1.0);
  EXPECT_EQ(up.front().qd, 0.0);
  EXPECT_EQ(up[3].q, 0.4375);
  EXPECT_EQ(up.back().q, 1.0);
  EXPECT_EQ(up.back().qd, 1.5);
  EXPECT_EQ(ivs.polygons[1].back().q, -1.0);
  EXPECT_EQ(ivs.polygons[1].back().qd, -1.5);
  EXPECT_FALSE(ivs.witness_entry);
}

TEST(IvsRegionOf, DrawsNothingTheReportDoesNotGive) {
  EXPECT_TRUE(IvsRegionOf(AnalysisView{}).polygons.empty());
  AnalysisView a = WithBoundaries();
  a.phase_plane->ivs_towards_max->q[1] = NAN;  // a boundary with a hole is left out
  a.phase_plane->ivs_towards_min.reset();
  EXPECT_TRUE(IvsRegionOf(a).polygons.empty());
}

TEST(IvsRegionOf, TakesTheWitnessEntryWhenTheWitnessHasThatState) {
  AnalysisView a = WithBoundaries();
  a.phase_plane->witness_ivs_entry = 2;
  EXPECT_FALSE(IvsRegionOf(a).witness_entry);  // no witness states
  a.series = WitnessData{};
  a.series->q = {0.0, 0.1, 0.5};
  a.series->qd = {1.5, 1.5, 1.5};
  ASSERT_TRUE(IvsRegionOf(a).witness_entry);
  EXPECT_EQ(*IvsRegionOf(a).witness_entry, 2u);
  a.phase_plane->witness_ivs_entry = 3;  // past the last state: ignored
  EXPECT_FALSE(IvsRegionOf(a).witness_entry);
}

}  // namespace
}  // namespace ccert::reports::internal
