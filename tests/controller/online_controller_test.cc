// Tests of controller/online_controller.h: the first step from a static state (safe or inside
// e_c), the ASB fallback sending the stored eq-32 trajectory, the setpoint's speed cap,
// validation at construction, and that Step does not allocate (analytic distances).
#include "controller/online_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "controller/braking.h"

// Counts every global operator new while g_counting is set.
namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

// GCC sees the replaced operator delete's free() inlined where std::allocator's new expressions
// were, and calls it a mismatch; it is the matching deallocation of the replaced operator new.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace ccert::controller {
namespace {

using constraints::Case;
using constraints::RobotState;
using constraints::TaskSegment;
using constraints::TaskSpec;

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

TaskSpec DownTask(double speed) {
  TaskSpec task;
  task.link = "tool";
  TaskSegment s;
  s.until = 10.0;
  s.velocity = {0.0, 0.0, -speed};
  task.segments = {s};
  return task;
}

RobotState Rest(int n) {
  return RobotState{std::vector<double>(static_cast<size_t>(n), 0.0),
                    std::vector<double>(static_cast<size_t>(n), 0.0),
                    std::vector<double>(static_cast<size_t>(n), 0.0)};
}

void Advance(RobotState* s, const std::vector<double>& u, double dt) {
  for (size_t j = 0; j < u.size(); ++j) {
    s->qdd[j] = (u[j] - s->qd[j]) / dt;
    s->q[j] = s->q[j] + u[j] * dt;
    s->qd[j] = u[j];
  }
}

TEST(OnlineController, FirstStepFromAStaticSafeStateSendsTheTask) {
  const Case c = LoadEditedCase("07_experiment_2.yaml");
  OnlineController controller(c, DownTask(0.2));
  std::vector<double> u(6, 0.0);
  EXPECT_EQ(controller.Step(0.0, Rest(6), u), StepStatus::kTask);
  EXPECT_EQ(controller.info().sent, Behaviour::kTask);
  EXPECT_TRUE(controller.info().asb1_safe);
  double moved = 0.0;
  for (double v : u) {
    EXPECT_LE(std::abs(v), 1.0 * c.schema.dt * (1 + 1e-9));  // F_A from rest
    moved += std::abs(v);
  }
  EXPECT_GT(moved, 0.0);
}

TEST(OnlineController, FirstStepInsideTheEnvelopeBrakesUnverified) {
  // The plane raised to z = 0.42 m: the arm (radius 0.07 m at z = 0.5 m) is 0.01 m from it,
  // inside e_c = 0.05 m, so no checked ASB exists.
  const Case c = LoadEditedCase("08_experiment_3.yaml", {{"offset: 0.25", "offset: 0.42"}});
  OnlineController controller(c, DownTask(0.1));
  std::vector<double> u(3, 1.0);
  EXPECT_EQ(controller.Step(0.0, Rest(3), u), StepStatus::kUnverified);
  EXPECT_EQ(controller.info().sent, Behaviour::kBrake);
  for (double v : u) EXPECT_EQ(v, 0.0);  // eq 32 from rest
}

TEST(OnlineController, AsbFallbackSendsTheStoredBrakingTrajectory) {
  const Case c = LoadEditedCase("07_experiment_2.yaml");
  OnlineController controller(c, DownTask(0.3));
  const double dt = c.schema.dt, e = 0.9 * 1.0 * dt;  // prediction_factor · |q̈| · δt
  RobotState s = Rest(6);
  std::vector<double> u(6, 0.0);
  int asb_steps = 0;
  for (int k = 0; k < 1500 && asb_steps < 50; ++k) {
    const std::vector<double> previous = s.qd;
    controller.Step(k * dt, s, u);
    if (controller.info().sent == Behaviour::kAsb) {
      ++asb_steps;
      for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(u[j], BrakingStep(previous[j], e, e), 1e-12);
    }
    Advance(&s, u, dt);
  }
  EXPECT_GT(asb_steps, 0);  // the task goes straight down onto the frame
}

TEST(OnlineController, SetpointSpeedIsCappedAtMaxSpeed) {
  const Case c = LoadEditedCase("08_experiment_3.yaml");
  TaskSpec task;
  task.link = "tool";
  TaskSegment s;
  s.kind = constraints::TaskSegmentKind::kTarget;
  s.until = 1.0;
  s.target = {0.0, 0.5, 1.0};
  s.gain = 10.0;
  s.max_speed = 0.1;
  task.segments = {s};
  OnlineController controller(c, task);
  std::vector<double> u(3, 0.0);
  controller.Step(0.0, Rest(3), u);
  const Eigen::Vector3d x = controller.task_point();
  EXPECT_NEAR(x.y(), 1.05, 1e-12);  // the tool at q = 0
  EXPECT_NEAR(x.z(), 0.5, 1e-12);
  const Eigen::Vector3d v = controller.desired_velocity();
  EXPECT_NEAR(v.norm(), 0.1, 1e-12);
  EXPECT_NEAR(v.normalized().dot((s.target - x).normalized()), 1.0, 1e-12);
}

TEST(OnlineController, RejectsAnUnknownTaskLinkAndUnsupportedAsbChecks) {
  const Case c = LoadEditedCase("07_experiment_2.yaml");
  TaskSpec task = DownTask(0.1);
  task.link = "no_such_link";
  EXPECT_THROW(OnlineController(c, task), std::invalid_argument);
  task.link = "base";  // no active joint moves it
  EXPECT_THROW(OnlineController(c, task), std::invalid_argument);
  const Case user = LoadEditedCase("07_experiment_2.yaml",
                                   {{"  - builtin: f_O\n",
                                     "  - builtin: f_O\n  - name: my_check\n    for_each: none\n   "
                                     " expression: \"q[0] <= 0.9\"\n"}});
  EXPECT_THROW(OnlineController(user, DownTask(0.1)), std::invalid_argument);
}

long AllocationsInSteps(const Case& c, const TaskSpec& task, int steps) {
  OnlineController controller(c, task);
  const int n = controller.num_joints();
  RobotState s = Rest(n);
  std::vector<double> u(static_cast<size_t>(n), 0.0);
  for (int k = 0; k < 5; ++k) {  // first steps outside the count
    controller.Step(k * c.schema.dt, s, u);
    Advance(&s, u, c.schema.dt);
  }
  g_allocations = 0;
  g_counting = true;
  for (int k = 5; k < steps; ++k) {
    controller.Step(k * c.schema.dt, s, u);
    Advance(&s, u, c.schema.dt);
  }
  g_counting = false;
  return g_allocations;
}

TEST(OnlineController, StepDoesNotAllocateWithAnalyticDistances) {
  // Case 08: capsules, a sphere and a cylinder against a half-space, all closed forms.
  const Case c = LoadEditedCase("08_experiment_3.yaml");
  EXPECT_EQ(AllocationsInSteps(c, DownTask(0.2), 1500), 0);
  // Case 07 has FCL pairs (the wheel is a cylinder); report what FCL allocates.
  const Case fcl = LoadEditedCase("07_experiment_2.yaml");
  std::printf("[allocations] case 07 (FCL cylinder pairs), 1495 steps: %ld operator new calls\n",
              AllocationsInSteps(fcl, DownTask(0.2), 1500));
}

}  // namespace
}  // namespace ccert::controller
