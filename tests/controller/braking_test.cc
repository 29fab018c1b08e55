// Tests of controller/braking.h: the eq-32 braking step and profile with numbers worked out by
// hand, the profile against iterated eq 32, Prop. 4 (the braking control stays admissible for
// {F_P', F_V, F_A} from the fastest admissible approach), the lever arms of the 6-DOF arm, and
// the soundness of the swept bound against dense sampling of true distances on case 07.
#include "controller/braking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "constraints/case_file.h"
#include "constraints/robot_evaluator.h"

namespace ccert::controller {
namespace {

using constraints::ExecutionModel;

constraints::Case LoadCase(const std::string& name) {
  model::LoadResult<constraints::Case> loaded =
      constraints::LoadCaseFile(std::string(CCERT_SOURCE_DIR) + "/cases/" + name);
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  return std::move(*loaded.value);
}

TEST(BrakingStep, DecreasesTheSpeedByOneDecrementOrStops) {
  // e_down = 0.02 (|q̈_m| = 2 rad/s², δt = 0.01 s), e_up = 0.03.
  EXPECT_DOUBLE_EQ(BrakingStep(0.05, 0.02, 0.03), 0.03);
  EXPECT_DOUBLE_EQ(BrakingStep(0.02, 0.02, 0.03), 0.0);  // exactly one decrement: stops
  EXPECT_EQ(BrakingStep(0.019, 0.02, 0.03), 0.0);        // less than one: stops
  EXPECT_DOUBLE_EQ(BrakingStep(-0.05, 0.02, 0.03), -0.02);
  EXPECT_EQ(BrakingStep(-0.029, 0.02, 0.03), 0.0);
  EXPECT_EQ(BrakingStep(0.0, 0.02, 0.03), 0.0);
}

TEST(BrakingProfile, SmallExampleByHand) {
  // v0 = 0.05, e = 0.02: v1 = 0.03, v2 = 0.01, v3 = 0 (0.01 < e), so it stops at index 3.
  // Exact execution: q1 = 0.03·0.01 = 3e-4, q2 = q1 + 0.01·0.01 = 4e-4, q3 = q2.
  // Linear ramp: q1 = (0.05 + 0.03)/2·0.01 = 4e-4, q2 = q1 + (0.03 + 0.01)/2·0.01 = 6e-4,
  // q3 = q2 + (0.01 + 0)/2·0.01 = 6.5e-4.
  const std::vector<double> q0{0.0}, v0{0.05}, e{0.02};
  BrakingProfile p(1);
  p.Reset(q0, v0, e, e, 0.01, ExecutionModel::kExact);
  EXPECT_EQ(p.StopIndex(), 3);
  const double exact[] = {0.0, 3e-4, 4e-4, 4e-4, 4e-4};
  const double speed[] = {0.05, 0.03, 0.01, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(p.Position(0, i), exact[i], 1e-16) << i;
    EXPECT_NEAR(p.Velocity(0, i), speed[i], 1e-16) << i;
  }
  EXPECT_NEAR(p.Acceleration(0, 1), -2.0, 1e-12);
  EXPECT_NEAR(p.Acceleration(0, 3), -1.0, 1e-12);  // the last, partial step
  p.Reset(q0, v0, e, e, 0.01, ExecutionModel::kLinearRamp);
  const double ramp[] = {0.0, 4e-4, 6e-4, 6.5e-4, 6.5e-4};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(p.Position(0, i), ramp[i], 1e-16) << i;
}

TEST(BrakingProfile, FullSpeedStopsInNinetySixStepsAtTheDiscreteDistance) {
  // Numbers exact in binary: δt = 1/128 s, |q̈| = 2 rad/s², e = 1/64 rad/s, v0 = 1.5 = 96 e.
  // Stops after N = 96 steps. Exact execution: δt Σ_{k=1}^{95} (1.5 − k/64)
  // = (95·1.5 − 95·96/128)/128 = 71.25/128 = 0.556640625 rad, the continuous 0.5625 rad minus
  // v0 δt/2; the linear ramp integrates the continuous deceleration: 0.5625 rad exactly.
  const std::vector<double> q0{0.25}, v0{-1.5}, e{1.0 / 64.0};
  BrakingProfile p(1);
  p.Reset(q0, v0, e, e, 1.0 / 128.0, ExecutionModel::kExact);
  EXPECT_EQ(p.StopIndex(), 96);
  EXPECT_EQ(p.Velocity(0, 95), -1.0 / 64.0);
  EXPECT_EQ(p.Velocity(0, 96), 0.0);
  EXPECT_EQ(p.Position(0, 96), 0.25 - 0.556640625);
  EXPECT_EQ(p.Position(0, 500), 0.25 - 0.556640625);
  p.Reset(q0, v0, e, e, 1.0 / 128.0, ExecutionModel::kLinearRamp);
  EXPECT_EQ(p.Position(0, 96), 0.25 - 0.5625);
}

TEST(BrakingProfile, EqualsIteratedEquation32) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> speed(-1.5, 1.5), decel(0.5, 2.0);
  const double dt = 0.002;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 6;
    std::vector<double> q0(n), v0(n), down(n), up(n);
    for (int j = 0; j < n; ++j) {
      q0[static_cast<size_t>(j)] = speed(rng);
      v0[static_cast<size_t>(j)] = speed(rng);
      down[static_cast<size_t>(j)] = decel(rng) * dt;
      up[static_cast<size_t>(j)] = decel(rng) * dt;
    }
    for (ExecutionModel model : {ExecutionModel::kExact, ExecutionModel::kLinearRamp}) {
      BrakingProfile p(n);
      p.Reset(q0, v0, down, up, dt, model);
      for (int j = 0; j < n; ++j) {
        const size_t k = static_cast<size_t>(j);
        double v = v0[k], q = q0[k];
        int i = 0;
        while (v != 0.0) {
          const double next = BrakingStep(v, down[k], up[k]);
          q += model == ExecutionModel::kExact ? next * dt : (v + next) / 2.0 * dt;
          v = next;
          ++i;
          ASSERT_NEAR(p.Velocity(j, i), v, 1e-12);
          ASSERT_NEAR(p.Position(j, i), q, 1e-12);
          // Monotone: no reversal, never faster than before.
          ASSERT_GE(p.Velocity(j, i) * v0[k], 0.0);
          ASSERT_LE(std::abs(p.Velocity(j, i)), std::abs(p.Velocity(j, i - 1)));
          ASSERT_LE(std::abs(p.Acceleration(j, i)) * dt, std::max(down[k], up[k]) * (1 + 1e-12));
        }
        EXPECT_EQ(p.StopIndex(j), i) << "joint " << j << " v0 " << v0[k];
      }
    }
  }
}

