#include "analyzer/lint.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>
#include <vector>

#include "model/diagnostics.h"

namespace ccert::analyzer {
namespace {

using constraints::Case;

// Shortest decimal that reads back to the same double; -0 prints as 0.
std::string Number(double value) { return model::FormatShortest(value == 0.0 ? 0.0 : value); }

// For values computed from a rotation matrix: rounding noise below 1e-12 prints as 0.
std::string Rounded(double value) { return Number(std::abs(value) < 1e-12 ? 0.0 : value); }

std::string Vector(const Eigen::Ref<const Eigen::VectorXd>& v, bool rounded = false) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += rounded ? Rounded(v[i]) : Number(v[i]);
  }
  return out + "]";
}

// Pose as xyz and URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)).
std::string Pose(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.rotation();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double roll = 0.0;
  double yaw = 0.0;
  if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    yaw = std::atan2(-r(0, 1), r(1, 1));  // gimbal lock: put the rotation in yaw
  }
  return "xyz " + Vector(pose.translation(), true) + " rpy " +
         Vector(Eigen::Vector3d(roll, pitch, yaw), true);
}

std::string ShapeText(const model::Shape& shape) {
  std::string out = model::ShapeKindName(shape.kind);
  switch (shape.kind) {
    case model::ShapeKind::kBox:
      out += " size " + Vector(shape.size);
      break;
    case model::ShapeKind::kSphere:
      out += " radius " + Number(shape.radius);
      break;
    case model::ShapeKind::kCylinder:
    case model::ShapeKind::kCapsule:
      out += " radius " + Number(shape.radius) + " length " + Number(shape.length);
      break;
    case model::ShapeKind::kHalfSpace:
      out += " normal " + Vector(shape.normal, true) + " offset " + Rounded(shape.offset);
      break;
    case model::ShapeKind::kMesh:
      out += " " + shape.mesh_path + " scale " + Vector(shape.mesh_scale) + " (" +
             std::to_string(shape.mesh_vertices.size()) + " vertices, " +
             std::to_string(shape.mesh_triangles.size()) + " triangles)";
      break;
  }
  return out;
}

// Left-aligned table with two spaces between columns.
std::string Table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line = "  ";
    for (size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(width[i] - row[i].size() + 2, ' ');
    }
    out += line + "\n";
  }
  return out;
}

std::string Location(const model::SourceLocation& where) {
  std::string out = where.file;
  if (where.line > 0) out += ":" + std::to_string(where.line);
  return out;
}

std::string ForEachName(constraints::ForEach for_each) {
  switch (for_each) {
    case constraints::ForEach::kNone:
      return "none";
    case constraints::ForEach::kJoint:
      return "joint";
    case constraints::ForEach::kPair:
      return "pair";
  }
  return "none";
}

std::string Specs(const char* title, const std::vector<constraints::ConstraintSpec>& specs) {
  std::string out = std::string(title) + " (" + std::to_string(specs.size()) + " as written):\n";
  for (const constraints::ConstraintSpec& spec : specs) {
    out += "  " + Location(spec.where) + ": " + spec.name;
    if (!spec.builtin.empty() && spec.builtin != spec.name)
      out += " (built-in " + spec.builtin + ")";
    if (spec.builtin.empty()) {
      out += " for_each " + ForEachName(spec.for_each) + ": " + spec.expression.text;
      if (!spec.when.text.empty()) out += " when " + spec.when.text;
    }
    if (!spec.joints.empty()) out += " joints [" + model::JoinNames(spec.joints) + "]";
    if (!spec.pairs.empty()) {
      std::vector<std::string> pairs;
      for (const auto& [link, obstacle] : spec.pairs) pairs.push_back(link + "/" + obstacle);
      out += " pairs [" + model::JoinNames(pairs) + "]";
    }
    if (!spec.params.empty()) {
      std::vector<std::string> params;
      for (const auto& [name, value] : spec.params) params.push_back(name + " = " + Number(value));
      out += " params {" + model::JoinNames(params) + "}";
    }
    out += "\n";
  }
  return out;
}

}  // namespace

