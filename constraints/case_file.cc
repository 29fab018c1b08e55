#include "constraints/case_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "constraints/internal/yaml_reader.h"
#include "constraints/prelude.h"
#include "model/diagnostics.h"
#include "model/mesh_loader.h"

namespace ccert::constraints {

const char* ControlLevelName(ControlLevel level) {
  switch (level) {
    case ControlLevel::kVelocity:
      return "velocity";
  }
  return "velocity";
}

const char* ExecutionModelName(ExecutionModel model) {
  switch (model) {
    case ExecutionModel::kExact:
      return "exact";
    case ExecutionModel::kZohVelocity:
      return "zoh_velocity";
    case ExecutionModel::kLinearRamp:
      return "linear_ramp";
  }
  return "exact";
}

const char* AsbKindName(AsbKind kind) {
  switch (kind) {
    case AsbKind::kNone:
      return "none";
    case AsbKind::kMaxDeceleration:
      return "max_deceleration";
    case AsbKind::kMixable:
      return "mixable";
  }
  return "none";
}

bool InitialSet::IsPoint() const {
  return q_min == q_max && qd_min == qd_max && qdd_min == qdd_max;
}

std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t state) {
  for (const char c : bytes) {
    state ^= static_cast<std::uint64_t>(static_cast<unsigned char>(c));
    state *= 0x100000001b3ULL;
  }
  return state;
}

std::string FormatContentHash(std::uint64_t hash) {
  char buffer[17];
  static const char* kDigits = "0123456789abcdef";
  for (int i = 15; i >= 0; --i) {
    buffer[i] = kDigits[hash & 0xf];
    hash >>= 4;
  }
  buffer[16] = '\0';
  return buffer;
}

namespace {

using internal::MapReader;
using internal::ReadChoice;
using internal::ReadNumber;
using internal::ReadNumbers;
using internal::ReadSequence;
using internal::ReadString;
using internal::ReadStrings;
using internal::Value;
using internal::YamlSource;
using model::JoinNames;
using model::Quoted;
namespace fs = std::filesystem;

std::optional<std::string> ReadFileBytes(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return bytes.str();
}

std::string BuiltinNames(ConstraintKind kind) {
  std::string out;
  for (const Builtin& builtin : Builtins()) {
    if (builtin.kind != kind) continue;
    if (!out.empty()) out += ", ";
    out += builtin.name;
  }
  return out;
}

// True when the built-in reads jerk limits (F_J): they are optional in a case file.
bool ReadsJerkLimits(const Builtin& builtin) {
  for (const BuiltinInequality& inequality : builtin.inequalities)
    if (inequality.text.find("qddd_") != std::string_view::npos) return true;
  return false;
}

// Limits of one kind for one joint, as read.
struct Bound {
  double min = 0.0;
  double max = 0.0;
};

enum class LimitKind { kPosition, kVelocity, kAcceleration, kJerk };

const char* LimitKindName(LimitKind kind) {
  switch (kind) {
    case LimitKind::kPosition:
      return "position";
    case LimitKind::kVelocity:
      return "velocity";
    case LimitKind::kAcceleration:
      return "acceleration";
    case LimitKind::kJerk:
      return "jerk";
  }
  return "position";
}

class CaseLoader {
 public:
  CaseLoader(const YamlSource& source, fs::path base_dir)
      : source_(source), base_dir_(std::move(base_dir)) {}

  std::optional<Case> Load(const YAML::Node& root);

 private:
  void Error(const Value& value, const std::string& message) const {
    source_.Error(value.mark, message);
  }
  bool HasErrors() const { return source_.diagnostics()->has_errors(); }
  std::string Resolve(const std::string& relative) const {
    const fs::path path(relative);
    if (path.is_absolute()) return path.lexically_normal().string();
    return (base_dir_ / path).lexically_normal().string();
  }

  bool CheckVersion(const Value& root);
  std::optional<ControlSettings> ReadControl(const Value& value);
  bool ReadRobot(const Value& value, Case* out);
  std::optional<model::ChainSpec> ReadChain(const Value& value);
  std::optional<Eigen::Isometry3d> ReadPose(const Value& value);
  std::optional<model::CollisionElement> ReadShapeElement(const Value& value, bool obstacle);
  std::optional<Eigen::Vector3d> ReadVector3(const Value& value);
  bool ReadLimits(const Value& value, Case* out);
  std::optional<std::vector<Bound>> ReadLimitKind(const Value& value, LimitKind kind,
                                                  const model::RobotModel& robot);
  std::optional<Bound> ReadBound(const Value& value, LimitKind kind, const std::string& joint,
                                 const model::JointLimits* description);
  bool ReadEnvironment(const Value& value, Case* out);
  bool ReadParams(const Value& value, Case* out);
  void FillGeometry(Case* out);
  bool ReadConstraints(const Value& value, bool control, const Case& c,
                       std::vector<ConstraintSpec>* out);
  bool ReadInitial(const Value& value, Case* out);
  std::optional<AsbSettings> ReadAsb(const Value& value);
  std::optional<DamperParameters> ReadDamper(const Value& value);
  void Hash(Case* out);

