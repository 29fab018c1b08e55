// Time to prove the decoupled joint compatibility of {F_P', F_V, F_A} by k-induction
// (k = 1): the paper's case (±1 rad, ±1.5 rad/s, ±2 rad/s², 500 Hz) for one joint, six equal
// joints with and without shared proofs, and the seven joints of a Franka Panda with its
// datasheet limits at 1 kHz. Then the single-joint extremes of issue 15 (δt = 0.05 s and
// 1e-4 s, and a velocity limit below |q̈| δt) and a bound proved only with the exact step (a shifted
// braking bound that forces u ≤ 0 at the limit: margin exactly 0).
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"
#include "reachability/proof_cache.h"

namespace {

using ccert::constraints::ConstraintSpec;
using ccert::constraints::EStateSchema;
using ccert::constraints::JointParameters;
using ccert::reachability::Interval;

struct Limits {
  double q_min, q_max, qd, qdd;
};

EStateSchema Schema(const std::vector<Limits>& joints, double dt) {
  EStateSchema s;
  for (size_t i = 0; i < joints.size(); ++i) {
    s.joint_names.push_back("j" + std::to_string(i));
    JointParameters p;
    p.q_min = joints[i].q_min, p.q_max = joints[i].q_max;
    p.qd_min = -joints[i].qd, p.qd_max = joints[i].qd;
    p.qdd_min = -joints[i].qdd, p.qdd_max = joints[i].qdd;
    p.has_position = p.has_velocity = p.has_acceleration = true;
    s.joint_limits.push_back(p);
  }
  s.dt = dt;
  return s;
}

ConstraintSpec UserRow(const std::string& name, const std::string& text) {
  ConstraintSpec c;
  c.name = name;
  c.expression.text = text;
  c.expression.where = {"bench.yaml", 1, 1};
  c.expression.source_line = text;
  c.for_each = ccert::constraints::ForEach::kJoint;
  c.where = {"bench.yaml", 1, 1};
  return c;
}

// {F_P', F_V, F_A}, or with `shifted` the shifted braking bound in place of F_P'.
ccert::constraints::ConstraintSet Compile(const EStateSchema& schema, bool shifted = false) {
  std::vector<ConstraintSpec> specs;
  if (shifted) {
    specs.push_back(UserRow("shift_upper",
                            "u[j] <= max(0, sqrt(2 * abs(qdd_min[j]) * max(q_max[j] - q[j], 0)) - "
                            "abs(qdd_min[j]) * dt)"));
    specs.push_back(UserRow("shift_lower",
                            "u[j] >= -max(0, sqrt(2 * abs(qdd_max[j]) * max(q[j] - q_min[j], 0)) - "
                            "abs(qdd_max[j]) * dt)"));
  }
  for (const char* name : {"F_P'", "F_V", "F_A"}) {
    if (shifted && std::string(name) == "F_P'") continue;
    ConstraintSpec c;
    c.name = c.builtin = name;
    c.for_each = ccert::constraints::ForEach::kJoint;
    specs.push_back(c);
  }
  auto r = ccert::constraints::CompileConstraints(schema, specs, {});
  if (!r.ok()) throw std::runtime_error(r.diagnostics.Format());
  return std::move(*r.value);
}

void ProveAll(benchmark::State& state, const std::vector<Limits>& joints, double dt,
              const std::vector<double>& q0, bool share_proofs = false, bool shifted = false) {
  const EStateSchema schema = Schema(joints, dt);
  const auto set = Compile(schema, shifted);
  const auto ex = ccert::reachability::ExtractJointSystems(set, schema);
  ccert::reachability::InductionOptions options;
  options.max_k = 1;
  options.keep_tree = false;
  long boxes = 0, exact = 0;
  for (auto _ : state) {
    boxes = exact = 0;
    ccert::reachability::ProofCache cache;
    options.cache = share_proofs ? &cache : nullptr;
    for (size_t j = 0; j < ex.joints.size(); ++j) {
      ccert::reachability::JointInitialBox init;
      init.box = {Interval(q0[j]), Interval(0.0), Interval(0.0)};
      const auto r = ccert::reachability::ProveJointCompatibility(set, ex.joints[j], init, options);
      if (r.status != ccert::reachability::InductionStatus::kProved)
        state.SkipWithError(("joint " + std::to_string(j) + " not proved: " + r.reason).c_str());
      boxes += r.total_boxes;
      exact += r.step.exact_leaves;
    }
  }
  state.counters["boxes"] = static_cast<double>(boxes);
  if (exact > 0) state.counters["exact_leaves"] = static_cast<double>(exact);
}

void BM_PaperCaseOneJoint(benchmark::State& state) {
  ProveAll(state, {{-1.0, 1.0, 1.5, 2.0}}, 0.002, {0.0});
}
BENCHMARK(BM_PaperCaseOneJoint)->Unit(benchmark::kMillisecond)->Iterations(1);

// Six joints with the paper's limits (cases 02, 03, 05): searched six times, or searched once
// and re-checked five times (ProofCache), one thread.
void BM_SixEqualJoints(benchmark::State& state) {
  const Limits paper{-1.0, 1.0, 1.5, 2.0};
  ProveAll(state, std::vector<Limits>(6, paper), 0.002, std::vector<double>(6, 0.0),
           state.range(0) != 0);
}
BENCHMARK(BM_SixEqualJoints)
    ->ArgName("shared")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Franka Panda datasheet limits (position [rad], velocity [rad/s], acceleration [rad/s²]).
void BM_PandaSevenJoints(benchmark::State& state) {
  ProveAll(state,
           {{-2.8973, 2.8973, 2.1750, 15.0},
            {-1.7628, 1.7628, 2.1750, 7.5},
            {-2.8973, 2.8973, 2.1750, 10.0},
            {-3.0718, -0.0698, 2.1750, 12.5},
            {-2.8973, 2.8973, 2.6100, 15.0},
            {-0.0175, 3.7525, 2.6100, 20.0},
            {-2.8973, 2.8973, 2.6100, 20.0}},
           0.001, {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785});
}
BENCHMARK(BM_PandaSevenJoints)->Unit(benchmark::kMillisecond)->Iterations(1);

// The paper's limits at 20 Hz (issue 15: ~19 s before session 6) and at 10 kHz.
void BM_PaperLimitsAt20Hz(benchmark::State& state) {
  ProveAll(state, {{-1.0, 1.0, 1.5, 2.0}}, 0.05, {0.0});
}
BENCHMARK(BM_PaperLimitsAt20Hz)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_PaperLimitsAt10kHz(benchmark::State& state) {
  ProveAll(state, {{-1.0, 1.0, 1.5, 2.0}}, 1e-4, {0.0});
}
BENCHMARK(BM_PaperLimitsAt10kHz)->Unit(benchmark::kMillisecond)->Iterations(1);

// A velocity limit below one period's acceleration step (q̇_M = 0.003 < |q̈| δt = 0.004: u = 0
// is always admissible); it ran past 5 minutes before session 8.
void BM_VelocityBelowOneAccelerationStep(benchmark::State& state) {
  ProveAll(state, {{-1.0, 1.0, 0.003, 2.0}}, 0.002, {0.0});
}
BENCHMARK(BM_VelocityBelowOneAccelerationStep)->Unit(benchmark::kMillisecond)->Iterations(1);

// Certified only with the exact decisions (reachability/internal/exact_decision.h).
void BM_ShiftedBrakingBoundExact(benchmark::State& state) {
  ProveAll(state, {{-1.0, 1.0, 1.5, 2.0}}, 0.002, {0.0}, false, true);
}
BENCHMARK(BM_ShiftedBrakingBoundExact)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
