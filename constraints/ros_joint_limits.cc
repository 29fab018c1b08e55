#include "constraints/ros_joint_limits.h"

#include <optional>

#include "constraints/internal/case_loader.h"
#include "constraints/internal/joint_limits_file.h"
#include "model/text_file.h"

namespace ccert::constraints {

model::LoadResult<std::vector<RosJointLimits>> LoadRosJointLimits(const std::string& path) {
  model::LoadResult<std::vector<RosJointLimits>> result;
  std::string why;
  if (!model::ReadTextFile(path, &why)) {
    result.diagnostics.Error({path, 0, 0}, "cannot read the joint-limits file: " + why);
    return result;
  }
  const std::optional<internal::JointLimitsFile> file =
      internal::ReadJointLimitsFile(path, path, &result.diagnostics);
  if (!file) {
    if (!result.diagnostics.has_errors())
      result.diagnostics.Error({path, 0, 0}, "cannot read the joint-limits file");
    return result;
  }
  std::vector<RosJointLimits> joints;
  for (const internal::FileJointLimits& j : file->joints) {
    RosJointLimits out;
    out.name = j.name;
    out.where = j.where;
    for (const internal::LimitKind kind :
         {internal::LimitKind::kPosition, internal::LimitKind::kVelocity,
          internal::LimitKind::kAcceleration, internal::LimitKind::kJerk}) {
      const std::optional<internal::Bound>& bound = j.bounds[static_cast<int>(kind)];
      if (!bound || bound->unlimited) continue;
      const internal::LimitKindInfo& info = internal::LimitInfo(kind);
      out.limits.*info.min = bound->min;
      out.limits.*info.max = bound->max;
      out.limits.*info.has = true;
    }
    joints.push_back(std::move(out));
  }
  result.value = std::move(joints);
  return result;
}

}  // namespace ccert::constraints
