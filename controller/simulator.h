// Closed-loop simulation of the online controller on a case's robot and obstacles: the true
// motion under the exact-execution model (q(k+1) = q(k) + u δt) or the linear velocity ramp,
// with true distances sampled inside each period. Plain result structs (one row per control
// step, SI units), no I/O: `ccert simulate` writes them as CSV. Depends on constraints/ and
// model/ through the controller only; no third-party type but Eigen appears here.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraints/case_file.h"
#include "controller/online_controller.h"

namespace ccert::controller {

struct SimulationOptions {
  /// Simulated time [s]; ≤ 0 runs the task's duration().
  double duration = 0.0;
  /// How the true robot executes u; the case's control.execution when absent. The controller
  /// predicts with the case's model, so a different one here shows the model error.
  std::optional<constraints::ExecutionModel> execution;
  /// True distances and positions are sampled at τ = i·δt/substeps, i = 0 … substeps − 1, of
  /// every period (≥ 1). Sampled: evidence, not a proof (the ASB check is the proof).
  int substeps = 4;
  ControllerOptions controller;
  /// Called after every step with (steps done, steps in all); may be empty. For progress
  /// lines on long runs; the callee must be quick.
  std::function<void(int, int)> progress;
};

/// One control step k of the run (a CSV row). Vectors have one entry per active joint
/// (q, qd, qdd, u) or per schema pair (distance).
struct SimulationSample {
  double t = 0.0;           // t_k = k·δt [s]
  std::vector<double> q;    // q(k), true [rad]
  std::vector<double> qd;   // q̇(k) = the control sent at step k − 1 [rad/s]
  std::vector<double> qdd;  // q̈(k) = (q̇(k) − q̇(k − 1))/δt [rad/s²]
  std::vector<double> u;    // control sent at step k, q̇(k + 1) [rad/s]
  /// Smallest true signed distance of each pair over the period [t_k, t_k+1) (substeps) [m].
  std::vector<double> distance;
  double min_distance = std::numeric_limits<double>::infinity();  // over the pairs [m]
  Eigen::Vector3d task_point = Eigen::Vector3d::Zero();           // x(k), world [m]
  Eigen::Vector3d desired_velocity = Eigen::Vector3d::Zero();     // ẋ_des(k), world [m/s]
  Behaviour sent = Behaviour::kTask;
  StepStatus status = StepStatus::kTask;
  QpStatus qp = QpStatus::kOptimal;
  bool damper_off = false;
  int distance_queries = 0;  // distance evaluations of the ASB checks in this step
};

struct SimulationSummary {
  int steps = 0;
  int asb_steps = 0;     // steps that sent the ASB (Behaviour::kAsb): the "ASB triggers"
  int asb_episodes = 0;  // switches from another behaviour to the ASB
  int brake_steps = 0;   // steps that sent unverified eq 32 braking (Behaviour::kBrake)
  int qp_failures = 0;   // steps whose QP was not optimal
  double first_qp_failure_time = std::numeric_limits<double>::quiet_NaN();  // [s]
  int damper_off_steps = 0;
  /// Smallest true distance over the run (substeps) [m], its pair (-1 without pairs), time [s].
  double min_distance = std::numeric_limits<double>::infinity();
  int min_distance_pair = -1;
  double min_distance_time = 0.0;
  /// Per joint: max(q − q_max, q_min − q, 0) over the run (substeps) [rad].
  std::vector<double> overshoot;
  double max_overshoot = 0.0;  // [rad]
  /// Acceleration chattering: Σ_k Σ_j |q̈_j(k + 1) − q̈_j(k)| over the run [rad/s²].
  double chattering = 0.0;
  double max_abs_qdd = 0.0;  // [rad/s²]
};

struct SimulationResult {
  std::vector<std::string> joint_names;  // active joints, the order of the vectors
  std::vector<std::string> pair_labels;  // "(link, obstacle)", the order of `distance`
  double dt = 0.0;                       // [s]
  constraints::ExecutionModel execution = constraints::ExecutionModel::kExact;
  std::vector<SimulationSample> samples;
  SimulationSummary summary;
};

/// Runs the controller of `loaded` on `task` from the case's initial state (which must be a
/// point) for options.duration. Throws std::invalid_argument when the initial set is not a
/// point or substeps < 1, and what OnlineController's constructor throws.
SimulationResult Simulate(const constraints::Case& loaded, const constraints::TaskSpec& task,
                          const SimulationOptions& options = {});

}  // namespace ccert::controller
