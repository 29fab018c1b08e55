// `ccert init` through the binary: the case it writes for the bundled arm and for the ROS
// fixtures (URDF + joint_limits.yaml) lints and checks; bad inputs are located errors, exit 2.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "tests/cli/run_ccert.h"

namespace ccert::cli {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCcert;
using testing::RunResult;

const std::string kData = "tests/constraints/data";
const std::string kMini = kData + "/ros_ws/src/mini_description/urdf/mini.urdf";
const std::string kPackages = " --package-path " + kData + "/ros_ws";

std::string FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ccert_init_test_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// The value of the first "  KEY: VALUE" line of `text`, read as a path from `case_dir` (the
// folder of the case file), normalised; empty when there is no such line.
fs::path PathWrittenFor(const std::string& text, const std::string& key,
                        const std::string& case_dir) {
  const std::string prefix = "  " + key + ": ";
  const size_t at = text.find("\n" + prefix);
  if (at == std::string::npos) return {};
  const size_t begin = at + 1 + prefix.size();
  const fs::path written = text.substr(begin, text.find('\n', begin) - begin);
  return (fs::path(case_dir) / written).lexically_normal();
}

TEST(Init, TheArmCaseHasTheUrdfLimitsTheRecommendedSetAndComments) {
  const RunResult result = RunCcert("init cases/robots/arm_6dof.urdf");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const std::string& text = result.out;
  for (const char* expected :
       {"ccert: 1\nname: arm_6dof\n", "  urdf: cases/robots/arm_6dof.urdf\n",
        "  active_joints: [joint1, joint2, joint3, joint4, joint5, joint6]\n",
        "  dt: 0.001          # CHECK: your controller's period [s]",
        "    joint1: {min: -1, max: 1}\n", "  velocity:          # ±[rad/s] from the URDF",
        "    joint6: 1.5\n", "# CHECK: a URDF has no acceleration limit", "    joint3: 7.5\n",
        "  - builtin: f_P\n  - builtin: f_V\n  - builtin: f_A\n",
        "control_constraints:\n  - builtin: \"F_P'\"\n  - builtin: F_V\n  - builtin: F_A\n\n",
        "  q: [0, 0, 0, 0, 0, 0]", "asb: none\n"})
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n---\n" << text;
  EXPECT_EQ(text.find("F_J"), std::string::npos);                    // no jerk limit known
  EXPECT_EQ(RunCcert("init cases/robots/arm_6dof.urdf").out, text);  // deterministic
}

TEST(Init, TheArmCaseWrittenElsewhereLintsAndIsCertified) {
  const std::string dir = FreshDir("arm");
  const RunResult init = RunCcert("init cases/robots/arm_6dof.urdf --out " + dir + "/arm.yaml");
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_EQ(init.out, "");
  EXPECT_EQ(init.err, "ccert init: wrote " + dir + "/arm.yaml (6 joints); next: ccert lint " + dir +
                          "/arm.yaml\n");
  // The URDF path is written relative to the case file's folder (when they share more than
  // the root: a source tree under the same temporary folder), or absolute.
  const std::string text = ReadFile(dir + "/arm.yaml");
  EXPECT_EQ(PathWrittenFor(text, "urdf", dir),
            fs::path(CCERT_SOURCE_DIR "/cases/robots/arm_6dof.urdf").lexically_normal())
      << text;
  const RunResult lint = RunCcert("lint " + dir + "/arm.yaml");
  EXPECT_EQ(lint.exit_code, 0) << lint.err;
  EXPECT_NE(lint.out.find(": valid: 6 joints, 36 control constraint rows, 0 warnings\n"),
            std::string::npos)
      << lint.out;
  const RunResult check = RunCcert("check --quiet " + dir + "/arm.yaml");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("): certified\n"), std::string::npos) << check.out;
}

TEST(Init, EveryBundledRobotGivesACaseThatLints) {
  const std::string dir = FreshDir("robots");
  for (const char* robot : {"arm_6dof", "mesh_arm", "panda", "planar_3dof", "ur5e"}) {
    const std::string out = dir + "/" + robot + ".yaml";
    const RunResult init =
        RunCcert("init cases/robots/" + std::string(robot) + ".urdf --out " + out);
    EXPECT_EQ(init.exit_code, 0) << robot << "\n" << init.err;
    const RunResult lint = RunCcert("lint " + out);
    EXPECT_EQ(lint.exit_code, 0) << robot << "\n" << lint.err;
  }
}

