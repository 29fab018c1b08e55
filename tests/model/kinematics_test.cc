// Tests of forward kinematics and point Jacobians: closed forms (planar arm), the published
// DH tables (UR5e, Panda), central finite differences on every bundled robot, active
// subsets with locked joints, misuse, and that the hot calls do not allocate.
#include "model/kinematics.h"

#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model/robot_model.h"

// Heap allocations are counted by interposing malloc (glibc's documented way to replace
// it): Eigen allocates through malloc, not operator new, so counting operator new alone
// would miss a VectorXd temporary. Counting is on only inside CountAllocations.
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void __libc_free(void* pointer);
}

namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

extern "C" {
void* malloc(size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(pointer, size);
}
void free(void* pointer) { __libc_free(pointer); }
}

namespace ccert::model {
namespace {

const std::string kRobots = std::string(CCERT_SOURCE_DIR) + "/cases/robots/";

template <typename F>
long CountAllocations(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations;
}

RobotModel Load(const std::string& file, const ActiveJointSelection& selection = {}) {
  LoadResult<RobotModel> result = RobotModel::FromUrdfFile(kRobots + file, selection);
  EXPECT_TRUE(result.ok()) << result.diagnostics.Format();
  return std::move(*result.value);
}

// A chain with every joint kind, skewed axes and rotated origins, to exercise what the
// bundled robots do not (prismatic, continuous, fixed in the middle).
RobotModel MixedChain() {
  ChainSpec chain;
  chain.name = "mixed";
  const JointType types[] = {JointType::kRevolute,   JointType::kPrismatic, JointType::kFixed,
                             JointType::kContinuous, JointType::kPrismatic, JointType::kRevolute};
  for (int i = 0; i < 6; ++i) {
    ChainJointSpec joint;
    joint.name = "j" + std::to_string(i);
    joint.link = "l" + std::to_string(i);
    joint.type = types[i];
    joint.origin.translation() = Eigen::Vector3d(0.1 * i, 0.2, -0.05 * i);
    joint.origin.linear() =
        Eigen::AngleAxisd(0.3 + i, Eigen::Vector3d(1, -2, 0.5 * i).normalized()).toRotationMatrix();
    joint.axis = Eigen::Vector3d(0.2 * i, 1.0, -0.7);  // normalised by the builder
    if (types[i] == JointType::kRevolute || types[i] == JointType::kPrismatic) {
      joint.limits.lower = -1.0;
      joint.limits.upper = 1.0;
      joint.limits.has_position = true;
    }
    chain.joints.push_back(joint);
  }
  LoadResult<RobotModel> result = RobotModel::FromChain(chain);
  EXPECT_TRUE(result.ok()) << result.diagnostics.Format();
  return std::move(*result.value);
}

Eigen::VectorXd RandomQ(const RobotModel& robot, std::mt19937* rng) {
  Eigen::VectorXd q(robot.num_dofs());
  for (int i = 0; i < robot.num_dofs(); ++i) {
    const JointLimits& limits = robot.dof_limits(i);
    const double lower = limits.has_position ? std::max(limits.lower, -M_PI) : -M_PI;
    const double upper = limits.has_position ? std::min(limits.upper, M_PI) : M_PI;
    q[i] = std::uniform_real_distribution<double>(lower, upper)(*rng);
  }
  return q;
}

Eigen::Isometry3d Pose(const RobotModel& robot, const Eigen::VectorXd& q, int link) {
  KinematicsWorkspace workspace(robot);
  ComputeLinkPoses(robot, q, &workspace);
  return LinkPose(workspace, link);
}

Eigen::Vector3d RotationLog(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd angle_axis(r);
  return angle_axis.angle() * angle_axis.axis();
}

void ExpectJacobianMatchesFiniteDifferences(const RobotModel& robot, const std::string& label) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> offset(-0.2, 0.2);
  KinematicsWorkspace workspace(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, robot.num_dofs());
  Eigen::Matrix<double, 3, Eigen::Dynamic> linear(3, robot.num_dofs());
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomQ(robot, &rng);
    ComputeLinkPoses(robot, q, &workspace);
    for (int link = 0; link < static_cast<int>(robot.links().size()); ++link) {
      SCOPED_TRACE(label + " link " + robot.links()[link].name + " trial " + std::to_string(trial));
      const Eigen::Vector3d local(offset(rng), offset(rng), offset(rng));
      const Eigen::Vector3d point = LinkPose(workspace, link) * local;
      PointJacobian(robot, workspace, link, point, jacobian);
      LinearPointJacobian(robot, workspace, link, point, linear);
      EXPECT_EQ(linear, jacobian.topRows<3>());
      for (int dof = 0; dof < robot.num_dofs(); ++dof) {
        Eigen::VectorXd plus = q, minus = q;
        plus[dof] += h;
        minus[dof] -= h;
        const Eigen::Isometry3d pose_plus = Pose(robot, plus, link);
        const Eigen::Isometry3d pose_minus = Pose(robot, minus, link);
        Eigen::Matrix<double, 6, 1> expected;
        expected.head<3>() = (pose_plus * local - pose_minus * local) / (2 * h);
        expected.tail<3>() =
            RotationLog(pose_plus.linear() * pose_minus.linear().transpose()) / (2 * h);
        const double tolerance = 1e-6 * std::max(1.0, expected.norm());
        EXPECT_LE((jacobian.col(dof) - expected).norm(), tolerance)
            << "dof " << dof << "\nanalytic " << jacobian.col(dof).transpose()
            << "\nfinite differences " << expected.transpose();
      }
    }
  }
}

