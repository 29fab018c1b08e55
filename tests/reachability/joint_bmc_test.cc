// Witness search on the paper's case study 2 (one joint, ±1 rad, ±1.5 rad/s, ±2 rad/s²,
// 500 Hz): F_P yields a replayed witness from rest with the paper's overshoot; F_P' yields none.
#include "reachability/joint_bmc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

#include "reachability/joint_induction.h"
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

// ±1.5 rad/s, ±2 rad/s², δt = 2 ms: 375 steps to stop from full speed, doubled, plus 100.
TEST(BestEffortBraking, IsCappedAtTwiceTheStepsToStopFromFullSpeedPlusASlack) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const JointSystem& system = ex.joints[0];
  EXPECT_EQ(BrakingStepCap(system, 0.0), 2 * 375 + kBrakingSlackSteps);
  EXPECT_EQ(BrakingStepCap(system, 3.0), 2 * 750 + kBrakingSlackSteps);
  EXPECT_EQ(BrakingStepCap(system, 1e300), kMaxBrakingSteps);
}

TEST(BestEffortBraking, FromRestWithinTheLimitsTakesNoStepAndSaysSo) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const JointSystem& system = ex.joints[0];
  JointWitness w;
  w.states = {JointState{0.5, 0.0, 0.0}};
  ComputeBestEffort(set, system, &w);
  EXPECT_EQ(w.overshoot, 0.0);
  EXPECT_EQ(w.best_effort_steps, 0);
  EXPECT_EQ(w.overshoot_note, "the joint is at rest at the final state: no braking, no overshoot");
  // From full speed 0.1 rad before the limit it brakes to a stop: a meaningful overshoot.
  w.states = {JointState{0.9, 1.5, 0.0}};
  ComputeBestEffort(set, system, &w);
  EXPECT_GT(w.overshoot, 0.4);
  EXPECT_LE(w.overshoot, 0.4625);
  EXPECT_NEAR(w.best_effort_steps, 375, 1);
  EXPECT_EQ(w.overshoot_note, "");
}

// DESIGN.md §3: the depth scales with the problem. ±1 rad, ±1.5 rad/s, ±2 rad/s²: crossing
// 2 rad at 1.5 rad/s and braking from it take 2/(1.5 δt) + 1.5/(2 δt) steps; doubled, plus
// 100. At δt = 2 ms that is 2·⌈1041.7⌉ + 100 = 2184, below the floor of 4000; at δt = 1e-4 s
// it is 2·⌈20833.3⌉ + 100 = 41768.
TEST(JointWitnessSearch, DepthScalesWithRangeSpeedAndPeriod) {
  const auto paper = OneJointSchema({});
  const auto set = Compile(paper, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  EXPECT_EQ(WitnessDepth(ExtractJointSystems(set, paper).joints[0]), kMinWitnessDepth);
  testing::JointLimits fast;
  fast.dt = 1e-4;
  const auto schema = OneJointSchema(fast);
  const auto fast_set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  EXPECT_EQ(WitnessDepth(ExtractJointSystems(fast_set, schema).joints[0]), 41768);
}

// At 10 kHz the naive F_P's witness from rest is ~10400 steps long (0.75 s at full
// acceleration to 1.5 rad/s, covering 0.5625 rad, then 0.4375 rad at 1.5 rad/s): a fixed
// depth of 4000 steps never meets the empty set; the problem's depth does.
TEST(JointWitnessSearch, AtTenKilohertzTheWitnessIsLongerThanAFixedDepth) {
  testing::JointLimits limits;
  limits.dt = 1e-4;
  const auto schema = OneJointSchema(limits);
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const JointSystem& system = ex.joints[0];
  BmcOptions fixed;
  fixed.max_depth = 4000;
  fixed.random_runs = 2;
  EXPECT_FALSE(SearchJointWitness(set, system, Point(0, 0), fixed).found);
  BmcOptions scaled = fixed;
  scaled.max_depth = WitnessDepth(system);
  const BmcResult r = SearchJointWitness(set, system, Point(0, 0), scaled);
  ASSERT_TRUE(r.found) << r.description;
  EXPECT_GT(r.witness.controls.size(), 10000u);
  EXPECT_LT(r.witness.controls.size(), 10500u);
  EXPECT_GE(r.witness.overshoot, 0.56);
}

// A joint whose velocity limit is tiny against its range (0.003 rad/s, ±1 rad at 500 Hz)
// takes 2/(0.003 · 0.002) ≈ 333,000 steps to cross it: the depth follows (2·⌈333333.3 + 0.75⌉
// + 100 = 666770), and the step budget stops the variations instead of running 1300 such
// runs (47 s before the budget, 4 s with it, on a loaded machine); the extremal runs still
// run in full.
TEST(JointWitnessSearch, AStepBudgetBoundsTheVariationsOfADeepSearch) {
  testing::JointLimits slow;
  slow.qd_min = -0.003, slow.qd_max = 0.003;
  const auto schema = OneJointSchema(slow);
  const auto set = Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  BmcOptions options;
  options.max_depth = WitnessDepth(ex.joints[0]);
  EXPECT_EQ(options.max_depth, 666770);
  const BmcResult r = SearchJointWitness(set, ex.joints[0], Point(0, 0), options);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.variations_cut);
  EXPECT_GE(r.total_steps, options.max_total_steps);
  EXPECT_LT(r.total_steps, options.max_total_steps + 4L * options.max_depth);
  EXPECT_NE(r.description.find("(the variations stopped after 20000000 steps in all)"),
            std::string::npos)
      << r.description;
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
  // Far from a square root, a hair inside [L, U] is enough for the interval replay.
  EXPECT_NE(w.confirmation.find("(placed 1e-12 relative inside the admissible interval [L, U])"),
            std::string::npos)
      << w.confirmation;
  // Every intermediate control is admissible in plain double evaluation.
  for (size_t k = 0; k < w.controls.size(); ++k) {
    EXPECT_GE(w.controls[k], w.intervals[k].lower);
    EXPECT_LE(w.controls[k], w.intervals[k].upper);
  }
}

