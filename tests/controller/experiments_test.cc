// The three experiments of the paper's Sect. 5 (issue 14) on the project's 6-DOF arm, as
// closed-loop simulations of the reference controller on cases 06, 07 and 08, each asserting
// the property the paper shows. The tasks are written as TaskSpec literals in the shape of a
// case file's `task:` section (the values are listed in each test's comment).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "constraints/case_file.h"
#include "controller/simulator.h"

namespace ccert::controller {
namespace {

using constraints::Case;
using constraints::TaskSegment;
using constraints::TaskSegmentKind;
using constraints::TaskSpec;

// Loads cases/<file> with textual edits (each `from` must occur once) applied first.
Case LoadEditedCase(const std::string& file,
                    const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  const std::string path = std::string(CCERT_SOURCE_DIR) + "/cases/" + file;
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  model::LoadResult<Case> loaded = constraints::LoadCaseString(text, path);
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  return std::move(*loaded.value);
}

TaskSegment Velocity(double until, Eigen::Vector3d v) {
  TaskSegment s;
  s.kind = TaskSegmentKind::kVelocity;
  s.until = until;
  s.velocity = v;
  return s;
}

TaskSegment Target(double until, Eigen::Vector3d target, double gain, double max_speed) {
  TaskSegment s;
  s.kind = TaskSegmentKind::kTarget;
  s.until = until;
  s.target = target;
  s.gain = gain;
  s.max_speed = max_speed;
  return s;
}

TaskSpec ToolTask(std::vector<TaskSegment> segments) {
  TaskSpec task;
  task.link = "tool";
  task.point = Eigen::Vector3d::Zero();
  task.segments = std::move(segments);
  return task;
}

// The bundled case's `task:` section (what `ccert simulate` runs) is the task of the test.
void ExpectCaseTask(const std::string& file, const TaskSpec& expected) {
  const Case c = LoadEditedCase(file);
  ASSERT_TRUE(c.task.has_value()) << file;
  EXPECT_EQ(c.task->link, expected.link);
  EXPECT_EQ(c.task->point, expected.point);
  ASSERT_EQ(c.task->segments.size(), expected.segments.size()) << file;
  for (size_t i = 0; i < expected.segments.size(); ++i) {
    const TaskSegment& a = c.task->segments[i];
    const TaskSegment& b = expected.segments[i];
    EXPECT_EQ(a.kind, b.kind) << file << " segment " << i;
    EXPECT_EQ(a.until, b.until) << file << " segment " << i;
    EXPECT_EQ(a.kind == TaskSegmentKind::kVelocity ? a.velocity : a.target,
              b.kind == TaskSegmentKind::kVelocity ? b.velocity : b.target)
        << file << " segment " << i;
    if (a.kind == TaskSegmentKind::kTarget) {
      EXPECT_EQ(a.gain, b.gain);
      EXPECT_EQ(a.max_speed, b.max_speed);
    }
  }
}

void Print(const char* name, const SimulationResult& r) {
  const SimulationSummary& s = r.summary;
  std::printf(
      "[%s] steps %d, min distance %.6f m (pair %s at t = %.3f s), max overshoot %.6f rad, "
      "ASB steps %d in %d episodes, brake steps %d, QP failures %d (first at t = %.3f s), "
      "damper off %d steps, chattering %.1f rad/s^2, max |qdd| %.4f rad/s^2\n",
      name, s.steps, s.min_distance,
      s.min_distance_pair >= 0 ? r.pair_labels[static_cast<size_t>(s.min_distance_pair)].c_str()
                               : "-",
      s.min_distance_time, s.max_overshoot, s.asb_steps, s.asb_episodes, s.brake_steps,
      s.qp_failures, s.first_qp_failure_time, s.damper_off_steps, s.chattering, s.max_abs_qdd);
}

// Experiment 1 (Sect. 5.2, Fig. 10): fold-up into the joint limits. Task (case 06):
//   task: {link: tool, point: [0, 0, 0], segments: [
//     {until: 2.5, velocity: [0, -1.0, 0.6]},   # brutal fold-up, faster than the arm can
//     {until: 5.0, velocity: [0, 0.3, -0.2]}]}  # back toward the start, slower
TaskSpec Experiment1Task() {
  const TaskSpec task =
      ToolTask({Velocity(2.5, {0.0, -1.0, 0.6}), Velocity(5.0, {0.0, 0.3, -0.2})});
  ExpectCaseTask("06_experiment_1.yaml", task);
  return task;
}

TEST(Experiment1, FoldUpWithBrakingAwareLimitsNeverPassesAJointLimit) {
  const Case c = LoadEditedCase("06_experiment_1.yaml");
  const SimulationResult r = Simulate(c, Experiment1Task());
  Print("experiment 1, F_P'", r);
  EXPECT_EQ(r.summary.qp_failures, 0);
  EXPECT_LE(r.summary.max_overshoot, 1e-9);
  // The fold-up really reaches the limits: some joint ends within 0.05 rad of one.
  double closest = 1.0;
  for (const SimulationSample& s : r.samples)
    for (double q : s.q) closest = std::min(closest, 1.0 - std::abs(q));
  std::printf("[experiment 1, F_P'] closest approach to a position limit %.6f rad\n", closest);
  EXPECT_LT(closest, 0.05);
}

TEST(Experiment1, NaiveLimitsOvershootOrMakeTheQpInfeasible) {
  const Case c = LoadEditedCase("06_experiment_1.yaml", {{"builtin: \"F_P'\"", "builtin: F_P"}});
  const SimulationResult r = Simulate(c, Experiment1Task());
  Print("experiment 1, naive F_P", r);
  EXPECT_GT(r.summary.qp_failures, 0);
  EXPECT_GT(r.summary.max_overshoot, 0.01);
}

// Experiment 2 (Sect. 5.3, Fig. 11): motions toward the wheel and its frame with Algorithm 1
// (F_A at 1.0 rad/s², ASB1 predicted at 0.9 rad/s², e_c = 0.1 m). Task (case 07):
//   task: {link: tool, point: [0, 0, 0], segments: [
//     {until: 2.0, velocity: [0, 0, -0.25]},    # down onto the frame
//     {until: 4.5, velocity: [0, 0, 0.3]},      # up into the wheel
//     {until: 6.0, velocity: [0.15, 0, 0.1]}]}  # along the wheel, still pressing on it
TaskSpec Experiment2Task() {
  const TaskSpec task = ToolTask({Velocity(1.0, {0.0, 0.0, -0.25}), Velocity(3.0, {0.15, 0.0, 0.0}),
                                  Velocity(4.5, {0.0, 0.0, 0.3}), Velocity(6.0, {0.0, 0.1, 0.0})});
  ExpectCaseTask("07_experiment_2.yaml", task);
  return task;
}

TEST(Experiment2, Algorithm1NeverComesCloserThanTheEnvelope) {
  const Case c = LoadEditedCase("07_experiment_2.yaml");
  const SimulationResult r = Simulate(c, Experiment2Task());
  Print("experiment 2, Algorithm 1", r);
  const double e_c = c.envelopes.cartesian;
  EXPECT_GE(r.summary.min_distance, e_c);
  EXPECT_LT(r.summary.min_distance, e_c + 0.03);  // the task really presses on the obstacles
  EXPECT_GT(r.summary.asb_steps, 0);
  EXPECT_GE(r.summary.asb_episodes, 2);
  EXPECT_EQ(r.summary.brake_steps, 0);
  EXPECT_LE(r.summary.max_overshoot, 1e-9);
  // Chattering: the same task with no obstacle constraint and no ASB is the reference.
  const Case free =
      LoadEditedCase("07_experiment_2.yaml",
                     {{"  - builtin: f_O\n", ""},
                      {"  - builtin: F_O\n", ""},
                      {"asb:\n  kind: max_deceleration\n  prediction_factor: 0.9", "asb: none"}});
  const SimulationResult reference = Simulate(free, Experiment2Task());
  Print("experiment 2, no obstacle rows", reference);
  EXPECT_GT(r.summary.chattering, 3.0 * reference.summary.chattering);
}

// The linear-ramp execution model (the velocity ramps from q̇(k) to u over the period): when
// the case says so, the controller predicts the ramp's positions and the envelope holds on the
// true motion too. A controller that predicts exact execution while the robot ramps is only
// reported (its guarantee is for the model it assumes).
TEST(Experiment2, LinearRampCaseKeepsTheEnvelopeOnTheRampedMotion) {
  const Case ramp =
      LoadEditedCase("07_experiment_2.yaml", {{"execution: exact", "execution: linear_ramp"}});
  const SimulationResult r = Simulate(ramp, Experiment2Task());
  Print("experiment 2, linear_ramp case and robot", r);
  EXPECT_EQ(r.execution, constraints::ExecutionModel::kLinearRamp);
  EXPECT_GE(r.summary.min_distance, ramp.envelopes.cartesian);
  EXPECT_GT(r.summary.asb_steps, 0);

  const Case exact = LoadEditedCase("07_experiment_2.yaml");
  SimulationOptions mismatch;
  mismatch.execution = constraints::ExecutionModel::kLinearRamp;
  const SimulationResult m = Simulate(exact, Experiment2Task(), mismatch);
  Print("experiment 2, exact-model controller on a ramping robot", m);
}

// Experiment 3 (Sect. 5.4, Fig. 13): the arm pressed onto the plane z = 0.25 m while it is
// asked to slide along it, with Algorithm 2 and the damper (d_i = 0.15 m, d_s = 0.07 m,
// e_c = 0.05 m), against Algorithm 1 on the same task. Task (case 08):
//   task: {link: tool, point: [0, 0, 0], segments: [
//     {until: 2.5, target: [0, 0.6, 0.45], gain: 1.0, max_speed: 0.1},  # fold in, high
//     {until: 5.0, velocity: [0, 0, -0.05]},                           # down onto the plane
//     {until: 9.0, velocity: [0, 0.05, -0.01]},                        # slide out, pressing
//     {until: 10.0, velocity: [0, 0, 0.1]}]}                           # away from it
TaskSpec Experiment3Task() {
  const TaskSpec task =
      ToolTask({Target(2.5, {0.0, 0.6, 0.45}, 1.0, 0.1), Velocity(5.0, {0.0, 0.0, -0.05}),
                Velocity(9.0, {0.0, 0.05, -0.01}), Velocity(10.0, {0.0, 0.0, 0.1})});
  ExpectCaseTask("08_experiment_3.yaml", task);
  return task;
}

// Range of the tool's y while some pair is within the damper's influence distance [m].
double SlideInsideInfluence(const SimulationResult& r, double d_i) {
  double y_min = 1e9, y_max = -1e9;
  for (const SimulationSample& s : r.samples) {
    if (s.min_distance > d_i) continue;
    y_min = std::min(y_min, s.task_point.y());
    y_max = std::max(y_max, s.task_point.y());
  }
  return y_max > y_min ? y_max - y_min : 0.0;
}

Case Experiment3WithAlgorithm1() {
  return LoadEditedCase("08_experiment_3.yaml",
                        {{"  - builtin: F_C                    # parameters from asb.damper\n", ""},
                         {"  kind: mixable", "  kind: max_deceleration"},
                         {"  alpha: 0.9\n", ""},
                         {"  damper: {a: 0.1, d_s: 0.07, d_i: 0.15}   # [m/s], [m], [m]\n", ""}});
}

TEST(Experiment3, Algorithm2WithTheDamperSlidesAlongThePlaneWithLessChatteringThanAlgorithm1) {
  const Case alg1 = Experiment3WithAlgorithm1();
  const SimulationResult r1 = Simulate(alg1, Experiment3Task());
  Print("experiment 3, Algorithm 1", r1);
  const Case c = LoadEditedCase("08_experiment_3.yaml");
  const double e_c = c.envelopes.cartesian, d_i = c.asb.damper->d_i;
  std::printf("[experiment 3, Algorithm 1] tool y range while within d_i: %.4f m\n",
              SlideInsideInfluence(r1, d_i));
  EXPECT_GE(r1.summary.min_distance, e_c);
  for (DamperSwitching switching : {DamperSwitching::kAllRows, DamperSwitching::kWhenInfeasible}) {
    SimulationOptions options;
    options.controller.damper_switching = switching;
    const SimulationResult r = Simulate(c, Experiment3Task(), options);
    Print(switching == DamperSwitching::kAllRows
              ? "experiment 3, Algorithm 2 (paper's switching)"
              : "experiment 3, Algorithm 2 (F_C off if infeasible)",
          r);
    const double slide = SlideInsideInfluence(r, d_i);
    std::printf(
        "[experiment 3] tool y range while within d_i: %.4f m; chattering %.3f of "
        "Algorithm 1's\n",
        slide, r.summary.chattering / r1.summary.chattering);
    EXPECT_GE(r.summary.min_distance, e_c);
    EXPECT_LT(r.summary.min_distance, d_i);  // the arm does reach the plane's influence zone
    EXPECT_EQ(r.summary.brake_steps, 0);
    EXPECT_GT(slide, 0.1);
    EXPECT_LT(r.summary.chattering, 0.5 * r1.summary.chattering);
  }
}

}  // namespace
}  // namespace ccert::controller
