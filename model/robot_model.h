// The robot: links, joints and their collision elements, loaded from URDF or built from an
// inline chain description. Immutable once built; kinematics writes into a separate
// KinematicsWorkspace (model/kinematics.h). No urdfdom or FCL type appears here.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/diagnostics.h"
#include "model/package_path.h"
#include "model/shape.h"

namespace ccert::model {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// Returns "revolute", "continuous", "prismatic" or "fixed".
const char* JointTypeName(JointType type);

/// Limits of one joint as the robot description gives them. Units [rad], [rad/s], [N·m]
/// for revolute joints, [m], [m/s], [N] for prismatic ones. Absent limits are infinite and
/// their has_* flag is false.
struct JointLimits {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double lower = -kInf;
  double upper = kInf;
  double velocity = kInf;
  double effort = kInf;
  bool has_position = false;
  bool has_velocity = false;
  bool has_effort = false;
  /// URDF <safety_controller soft_lower_limit soft_upper_limit k_position k_velocity>, when
  /// the joint has one. The soft limits [rad] or [m] count only when written
  /// (has_soft_lower, has_soft_upper); URDF's default for an absent one is 0.
  bool has_safety_controller = false;
  bool has_soft_lower = false;
  bool has_soft_upper = false;
  double soft_lower = 0.0;
  double soft_upper = 0.0;
  double k_position = 0.0;
  double k_velocity = 0.0;
  SourceLocation safety_where;  // the <safety_controller> element
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  // index into RobotModel::links()
  int child_link = -1;
  // Transform from the parent link frame to the child link frame at zero displacement.
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the child (joint) frame
  JointLimits limits;
  SourceLocation where;
};

struct Link {
  std::string name;
  int parent_joint = -1;  // index into RobotModel::joints(); -1 for the root link
  std::vector<CollisionElement> collisions;
  SourceLocation where;
};

/// Which joints move. Empty `active_joints` means: every movable joint on the path from
/// the root to `tip_link` (or, when `tip_link` is empty, every movable joint of a serial
/// chain; a branching tree then needs a tip or an explicit list). Joints that are movable
/// but not active stay at `locked_positions` (by joint name, default 0).
struct ActiveJointSelection {
  std::string tip_link;
  std::vector<std::string> active_joints;
  std::vector<std::pair<std::string, double>> locked_positions;
  /// Where the selection was written (a case file), for diagnostics about it; when empty,
  /// they cite the robot description.
  SourceLocation where;
};

/// One joint of an inline chain (case files use this): a joint moving `link` relative to
/// the previous link of the chain (or the base for the first entry).
struct ChainJointSpec {
  std::string name;
  std::string link;
  JointType type = JointType::kRevolute;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  JointLimits limits;
  std::vector<CollisionElement> collisions;  // of `link`
  SourceLocation where;
};

struct ChainSpec {
  std::string name;
  std::string base_link = "base";
  std::vector<CollisionElement> base_collisions;
  std::vector<ChainJointSpec> joints;
  SourceLocation where;
};

/// Size limits of a robot description (cases/README.md states them). Each is far above real
/// robots (a humanoid has ~60 joints, its URDF without meshes a few hundred kB) and keeps
/// loading and analysis bounded: beyond them the loaders report a located error.
inline constexpr long kMaxUrdfBytes = 16L * 1024 * 1024;  // URDF file size [bytes]
inline constexpr int kMaxRobotJoints = 1000;              // joints of a URDF or an inline chain
inline constexpr int kMaxRobotLinks = 1001;               // links of a URDF (a chain: joints + 1)
inline constexpr int kMaxActiveJoints = 500;              // active joints, the length of q

/// A kinematic tree with a chosen set of active joints (the degrees of freedom of q).
class RobotModel {
 public:
  /// Loads a URDF file. Errors (missing file, malformed XML, unknown tip or joint names,
  /// inverted or negative limits, unsupported or broken geometry, meshes that do not load)
  /// are collected in the result's diagnostics with file and, where known, line and column.
  /// Mesh files are resolved relative to the URDF's folder, `file://` as a path, and
  /// `package://PKG/…` through `packages` (null: PackageSearch::FromEnvironment()). A xacro
  /// file (named *.xacro, or with xmlns:xacro, ${…} or $(…)) is an error saying to run xacro.
  static LoadResult<RobotModel> FromUrdfFile(const std::string& path,
                                             const ActiveJointSelection& selection = {},
                                             const PackageSearch* packages = nullptr);
  /// As FromUrdfFile, from text; `file_name` is used in diagnostics and to resolve meshes.
  static LoadResult<RobotModel> FromUrdfString(const std::string& xml, const std::string& file_name,
                                               const ActiveJointSelection& selection = {},
                                               const PackageSearch* packages = nullptr);
  /// Builds a serial chain. All joints of the chain are active unless `selection` says
  /// otherwise.
  static LoadResult<RobotModel> FromChain(const ChainSpec& chain,
                                          const ActiveJointSelection& selection = {});

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int root_link() const { return root_link_; }

  /// Number of active joints (the size of q).
  int num_dofs() const { return static_cast<int>(active_joints_.size()); }
  /// Joint indices (into joints()) of the active joints, in the order of q.
  const std::vector<int>& active_joints() const { return active_joints_; }
  /// Displacement of every movable joint that is not active, by joint index (0 for the
  /// active and fixed joints).
  const std::vector<double>& locked_positions() const { return locked_positions_; }
  /// For each joint index: its position in q, or -1 when it is not active.
  const std::vector<int>& dof_of_joint() const { return dof_of_joint_; }
  /// Links in an order where every parent comes before its children.
  const std::vector<int>& topological_links() const { return topological_links_; }

  /// Index of the link / joint with that name, or -1.
  int FindLink(std::string_view name) const;
  int FindJoint(std::string_view name) const;
  /// True when `ancestor` is on the path from the root to `link` (or equal to it).
  bool IsAncestorLink(int ancestor, int link) const;

  /// Name of the active joint number `dof`.
  const std::string& dof_name(int dof) const { return joints_[active_joints_[dof]].name; }
  /// Limits of the active joint number `dof`.
  const JointLimits& dof_limits(int dof) const { return joints_[active_joints_[dof]].limits; }

 private:
  friend class RobotModelBuilder;
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  int root_link_ = 0;
  std::vector<int> active_joints_;
  std::vector<double> locked_positions_;
  std::vector<int> dof_of_joint_;
  std::vector<int> topological_links_;
};

}  // namespace ccert::model
