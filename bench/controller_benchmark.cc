// Cost of one step of the reference online controller (controller/online_controller.h): the
// rows at the current e-state (kinematics, every pair's distance and J_AB, lowering), the task
// QP and the ASB check of the braking trajectory. Closed loop: each iteration steps the
// controller and the exact-execution model, cycling through a task that moves the 6-DOF arm
// toward and along the obstacles, so that the ASB triggers and the checks refine as in use.
// Cases: the 6-DOF arm among 10 obstacles (Algorithm 1), case 07 (2 obstacles, Algorithm 1)
// and case 08 (a plane, Algorithm 2 with F_C).
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "constraints/case_file.h"
#include "constraints/robot_evaluator.h"
#include "controller/online_controller.h"

namespace ccert::controller {
namespace {

// Case 07's robot and constraints with 10 obstacles: spheres, boxes and cylinders around the
// arm (none touching it at q = 0), so that distances mix closed forms and FCL.
constexpr const char* kTenObstacles = R"(ccert: 1
name: ten_obstacles
robot:
  urdf: robots/arm_6dof.urdf
control: {level: velocity, dt: 0.002, execution: exact}
limits:
  position: {min: -1.0, max: 1.0}
  velocity: 1.5
  acceleration: 1.0
environment:
  obstacles:
    - {name: wheel, shape: cylinder, radius: 0.3, length: 0.05, pose: {xyz: [0.0, 0.75, 1.0], rpy: [0, 1.5707963267948966, 0]}}
    - {name: frame, shape: box, size: [0.6, 0.1, 0.3], pose: {xyz: [0.0, 0.75, 0.15]}}
    - {name: ball1, shape: sphere, radius: 0.1, pose: {xyz: [0.5, 0.5, 0.6]}}
    - {name: crate, shape: box, size: [0.2, 0.2, 0.2], pose: {xyz: [-0.6, 0.4, 0.5]}}
    - {name: ball2, shape: sphere, radius: 0.15, pose: {xyz: [0.0, -0.6, 0.5]}}
    - {name: floor, shape: box, size: [2.0, 2.0, 0.05], pose: {xyz: [0.0, 0.0, -0.1]}}
    - {name: post, shape: cylinder, radius: 0.05, length: 1.0, pose: {xyz: [0.7, 0.0, 0.5]}}
    - {name: ball3, shape: sphere, radius: 0.08, pose: {xyz: [-0.4, 0.9, 0.3]}}
    - {name: panel, shape: box, size: [0.3, 0.1, 0.6], pose: {xyz: [0.4, 1.0, 0.9]}}
    - {name: ball4, shape: sphere, radius: 0.1, pose: {xyz: [-0.3, -0.3, 1.2]}}
  envelopes: {joint: 0.1, cartesian: 0.1}
estate_constraints:
  - builtin: f_P
  - builtin: f_V
  - builtin: f_A
  - builtin: f_O
control_constraints:
  - builtin: "F_P'"
  - builtin: F_V
  - builtin: F_A
  - builtin: F_O
initial:
  q: [0, 0, 0, 0, 0, 0]
asb:
  kind: max_deceleration
  prediction_factor: 0.9
)";

constraints::TaskSegment Segment(double until, Eigen::Vector3d v) {
  constraints::TaskSegment s;
  s.until = until;
  s.velocity = v;
  return s;
}

// The tool moves down onto the frame, along it, up into the wheel, and back.
constraints::TaskSpec Task() {
  constraints::TaskSpec task;
  task.link = "tool";
  task.segments = {Segment(1.0, {0.0, 0.0, -0.25}), Segment(3.0, {0.15, 0.0, 0.0}),
                   Segment(4.5, {0.0, 0.0, 0.3}), Segment(6.0, {-0.15, -0.1, -0.1})};
  return task;
}

constraints::Case Load(const std::string& text) {
  model::LoadResult<constraints::Case> loaded =
      constraints::LoadCaseString(text, std::string(CCERT_SOURCE_DIR) + "/cases/bench.yaml");
  if (!loaded.ok()) throw std::runtime_error(loaded.diagnostics.Format());
  return std::move(*loaded.value);
}

std::string ReadCase(const std::string& name) {
  std::ifstream in(std::string(CCERT_SOURCE_DIR) + "/cases/" + name);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void RunClosedLoop(benchmark::State& bench, const constraints::Case& c,
                   const constraints::TaskSpec& task) {
  OnlineController controller(c, task);
  const int n = controller.num_joints();
  const double dt = c.schema.dt;
  constraints::RobotState initial;
  for (int j = 0; j < n; ++j) {
    initial.q.push_back(c.initial.q_min[j]);
    initial.qd.push_back(0.0);
    initial.qdd.push_back(0.0);
  }
  constraints::RobotState state = initial;
  std::vector<double> u(static_cast<size_t>(n), 0.0);
  const int period = static_cast<int>(task.duration() / dt);
  int k = 0;
  long asb = 0, queries = 0, steps = 0, culled = 0;
  const int pairs = c.schema.num_pairs();
  for (auto _ : bench) {
    controller.Step(k * dt, state, u);
    benchmark::DoNotOptimize(u.data());
    asb += controller.info().sent == Behaviour::kAsb;
    queries += controller.info().distance_queries;
    for (int p = 0; p < pairs; ++p) culled += controller.evaluator().PairCulled(p);
    ++steps;
    for (size_t j = 0; j < static_cast<size_t>(n); ++j) {
      state.qdd[j] = (u[j] - state.qd[j]) / dt;
      state.q[j] += u[j] * dt;
      state.qd[j] = u[j];
    }
    if (++k == period) {  // start the task again from the initial state
      k = 0;
      state = initial;
      controller.Reset();
    }
  }
  bench.counters["asb_fraction"] = static_cast<double>(asb) / static_cast<double>(steps);
  bench.counters["distance_queries_per_step"] =
      static_cast<double>(queries) / static_cast<double>(steps);
  bench.counters["pairs"] = c.schema.num_pairs();
  // Pairs whose rows the step left out as implied (their distance not computed), per step.
  bench.counters["culled_pairs_per_step"] =
      static_cast<double>(culled) / static_cast<double>(steps);
  bench.counters["rows"] = c.constraints.num_rows();
}

void BM_ControllerStepTenObstacles(benchmark::State& bench) {
  RunClosedLoop(bench, Load(kTenObstacles), Task());
}
BENCHMARK(BM_ControllerStepTenObstacles)->Unit(benchmark::kMicrosecond);

// The same scene with the two cylinder obstacles replaced by boxes of their size: every pair
// but body4's cylinder against the boxes has a closed-form distance (FCL costs several µs per
// cylinder pair, taking the minimum of its two GJK solvers).
void BM_ControllerStepTenObstaclesBoxesAndSpheres(benchmark::State& bench) {
  std::string text = kTenObstacles;
  auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("shape: cylinder, radius: 0.3, length: 0.05", "shape: box, size: [0.6, 0.6, 0.05]");
  replace("shape: cylinder, radius: 0.05, length: 1.0", "shape: box, size: [0.1, 0.1, 1.0]");
  RunClosedLoop(bench, Load(text), Task());
}
BENCHMARK(BM_ControllerStepTenObstaclesBoxesAndSpheres)->Unit(benchmark::kMicrosecond);

// The rows alone (constraints::RobotEvaluator at q = 0.1: kinematics, every pair's distance
// and J_AB, lowering): the part of a step the controller shares with the analyzer. *Culled:
// in the controller's PairCulling::kImpliedRows mode (far pairs' implied rows skipped).
void RowsOnly(benchmark::State& bench, const constraints::Case& c,
              constraints::PairCulling culling = constraints::PairCulling::kNone) {
  model::LoadResult<constraints::RobotEvaluator> evaluator =
      constraints::RobotEvaluator::Create(c, culling);
  if (!evaluator.ok()) throw std::runtime_error(evaluator.diagnostics.Format());
  const size_t n = static_cast<size_t>(c.schema.num_joints());
  const constraints::RobotState state{std::vector<double>(n, 0.1), std::vector<double>(n, 0.2),
                                      std::vector<double>(n, 0.0)};
  for (auto _ : bench) benchmark::DoNotOptimize(evaluator.value->Evaluate(state));
  int culled = 0;
  for (int p = 0; p < c.schema.num_pairs(); ++p) culled += evaluator.value->PairCulled(p);
  bench.counters["culled_pairs"] = culled;
}
void BM_RowsOnlyTenObstacles(benchmark::State& bench) { RowsOnly(bench, Load(kTenObstacles)); }
BENCHMARK(BM_RowsOnlyTenObstacles)->Unit(benchmark::kMicrosecond);
void BM_RowsOnlyCase07(benchmark::State& bench) {
  RowsOnly(bench, Load(ReadCase("07_experiment_2.yaml")));
}
BENCHMARK(BM_RowsOnlyCase07)->Unit(benchmark::kMicrosecond);
void BM_RowsOnlyTenObstaclesCulled(benchmark::State& bench) {
  RowsOnly(bench, Load(kTenObstacles), constraints::PairCulling::kImpliedRows);
}
BENCHMARK(BM_RowsOnlyTenObstaclesCulled)->Unit(benchmark::kMicrosecond);
void BM_RowsOnlyCase07Culled(benchmark::State& bench) {
  RowsOnly(bench, Load(ReadCase("07_experiment_2.yaml")), constraints::PairCulling::kImpliedRows);
}
BENCHMARK(BM_RowsOnlyCase07Culled)->Unit(benchmark::kMicrosecond);

void BM_ControllerStepCase07(benchmark::State& bench) {
  RunClosedLoop(bench, Load(ReadCase("07_experiment_2.yaml")), Task());
}
BENCHMARK(BM_ControllerStepCase07)->Unit(benchmark::kMicrosecond);

// Case 07 with a task that only swings the arm sideways (joint 1), away from the wheel and
// frame: the ASB check is mostly decided without refinement.
void BM_ControllerStepCase07Sideways(benchmark::State& bench) {
  constraints::TaskSpec task;
  task.link = "tool";
  task.segments = {Segment(1.5, {0.15, 0.0, 0.0}), Segment(4.5, {-0.15, 0.0, 0.0}),
                   Segment(6.0, {0.15, 0.0, 0.0})};
  RunClosedLoop(bench, Load(ReadCase("07_experiment_2.yaml")), task);
}
BENCHMARK(BM_ControllerStepCase07Sideways)->Unit(benchmark::kMicrosecond);

void BM_ControllerStepCase08Algorithm2(benchmark::State& bench) {
  constraints::TaskSpec task;
  task.link = "tool";
  constraints::TaskSegment a, b;
  a.kind = b.kind = constraints::TaskSegmentKind::kTarget;
  a.until = 2.5;
  a.target = {0.0, 0.6, 0.45};
  b.until = 7.0;
  b.target = {0.0, 1.3, -0.2};
  a.max_speed = b.max_speed = 0.1;
  task.segments = {a, b};
  RunClosedLoop(bench, Load(ReadCase("08_experiment_3.yaml")), task);
}
BENCHMARK(BM_ControllerStepCase08Algorithm2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ccert::controller

BENCHMARK_MAIN();
