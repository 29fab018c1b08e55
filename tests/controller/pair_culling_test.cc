// Tests of the culling of far (link, obstacle) pairs in the controller step
// (constraints::PairCulling::kImpliedRows, ControllerOptions::cull_far_pairs): on random
// states of cases 07 and 08 and of the arm among ten obstacles the culled step sends the same
// control with the same status as the step with every distance computed; every culled pair
// is farther than its threshold and its exact F_O row is implied by the F_V rows; the
// thresholds have their documented values and a pair just inside one is not culled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "constraints/robot_evaluator.h"
#include "controller/braking.h"
#include "controller/online_controller.h"
#include "model/geometry.h"
#include "model/kinematics.h"

namespace ccert::controller {
namespace {

using constraints::Case;
using constraints::PairCulling;
using constraints::RobotEvaluator;
using constraints::RobotState;
using constraints::TaskSegment;
using constraints::TaskSpec;

std::string ReadCase(const std::string& file) {
  std::ifstream in(std::string(CCERT_SOURCE_DIR) + "/cases/" + file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Case LoadText(const std::string& text) {
  model::LoadResult<Case> loaded =
      constraints::LoadCaseString(text, std::string(CCERT_SOURCE_DIR) + "/cases/test.yaml");
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  return std::move(*loaded.value);
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Case 07 with eight more obstacles around the arm (spheres, boxes, a second cylinder): ten in
// all, as in bench/controller_benchmark.cc, so that FCL pairs and hull bounds both occur.
std::string TenObstacles() {
  return Replace(ReadCase("07_experiment_2.yaml"), "  envelopes: {joint: 0.1, cartesian: 0.1}",
                 R"(    - {name: ball1, shape: sphere, radius: 0.1, pose: {xyz: [0.5, 0.5, 0.6]}}
    - {name: crate, shape: box, size: [0.2, 0.2, 0.2], pose: {xyz: [-0.6, 0.4, 0.5]}}
    - {name: ball2, shape: sphere, radius: 0.15, pose: {xyz: [0.0, -0.6, 0.5]}}
    - {name: floor, shape: box, size: [2.0, 2.0, 0.05], pose: {xyz: [0.0, 0.0, -0.1]}}
    - {name: post, shape: cylinder, radius: 0.05, length: 1.0, pose: {xyz: [0.7, 0.0, 0.5]}}
    - {name: ball3, shape: sphere, radius: 0.08, pose: {xyz: [-0.4, 0.9, 0.3]}}
    - {name: panel, shape: box, size: [0.3, 0.1, 0.6], pose: {xyz: [0.4, 1.0, 0.9]}}
    - {name: ball4, shape: sphere, radius: 0.1, pose: {xyz: [-0.3, -0.3, 1.2]}}
  envelopes: {joint: 0.1, cartesian: 0.1})");
}

TaskSpec VelocityTask(const Eigen::Vector3d& v) {
  TaskSpec task;
  task.link = "tool";
  TaskSegment s;
  s.until = 100.0;
  s.velocity = v;
  task.segments = {s};
  return task;
}

// A random state within the limits: |q| ≤ `range` q_max, |q̇| ≤ `speed` q̇_max, |q̈| ≤ q̈_max/2.
RobotState RandomState(const Case& c, std::mt19937_64* rng, double range = 0.95,
                       double speed = 1.0) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  RobotState s;
  for (const constraints::JointParameters& l : c.schema.joint_limits) {
    s.q.push_back(range * l.q_max * unit(*rng));
    s.qd.push_back(speed * l.qd_max * unit(*rng));
    s.qdd.push_back(0.5 * l.qdd_max * unit(*rng));
  }
  return s;
}

void Advance(RobotState* s, const std::vector<double>& u, double dt) {
  for (size_t j = 0; j < u.size(); ++j) {
    s->qdd[j] = (u[j] - s->qd[j]) / dt;
    s->q[j] += u[j] * dt;
    s->qd[j] = u[j];
  }
}

struct Comparison {
  int steps = 0, culled_pairs = 0, sent_task = 0, sent_asb = 0, damper_off = 0;
};

// From each of `starts` random states, `horizon` closed-loop steps of the culled controller
// and of the reference (every distance exact), compared step by step. Half the starts are
// slow states near the middle of the range, from which the ASB checks pass and the task
// presses the arm toward the obstacles; the others anywhere at any speed.
void CompareSteps(const Case& c, int starts, int horizon, unsigned seed, Comparison* result,
                  ControllerOptions options = {}) {
  Comparison& out = *result;
  options.cull_far_pairs = true;
  ControllerOptions exact_options = options;
  exact_options.cull_far_pairs = false;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int start = 0; start < starts; ++start) {
    const TaskSpec task = VelocityTask(0.3 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    OnlineController culled(c, task, options);
    OnlineController exact(c, task, exact_options);
    const int n = culled.num_joints();
    RobotState s = start % 2 == 0 ? RandomState(c, &rng, 0.6, 0.05) : RandomState(c, &rng);
    std::vector<double> u(static_cast<size_t>(n)), v(static_cast<size_t>(n));
    for (int k = 0; k < horizon; ++k) {
      const double t = k * c.schema.dt;
      const StepStatus a = culled.Step(t, s, u);
      const StepStatus b = exact.Step(t, s, v);
      ++out.steps;
      SCOPED_TRACE("start " + std::to_string(start) + " step " + std::to_string(k));
      ASSERT_EQ(ToString(a), std::string(ToString(b)));
      ASSERT_EQ(ToString(culled.info().sent), std::string(ToString(exact.info().sent)));
      ASSERT_EQ(ToString(culled.info().qp), std::string(ToString(exact.info().qp)));
      EXPECT_EQ(culled.info().asb1_safe, exact.info().asb1_safe);
      EXPECT_EQ(culled.info().asb2_safe, exact.info().asb2_safe);
      EXPECT_EQ(culled.info().damper_off, exact.info().damper_off);
      // The ASB checks took the same samples.
      EXPECT_EQ(culled.info().distance_queries, exact.info().distance_queries);
      for (int j = 0; j < n; ++j)
        ASSERT_NEAR(u[static_cast<size_t>(j)], v[static_cast<size_t>(j)], 1e-9) << "joint " << j;
      for (int p = 0; p < c.schema.num_pairs(); ++p)
        out.culled_pairs += culled.evaluator().PairCulled(p) ? 1 : 0;
      out.sent_task += culled.info().sent == Behaviour::kTask;
      out.sent_asb += culled.info().sent == Behaviour::kAsb;
      out.damper_off += culled.info().damper_off;
      Advance(&s, u, c.schema.dt);
    }
  }
}

TEST(PairCulling, Case07StepEqualsTheStepWithEveryDistanceComputed) {
  Comparison r;
  CompareSteps(LoadText(ReadCase("07_experiment_2.yaml")), 40, 150, 7, &r);
  std::printf("[culling] case 07: %d steps, %d culled pairs, %d task, %d asb\n", r.steps,
              r.culled_pairs, r.sent_task, r.sent_asb);
  EXPECT_GT(r.culled_pairs, 0);
  EXPECT_GT(r.sent_task, 0);
  EXPECT_GT(r.sent_asb, 0);
}

TEST(PairCulling, Case08StepEqualsTheStepWithEveryDistanceComputed) {
  // Algorithm 2 with F_C, under each damper switching rule.
  const Case c = LoadText(ReadCase("08_experiment_3.yaml"));
  for (DamperSwitching rule :
       {DamperSwitching::kAllRows, DamperSwitching::kPerRow, DamperSwitching::kWhenInfeasible}) {
    ControllerOptions options;
    options.damper_switching = rule;
    Comparison r;
    CompareSteps(c, 40, 150, 8, &r, options);
    std::printf(
        "[culling] case 08, rule %d: %d steps, %d culled pairs, %d task, %d asb, %d with "
        "F_C off\n",
        static_cast<int>(rule), r.steps, r.culled_pairs, r.sent_task, r.sent_asb, r.damper_off);
    EXPECT_GT(r.culled_pairs, 0);
    EXPECT_GT(r.sent_task, 0);
  }
}

TEST(PairCulling, TenObstaclesStepEqualsTheStepWithEveryDistanceComputed) {
  Comparison r;
  CompareSteps(LoadText(TenObstacles()), 30, 150, 10, &r);
  std::printf("[culling] ten obstacles: %d steps, %d culled pairs, %d task, %d asb\n", r.steps,
              r.culled_pairs, r.sent_task, r.sent_asb);
  EXPECT_GT(r.culled_pairs, 0);
  EXPECT_GT(r.sent_asb, 0);
}

// Every culled pair of the rows is farther than its threshold (its exact distance from an
// unculled evaluator), its bound is below that distance, and its exact F_O row is implied by
// the F_V rows: max over |u_j| ≤ q̇_M,j of J_AB u = Σ_j |J_AB,j| q̇_M,j < d/δt.
void CheckCulledPairs(const Case& c, int samples, unsigned seed, int* culled_count) {
  model::LoadResult<RobotEvaluator> culled = RobotEvaluator::Create(c, PairCulling::kImpliedRows);
  model::LoadResult<RobotEvaluator> exact = RobotEvaluator::Create(c);
  ASSERT_TRUE(culled.ok() && exact.ok());
  std::mt19937_64 rng(seed);
  const int n = c.schema.num_joints();
  for (int i = 0; i < samples; ++i) {
    const RobotState s = RandomState(c, &rng);
    ASSERT_TRUE(exact.value->Evaluate(s));
    if (!culled.value->Evaluate(s)) continue;  // e.g. FCL failed on a near pair
    for (int p = 0; p < c.schema.num_pairs(); ++p) {
      if (!culled.value->PairCulled(p)) {
        EXPECT_EQ(culled.value->distance(p), exact.value->distance(p));
        continue;
      }
      ++*culled_count;
      const double d = exact.value->distance(p);
      SCOPED_TRACE(culled.value->PairLabel(p));
      EXPECT_TRUE(std::isnan(culled.value->distance(p)));  // a bound is never reported
      EXPECT_GT(d, culled.value->CullThreshold(p));
      EXPECT_GT(culled.value->DistanceLowerBound(p), culled.value->CullThreshold(p));
      EXPECT_LE(culled.value->DistanceLowerBound(p), d + 1e-12);  // equal for spheres
      const double tight = culled.value->TightLowerBound(p);      // closed forms, hull bounds
      EXPECT_GE(tight, culled.value->DistanceLowerBound(p));
      EXPECT_LE(tight, d + 1e-12);
      EXPECT_EQ(culled.value->ExactDistance(p), d);    // on demand, the unculled value
      EXPECT_EQ(culled.value->TightLowerBound(p), d);  // known now
      for (int r = 0; r < c.constraints.num_rows(); ++r) {
        const constraints::RowInfo& row = c.constraints.rows()[static_cast<size_t>(r)];
        if (row.pair != p) continue;
        EXPECT_TRUE(culled.value->RowCulled(r));
        if (row.builtin == "F_C") {
          EXPECT_EQ(exact.value->rows().active[static_cast<size_t>(r)], constraints::Truth::kFalse);
        }
        if (row.builtin != "F_O") continue;
        double worst = 0.0;
        for (int j = 0; j < n; ++j)
          worst += std::abs(exact.value->rows().a[static_cast<size_t>(r * n + j)]) *
                   c.schema.joint_limits[static_cast<size_t>(j)].qd_max;
        EXPECT_LT(worst, exact.value->rows().b[static_cast<size_t>(r)]);
      }
    }
  }
}

TEST(PairCulling, CulledPairsAreFartherThanTheirThresholdAndTheirRowsImplied) {
  int culled = 0;
  CheckCulledPairs(LoadText(ReadCase("07_experiment_2.yaml")), 300, 1, &culled);
  CheckCulledPairs(LoadText(ReadCase("08_experiment_3.yaml")), 300, 2, &culled);
  CheckCulledPairs(LoadText(TenObstacles()), 300, 3, &culled);
  EXPECT_GT(culled, 1000);
}

// model::ComputeDistancesCulledPerPair (the ASB samples' culling, with hull bounds
// for the FCL pairs): a culled pair's bound is > its threshold and ≤ its exact distance; the
// others get exactly the unculled distance.
TEST(PairCulling, SampleCullingBoundsAreLowerBoundsAboveTheirThresholds) {
  const Case c = LoadText(TenObstacles());
  std::vector<model::Obstacle> obstacles;
  for (const model::CollisionElement& e : c.obstacles) obstacles.push_back({e.name, e});
  model::LoadResult<model::CollisionScene> scene =
      model::CollisionScene::Create(c.robot, std::move(obstacles));
  ASSERT_TRUE(scene.ok());
  model::KinematicsWorkspace kinematics(scene.value->robot());
  model::GeometryWorkspace geometry(*scene.value);
  model::DistanceResult culled(*scene.value), exact(*scene.value);
  const size_t pairs = static_cast<size_t>(scene.value->num_pairs());
  std::vector<double> thresholds(pairs);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), gap(-0.05, 0.4);
  int culled_fcl = 0, computed = 0;
  for (int i = 0; i < 400; ++i) {
    Eigen::VectorXd q(scene.value->robot().num_dofs());
    for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = unit(rng);
    model::ComputeLinkPoses(scene.value->robot(), q, &kinematics);
    model::ComputeDistances(*scene.value, kinematics, model::DistanceRequest{}, &geometry, &exact);
    // Thresholds around the true distances, so that bounds are tested where they matter; the
    // bound of a pair that may penetrate bounds no penetration depth, hence thresholds ≥ 0.
    for (size_t p = 0; p < pairs; ++p)
      thresholds[p] = std::max(0.0, exact.pairs[p].distance - gap(rng));
    model::ComputeDistancesCulledPerPair(*scene.value, kinematics, thresholds, &geometry, &culled);
    for (size_t p = 0; p < pairs; ++p) {
      const model::PairDistance& a = culled.pairs[p];
      const model::PairDistance& b = exact.pairs[p];
      if (a.method == model::DistanceMethod::kCulled) {
        EXPECT_GT(a.distance, thresholds[p]);
        EXPECT_LE(a.distance, b.distance + 1e-12) << "pair " << p;
        culled_fcl += b.method == model::DistanceMethod::kFcl;
      } else {
        EXPECT_EQ(a.distance, b.distance);
        ++computed;
      }
    }
  }
  EXPECT_GT(culled_fcl, 100);  // the hull bounds cull FCL pairs
  EXPECT_GT(computed, 100);
}

// The F_O threshold is the largest approach speed the F_V rows allow times δt, with its
// rounding margin; without F_V it is +∞, with F_C at least d_i.
TEST(PairCulling, ThresholdsAreTheBoundApproachSpeedTimesDtOrTheInfluenceDistance) {
  const Case c = LoadText(ReadCase("07_experiment_2.yaml"));
  model::LoadResult<RobotEvaluator> e = RobotEvaluator::Create(c, PairCulling::kImpliedRows);
  ASSERT_TRUE(e.ok());
  std::vector<model::Obstacle> obstacles;
  for (const model::CollisionElement& o : c.obstacles) obstacles.push_back({o.name, o});
  model::LoadResult<model::CollisionScene> scene =
      model::CollisionScene::Create(c.robot, std::move(obstacles));
  ASSERT_TRUE(scene.ok());
  for (int p = 0; p < c.schema.num_pairs(); ++p) {
    const constraints::GeometricPair& pair = c.schema.pairs[static_cast<size_t>(p)];
    const std::vector<double> arms = LeverArms(
        *scene.value, c.robot.FindLink(c.schema.link_names[static_cast<size_t>(pair.link)]));
    double speed = 0.0;
    for (size_t j = 0; j < arms.size(); ++j) speed += arms[j] * 1.5;
    EXPECT_DOUBLE_EQ(e.value->CullThreshold(p), speed * 0.002 * (1.0 + 1e-9) + 1e-12)
        << e.value->PairLabel(p);
    EXPECT_GT(e.value->CullThreshold(p), 0.0);
  }
  // No F_V: no bound on the approach speed, nothing is culled.
  const Case no_fv = LoadText(Replace(ReadCase("07_experiment_2.yaml"), "  - builtin: F_V\n", ""));
  model::LoadResult<RobotEvaluator> f = RobotEvaluator::Create(no_fv, PairCulling::kImpliedRows);
  ASSERT_TRUE(f.ok());
  for (int p = 0; p < no_fv.schema.num_pairs(); ++p)
    EXPECT_EQ(f.value->CullThreshold(p), std::numeric_limits<double>::infinity());
  // Case 08: F_C's d_i = 0.15 m exceeds the F_O threshold.
  const Case c8 = LoadText(ReadCase("08_experiment_3.yaml"));
  model::LoadResult<RobotEvaluator> g = RobotEvaluator::Create(c8, PairCulling::kImpliedRows);
  ASSERT_TRUE(g.ok());
  for (int p = 0; p < c8.schema.num_pairs(); ++p) EXPECT_EQ(g.value->CullThreshold(p), 0.15);
  // A user row reading the geometry keeps its pair.
  const Case user = LoadText(Replace(ReadCase("07_experiment_2.yaml"), "  - builtin: F_O\n",
                                     "  - builtin: F_O\n"
                                     "  - {name: slow_near, for_each: pair, expression: "
                                     "\"jab_u() <= 2 * distance() / dt\"}\n"));
  model::LoadResult<RobotEvaluator> h = RobotEvaluator::Create(user, PairCulling::kImpliedRows);
  ASSERT_TRUE(h.ok());
  for (int p = 0; p < user.schema.num_pairs(); ++p)
    EXPECT_EQ(h.value->CullThreshold(p), std::numeric_limits<double>::infinity());
}

// A sphere obstacle on the world x axis through the centre of body6's sphere at q = 0, at a
// gap `gap` [m]: ball bound and distance coincide there, so the pair is culled exactly when
// gap > the threshold.
bool Body6CulledAt(double gap_over_threshold, double* threshold) {
  const Case probe = LoadText(ReadCase("07_experiment_2.yaml"));
  std::vector<model::Obstacle> none;
  model::LoadResult<model::CollisionScene> scene = model::CollisionScene::Create(probe.robot, none);
  model::KinematicsWorkspace kinematics(scene.value->robot());
  model::ComputeLinkPoses(scene.value->robot(), Eigen::VectorXd::Zero(6), &kinematics);
  const int body6 = probe.robot.FindLink("body6");
  const Eigen::Vector3d centre =
      model::LinkPose(kinematics, body6) *
      probe.robot.links()[static_cast<size_t>(body6)].collisions[0].origin.translation();
  // Threshold of (body6, ·) from the evaluator of any obstacle (it depends on the link only).
  model::LoadResult<RobotEvaluator> e = RobotEvaluator::Create(probe, PairCulling::kImpliedRows);
  int pair = -1;
  for (int p = 0; p < probe.schema.num_pairs(); ++p)
    if (e.value->PairLabel(p) == "(body6, wheel)") pair = p;
  EXPECT_GE(pair, 0);
  *threshold = e.value->CullThreshold(pair);
  const double gap = gap_over_threshold * *threshold;
  char obstacle[256];
  std::snprintf(obstacle, sizeof obstacle,
                "    - {name: probe, shape: sphere, radius: 0.05, pose: {xyz: [%.17g, %.17g, "
                "%.17g]}}\n  envelopes:",
                centre.x() + 0.05 + gap + 0.05, centre.y(), centre.z());
  const Case c = LoadText(Replace(ReadCase("07_experiment_2.yaml"), "  envelopes:", obstacle));
  model::LoadResult<RobotEvaluator> culled = RobotEvaluator::Create(c, PairCulling::kImpliedRows);
  const RobotState rest{std::vector<double>(6, 0.0), std::vector<double>(6, 0.0),
                        std::vector<double>(6, 0.0)};
  EXPECT_TRUE(culled.value->Evaluate(rest));
  for (int p = 0; p < c.schema.num_pairs(); ++p) {
    if (culled.value->PairLabel(p) != "(body6, probe)") continue;
    EXPECT_NEAR(culled.value->ExactDistance(p), gap, 1e-12);
    EXPECT_EQ(culled.value->CullThreshold(p), *threshold);
    return culled.value->PairCulled(p);
  }
  ADD_FAILURE() << "no (body6, probe) pair";
  return false;
}

TEST(PairCulling, APairJustInsideItsThresholdIsNotCulledAndJustOutsideIs) {
  double threshold = 0.0;
  EXPECT_FALSE(Body6CulledAt(1.0 - 1e-6, &threshold));
  EXPECT_FALSE(Body6CulledAt(0.5, &threshold));
  EXPECT_TRUE(Body6CulledAt(1.0 + 1e-6, &threshold));
  // body6's sphere moves with all six joints: a threshold of a few centimetres at 500 Hz.
  EXPECT_GT(threshold, 0.005);
  EXPECT_LT(threshold, 0.05);
}

}  // namespace
}  // namespace ccert::controller