TEST(Init, TakesTheJointLimitsFileAndItsJerkLimits) {
  const std::string dir = FreshDir("mini");
  const RunResult init = RunCcert("init " + kMini + " --joint-limits " + kData +
                                  "/joint_limits.yaml --out " + dir + "/mini.yaml" + kPackages);
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const std::string text = ReadFile(dir + "/mini.yaml");
  for (const char* expected :
       {"  #   joint1: position ±2.8 rad (URDF), velocity ±2 rad/s, acceleration ±15 rad/s², "
        "jerk ±7500 rad/s³\n",
        "  #   joint3: velocity ±2.5 rad/s, acceleration ±10 rad/s², jerk ±5000 rad/s³, no "
        "position limit (continuous)\n",
        "  - builtin: f_P\n    joints: [joint1, joint2]   # the joints with a position limit\n",
        "  - builtin: F_J", "  q: [0, 0, 0]"})
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n---\n" << text;
  EXPECT_EQ(
      PathWrittenFor(text, "from", dir),
      fs::path(CCERT_SOURCE_DIR "/tests/constraints/data/joint_limits.yaml").lexically_normal())
      << text;
  // Every acceleration is in the file: no placeholder.
  EXPECT_EQ(text.find("acceleration:"), std::string::npos) << text;
  // The continuous joint's warning is shown once, at the generated file.
  EXPECT_NE(init.err.find(dir + "/mini.yaml:"), std::string::npos) << init.err;
  const RunResult lint = RunCcert("lint " + dir + "/mini.yaml" + kPackages);
  EXPECT_EQ(lint.exit_code, 0) << lint.err;
  const RunResult check =
      RunCcert("check --quiet --time-budget 60 " + dir + "/mini.yaml" + kPackages);
  EXPECT_TRUE(check.exit_code == 0 || check.exit_code == 1 || check.exit_code == 3)
      << check.exit_code << "\n"
      << check.out << check.err;
  EXPECT_NE(check.out.find("case mini ("), std::string::npos) << check.out << check.err;
}

TEST(Init, GivesPlaceholdersToCheckWhereTheFileHasNoAccelerationLimit) {
  const std::string dir = FreshDir("partial");
  const RunResult init =
      RunCcert("init " + kMini + " --joint-limits " + kData + "/joint_limits_partial.yaml --out " +
               dir + "/partial.yaml" + kPackages);
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const std::string text = ReadFile(dir + "/partial.yaml");
  EXPECT_NE(text.find("  acceleration:      # ±[rad/s²]\n    joint1: 10\n    joint3: 13\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("F_J"), std::string::npos);  // jerk for joint1 only
  EXPECT_EQ(RunCcert("lint " + dir + "/partial.yaml" + kPackages).exit_code, 0);
}

TEST(Init, BadInputsAreLocatedErrorsWithExitCode2) {
  const RunResult missing = RunCcert("init cases/robots/none.urdf");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.out, "");
  EXPECT_EQ(missing.err,
            "cases/robots/none.urdf: error: cannot open URDF file: No such file or directory\n"
            "ccert init: cases/robots/none.urdf: no case written\n");
  const RunResult tip = RunCcert("init cases/robots/panda.urdf --tip panda_hand");
  EXPECT_EQ(tip.exit_code, 2);
  EXPECT_EQ(tip.err.rfind("cases/robots/panda.urdf: error: unknown tip link 'panda_hand'", 0), 0u)
      << tip.err;
  const RunResult limits =
      RunCcert("init " + kMini + " --joint-limits " + kData + "/joint_limits_bad.yaml" + kPackages);
  EXPECT_EQ(limits.exit_code, 2);
  EXPECT_EQ(limits.out, "");
  EXPECT_EQ(limits.err.rfind(kData + "/joint_limits_bad.yaml:3:26: error: "
                                     "joint_limits.joint1.has_velocity_limits must be true or "
                                     "false, got 'yes'\n",
                             0),
            0u)
      << limits.err;
  const RunResult no_file = RunCcert("init cases/robots/arm_6dof.urdf --joint-limits none.yaml");
  EXPECT_EQ(no_file.exit_code, 2);
  EXPECT_EQ(no_file.err,
            "none.yaml: error: cannot read the joint-limits file: No such file or directory\n"
            "ccert init: none.yaml: no case written\n");
  const RunResult out = RunCcert("init cases/robots/arm_6dof.urdf --out /nonexistent/dir/a.yaml");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_EQ(out.err,
            "/nonexistent/dir/a.yaml: error: cannot write the case file: No such file or "
            "directory\n");
  EXPECT_EQ(RunCcert("init").exit_code, 2);
}

}  // namespace
}  // namespace ccert::cli
