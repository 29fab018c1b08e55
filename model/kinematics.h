// Forward kinematics and point Jacobians of a RobotModel, Pinocchio-style: the model is
// immutable, every result of a query lives in a KinematicsWorkspace that is allocated once
// and then reused by hot loops (no heap allocation in ComputeLinkPoses or PointJacobian).
// Depends only on model/robot_model.h and Eigen.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/robot_model.h"

namespace ccert::model {

/// Preallocated storage for the kinematics of one RobotModel: world poses of every link,
/// world axes and origins of every joint, and which active joints move which link.
/// A workspace belongs to the model it was built from (same number of links and dofs);
/// passing it with another model throws std::invalid_argument.
class KinematicsWorkspace {
 public:
  /// Allocates everything for `model`. The poses are those of q = 0 until
  /// ComputeLinkPoses is called.
  explicit KinematicsWorkspace(const RobotModel& model);

  int num_links() const { return static_cast<int>(link_poses_.size()); }
  int num_dofs() const { return static_cast<int>(q_.size()); }
  /// The configuration of the last ComputeLinkPoses [rad] or [m].
  const Eigen::VectorXd& q() const { return q_; }
  /// World poses of every link (index as RobotModel::links()) at q().
  const std::vector<Eigen::Isometry3d>& link_poses() const { return link_poses_; }
  /// World position of joint `joint`'s frame origin and its unit axis in world coordinates
  /// at q() [m], unitless.
  const Eigen::Vector3d& joint_origin_world(int joint) const { return joint_origins_[joint]; }
  const Eigen::Vector3d& joint_axis_world(int joint) const { return joint_axes_[joint]; }
  /// True when active joint `dof` is on the path from the root to `link` (so it moves it).
  bool DofMovesLink(int dof, int link) const {
    return moves_[static_cast<size_t>(link) * static_cast<size_t>(num_dofs()) +
                  static_cast<size_t>(dof)] != 0;
  }

 private:
  friend void ComputeLinkPoses(const RobotModel& model, const Eigen::VectorXd& q,
                               KinematicsWorkspace* workspace);
  Eigen::VectorXd q_;
  std::vector<Eigen::Isometry3d> link_poses_;
  std::vector<Eigen::Vector3d> joint_origins_;
  std::vector<Eigen::Vector3d> joint_axes_;
  std::vector<char> moves_;  // num_links × num_dofs, row-major
};

/// Computes the world pose of every link at configuration `q` (num_dofs() entries, [rad]
/// for revolute/continuous, [m] for prismatic joints; joints that are not active sit at
/// RobotModel::locked_positions()). The root link is at the world origin. Exact (up to
/// floating point). Does not allocate. Throws std::invalid_argument when q has the wrong
/// size, contains a non-finite value, or the workspace does not belong to the model.
void ComputeLinkPoses(const RobotModel& model, const Eigen::VectorXd& q,
                      KinematicsWorkspace* workspace);

/// World pose of link `link` at the last computed q. Throws std::out_of_range on a bad
/// index.
const Eigen::Isometry3d& LinkPose(const KinematicsWorkspace& workspace, int link);

/// Geometric Jacobian of the point `point_world` [m] (world coordinates, rigidly attached
/// to `link`) at the last computed q: 6 × num_dofs, rows 0–2 the linear velocity of the
/// point [m/s per rad/s or m/s], rows 3–5 the angular velocity of `link` [rad/s per unit],
/// both in the world frame. Columns of joints that do not move `link` are zero. Exact.
/// Does not allocate. Throws std::invalid_argument on a wrong jacobian size, a bad link
/// index, or a workspace of another model.
void PointJacobian(const RobotModel& model, const KinematicsWorkspace& workspace, int link,
                   const Eigen::Vector3d& point_world,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian);

/// The linear rows (0–2) of PointJacobian only: 3 × num_dofs. Same contract.
void LinearPointJacobian(const RobotModel& model, const KinematicsWorkspace& workspace, int link,
                         const Eigen::Vector3d& point_world,
                         Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jacobian);

}  // namespace ccert::model