// A continuous-time braking bound u <= sqrt(c · q̈_M · (q_M − q)) with c < 2 looks
// conservative but is incompatible in discrete time: the always-upper approach decelerates by
// (c/2)·q̈_M·δt per step (within F_A), until a step lands within c·q̈_M·δt² of the limit, where
// the bound drops below u − q̈_M·δt (F_A's lower bound). The empty set is met a few µrad before
// the limit with a gap of ~1e-5 rad/s, where the interval enclosure of the square root is
// ~1e-11 wide (its derivative is unbounded): controls placed 1e-12 inside [L, U] failed the
// interval replay and the search reported nothing. Controls placed inside the certified
// (outward-rounded) bounds, retried further inside when rejected, confirm it.
TEST(JointWitnessSearch, ContinuousBrakingBoundsThatDiscreteTimeEmptiesAreFalsified) {
  struct Case {
    double c, dt, q_min, q_max, qdd;
  };
  for (const Case k : {Case{1.5, 0.002, -1.0, 1.0, 2.0}, Case{1.9, 0.001, -1.0, 1.0, 2.0},
                       Case{1.5, 0.005, -0.5, 1.2, 3.0}, Case{1.8, 0.0005, -2.0, 0.7, 1.0}}) {
    testing::JointLimits limits;
    limits.q_min = k.q_min, limits.q_max = k.q_max;
    limits.qdd_min = -k.qdd, limits.qdd_max = k.qdd;
    limits.dt = k.dt;
    const auto schema = OneJointSchema(limits);
    const std::string c = std::to_string(k.c);
    const auto set = Compile(
        schema, {Builtin("F_V"), Builtin("F_A"),
                 testing::UserRow("brake_upper",
                                  "u[j] <= sqrt(" + c + " * qdd_max[j] * max(q_max[j] - q[j], 0))"),
                 testing::UserRow("brake_lower", "u[j] >= -sqrt(" + c +
                                                     " * qdd_max[j] * max(q[j] - q_min[j], 0))")});
    const JointExtraction ex = ExtractJointSystems(set, schema);
    const BmcResult r = SearchJointWitness(set, ex.joints[0], Point(0, 0), {});
    ASSERT_TRUE(r.found) << "c " << k.c << " dt " << k.dt << ": " << r.description;
    const JointWitness& w = r.witness;
    EXPECT_TRUE(w.confirmed);
    EXPECT_EQ(w.confirmation.rfind("replayed in outward-rounded interval arithmetic: every "
                                   "control (placed 1e-",
                                   0),
              0u)
        << w.confirmation;
    EXPECT_TRUE(w.intervals.back().empty());
    const JointState& last = w.states.back();
    // Near a limit (the witness kept is the one with the largest overshoot, which may meet
    // the empty set a few steps before the band c·q̈_M·δt²).
    EXPECT_LT(std::min(k.q_max - last[0], last[0] - k.q_min), 1e-4) << k.c << " " << k.dt;
    EXPECT_GT(w.crossing, 0.0);
    EXPECT_LT(w.crossing, k.qdd * k.dt);
  }
}

