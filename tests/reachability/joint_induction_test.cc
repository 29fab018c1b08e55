// k-induction on the paper's case study 2 (one joint, ±1 rad, ±1.5 rad/s, ±2 rad/s², 500 Hz):
// F_P' is proved with k = 1, F_P is not inductive, F_P* is tight.
#include "reachability/joint_induction.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/reachability/joint_test_cases.h"

namespace ccert::reachability {
namespace {

using testing::Builtin;
using testing::Compile;
using testing::JointLimits;
using testing::OneJointSchema;

JointInitialBox Rest() {
  JointInitialBox b;
  b.box = {Interval(0.0), Interval(0.0), Interval(0.0)};
  return b;
}

InductionResult Prove(const constraints::ConstraintSet& set,
                      const constraints::EStateSchema& schema, int max_k = 2) {
  const JointExtraction ex = ExtractJointSystems(set, schema);
  InductionOptions options;
  options.max_k = max_k;
  return ProveJointCompatibility(set, ex.joints[0], Rest(), options);
}

TEST(JointExtraction, TracksOnlyTheDimensionsTheRowsRead) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  ASSERT_EQ(ex.joints.size(), 1u);
  EXPECT_TRUE(ex.joints[0].tracked[0]);
  EXPECT_FALSE(ex.joints[0].tracked[1]);
  EXPECT_FALSE(ex.joints[0].tracked[2]);
  EXPECT_EQ(ex.joints[0].rows.size(), 4u);
  EXPECT_TRUE(ex.coupled.empty());
}

TEST(JointInduction, BrakingAwarePositionLimitIsOneInductive) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const InductionResult r = Prove(set, schema);
  ASSERT_EQ(r.status, InductionStatus::kProved) << r.reason;
  EXPECT_EQ(r.k, 1);
  EXPECT_GT(r.step.min_margin_proved, 0.0);
  EXPECT_NEAR(r.step.min_width_sampled, 1.0652e-5, 0.02e-5);
  EXPECT_LE(r.step.min_margin_proved, r.step.min_width_sampled);
}

TEST(JointInduction, NaivePositionLimitIsNeverProved) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  InductionOptions options;
  options.max_k = 1;
  options.max_boxes = 100000;
  const InductionResult r = ProveJointCompatibility(set, ex.joints[0], Rest(), options);
  EXPECT_NE(r.status, InductionStatus::kProved) << r.reason;
}

TEST(JointInduction, NaivePositionLimitIsProvedWhenTheJointStopsInOneStep) {
  JointLimits limits;
  limits.dt = 0.01;
  limits.qd_min = -0.015, limits.qd_max = 0.015;  // q̇_M < |q̈| δt = 0.02
  const auto schema = OneJointSchema(limits);
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const InductionResult r = Prove(set, schema);
  ASSERT_EQ(r.status, InductionStatus::kProved) << r.reason;
  EXPECT_EQ(r.k, 1);
}

TEST(JointInduction, PositionAndVelocityAloneAreOneInductive) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V")});
  const InductionResult r = Prove(set, schema);
  ASSERT_EQ(r.status, InductionStatus::kProved) << r.reason;
  EXPECT_EQ(r.k, 1);
}

TEST(JointInduction, ExactBrakingBoundIsTightNeverFalsified) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P*"), Builtin("F_V"), Builtin("F_A")});
  const InductionResult r = Prove(set, schema);
  EXPECT_EQ(r.status, InductionStatus::kTight) << r.reason;
}

}  // namespace
}  // namespace ccert::reachability
