#include "reachability/joint_validity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/reachability/joint_test_cases.h"

namespace ccert::reachability {
namespace {

using constraints::ExecutionModel;
using testing::Builtin;
using testing::Compile;
using testing::JointLimits;
using testing::OneJointSchema;

// ±1 rad, ±1.5 rad/s, ±2 rad/s², δt = 0.01 s: |q̈| δt² = 2e-4 rad, the unit of every
// overshoot below.
JointLimits PaperLimits() {
  JointLimits l;
  l.dt = 0.01;
  return l;
}

struct Analysed {
  JointValidityResult result;
  JointSystem system;
};

Analysed Analyse(const std::vector<std::string>& builtins, ExecutionModel execution,
                 const std::vector<ValidityAsk>& asked, const JointLimits& l = PaperLimits()) {
  const constraints::EStateSchema schema = OneJointSchema(l);
  std::vector<constraints::ConstraintSpec> specs;
  for (const std::string& b : builtins) specs.push_back(Builtin(b));
  const constraints::ConstraintSet set = Compile(schema, specs);
  const JointSystem system = ExtractJointSystems(set, schema).joints.at(0);
  JointValidityOptions options;
  options.execution = execution;
  return {AnalyseJointValidity(set, system, asked, options), system};
}

const std::vector<ValidityAsk> kPositionBoth = {{ValidityQuantity::kPosition, +1, 1.0},
                                                {ValidityQuantity::kPosition, -1, -1.0}};

// F_P (eq 18) under exact: q moves linearly inside the period, so its largest value is at an
// end, and F_P keeps the end at q + u δt ≤ q_M: no overshoot (to the resolution of 2e-7 of
// the 2 rad range, 4e-7 rad: the proof domain D's slack).
TEST(JointValidity, NaivePositionLimitIsValidUnderExact) {
  const Analysed a = Analyse({"F_P", "F_V", "F_A"}, ExecutionModel::kExact, kPositionBoth);
  ASSERT_TRUE(a.result.invariant_proved) << a.result.reason;
  for (const ValidityBound& b : a.result.bounds) {
    EXPECT_TRUE(b.complete);
    EXPECT_LE(b.bound, ValidityResolution(a.system, 0)) << b.side;
    EXPECT_NEAR(b.attained, 0.0, 1e-9);  // q = q_M, u = 0: the limit is met
  }
}

// F_P under linear_ramp, decelerating towards the limit. One period from an instant-safe
// state (Def. 2): with q + u δt = q_M (F_P binds) and q̇ − u = |q̈| δt (F_A binds), the
// ramp ends at q + (q̇ + u) δt / 2 = q_M + |q̈| δt² / 2 = q_M + 1e-4 rad. That sample lies
// beyond the limit, and the next period starts there: with c = |q̈| δt² and the sample
// e = c/2 beyond q_M, F_P asks u ≤ −e/δt and F_A allows q̇ up to u + |q̈| δt, so the ramp
// still rises by δt q̇² / (2 (q̇ − u)) = (c − e)² / (2c) before it turns: the worst in-period
// position is e + (c − e)²/(2c) = 5c/8 = 1.25e-4 rad beyond q_M (and no sample passes c/2).
TEST(JointValidity, NaivePositionLimitOvershootsUnderLinearRamp) {
  const Analysed a = Analyse({"F_P", "F_V", "F_A"}, ExecutionModel::kLinearRamp, kPositionBoth);
  ASSERT_TRUE(a.result.invariant_proved) << a.result.reason;
  const double c = 2.0 * 0.01 * 0.01;
  EXPECT_NEAR(a.result.invariant_widening[0], c / 2.0, 1e-2 * c);
  for (const ValidityBound& b : a.result.bounds) {
    EXPECT_TRUE(b.complete);
    EXPECT_NEAR(b.attained, c / 2.0, 1e-3 * c) << b.side;  // one period from S_A
    EXPECT_GE(b.bound, 5.0 * c / 8.0) << b.side;
    EXPECT_LE(b.bound, 5.0 * c / 8.0 * 1.01) << b.side;
    // The attaining state decelerates towards the limit it passes.
    EXPECT_GT(b.side * b.state[1], 0.0);
    EXPECT_NEAR(b.side * (b.state[1] - b.control), 2.0 * 0.01, 1e-6);
  }
}

// F_A (eq 23–24) under linear_ramp: the acceleration over the period is (u − q̇)/δt, the
// quantity F_A bounds: valid (rounding only).
TEST(JointValidity, AccelerationLimitIsValidUnderLinearRamp) {
  const Analysed a = Analyse(
      {"F_P'", "F_V", "F_A"}, ExecutionModel::kLinearRamp,
      {{ValidityQuantity::kAcceleration, +1, 2.0}, {ValidityQuantity::kAcceleration, -1, -2.0}});
  ASSERT_TRUE(a.result.invariant_proved) << a.result.reason;
  for (const ValidityBound& b : a.result.bounds) {
    EXPECT_LE(b.bound, ValidityResolution(a.system, 2)) << b.side;
    EXPECT_NEAR(b.attained, 0.0, 1e-9);
  }
}

// F_V (eq 20–21): q̇ is u after the sample (exact, ZOH) or between q̇ and u (ramp), both
// within ±q̇_M: valid under every model.
TEST(JointValidity, VelocityLimitIsValidUnderEveryModel) {
  for (ExecutionModel model :
       {ExecutionModel::kExact, ExecutionModel::kZohVelocity, ExecutionModel::kLinearRamp}) {
    const Analysed a =
        Analyse({"F_P'", "F_V", "F_A"}, model,
                {{ValidityQuantity::kVelocity, +1, 1.5}, {ValidityQuantity::kVelocity, -1, -1.5}});
    ASSERT_TRUE(a.result.invariant_proved) << constraints::ExecutionModelName(model);
    for (const ValidityBound& b : a.result.bounds) {
      EXPECT_LE(b.bound, ValidityResolution(a.system, 1)) << constraints::ExecutionModelName(model);
      EXPECT_NEAR(b.attained, 0.0, 1e-8);
    }
  }
}

// The braking bound F_P' under exact: the sample q + u δt stays below q_M (it reaches it at
// q = q_M with u = 0), so no overshoot.
TEST(JointValidity, BrakingBoundIsValidUnderExact) {
  const Analysed a = Analyse({"F_P'", "F_V", "F_A"}, ExecutionModel::kExact, kPositionBoth);
  ASSERT_TRUE(a.result.invariant_proved) << a.result.reason;
  for (const ValidityBound& b : a.result.bounds) {
    EXPECT_LE(b.bound, ValidityResolution(a.system, 0)) << b.side;
    EXPECT_GE(b.attained, -1e-12);
  }
}

// Under ZOH the velocity steps at each sample: an acceleration limit cannot hold between
// samples wherever an admissible u differs from q̇.
TEST(JointValidity, AccelerationIsImpulsiveUnderZeroOrderHold) {
  const Analysed a = Analyse({"F_P'", "F_V", "F_A"}, ExecutionModel::kZohVelocity,
                             {{ValidityQuantity::kAcceleration, +1, 2.0}});
  ASSERT_EQ(a.result.bounds.size(), 1u);
  const ValidityBound& b = a.result.bounds[0];
  EXPECT_TRUE(b.impulsive);
  EXPECT_EQ(b.bound, std::numeric_limits<double>::infinity());
  EXPECT_EQ(b.attained, std::numeric_limits<double>::infinity());
  EXPECT_NE(b.control, b.state[1]);
}

// Without a position row nothing keeps q inside: from q = q_M at full speed one period ends
// q̇_M δt = 0.015 rad beyond the limit, and the box grows at every step.
TEST(JointValidity, NoPositionRowIsNotValid) {
  const Analysed a =
      Analyse({"F_V", "F_A"}, ExecutionModel::kExact, {{ValidityQuantity::kPosition, +1, 1.0}});
  EXPECT_FALSE(a.result.invariant_proved);
  EXPECT_FALSE(a.result.reason.empty());
  ASSERT_EQ(a.result.bounds.size(), 1u);
  EXPECT_NEAR(a.result.bounds[0].attained, 1.5 * 0.01, 1e-8);
  EXPECT_GE(a.result.bounds[0].bound, 1.5 * 0.01);
}

// The bounds hold against dense simulations of the ramp with the braking bound F_P' (200
// substeps per period), for the paper's case-study limits at δt = 0.01 s and for experiment 2's
// 6-DOF arm limits (±1 rad, ±1.5 rad/s, ±1 rad/s²) at 500 Hz and 1 kHz. One period (Def. 2):
// from instant-safe states on a grid and on the admissible set's edge, every control at fixed
// fractions of [L, U]: the largest excursion never exceeds one_period_bound and reaches at
// least 90 % of it (the bound is not loose). Closed loop: runs from rest at several positions
// with controls at fixed fractions never exceed the invariant's bound.
class DenseRamp : public ::testing::TestWithParam<JointLimits> {};

TEST_P(DenseRamp, BoundHoldsAgainstDenseRampSimulation) {
  const JointLimits l = GetParam();
  const constraints::EStateSchema schema = OneJointSchema(l);
  const constraints::ConstraintSet set =
      Compile(schema, {Builtin("F_P'"), Builtin("F_V"), Builtin("F_A")});
  const JointSystem system = ExtractJointSystems(set, schema).joints.at(0);
  JointValidityOptions options;
  options.execution = ExecutionModel::kLinearRamp;
  const JointValidityResult r =
      AnalyseJointValidity(set, system, {{ValidityQuantity::kPosition, +1, l.q_max}}, options);
  ASSERT_TRUE(r.invariant_proved);
  const ValidityBound& b = r.bounds.at(0);
  JointRowEvaluator<double> rows(set, system);
  const auto excursion = [&](const std::array<double, kNumStateDims>& s, double u) {
    double worst = -1.0;
    for (int i = 1; i <= 200; ++i) {
      const double tau = i / 200.0;
      worst = std::max(worst, s[0] + l.dt * (s[1] * tau + (u - s[1]) * tau * tau / 2.0) - l.q_max);
    }
    return worst;
  };
  // States on a grid, and on the edge of the admissible set (the largest q̇ at which F_A still
  // meets the position bound: where a joint brakes hardest against its limit).
  double one_period = -1.0;
  const double band = l.qdd_max * l.dt;
  for (int i = 0; i <= 200; ++i) {
    const double q = l.q_max - 0.2 * band * i / 200.0 * 1e2 * l.dt;
    const double edge = PointAdmissibleInterval(system, rows.Evaluate({q, 0.0, 0.0})).upper + band;
    std::vector<double> speeds = {edge * (1.0 - 1e-9)};
    for (int k = 0; k <= 300; ++k) speeds.push_back(l.qd_min + (l.qd_max - l.qd_min) * k / 300.0);
    for (double qd : speeds) {
      const std::array<double, kNumStateDims> s = {q, qd, 0.0};
      const AdmissibleInterval adm = PointAdmissibleInterval(system, rows.Evaluate(s));
      if (adm.empty()) continue;
      for (double fraction : {1.0, 0.5, 0.0})
        one_period = std::max(one_period, excursion(s, adm.lower + fraction * adm.width()));
    }
  }
  EXPECT_LE(one_period, b.one_period_bound);
  EXPECT_GE(one_period, 0.9 * b.one_period_bound) << b.one_period_bound;
  double closed_loop = -1.0;
  for (double q0 : {-0.9, 0.0, 0.5, 0.9, 0.99}) {
    for (double fraction : {1.0, 0.99, 0.9, 0.5}) {
      std::array<double, kNumStateDims> s = {q0, 0.0, 0.0};
      for (int k = 0; k < 3000; ++k) {
        const AdmissibleInterval adm = PointAdmissibleInterval(system, rows.Evaluate(s));
        if (adm.empty()) break;
        const double u = adm.lower + fraction * adm.width();
        closed_loop = std::max(closed_loop, excursion(s, u));
        s = {s[0] + l.dt * (s[1] + u) / 2.0, u, (u - s[1]) / l.dt};
      }
    }
  }
  EXPECT_GT(closed_loop, 0.0);  // the ramp does pass the limit
  EXPECT_LE(closed_loop, b.bound);
}

JointLimits ArmLimits(double dt) {
  JointLimits l;
  l.qdd_min = -1.0;
  l.qdd_max = 1.0;
  l.dt = dt;
  return l;
}

INSTANTIATE_TEST_SUITE_P(PaperAndArm, DenseRamp,
                         ::testing::Values(PaperLimits(), ArmLimits(0.002), ArmLimits(0.001)));

TEST(JointValidity, InPeriodMotionFollowsTheModel) {
  const std::array<double, kNumStateDims> s = {0.5, 1.0, 0.0};
  const std::vector<double> ramp =
      InPeriodMotion(ValidityQuantity::kPosition, ExecutionModel::kLinearRamp, s, 0.0, 0.01, 3);
  ASSERT_EQ(ramp.size(), 3u);
  EXPECT_DOUBLE_EQ(ramp[0], 0.5);
  EXPECT_DOUBLE_EQ(ramp[1], 0.5 + 0.01 * (0.5 - 0.125));
  EXPECT_DOUBLE_EQ(ramp[2], 0.505);
  const std::vector<double> exact =
      InPeriodMotion(ValidityQuantity::kPosition, ExecutionModel::kExact, s, 0.0, 0.01, 3);
  EXPECT_DOUBLE_EQ(exact[2], 0.5);
}

}  // namespace
}  // namespace ccert::reachability
