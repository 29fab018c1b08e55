// A MoveIt / ros2_control joint_limits.yaml read on its own, for tools that write case files
// (`ccert init --joint-limits`): which limits the file gives each joint. A case file reads the
// same file through `limits: {from: FILE}` (constraints/case_file.h). Depends on model/ only.
#pragma once

#include <string>
#include <vector>

#include "constraints/estate_schema.h"
#include "model/diagnostics.h"

namespace ccert::constraints {

/// The limits the file gives one joint: has_* tells which (has_X_limits: true in the file).
/// A continuous joint's "no position limit" is not expressible in such a file.
struct RosJointLimits {
  std::string name;
  JointParameters limits;
  model::SourceLocation where;  // the joint's name in the file
};

/// Reads a joint_limits.yaml (`joint_limits: {NAME: {has_velocity_limits, max_velocity, …}}`,
/// possibly under `robot_description_planning:`) with the same rules and located diagnostics
/// as `limits.from` (cases/README.md); joints in file order. A file that cannot be read is an
/// error naming the reason (errno text).
model::LoadResult<std::vector<RosJointLimits>> LoadRosJointLimits(const std::string& path);

}  // namespace ccert::constraints