// Prop. 4 on the controller's own braking: from the fastest approach F_P' admits, the eq-32
// braking control satisfies every row of {F_P', F_V, F_A} at every state until it stops, and
// no position passes its limit.
TEST(BrakingProfile, StaysAdmissibleForTheBrakingAwareLimitsFromTheFastestApproach) {
  const constraints::Case c = LoadCase("06_experiment_1.yaml");
  model::LoadResult<constraints::RobotEvaluator> created = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(created.ok()) << created.diagnostics.Format();
  constraints::RobotEvaluator& evaluator = *created.value;
  const int n = evaluator.num_joints();
  const double dt = c.schema.dt;
  std::vector<double> e(static_cast<size_t>(n), 2.0 * dt);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> position(-0.9, 0.99);
  BrakingProfile p(n);
  std::vector<double> lo, hi;
  int states = 0;
  for (int trial = 0; trial < 50; ++trial) {
    constraints::RobotState s;
    for (int j = 0; j < n; ++j) {
      s.q.push_back(position(rng));
      s.qd.push_back(1.5);  // arriving at full speed: F_A lets it brake only by 2 rad/s² · δt
      s.qdd.push_back(0.0);
    }
    ASSERT_TRUE(evaluator.Evaluate(s));
    constraints::OneJointIntervals(evaluator.rows(), 1e9, &lo, &hi);
    // The fastest admissible control (upper end of the admissible interval), then braking.
    std::vector<double> u(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) u[static_cast<size_t>(j)] = hi[static_cast<size_t>(j)];
    bool admissible = true;
    for (int j = 0; j < n; ++j)
      admissible = admissible && lo[static_cast<size_t>(j)] <= hi[static_cast<size_t>(j)];
    if (!admissible) continue;  // a state F_P' never lets the arm reach
    constraints::RobotState next = constraints::StepRobot(s, u, dt);
    p.Reset(next.q, next.qd, e, e, dt, ExecutionModel::kExact);
    for (int i = 0; i < p.StopIndex(); ++i) {
      constraints::RobotState at;
      for (int j = 0; j < n; ++j) {
        at.q.push_back(p.Position(j, i));
        at.qd.push_back(p.Velocity(j, i));
        at.qdd.push_back(i == 0 ? next.qdd[static_cast<size_t>(j)] : p.Acceleration(j, i));
        ASSERT_LE(at.q.back(), 1.0);
      }
      ASSERT_TRUE(evaluator.Evaluate(at));
      const constraints::ControlRows<double>& rows = evaluator.rows();
      for (int r = 0; r < rows.num_rows(); ++r) {
        double lhs = 0.0;
        for (int j = 0; j < n; ++j)
          lhs += rows.a[static_cast<size_t>(r * n + j)] * p.Velocity(j, i + 1);
        ASSERT_LE(lhs, rows.b[static_cast<size_t>(r)] + 1e-9)
            << c.constraints.rows()[static_cast<size_t>(r)].label << " at braking step " << i;
      }
      ++states;
    }
  }
  EXPECT_GT(states, 1000);
}

