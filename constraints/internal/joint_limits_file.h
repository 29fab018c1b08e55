// A MoveIt / ros2_control joint_limits.yaml (`joint_limits: {NAME: {has_velocity_limits,
// max_velocity, …}}`, possibly under `robot_description_planning:`), read for `limits.from`
// of a case file. Private to constraints/; diagnostics cite the joint-limits file.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "constraints/internal/case_loader.h"
#include "model/diagnostics.h"

namespace ccert::constraints::internal {

// The limits one joint of the file gives, by LimitKind (nullopt: none, i.e. has_X_limits is
// false or absent).
struct FileJointLimits {
  std::string name;
  std::array<std::optional<Bound>, 4> bounds;
  model::SourceLocation where;  // the joint's name in the file
};

struct JointLimitsFile {
  std::string path;  // as opened
  std::string text;  // the bytes read (hashed with the case)
  std::vector<FileJointLimits> joints;
};

// Reads the file at `path` (`shown` names it in diagnostics). Every problem is a diagnostic
// in `diagnostics` located in the file (unknown keys, wrong types, a has_X_limits: true
// without its value, a limit <= 0, min_position >= max_position); warnings for values that
// are not used (a max_X without has_X_limits: true, a deceleration limit). nullopt when
// there was an error.
std::optional<JointLimitsFile> ReadJointLimitsFile(const std::string& path,
                                                   const std::string& shown,
                                                   model::Diagnostics* diagnostics);

}  // namespace ccert::constraints::internal
