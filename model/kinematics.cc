#include "model/kinematics.h"

#include <stdexcept>
#include <string>

namespace ccert::model {
namespace {

void CheckWorkspace(const RobotModel& model, const KinematicsWorkspace& workspace) {
  if (workspace.num_links() != static_cast<int>(model.links().size()) ||
      workspace.num_dofs() != model.num_dofs()) {
    throw std::invalid_argument("KinematicsWorkspace was built for another RobotModel");
  }
}

void CheckLink(const KinematicsWorkspace& workspace, int link) {
  if (link < 0 || link >= workspace.num_links()) {
    throw std::invalid_argument("link index " + std::to_string(link) + " out of range [0, " +
                                std::to_string(workspace.num_links()) + ")");
  }
}

bool IsRevolute(JointType type) {
  return type == JointType::kRevolute || type == JointType::kContinuous;
}

// PointJacobian (kRows = 6: linear rows over angular rows) and LinearPointJacobian
// (kRows = 3); `caller` names the function in exceptions.
template <int kRows>
void FillPointJacobian(const char* caller, const RobotModel& model,
                       const KinematicsWorkspace& workspace, int link,
                       const Eigen::Vector3d& point_world,
                       Eigen::Ref<Eigen::Matrix<double, kRows, Eigen::Dynamic>> jacobian) {
  CheckWorkspace(model, workspace);
  CheckLink(workspace, link);
  if (jacobian.cols() != model.num_dofs()) {
    throw std::invalid_argument(std::string(caller) + ": jacobian has " +
                                std::to_string(jacobian.cols()) + " columns, the model has " +
                                std::to_string(model.num_dofs()) + " dofs");
  }
  for (int dof = 0; dof < model.num_dofs(); ++dof) {
    if (!workspace.DofMovesLink(dof, link)) {
      jacobian.col(dof).setZero();
      continue;
    }
    const int j = model.active_joints()[dof];
    const Eigen::Vector3d& axis = workspace.joint_axis_world(j);
    const bool revolute = IsRevolute(model.joints()[j].type);
    if (revolute) {
      jacobian.col(dof).template head<3>() =
          axis.cross(point_world - workspace.joint_origin_world(j));
    } else {
      jacobian.col(dof).template head<3>() = axis;
    }
    if constexpr (kRows == 6) {
      if (revolute) {
        jacobian.col(dof).template tail<3>() = axis;
      } else {
        jacobian.col(dof).template tail<3>().setZero();
      }
    }
  }
}

}  // namespace

KinematicsWorkspace::KinematicsWorkspace(const RobotModel& model)
    : q_(Eigen::VectorXd::Zero(model.num_dofs())),
      link_poses_(model.links().size(), Eigen::Isometry3d::Identity()),
      joint_origins_(model.joints().size(), Eigen::Vector3d::Zero()),
      joint_axes_(model.joints().size(), Eigen::Vector3d::UnitZ()),
      moves_(model.links().size() * static_cast<size_t>(model.num_dofs()), 0) {
  const int n = model.num_dofs();
  for (int link = 0; link < static_cast<int>(model.links().size()); ++link) {
    for (int current = link; model.links()[current].parent_joint >= 0;) {
      const Joint& joint = model.joints()[model.links()[current].parent_joint];
      const int dof = model.dof_of_joint()[model.links()[current].parent_joint];
      if (dof >= 0) moves_[static_cast<size_t>(link) * n + dof] = 1;
      current = joint.parent_link;
    }
  }
  ComputeLinkPoses(model, q_, this);
}

void ComputeLinkPoses(const RobotModel& model, const Eigen::VectorXd& q,
                      KinematicsWorkspace* workspace) {
  if (workspace == nullptr) throw std::invalid_argument("ComputeLinkPoses: null workspace");
  CheckWorkspace(model, *workspace);
  if (q.size() != model.num_dofs()) {
    throw std::invalid_argument("ComputeLinkPoses: q has " + std::to_string(q.size()) +
                                " entries, the model has " + std::to_string(model.num_dofs()) +
                                " dofs");
  }
  if (!q.allFinite()) throw std::invalid_argument("ComputeLinkPoses: q is not finite");
  workspace->q_ = q;  // same size: no allocation
  const std::vector<Joint>& joints = model.joints();
  const std::vector<int>& dof_of_joint = model.dof_of_joint();
  const std::vector<double>& locked = model.locked_positions();
  workspace->link_poses_[model.root_link()].setIdentity();
  for (int link : model.topological_links()) {
    const int j = model.links()[link].parent_joint;
    if (j < 0) continue;
    const Joint& joint = joints[j];
    const double x = dof_of_joint[j] >= 0 ? q[dof_of_joint[j]] : locked[j];
    const Eigen::Isometry3d& parent = workspace->link_poses_[joint.parent_link];
    Eigen::Isometry3d& child = workspace->link_poses_[link];
    // Joint frame = parent * origin, then the joint's own motion about/along its axis.
    const Eigen::Matrix3d frame_rotation = parent.linear() * joint.origin.linear();
    const Eigen::Vector3d frame_origin =
        parent.linear() * joint.origin.translation() + parent.translation();
    const Eigen::Vector3d axis_world = frame_rotation * joint.axis;
    workspace->joint_origins_[j] = frame_origin;
    workspace->joint_axes_[j] = axis_world;
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        child.linear() = frame_rotation * Eigen::AngleAxisd(x, joint.axis).toRotationMatrix();
        child.translation() = frame_origin;
        break;
      case JointType::kPrismatic:
        child.linear() = frame_rotation;
        child.translation() = frame_origin + x * axis_world;
        break;
      case JointType::kFixed:
        child.linear() = frame_rotation;
        child.translation() = frame_origin;
        break;
    }
  }
}

const Eigen::Isometry3d& LinkPose(const KinematicsWorkspace& workspace, int link) {
  if (link < 0 || link >= workspace.num_links()) {
    throw std::out_of_range("LinkPose: link index " + std::to_string(link) + " out of range");
  }
  return workspace.link_poses()[link];
}

void PointJacobian(const RobotModel& model, const KinematicsWorkspace& workspace, int link,
                   const Eigen::Vector3d& point_world,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian) {
  FillPointJacobian<6>("PointJacobian", model, workspace, link, point_world, jacobian);
}

void LinearPointJacobian(const RobotModel& model, const KinematicsWorkspace& workspace, int link,
                         const Eigen::Vector3d& point_world,
                         Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jacobian) {
  FillPointJacobian<3>("LinearPointJacobian", model, workspace, link, point_world, jacobian);
}

}  // namespace ccert::model
