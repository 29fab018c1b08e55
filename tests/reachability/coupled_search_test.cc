// Falsification of coupled sets: the approach strategies find a replayed path to an exactly
// empty admissible set for the planar arm toward its wall (case 11), the replay refuses a
// tampered path, and the evaluator's rows at a point agree with the geometry.
#include "reachability/coupled_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "constraints/case_file.h"
#include "tests/reachability/bundled_case.h"

namespace ccert::reachability {
namespace {

using testing::LoadBundledCase;

TEST(RobotEvaluator, ObstacleRowIsJabAgainstDistanceOverDt) {
  const constraints::Case c = LoadBundledCase("11_planar_wall_conflict.yaml");
  auto e = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(e.ok()) << e.diagnostics.Format();
  constraints::RobotState s{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  ASSERT_TRUE(e.value->Evaluate(s));
  // Stretched along +x, the tool capsule (radius 0.05) ends at x = 1.25 behind the face at
  // x = 1.0: link3 penetrates; link2 ends at x = 0.9 + 0.05 = 0.95, 0.05 m from the face.
  int link2 = -1;
  for (int p = 0; p < e.value->num_pairs(); ++p)
    if (e.value->PairLabel(p) == "(link2, wall)") link2 = p;
  ASSERT_GE(link2, 0);
  EXPECT_NEAR(e.value->distance(link2), 0.05, 1e-12);
  // Rotating joint1 moves link2 sideways (no approach); the normal is +x.
  EXPECT_NEAR(e.value->jab(link2)[0], 0.0, 1e-12);
  const auto& infos = c.constraints.rows();
  for (size_t r = 0; r < infos.size(); ++r)
    if (infos[r].label == "F_O(link2, wall)") {
      EXPECT_NEAR(e.value->rows().b[r], 0.05 / 0.002, 1e-9);
    }
}

TEST(CoupledSearch, FindsAReplayedConflictOfTheObstacleRowAndTheAccelerationLimits) {
  const constraints::Case c = LoadBundledCase("11_planar_wall_conflict.yaml");
  auto e = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(e.ok());
  const CoupledSearchResult r = SearchCoupledWitness(&*e.value, CoupledSearchOptions{});
  ASSERT_TRUE(r.found) << r.description;
  const CoupledWitness& w = r.witness;
  EXPECT_EQ(w.states.size(), w.controls.size() + 1);
  EXPECT_EQ(ReplayCoupledWitness(&*e.value, w), "");
  EXPECT_TRUE(w.exact.empty);
  bool obstacle = false, acceleration = false;
  for (const ConflictMember& m : w.exact.conflict) {
    ASSERT_EQ(m.kind, ConflictMember::Kind::kRow);
    const std::string& b = c.constraints.rows()[static_cast<size_t>(m.index)].builtin;
    obstacle = obstacle || b == "F_O";
    acceleration = acceleration || b == "F_A";
  }
  EXPECT_TRUE(obstacle && acceleration);
  // The final state is instant-safe and close: the approach speed exceeds what F_O admits
  // plus what one step of deceleration absorbs (the emptiness condition, first order).
  const ApproachSample& last = w.samples.back();
  EXPECT_GE(last.distance, 0.0);
  EXPECT_LT(last.margin, 0.0);
  EXPECT_GT(last.approach_speed - last.absorbable, last.allowed_speed);
  // Braking at full rate from there, the link does not stop before the wall.
  EXPECT_LT(w.braking_min_distance, 0.0);

  // Tampering: a control moved outside a row, or a state that does not follow.
  CoupledWitness moved = w;
  moved.controls[0][0] += 1.0;  // beyond F_A: |Δu| ≤ q̈ δt = 0.004 rad/s
  moved.states[1] = constraints::StepRobot(moved.states[0], moved.controls[0], c.schema.dt);
  EXPECT_NE(ReplayCoupledWitness(&*e.value, moved), "");
  CoupledWitness shifted = w;
  shifted.states.back().q[0] += 1e-3;
  EXPECT_NE(ReplayCoupledWitness(&*e.value, shifted), "");
  CoupledWitness short_path = w;
  short_path.states.pop_back();
  short_path.controls.pop_back();
  EXPECT_NE(ReplayCoupledWitness(&*e.value, short_path), "");  // not empty one step earlier
}

TEST(CoupledSearch, FindsNothingWhereEveryJointStopsInOneStep) {
  // Case 12: u = 0 is always admissible (proved elsewhere); the search must not invent a
  // finding: no run and no sample meets an empty set.
  const constraints::Case c = LoadBundledCase("12_planar_wall_slow.yaml");
  auto e = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(e.ok());
  CoupledSearchOptions options;
  options.max_steps = 400;
  options.samples = 300;
  const CoupledSearchResult r = SearchCoupledWitness(&*e.value, options);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_GT(r.min_margin_seen, 0.0);
  EXPECT_GT(r.samples_kept, 0);
}

}  // namespace
}  // namespace ccert::reachability
