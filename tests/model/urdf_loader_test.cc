// Tests of RobotModel::FromUrdfFile / FromUrdfString: the bundled robots load, capsules are
// read (not dropped as urdfdom would), and every kind of bad input gives its whole
// diagnostic text with file, line and column.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "model/robot_model.h"

namespace ccert::model {
namespace {

const std::string kRobots = std::string(CCERT_SOURCE_DIR) + "/cases/robots/";
const std::string kTestData = std::string(CCERT_SOURCE_DIR) + "/tests/model/data/";

std::string Robot(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n";
}

// Link "a" with one <collision ATTRIBUTES> holding <geometry>GEOMETRY</geometry>.
std::string OneCollision(const std::string& attributes, const std::string& geometry) {
  return Robot("  <link name=\"a\">\n    <collision" + attributes + ">\n      <geometry>" +
               geometry + "</geometry>\n    </collision>\n  </link>\n");
}

// Two links joined by one revolute joint; tests replace parts of it.
std::string TwoLinks(const std::string& joint_type = "revolute", const std::string& axis = "0 0 1",
                     const std::string& limit = R"(lower="-1" upper="1" velocity="1" effort="1")") {
  return Robot("  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <joint name=\"j\" type=\"" +
               joint_type +
               "\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n    <axis xyz=\"" + axis +
               "\"/>\n    <limit " + limit + "/>\n  </joint>\n");
}

std::string Errors(const std::string& xml, const ActiveJointSelection& selection = {}) {
  const LoadResult<RobotModel> result = RobotModel::FromUrdfString(xml, "robot.urdf", selection);
  EXPECT_FALSE(result.ok());
  EXPECT_FALSE(result.value.has_value());
  return result.diagnostics.Format();
}

ActiveJointSelection Tip(const std::string& link) {
  ActiveJointSelection selection;
  selection.tip_link = link;
  return selection;
}

ActiveJointSelection Active(const std::vector<std::string>& joints) {
  ActiveJointSelection selection;
  selection.active_joints = joints;
  return selection;
}

struct BundledRobot {
  const char* file;
  int dofs;
  int links;
};

TEST(UrdfLoader, LoadsEveryBundledRobotWithoutAnyDiagnostic) {
  for (const BundledRobot& robot :
       {BundledRobot{"planar_3dof.urdf", 3, 5}, BundledRobot{"arm_6dof.urdf", 6, 8},
        BundledRobot{"panda.urdf", 7, 9}, BundledRobot{"ur5e.urdf", 6, 8},
        BundledRobot{"mesh_arm.urdf", 2, 3}}) {
    SCOPED_TRACE(robot.file);
    const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(kRobots + robot.file);
    ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
    EXPECT_TRUE(result.diagnostics.empty()) << result.diagnostics.Format();
    EXPECT_EQ(result.value->num_dofs(), robot.dofs);
    EXPECT_EQ(static_cast<int>(result.value->links().size()), robot.links);
    for (const Link& link : result.value->links()) {
      EXPECT_EQ(link.where.file, kRobots + robot.file);
      EXPECT_GT(link.where.line, 0);
    }
  }
}

TEST(UrdfLoader, ReadsJointsLimitsAndLocations) {
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(kRobots + "panda.urdf");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const RobotModel& panda = *result.value;
  EXPECT_EQ(panda.name(), "panda");
  const int j4 = panda.FindJoint("panda_joint4");
  ASSERT_GE(j4, 0);
  const Joint& joint = panda.joints()[j4];
  EXPECT_EQ(joint.type, JointType::kRevolute);
  EXPECT_TRUE(joint.limits.has_position);
  EXPECT_DOUBLE_EQ(joint.limits.lower, -3.0718);
  EXPECT_DOUBLE_EQ(joint.limits.upper, -0.0698);
  EXPECT_DOUBLE_EQ(joint.limits.velocity, 2.175);
  EXPECT_DOUBLE_EQ(joint.limits.effort, 87);
  EXPECT_TRUE(joint.origin.translation().isApprox(Eigen::Vector3d(0.0825, 0, 0)));
  EXPECT_TRUE(joint.origin.linear().isApprox(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix()));
  EXPECT_EQ(panda.links()[joint.parent_link].name, "panda_link3");
  EXPECT_EQ(panda.links()[joint.child_link].name, "panda_link4");
  EXPECT_EQ(joint.where.line, 96);
  EXPECT_EQ(joint.where.column, 3);
  EXPECT_EQ(panda.dof_name(3), "panda_joint4");
}

TEST(UrdfLoader, NormalisesTheAxisAndDropsPositionLimitsOfContinuousJoints) {
  const LoadResult<RobotModel> result = RobotModel::FromUrdfString(
      TwoLinks("continuous", "0 3 4", R"(velocity="2" effort="5")"), "robot.urdf");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const Joint& joint = result.value->joints()[0];
  EXPECT_EQ(joint.type, JointType::kContinuous);
  EXPECT_TRUE(joint.axis.isApprox(Eigen::Vector3d(0, 0.6, 0.8)));
  EXPECT_FALSE(joint.limits.has_position);
  EXPECT_EQ(joint.limits.lower, -JointLimits::kInf);
  EXPECT_EQ(joint.limits.upper, JointLimits::kInf);
  EXPECT_DOUBLE_EQ(joint.limits.velocity, 2);
}

TEST(UrdfLoader, ReadsACapsuleAndKeepsTheLinksOtherCollisionElements) {
  const std::string xml = Robot(R"(  <link name="a">
    <collision name="first_box">
      <origin xyz="1 2 3" rpy="0 0 0"/>
      <geometry><box size="0.1 0.2 0.3"/></geometry>
    </collision>
    <collision name="the_capsule">
      <origin xyz="0 0 0.5" rpy="1.5707963267948966 0 0"/>
      <geometry><capsule radius="0.05" length="0.4"/></geometry>
    </collision>
    <collision>
      <geometry><sphere radius="0.2"/></geometry>
    </collision>
    <collision name="can">
      <geometry><cylinder radius="0.3" length="0.6"/></geometry>
    </collision>
  </link>
)");
  const LoadResult<RobotModel> result = RobotModel::FromUrdfString(xml, "robot.urdf");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  EXPECT_TRUE(result.diagnostics.empty()) << result.diagnostics.Format();
  const std::vector<CollisionElement>& collisions = result.value->links()[0].collisions;
  ASSERT_EQ(collisions.size(), 4u);
  EXPECT_EQ(collisions[0].name, "first_box");
  EXPECT_EQ(collisions[0].shape.kind, ShapeKind::kBox);
  EXPECT_TRUE(collisions[0].shape.size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(collisions[0].origin.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(collisions[1].name, "the_capsule");
  EXPECT_EQ(collisions[1].shape.kind, ShapeKind::kCapsule);
  EXPECT_DOUBLE_EQ(collisions[1].shape.radius, 0.05);
  EXPECT_DOUBLE_EQ(collisions[1].shape.length, 0.4);
  // rpy = (pi/2, 0, 0) turns the capsule's z axis onto -y.
  EXPECT_TRUE((collisions[1].origin.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(collisions[1].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_EQ(collisions[1].where.file, "robot.urdf");
  EXPECT_EQ(collisions[1].where.line, 8);
  EXPECT_EQ(collisions[1].where.column, 5);
  EXPECT_EQ(collisions[2].name, "");
  EXPECT_EQ(collisions[2].shape.kind, ShapeKind::kSphere);
  EXPECT_DOUBLE_EQ(collisions[2].shape.radius, 0.2);
  EXPECT_EQ(collisions[3].shape.kind, ShapeKind::kCylinder);
  EXPECT_DOUBLE_EQ(collisions[3].shape.length, 0.6);
}

TEST(UrdfLoader, ResolvesMeshesRelativeToTheUrdfFolderAndLoadsThem) {
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(kRobots + "mesh_arm.urdf");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const RobotModel& robot = *result.value;
  const std::vector<CollisionElement>& collisions =
      robot.links()[robot.FindLink("link1")].collisions;
  ASSERT_EQ(collisions.size(), 1u);
  EXPECT_EQ(collisions[0].shape.kind, ShapeKind::kMesh);
  EXPECT_EQ(collisions[0].shape.mesh_path, kRobots + "meshes/box_0.4x0.1x0.1.stl");
  EXPECT_TRUE(collisions[0].shape.mesh_scale.isApprox(Eigen::Vector3d::Ones()));
  // The 0.4 x 0.1 x 0.1 m box mesh: 8 joined vertices, 12 triangles.
  EXPECT_EQ(collisions[0].shape.mesh_vertices.size(), 8u);
  EXPECT_EQ(collisions[0].shape.mesh_triangles.size(), 12u);
}

TEST(UrdfLoader, ReportsAMeshFileThatDoesNotLoad) {
  const std::string mesh = std::string(CCERT_SOURCE_DIR) + "/tests/model/data/no_faces.obj";
  const std::string xml = R"(<?xml version="1.0"?>
<robot name="r">
  <link name="a">
    <collision>
      <geometry><mesh filename=")" +
                          mesh + R"("/></geometry>
    </collision>
  </link>
</robot>
)";
  const LoadResult<RobotModel> result = RobotModel::FromUrdfString(xml, "robot.urdf");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.error_count(), 1);
  EXPECT_EQ(result.diagnostics.Format(),
            "robot.urdf:5:17: error: mesh file '" + mesh + "' has no triangles\n");
}

TEST(UrdfLoader, ReportsAMissingFile) {
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile("/nonexistent/robot.urdf");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            "/nonexistent/robot.urdf: error: cannot open URDF file: No such file or directory\n");
}

TEST(UrdfLoader, ReportsMalformedXmlAtTinyXmlsPosition) {
  EXPECT_EQ(Errors("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n"),
            "robot.urdf:3:1: error: malformed XML: Error reading end tag.\n"
            "    </robot>\n"
            "    ^\n");
}

// TinyXML recurses per nesting level: 40,000 nested elements overflowed the stack. The depth
// is checked on the text first; comments, quoted '>' and self-closing tags do not count.
TEST(UrdfLoader, RefusesDeeplyNestedElementsBeforeParsing) {
  std::string deep = "<robot name=\"r\">\n";
  for (int i = 0; i < 40000; ++i) deep += "<a>";
  for (int i = 0; i < 40000; ++i) deep += "</a>";
  deep += "</robot>\n";
  const std::string message = Errors(deep);
  EXPECT_EQ(message.substr(0, message.find('\n')),
            "robot.urdf:2:298: error: elements nested deeper than 100 levels; a URDF needs a "
            "handful");
  std::string shallow = "<robot name=\"r\">\n<!-- <a><a> -->";
  for (int i = 0; i < 200; ++i) shallow += "<link name=\"l" + std::to_string(i) + "\" x='>'/>";
  shallow += "\n</robot>\n";
  EXPECT_EQ(Errors(shallow).find("nested deeper"), std::string::npos) << Errors(shallow);
}

TEST(UrdfLoader, ReportsAnUnknownTipLinkAndListsTheLinks) {
  EXPECT_EQ(Errors(TwoLinks(), Tip("c")),
            "robot.urdf: error: unknown tip link 'c'; the links are: a, b\n");
}

TEST(UrdfLoader, ReportsAnUnknownActiveJointAndListsTheMovableJoints) {
  EXPECT_EQ(Errors(TwoLinks(), Active({"k"})),
            "robot.urdf: error: unknown active joint 'k'; the movable joints are: j\n");
}

TEST(UrdfLoader, CitesTheCaseFileForSelectionErrorsWhenItIsKnown) {
  ActiveJointSelection selection;
  selection.active_joints = {"j", "k"};
  selection.where = {"case.yaml", 4, 3};
  EXPECT_EQ(Errors(TwoLinks(), selection),
            "case.yaml:4:3: error: unknown active joint 'k'; the movable joints are: j\n");
}

TEST(UrdfLoader, ReportsInvertedLimits) {
  EXPECT_EQ(
      Errors(TwoLinks("revolute", "0 0 1", R"(lower="1" upper="-1" velocity="1" effort="1")")),
      "robot.urdf:9:5: error: joint 'j': lower limit 1 is greater than upper limit -1\n"
      "        <limit lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"/>\n"
      "        ^\n");
}

TEST(UrdfLoader, ReportsANegativeVelocityLimit) {
  EXPECT_EQ(
      Errors(TwoLinks("revolute", "0 0 1", R"(lower="-1" upper="1" velocity="-1.5" effort="1")")),
      "robot.urdf:9:5: error: joint 'j': velocity limit must be > 0, got -1.5\n"
      "        <limit lower=\"-1\" upper=\"1\" velocity=\"-1.5\" effort=\"1\"/>\n"
      "        ^\n");
}

TEST(UrdfLoader, ReportsANegativeEffortLimit) {
  EXPECT_EQ(
      Errors(TwoLinks("prismatic", "0 0 1", R"(lower="-1" upper="1" velocity="1" effort="-2")")),
      "robot.urdf:9:5: error: joint 'j': effort limit must be >= 0, got -2\n"
      "        <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"-2\"/>\n"
      "        ^\n");
}

TEST(UrdfLoader, ReportsANonFiniteLimit) {
  EXPECT_EQ(
      Errors(TwoLinks("revolute", "0 0 1", R"(lower="-1" upper="inf" velocity="1" effort="1")")),
      "robot.urdf:9:5: error: joint 'j': <limit> attribute 'upper' must be finite, got "
      "'inf'\n"
      "        <limit lower=\"-1\" upper=\"inf\" velocity=\"1\" effort=\"1\"/>\n"
      "        ^\n");
}

TEST(UrdfLoader, ReportsAMissingPositionLimitInsteadOfDefaultingToZero) {
  EXPECT_EQ(Errors(TwoLinks("revolute", "0 0 1", R"(upper="1" velocity="1" effort="1")")),
            "robot.urdf:9:5: error: joint 'j': <limit> attribute 'lower' is missing\n"
            "        <limit upper=\"1\" velocity=\"1\" effort=\"1\"/>\n"
            "        ^\n");
}

TEST(UrdfLoader, ReportsAZeroAxis) {
  EXPECT_EQ(Errors(TwoLinks("revolute", "0 0 0")),
            "robot.urdf:8:5: error: joint 'j': axis must not be zero\n"
            "        <axis xyz=\"0 0 0\"/>\n"
            "        ^\n");
}

TEST(UrdfLoader, ReportsAFloatingJoint) {
  EXPECT_EQ(Errors(TwoLinks("floating")),
            "robot.urdf:5:3: error: joint 'j': floating joints are not supported (only revolute, "
            "continuous, prismatic and fixed)\n"
            "      <joint name=\"j\" type=\"floating\">\n"
            "      ^\n");
}

TEST(UrdfLoader, ReportsAPlanarJoint) {
  EXPECT_EQ(Errors(TwoLinks("planar")),
            "robot.urdf:5:3: error: joint 'j': planar joints are not supported (only revolute, "
            "continuous, prismatic and fixed)\n"
            "      <joint name=\"j\" type=\"planar\">\n"
            "      ^\n");
}

TEST(UrdfLoader, ReportsAMeshFileThatDoesNotExist) {
  EXPECT_EQ(Errors(OneCollision(R"( name="m")", R"(<mesh filename="meshes/missing.stl"/>)")),
            "robot.urdf:5:17: error: collision 'm' of link 'a': mesh file 'meshes/missing.stl' "
            "does not exist\n"
            "          <geometry><mesh filename=\"meshes/missing.stl\"/></geometry>\n"
            "                    ^\n");
}

TEST(UrdfLoader, ReportsOtherUris) {
  EXPECT_EQ(Errors(OneCollision("", R"(<mesh filename="http://robot/m.stl"/>)")),
            "robot.urdf:5:17: error: collision of link 'a': mesh URI 'http://robot/m.stl' is "
            "not supported; give a path relative to the URDF file, a file:// or a package:// "
            "URI\n"
            "          <geometry><mesh filename=\"http://robot/m.stl\"/></geometry>\n"
            "                    ^\n");
}

// A fake ROS tree: ros/ws/src/fake_description (a workspace, nested one level) and
// ros/install/share/fake_support (an ament prefix), each with package.xml and a mesh.
PackageSearch Workspace() {
  PackageSearch search;
  search.option_dirs = {kTestData + "ros/ws"};
  search.ament_prefix_path = {kTestData + "ros/install"};
  return search;
}

TEST(PackageUri, ResolvesMeshesInAWorkspaceAndAnAmentPrefix) {
  const PackageSearch search = Workspace();
  for (const char* name : {"fake_description", "fake_support"}) {
    const std::string package = name;
    const std::string xml =
        OneCollision("", "<mesh filename=\"package://" + package + "/meshes/box.stl\"/>");
    const LoadResult<RobotModel> result =
        RobotModel::FromUrdfString(xml, "robot.urdf", {}, &search);
    ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
    const std::string expected = package == "fake_description"
                                     ? kTestData + "ros/ws/src/fake_description/meshes/box.stl"
                                     : kTestData + "ros/install/share/fake_support/meshes/box.stl";
    EXPECT_EQ(result.value->links()[0].collisions[0].shape.mesh_path,
              std::filesystem::path(expected).lexically_normal().string());
  }
}

TEST(PackageUri, FindsAPackageDirectoryNamedOnThePathItself) {
  PackageSearch search;
  search.ros_package_path = {kTestData + "ros/ws/src/fake_description"};
  EXPECT_EQ(
      FindPackage("fake_description", search),
      std::filesystem::path(kTestData + "ros/ws/src/fake_description").lexically_normal().string());
  EXPECT_EQ(FindPackage("other", search), std::nullopt);
}

TEST(PackageUri, NamesThePackageAndEverySearchedDirectoryWhenNotFound) {
  PackageSearch search;
  search.option_dirs = {"/nonexistent/ws"};
  search.ament_prefix_path = {"/nonexistent/install"};
  const std::string xml = OneCollision("", R"(<mesh filename="package://robot/m.stl"/>)");
  const LoadResult<RobotModel> result = RobotModel::FromUrdfString(xml, "robot.urdf", {}, &search);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            "robot.urdf:5:17: error: collision of link 'a': mesh package 'robot' of "
            "'package://robot/m.stl' not found; searched: --package-path /nonexistent/ws, "
            "AMENT_PREFIX_PATH /nonexistent/install/share\n"
            "          <geometry><mesh filename=\"package://robot/m.stl\"/></geometry>\n"
            "                    ^\n");
  const PackageSearch nothing;
  EXPECT_EQ(RobotModel::FromUrdfString(xml, "robot.urdf", {}, &nothing).diagnostics.Format(),
            "robot.urdf:5:17: error: collision of link 'a': mesh package 'robot' of "
            "'package://robot/m.stl' not found; searched: nothing (set ROS_PACKAGE_PATH or "
            "AMENT_PREFIX_PATH, or pass --package-path DIR)\n"
            "          <geometry><mesh filename=\"package://robot/m.stl\"/></geometry>\n"
            "                    ^\n");
}

TEST(Xacro, RejectsAFileNamedXacro) {
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(kTestData + "arm.urdf.xacro");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            kTestData +
                "arm.urdf.xacro:1:1: error: the file name ends in .xacro: this is a xacro file, "
                "not a URDF; run xacro first: xacro in.urdf.xacro > out.urdf\n"
                "    <?xml version=\"1.0\"?>\n"
                "    ^\n");
}

TEST(Xacro, RejectsTheXacroNamespaceAndExpressionsInAUrdf) {
  EXPECT_EQ(Errors("<?xml version=\"1.0\"?>\n<robot name=\"r\" "
                   "xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n</robot>\n"),
            "robot.urdf:2:17: error: xmlns:xacro: this is a xacro file, not a URDF; run xacro "
            "first: xacro in.urdf.xacro > out.urdf\n"
            "    <robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n"
            "                    ^\n");
  EXPECT_EQ(
      Errors(TwoLinks("revolute", "0 0 1", R"(lower="${-pi}" upper="1" velocity="1" effort="1")")),
      "robot.urdf:9:19: error: a xacro expression '${...}': this is a xacro file, not a "
      "URDF; run xacro first: xacro in.urdf.xacro > out.urdf\n"
      "        <limit lower=\"${-pi}\" upper=\"1\" velocity=\"1\" effort=\"1\"/>\n"
      "                      ^\n");
  // In a comment, ${...} is only text.
  const LoadResult<RobotModel> commented = RobotModel::FromUrdfString(
      Robot("  <!-- generated from ${name}.xacro -->\n  <link name=\"a\"/>\n"), "robot.urdf");
  EXPECT_TRUE(commented.ok()) << commented.diagnostics.Format();
}

TEST(SafetyController, ReadsTheSoftLimits) {
  std::string xml = TwoLinks();
  xml.replace(xml.find("  </joint>"), 0,
              "    <safety_controller soft_lower_limit=\"-0.9\" soft_upper_limit=\"0.8\" "
              "k_position=\"100\" k_velocity=\"40\"/>\n");
  const LoadResult<RobotModel> result = RobotModel::FromUrdfString(xml, "robot.urdf");
  ASSERT_TRUE(result.ok()) << result.diagnostics.Format();
  const JointLimits& limits = result.value->joints()[0].limits;
  EXPECT_TRUE(limits.has_safety_controller && limits.has_soft_lower && limits.has_soft_upper);
  EXPECT_EQ(limits.soft_lower, -0.9);
  EXPECT_EQ(limits.soft_upper, 0.8);
  EXPECT_EQ(limits.k_position, 100.0);
  EXPECT_EQ(limits.k_velocity, 40.0);
  EXPECT_EQ(limits.safety_where.line, 10);
}

TEST(UrdfLoader, ReportsAnUnsupportedGeometryAndABadCapsule) {
  EXPECT_EQ(Errors(Robot(R"(  <link name="a">
    <collision name="c">
      <geometry><cone radius="1"/></geometry>
    </collision>
    <collision name="d">
      <geometry><capsule radius="-0.1" length="0.2"/></geometry>
    </collision>
  </link>
)")),
            "robot.urdf:5:17: error: collision 'c' of link 'a': unsupported geometry <cone> "
            "(expected box, sphere, cylinder, capsule or mesh)\n"
            "          <geometry><cone radius=\"1\"/></geometry>\n"
            "                    ^\n"
            "robot.urdf:8:17: error: collision 'd' of link 'a': capsule radius must be > 0 and "
            "finite, got -0.1\n"
            "          <geometry><capsule radius=\"-0.1\" length=\"0.2\"/></geometry>\n"
            "                    ^\n");
}

TEST(UrdfLoader, ReportsAnUnknownChildLink) {
  EXPECT_EQ(Errors(Robot(R"(  <link name="a"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="nowhere"/>
  </joint>
)")),
            "robot.urdf:6:5: error: joint 'j': unknown child link 'nowhere'\n"
            "        <child link=\"nowhere\"/>\n"
            "        ^\n");
}

// urdfdom's links own their children: on a cycle of joints they own each other and leaked
// (found by tests/fuzz/urdf_fuzzer). The cycle is refused before urdfdom parses the file,
// also behind a valid root and for a joint that is its own parent.
TEST(UrdfLoader, RefusesACycleOfJointsBeforeUrdfdomParsesIt) {
  EXPECT_EQ(Errors(Robot(R"(  <link name="root"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="ra" type="fixed"><parent link="root"/><child link="a"/></joint>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>
)")),
            "robot.urdf:8:51: error: link 'a' has two parent joints: 'ra' (line 6) and 'ba'; a "
            "URDF must be a tree\n"
            "      <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child "
            "link=\"a\"/></joint>\n"
            "                                                      ^\n");
  EXPECT_EQ(Errors(Robot(R"(  <link name="a"/>
  <joint name="aa" type="fixed"><parent link="a"/><child link="a"/></joint>
)")),
            "robot.urdf:4:3: error: the joints form a cycle: 'aa' (a -> a); a URDF must be a "
            "tree\n"
            "      <joint name=\"aa\" type=\"fixed\"><parent link=\"a\"/><child "
            "link=\"a\"/></joint>\n"
            "      ^\n");
}

TEST(UrdfLoader, TurnsUrdfdomConsoleMessagesIntoDiagnosticsAndPrintsNothing) {
  const std::string xml = Robot(R"(  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="b"/>
    <calibration rising="abc"/>
  </joint>
)");
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const std::string errors = Errors(xml);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(errors,
            "robot.urdf:2:1: error: urdfdom: rising value (abc) is not a valid float\n"
            "    <robot name=\"r\">\n"
            "    ^\n"
            "robot.urdf:5:3: error: urdfdom: Could not parse calibration element for joint  [j]\n"
            "      <joint name=\"j\" type=\"fixed\">\n"
            "      ^\n"
            "robot.urdf:2:1: error: urdfdom: joint xml is not initialized correctly\n"
            "    <robot name=\"r\">\n"
            "    ^\n");
}

TEST(UrdfLoader, ReportsMimicJointsInsteadOfIgnoringThem) {
  EXPECT_EQ(Errors(Robot(R"(  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <mimic joint="other"/>
  </joint>
)")),
            "robot.urdf:8:5: error: joint 'j': <mimic> joints are not supported\n"
            "        <mimic joint=\"other\"/>\n"
            "        ^\n");
}

// urdfdom leaks memory on a cycle of joints (LeakSanitizer): the tree is checked first, and
// a cycle or a link with two parents is a located error.
TEST(UrdfLoader, ReportsACycleOfJointsBeforeUrdfdomReadsTheTree) {
  const std::string path = kTestData + "cyclic.urdf";
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(path);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            path +
                ":16:3: error: the joints form a cycle: 'j_ab' (a -> b), 'j_bc' (b -> c), "
                "'j_ca' (c -> a); a URDF must be a tree\n"
                "      <joint name=\"j_ab\" type=\"continuous\">\n"
                "      ^\n");
}

TEST(UrdfLoader, ReportsACycleWithoutARootLink) {
  const std::string path = kTestData + "pure_cycle.urdf";
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(path);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            path +
                ":7:3: error: the joints form a cycle: 'j_ab' (a -> b), 'j_ba' (b -> a); a URDF "
                "must be a tree\n"
                "      <joint name=\"j_ab\" type=\"fixed\">\n"
                "      ^\n");
}

TEST(UrdfLoader, ReportsALinkWithTwoParentJointsAtTheSecondOne) {
  const std::string path = kTestData + "two_parents.urdf";
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(path);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            path +
                ":18:5: error: link 'c' has two parent joints: 'j_ac' (line 12) and 'j_bc'; a "
                "URDF must be a tree\n"
                "        <child link=\"c\"/>\n"
                "        ^\n");
}

// A serial chain of `joints` continuous joints l0 -> l1 -> ...
std::string LongChain(int joints) {
  std::string body = "  <link name=\"l0\"/>\n";
  for (int i = 0; i < joints; ++i) {
    const std::string n = std::to_string(i), next = std::to_string(i + 1);
    body += "  <link name=\"l" + next + "\"/>\n  <joint name=\"j" + n +
            "\" type=\"continuous\"><parent link=\"l" + n + "\"/><child link=\"l" + next +
            "\"/><axis xyz=\"0 0 1\"/></joint>\n";
  }
  return Robot(body);
}

TEST(UrdfLoader, RefusesMoreLinksOrJointsThanTheLimitAtTheFirstOneBeyondIt) {
  // Line 3 is l0; joint i adds its link (line 4 + 2i) then itself (line 5 + 2i): link 1001
  // (the 1002nd) comes before joint 1000 (the 1001st).
  const std::string links = Errors(LongChain(kMaxRobotJoints + 5));
  EXPECT_EQ(links.substr(0, links.find('\n')),
            "robot.urdf:" + std::to_string(4 + 2 * kMaxRobotJoints) +
                ":3: error: more than 1001 links; ccert reads at most that many (a humanoid has "
                "~60)");
  // 1001 joints between two links: the joint limit, before the tree is looked at.
  std::string body = "  <link name=\"a\"/>\n  <link name=\"b\"/>\n";
  for (int i = 0; i <= kMaxRobotJoints; ++i)
    body += "  <joint name=\"j" + std::to_string(i) +
            "\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n";
  const std::string joints = Errors(Robot(body));
  EXPECT_EQ(joints.substr(0, joints.find('\n')),
            "robot.urdf:" + std::to_string(5 + kMaxRobotJoints) +
                ":3: error: more than 1000 joints; ccert reads at most that many (a humanoid has "
                "~60)");
}

TEST(UrdfLoader, RefusesMoreActiveJointsThanTheLimit) {
  EXPECT_EQ(Errors(LongChain(kMaxActiveJoints + 1)),
            "robot.urdf:2:1: error: 501 active joints; at most 500 are analysed (a humanoid has "
            "~60)\n"
            "    <robot name=\"r\">\n"
            "    ^\n");
  const LoadResult<RobotModel> at_limit =
      RobotModel::FromUrdfString(LongChain(kMaxActiveJoints), "robot.urdf");
  EXPECT_TRUE(at_limit.ok()) << at_limit.diagnostics.Format();
}

// A file over the size limit is refused before it is read (the test writes it, sparse).
TEST(UrdfLoader, RefusesAFileOverTheSizeLimitBeforeReadingIt) {
  const std::string path = ::testing::TempDir() + "/oversized.urdf";
  {
    std::ofstream out(path, std::ios::binary);
    out << Robot("  <link name=\"a\"/>\n");
    out.seekp(kMaxUrdfBytes);
    out << "\n";
  }
  const LoadResult<RobotModel> result = RobotModel::FromUrdfFile(path);
  std::filesystem::remove(path);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.diagnostics.Format(),
            path +
                ":1:1: error: the URDF is 16777217 bytes; at most 16777216 (16 MiB) are read "
                "(a robot's URDF without meshes is a few hundred kB)\n");
  const std::string text(static_cast<size_t>(kMaxUrdfBytes) + 1, ' ');
  EXPECT_EQ(Errors(text),
            "robot.urdf:1:1: error: the URDF is 16777217 bytes; at most 16777216 (16 MiB) are "
            "read (a robot's URDF without meshes is a few hundred kB)\n");
}

}  // namespace
}  // namespace ccert::model
