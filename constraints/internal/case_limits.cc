// `limits:` of a case file: position, velocity, acceleration and jerk bounds, for all
// joints at once or per joint, numbers, from_urdf, from_urdf_soft, or from a joint_limits.yaml
// (`limits.from`) with the case file's entries overriding it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "constraints/internal/case_loader.h"
#include "constraints/internal/joint_limits_file.h"

namespace ccert::constraints::internal {

using model::JoinNames;
using model::Quoted;

std::optional<Bound> CaseLoader::DescriptionBound(LimitKind kind, const model::Joint& joint) const {
  const model::JointLimits& d = joint.limits;
  if (kind == LimitKind::kPosition && d.has_position) return Bound{d.lower, d.upper};
  if (kind == LimitKind::kPosition && joint.type == model::JointType::kContinuous) {
    return Bound{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                 /*unlimited=*/true};
  }
  if (kind == LimitKind::kVelocity && d.has_velocity && d.velocity > 0.0) {
    return Bound{-d.velocity, d.velocity};
  }
  return std::nullopt;
}

void CaseLoader::WarnUnlimited(const Value& at, const std::string& joint) const {
  source_.Warning(at.mark, at.path + ": joint " + Quoted(joint) +
                               " is continuous: the robot description gives it no position "
                               "limit, so it has none here (ccert does not invent one; "
                               "q_min/q_max, F_P and f_P cannot be used on it: give "
                               "limits.position {min, max} for it to bound it)");
}

std::optional<Bound> CaseLoader::ReadBound(const Value& value, LimitKind kind,
                                           const model::Joint& joint_model) {
  const std::string what = LimitInfo(kind).key;
  const char* unit = LimitInfo(kind).unit;
  const std::string& joint = joint_model.name;
  const model::JointLimits* description = &joint_model.limits;
  if (value.node.IsScalar() && value.node.Tag() == "?" && value.node.Scalar() == "from_urdf_soft") {
    if (kind != LimitKind::kPosition) {
      Error(value, value.path +
                       ": from_urdf_soft is only for position limits (the soft limits "
                       "of a URDF <safety_controller>)");
      return std::nullopt;
    }
    if (!description->has_safety_controller || !description->has_soft_lower ||
        !description->has_soft_upper) {
      Error(value, value.path + ": from_urdf_soft, but the robot description gives joint " +
                       Quoted(joint) +
                       (description->has_safety_controller
                            ? " a <safety_controller> without soft_lower_limit and "
                              "soft_upper_limit"
                            : " no <safety_controller> soft limits"));
      return std::nullopt;
    }
    if (description->soft_lower >= description->soft_upper) {
      const model::SourceLocation& at = description->safety_where;
      Error(value, value.path + ": from_urdf_soft, but joint " + Quoted(joint) +
                       "'s <safety_controller> (" + at.file + ":" + std::to_string(at.line) +
                       ") has soft_lower_limit " + model::FormatShortest(description->soft_lower) +
                       " >= soft_upper_limit " + model::FormatShortest(description->soft_upper));
      return std::nullopt;
    }
    return Bound{description->soft_lower, description->soft_upper, false, /*soft=*/true};
  }
  if (value.node.IsScalar() && value.node.Tag() == "?" && value.node.Scalar() == "from_urdf") {
    if (kind == LimitKind::kVelocity && description->has_velocity && description->velocity <= 0.0) {
      Error(value, value.path + ": the robot description gives joint " + Quoted(joint) +
                       " a velocity limit of " + model::FormatShortest(description->velocity) +
                       "; it must be > 0");
      return std::nullopt;
    }
    if (kind == LimitKind::kPosition || kind == LimitKind::kVelocity) {
      if (std::optional<Bound> bound = DescriptionBound(kind, joint_model)) {
        if (bound->unlimited) WarnUnlimited(value, joint);
        return bound;
      }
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
      return Bound{*min, *max, false, false, /*written=*/true};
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
    return Bound{*min, *max, false, false, /*written=*/true};
  }
  if (kind == LimitKind::kPosition) {
    Error(value, value.path + " must be {min, max} " + unit +
                     ", from_urdf or from_urdf_soft, got " + internal::DescribeNode(value.node));
    return std::nullopt;
  }
  if (value.node.IsScalar() && value.node.Tag() == "?") {
    auto number = ReadNumber(source_, value);
    if (!number) return std::nullopt;
    if (*number <= 0.0) {
      Error(value, value.path + " must be > 0 " + unit + ", got " + model::FormatShortest(*number));
      return std::nullopt;
    }
    return Bound{-*number, *number, false, false, /*written=*/true};
  }
  Error(value, value.path + " must be a number (±value), {min, max}" +
                   std::string(kind == LimitKind::kVelocity ? " or from_urdf" : "") + " " + unit +
                   ", got " + internal::DescribeNode(value.node));
  return std::nullopt;
}

std::optional<std::vector<Bound>> CaseLoader::ReadLimitKind(const Value& value, LimitKind kind,
                                                            const model::RobotModel& robot,
                                                            const FileBounds* fallback) {
  auto joint_of = [&robot](int dof) -> const model::Joint& {
    return robot.joints()[static_cast<size_t>(robot.active_joints()[static_cast<size_t>(dof)])];
  };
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
      std::optional<Bound> bound = ReadBound(value, kind, joint_of(dof));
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
    std::optional<Bound> bound = ReadBound(entry, kind, joint_of(dof));
    if (!bound) {
      ok = false;
      continue;
    }
    out[static_cast<size_t>(dof)] = *bound;
    seen[static_cast<size_t>(dof)] = true;
  }
  if (!ok) return std::nullopt;
  std::vector<std::string> missing;
  for (int dof = 0; dof < n; ++dof) {
    const size_t i = static_cast<size_t>(dof);
    if (seen[i]) continue;
    if (fallback != nullptr && (*fallback)[i]) {
      out[i] = *(*fallback)[i];
      if (out[i].unlimited) WarnUnlimited(value, names[i]);
      continue;
    }
    missing.push_back(names[i]);
  }
  if (!missing.empty()) {
    Error(value, value.path + ": no " + LimitInfo(kind).key + " limit for joint" +
                     (missing.size() > 1 ? "s " : " ") + JoinNames(missing) +
                     (fallback != nullptr
                          ? " (neither this mapping nor the joint-limits file of limits.from "
                            "gives one)"
                          : " (a per-joint mapping must name every active joint)"));
    return std::nullopt;
  }
  return out;
}

namespace {

// The entry of `joint` in a per-joint mapping, or `entry` itself (one value for all joints).
Value JointEntry(const Value& entry, const std::string& joint) {
  if (entry.node.IsMap()) {
    for (auto it = entry.node.begin(); it != entry.node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == joint && it->second.IsDefined() &&
          !it->second.IsNull()) {
        return Value{it->second, entry.path + "." + joint, it->second.Mark()};
      }
    }
  }
  return entry;
}

std::string ThreeDigits(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

constexpr double kDegreesPerRadian = 57.29577951308232;

}  // namespace

void CaseLoader::CheckPlausible(const Value& entry, LimitKind kind, const model::RobotModel& robot,
                                const std::vector<Bound>& bounds) const {
  if (kind != LimitKind::kPosition && kind != LimitKind::kVelocity) return;
  const char* unit = LimitInfo(kind).unit;
  for (int dof = 0; dof < robot.num_dofs(); ++dof) {
    const Bound& b = bounds[static_cast<size_t>(dof)];
    if (!b.written) continue;
    const model::Joint& joint =
        robot.joints()[static_cast<size_t>(robot.active_joints()[static_cast<size_t>(dof)])];
    const Value at = JointEntry(entry, joint.name);
    const bool position = kind == LimitKind::kPosition;
    const double width = b.max - b.min;
    if (position && joint.type == model::JointType::kRevolute &&
        width > 2.0 * std::numbers::pi + 1e-9) {
      source_.Warning(at.mark,
                      at.path + ": joint " + Quoted(joint.name) + " is revolute, and [" +
                          model::FormatShortest(b.min) + ", " + model::FormatShortest(b.max) +
                          "] spans " + ThreeDigits(width) + " [rad], more than a full turn (2π)" +
                          (width > 20.0 * std::numbers::pi ? "; degrees? the unit is [rad]" : ""));
    }
    const std::optional<Bound> d = DescriptionBound(kind, joint);
    if (!d || d->unlimited) continue;
    const double mine = position ? width : std::max(std::abs(b.min), std::abs(b.max));
    const double theirs = position ? d->max - d->min : d->max;
    if (!(theirs > 0.0)) continue;
    const double ratio = mine / theirs;
    // Only above: a limit far below the robot's is a deliberate, sound choice (case 12 runs
    // its arm at a crawl); one far above it claims what the robot cannot do, and degrees
    // written for radians make it 57.3 times larger.
    if (ratio <= 10.0) continue;
    const bool degrees = std::abs(ratio / kDegreesPerRadian - 1.0) < 0.1;
    source_.Warning(
        at.mark,
        at.path + ": joint " + Quoted(joint.name) + ": " +
            (position ? "the range " + ThreeDigits(mine) : ThreeDigits(mine)) + " " + unit +
            " is " + ThreeDigits(ratio) + " times the robot description's " + ThreeDigits(theirs) +
            (degrees ? "; degrees? the unit is " + std::string(unit) + " (" + ThreeDigits(mine) +
                           "° is " + ThreeDigits(mine / kDegreesPerRadian) + " rad)"
                     : ""));
  }
}

std::optional<std::array<CaseLoader::FileBounds, 4>> CaseLoader::ReadLimitsFile(const Value& from,
                                                                                Case* out) {
  std::optional<std::string> written = ReadString(source_, from);
  if (!written) return std::nullopt;
  const std::string path = Resolve(*written);
  if (!ReadFileBytes(path)) {
    Error(from, from.path + ": cannot read joint-limits file '" + *written + "' (looked for " +
                    path + ")");
    return std::nullopt;
  }
  std::optional<JointLimitsFile> file = ReadJointLimitsFile(path, path, source_.diagnostics());
  if (!file) return std::nullopt;
  out->joint_limits_file = path;
  const model::RobotModel& robot = out->robot;
  std::vector<std::string> movable;
  for (const model::Joint& joint : robot.joints())
    if (joint.type != model::JointType::kFixed) movable.push_back(joint.name);
  for (const FileJointLimits& joint : file->joints) {
    if (robot.FindJoint(joint.name) < 0) {
      source_.diagnostics()->Warning(joint.where,
                                     "joint_limits." + joint.name + ": " + Quoted(joint.name) +
                                         " is not a joint of robot " + Quoted(robot.name()) +
                                         "; its limits are not used (the movable joints are " +
                                         JoinNames(movable) + ")",
                                     model::LineOfText(file->text, joint.where.line));
    }
  }
  std::array<FileBounds, 4> bounds;
  const int n = robot.num_dofs();
  for (int k = 0; k < 4; ++k) {
    const LimitKind kind = static_cast<LimitKind>(k);
    bounds[static_cast<size_t>(k)].resize(static_cast<size_t>(n));
    for (int dof = 0; dof < n; ++dof) {
      const model::Joint& joint =
          robot.joints()[static_cast<size_t>(robot.active_joints()[static_cast<size_t>(dof)])];
      std::optional<Bound>& bound = bounds[static_cast<size_t>(k)][static_cast<size_t>(dof)];
      for (const FileJointLimits& entry : file->joints)
        if (entry.name == joint.name) bound = entry.bounds[static_cast<size_t>(k)];
      if (!bound && (kind == LimitKind::kPosition || kind == LimitKind::kVelocity)) {
        bound = DescriptionBound(kind, joint);
      }
    }
  }
  return bounds;
}

bool CaseLoader::ReadLimits(const Value& value, Case* out) {
  const MapReader map(source_, value, {"from", "position", "velocity", "acceleration", "jerk"});
  if (!map.ok()) return false;
  const int n = out->robot.num_dofs();
  std::vector<JointParameters>& limits = out->schema.joint_limits;
  limits.assign(static_cast<size_t>(n), JointParameters());
  bool ok = true;
  const std::optional<Value> from = map.Optional("from");
  std::optional<std::array<FileBounds, 4>> file;
  if (from) {
    file = ReadLimitsFile(*from, out);
    ok = file.has_value();
  }
  std::vector<bool> soft(static_cast<size_t>(n), false);
  std::optional<Value> position_entry;
  for (LimitKind kind :
       {LimitKind::kPosition, LimitKind::kVelocity, LimitKind::kAcceleration, LimitKind::kJerk}) {
    const LimitKindInfo& info = LimitInfo(kind);
    const char* key = info.key;
    const FileBounds* fallback = file ? &(*file)[static_cast<size_t>(kind)] : nullptr;
    std::optional<Value> entry =
        kind == LimitKind::kJerk || from ? map.Optional(key) : map.Required(key);
    if (kind == LimitKind::kPosition) position_entry = entry;
    std::optional<std::vector<Bound>> bounds;
    if (entry) {
      bounds = ReadLimitKind(*entry, kind, out->robot, fallback);
    } else if (!from) {
      ok = ok && kind == LimitKind::kJerk;
      continue;
    } else if (fallback == nullptr) {
      continue;  // the file did not read: reported
    } else {
      // Every active joint from the file (or the description): all of them, or an error;
      // the optional jerk only when the file gives it for every active joint.
      std::vector<std::string> missing, given;
      bounds.emplace();
      for (int dof = 0; dof < n; ++dof) {
        const std::optional<Bound>& b = (*fallback)[static_cast<size_t>(dof)];
        (b ? given : missing).push_back(out->robot.dof_name(dof));
        bounds->push_back(b.value_or(Bound{}));
        if (b && b->unlimited) WarnUnlimited(*from, out->robot.dof_name(dof));
      }
      if (kind == LimitKind::kJerk && !missing.empty()) {
        if (!given.empty()) {
          source_.Warning(from->mark, from->path + ": the jerk limits of " +
                                          out->joint_limits_file + " are not used: joint" +
                                          (missing.size() > 1 ? "s " : " ") + JoinNames(missing) +
                                          (missing.size() > 1 ? " have" : " has") +
                                          " none (give limits.jerk for every active joint)");
        }
        continue;
      }
      if (!missing.empty()) {
        Error(*from, from->path + ": no " + key + " limit for joint" +
                         (missing.size() > 1 ? "s " : " ") + JoinNames(missing) + ": " +
                         out->joint_limits_file + " gives none (has_" + key +
                         "_limits is not true, or the joint is not in the file)" +
                         (kind == LimitKind::kAcceleration ? std::string()
                                                           : " and neither does the robot "
                                                             "description") +
                         "; give limits." + key + " in the case file");
        ok = false;
        continue;
      }
    }
    if (!bounds) {
      ok = false;
      continue;
    }
    if (entry) CheckPlausible(*entry, kind, out->robot, *bounds);
    for (int dof = 0; dof < n; ++dof) {
      const Bound& b = (*bounds)[static_cast<size_t>(dof)];
      JointParameters& p = limits[static_cast<size_t>(dof)];
      p.*info.min = b.min;
      p.*info.max = b.max;
      p.*info.has = !b.unlimited;
      if (kind == LimitKind::kPosition) soft[static_cast<size_t>(dof)] = b.soft;
    }
  }
  // Soft limits of a <safety_controller> the case does not use: said, never dropped silently.
  std::vector<std::string> unused_soft;
  for (int dof = 0; dof < n; ++dof) {
    const model::JointLimits& d = out->robot.dof_limits(dof);
    if (d.has_safety_controller && !soft[static_cast<size_t>(dof)]) {
      unused_soft.push_back(out->robot.dof_name(dof));
    }
  }
  if (ok && !unused_soft.empty()) {
    const Value& at = position_entry ? *position_entry : *from;
    source_.diagnostics()->Note(
        source_.Where(at.mark),
        "joint" + std::string(unused_soft.size() > 1 ? "s " : " ") + JoinNames(unused_soft) +
            (unused_soft.size() > 1 ? " have" : " has") +
            " a <safety_controller> in the robot description whose soft limits this case does "
            "not use (write position: from_urdf_soft to use them)",
        model::LineOfText(source_.text(), source_.Where(at.mark).line));
  }
  return ok;
}

}  // namespace ccert::constraints::internal
