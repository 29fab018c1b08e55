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
using testing::RestAtZero;

InductionResult Prove(const constraints::ConstraintSet& set,
                      const constraints::EStateSchema& schema, int max_k = 2) {
  const JointExtraction ex = ExtractJointSystems(set, schema);
  InductionOptions options;
  options.max_k = max_k;
  return ProveJointCompatibility(set, ex.joints[0], RestAtZero(), options);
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

// "Not proved" alone is what a prover that always gives up says. With the same options the
// prover must prove F_P' (the positive control), and on F_P it must search the step
// obligation to its box budget after proving the bounded check from rest. The engine finds no
// counterexample to induction for F_P within that budget, so the test builds one itself and
// checks it with the compiled rows: "not proved" is the right answer, not a give-up.
TEST(JointInduction, NaivePositionLimitIsNotProvedWithTheBudgetThatProvesTheBrakingAwareOne) {
  const auto schema = OneJointSchema({});
  InductionOptions options;
  options.max_k = 1;
  options.max_boxes = 100000;
  const auto braking_set = Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction braking = ExtractJointSystems(braking_set, schema);
  const InductionResult proved =
      ProveJointCompatibility(braking_set, braking.joints[0], RestAtZero(), options);
  ASSERT_EQ(proved.status, InductionStatus::kProved) << proved.reason;
  EXPECT_LT(proved.step.boxes, options.max_boxes);

  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const JointSystem& system = ex.joints[0];
  const InductionResult r = ProveJointCompatibility(set, system, RestAtZero(), options);
  EXPECT_NE(r.status, InductionStatus::kProved) << r.reason;
  EXPECT_FALSE(r.failure_in_base);
  EXPECT_EQ(r.last_failure.status, BnbStatus::kBudget) << r.reason;
  EXPECT_GT(r.last_failure.boxes, options.max_boxes);  // it searched, it did not give up
  EXPECT_EQ(r.bounded_steps, options.bounded_steps);   // proved from rest up to 4 steps

  // A counterexample to induction at k = 1: full speed 3 mm before the limit, the control at
  // the top of its admissible interval lands on the limit at full speed, where F_P admits
  // u <= 0 and F_A needs u >= 1.5 - 2 δt.
  JointRowEvaluator<double> rows(set, system);
  const double dt = system.dt;
  const std::array<double, kNumStateDims> before{1.0 - 1.5 * dt, 1.5, 0.0};
  const AdmissibleInterval now = PointAdmissibleInterval(system, rows.Evaluate(before));
  ASSERT_LE(now.lower, now.upper);  // admissible now
  const double u = now.upper;
  EXPECT_NEAR(u, 1.5, 1e-9);
  const std::array<double, kNumStateDims> after{before[0] + u * dt, u, (u - before[1]) / dt};
  for (int d = 0; d < 2; ++d) {  // both states lie in the limits (σ ∈ D)
    EXPECT_LE(system.limit_lower[static_cast<size_t>(d)], before[static_cast<size_t>(d)]);
    EXPECT_LE(before[static_cast<size_t>(d)], system.limit_upper[static_cast<size_t>(d)]);
    EXPECT_LE(system.limit_lower[static_cast<size_t>(d)], after[static_cast<size_t>(d)] + 1e-12);
    EXPECT_LE(after[static_cast<size_t>(d)], system.limit_upper[static_cast<size_t>(d)] + 1e-12);
  }
  const AdmissibleInterval next = PointAdmissibleInterval(system, rows.Evaluate(after));
  EXPECT_GT(next.lower - next.upper, 1.4);  // empty after the step, by far more than rounding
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
