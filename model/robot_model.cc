#include "model/robot_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include "model/diagnostics.h"
#include "model/internal/robot_model_builder.h"

namespace ccert::model {
namespace {

bool IsMovable(JointType type) { return type != JointType::kFixed; }

}  // namespace

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "fixed";
}

int RobotModel::FindLink(std::string_view name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::FindJoint(std::string_view name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool RobotModel::IsAncestorLink(int ancestor, int link) const {
  if (ancestor < 0 || link < 0 || ancestor >= static_cast<int>(links_.size()) ||
      link >= static_cast<int>(links_.size())) {
    return false;
  }
  for (int current = link;;) {
    if (current == ancestor) return true;
    const int joint = links_[current].parent_joint;
    if (joint < 0) return false;
    current = joints_[joint].parent_link;
  }
}

// ---------------------------------------------------------------------------------------
// RobotModelBuilder

RobotModelBuilder::RobotModelBuilder(std::string name, std::string source_file,
                                     std::string source_text)
    : source_file_(std::move(source_file)), source_text_(std::move(source_text)) {
  model_.name_ = std::move(name);
}

int RobotModelBuilder::AddLink(Link link) {
  model_.links_.push_back(std::move(link));
  return static_cast<int>(model_.links_.size()) - 1;
}

int RobotModelBuilder::AddJoint(Joint joint) {
  model_.joints_.push_back(std::move(joint));
  return static_cast<int>(model_.joints_.size()) - 1;
}

std::string RobotModelBuilder::SourceLine(const SourceLocation& where) const {
  if (source_text_.empty() || where.file != source_file_ || where.line <= 0) return {};
  return LineOfText(source_text_, where.line);
}

void RobotModelBuilder::Error(const SourceLocation& where, std::string message,
                              Diagnostics* diagnostics) const {
  diagnostics->Error(where, std::move(message), SourceLine(where));
}

std::optional<RobotModel> RobotModelBuilder::Build(const ActiveJointSelection& selection,
                                                   const SourceLocation& robot_where,
                                                   Diagnostics* diagnostics) {
  std::vector<Link>& links = model_.links_;
  std::vector<Joint>& joints = model_.joints_;
  const int errors_before = diagnostics->error_count();
  if (links.empty()) {
    Error(robot_where, "robot " + Quoted(model_.name_) + " has no links", diagnostics);
    return std::nullopt;
  }
  // Unique names.
  std::map<std::string, int> link_by_name;
  for (size_t i = 0; i < links.size(); ++i) {
    if (!link_by_name.emplace(links[i].name, static_cast<int>(i)).second) {
      Error(links[i].where, "duplicate link name " + Quoted(links[i].name), diagnostics);
    }
  }
  std::set<std::string> joint_names;
  for (const Joint& joint : joints) {
    if (!joint_names.insert(joint.name).second) {
      Error(joint.where, "duplicate joint name " + Quoted(joint.name), diagnostics);
    }
  }
  // One parent per link, one root.
  for (Link& link : links) link.parent_joint = -1;
  std::vector<std::vector<int>> child_joints(links.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    Joint& joint = joints[j];
    if (joint.parent_link < 0 || joint.child_link < 0 ||
        joint.parent_link >= static_cast<int>(links.size()) ||
        joint.child_link >= static_cast<int>(links.size())) {
      continue;  // the loader reported the unknown link name
    }
    Link& child = links[joint.child_link];
    if (child.parent_joint >= 0) {
      Error(joint.where,
            "link " + Quoted(child.name) + " has two parent joints: " +
                Quoted(joints[child.parent_joint].name) + " and " + Quoted(joint.name),
            diagnostics);
      continue;
    }
    child.parent_joint = static_cast<int>(j);
    child_joints[joint.parent_link].push_back(static_cast<int>(j));
  }
  std::vector<std::string> roots;
  int root = -1;
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].parent_joint < 0) {
      roots.push_back(links[i].name);
      if (root < 0) root = static_cast<int>(i);
    }
  }
  if (roots.size() > 1) {
    Error(robot_where,
          "robot " + Quoted(model_.name_) + " has " + std::to_string(roots.size()) +
              " root links (" + JoinNames(roots) + "); exactly one link must have no parent",
          diagnostics);
  } else if (roots.empty()) {
    Error(robot_where,
          "robot " + Quoted(model_.name_) +
              " has no root link (the joints form a "
              "cycle)",
          diagnostics);
  }
  if (diagnostics->error_count() > errors_before) return std::nullopt;
  model_.root_link_ = root;
  // Topological order by breadth-first search; links not reached lie on a cycle.
  model_.topological_links_.clear();
  model_.topological_links_.push_back(root);
  for (size_t k = 0; k < model_.topological_links_.size(); ++k) {
    for (int j : child_joints[model_.topological_links_[k]]) {
      model_.topological_links_.push_back(joints[j].child_link);
    }
  }
  if (model_.topological_links_.size() != links.size()) {
    std::vector<bool> reached(links.size(), false);
    for (int link : model_.topological_links_) reached[link] = true;
    for (size_t i = 0; i < links.size(); ++i) {
      if (!reached[i]) {
        Error(links[i].where, "link " + Quoted(links[i].name) + " is on a cycle of joints",
              diagnostics);
        break;
      }
    }
    return std::nullopt;
  }
  ApplySelection(selection, robot_where, diagnostics);
  if (diagnostics->has_errors()) return std::nullopt;
  return model_;
}