TEST(Kinematics, PlanarArmMatchesTheClosedForm) {
  const RobotModel arm = Load("planar_3dof.urdf");
  KinematicsWorkspace workspace(arm);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomQ(arm, &rng);
    ComputeLinkPoses(arm, q, &workspace);
    const double a1 = q[0], a12 = q[0] + q[1], a123 = q[0] + q[1] + q[2];
    const Eigen::Vector3d elbow(0.5 * std::cos(a1), 0.5 * std::sin(a1), 0);
    const Eigen::Vector3d wrist =
        elbow + Eigen::Vector3d(0.4 * std::cos(a12), 0.4 * std::sin(a12), 0);
    const Eigen::Vector3d tip =
        wrist + Eigen::Vector3d(0.3 * std::cos(a123), 0.3 * std::sin(a123), 0);
    EXPECT_TRUE(LinkPose(workspace, arm.FindLink("link2")).translation().isApprox(elbow, 1e-12));
    EXPECT_TRUE(LinkPose(workspace, arm.FindLink("link3")).translation().isApprox(wrist, 1e-12));
    const Eigen::Isometry3d tool = LinkPose(workspace, arm.FindLink("tool"));
    EXPECT_TRUE(tool.translation().isApprox(tip, 1e-12));
    EXPECT_TRUE(tool.linear().isApprox(
        Eigen::AngleAxisd(a123, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
    // Closed-form Jacobian of the tip: d tip / d q_i = z × (tip − joint_i).
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, 3);
    PointJacobian(arm, workspace, arm.FindLink("tool"), tip, jacobian);
    EXPECT_NEAR(jacobian(0, 0), -tip.y(), 1e-12);
    EXPECT_NEAR(jacobian(1, 0), tip.x(), 1e-12);
    EXPECT_NEAR(jacobian(0, 2), -(tip - wrist).y(), 1e-12);
    EXPECT_NEAR(jacobian(1, 2), (tip - wrist).x(), 1e-12);
    EXPECT_TRUE(jacobian.row(5).isApprox(Eigen::RowVector3d(1, 1, 1)));
  }
}

TEST(Kinematics, JacobiansMatchCentralFiniteDifferencesOnEveryBundledRobot) {
  for (const char* file :
       {"planar_3dof.urdf", "arm_6dof.urdf", "panda.urdf", "ur5e.urdf", "mesh_arm.urdf"}) {
    ExpectJacobianMatchesFiniteDifferences(Load(file), file);
  }
  ExpectJacobianMatchesFiniteDifferences(MixedChain(), "mixed chain");
}

Eigen::Isometry3d Rz(double angle) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
}
Eigen::Isometry3d Rx(double angle) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
}
Eigen::Isometry3d Tx(double x) { return Eigen::Isometry3d(Eigen::Translation3d(x, 0, 0)); }
Eigen::Isometry3d Tz(double z) { return Eigen::Isometry3d(Eigen::Translation3d(0, 0, z)); }

