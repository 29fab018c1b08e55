// MoveIt / ros2_control joint_limits.yaml: the keys of joint_limits_interface
// (has_position_limits, min_position, max_position, has_velocity_limits, max_velocity,
// has_acceleration_limits, max_acceleration, has_jerk_limits, max_jerk, and the ones ccert
// does not use: effort, deceleration, soft limits, angle_wraparound).
#include "constraints/internal/joint_limits_file.h"

#include "constraints/internal/yaml_reader.h"

namespace ccert::constraints::internal {
namespace {

using model::FormatShortest;
using model::Quoted;

class FileReader {
 public:
  explicit FileReader(const YamlSource& source) : source_(source) {}

  bool ReadTop(const Value& value, JointLimitsFile* out);

 private:
  std::optional<FileJointLimits> ReadJoint(const std::string& name, const Value& value);
  // One limit kind of a joint: `has_key` true needs `max_key` (and `min_key` for position).
  bool ReadKind(const MapReader& map, LimitKind kind, const char* has_key, const char* min_key,
                const char* max_key, std::optional<Bound>* out);

  const YamlSource& source_;
};

bool FileReader::ReadTop(const Value& value, JointLimitsFile* out) {
  if (value.node.IsMap() && value.node["robot_description_planning"].IsDefined()) {
    const MapReader outer(source_, value, {"robot_description_planning"});
    if (!outer.ok()) return false;
    std::optional<Value> inner = outer.Required("robot_description_planning");
    return inner && ReadTop(*inner, out);
  }
  // Tolerated beside joint_limits: MoveIt's scaling factors and Pilz's cartesian_limits,
  // which are not limits of joints.
  const MapReader map(source_, value,
                      {"joint_limits", "default_velocity_scaling_factor",
                       "default_acceleration_scaling_factor", "cartesian_limits"});
  if (!map.ok()) return false;
  std::optional<Value> joints = map.Required("joint_limits");
  if (!joints) return false;
  bool ok = joints->node.IsMap();
  for (const auto& [name, entry] : ReadNamedEntries(source_, *joints)) {
    std::optional<FileJointLimits> joint = ReadJoint(name, entry);
    if (!joint) {
      ok = false;
      continue;
    }
    for (auto it = joints->node.begin(); it != joints->node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == name) {
        joint->where = source_.Where(it->first.Mark());
      }
    }
    out->joints.push_back(std::move(*joint));
  }
  return ok;
}

std::optional<FileJointLimits> FileReader::ReadJoint(const std::string& name, const Value& value) {
  const MapReader map(
      source_, value,
      {"has_position_limits", "min_position", "max_position", "has_velocity_limits", "max_velocity",
       "has_acceleration_limits", "max_acceleration", "has_deceleration_limits", "max_deceleration",
       "has_jerk_limits", "max_jerk", "has_effort_limits", "max_effort", "angle_wraparound",
       "has_soft_limits", "k_position", "k_velocity", "soft_lower_limit", "soft_upper_limit"});
  if (!map.ok()) return std::nullopt;
  FileJointLimits out;
  out.name = name;
  bool ok = true;
  ok = ReadKind(map, LimitKind::kPosition, "has_position_limits", "min_position", "max_position",
                &out.bounds[0]) &&
       ok;
  ok = ReadKind(map, LimitKind::kVelocity, "has_velocity_limits", nullptr, "max_velocity",
                &out.bounds[1]) &&
       ok;
  ok = ReadKind(map, LimitKind::kAcceleration, "has_acceleration_limits", nullptr,
                "max_acceleration", &out.bounds[2]) &&
       ok;
  ok =
      ReadKind(map, LimitKind::kJerk, "has_jerk_limits", nullptr, "max_jerk", &out.bounds[3]) && ok;
  // Read for their types only: ccert has no effort limits, and its acceleration limits hold
  // whether the joint speeds up or slows down.
  for (const char* key :
       {"has_effort_limits", "has_deceleration_limits", "has_soft_limits", "angle_wraparound"}) {
    if (auto v = map.Optional(key)) ok = ReadBool(source_, *v).has_value() && ok;
  }
  for (const char* key : {"max_effort", "max_deceleration", "k_position", "k_velocity",
                          "soft_lower_limit", "soft_upper_limit"}) {
    if (auto v = map.Optional(key)) ok = ReadNumber(source_, *v).has_value() && ok;
  }
  if (auto has = map.Optional("has_deceleration_limits")) {
    if (ReadBool(source_, *has).value_or(false)) {
      source_.Warning(has->mark, has->path +
                                     ": ccert does not model a separate deceleration limit; "
                                     "the acceleration limit is used both ways (give "
                                     "limits.acceleration in the case file to use a smaller "
                                     "one)");
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

bool FileReader::ReadKind(const MapReader& map, LimitKind kind, const char* has_key,
                          const char* min_key, const char* max_key, std::optional<Bound>* out) {
  const char* unit = LimitInfo(kind).unit;
  std::optional<Value> has = map.Optional(has_key);
  std::optional<Value> min = min_key == nullptr ? std::nullopt : map.Optional(min_key);
  std::optional<Value> max = map.Optional(max_key);
  bool enabled = false;
  if (has) {
    std::optional<bool> flag = ReadBool(source_, *has);
    if (!flag) return false;
    enabled = *flag;
  }
  if (!enabled) {
    // has_X_limits: false means no such limit; a value without has_X_limits at all is a
    // likely mistake, said rather than dropped silently.
    if (!has) {
      for (const std::optional<Value>& v : {min, max}) {
        if (v) {
          source_.Warning(v->mark, v->path + " is not used: " + map.self().path + " has no '" +
                                       has_key + ": true'");
        }
      }
    }
    return true;
  }
  bool ok = true;
  for (const auto& [key, v] : {std::pair{min_key, min}, std::pair{max_key, max}}) {
    if (key != nullptr && !v) {
      source_.Error(has->mark,
                    map.self().path + ": " + has_key + " is true but " + key + " is missing");
      ok = false;
    }
  }
  if (!ok) return false;
  if (kind == LimitKind::kPosition) {
    double lo = 0.0;
    double hi = 0.0;
    const bool lo_ok = ReadNumberTo(source_, min, &lo);
    const bool hi_ok = ReadNumberTo(source_, max, &hi);
    if (!lo_ok || !hi_ok) return false;
    if (lo >= hi) {
      source_.Error(min->mark, map.self().path + ": min_position must be < max_position " + unit +
                                   ", got " + FormatShortest(lo) + " and " + FormatShortest(hi));
      return false;
    }
    *out = Bound{lo, hi};
    return true;
  }
  std::optional<double> value = ReadNumber(source_, *max);
  if (!value) return false;
  if (*value <= 0.0) {
    source_.Error(max->mark,
                  max->path + " must be > 0 " + unit + ", got " + FormatShortest(*value));
    return false;
  }
  *out = Bound{-*value, *value};
  return true;
}

}  // namespace

std::optional<JointLimitsFile> ReadJointLimitsFile(const std::string& path,
                                                   const std::string& shown,
                                                   model::Diagnostics* diagnostics) {
  std::optional<std::string> text = ReadFileBytes(path);
  if (!text) return std::nullopt;  // the caller reports it where the file is named
  JointLimitsFile out;
  out.path = path;
  out.text = *text;
  if (const auto [line, column] = model::FirstInvalidUtf8(*text); line > 0) {
    diagnostics->Error({shown, line, column}, "the joint-limits file is not valid UTF-8 here");
    return std::nullopt;
  }
  const int errors_before = diagnostics->error_count();
  YamlSource source(*text, shown, diagnostics);
  source.set_root_name("the joint-limits file");
  std::optional<YAML::Node> root = source.Parse();
  if (!root) return std::nullopt;
  FileReader reader(source);
  const Value value{*root, "", root->Mark()};
  if (!root->IsMap()) {
    source.Error(root->Mark(), "a joint-limits file must be a mapping with key joint_limits, got " +
                                   DescribeNode(*root));
    return std::nullopt;
  }
  if (!reader.ReadTop(value, &out) || diagnostics->error_count() > errors_before) {
    return std::nullopt;
  }
  return out;
}

}  // namespace ccert::constraints::internal