void RobotModelBuilder::ApplySelection(const ActiveJointSelection& selection,
                                       const SourceLocation& robot_where,
                                       Diagnostics* diagnostics) {
  // A selection written elsewhere (a case file) cites its own place; without one, the
  // diagnostics name the robot file only (no line: the selection is not written there).
  const SourceLocation where =
      selection.where.file.empty() ? SourceLocation{robot_where.file, 0, 0} : selection.where;
  const int errors_before = diagnostics->error_count();
  std::optional<std::vector<int>> active = SelectActiveJoints(selection, where, diagnostics);
  if (!active) return;
  if (active->size() > static_cast<size_t>(kMaxActiveJoints)) {
    Error(selection.where.file.empty() ? robot_where : selection.where,
          std::to_string(active->size()) + " active joints; at most " +
              std::to_string(kMaxActiveJoints) + " are analysed (a humanoid has ~60)",
          diagnostics);
    return;
  }
  model_.active_joints_ = *active;
  model_.dof_of_joint_.assign(model_.joints_.size(), -1);
  for (size_t dof = 0; dof < active->size(); ++dof)
    model_.dof_of_joint_[(*active)[dof]] = static_cast<int>(dof);
  const std::set<int> locked = ApplyLockedPositions(selection, where, diagnostics);
  if (diagnostics->error_count() > errors_before) return;
  CheckDefaultLockedPositions(locked, where, diagnostics);
}

int RobotModelBuilder::FindMovableJoint(const std::string& name, const std::string& role,
                                        const SourceLocation& where,
                                        Diagnostics* diagnostics) const {
  const int j = model_.FindJoint(name);
  if (j < 0) {
    std::vector<std::string> movable;
    for (const Joint& joint : model_.joints_) {
      if (IsMovable(joint.type)) movable.push_back(joint.name);
    }
    Error(where,
          "unknown " + role + " joint " + Quoted(name) +
              "; the movable joints are: " + JoinNames(movable),
          diagnostics);
    return -1;
  }
  if (!IsMovable(model_.joints_[j].type)) {
    Error(where, "joint " + Quoted(name) + " is fixed and cannot be " + role, diagnostics);
    return -1;
  }
  return j;
}

