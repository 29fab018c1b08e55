// `robot:` (a URDF file or an inline chain), collision shapes, poses, and `environment:`
// (obstacles and envelopes) of a case file. The robot itself is built by model/.
#include "constraints/internal/case_loader.h"

#include <set>

#include "model/mesh_loader.h"

namespace ccert::constraints::internal {

namespace fs = std::filesystem;
using model::Quoted;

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

namespace {

// The dimension keys a shape kind takes (the others are errors).
std::vector<std::string_view> DimensionKeys(model::ShapeKind kind) {
  switch (kind) {
    case model::ShapeKind::kBox:
      return {"size"};
    case model::ShapeKind::kSphere:
      return {"radius"};
    case model::ShapeKind::kCylinder:
    case model::ShapeKind::kCapsule:
      return {"radius", "length"};
    case model::ShapeKind::kHalfSpace:
      return {"normal", "offset"};
    case model::ShapeKind::kMesh:
      return {"mesh"};
  }
  return {};
}

std::string FormatVector3(const Eigen::Vector3d& v) {
  return "[" + model::FormatShortest(v.x()) + ", " + model::FormatShortest(v.y()) + ", " +
         model::FormatShortest(v.z()) + "]";
}

}  // namespace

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
      ok = Store(ReadString(source_, *name), &out.name) && ok;
    } else {
      ok = false;
    }
  } else if (auto name = map.Optional("name")) {
    ok = Store(ReadString(source_, *name), &out.name) && ok;
  }
  std::optional<Value> shape = map.Required("shape");
  if (!shape) return std::nullopt;
  using model::ShapeKind;
  if (!Store(ReadEnum(source_, *shape,
                      {ShapeKind::kBox, ShapeKind::kSphere, ShapeKind::kCylinder,
                       ShapeKind::kCapsule, ShapeKind::kHalfSpace, ShapeKind::kMesh},
                      model::ShapeKindName),
             &out.shape.kind))
    return std::nullopt;
  ok = CheckShapeKeys(map, out.shape.kind) && ok;
  ok = ReadShapeDimensions(map, ok, &out);
  if (auto pose = map.Optional(pose_key)) ok = Store(ReadPose(*pose), &out.origin) && ok;
  if (!ok) return std::nullopt;
  return out;
}

bool CaseLoader::CheckShapeKeys(const MapReader& map, model::ShapeKind shape) {
  const std::vector<std::string_view> takes = DimensionKeys(shape);
  const std::string kind = model::ShapeKindName(shape);
  const std::string takes_text =
      model::JoinNames(std::vector<std::string>(takes.begin(), takes.end()));
  bool ok = true;
  for (const auto& [key, entry] : map.entries()) {
    const bool dimension = key == "size" || key == "radius" || key == "length" || key == "normal" ||
                           key == "offset" || key == "mesh" || key == "mesh_scale";
    if (!dimension) continue;
    bool applies = key == "mesh_scale" && kind == "mesh";
    for (std::string_view k : takes) applies = applies || k == key;
    if (!applies) {
      Error(entry, map.self().path + ": '" + key + "' does not apply to a " + kind + " (it takes " +
                       takes_text + ")");
      ok = false;
    }
  }
  return ok;
}

bool CaseLoader::ReadShapeDimensions(const MapReader& map, bool ok, model::CollisionElement* out) {
  model::Shape& shape = out->shape;
  switch (shape.kind) {
    case model::ShapeKind::kBox:
      return ReadBoxSize(map, &shape) && ok;
    case model::ShapeKind::kSphere:
      return ReadPositive(map, "radius", false, &shape.radius) && ok;
    case model::ShapeKind::kCylinder:
      ok = ReadPositive(map, "radius", false, &shape.radius) && ok;
      return ReadPositive(map, "length", false, &shape.length) && ok;
    case model::ShapeKind::kCapsule:
      ok = ReadPositive(map, "radius", false, &shape.radius) && ok;
      return ReadPositive(map, "length", true, &shape.length) && ok;
    case model::ShapeKind::kHalfSpace:
      return ReadHalfSpace(map, &shape) && ok;
    case model::ShapeKind::kMesh:
      return ReadMeshShape(map, ok, out);
  }
  return ok;
}