TEST(LeverArms, AreTheOffsetsDownToTheLinkPlusItsRadius) {
  const constraints::Case c = LoadCase("07_experiment_2.yaml");
  std::vector<model::Obstacle> obstacles;
  model::LoadResult<model::CollisionScene> scene = model::CollisionScene::Create(c.robot, {});
  ASSERT_TRUE(scene.ok());
  const int body6 = c.robot.FindLink("body6");
  const double r = scene.value->LinkBoundingRadius(body6);
  EXPECT_NEAR(r, 0.07, 1e-12);  // sphere of 0.05 m whose centre is 0.02 m from the frame
  // Joint origins: joint2 0.3 above joint1, joint3 0.45, joint4 0.3, joint5 0.1, joint6 0.15.
  const std::vector<double> arms = LeverArms(*scene.value, body6);
  const double expected[] = {r + 1.3, r + 1.0, r + 0.55, r + 0.25, r + 0.15, r};
  ASSERT_EQ(arms.size(), 6u);
  for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(arms[j], expected[j], 1e-12) << j;
  const std::vector<double> body2 = LeverArms(*scene.value, c.robot.FindLink("body2"));
  EXPECT_GT(body2[0], 0.0);
  EXPECT_GT(body2[1], 0.0);
  for (size_t j = 2; j < 6; ++j) EXPECT_EQ(body2[j], 0.0);  // joints below do not move body2
}