std::vector<int> RobotModelBuilder::PathJoints(int link) const {
  const std::vector<Link>& links = model_.links_;
  const std::vector<Joint>& joints = model_.joints_;
  std::vector<int> path;
  for (int current = link; links[current].parent_joint >= 0;) {
    const int j = links[current].parent_joint;
    if (IsMovable(joints[j].type)) path.push_back(j);
    current = joints[j].parent_link;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::optional<std::vector<int>> RobotModelBuilder::SelectActiveJoints(
    const ActiveJointSelection& selection, const SourceLocation& where, Diagnostics* diagnostics) {
  const std::vector<Link>& links = model_.links_;
  const std::vector<Joint>& joints = model_.joints_;
  int tip = -1;
  if (!selection.tip_link.empty()) {
    tip = model_.FindLink(selection.tip_link);
    if (tip < 0) {
      std::vector<std::string> names;
      for (const Link& link : links) names.push_back(link.name);
      Error(
          where,
          "unknown tip link " + Quoted(selection.tip_link) + "; the links are: " + JoinNames(names),
          diagnostics);
    }
  }
  if (!selection.active_joints.empty())
    return ListedActiveJoints(selection, tip, where, diagnostics);
  if (tip >= 0) return PathJoints(tip);
  std::vector<int> active;
  if (!selection.tip_link.empty()) return active;
  // A serial chain: no link with two child joints.
  std::vector<int> children(links.size(), 0);
  for (const Joint& joint : joints) {
    if (++children[joint.parent_link] == 2) {
      Error(where,
            "robot " + Quoted(model_.name_) + " is a tree (link " +
                Quoted(links[joint.parent_link].name) +
                " has several child joints): choose a tip link or list the active joints",
            diagnostics);
      return std::nullopt;
    }
  }
  for (int link : model_.topological_links_) {
    const int j = links[link].parent_joint;
    if (j >= 0 && IsMovable(joints[j].type)) active.push_back(j);
  }
  return active;
}

std::vector<int> RobotModelBuilder::ListedActiveJoints(const ActiveJointSelection& selection,
                                                       int tip, const SourceLocation& where,
                                                       Diagnostics* diagnostics) {
  const std::vector<Joint>& joints = model_.joints_;
  std::vector<int> active;
  std::set<int> seen;
  for (const std::string& name : selection.active_joints) {
    const int j = FindMovableJoint(name, "active", where, diagnostics);
    if (j < 0) continue;
    if (!seen.insert(j).second) {
      Error(where, "joint " + Quoted(name) + " is listed twice in the active joints", diagnostics);
      continue;
    }
    if (tip >= 0 && !model_.IsAncestorLink(joints[j].child_link, tip)) {
      Error(where,
            "active joint " + Quoted(name) + " is not on the path from the root link " +
                Quoted(model_.links_[model_.root_link_].name) + " to the tip link " +
                Quoted(selection.tip_link),
            diagnostics);
      continue;
    }
    active.push_back(j);
  }
  return active;
}

std::set<int> RobotModelBuilder::ApplyLockedPositions(const ActiveJointSelection& selection,
                                                      const SourceLocation& where,
                                                      Diagnostics* diagnostics) {
  const std::vector<Joint>& joints = model_.joints_;
  model_.locked_positions_.assign(joints.size(), 0.0);
  std::set<int> locked_seen;
  for (const auto& [name, value] : selection.locked_positions) {
    const int j = FindMovableJoint(name, "locked", where, diagnostics);
    if (j < 0) continue;
    if (model_.dof_of_joint_[j] >= 0) {
      Error(where, "joint " + Quoted(name) + " is active and cannot be locked", diagnostics);
      continue;
    }
    if (!locked_seen.insert(j).second) {
      Error(where, "joint " + Quoted(name) + " is locked twice", diagnostics);
      continue;
    }
    const JointLimits& limits = joints[j].limits;
    if (!std::isfinite(value)) {
      Error(where,
            "locked position of joint " + Quoted(name) + " must be finite, got " +
                FormatShortest(value),
            diagnostics);
      continue;
    }
    if (limits.has_position && (value < limits.lower || value > limits.upper)) {
      Error(where,
            "locked position " + FormatShortest(value) + " of joint " + Quoted(name) +
                " is outside its limits [" + FormatShortest(limits.lower) + ", " +
                FormatShortest(limits.upper) + "]",
            diagnostics);
      continue;
    }
    model_.locked_positions_[j] = value;
  }
  return locked_seen;
}

void RobotModelBuilder::CheckDefaultLockedPositions(const std::set<int>& locked,
                                                    const SourceLocation& where,
                                                    Diagnostics* diagnostics) const {
  // Movable joints that are neither active nor explicitly locked stay at 0, which must be
  // inside their limits.
  const std::vector<Joint>& joints = model_.joints_;
  for (size_t j = 0; j < joints.size(); ++j) {
    const JointLimits& limits = joints[j].limits;
    if (!IsMovable(joints[j].type) || model_.dof_of_joint_[j] >= 0 ||
        locked.count(static_cast<int>(j)) > 0 || !limits.has_position) {
      continue;
    }
    if (0.0 < limits.lower || 0.0 > limits.upper) {
      Error(where,
            "joint " + Quoted(joints[j].name) +
                " is not active and its default locked position "
                "0 is outside its limits [" +
                FormatShortest(limits.lower) + ", " + FormatShortest(limits.upper) +
                "]; give it a locked position",
            diagnostics);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Shared checks

void CheckJointLimits(const RobotModelBuilder& builder, const std::string& joint_name,
                      JointType type, const JointLimits& limits, const SourceLocation& where,
                      Diagnostics* diagnostics) {
  const std::string joint = "joint " + Quoted(joint_name);
  auto check_finite = [&](bool has, double value, const char* what) {
    if (has && !std::isfinite(value)) {
      builder.Error(where,
                    joint + ": " + what + " limit must be finite, got " + FormatShortest(value),
                    diagnostics);
      return false;
    }
    return true;
  };
  if (limits.has_position && type != JointType::kContinuous) {
    const bool lower_ok = check_finite(true, limits.lower, "lower");
    const bool upper_ok = check_finite(true, limits.upper, "upper");
    if (lower_ok && upper_ok && limits.lower > limits.upper) {
      builder.Error(where,
                    joint + ": lower limit " + FormatShortest(limits.lower) +
                        " is greater than upper limit " + FormatShortest(limits.upper),
                    diagnostics);
    }
  }
  if (check_finite(limits.has_velocity, limits.velocity, "velocity") && limits.has_velocity &&
      IsMovable(type) && !(limits.velocity > 0.0)) {
    builder.Error(where,
                  joint + ": velocity limit must be > 0, got " + FormatShortest(limits.velocity),
                  diagnostics);
  }
  if (check_finite(limits.has_effort, limits.effort, "effort") && limits.has_effort &&
      limits.effort < 0.0) {
    builder.Error(where,
                  joint + ": effort limit must be >= 0, got " + FormatShortest(limits.effort),
                  diagnostics);
  }
}

void CheckAndNormaliseAxis(const RobotModelBuilder& builder, const std::string& joint_name,
                           JointType type, Eigen::Vector3d* axis, const SourceLocation& where,
                           Diagnostics* diagnostics) {
  if (!IsMovable(type)) return;
  if (!axis->allFinite()) {
    builder.Error(where, "joint " + Quoted(joint_name) + ": axis must be finite", diagnostics);
    return;
  }
  const double norm = axis->norm();
  if (norm < 1e-12) {
    builder.Error(where, "joint " + Quoted(joint_name) + ": axis must not be zero", diagnostics);
    return;
  }
  *axis /= norm;
}

void CheckShape(const RobotModelBuilder& builder, const std::string& owner, const Shape& shape,
                const SourceLocation& where, Diagnostics* diagnostics) {
  auto positive = [&](double value, const char* what) {
    if (!std::isfinite(value) || !(value > 0.0)) {
      builder.Error(where,
                    owner + ": " + what + " must be > 0 and finite, got " + FormatShortest(value),
                    diagnostics);
    }
  };
  switch (shape.kind) {
    case ShapeKind::kBox:
      positive(shape.size.x(), "box size x");
      positive(shape.size.y(), "box size y");
      positive(shape.size.z(), "box size z");
      break;
    case ShapeKind::kSphere:
      positive(shape.radius, "sphere radius");
      break;
    case ShapeKind::kCylinder:
      positive(shape.radius, "cylinder radius");
      positive(shape.length, "cylinder length");
      break;
    case ShapeKind::kCapsule:
      positive(shape.radius, "capsule radius");
      if (!std::isfinite(shape.length) || shape.length < 0.0) {
        builder.Error(
            where,
            owner + ": capsule length must be >= 0 and finite, got " + FormatShortest(shape.length),
            diagnostics);
      }
      break;
    case ShapeKind::kHalfSpace:
      if (!shape.normal.allFinite() || std::abs(shape.normal.norm() - 1.0) > 1e-9 ||
          !std::isfinite(shape.offset)) {
        builder.Error(where, owner + ": half-space normal must be a finite unit vector",
                      diagnostics);
      }
      break;
    case ShapeKind::kMesh: {
      positive(shape.mesh_scale.x(), "mesh scale x");
      positive(shape.mesh_scale.y(), "mesh scale y");
      positive(shape.mesh_scale.z(), "mesh scale z");
      std::error_code error;
      if (!std::filesystem::is_regular_file(shape.mesh_path, error)) {
        builder.Error(where, owner + ": mesh file '" + shape.mesh_path + "' does not exist",
                      diagnostics);
      }
      break;
    }
  }
}

void CheckOrigin(const RobotModelBuilder& builder, const std::string& owner,
                 const Eigen::Isometry3d& origin, const SourceLocation& where,
                 Diagnostics* diagnostics) {
  if (!origin.matrix().allFinite()) {
    builder.Error(where, owner + ": origin must be finite", diagnostics);
    return;
  }
  const Eigen::Matrix3d r = origin.linear();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-9) || r.determinant() < 0) {
    builder.Error(where, owner + ": origin rotation is not a rotation", diagnostics);
  }
}

// ---------------------------------------------------------------------------------------
// Inline chains

LoadResult<RobotModel> RobotModel::FromChain(const ChainSpec& chain,
                                             const ActiveJointSelection& selection) {
  LoadResult<RobotModel> result;
  RobotModelBuilder builder(chain.name, chain.where.file, "");
  Link base;
  base.name = chain.base_link;
  base.collisions = chain.base_collisions;
  base.where = chain.where;
  int previous = builder.AddLink(std::move(base));
  auto check_collisions = [&](const std::vector<CollisionElement>& collisions,
                              const std::string& link_name) {
    for (const CollisionElement& element : collisions) {
      const std::string owner =
          (element.name.empty() ? std::string("collision") : "collision " + Quoted(element.name)) +
          " of link " + Quoted(link_name);
      CheckShape(builder, owner, element.shape, element.where, &result.diagnostics);
      CheckOrigin(builder, owner, element.origin, element.where, &result.diagnostics);
    }
  };
  check_collisions(chain.base_collisions, chain.base_link);
  for (const ChainJointSpec& spec : chain.joints) {
    Link link;
    link.name = spec.link;
    link.collisions = spec.collisions;
    link.where = spec.where;
    check_collisions(spec.collisions, spec.link);
    const int child = builder.AddLink(std::move(link));
    Joint joint;
    joint.name = spec.name;
    joint.type = spec.type;
    joint.parent_link = previous;
    joint.child_link = child;
    joint.origin = spec.origin;
    joint.axis = spec.axis;
    joint.limits = spec.limits;
    joint.where = spec.where;
    if (spec.type == JointType::kContinuous && spec.limits.has_position) {
      builder.Error(spec.where,
                    "joint " + Quoted(spec.name) +
                        ": a continuous joint has no position limits (use a revolute joint)",
                    &result.diagnostics);
    }
    CheckOrigin(builder, "joint " + Quoted(spec.name), spec.origin, spec.where,
                &result.diagnostics);
    CheckAndNormaliseAxis(builder, spec.name, spec.type, &joint.axis, spec.where,
                          &result.diagnostics);
    CheckJointLimits(builder, spec.name, spec.type, joint.limits, spec.where, &result.diagnostics);
    builder.AddJoint(std::move(joint));
    previous = child;
  }
  result.value = builder.Build(selection, chain.where, &result.diagnostics);
  return result;
}

}  // namespace ccert::model
