// Tests of the ROS inputs of a case file (issue 16): limits from a MoveIt / ros2_control
// joint_limits.yaml (`limits.from`) with overrides, a robot by package://, the soft limits of a
// URDF <safety_controller> (from_urdf_soft), and a continuous joint under from_urdf. The
// fixtures are tests/constraints/data/joint_limits*.yaml and the workspace data/ros_ws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "constraints/case_file.h"

namespace ccert::constraints {
namespace {

const std::string kData = std::string(CCERT_SOURCE_DIR) + "/tests/constraints/data";
// The case file of these tests is named as if it were in kData, so its relative paths
// (joint_limits.yaml) resolve there.
const std::string kCase = kData + "/ros_case.yaml";
const CaseLoadOptions kWorkspace{{kData + "/ros_ws"}};

// A case on the mini arm of data/ros_ws (by package://) whose `limits:` block is `limits`
// (lines 10 on), with F_V and F_A (and F_P, f_P unless `positions` is false).
std::string RosCase(const std::string& limits, const std::string& joints = "[joint1, joint2]",
                    bool positions = true) {
  const int n = joints == "[joint1, joint2]" ? 2 : 3;
  std::string zeros = n == 2 ? "[0, 0]" : "[0, 0, 0]";
  return "ccert: 1\n"
         "name: mini_from_ros\n"
         "robot:\n"
         "  urdf: package://mini_description/urdf/mini.urdf\n"
         "  active_joints: " +
         joints +
         "\n"
         "control:\n"
         "  level: velocity\n"
         "  dt: 0.001\n"
         "  execution: exact\n" +
         limits + "estate_constraints:\n" + (positions ? "  - builtin: f_P\n" : "") +
         "  - builtin: f_V\n"
         "control_constraints:\n" +
         (positions ? "  - builtin: \"F_P'\"\n" : "") +
         "  - builtin: F_V\n"
         "  - builtin: F_A\n"
         "initial:\n"
         "  q: " +
         zeros + "\nasb: none\n";
}

model::LoadResult<Case> Load(const std::string& text) {
  return LoadCaseString(text, kCase, kWorkspace);
}

std::string ErrorsOf(const std::string& text) {
  model::LoadResult<Case> result = Load(text);
  EXPECT_FALSE(result.ok());
  return result.diagnostics.Format();
}

TEST(JointLimitsFile, GivesEveryLimitAndThePositionsItLacksComeFromTheUrdf) {
  model::LoadResult<Case> result = Load(RosCase("limits:\n  from: joint_limits.yaml\n"));
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const std::vector<JointParameters>& limits = result.value->schema.joint_limits;
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_EQ(limits[0].q_min, -2.8);  // joint1: not in the file, the URDF's
  EXPECT_EQ(limits[0].q_max, 2.8);
  EXPECT_EQ(limits[1].q_min, -1.5);  // joint2: the file's (has_position_limits)
  EXPECT_EQ(limits[1].q_max, 1.5);
  EXPECT_EQ(limits[0].qd_max, 2.0);  // the file's, not the URDF's 2.1
  EXPECT_EQ(limits[0].qd_min, -2.0);
  EXPECT_EQ(limits[1].qdd_max, 7.5);
  EXPECT_EQ(limits[1].qdd_min, -7.5);
  EXPECT_TRUE(limits[0].has_jerk);
  EXPECT_EQ(limits[0].qddd_max, 7500.0);
  EXPECT_EQ(result.value->joint_limits_file, kData + "/joint_limits.yaml");
  // The file is hashed after the URDF, before the mesh.
  ASSERT_EQ(result.value->referenced_files.size(), 3u);
  EXPECT_EQ(result.value->referenced_files[0],
            kData + "/ros_ws/src/mini_description/urdf/mini.urdf");
  EXPECT_EQ(result.value->referenced_files[1], kData + "/joint_limits.yaml");
  EXPECT_EQ(result.value->referenced_files[2],
            kData + "/ros_ws/src/mini_description/meshes/box.stl");
  // joint1's <safety_controller> is not used: a note, not silence.
  EXPECT_EQ(result.diagnostics.Format(),
            kCase +
                ":11:9: note: joint joint1 has a <safety_controller> in the robot description "
                "whose soft limits this case does not use (write position: from_urdf_soft to use "
                "them)\n"
                "      from: joint_limits.yaml\n"
                "            ^\n");
}

TEST(JointLimitsFile, TakesOverridesFromTheCaseFileKeyByKeyAndJointByJoint) {
  model::LoadResult<Case> result =
      Load(RosCase("limits:\n  from: joint_limits.yaml\n  position: {joint1: from_urdf_soft}\n"
                   "  velocity: {joint2: 1.0}\n  acceleration: 5\n"));
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_TRUE(result.diagnostics.empty()) << result.diagnostics.Format();
  const std::vector<JointParameters>& limits = result.value->schema.joint_limits;
  EXPECT_EQ(limits[0].q_min, -2.7);  // the soft limits
  EXPECT_EQ(limits[0].q_max, 2.7);
  EXPECT_EQ(limits[1].q_max, 1.5);   // left out: the file's
  EXPECT_EQ(limits[0].qd_max, 2.0);  // left out: the file's
  EXPECT_EQ(limits[1].qd_max, 1.0);
  EXPECT_EQ(limits[0].qdd_max, 5.0);
  EXPECT_EQ(limits[1].qdd_min, -5.0);
}

TEST(JointLimitsFile, ReadsLimitsUnderRobotDescriptionPlanning) {
  model::LoadResult<Case> result = Load(RosCase(
      "limits:\n  from: joint_limits_planning.yaml\n  position: {joint1: from_urdf_soft}\n"));
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_TRUE(result.diagnostics.empty()) << result.diagnostics.Format();
  const std::vector<JointParameters>& limits = result.value->schema.joint_limits;
  EXPECT_EQ(limits[1].q_min, -1.7);  // the URDF's
  EXPECT_EQ(limits[1].qdd_max, 7.5);
  EXPECT_FALSE(limits[0].has_jerk);  // the file has none: no jerk limits
}

TEST(JointLimitsFile, ReportsEveryErrorOfTheFileWhereItIs) {
  const std::string file = kData + "/joint_limits_bad.yaml";
  EXPECT_EQ(ErrorsOf(RosCase("limits:\n  from: joint_limits_bad.yaml\n")),
            file +
                ":3:26: error: joint_limits.joint1.has_velocity_limits must be true or false, "
                "got 'yes'\n"
                "        has_velocity_limits: yes\n"
                "                             ^\n" +
                file +
                ":5:30: error: joint_limits.joint1: has_acceleration_limits is true but "
                "max_acceleration is missing\n"
                "        has_acceleration_limits: true\n"
                "                                 ^\n" +
                file +
                ":11:5: error: unknown key 'max_accel' in joint_limits.joint2; expected one of: "
                "has_position_limits, min_position, max_position, has_velocity_limits, "
                "max_velocity, has_acceleration_limits, max_acceleration, "
                "has_deceleration_limits, max_deceleration, has_jerk_limits, max_jerk, "
                "has_effort_limits, max_effort, angle_wraparound, has_soft_limits, k_position, "
                "k_velocity, soft_lower_limit, soft_upper_limit\n"
                "        max_accel: 3\n"
                "        ^\n" +
                file +
                ":8:19: error: joint_limits.joint2.max_velocity must be > 0 [rad/s], got -2\n"
                "        max_velocity: -2\n"
                "                      ^\n");
}

TEST(JointLimitsFile, SaysWhatIsMissingAndWhatIsNotUsed) {
  const std::string file = kData + "/joint_limits_partial.yaml";
  EXPECT_EQ(
      ErrorsOf(RosCase("limits:\n  from: joint_limits_partial.yaml\n")),
      file +
          ":10:19: warning: joint_limits.joint2.max_velocity is not used: joint_limits.joint2 has "
          "no 'has_velocity_limits: true'\n"
          "        max_velocity: 2.0\n"
          "                      ^\n" +
          file +
          ":13:3: warning: joint_limits.finger_joint: 'finger_joint' is not a joint of robot "
          "'mini'; its limits are not used (the movable joints are joint1, joint2, joint3)\n"
          "      finger_joint:\n"
          "      ^\n" +
          kCase + ":11:9: error: limits.from: no acceleration limit for joint joint1: " + file +
          " gives none (has_acceleration_limits is not true, or the joint is not in the file); "
          "give limits.acceleration in the case file\n"
          "      from: joint_limits_partial.yaml\n"
          "            ^\n" +
          kCase + ":11:9: warning: limits.from: the jerk limits of " + file +
          " are not used: joint joint2 has none (give limits.jerk for every active joint)\n"
          "      from: joint_limits_partial.yaml\n"
          "            ^\n");
}

TEST(JointLimitsFile, ReportsAFileThatCannotBeRead) {
  EXPECT_EQ(ErrorsOf(RosCase("limits:\n  from: no_such_limits.yaml\n")),
            kCase +
                ":11:9: error: limits.from: cannot read joint-limits file 'no_such_limits.yaml' "
                "(looked for " +
                kData +
                "/no_such_limits.yaml)\n"
                "      from: no_such_limits.yaml\n"
                "            ^\n");
}

TEST(JointLimitsFile, PerJointMappingsMayLeaveOutJointsTheFileGives) {
  // Without limits.from, a per-joint mapping must still name every joint.
  EXPECT_EQ(ErrorsOf(RosCase("limits:\n  position: from_urdf\n  velocity: {joint2: 1.0}\n"
                             "  acceleration: 5\n")),
            kCase +
                ":12:13: error: limits.velocity: no velocity limit for joint joint1 (a per-joint "
                "mapping must name every active joint)\n"
                "      velocity: {joint2: 1.0}\n"
                "                ^\n");
}

TEST(SafetyController, FromUrdfSoftNeedsASafetyController) {
  EXPECT_EQ(ErrorsOf(RosCase("limits:\n  from: joint_limits.yaml\n  position: from_urdf_soft\n")),
            kCase +
                ":12:13: error: limits.position: from_urdf_soft, but the robot description gives "
                "joint 'joint2' no <safety_controller> soft limits\n"
                "      position: from_urdf_soft\n"
                "                ^\n");
  EXPECT_EQ(ErrorsOf(RosCase("limits:\n  from: joint_limits.yaml\n  velocity: from_urdf_soft\n")),
            kCase +
                ":12:13: error: limits.velocity: from_urdf_soft is only for position limits (the "
                "soft limits of a URDF <safety_controller>)\n"
                "      velocity: from_urdf_soft\n"
                "                ^\n");
}

TEST(ContinuousJoint, HasNoPositionLimitUnderFromUrdfAndSaysSo) {
  model::LoadResult<Case> result =
      Load(RosCase("limits:\n  position: {joint1: from_urdf_soft, joint2: from_urdf, joint3: "
                   "from_urdf}\n  velocity: from_urdf\n  acceleration: 5\n",
                   "[joint1, joint2, joint3]", /*positions=*/false));
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const JointParameters& joint3 = result.value->schema.joint_limits[2];
  EXPECT_FALSE(joint3.has_position);
  EXPECT_TRUE(std::isinf(joint3.q_min) && std::isinf(joint3.q_max));
  EXPECT_EQ(joint3.qd_max, 2.6);
  EXPECT_EQ(result.diagnostics.Format(),
            kCase +
                ":11:65: warning: limits.position.joint3: joint 'joint3' is continuous: the robot "
                "description gives it no position limit, so it has none here (ccert does not "
                "invent one; q_min/q_max, F_P and f_P cannot be used on it: give limits.position "
                "{min, max} for it to bound it)\n"
                "      position: {joint1: from_urdf_soft, joint2: from_urdf, joint3: from_urdf}\n"
                "                                                                    ^\n");
}

TEST(ContinuousJoint, FpOnAJointWithoutPositionLimitIsAnError) {
  const std::string message =
      ErrorsOf(RosCase("limits:\n  from: joint_limits.yaml\n", "[joint1, joint2, joint3]"));
  EXPECT_NE(message.find("warning: limits.from: joint 'joint3' is continuous"), std::string::npos)
      << message;
  EXPECT_NE(message.find("is not given: joint `joint3` has no position limit"), std::string::npos)
      << message;
}

TEST(Plausibility, WarnsOfAFactorOfTenFromTheUrdfAndAFullTurn) {
  model::LoadResult<Case> result =
      Load(RosCase("limits:\n  from: joint_limits.yaml\n  position: {joint1: {min: -3.5, max: "
                   "3.5}}\n  velocity: {joint1: 120}\n"));
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_EQ(result.diagnostics.Format(),
            kCase +
                ":12:22: warning: limits.position.joint1: joint 'joint1' is revolute, and [-3.5, "
                "3.5] spans 7 [rad], more than a full turn (2π)\n"
                "      position: {joint1: {min: -3.5, max: 3.5}}\n"
                "                         ^\n" +
                kCase +
                ":13:22: warning: limits.velocity.joint1: joint 'joint1': 120 [rad/s] is 57.1 "
                "times the robot description's 2.1; degrees? the unit is [rad/s] (120° is 2.09 "
                "rad)\n"
                "      velocity: {joint1: 120}\n"
                "                         ^\n" +
                kCase +
                ":12:13: note: joint joint1 has a <safety_controller> in the robot description "
                "whose soft limits this case does not use (write position: from_urdf_soft to use "
                "them)\n"
                "      position: {joint1: {min: -3.5, max: 3.5}}\n"
                "                ^\n");
}

TEST(Plausibility, WarnsOfAControlPeriodOutsideTenMicrosecondsToATenthOfASecond) {
  std::string text = RosCase("limits:\n  from: joint_limits.yaml\n  position: from_urdf\n");
  text.replace(text.find("dt: 0.001"), 9, "dt: 1");
  model::LoadResult<Case> result = Load(text);
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const std::string message = result.diagnostics.Format();
  EXPECT_EQ(message.substr(0, message.find("note:")),
            kCase +
                ":8:7: warning: control.dt is 1 [s], outside 1e-05 to 0.1 s (10 kHz to 10 Hz, the "
                "periods of robot controllers); milliseconds? the unit is [s]\n"
                "      dt: 1\n"
                "          ^\n" +
                kCase + ":12:13: ");
}

TEST(Plausibility, ExplainsAnInitialStateThatCannotStopBeforeItsLimit) {
  std::string text =
      RosCase("limits:\n  from: joint_limits.yaml\n  position: {joint1: from_urdf_soft}\n");
  text.replace(text.find("  q: [0, 0]\n"), 12, "  q: [0, 1.4]\n  qd: [0, 2.0]\n");
  model::LoadResult<Case> result = Load(text);
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  // 2 rad/s braking at 7.5 rad/s² in steps of 1 ms: δt Σ (2 − k·0.0075) over k = 1…266.
  EXPECT_EQ(result.diagnostics.Format(),
            kCase +
                ":22:7: warning: initial: joint 'joint2' cannot stop before its position limit "
                "from q̇ = 2 [rad/s]: braking at 7.5 [rad/s²] it needs 0.2656675 [rad], it has "
                "0.1 [rad] (q = 1.4, q_max = 1.5): every run from there violates the limit\n"
                "      qd: [0, 2.0]\n"
                "          ^\n");
}

TEST(PackageUri, ResolvesTheRobotThroughRosPackagePath) {
  ASSERT_EQ(setenv("ROS_PACKAGE_PATH", (kData + "/ros_ws").c_str(), 1), 0);
  model::LoadResult<Case> result =
      LoadCaseString(RosCase("limits:\n  from: joint_limits.yaml\n"), kCase);
  unsetenv("ROS_PACKAGE_PATH");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_EQ(result.value->robot_source.urdf, "package://mini_description/urdf/mini.urdf");
  EXPECT_EQ(result.value->robot_source.urdf_path,
            kData + "/ros_ws/src/mini_description/urdf/mini.urdf");
}

TEST(PackageUri, NamesThePackageAndTheSearchedPathsWhenNotFound) {
  ASSERT_EQ(setenv("ROS_PACKAGE_PATH", "/nonexistent/ws:/nonexistent/other", 1), 0);
  ASSERT_EQ(setenv("AMENT_PREFIX_PATH", "/nonexistent/install", 1), 0);
  model::LoadResult<Case> result = LoadCaseString(RosCase("limits:\n  from: joint_limits.yaml\n"),
                                                  kCase, CaseLoadOptions{{"/nonexistent/a"}});
  unsetenv("ROS_PACKAGE_PATH");
  unsetenv("AMENT_PREFIX_PATH");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            kCase +
                ":4:9: error: robot.urdf: package 'mini_description' of "
                "'package://mini_description/urdf/mini.urdf' not found; searched: --package-path "
                "/nonexistent/a, ROS_PACKAGE_PATH /nonexistent/ws, ROS_PACKAGE_PATH "
                "/nonexistent/other, AMENT_PREFIX_PATH /nonexistent/install/share\n"
                "      urdf: package://mini_description/urdf/mini.urdf\n"
                "            ^\n");
}

}  // namespace
}  // namespace ccert::constraints