// The swept bound used by the controller's ASB check, (d_a + d_b − Σ_j R_j |q_b − q_a|)/2,
// never exceeds the true minimum distance along the braking motion, sampled densely (every
// braking step and 8 points inside each period), on case 07's wheel (cylinder, FCL) and frame
// (box, analytic against capsules).
TEST(SweptBound, NeverExceedsTheDenselySampledTrueDistance) {
  const constraints::Case c = LoadCase("07_experiment_2.yaml");
  model::LoadResult<constraints::RobotEvaluator> created = constraints::RobotEvaluator::Create(c);
  ASSERT_TRUE(created.ok());
  constraints::RobotEvaluator& evaluator = *created.value;
  std::vector<model::Obstacle> obstacles;
  for (const model::CollisionElement& e : c.obstacles) obstacles.push_back({e.name, e});
  model::LoadResult<model::CollisionScene> scene =
      model::CollisionScene::Create(c.robot, std::move(obstacles));
  ASSERT_TRUE(scene.ok());
  const int n = evaluator.num_joints(), pairs = evaluator.num_pairs();
  std::vector<std::vector<double>> arms;
  for (const constraints::GeometricPair& pair : c.schema.pairs)
    arms.push_back(LeverArms(
        *scene.value, c.robot.FindLink(c.schema.link_names[static_cast<size_t>(pair.link)])));
  const double dt = c.schema.dt;
  std::vector<double> e(static_cast<size_t>(n), 0.9 * 1.0 * dt);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> position(-0.8, 0.8), speed(-0.6, 0.6);
  BrakingProfile p(n);
  auto distances_at = [&](const std::vector<double>& q, std::vector<double>* d) {
    constraints::RobotState s{q, std::vector<double>(q.size(), 0.0),
                              std::vector<double>(q.size(), 0.0)};
    EXPECT_TRUE(evaluator.Evaluate(s));
    d->resize(static_cast<size_t>(pairs));
    for (int k = 0; k < pairs; ++k) (*d)[static_cast<size_t>(k)] = evaluator.distance(k);
  };
  double worst_slack = 1e9, total_slack = 0.0, tight = 1e9;
  int checked = 0;
  for (int trial = 0; trial < 25; ++trial) {
    std::vector<double> q0(static_cast<size_t>(n)), v0(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      q0[static_cast<size_t>(j)] = position(rng);
      v0[static_cast<size_t>(j)] = speed(rng);
    }
    p.Reset(q0, v0, e, e, dt, ExecutionModel::kExact);
    const int stop = p.StopIndex();
    std::vector<double> q_end(static_cast<size_t>(n)), d0, d1, d;
    for (int j = 0; j < n; ++j) q_end[static_cast<size_t>(j)] = p.Position(j, stop);
    distances_at(q0, &d0);
    distances_at(q_end, &d1);
    std::vector<double> true_min = d0;
    std::vector<double> q(static_cast<size_t>(n));
    for (int i = 0; i < stop; ++i)
      for (int sub = 1; sub <= 8; ++sub) {
        for (int j = 0; j < n; ++j)
          q[static_cast<size_t>(j)] =
              p.Position(j, i) + (p.Position(j, i + 1) - p.Position(j, i)) * sub / 8.0;
        distances_at(q, &d);
        for (int k = 0; k < pairs; ++k)
          true_min[static_cast<size_t>(k)] =
              std::min(true_min[static_cast<size_t>(k)], d[static_cast<size_t>(k)]);
      }
    for (int k = 0; k < pairs; ++k) {
      double sweep = 0.0;
      for (int j = 0; j < n; ++j)
        sweep += arms[static_cast<size_t>(k)][static_cast<size_t>(j)] *
                 std::abs(q_end[static_cast<size_t>(j)] - q0[static_cast<size_t>(j)]);
      const double bound = (d0[static_cast<size_t>(k)] + d1[static_cast<size_t>(k)] - sweep) / 2.0;
      // The argument bounds the separation distance (penetration depths are not Lipschitz in
      // the same way, and FCL's are approximate): the controller uses it only when both ends are
      // separated (it rejects any sample below e_c ≥ 0 first), and a penetration in between
      // makes the separation 0, which the bound must then not exceed.
      if (d0[static_cast<size_t>(k)] < 0.0 || d1[static_cast<size_t>(k)] < 0.0) continue;
      const double slack = std::max(true_min[static_cast<size_t>(k)], 0.0) - bound;
      EXPECT_GE(slack, -1e-9) << evaluator.PairLabel(k) << " trial " << trial << ": d0 "
                              << d0[static_cast<size_t>(k)] << ", d1 " << d1[static_cast<size_t>(k)]
                              << ", sampled minimum " << true_min[static_cast<size_t>(k)]
                              << ", sweep " << sweep;
      if (true_min[static_cast<size_t>(k)] > 0.0) tight = std::min(tight, slack);
      worst_slack = std::min(worst_slack, slack);
      total_slack += slack;
      ++checked;
    }
  }
  std::printf(
      "[swept bound] %d separated (pair, trajectory) checks: bound below the sampled "
      "minimum by %.4f m on average, %.2e m at the closest (%.2e m where no penetration)\n",
      checked, total_slack / checked, worst_slack, tight);
  EXPECT_GT(checked, 120);
}

}  // namespace
}  // namespace ccert::controller
