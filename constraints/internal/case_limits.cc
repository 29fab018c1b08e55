// `limits:` of a case file: position, velocity, acceleration and jerk bounds, for all
// joints at once or per joint, numbers or from_urdf.
#include "constraints/internal/case_loader.h"

namespace ccert::constraints::internal {

using model::JoinNames;
using model::Quoted;

std::optional<Bound> CaseLoader::ReadBound(const Value& value, LimitKind kind,
                                           const std::string& joint,
                                           const model::JointLimits* description) {
  const std::string what = LimitInfo(kind).key;
  const char* unit = LimitInfo(kind).unit;
  if (value.node.IsScalar() && value.node.Tag() == "?" && value.node.Scalar() == "from_urdf") {
    if (kind == LimitKind::kPosition && description->has_position) {
      return Bound{description->lower, description->upper};
    }
    if (kind == LimitKind::kVelocity && description->has_velocity) {
      if (description->velocity <= 0.0) {
        Error(value, value.path + ": the robot description gives joint " + Quoted(joint) +
                         " a velocity limit of " + model::FormatShortest(description->velocity) +
                         "; it must be > 0");
        return std::nullopt;
      }
      return Bound{-description->velocity, description->velocity};
    }
    if (kind == LimitKind::kPosition || kind == LimitKind::kVelocity) {
      Error(value, value.path + ": from_urdf, but the robot description gives joint " +
                       Quoted(joint) + " no " + what + " limit");
    } else {
      Error(value, value.path +
                       ": from_urdf is only for position and velocity limits (a "
                       "robot description has no " +
                       what + " limits)");
    }
    return std::nullopt;
  }
  if (value.node.IsMap()) {
    const MapReader map(source_, value, {"min", "max"});
    std::optional<Value> min_value = map.Required("min");
    std::optional<Value> max_value = map.Required("max");
    double min_number = 0.0;
    double max_number = 0.0;
    const bool min_ok = internal::ReadNumberTo(source_, min_value, &min_number);
    const bool max_ok = internal::ReadNumberTo(source_, max_value, &max_number);
    if (!min_ok || !max_ok) return std::nullopt;
    const double* min = &min_number;
    const double* max = &max_number;
    if (kind == LimitKind::kPosition) {
      if (*min >= *max) {
        Error(*min_value, value.path + ": min must be < max " + unit + ", got min " +
                              model::FormatShortest(*min) + " and max " +
                              model::FormatShortest(*max));
        return std::nullopt;
      }
      return Bound{*min, *max};
    }
    bool ok = true;
    if (*min >= 0.0) {
      Error(*min_value,
            min_value->path + " must be < 0 " + unit + ", got " + model::FormatShortest(*min));
      ok = false;
    }
    if (*max <= 0.0) {
      Error(*max_value,
            max_value->path + " must be > 0 " + unit + ", got " + model::FormatShortest(*max));
      ok = false;
    }
    if (!ok) return std::nullopt;
    return Bound{*min, *max};
  }
  if (kind == LimitKind::kPosition) {
    Error(value, value.path + " must be {min, max} " + unit + " or from_urdf, got " +
                     internal::DescribeNode(value.node));
    return std::nullopt;
  }
  if (value.node.IsScalar() && value.node.Tag() == "?") {
    auto number = ReadNumber(source_, value);
    if (!number) return std::nullopt;
    if (*number <= 0.0) {
      Error(value, value.path + " must be > 0 " + unit + ", got " + model::FormatShortest(*number));
      return std::nullopt;
    }
    return Bound{-*number, *number};
  }
  Error(value, value.path + " must be a number (±value), {min, max}" +
                   std::string(kind == LimitKind::kVelocity ? " or from_urdf" : "") + " " + unit +
                   ", got " + internal::DescribeNode(value.node));
  return std::nullopt;
}

std::optional<std::vector<Bound>> CaseLoader::ReadLimitKind(const Value& value, LimitKind kind,
                                                            const model::RobotModel& robot) {
  const int n = robot.num_dofs();
  std::vector<Bound> out(static_cast<size_t>(n));
  // A mapping whose keys are not min/max gives the limits per joint.
  bool per_joint = value.node.IsMap();
  if (per_joint) {
    for (auto it = value.node.begin(); it != value.node.end(); ++it) {
      if (it->first.IsScalar() && (it->first.Scalar() == "min" || it->first.Scalar() == "max")) {
        per_joint = false;
      }
    }
  }
  if (!per_joint) {
    for (int dof = 0; dof < n; ++dof) {
      std::optional<Bound> bound =
          ReadBound(value, kind, robot.dof_name(dof), &robot.dof_limits(dof));
      if (!bound) return std::nullopt;  // one message for all joints is enough
      out[static_cast<size_t>(dof)] = *bound;
    }
    return out;
  }
  std::vector<bool> seen(static_cast<size_t>(n), false);
  bool ok = true;
  std::vector<std::string> names;
  for (int dof = 0; dof < n; ++dof) names.push_back(robot.dof_name(dof));
  for (const auto& [name, entry] : internal::ReadNamedEntries(source_, value)) {
    int dof = -1;
    for (int i = 0; i < n; ++i)
      if (names[static_cast<size_t>(i)] == name) dof = i;
    if (dof < 0) {
      YAML::Mark key_mark = entry.mark;
      for (auto it = value.node.begin(); it != value.node.end(); ++it) {
        if (it->first.IsScalar() && it->first.Scalar() == name) {
          key_mark = it->first.Mark();
          break;
        }
      }
      source_.Error(key_mark, value.path + ": unknown joint " + Quoted(name) +
                                  "; the active joints are " + JoinNames(names));
      ok = false;
      continue;
    }
    std::optional<Bound> bound = ReadBound(entry, kind, name, &robot.dof_limits(dof));
    if (!bound) {
      ok = false;
      continue;
    }
    out[static_cast<size_t>(dof)] = *bound;
    seen[static_cast<size_t>(dof)] = true;
  }
  if (!ok) return std::nullopt;
  std::vector<std::string> missing;
  for (int dof = 0; dof < n; ++dof)
    if (!seen[static_cast<size_t>(dof)]) missing.push_back(names[static_cast<size_t>(dof)]);
  if (!missing.empty()) {
    Error(value, value.path + ": no " + LimitInfo(kind).key + " limit for joint" +
                     (missing.size() > 1 ? "s " : " ") + JoinNames(missing) +
                     " (a per-joint mapping must name every active joint)");
    return std::nullopt;
  }
  return out;
}

bool CaseLoader::ReadLimits(const Value& value, Case* out) {
  const MapReader map(source_, value, {"position", "velocity", "acceleration", "jerk"});
  if (!map.ok()) return false;
  const int n = out->robot.num_dofs();
  std::vector<JointParameters>& limits = out->schema.joint_limits;
  limits.assign(static_cast<size_t>(n), JointParameters());
  bool ok = true;
  for (LimitKind kind :
       {LimitKind::kPosition, LimitKind::kVelocity, LimitKind::kAcceleration, LimitKind::kJerk}) {
    const LimitKindInfo& info = LimitInfo(kind);
    const char* key = info.key;
    std::optional<Value> entry = kind == LimitKind::kJerk ? map.Optional(key) : map.Required(key);
    if (!entry) {
      ok = ok && kind == LimitKind::kJerk;
      continue;
    }
    std::optional<std::vector<Bound>> bounds = ReadLimitKind(*entry, kind, out->robot);
    if (!bounds) {
      ok = false;
      continue;
    }
    for (int dof = 0; dof < n; ++dof) {
      const Bound& b = (*bounds)[static_cast<size_t>(dof)];
      JointParameters& p = limits[static_cast<size_t>(dof)];
      p.*info.min = b.min;
      p.*info.max = b.max;
      p.*info.has = true;
    }
  }
  return ok;
}

}  // namespace ccert::constraints::internal