TEST(Kinematics, Ur5eMatchesUniversalRobotsDhTable) {
  const RobotModel ur5e = Load("ur5e.urdf");
  const double d[] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  const double a[] = {0, -0.425, -0.3922, 0, 0, 0};
  const double alpha[] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomQ(ur5e, &rng);
    Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 6; ++i) expected = expected * Rz(q[i]) * Tz(d[i]) * Tx(a[i]) * Rx(alpha[i]);
    const Eigen::Isometry3d tool0 = Pose(ur5e, q, ur5e.FindLink("tool0"));
    EXPECT_TRUE(tool0.matrix().isApprox(expected.matrix(), 1e-12));
  }
}

TEST(Kinematics, PandaMatchesFrankasModifiedDhTable) {
  const RobotModel panda = Load("panda.urdf");
  const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomQ(panda, &rng);
    Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 7; ++i) expected = expected * Rx(alpha[i]) * Tx(a[i]) * Rz(q[i]) * Tz(d[i]);
    expected = expected * Tz(0.107);  // flange
    const Eigen::Isometry3d flange = Pose(panda, q, panda.FindLink("panda_link8"));
    EXPECT_TRUE(flange.matrix().isApprox(expected.matrix(), 1e-12));
  }
}

TEST(Kinematics, ActiveSubsetWithLockedJointsEqualsTheFullArmAtTheLockedPositions) {
  ActiveJointSelection selection;
  selection.active_joints = {"joint2", "joint3", "joint5"};
  selection.locked_positions = {{"joint1", 0.1}, {"joint4", 0.3}, {"joint6", -0.2}};
  const RobotModel subset = Load("arm_6dof.urdf", selection);
  const RobotModel full = Load("arm_6dof.urdf");
  ASSERT_EQ(subset.num_dofs(), 3);
  KinematicsWorkspace subset_workspace(subset);
  KinematicsWorkspace full_workspace(full);
  Eigen::Matrix<double, 6, Eigen::Dynamic> subset_jacobian(6, 3);
  Eigen::Matrix<double, 6, Eigen::Dynamic> full_jacobian(6, 6);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomQ(subset, &rng);
    Eigen::VectorXd q_full(6);
    q_full << 0.1, q[0], q[1], 0.3, q[2], -0.2;
    ComputeLinkPoses(subset, q, &subset_workspace);
    ComputeLinkPoses(full, q_full, &full_workspace);
    for (size_t link = 0; link < full.links().size(); ++link) {
      EXPECT_TRUE(subset_workspace.link_poses()[link].matrix().isApprox(
          full_workspace.link_poses()[link].matrix(), 1e-12));
    }
    const int tool = full.FindLink("tool");
    const Eigen::Vector3d point = LinkPose(full_workspace, tool).translation();
    PointJacobian(subset, subset_workspace, tool, point, subset_jacobian);
    PointJacobian(full, full_workspace, tool, point, full_jacobian);
    EXPECT_TRUE(subset_jacobian.col(0).isApprox(full_jacobian.col(1), 1e-12));
    EXPECT_TRUE(subset_jacobian.col(1).isApprox(full_jacobian.col(2), 1e-12));
    EXPECT_TRUE(subset_jacobian.col(2).isApprox(full_jacobian.col(4), 1e-12));
  }
}

TEST(Kinematics, Joints2And3And5OfTheSixDofArmMoveTheToolInTheYZPlane) {
  ActiveJointSelection selection;
  selection.active_joints = {"joint2", "joint3", "joint5"};
  selection.locked_positions = {{"joint6", 0.7}};  // joints 1 and 4 stay at 0
  const RobotModel arm = Load("arm_6dof.urdf", selection);
  KinematicsWorkspace workspace(arm);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, 3);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 5; ++trial) {
    ComputeLinkPoses(arm, RandomQ(arm, &rng), &workspace);
    const int tool = arm.FindLink("tool");
    PointJacobian(arm, workspace, tool, LinkPose(workspace, tool).translation(), jacobian);
    EXPECT_NEAR(jacobian.row(0).norm(), 0.0, 1e-12);  // no motion along x
    EXPECT_GT(jacobian.middleRows<2>(1).norm(), 0.1);
    EXPECT_TRUE(jacobian.row(3).isApprox(Eigen::RowVector3d(1, 1, 1)));  // ω about x
  }
}