  const YamlSource& source_;
  fs::path base_dir_;
  bool environment_ok_ = true;  // false: obstacles are missing, so are their pairs
  bool limits_ok_ = false;      // the limits were read (initial values are checked against them)
};

bool CaseLoader::CheckVersion(const Value& root) {
  if (!root.node.IsMap()) return true;  // reported by the root MapReader
  const YAML::Node version = root.node["ccert"];
  if (!version.IsDefined()) return true;  // reported as a missing key
  const Value value{version, "ccert", version.IsNull() ? root.mark : version.Mark()};
  if (version.IsScalar() && version.Tag() == "?" && version.Scalar() == "1") return true;
  Error(value, "ccert (the case-file format version) must be 1, got " +
                   internal::DescribeNode(version) + "; this ccert reads version 1 only");
  return false;
}

std::optional<Case> CaseLoader::Load(const YAML::Node& root) {
  const Value root_value{root, "the case file", YAML::Mark()};
  if (!root.IsMap()) {
    Error(root_value, "the case file must be a mapping starting with 'ccert: 1', got " +
                          internal::DescribeNode(root));
    return std::nullopt;
  }
  if (!CheckVersion(root_value)) return std::nullopt;
  const MapReader top(source_, Value{root, "", root.Mark()},
                      {"ccert", "name", "robot", "control", "limits", "environment", "params",
                       "estate_constraints", "control_constraints", "initial", "asb"});
  Case c;
  top.Required("ccert");
  if (auto name = top.Required("name")) {
    if (auto text = ReadString(source_, *name)) c.name = *text;
  }
  if (auto control = top.Required("control")) {
    if (auto settings = ReadControl(*control)) c.control = *settings;
  }
  c.schema.dt = c.control.dt;

  bool robot_ok = false;
  if (auto robot = top.Required("robot")) robot_ok = ReadRobot(*robot, &c);

  bool params_ok = true;
  if (auto params = top.Optional("params")) params_ok = ReadParams(*params, &c);
  if (auto environment = top.Optional("environment")) {
    environment_ok_ = ReadEnvironment(*environment, &c);
  }
  if (auto asb = top.Required("asb")) {
    if (auto settings = ReadAsb(*asb)) c.asb = *settings;
  }

  // What follows names joints and links: it can be checked only against a robot.
  std::optional<Value> limits = top.Required("limits");
  std::optional<Value> initial = top.Required("initial");
  std::optional<Value> estate = top.Required("estate_constraints");
  std::optional<Value> control_constraints = top.Required("control_constraints");
  if (!robot_ok) return std::nullopt;
  FillGeometry(&c);
  if (limits) limits_ok_ = ReadLimits(*limits, &c);
  if (initial) ReadInitial(*initial, &c);
  if (estate) ReadConstraints(*estate, /*control=*/false, c, &c.estate_constraints);
  if (control_constraints) {
    ReadConstraints(*control_constraints, /*control=*/true, c, &c.control_constraints);
  }
  // The constraints compile against the schema as soon as it is complete, so that their
  // errors come with the others; entries that failed to read are left out.
  if (!limits_ok_ || !environment_ok_ || !params_ok || !(c.control.dt > 0.0)) {
    return std::nullopt;
  }
  model::LoadResult<ConstraintSet> compiled =
      CompileConstraints(c.schema, c.control_constraints, c.estate_constraints);
  source_.diagnostics()->Append(compiled.diagnostics);
  if (!compiled.ok()) return std::nullopt;
  if (HasErrors()) return std::nullopt;
  c.constraints = std::move(*compiled.value);
  Hash(&c);
  return c;
}

std::optional<ControlSettings> CaseLoader::ReadControl(const Value& value) {
  const MapReader map(source_, value, {"level", "dt", "execution"});
  if (!map.ok()) return std::nullopt;
  ControlSettings out;
  out.where = source_.Where(value.mark);
  bool ok = true;
  if (auto level = map.Required("level")) {
    if (level->node.IsScalar() && level->node.Scalar() == "velocity") {
      out.level = ControlLevel::kVelocity;
    } else {
      Error(*level,
            "control.level must be velocity (u = q̇(k+1), the only kinematic level "
            "supported now), got " +
                internal::DescribeNode(level->node));
      ok = false;
    }
  } else {
    ok = false;
  }
  if (auto dt = map.Required("dt")) {
    if (auto number = ReadNumber(source_, *dt)) {
      if (*number <= 0.0) {
        Error(*dt, "control.dt must be > 0 [s], got " + model::FormatShortest(*number));
        ok = false;
      }
      out.dt = *number;
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (auto execution = map.Required("execution")) {
    if (auto choice = ReadChoice(source_, *execution, {"exact", "zoh_velocity", "linear_ramp"})) {
      out.execution = *choice == "exact"          ? ExecutionModel::kExact
                      : *choice == "zoh_velocity" ? ExecutionModel::kZohVelocity
                                                  : ExecutionModel::kLinearRamp;
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<Eigen::Vector3d> CaseLoader::ReadVector3(const Value& value) {
  auto numbers = ReadNumbers(source_, value, 3);
  if (!numbers) return std::nullopt;
  return Eigen::Vector3d((*numbers)[0], (*numbers)[1], (*numbers)[2]);
}

std::optional<Eigen::Isometry3d> CaseLoader::ReadPose(const Value& value) {
  const MapReader map(source_, value, {"xyz", "rpy"});
  if (!map.ok()) return std::nullopt;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  bool ok = true;
  if (auto v = map.Optional("xyz")) {
    auto read = ReadVector3(*v);
    ok = ok && read.has_value();
    if (read) xyz = *read;
  }
  if (auto v = map.Optional("rpy")) {
    auto read = ReadVector3(*v);
    ok = ok && read.has_value();
    if (read) rpy = *read;
  }
  if (!ok) return std::nullopt;
  // URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

std::optional<model::CollisionElement> CaseLoader::ReadShapeElement(const Value& value,
                                                                    bool obstacle) {
  const char* pose_key = obstacle ? "pose" : "origin";
  const MapReader map(source_, value,
                      {"name", "shape", "size", "radius", "length", "normal", "offset", "mesh",
                       "mesh_scale", pose_key});
  if (!map.ok()) return std::nullopt;
  model::CollisionElement out;
  out.where = source_.Where(value.mark);
  bool ok = true;
  if (obstacle) {
    if (auto name = map.Required("name")) {
      auto text = ReadString(source_, *name);
      ok = ok && text.has_value();
      if (text) out.name = *text;
    } else {
      ok = false;
    }
  } else if (auto name = map.Optional("name")) {
    auto text = ReadString(source_, *name);
    ok = ok && text.has_value();
    if (text) out.name = *text;
  }
  std::optional<Value> shape = map.Required("shape");
  if (!shape) return std::nullopt;
  auto kind =
      ReadChoice(source_, *shape, {"box", "sphere", "cylinder", "capsule", "half_space", "mesh"});
  if (!kind) return std::nullopt;
  // The dimensions each kind takes; the others are errors.
  std::vector<std::string_view> takes;
  if (*kind == "box") {
    out.shape.kind = model::ShapeKind::kBox;
    takes = {"size"};
  } else if (*kind == "sphere") {
    out.shape.kind = model::ShapeKind::kSphere;
    takes = {"radius"};
  } else if (*kind == "cylinder" || *kind == "capsule") {
    out.shape.kind = *kind == "cylinder" ? model::ShapeKind::kCylinder : model::ShapeKind::kCapsule;
    takes = {"radius", "length"};
  } else if (*kind == "half_space") {
    out.shape.kind = model::ShapeKind::kHalfSpace;
    takes = {"normal", "offset"};
  } else {
    out.shape.kind = model::ShapeKind::kMesh;
    takes = {"mesh"};
  }
  std::string takes_text;
  for (std::string_view key : takes)
    takes_text += (takes_text.empty() ? "" : ", ") + std::string(key);
  for (const auto& [key, entry] : map.entries()) {
    const bool dimension = key == "size" || key == "radius" || key == "length" || key == "normal" ||
                           key == "offset" || key == "mesh" || key == "mesh_scale";
    if (!dimension) continue;
    bool applies = false;
    for (std::string_view k : takes) applies = applies || k == key;
    if (key == "mesh_scale" && *kind == "mesh") applies = true;
    if (!applies) {
      Error(entry, value.path + ": '" + key + "' does not apply to a " + *kind + " (it takes " +
                       takes_text + ")");
      ok = false;
    }
  }
  auto positive = [&](std::string_view key, double* target, bool allow_zero) {
    std::optional<Value> v = map.Required(key);
    if (!v) return false;
    auto number = ReadNumber(source_, *v);
    if (!number) return false;
    if (allow_zero ? *number < 0.0 : *number <= 0.0) {
      Error(*v, v->path + " must be " + (allow_zero ? ">= 0" : "> 0") + " [m], got " +
                    model::FormatShortest(*number));
      return false;
    }
    *target = *number;
    return true;
  };
  switch (out.shape.kind) {
    case model::ShapeKind::kBox:
      if (auto v = map.Required("size")) {
        auto size = ReadVector3(*v);
        if (!size) {
          ok = false;
        } else if ((size->array() <= 0.0).any()) {
          Error(*v, v->path + " must be > 0 in every axis [m], got [" +
                        model::FormatShortest(size->x()) + ", " + model::FormatShortest(size->y()) +
                        ", " + model::FormatShortest(size->z()) + "]");
          ok = false;
        } else {
          out.shape.size = *size;
        }
      } else {
        ok = false;
      }
      break;
    case model::ShapeKind::kSphere:
      ok = positive("radius", &out.shape.radius, false) && ok;
      break;
    case model::ShapeKind::kCylinder:
      ok = positive("radius", &out.shape.radius, false) && ok;
      ok = positive("length", &out.shape.length, false) && ok;
      break;
    case model::ShapeKind::kCapsule:
      ok = positive("radius", &out.shape.radius, false) && ok;
      ok = positive("length", &out.shape.length, true) && ok;
      break;
    case model::ShapeKind::kHalfSpace: {
      std::optional<Value> normal = map.Required("normal");
      std::optional<Value> offset = map.Required("offset");
      std::optional<Eigen::Vector3d> n = normal ? ReadVector3(*normal) : std::nullopt;
      double offset_number = 0.0;
      const bool d = internal::ReadNumberTo(source_, offset, &offset_number);
      if (n && n->norm() == 0.0) {
        Error(*normal, normal->path + " must not be zero");
        n.reset();
      }
      if (!n || !d) {
        ok = false;
        break;
      }
      // {x : n·x <= d} is the same set as {x : (n/|n|)·x <= d/|n|}.
      out.shape.normal = *n / n->norm();
      out.shape.offset = offset_number / n->norm();
      break;
    }
    case model::ShapeKind::kMesh: {
      std::optional<Value> mesh = map.Required("mesh");
      std::optional<std::string> path = mesh ? ReadString(source_, *mesh) : std::nullopt;
      if (!path) {
        ok = false;
        break;
      }
      out.shape.mesh_path = Resolve(*path);
      if (auto scale = map.Optional("mesh_scale")) {
        auto s = ReadVector3(*scale);
        if (!s) {
          ok = false;
        } else if ((s->array() <= 0.0).any()) {
          Error(*scale, scale->path + " must be > 0 in every axis");
          ok = false;
        } else {
          out.shape.mesh_scale = *s;
        }
      }
      if (ok) {
        out.where = source_.Where(mesh->mark);
        ok = model::LoadMesh(&out.shape, out.where, source_.diagnostics());
      }
      break;
    }
  }
  if (auto pose = map.Optional(pose_key)) {
    auto read = ReadPose(*pose);
    ok = ok && read.has_value();
    if (read) out.origin = *read;
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<model::ChainSpec> CaseLoader::ReadChain(const Value& value) {
  const MapReader map(source_, value, {"name", "base_link", "base_collisions", "joints"});
  if (!map.ok()) return std::nullopt;
  model::ChainSpec chain;
  chain.where = source_.Where(value.mark);
  bool ok = true;
  if (auto name = map.Required("name")) {
    auto text = ReadString(source_, *name);
    ok = ok && text.has_value();
    if (text) chain.name = *text;
  } else {
    ok = false;
  }
  if (auto base = map.Optional("base_link")) {
    auto text = ReadString(source_, *base);
    ok = ok && text.has_value();
    if (text) chain.base_link = *text;
  }
  auto read_collisions = [&](const Value& list, std::vector<model::CollisionElement>* target) {
    auto items = ReadSequence(source_, list);
    if (!items) return false;
    bool all = true;
    for (const Value& item : *items) {
      auto element = ReadShapeElement(item, /*obstacle=*/false);
      all = all && element.has_value();
      if (element) target->push_back(std::move(*element));
    }
    return all;
  };
  if (auto base = map.Optional("base_collisions")) {
    ok = read_collisions(*base, &chain.base_collisions) && ok;
  }
  std::optional<Value> joints = map.Required("joints");
  if (!joints) return std::nullopt;
  auto items = ReadSequence(source_, *joints);
  if (!items) return std::nullopt;
  if (items->empty()) {
    Error(*joints, joints->path + " must list at least one joint");
    return std::nullopt;
  }
  for (const Value& item : *items) {
    const MapReader joint(source_, item,
                          {"name", "link", "type", "origin", "axis", "limits", "collisions"});
    if (!joint.ok()) {
      ok = false;
      continue;
    }
    model::ChainJointSpec spec;
    spec.where = source_.Where(item.mark);
    for (const char* key : {"name", "link"}) {
      if (auto v = joint.Required(key)) {
        auto text = ReadString(source_, *v);
        ok = ok && text.has_value();
        if (text) (std::string_view(key) == "name" ? spec.name : spec.link) = *text;
      } else {
        ok = false;
      }
    }
    if (auto type = joint.Required("type")) {
      auto choice = ReadChoice(source_, *type, {"revolute", "continuous", "prismatic", "fixed"});
      if (!choice) {
        ok = false;
      } else {
        spec.type = *choice == "revolute"     ? model::JointType::kRevolute
                    : *choice == "continuous" ? model::JointType::kContinuous
                    : *choice == "prismatic"  ? model::JointType::kPrismatic
                                              : model::JointType::kFixed;
      }
    } else {
      ok = false;
    }
    if (auto origin = joint.Optional("origin")) {
      auto pose = ReadPose(*origin);
      ok = ok && pose.has_value();
      if (pose) spec.origin = *pose;
    }
    if (auto axis = joint.Optional("axis")) {
      auto read = ReadVector3(*axis);
      ok = ok && read.has_value();
      if (read) spec.axis = *read;
    } else if (spec.type != model::JointType::kFixed) {
      joint.Required("axis");
      ok = false;
    }
    if (auto limits = joint.Optional("limits")) {
      const MapReader lm(source_, *limits, {"lower", "upper", "velocity", "effort"});
      auto read = [&](const char* key, double* target, bool* flag) {
        if (auto v = lm.Optional(key)) {
          auto number = ReadNumber(source_, *v);
          if (!number) return false;
          *target = *number;
          if (flag != nullptr) *flag = true;
        }
        return true;
      };
      ok = lm.ok() && ok;
      ok = read("lower", &spec.limits.lower, nullptr) && ok;
      ok = read("upper", &spec.limits.upper, nullptr) && ok;
      ok = read("velocity", &spec.limits.velocity, &spec.limits.has_velocity) && ok;
      ok = read("effort", &spec.limits.effort, &spec.limits.has_effort) && ok;
      if (lm.Has("lower") != lm.Has("upper")) {
        Error(*limits, limits->path + ": give both lower and upper (or neither)");
        ok = false;
      }
      spec.limits.has_position = lm.Has("lower") && lm.Has("upper");
    }
    if (auto collisions = joint.Optional("collisions")) {
      ok = read_collisions(*collisions, &spec.collisions) && ok;
    }
    chain.joints.push_back(std::move(spec));
  }
  if (!ok) return std::nullopt;
  return chain;
}

bool CaseLoader::ReadRobot(const Value& value, Case* out) {
  const MapReader map(source_, value, {"urdf", "chain", "active_joints", "tip", "locked"});
  if (!map.ok()) return false;
  RobotSource& source = out->robot_source;
  source.where = source_.Where(value.mark);
  bool ok = true;
  model::ActiveJointSelection selection;
  selection.where = source.where;
  if (auto active = map.Optional("active_joints")) {
    auto names = ReadStrings(source_, *active);
    ok = ok && names.has_value();
    if (names) {
      if (names->empty()) {
        Error(*active, "robot.active_joints must list at least one joint (or leave it out)");
        ok = false;
      }
      source.active_joints = *names;
      selection.active_joints = *names;
      selection.where = source_.Where(active->mark);
    }
  }
  if (auto tip = map.Optional("tip")) {
    auto name = ReadString(source_, *tip);
    ok = ok && name.has_value();
    if (name) {
      source.tip = *name;
      selection.tip_link = *name;
      if (source.active_joints.empty()) selection.where = source_.Where(tip->mark);
    }
  }
  if (auto locked = map.Optional("locked")) {
    for (const auto& [name, entry] : internal::ReadNamedEntries(source_, *locked)) {
      auto number = ReadNumber(source_, entry);
      ok = ok && number.has_value();
      if (number) source.locked.push_back({name, *number});
    }
    if (!locked->node.IsMap()) ok = false;
    selection.locked_positions = source.locked;
  }
  const std::optional<Value> urdf = map.Optional("urdf");
  const std::optional<Value> chain = map.Optional("chain");
  if (urdf.has_value() == chain.has_value()) {
    Error(value, "robot must have exactly one of 'urdf' (a file) or 'chain' (an inline chain)");
    return false;
  }
  if (chain) {
    source.inline_chain = true;
    std::optional<model::ChainSpec> spec = ReadChain(*chain);
    if (!spec || !ok) return false;
    for (model::ChainJointSpec& joint : spec->joints) {
      if (!model::LoadMeshes(&joint.collisions, source_.diagnostics())) ok = false;
    }
    if (!model::LoadMeshes(&spec->base_collisions, source_.diagnostics())) ok = false;
    if (!ok) return false;
    model::LoadResult<model::RobotModel> robot = model::RobotModel::FromChain(*spec, selection);
    source_.diagnostics()->Append(robot.diagnostics);
    if (!robot.ok()) return false;
    out->robot = std::move(*robot.value);
    return true;
  }
  auto path = ReadString(source_, *urdf);
  if (!path || !ok) return false;
  source.urdf = *path;
  source.urdf_path = Resolve(*path);
  std::error_code error;
  if (!fs::is_regular_file(source.urdf_path, error)) {
    Error(*urdf, "robot.urdf: cannot read URDF file '" + *path + "' (looked for " +
                     source.urdf_path + ")");
    return false;
  }
  model::LoadResult<model::RobotModel> robot =
      model::RobotModel::FromUrdfFile(source.urdf_path, selection);
  source_.diagnostics()->Append(robot.diagnostics);
  if (!robot.ok()) return false;
  out->robot = std::move(*robot.value);
  return true;
}

std::optional<Bound> CaseLoader::ReadBound(const Value& value, LimitKind kind,
                                           const std::string& joint,
                                           const model::JointLimits* description) {
  const std::string what = LimitKindName(kind);
  const char* unit = kind == LimitKind::kPosition       ? "[rad]"
                     : kind == LimitKind::kVelocity     ? "[rad/s]"
                     : kind == LimitKind::kAcceleration ? "[rad/s²]"
                                                        : "[rad/s³]";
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
    Error(value, value.path + ": no " + LimitKindName(kind) + " limit for joint" +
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
    const char* key = LimitKindName(kind);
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
      switch (kind) {
        case LimitKind::kPosition:
          p.q_min = b.min, p.q_max = b.max, p.has_position = true;
          break;
        case LimitKind::kVelocity:
          p.qd_min = b.min, p.qd_max = b.max, p.has_velocity = true;
          break;
        case LimitKind::kAcceleration:
          p.qdd_min = b.min, p.qdd_max = b.max, p.has_acceleration = true;
          break;
        case LimitKind::kJerk:
          p.qddd_min = b.min, p.qddd_max = b.max, p.has_jerk = true;
          break;
      }
    }
  }
  return ok;
}

bool CaseLoader::ReadEnvironment(const Value& value, Case* out) {
  const MapReader map(source_, value, {"obstacles", "envelopes"});
  if (!map.ok()) return false;
  bool ok = true;
  if (auto obstacles = map.Optional("obstacles")) {
    auto items = ReadSequence(source_, *obstacles);
    ok = ok && items.has_value();
    std::set<std::string> names;
    for (const Value& item : items.value_or(std::vector<Value>{})) {
      auto element = ReadShapeElement(item, /*obstacle=*/true);
      if (!element) {
        ok = false;
        continue;
      }
      if (!names.insert(element->name).second) {
        Error(item, "duplicate obstacle name " + Quoted(element->name));
        ok = false;
        continue;
      }
      out->obstacles.push_back(std::move(*element));
    }
  }
  if (auto envelopes = map.Optional("envelopes")) {
    const MapReader env(source_, *envelopes, {"joint", "cartesian"});
    out->envelopes.where = source_.Where(envelopes->mark);
    ok = env.ok() && ok;
    auto read = [&](const char* key, const char* unit, double* target) {
      std::optional<Value> v = env.Optional(key);
      if (!v) return true;
      auto number = ReadNumber(source_, *v);
      if (!number) return false;
      if (*number < 0.0) {
        Error(*v, v->path + " must be >= 0 " + unit + ", got " + model::FormatShortest(*number));
        return false;
      }
      *target = *number;
      return true;
    };
    ok = read("joint", "[rad]", &out->envelopes.joint) && ok;
    ok = read("cartesian", "[m]", &out->envelopes.cartesian) && ok;
  }
  return ok;
}

bool CaseLoader::ReadParams(const Value& value, Case* out) {
  bool ok = value.node.IsMap();
  for (const auto& [name, entry] : internal::ReadNamedEntries(source_, value)) {
    auto number = ReadNumber(source_, entry);
    if (!number) {
      ok = false;
      continue;
    }
    out->schema.params.push_back({name, *number, source_.Where(entry.mark)});
  }
  return ok;
}

void CaseLoader::FillGeometry(Case* out) {
  const model::RobotModel& robot = out->robot;
  EStateSchema& schema = out->schema;
  schema.joint_names.clear();
  for (int dof = 0; dof < robot.num_dofs(); ++dof)
    schema.joint_names.push_back(robot.dof_name(dof));
  // Links with collision geometry that some active joint moves (a link no active joint
  // moves keeps a constant distance: its row J_AB would be zero).
  for (size_t link = 0; link < robot.links().size(); ++link) {
    if (robot.links()[link].collisions.empty()) continue;
    bool moved = false;
    for (int joint : robot.active_joints()) {
      moved = moved || robot.IsAncestorLink(robot.joints()[static_cast<size_t>(joint)].child_link,
                                            static_cast<int>(link));
    }
    if (moved) schema.link_names.push_back(robot.links()[link].name);
  }
  for (const model::CollisionElement& obstacle : out->obstacles)
    schema.obstacle_names.push_back(obstacle.name);
  for (int l = 0; l < static_cast<int>(schema.link_names.size()); ++l)
    for (int o = 0; o < static_cast<int>(schema.obstacle_names.size()); ++o)
      schema.pairs.push_back({l, o});
}

bool CaseLoader::ReadConstraints(const Value& value, bool control, const Case& c,
                                 std::vector<ConstraintSpec>* out) {
  auto items = ReadSequence(source_, value);
  if (!items) return false;
  if (items->empty()) {
    Error(value, value.path + " must list at least one constraint");
    return false;
  }
  const ConstraintKind kind = control ? ConstraintKind::kControl : ConstraintKind::kEState;
  bool ok = true;
  std::set<std::string> user_names;
  for (const Value& item : *items) {
    const MapReader map(
        source_, item,
        {"name", "builtin", "expression", "when", "for_each", "joints", "pairs", "params"});
    if (!map.ok()) {
      ok = false;
      continue;
    }
    ConstraintSpec spec;
    spec.where = source_.Where(item.mark);
    bool entry_ok = true;
    std::optional<Value> builtin = map.Optional("builtin");
    std::optional<Value> expression = map.Optional("expression");
    if (builtin.has_value() == expression.has_value()) {
      Error(item, item.path + " must have exactly one of 'builtin' (" + BuiltinNames(kind) +
                      ") or 'expression' (a user constraint)");
      ok = false;
      continue;
    }
    if (auto name = map.Optional("name")) {
      auto text = ReadString(source_, *name);
      entry_ok = entry_ok && text.has_value();
      if (text) spec.name = *text;
    }
    const Builtin* info = nullptr;
    if (builtin) {
      auto name = ReadString(source_, *builtin);
      if (!name) {
        ok = false;
        continue;
      }
      info = FindBuiltin(*name);
      if (info == nullptr) {
        Error(*builtin, builtin->path + ": unknown built-in " + Quoted(*name) + "; the " +
                            (control ? "control" : "e-state") + " built-ins are " +
                            BuiltinNames(kind));
        ok = false;
        continue;
      }
      if (info->kind != kind) {
        Error(*builtin, builtin->path + ": " + *name + " is " +
                            (control ? "an e-state constraint (f_*): list it under "
                                       "estate_constraints"
                                     : "a control constraint (F_*): list it under "
                                       "control_constraints") +
                            "; the " + (control ? "control" : "e-state") + " built-ins are " +
                            BuiltinNames(kind));
        ok = false;
        continue;
      }
      spec.builtin = *name;
      if (spec.name.empty()) spec.name = *name;
      spec.for_each = info->for_each;
      for (const char* key : {"for_each", "when"}) {
        if (auto v = map.Optional(key)) {
          Error(*v, item.path + ": '" + key + "' is for user constraints; built-in " + *name +
                        " is " + (info->for_each == ForEach::kPair ? "per pair" : "per joint"));
          entry_ok = false;
        }
      }
      if (ReadsJerkLimits(*info)) {
        bool has_jerk = !c.schema.joint_limits.empty();
        for (const JointParameters& p : c.schema.joint_limits) has_jerk = has_jerk && p.has_jerk;
        if (!has_jerk) {
          Error(*builtin, builtin->path + ": " + *name + " needs jerk limits (limits.jerk)");
          entry_ok = false;
        }
      }
      if (info->for_each == ForEach::kPair && c.schema.pairs.empty() && environment_ok_) {
        Error(*builtin, builtin->path + ": " + *name +
                            " needs (link, obstacle) pairs, but there are none (links with "
                            "collision geometry: " +
                            JoinNames(c.schema.link_names) +
                            "; obstacles: " + JoinNames(c.schema.obstacle_names) + ")");
        entry_ok = false;
      }
    } else {
      if (spec.name.empty()) {
        map.Required("name");
        entry_ok = false;
      } else if (!user_names.insert(spec.name).second) {
        Error(*map.Optional("name"),
              "duplicate constraint name " + Quoted(spec.name) + " in " + value.path);
        entry_ok = false;
      }
      spec.expression = internal::ReadSourceText(source_, *expression);
      if (!expression->node.IsScalar() || spec.expression.text.empty()) {
        Error(*expression, expression->path + " must be a non-empty string, got " +
                               internal::DescribeNode(expression->node));
        entry_ok = false;
      }
      if (auto when = map.Optional("when")) {
        spec.when = internal::ReadSourceText(source_, *when);
        if (!when->node.IsScalar() || spec.when.text.empty()) {
          Error(*when, when->path + " must be a non-empty string, got " +
                           internal::DescribeNode(when->node));
          entry_ok = false;
        }
      }
      if (auto for_each = map.Required("for_each")) {
        auto choice = ReadChoice(source_, *for_each, {"joint", "pair", "none"});
        if (!choice) {
          entry_ok = false;
        } else {
          spec.for_each = *choice == "joint"  ? ForEach::kJoint
                          : *choice == "pair" ? ForEach::kPair
                                              : ForEach::kNone;
        }
      } else {
        entry_ok = false;
      }
      if (auto params = map.Optional("params")) {
        Error(*params, item.path +
                           ": 'params' is for built-ins; a user constraint uses the "
                           "case's params by name");
        entry_ok = false;
      }
    }
    if (auto joints = map.Optional("joints")) {
      if (spec.for_each != ForEach::kJoint) {
        Error(*joints, item.path + ": 'joints' applies to per-joint constraints; " + spec.name +
                           " is " +
                           (spec.for_each == ForEach::kPair ? "per pair" : "not per joint"));
        entry_ok = false;
      } else if (auto names = ReadStrings(source_, *joints)) {
        auto elements = ReadSequence(source_, *joints);
        for (size_t i = 0; i < names->size(); ++i) {
          const std::string& name = (*names)[i];
          if (c.schema.FindJoint(name) < 0) {
            Error((*elements)[i], (*elements)[i].path + ": unknown joint " + Quoted(name) +
                                      "; the active joints are " + JoinNames(c.schema.joint_names));
            entry_ok = false;
          }
        }
        spec.joints = *names;
      } else {
        entry_ok = false;
      }
    }
    if (auto pairs = map.Optional("pairs")) {
      if (spec.for_each != ForEach::kPair) {
        Error(*pairs, item.path + ": 'pairs' applies to per-pair constraints; " + spec.name +
                          " is " +
                          (spec.for_each == ForEach::kJoint ? "per joint" : "not per pair"));
        entry_ok = false;
      } else if (auto elements = ReadSequence(source_, *pairs)) {
        for (const Value& element : *elements) {
          auto names = ReadStrings(source_, element);
          if (!names || names->size() != 2) {
            if (names) {
              Error(element, element.path + " must be [link, obstacle], got " +
                                 std::to_string(names->size()) + " names");
            }
            entry_ok = false;
            continue;
          }
          const std::string& link = (*names)[0];
          const std::string& obstacle = (*names)[1];
          auto sub = ReadSequence(source_, element);
          bool known = true;
          if (std::find(c.schema.link_names.begin(), c.schema.link_names.end(), link) ==
              c.schema.link_names.end()) {
            Error((*sub)[0], (*sub)[0].path + ": unknown link " + Quoted(link) +
                                 "; the links with collision geometry moved by an active "
                                 "joint are " +
                                 JoinNames(c.schema.link_names));
            known = false;
          }
          if (std::find(c.schema.obstacle_names.begin(), c.schema.obstacle_names.end(), obstacle) ==
              c.schema.obstacle_names.end()) {
            Error((*sub)[1], (*sub)[1].path + ": unknown obstacle " + Quoted(obstacle) +
                                 "; the obstacles are " + JoinNames(c.schema.obstacle_names));
            known = false;
          }
          entry_ok = entry_ok && known;
          spec.pairs.push_back({link, obstacle});
        }
      } else {
        entry_ok = false;
      }
    }
    if (info != nullptr) {
      if (auto params = map.Optional("params")) {
        for (const auto& [name, entry] : internal::ReadNamedEntries(source_, *params)) {
          if (std::find(info->params.begin(), info->params.end(), name) == info->params.end()) {
            std::vector<std::string> takes(info->params.begin(), info->params.end());
            Error(entry, entry.path + ": " + spec.builtin + " has no parameter " + Quoted(name) +
                             (takes.empty() ? std::string("; it takes none")
                                            : "; it takes " + JoinNames(takes)));
            entry_ok = false;
            continue;
          }
          auto number = ReadNumber(source_, entry);
          if (!number) {
            entry_ok = false;
            continue;
          }
          spec.params.push_back({name, *number});
        }
        if (!params->node.IsMap()) entry_ok = false;
      }
      // Missing parameters: the damper ones (F_C) come from asb.damper.
      std::vector<std::string> missing;
      bool missing_damper = false;
      for (std::string_view key : info->params) {
        const bool given = std::any_of(spec.params.begin(), spec.params.end(),
                                       [&](const auto& p) { return p.first == key; });
        if (given) continue;
        const bool damper_key = key == "a" || key == "d_s" || key == "d_i";
        if (!damper_key || !c.asb.damper) {
          missing.emplace_back(key);
          missing_damper = missing_damper || damper_key;
          continue;
        }
        const DamperParameters& d = *c.asb.damper;
        spec.params.push_back({std::string(key), key == "a" ? d.a : key == "d_s" ? d.d_s : d.d_i});
      }
      if (!missing.empty()) {
        Error(*builtin, builtin->path + ": " + spec.builtin + " needs the parameter" +
                            (missing.size() > 1 ? "s " : " ") + JoinNames(missing) +
                            (missing_damper ? ": give asb.damper {a, d_s, d_i} or params" : ""));
        entry_ok = false;
      }
    }
    ok = ok && entry_ok;
    if (entry_ok) out->push_back(std::move(spec));
  }
  return ok;
}

bool CaseLoader::ReadInitial(const Value& value, Case* out) {
  const MapReader map(source_, value, {"q", "qd", "qdd"});
  if (!map.ok()) return false;
  const int n = out->robot.num_dofs();
  InitialSet& initial = out->initial;
  initial.where = source_.Where(value.mark);
  const std::string reason = " (one per active joint: " + JoinNames(out->schema.joint_names) + ")";
  bool ok = true;
  auto read = [&](const char* key, Eigen::VectorXd* min, Eigen::VectorXd* max, bool required,
                  const char* what, double JointParameters::*lower,
                  double JointParameters::*upper) {
    *min = Eigen::VectorXd::Zero(n);
    *max = Eigen::VectorXd::Zero(n);
    std::optional<Value> entry = required ? map.Required(key) : map.Optional(key);
    if (!entry) return !required;
    std::vector<double> lo, hi;
    std::vector<Value> lo_items, hi_items;
    if (entry->node.IsMap()) {
      const MapReader box(source_, *entry, {"min", "max"});
      std::optional<Value> min_value = box.Required("min");
      std::optional<Value> max_value = box.Required("max");
      auto a = min_value ? ReadNumbers(source_, *min_value, n, reason) : std::nullopt;
      auto b = max_value ? ReadNumbers(source_, *max_value, n, reason) : std::nullopt;
      if (!a || !b) return false;
      lo = *a;
      hi = *b;
      lo_items = *ReadSequence(source_, *min_value);
      hi_items = *ReadSequence(source_, *max_value);
    } else {
      auto a = ReadNumbers(source_, *entry, n, reason);
      if (!a) return false;
      lo = hi = *a;
      lo_items = hi_items = *ReadSequence(source_, *entry);
    }
    bool all = true;
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      if (lo[k] > hi[k]) {
        Error(lo_items[k], lo_items[k].path + " = " + model::FormatShortest(lo[k]) + " is above " +
                               hi_items[k].path + " = " + model::FormatShortest(hi[k]));
        all = false;
        continue;
      }
      (*min)[i] = lo[k];
      (*max)[i] = hi[k];
      if (!limits_ok_) continue;
      const JointParameters& p = out->schema.joint_limits[k];
      const double l = p.*lower;
      const double u = p.*upper;
      for (const auto& [x, item] : {std::pair{lo[k], lo_items[k]}, std::pair{hi[k], hi_items[k]}}) {
        if (x < l || x > u) {
          Error(item, item.path + " = " + model::FormatShortest(x) + " is outside the " + what +
                          " limits [" + model::FormatShortest(l) + ", " + model::FormatShortest(u) +
                          "] of joint " + Quoted(out->schema.joint_names[k]));
          all = false;
          break;
        }
      }
    }
    return all;
  };
  ok = read("q", &initial.q_min, &initial.q_max, true, "position", &JointParameters::q_min,
            &JointParameters::q_max) &&
       ok;
  ok = read("qd", &initial.qd_min, &initial.qd_max, false, "velocity", &JointParameters::qd_min,
            &JointParameters::qd_max) &&
       ok;
  ok = read("qdd", &initial.qdd_min, &initial.qdd_max, false, "acceleration",
            &JointParameters::qdd_min, &JointParameters::qdd_max) &&
       ok;
  return ok;
}

std::optional<DamperParameters> CaseLoader::ReadDamper(const Value& value) {
  const MapReader map(source_, value, {"a", "d_s", "d_i"});
  if (!map.ok()) return std::nullopt;
  DamperParameters out;
  out.where = source_.Where(value.mark);
  std::optional<Value> a = map.Required("a");
  std::optional<Value> d_s = map.Required("d_s");
  std::optional<Value> d_i = map.Required("d_i");
  double ra = 0.0, rs = 0.0, ri = 0.0;
  const bool a_ok = internal::ReadNumberTo(source_, a, &ra);
  const bool s_ok = internal::ReadNumberTo(source_, d_s, &rs);
  const bool i_ok = internal::ReadNumberTo(source_, d_i, &ri);
  if (!a_ok || !s_ok || !i_ok) return std::nullopt;
  const double* va = &ra;
  const double* vs = &rs;
  const double* vi = &ri;
  bool ok = true;
  if (*va <= 0.0) {
    Error(*a, a->path + " must be > 0 [m/s], got " + model::FormatShortest(*va));
    ok = false;
  }
  if (*vs < 0.0) {
    Error(*d_s, d_s->path + " must be >= 0 [m], got " + model::FormatShortest(*vs));
    ok = false;
  }
  if (*vi <= *vs) {
    Error(*d_i, d_i->path + " must be > d_s = " + model::FormatShortest(*vs) + " [m], got " +
                    model::FormatShortest(*vi));
    ok = false;
  }
  if (!ok) return std::nullopt;
  out.a = *va;
  out.d_s = *vs;
  out.d_i = *vi;
  return out;
}

std::optional<AsbSettings> CaseLoader::ReadAsb(const Value& value) {
  AsbSettings out;
  out.where = source_.Where(value.mark);
  const std::initializer_list<std::string_view> kinds = {"none", "max_deceleration", "mixable"};
  auto set_kind = [&](const std::string& kind) {
    out.kind = kind == "none"               ? AsbKind::kNone
               : kind == "max_deceleration" ? AsbKind::kMaxDeceleration
                                            : AsbKind::kMixable;
  };
  if (!value.node.IsMap()) {
    auto kind = ReadChoice(source_, value, kinds);
    if (!kind) return std::nullopt;
    set_kind(*kind);
    if (out.kind == AsbKind::kMixable) {
      Error(value, "asb: mixable needs alpha; write asb: {kind: mixable, alpha: ...}");
      return std::nullopt;
    }
    return out;
  }
  const MapReader map(source_, value, {"kind", "prediction_factor", "alpha", "damper"});
  std::optional<Value> kind_value = map.Required("kind");
  if (!kind_value) return std::nullopt;
  auto kind = ReadChoice(source_, *kind_value, kinds);
  if (!kind) return std::nullopt;
  set_kind(*kind);
  bool ok = true;
  auto factor = [&](const char* key, double* target) {
    std::optional<Value> v = map.Optional(key);
    if (!v) return;
    auto number = ReadNumber(source_, *v);
    if (!number) {
      ok = false;
      return;
    }
    if (*number <= 0.0 || *number > 1.0) {
      Error(*v, v->path + " must be in (0, 1], got " + model::FormatShortest(*number));
      ok = false;
      return;
    }
    *target = *number;
  };
  if (out.kind == AsbKind::kNone) {
    if (auto v = map.Optional("prediction_factor")) {
      Error(*v, "asb.prediction_factor applies to max_deceleration and mixable, not none");
      ok = false;
    }
  }
  factor("prediction_factor", &out.prediction_factor);
  if (out.kind == AsbKind::kMixable) {
    if (map.Required("alpha")) {
      factor("alpha", &out.alpha);
    } else {
      ok = false;
    }
  } else if (auto v = map.Optional("alpha")) {
    Error(*v, "asb.alpha applies to mixable (ASB2) only, not " + *kind);
    ok = false;
  }
  if (auto damper = map.Optional("damper")) {
    out.damper = ReadDamper(*damper);
    ok = ok && out.damper.has_value();
  }
  if (!ok) return std::nullopt;
  return out;
}

void CaseLoader::Hash(Case* out) {
  std::uint64_t hash = Fnv1a64(source_.text());
  std::vector<std::string> files;
  if (!out->robot_source.urdf_path.empty()) files.push_back(out->robot_source.urdf_path);
  for (const model::Link& link : out->robot.links())
    for (const model::CollisionElement& element : link.collisions)
      if (element.shape.kind == model::ShapeKind::kMesh) files.push_back(element.shape.mesh_path);
  for (const model::CollisionElement& obstacle : out->obstacles)
    if (obstacle.shape.kind == model::ShapeKind::kMesh) files.push_back(obstacle.shape.mesh_path);
  for (const std::string& file : files) {
    const std::string bytes = ReadFileBytes(file).value_or(std::string());
    char size[8];
    std::uint64_t n = bytes.size();
    for (char& byte : size) {
      byte = static_cast<char>(n & 0xff);
      n >>= 8;
    }
    hash = Fnv1a64(std::string_view(size, 8), hash);
    hash = Fnv1a64(bytes, hash);
  }
  out->content_hash = hash;
  out->referenced_files = std::move(files);
}

// Diagnostics from other loaders (the robot model) that point into the case file carry no
// source line: add it so every message shows the offending line and a caret.
void AddSourceLines(const std::string& file, const std::string& text,
                    model::Diagnostics* diagnostics) {
  model::Diagnostics filled;
  for (model::Diagnostic d : diagnostics->items()) {
    if (d.source_line.empty() && d.where.file == file && d.where.line > 0) {
      d.source_line = model::LineOfText(text, d.where.line);
    }
    filled.Add(std::move(d));
  }
  *diagnostics = std::move(filled);
}

}  // namespace

model::LoadResult<Case> LoadCaseString(const std::string& text, const std::string& file_name) {
  model::LoadResult<Case> result;
  const YamlSource source(text, file_name, &result.diagnostics);
  std::optional<YAML::Node> root = source.Parse();
  if (root) {
    CaseLoader loader(source, fs::path(file_name).parent_path());
    std::optional<Case> loaded = loader.Load(*root);
    if (loaded && !result.diagnostics.has_errors()) {
      loaded->file = file_name;
      result.value = std::move(loaded);
    }
  }
  AddSourceLines(file_name, text, &result.diagnostics);
  return result;
}

model::LoadResult<Case> LoadCaseFile(const std::string& path) {
  std::optional<std::string> text = ReadFileBytes(path);
  if (!text) {
    model::LoadResult<Case> result;
    model::SourceLocation where;
    where.file = path;
    result.diagnostics.Error(where, "cannot read case file (no such file, or not readable)");
    return result;
  }
  return LoadCaseString(*text, path);
}

}  // namespace ccert::constraints
