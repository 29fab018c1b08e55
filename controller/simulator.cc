#include "controller/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "constraints/robot_evaluator.h"

namespace ccert::controller {

SimulationResult Simulate(const constraints::Case& loaded, const constraints::TaskSpec& task,
                          const SimulationOptions& options) {
  if (!loaded.initial.IsPoint())
    throw std::invalid_argument("Simulate: the case's initial set must be a point");
  if (options.substeps < 1) throw std::invalid_argument("Simulate: substeps must be >= 1");
  OnlineController controller(loaded, task, options.controller);
  // A second evaluator measures the true distances (the controller's sees the sampled states).
  model::LoadResult<constraints::RobotEvaluator> truth =
      constraints::RobotEvaluator::Create(loaded);
  if (!truth.ok()) throw std::runtime_error("Simulate: " + truth.diagnostics.Format());
  constraints::RobotEvaluator& meter = *truth.value;

  const constraints::EStateSchema& schema = loaded.schema;
  const int n = schema.num_joints();
  const int pairs = schema.num_pairs();
  const double dt = schema.dt;
  const constraints::ExecutionModel execution =
      options.execution.value_or(loaded.control.execution);
  const bool ramp = execution == constraints::ExecutionModel::kLinearRamp;
  const double duration = options.duration > 0.0 ? options.duration : task.duration();
  const int steps = static_cast<int>(std::floor(duration / dt + 1e-9));

  SimulationResult result;
  result.joint_names = schema.joint_names;
  for (int p = 0; p < pairs; ++p) result.pair_labels.push_back(meter.PairLabel(p));
  result.dt = dt;
  result.execution = execution;
  SimulationSummary& summary = result.summary;
  summary.overshoot.assign(static_cast<size_t>(n), 0.0);

  constraints::RobotState state;
  for (int j = 0; j < n; ++j) {
    state.q.push_back(loaded.initial.q_min[j]);
    state.qd.push_back(loaded.initial.qd_min[j]);
    state.qdd.push_back(loaded.initial.qdd_min[j]);
  }
  constraints::RobotState sub = state;
  std::vector<double> u(static_cast<size_t>(n), 0.0);
  Behaviour previous = Behaviour::kTask;
  result.samples.reserve(static_cast<size_t>(steps));

  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    controller.Step(t, state, u);
    const StepInfo& info = controller.info();
    SimulationSample s;
    s.t = t;
    s.q = state.q;
    s.qd = state.qd;
    s.qdd = state.qdd;
    s.u = u;
    s.task_point = controller.task_point();
    s.desired_velocity = controller.desired_velocity();
    s.sent = info.sent;
    s.status = info.status;
    s.qp = info.qp;
    s.damper_off = info.damper_off;
    s.distance_queries = info.distance_queries;
    s.distance.assign(static_cast<size_t>(pairs), std::numeric_limits<double>::infinity());

    // The true motion inside the period, at the substeps.
    for (int i = 0; i < options.substeps; ++i) {
      const double tau = dt * i / options.substeps;
      for (size_t j = 0; j < static_cast<size_t>(n); ++j) {
        sub.q[j] =
            ramp ? state.q[j] + state.qd[j] * tau + (u[j] - state.qd[j]) * tau * tau / (2 * dt)
                 : state.q[j] + u[j] * tau;
        const constraints::JointParameters& l = schema.joint_limits[j];
        summary.overshoot[j] =
            std::max({summary.overshoot[j], sub.q[j] - l.q_max, l.q_min - sub.q[j]});
      }
      if (pairs > 0 && meter.Evaluate(sub)) {
        for (int p = 0; p < pairs; ++p)
          s.distance[static_cast<size_t>(p)] =
              std::min(s.distance[static_cast<size_t>(p)], meter.distance(p));
      }
    }
    for (int p = 0; p < pairs; ++p) {
      const double d = s.distance[static_cast<size_t>(p)];
      s.min_distance = std::min(s.min_distance, d);
      if (d < summary.min_distance) {
        summary.min_distance = d;
        summary.min_distance_pair = p;
        summary.min_distance_time = t;
      }
    }

    ++summary.steps;
    if (info.sent == Behaviour::kAsb) {
      ++summary.asb_steps;
      if (previous != Behaviour::kAsb) ++summary.asb_episodes;
    }
    if (info.sent == Behaviour::kBrake) ++summary.brake_steps;
    if (info.qp != QpStatus::kOptimal) {
      if (summary.qp_failures == 0) summary.first_qp_failure_time = t;
      ++summary.qp_failures;
    }
    if (info.damper_off) ++summary.damper_off_steps;
    previous = info.sent;

    // Next state: exactly the expressions the controller predicts with.
    for (size_t j = 0; j < static_cast<size_t>(n); ++j) {
      const double qdd = (u[j] - state.qd[j]) / dt;
      summary.chattering += std::abs(qdd - state.qdd[j]);
      summary.max_abs_qdd = std::max(summary.max_abs_qdd, std::abs(qdd));
      state.q[j] = ramp ? state.q[j] + (state.qd[j] + u[j]) / 2.0 * dt : state.q[j] + u[j] * dt;
      state.qd[j] = u[j];
      state.qdd[j] = qdd;
    }
    result.samples.push_back(std::move(s));
    if (options.progress) options.progress(k + 1, steps);
  }
  for (double o : summary.overshoot) summary.max_overshoot = std::max(summary.max_overshoot, o);
  return result;
}

}  // namespace ccert::controller