TEST(Kinematics, JacobianColumnsOfJointsThatDoNotMoveTheLinkAreZero) {
  const RobotModel panda = Load("panda.urdf");
  KinematicsWorkspace workspace(panda);
  std::mt19937 rng(5);
  ComputeLinkPoses(panda, RandomQ(panda, &rng), &workspace);
  const int link3 = panda.FindLink("panda_link3");
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, 7);
  PointJacobian(panda, workspace, link3, Eigen::Vector3d(0.1, 0.2, 0.3), jacobian);
  EXPECT_GT(jacobian.leftCols<3>().norm(), 0.1);
  EXPECT_EQ(jacobian.rightCols<4>().norm(), 0.0);
  EXPECT_TRUE(workspace.DofMovesLink(2, link3));
  EXPECT_FALSE(workspace.DofMovesLink(3, link3));
}

TEST(Kinematics, ComputeLinkPosesAndJacobiansDoNotAllocate) {
  const RobotModel panda = Load("panda.urdf");
  KinematicsWorkspace workspace(panda);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, 7);
  Eigen::Matrix<double, 3, Eigen::Dynamic> linear(3, 7);
  Eigen::Matrix<double, 6, Eigen::Dynamic> wide(6, 10);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, -0.5);
  const Eigen::Vector3d point(0.3, 0.1, 0.5);
  // Sanity check that the counter sees Eigen's heap: a VectorXd copy allocates.
  EXPECT_GT(CountAllocations([&] {
              Eigen::VectorXd copy = q;
              EXPECT_EQ(copy.size(), 7);
            }),
            0);
  EXPECT_EQ(CountAllocations([&] {
              for (int i = 0; i < 10; ++i) {
                ComputeLinkPoses(panda, q, &workspace);
                PointJacobian(panda, workspace, 7, point, jacobian);
                PointJacobian(panda, workspace, 5, point, wide.middleCols(2, 7));
                LinearPointJacobian(panda, workspace, 6, point, linear);
              }
            }),
            0);
}

TEST(Kinematics, ThrowsOnCallerMisuse) {
  const RobotModel panda = Load("panda.urdf");
  const RobotModel ur5e = Load("ur5e.urdf");
  KinematicsWorkspace workspace(panda);
  EXPECT_THROW(ComputeLinkPoses(panda, Eigen::VectorXd::Zero(6), &workspace),
               std::invalid_argument);
  EXPECT_THROW(ComputeLinkPoses(panda, Eigen::VectorXd::Constant(7, NAN), &workspace),
               std::invalid_argument);
  EXPECT_THROW(ComputeLinkPoses(ur5e, Eigen::VectorXd::Zero(6), &workspace), std::invalid_argument);
  EXPECT_THROW(ComputeLinkPoses(panda, Eigen::VectorXd::Zero(7), nullptr), std::invalid_argument);
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrong(6, 6);
  EXPECT_THROW(PointJacobian(panda, workspace, 1, Eigen::Vector3d::Zero(), wrong),
               std::invalid_argument);
  Eigen::Matrix<double, 6, Eigen::Dynamic> right(6, 7);
  EXPECT_THROW(PointJacobian(panda, workspace, 99, Eigen::Vector3d::Zero(), right),
               std::invalid_argument);
  EXPECT_THROW(LinkPose(workspace, -1), std::out_of_range);
}

TEST(Kinematics, NewWorkspaceHoldsThePosesAtZero) {
  const RobotModel arm = Load("planar_3dof.urdf");
  const KinematicsWorkspace workspace(arm);
  EXPECT_EQ(workspace.q(), Eigen::VectorXd::Zero(3));
  EXPECT_TRUE(LinkPose(workspace, arm.FindLink("tool"))
                  .translation()
                  .isApprox(Eigen::Vector3d(1.2, 0, 0), 1e-15));
}

}  // namespace
}  // namespace ccert::model
