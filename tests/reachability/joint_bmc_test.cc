// Witness search on the paper's case study 2 (one joint, ±1 rad, ±1.5 rad/s, ±2 rad/s²,
// 500 Hz): F_P yields a replayed witness from rest with the paper's overshoot; F_P' yields none.
#include "reachability/joint_bmc.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "tests/reachability/joint_test_cases.h"

namespace ccert::reachability {
namespace {

using testing::Builtin;
using testing::Compile;
using testing::OneJointSchema;

JointInitialBox Point(double q, double qd, double qdd = 0.0) {
  JointInitialBox b;
  b.box = {Interval(q), Interval(qd), Interval(qdd)};
  return b;
}

TEST(JointWitnessSearch, NaivePositionLimitOvershootsByAboutFiftySixCentiradians) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const BmcResult r = SearchJointWitness(set, ex.joints[0], Point(0, 0), {});
  ASSERT_TRUE(r.found);
  const JointWitness& w = r.witness;
  EXPECT_TRUE(w.confirmed);
  EXPECT_EQ(w.states.front(), (JointState{0.0, 0.0, 0.0}));
  EXPECT_EQ(w.states.size(), w.controls.size() + 1);
  EXPECT_TRUE(w.intervals.back().empty());
  EXPECT_GT(w.crossing, 1.0);  // F_A needs u >= ~1.49, F_P allows u <= ~0
  EXPECT_EQ(set.rows()[static_cast<size_t>(w.upper_row)].builtin, "F_P");
  EXPECT_EQ(set.rows()[static_cast<size_t>(w.lower_row)].builtin, "F_A");
  EXPECT_GE(w.overshoot, 0.560);
  EXPECT_LE(w.overshoot, 0.5625);
  // Every intermediate control is admissible in plain double evaluation.
  for (size_t k = 0; k < w.controls.size(); ++k) {
    EXPECT_GE(w.controls[k], w.intervals[k].lower);
    EXPECT_LE(w.controls[k], w.intervals[k].upper);
  }
}

TEST(JointWitnessSearch, BrakingAwarePositionLimitHasNoWitness) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const BmcResult r = SearchJointWitness(set, ex.joints[0], Point(0, 0), {});
  EXPECT_FALSE(r.found);
}

TEST(JointWitnessSearch, InitialStateAlreadyEmptyIsAWitnessOfLengthZero) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const BmcResult r = SearchJointWitness(set, ex.joints[0], Point(0.9, 1.5), {});
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.witness.controls.empty());
  EXPECT_TRUE(r.witness.confirmed);
  EXPECT_GT(r.witness.overshoot, 0.4);
}

TEST(JointWitnessSearch, JerkLimitCannotTurnTheAccelerationAroundInTime) {
  testing::JointLimits limits;
  const auto schema = OneJointSchema(limits);
  const auto set = Compile(
      schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A"),
               testing::UserRow("jerk_upper", "((u[j] - qd[j]) / dt - qdd[j]) / dt <= 80"),
               testing::UserRow("jerk_lower", "((u[j] - qd[j]) / dt - qdd[j]) / dt >= -80")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  EXPECT_TRUE(ex.joints[0].tracked[2]);
  const BmcResult r = SearchJointWitness(set, ex.joints[0], Point(0, 0, 0), {});
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.witness.confirmed);
  const auto& rows = set.rows();
  const std::string up = rows[static_cast<size_t>(r.witness.upper_row)].name;
  const std::string lo = rows[static_cast<size_t>(r.witness.lower_row)].name;
  EXPECT_TRUE(up == "F_P'" || lo == "F_P'") << up << " vs " << lo;
  EXPECT_TRUE(up.rfind("jerk", 0) == 0 || lo.rfind("jerk", 0) == 0) << up << " vs " << lo;
}

}  // namespace
}  // namespace ccert::reachability

namespace ccert::reachability {
namespace {

// Brute force: random and extremal admissible control sequences from random admissible
// initial states never reach an empty admissible set for the proved formulations.
int EmptySetsFound(const constraints::ConstraintSet& set, const JointSystem& system,
                   std::uint64_t seed) {
  JointRowEvaluator<double> rows(set, system);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int empty = 0;
  for (int run = 0; run < 200; ++run) {
    JointState s{-1.0 + 2.0 * uni(rng), -1.5 + 3.0 * uni(rng), 0.0};
    if (PointAdmissibleInterval(system, rows.Evaluate(s)).empty()) continue;  // not admissible
    for (int k = 0; k < 1500; ++k) {
      const AdmissibleInterval ai = PointAdmissibleInterval(system, rows.Evaluate(s));
      if (ai.empty()) {
        ++empty;
        break;
      }
      const double r = uni(rng);
      const double u = r < 0.45 ? ai.upper : r < 0.9 ? ai.lower : ai.lower + uni(rng) * ai.width();
      s = Step(s, u, system.dt);
    }
  }
  return empty;
}

TEST(BruteForce, ProvedFormulationsNeverReachAnEmptySet) {
  const auto schema = OneJointSchema({});
  for (const auto& specs :
       {std::vector<constraints::ConstraintSpec>{Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")},
        std::vector<constraints::ConstraintSpec>{Builtin("F_P"), Builtin("F_V")}}) {
    const auto set = Compile(schema, specs);
    const JointExtraction ex = ExtractJointSystems(set, schema);
    EXPECT_EQ(EmptySetsFound(set, ex.joints[0], 7), 0) << specs[0].builtin;
  }
  testing::JointLimits slow;
  slow.dt = 0.01;
  slow.qd_min = -0.015, slow.qd_max = 0.015;
  const auto slow_schema = OneJointSchema(slow);
  const auto set = Compile(slow_schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  EXPECT_EQ(EmptySetsFound(set, ExtractJointSystems(set, slow_schema).joints[0], 11), 0);
}

}  // namespace
}  // namespace ccert::reachability
