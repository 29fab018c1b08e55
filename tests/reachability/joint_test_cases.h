// One-joint constraint sets of the paper's case study 2 (and variants) compiled straight from
// ConstraintSpecs, shared by the joint-compatibility tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "constraints/constraint_set.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability::testing {

struct JointLimits {
  double q_min = -1.0, q_max = 1.0;            // [rad]
  double qd_min = -1.5, qd_max = 1.5;          // [rad/s]
  double qdd_min = -2.0, qdd_max = 2.0;        // [rad/s²]
  double qddd_min = -100.0, qddd_max = 100.0;  // [rad/s³]
  double dt = 0.002;                           // [s]
};

inline constraints::EStateSchema OneJointSchema(const JointLimits& l) {
  constraints::EStateSchema s;
  s.joint_names = {"j0"};
  constraints::JointParameters p;
  p.q_min = l.q_min, p.q_max = l.q_max, p.qd_min = l.qd_min, p.qd_max = l.qd_max;
  p.qdd_min = l.qdd_min, p.qdd_max = l.qdd_max, p.qddd_min = l.qddd_min, p.qddd_max = l.qddd_max;
  p.has_position = p.has_velocity = p.has_acceleration = p.has_jerk = true;
  s.joint_limits = {p};
  s.dt = l.dt;
  return s;
}

// The initial set of a joint at rest at q = 0.
inline JointInitialBox RestAtZero() {
  JointInitialBox b;
  b.box = {Interval(0.0), Interval(0.0), Interval(0.0)};
  return b;
}

inline constraints::ConstraintSpec Builtin(const std::string& name) {
  constraints::ConstraintSpec spec;
  spec.name = name;
  spec.builtin = name;
  spec.for_each = constraints::ForEach::kJoint;
  spec.where = {"test.yaml", 1, 1};
  return spec;
}

inline constraints::ConstraintSpec UserRow(const std::string& name, const std::string& text) {
  constraints::ConstraintSpec spec;
  spec.name = name;
  spec.expression.text = text;
  spec.expression.where = {"test.yaml", 2, 12};
  spec.expression.source_line = "    expression: \"" + text + "\"";
  spec.for_each = constraints::ForEach::kJoint;
  spec.where = {"test.yaml", 2, 5};
  return spec;
}

inline constraints::ConstraintSet Compile(const constraints::EStateSchema& schema,
                                          const std::vector<constraints::ConstraintSpec>& specs) {
  auto result = constraints::CompileConstraints(schema, specs, {});
  if (!result.ok()) throw std::runtime_error(result.diagnostics.Format());
  return std::move(*result.value);
}

}  // namespace ccert::reachability::testing