TEST(WitnessFromControlFractions, AllOnesIsTheUpperBoundStrategyAndReplays) {
  const auto schema = OneJointSchema({});
  const auto set = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  // From rest at full acceleration, naive F_P empties the set shortly before the limit.
  JointWitness w;
  ASSERT_TRUE(WitnessFromControlFractions(set, ex.joints[0], {0.0, 0.0, 0.0},
                                          std::vector<double>(2000, 1.0), "all ones", &w));
  EXPECT_TRUE(w.confirmed);
  EXPECT_LT(w.controls.size(), 2000u);  // it met the empty set before the last fraction
  EXPECT_TRUE(w.intervals.back().empty());
  // Full speed at the limit: close to the continuous stop distance 0.5625 (the search's
  // best witness, with a tuned approach, reaches 0.560).
  EXPECT_GT(w.overshoot, 0.555);
  EXPECT_LE(w.overshoot, 0.5625);
  for (size_t k = 0; k < w.controls.size(); ++k) {
    EXPECT_GE(w.controls[k], w.intervals[k].lower);
    EXPECT_LE(w.controls[k], w.intervals[k].upper);
  }
  // Fractions that stay clear of the limit are no witness.
  JointWitness none;
  EXPECT_FALSE(WitnessFromControlFractions(set, ex.joints[0], {0.0, 0.0, 0.0},
                                           std::vector<double>(50, 0.5), "middle", &none));
  EXPECT_FALSE(none.confirmed);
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
    const auto& lo = system.limit_lower;
    const auto& hi = system.limit_upper;
    JointState s{lo[0] + (hi[0] - lo[0]) * uni(rng), lo[1] + (hi[1] - lo[1]) * uni(rng), 0.0};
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

// Asymmetric limits (the braking rate differs on each side, the range is off-centre): F_P'
// is proved, the brute force finds no empty set and the witness search finds none.
TEST(AsymmetricLimits, BrakingAwarePositionLimitIsProvedAndNeverEmpty) {
  testing::JointLimits limits;
  limits.q_min = -0.3, limits.q_max = 1.2;
  limits.qd_min = -0.8, limits.qd_max = 1.5;
  limits.qdd_min = -3.0, limits.qdd_max = 1.5;
  limits.dt = 0.01;
  const auto schema = OneJointSchema(limits);
  const auto set = Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const JointSystem& system = ex.joints[0];
  InductionOptions options;
  options.max_k = 2;
  options.keep_tree = false;
  const InductionResult r = ProveJointCompatibility(set, system, Point(0.2, 0.0), options);
  ASSERT_EQ(r.status, InductionStatus::kProved) << r.reason;
  EXPECT_GT(r.step.min_margin_proved, 0.0);
  EXPECT_EQ(EmptySetsFound(set, system, 13), 0);
  EXPECT_FALSE(SearchJointWitness(set, system, Point(0.2, 0.0), {}).found);
  // The naive limit with the same asymmetric joint is falsified, on the side where the
  // joint is fast and brakes slowly (upward: q̇ up to 1.5 against a deceleration of 3).
  const auto naive = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const BmcResult w =
      SearchJointWitness(naive, ExtractJointSystems(naive, schema).joints[0], Point(0.2, 0.0), {});
  ASSERT_TRUE(w.found);
  EXPECT_TRUE(w.witness.confirmed);
  EXPECT_GT(w.witness.overshoot, 0.0);
}

// A moving initial state: the witness starts there, and F_P' is proved from a box of
// initial velocities (the base case covers every state of the box).
TEST(NonZeroInitialVelocity, WitnessStartsThereAndTheReformulationIsProvedFromABox) {
  testing::JointLimits limits;
  limits.dt = 0.01;
  const auto schema = OneJointSchema(limits);
  const auto naive = Compile(schema, {Builtin("F_P"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction naive_ex = ExtractJointSystems(naive, schema);
  const JointSystem& naive_system = naive_ex.joints[0];
  const BmcResult w = SearchJointWitness(naive, naive_system, Point(0.5, 1.0), {});
  ASSERT_TRUE(w.found);
  EXPECT_TRUE(w.witness.confirmed);
  EXPECT_EQ(w.witness.states.front(), (JointState{0.5, 1.0, 0.0}));
  const AdmissibleInterval first = PointAdmissibleInterval(
      naive_system,
      JointRowEvaluator<double>(naive, naive_system).Evaluate(w.witness.states.front()));
  EXPECT_FALSE(first.empty());

  const auto set = Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointExtraction ex = ExtractJointSystems(set, schema);
  const JointSystem& system = ex.joints[0];
  JointInitialBox moving;
  moving.box = {Interval(-0.2, 0.2), Interval(0.5, 1.0), Interval(0.0)};
  InductionOptions options;
  options.keep_tree = false;
  const InductionResult r = ProveJointCompatibility(set, system, moving, options);
  ASSERT_EQ(r.status, InductionStatus::kProved) << r.reason;
  EXPECT_FALSE(SearchJointWitness(set, system, Point(0.2, 1.0), {}).found);
}

}  // namespace
}  // namespace ccert::reachability
