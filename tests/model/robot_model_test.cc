// Tests of RobotModel built from inline chains, of ActiveJointSelection (tip link,
// explicit joints, locked positions) and of the name and tree queries.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "model/robot_model.h"

namespace ccert::model {
namespace {

const std::string kRobots = std::string(CCERT_SOURCE_DIR) + "/cases/robots/";

JointLimits Limits(double lower, double upper, double velocity) {
  JointLimits limits;
  limits.lower = lower;
  limits.upper = upper;
  limits.velocity = velocity;
  limits.has_position = true;
  limits.has_velocity = true;
  return limits;
}

// A three-joint chain written like a case file would: j1 (case.yaml:3), j2 (:4), j3 (:5).
ChainSpec ThreeJointChain() {
  ChainSpec chain;
  chain.name = "chain";
  chain.where = {"case.yaml", 2, 1};
  for (int i = 1; i <= 3; ++i) {
    ChainJointSpec joint;
    joint.name = "j" + std::to_string(i);
    joint.link = "l" + std::to_string(i);
    joint.origin.translation() = Eigen::Vector3d(i == 1 ? 0.0 : 0.5, 0, 0);
    joint.limits = Limits(-1, 1, 1.5);
    joint.where = {"case.yaml", 2 + i, 5};
    chain.joints.push_back(joint);
  }
  return chain;
}

std::string ChainErrors(const ChainSpec& chain, const ActiveJointSelection& selection = {}) {
  const LoadResult<RobotModel> result = RobotModel::FromChain(chain, selection);
  EXPECT_FALSE(result.ok());
  return result.diagnostics.Format();
}

TEST(RobotModel, BuildsASerialChainWithEveryJointActive) {
  const LoadResult<RobotModel> result = RobotModel::FromChain(ThreeJointChain());
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const RobotModel& robot = *result.value;
  EXPECT_EQ(robot.name(), "chain");
  ASSERT_EQ(robot.links().size(), 4u);
  ASSERT_EQ(robot.joints().size(), 3u);
  EXPECT_EQ(robot.num_dofs(), 3);
  EXPECT_EQ(robot.links()[robot.root_link()].name, "base");
  EXPECT_EQ(robot.active_joints(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(robot.dof_of_joint(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(robot.topological_links(), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(robot.dof_name(2), "j3");
  EXPECT_DOUBLE_EQ(robot.dof_limits(1).velocity, 1.5);
  EXPECT_EQ(robot.FindLink("l2"), 2);
  EXPECT_EQ(robot.FindLink("nope"), -1);
  EXPECT_EQ(robot.FindJoint("j3"), 2);
  EXPECT_EQ(robot.FindJoint("nope"), -1);
  EXPECT_TRUE(robot.IsAncestorLink(1, 3));
  EXPECT_TRUE(robot.IsAncestorLink(3, 3));
  EXPECT_FALSE(robot.IsAncestorLink(3, 1));
  EXPECT_EQ(robot.joints()[1].where.line, 4);
  EXPECT_EQ(robot.links()[2].parent_joint, 1);
}

TEST(RobotModel, ActivatesExplicitJointsInTheGivenOrderAndLocksTheOthers) {
  ActiveJointSelection selection;
  selection.active_joints = {"j3", "j1"};
  selection.locked_positions = {{"j2", 0.25}};
  const LoadResult<RobotModel> result = RobotModel::FromChain(ThreeJointChain(), selection);
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_EQ(result.value->active_joints(), (std::vector<int>{2, 0}));
  EXPECT_EQ(result.value->dof_of_joint(), (std::vector<int>{1, -1, 0}));
  EXPECT_EQ(result.value->locked_positions(), (std::vector<double>{0, 0.25, 0}));
}

TEST(RobotModel, MovesOnlyJoints2And3And5OfTheSixDofArmLikeThePapersExperiment1) {
  ActiveJointSelection selection;
  selection.active_joints = {"joint2", "joint3", "joint5"};
  selection.locked_positions = {{"joint1", 0.1}, {"joint6", -0.2}};
  const LoadResult<RobotModel> result =
      RobotModel::FromUrdfFile(kRobots + "arm_6dof.urdf", selection);
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const RobotModel& arm = *result.value;
  EXPECT_EQ(arm.num_dofs(), 3);
  EXPECT_EQ(arm.dof_name(0), "joint2");
  EXPECT_EQ(arm.dof_name(1), "joint3");
  EXPECT_EQ(arm.dof_name(2), "joint5");
  EXPECT_DOUBLE_EQ(arm.locked_positions()[arm.FindJoint("joint1")], 0.1);
  EXPECT_DOUBLE_EQ(arm.locked_positions()[arm.FindJoint("joint4")], 0.0);
  EXPECT_DOUBLE_EQ(arm.locked_positions()[arm.FindJoint("joint6")], -0.2);
  EXPECT_EQ(arm.dof_of_joint()[arm.FindJoint("tool_joint")], -1);
}

TEST(RobotModel, TipLinkActivatesTheMovableJointsFromTheRoot) {
  ActiveJointSelection selection;
  selection.tip_link = "l2";
  const LoadResult<RobotModel> result = RobotModel::FromChain(ThreeJointChain(), selection);
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_EQ(result.value->active_joints(), (std::vector<int>{0, 1}));
}

TEST(RobotModel, SkipsFixedJointsOfAChain) {
  ChainSpec chain = ThreeJointChain();
  chain.joints[1].type = JointType::kFixed;
  const LoadResult<RobotModel> result = RobotModel::FromChain(chain);
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_EQ(result.value->active_joints(), (std::vector<int>{0, 2}));
}

TEST(RobotModel, ReportsUnknownActiveAndLockedJointsAndFixedOnes) {
  ChainSpec chain = ThreeJointChain();
  chain.joints[1].type = JointType::kFixed;
  ActiveJointSelection selection;
  selection.active_joints = {"j1", "jx", "j2"};
  selection.locked_positions = {{"jy", 0.0}, {"j1", 0.1}};
  selection.where = {"case.yaml", 9, 3};
  EXPECT_EQ(ChainErrors(chain, selection),
            "case.yaml:9:3: error: unknown active joint 'jx'; the movable joints are: j1, j3\n"
            "case.yaml:9:3: error: joint 'j2' is fixed and cannot be active\n"
            "case.yaml:9:3: error: unknown locked joint 'jy'; the movable joints are: j1, j3\n"
            "case.yaml:9:3: error: joint 'j1' is active and cannot be locked\n");
}

TEST(RobotModel, ReportsALockedPositionOutsideTheLimits) {
  ActiveJointSelection selection;
  selection.active_joints = {"j1"};
  selection.locked_positions = {{"j2", 1.5}};
  EXPECT_EQ(ChainErrors(ThreeJointChain(), selection),
            "case.yaml: error: locked position 1.5 of joint 'j2' is outside its limits [-1, 1]\n");
}

TEST(RobotModel, ReportsAnInactiveJointWhoseDefaultLockIsOutsideItsLimits) {
  ChainSpec chain = ThreeJointChain();
  chain.joints[2].limits = Limits(0.5, 1.0, 1.0);
  ActiveJointSelection selection;
  selection.tip_link = "l2";
  EXPECT_EQ(ChainErrors(chain, selection),
            "case.yaml: error: joint 'j3' is not active and its default locked position 0 is "
            "outside its limits [0.5, 1]; give it a locked position\n");
}

TEST(RobotModel, ReportsAnActiveJointOffThePathToTheTip) {
  ActiveJointSelection selection;
  selection.tip_link = "l1";
  selection.active_joints = {"j1", "j3"};
  EXPECT_EQ(ChainErrors(ThreeJointChain(), selection),
            "case.yaml: error: active joint 'j3' is not on the path from the root link 'base' "
            "to the tip link 'l1'\n");
}

TEST(RobotModel, RequiresATipOrAJointListForATree) {
  const std::string xml = R"(<robot name="tree">
  <link name="base"/>
  <link name="left"/>
  <link name="right"/>
  <joint name="jl" type="continuous">
    <parent link="base"/>
    <child link="left"/>
  </joint>
  <joint name="jr" type="continuous">
    <parent link="base"/>
    <child link="right"/>
  </joint>
</robot>
)";
  const LoadResult<RobotModel> tree = RobotModel::FromUrdfString(xml, "tree.urdf");
  EXPECT_FALSE(tree.ok());
  EXPECT_EQ(tree.diagnostics.Format(),
            "tree.urdf: error: robot 'tree' is a tree (link 'base' has several child joints): "
            "choose a tip link or list the active joints\n");
  ActiveJointSelection selection;
  selection.tip_link = "right";
  const LoadResult<RobotModel> right = RobotModel::FromUrdfString(xml, "tree.urdf", selection);
  ASSERT_TRUE(right.ok()) << right.diagnostics.Format();
  EXPECT_EQ(right.value->num_dofs(), 1);
  EXPECT_EQ(right.value->dof_name(0), "jr");
  EXPECT_EQ(right.value->topological_links(), (std::vector<int>{0, 1, 2}));
}

TEST(RobotModel, ReportsBadChainJointsAtTheirCaseFileLines) {
  ChainSpec chain = ThreeJointChain();
  chain.joints[0].axis = Eigen::Vector3d::Zero();
  chain.joints[1].limits = Limits(1, -1, -2);
  chain.joints[2].link = "l1";
  CollisionElement capsule;
  capsule.name = "cap";
  capsule.shape.kind = ShapeKind::kCapsule;
  capsule.shape.radius = 0.0;
  capsule.shape.length = 0.3;
  capsule.where = {"case.yaml", 7, 9};
  chain.joints[0].collisions.push_back(capsule);
  EXPECT_EQ(ChainErrors(chain),
            "case.yaml:7:9: error: collision 'cap' of link 'l1': capsule radius must be > 0 and "
            "finite, got 0\n"
            "case.yaml:3:5: error: joint 'j1': axis must not be zero\n"
            "case.yaml:4:5: error: joint 'j2': lower limit 1 is greater than upper limit -1\n"
            "case.yaml:4:5: error: joint 'j2': velocity limit must be > 0, got -2\n"
            "case.yaml:5:5: error: duplicate link name 'l1'\n");
}

TEST(RobotModel, ReportsPositionLimitsOnAContinuousChainJoint) {
  ChainSpec chain = ThreeJointChain();
  chain.joints[0].type = JointType::kContinuous;
  EXPECT_EQ(ChainErrors(chain),
            "case.yaml:3:5: error: joint 'j1': a continuous joint has no position limits (use a "
            "revolute joint)\n");
}

TEST(RobotModel, NamesJointTypes) {
  EXPECT_STREQ(JointTypeName(JointType::kRevolute), "revolute");
  EXPECT_STREQ(JointTypeName(JointType::kContinuous), "continuous");
  EXPECT_STREQ(JointTypeName(JointType::kPrismatic), "prismatic");
  EXPECT_STREQ(JointTypeName(JointType::kFixed), "fixed");
}

}  // namespace
}  // namespace ccert::model