bool CaseLoader::ReadPositive(const MapReader& map, std::string_view key, bool allow_zero,
                              double* target) {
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
}

bool CaseLoader::ReadBoxSize(const MapReader& map, model::Shape* shape) {
  std::optional<Value> v = map.Required("size");
  if (!v) return false;
  auto size = ReadVector3(*v);
  if (!size) return false;
  if ((size->array() <= 0.0).any()) {
    Error(*v, v->path + " must be > 0 in every axis [m], got " + FormatVector3(*size));
    return false;
  }
  shape->size = *size;
  return true;
}

bool CaseLoader::ReadHalfSpace(const MapReader& map, model::Shape* shape) {
  std::optional<Value> normal = map.Required("normal");
  std::optional<Value> offset = map.Required("offset");
  std::optional<Eigen::Vector3d> n = normal ? ReadVector3(*normal) : std::nullopt;
  double offset_number = 0.0;
  const bool d = ReadNumberTo(source_, offset, &offset_number);
  // stableNorm: |[1e308, 1e308, 1e308]| overflows the plain norm (the normal became 0).
  const double norm = n ? n->stableNorm() : 0.0;
  if (n && norm == 0.0) {
    Error(*normal, normal->path + " must not be zero");
    n.reset();
  }
  if (!n || !d) return false;
  // {x : n·x <= d} is the same set as {x : (n/|n|)·x <= d/|n|}.
  shape->normal = *n / norm;
  shape->offset = offset_number / norm;
  if (!shape->normal.allFinite() || !std::isfinite(shape->offset)) {
    Error(*offset, offset->path + " divided by the length of the normal is not a finite number");
    return false;
  }
  return true;
}

bool CaseLoader::ReadMeshShape(const MapReader& map, bool ok, model::CollisionElement* out) {
  std::optional<Value> mesh = map.Required("mesh");
  std::optional<std::string> path = mesh ? ReadString(source_, *mesh) : std::nullopt;
  if (!path) return false;
  out->shape.mesh_path = Resolve(*path);
  if (auto scale = map.Optional("mesh_scale")) {
    auto s = ReadVector3(*scale);
    if (!s) {
      ok = false;
    } else if ((s->array() <= 0.0).any()) {
      Error(*scale, scale->path + " must be > 0 in every axis");
      ok = false;
    } else {
      out->shape.mesh_scale = *s;
    }
  }
  if (!ok) return false;
  out->where = source_.Where(mesh->mark);
  return model::LoadMesh(&out->shape, out->where, source_.diagnostics());
}

std::optional<model::ChainSpec> CaseLoader::ReadChain(const Value& value) {
  const MapReader map(source_, value, {"name", "base_link", "base_collisions", "joints"});
  if (!map.ok()) return std::nullopt;
  model::ChainSpec chain;
  chain.where = source_.Where(value.mark);
  bool ok = true;
  if (auto name = map.Required("name")) {
    ok = Store(ReadString(source_, *name), &chain.name) && ok;
  } else {
    ok = false;
  }
  if (auto base = map.Optional("base_link")) {
    ok = Store(ReadString(source_, *base), &chain.base_link) && ok;
  }
  if (auto base = map.Optional("base_collisions")) {
    ok = ReadCollisions(*base, &chain.base_collisions) && ok;
  }
  std::optional<Value> joints = map.Required("joints");
  if (!joints) return std::nullopt;
  auto items = ReadSequence(source_, *joints);
  if (!items) return std::nullopt;
  if (items->empty()) {
    Error(*joints, joints->path + " must list at least one joint");
    return std::nullopt;
  }
  if (items->size() > static_cast<size_t>(model::kMaxRobotJoints)) {
    Error((*items)[static_cast<size_t>(model::kMaxRobotJoints)],
          joints->path + " lists " + std::to_string(items->size()) + " joints; at most " +
              std::to_string(model::kMaxRobotJoints) + " are read (a humanoid has ~60)");
    return std::nullopt;
  }
  for (const Value& item : *items) {
    std::optional<model::ChainJointSpec> joint = ReadChainJoint(item);
    ok = ok && joint.has_value();
    if (joint) chain.joints.push_back(std::move(*joint));
  }
  if (!ok) return std::nullopt;
  return chain;
}