std::string FormatLint(const Case& loaded) {
  const constraints::EStateSchema& schema = loaded.schema;
  std::ostringstream out;
  out << "case " << loaded.name << " (" << loaded.file << ")\n";
  out << "content hash: fnv1a64 " << constraints::FormatContentHash(loaded.content_hash)
      << " (case file + " << loaded.referenced_files.size() << " referenced file"
      << (loaded.referenced_files.size() == 1 ? "" : "s") << ")\n";

  out << "robot " << loaded.robot.name() << " from "
      << (loaded.robot_source.inline_chain ? std::string("inline chain") : loaded.robot_source.urdf)
      << "\n";
  out << "  active joints (" << schema.num_joints() << "): " << model::JoinNames(schema.joint_names)
      << "\n";
  std::vector<std::string> locked;
  for (size_t j = 0; j < loaded.robot.joints().size(); ++j) {
    const model::Joint& joint = loaded.robot.joints()[j];
    if (joint.type == model::JointType::kFixed || loaded.robot.dof_of_joint()[j] >= 0) continue;
    locked.push_back(joint.name + " = " + Number(loaded.robot.locked_positions()[j]));
  }
  out << "  locked joints: " << model::JoinNames(locked) << "\n";

  out << "control: level " << constraints::ControlLevelName(loaded.control.level) << ", dt "
      << Number(loaded.control.dt) << " s, execution "
      << constraints::ExecutionModelName(loaded.control.execution) << "\n";

  out << "limits [rad, rad/s, rad/s², rad/s³; m for prismatic joints]:\n";
  std::vector<std::vector<std::string>> table = {{"joint", "q_min", "q_max", "qd_min", "qd_max",
                                                  "qdd_min", "qdd_max", "qddd_min", "qddd_max"}};
  for (int i = 0; i < schema.num_joints(); ++i) {
    const constraints::JointParameters& p = schema.joint_limits[static_cast<size_t>(i)];
    auto cell = [](bool has, double v) { return has ? Number(v) : std::string("-"); };
    table.push_back({schema.joint_names[static_cast<size_t>(i)], cell(p.has_position, p.q_min),
                     cell(p.has_position, p.q_max), cell(p.has_velocity, p.qd_min),
                     cell(p.has_velocity, p.qd_max), cell(p.has_acceleration, p.qdd_min),
                     cell(p.has_acceleration, p.qdd_max), cell(p.has_jerk, p.qddd_min),
                     cell(p.has_jerk, p.qddd_max)});
  }
  out << Table(table);

  out << "obstacles (" << loaded.obstacles.size() << "):\n";
  for (const model::CollisionElement& obstacle : loaded.obstacles) {
    out << "  " << obstacle.name << ": " << ShapeText(obstacle.shape) << ", pose "
        << Pose(obstacle.origin) << "\n";
  }
  out << "links with collision geometry (" << schema.link_names.size()
      << "): " << model::JoinNames(schema.link_names) << "\n";
  out << "pairs: " << schema.num_pairs() << "\n";
  out << "envelopes: joint e_j " << Number(loaded.envelopes.joint) << " rad, cartesian e_c "
      << Number(loaded.envelopes.cartesian) << " m\n";

  std::vector<std::string> params;
  for (const constraints::Parameter& p : schema.params)
    params.push_back(p.name + " = " + Number(p.value));
  out << "params: " << model::JoinNames(params) << "\n";

  const constraints::InitialSet& initial = loaded.initial;
  if (initial.IsPoint()) {
    out << "initial state: q " << Vector(initial.q_min) << ", qd " << Vector(initial.qd_min)
        << ", qdd " << Vector(initial.qdd_min) << "\n";
  } else {
    out << "initial box:\n";
    out << "  q   min " << Vector(initial.q_min) << " max " << Vector(initial.q_max) << "\n";
    out << "  qd  min " << Vector(initial.qd_min) << " max " << Vector(initial.qd_max) << "\n";
    out << "  qdd min " << Vector(initial.qdd_min) << " max " << Vector(initial.qdd_max) << "\n";
  }

  const constraints::AsbSettings& asb = loaded.asb;
  out << "asb: " << constraints::AsbKindName(asb.kind);
  if (asb.kind != constraints::AsbKind::kNone) {
    out << ", prediction_factor " << Number(asb.prediction_factor);
  }
  if (asb.kind == constraints::AsbKind::kMixable) out << ", alpha " << Number(asb.alpha);
  if (asb.damper) {
    out << ", damper a " << Number(asb.damper->a) << " m/s, d_s " << Number(asb.damper->d_s)
        << " m, d_i " << Number(asb.damper->d_i) << " m";
  }
  out << "\n";

  out << Specs("e-state constraints", loaded.estate_constraints);
  out << Specs("control constraints", loaded.control_constraints);
  out << "compiled: " << loaded.constraints.num_rows() << " control rows, "
      << loaded.constraints.num_checks() << " e-state checks\n";
  out << loaded.constraints.Describe();
  return out.str();
}

}  // namespace ccert::analyzer
