// The top level of a case file (version, name, the order sections are read in), control,
// params, the content hash, and the source lines added to other loaders' diagnostics.
#include "constraints/internal/case_loader.h"

#include <fstream>
#include <sstream>

#include "constraints/internal/dsl_binder.h"
#include "model/diagnostics.h"

namespace ccert::constraints::internal {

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

const LimitKindInfo& LimitInfo(LimitKind kind) {
  using P = JointParameters;
  static const LimitKindInfo kInfo[] = {
      {"position", "[rad]", &P::q_min, &P::q_max, &P::has_position},
      {"velocity", "[rad/s]", &P::qd_min, &P::qd_max, &P::has_velocity},
      {"acceleration", "[rad/s²]", &P::qdd_min, &P::qdd_max, &P::has_acceleration},
      {"jerk", "[rad/s³]", &P::qddd_min, &P::qddd_max, &P::has_jerk},
  };
  return kInfo[static_cast<int>(kind)];
}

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
                       "estate_constraints", "control_constraints", "initial", "asb", "task"});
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
  std::optional<Value> task = top.Optional("task");
  if (!robot_ok) return std::nullopt;
  FillGeometry(&c);
  bool task_ok = true;
  if (task) task_ok = ReadTask(*task, &c);
  if (limits) limits_ok_ = ReadLimits(*limits, &c);
  if (initial) ReadInitial(*initial, &c);
  if (estate) ReadConstraints(*estate, /*control=*/false, c, &c.estate_constraints);
  if (control_constraints) {
    ReadConstraints(*control_constraints, /*control=*/true, c, &c.control_constraints);
  }
  // The constraints compile against the schema as soon as it is complete, so that their
  // errors come with the others; entries that failed to read are left out.
  if (!limits_ok_ || !environment_ok_ || !params_ok || !task_ok || !(c.control.dt > 0.0)) {
    return std::nullopt;
  }
  model::LoadResult<ConstraintSet> compiled =
      CompileConstraints(c.schema, c.control_constraints, c.estate_constraints);
  source_.diagnostics()->Append(compiled.diagnostics);
  if (!compiled.ok()) return std::nullopt;
  if (HasErrors()) return std::nullopt;
  c.constraints = std::move(*compiled.value);
  Hash(root, &c);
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
      } else if (*number < 1e-5 || *number > 0.1) {
        // Plausibility, not validity: robot controllers run between 10 kHz and 10 Hz.
        source_.Warning(dt->mark, "control.dt is " + model::FormatShortest(*number) +
                                      " [s], outside 1e-05 to 0.1 s (10 kHz to 10 Hz, the "
                                      "periods of robot controllers)" +
                                      (*number >= 0.5 ? "; milliseconds? the unit is [s]" : ""));
      }
      out.dt = *number;
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (auto execution = map.Required("execution")) {
    if (auto choice = ReadEnum(
            source_, *execution,
            {ExecutionModel::kExact, ExecutionModel::kZohVelocity, ExecutionModel::kLinearRamp},
            ExecutionModelName)) {
      out.execution = *choice;
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

bool CaseLoader::ReadParams(const Value& value, Case* out) {
  bool ok = value.node.IsMap();
  for (const auto& [name, entry] : internal::ReadNamedEntries(source_, value)) {
    auto number = ReadNumber(source_, entry);
    if (!number) {
      ok = false;
      continue;
    }
    if (internal::IsReservedName(name)) {
      Error(entry, "params." + name +
                       " has the name of a built-in of the expression language "
                       "(dt, j, q, qd, qdd, u, the limits, the functions), which it would never "
                       "replace; expected a new name");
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

void CaseLoader::Hash(const YAML::Node& root, Case* out) {
  // The task is for `ccert simulate`; no analysis reads it, so a certificate survives its edits.
  std::uint64_t hash = Fnv1a64(NormalisedText(root, {"task"}));
  std::vector<std::string> files;
  if (!out->robot_source.urdf_path.empty()) files.push_back(out->robot_source.urdf_path);
  if (!out->joint_limits_file.empty()) files.push_back(out->joint_limits_file);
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

}  // namespace ccert::constraints::internal