bool CaseLoader::ReadCollisions(const Value& list, std::vector<model::CollisionElement>* out) {
  auto items = ReadSequence(source_, list);
  if (!items) return false;
  bool all = true;
  for (const Value& item : *items) {
    auto element = ReadShapeElement(item, /*obstacle=*/false);
    all = all && element.has_value();
    if (element) out->push_back(std::move(*element));
  }
  return all;
}

std::optional<model::ChainJointSpec> CaseLoader::ReadChainJoint(const Value& item) {
  const MapReader joint(source_, item,
                        {"name", "link", "type", "origin", "axis", "limits", "collisions"});
  if (!joint.ok()) return std::nullopt;
  model::ChainJointSpec spec;
  spec.where = source_.Where(item.mark);
  bool ok = true;
  for (const char* key : {"name", "link"}) {
    if (auto v = joint.Required(key)) {
      ok = Store(ReadString(source_, *v),
                 std::string_view(key) == "name" ? &spec.name : &spec.link) &&
           ok;
    } else {
      ok = false;
    }
  }
  if (auto type = joint.Required("type")) {
    using model::JointType;
    ok = Store(ReadEnum(source_, *type,
                        {JointType::kRevolute, JointType::kContinuous, JointType::kPrismatic,
                         JointType::kFixed},
                        model::JointTypeName),
               &spec.type) &&
         ok;
  } else {
    ok = false;
  }
  if (auto origin = joint.Optional("origin")) ok = Store(ReadPose(*origin), &spec.origin) && ok;
  if (auto axis = joint.Optional("axis")) {
    ok = Store(ReadVector3(*axis), &spec.axis) && ok;
  } else if (spec.type != model::JointType::kFixed) {
    joint.Required("axis");
    ok = false;
  }
  if (auto limits = joint.Optional("limits")) ok = ReadJointLimits(*limits, &spec.limits) && ok;
  if (auto collisions = joint.Optional("collisions")) {
    ok = ReadCollisions(*collisions, &spec.collisions) && ok;
  }
  if (!ok) return std::nullopt;
  return spec;
}

bool CaseLoader::ReadJointLimits(const Value& value, model::JointLimits* out) {
  const MapReader map(source_, value, {"lower", "upper", "velocity", "effort"});
  auto read = [&](const char* key, double* target, bool* flag) {
    if (auto v = map.Optional(key)) {
      if (!Store(ReadNumber(source_, *v), target)) return false;
      if (flag != nullptr) *flag = true;
    }
    return true;
  };
  bool ok = map.ok();
  ok = read("lower", &out->lower, nullptr) && ok;
  ok = read("upper", &out->upper, nullptr) && ok;
  ok = read("velocity", &out->velocity, &out->has_velocity) && ok;
  ok = read("effort", &out->effort, &out->has_effort) && ok;
  if (map.Has("lower") != map.Has("upper")) {
    Error(value, value.path + ": give both lower and upper (or neither)");
    ok = false;
  }
  out->has_position = map.Has("lower") && map.Has("upper");
  return ok;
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
  if (model::IsPackageUri(*path)) {
    std::string why;
    std::optional<std::string> resolved = model::ResolvePackageUri(*path, packages_, &why);
    if (!resolved) {
      Error(*urdf, "robot.urdf: " + why);
      return false;
    }
    source.urdf_path = *resolved;
  } else {
    source.urdf_path = Resolve(*path);
  }
  std::error_code error;
  if (!fs::is_regular_file(source.urdf_path, error)) {
    Error(*urdf, "robot.urdf: cannot read URDF file '" + *path + "' (looked for " +
                     source.urdf_path + ")");
    return false;
  }
  model::LoadResult<model::RobotModel> robot =
      model::RobotModel::FromUrdfFile(source.urdf_path, selection, &packages_);
  source_.diagnostics()->Append(robot.diagnostics);
  if (!robot.ok()) return false;
  out->robot = std::move(*robot.value);
  return true;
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

}  // namespace ccert::constraints::internal
