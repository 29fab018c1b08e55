// Golden tests of `ccert lint`: every bundled case lints with exit code 0 and a
// deterministic normalised problem; bad inputs and bad usage exit with 2 and the exact
// diagnostics on stderr. Runs the built binary (CCERT_BINARY_DIR/bin/ccert).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/run_ccert.h"

namespace {

namespace fs = std::filesystem;
using ccert::cli::testing::ReadFile;
using ccert::cli::testing::RunCcert;
using ccert::cli::testing::RunResult;

std::vector<std::string> BundledCases() {
  std::vector<std::string> cases;
  for (const auto& entry : fs::directory_iterator(fs::path(CCERT_SOURCE_DIR) / "cases")) {
    if (entry.path().extension() == ".yaml") {
      cases.push_back("cases/" + entry.path().filename().string());
    }
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

TEST(Lint, AcceptsEveryBundledCase) {
  const std::vector<std::string> cases = BundledCases();
  ASSERT_GE(cases.size(), 10u);
  for (const std::string& c : cases) {
    const RunResult result = RunCcert("lint " + c);
    EXPECT_EQ(result.exit_code, 0) << c << "\n" << result.err;
    EXPECT_EQ(result.err, "") << c;
    EXPECT_EQ(result.out.rfind("case ", 0), 0u) << c;
    EXPECT_NE(result.out.find("compiled: "), std::string::npos) << c;
  }
}

TEST(Lint, PrintsTheSameOutputEveryRun) {
  for (const std::string& c : BundledCases()) {
    const RunResult first = RunCcert("lint " + c);
    const RunResult second = RunCcert("lint " + c);
    EXPECT_EQ(first.out, second.out) << c;
  }
}

// The normalised problem of experiment 1 up to its constraint list (the line with the
// content hash is left out: it changes whenever the robot's URDF does).
TEST(Lint, PrintsRobotPeriodLimitsEnvelopesInitialStateAndAsb) {
  const RunResult result = RunCcert("lint cases/06_experiment_1.yaml");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const size_t second_line = result.out.find('\n') + 1;
  const size_t third_line = result.out.find('\n', second_line) + 1;
  EXPECT_EQ(result.out.substr(0, second_line), "case experiment_1 (cases/06_experiment_1.yaml)\n");
  EXPECT_EQ(result.out.substr(second_line, 22), "content hash: fnv1a64 ");
  const std::string expected = R"out(robot arm_6dof from robots/arm_6dof.urdf
  active joints (3): joint2, joint3, joint5
  locked joints: joint1 = 0, joint4 = 0, joint6 = 0
control: level velocity, dt 0.002 s, execution exact
limits [rad, rad/s, rad/s², rad/s³; m for prismatic joints]:
  joint   q_min  q_max  qd_min  qd_max  qdd_min  qdd_max  qddd_min  qddd_max
  joint2  -1     1      -1.5    1.5     -2       2        -         -
  joint3  -1     1      -1.5    1.5     -2       2        -         -
  joint5  -1     1      -1.5    1.5     -2       2        -         -
obstacles (0):
links with collision geometry (5): body2, body3, body4, body5, body6
pairs: 0
envelopes: joint e_j 0.1 rad, cartesian e_c 0 m
params: (none)
initial state: q [0, 0, 0.6], qd [0, 0, 0], qdd [0, 0, 0]
asb: none
e-state constraints (3 as written):
)out";
  EXPECT_EQ(result.out.substr(third_line, expected.size()), expected);
}

TEST(Lint, PrintsEveryCompiledConstraintWithItsEquationAndLine) {
  const RunResult result = RunCcert("lint cases/09_user_jerk_constraint.yaml");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(
      result.out.find("cases/09_user_jerk_constraint.yaml:29:5: control jerk_upper(joint1)\n"
                      "    ((u[0] - qd[0]) / dt - qdd[0]) / dt <= jerk_scale * qddd_max[0]\n"),
      std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("[built-in F_V, eq 20–21]"), std::string::npos);
  EXPECT_NE(result.out.find("params: jerk_scale = 0.8\n"), std::string::npos);
}

TEST(Lint, ReportsEveryErrorOfABadCaseWithExitCode2) {
  const RunResult result = RunCcert("lint tests/constraints/data/bad_many_errors.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(
      result.err,
      R"out(tests/constraints/data/bad_many_errors.yaml:8:7: error: control.dt must be > 0 [s], got 0
      dt: 0
          ^
tests/constraints/data/bad_many_errors.yaml:19:13: error: environment.obstacles[0].size must have 3 elements, got 2
          size: [1, 1]
                ^
tests/constraints/data/bad_many_errors.yaml:30:6: error: asb: missing required key 'alpha'
    asb: {kind: mixable}
         ^
tests/constraints/data/bad_many_errors.yaml:14:3: error: unknown key 'jrek' in limits (did you mean 'jerk'?); expected one of: from, position, velocity, acceleration, jerk
      jrek: 10
      ^
tests/constraints/data/bad_many_errors.yaml:11:19: error: limits.position: min must be < max [rad], got min 1 and max -1
      position: {min: 1, max: -1}
                      ^
tests/constraints/data/bad_many_errors.yaml:12:13: error: limits.velocity must be > 0 [rad/s], got -1.5
      velocity: -1.5
                ^
tests/constraints/data/bad_many_errors.yaml:13:17: error: limits.acceleration must be a finite number, got .inf
      acceleration: .inf
                    ^
tests/constraints/data/bad_many_errors.yaml:29:6: error: initial.q must have 3 elements (one per active joint: joint1, joint2, joint3), got 2
      q: [0, 0]
         ^
tests/constraints/data/bad_many_errors.yaml:24:22: error: control_constraints[0].joints[1]: unknown joint 'joint9'; the active joints are joint1, joint2, joint3
        joints: [joint1, joint9]
                         ^
tests/constraints/data/bad_many_errors.yaml: 9 errors
)out");
}

TEST(Lint, ReportsAMissingUrdfWithExitCode2) {
  const RunResult result = RunCcert("lint tests/constraints/data/bad_missing_urdf.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(
      result.err,
      R"out(tests/constraints/data/bad_missing_urdf.yaml:5:9: error: robot.urdf: cannot read URDF file 'robots/does_not_exist.urdf' (looked for tests/constraints/data/robots/does_not_exist.urdf)
      urdf: robots/does_not_exist.urdf
            ^
tests/constraints/data/bad_missing_urdf.yaml: 1 error
)out");
}

TEST(Lint, PassesThroughUrdfDiagnosticsWithExitCode2) {
  const RunResult result = RunCcert("lint tests/constraints/data/bad_broken_urdf.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(
      result.err,
      R"out(tests/constraints/data/broken.urdf:13:5: error: joint 'j2': unknown parent link 'nowhere'
        <parent link="nowhere"/>
        ^
tests/constraints/data/bad_broken_urdf.yaml: 1 error
)out");
}

// Issue 16: package:// through --package-path (repeatable; it never takes CASE) and the
// environment, and a package found nowhere.
TEST(Lint, ResolvesPackageUrisThroughPackagePathOptionsAndTheEnvironment) {
  unsetenv("ROS_PACKAGE_PATH");
  unsetenv("AMENT_PREFIX_PATH");
  const std::string ros_case = "tests/constraints/data/ros_case.yaml";
  const RunResult one = RunCcert("lint --package-path tests/constraints/data/ros_ws " + ros_case);
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.err, "");
  EXPECT_NE(one.out.find("robot mini from package://mini_description/urdf/mini.urdf\n"),
            std::string::npos)
      << one.out;
  const RunResult two = RunCcert(
      "lint --package-path /nonexistent --package-path tests/constraints/data/ros_ws " + ros_case);
  EXPECT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(two.out, one.out);
  setenv("ROS_PACKAGE_PATH", "tests/constraints/data/ros_ws", 1);
  const RunResult from_environment = RunCcert("lint " + ros_case);
  unsetenv("ROS_PACKAGE_PATH");
  EXPECT_EQ(from_environment.exit_code, 0) << from_environment.err;
  const RunResult missing = RunCcert("lint " + ros_case);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err,
            ros_case +
                ":6:9: error: robot.urdf: package 'mini_description' of "
                "'package://mini_description/urdf/mini.urdf' not found; searched: nothing (set "
                "ROS_PACKAGE_PATH or AMENT_PREFIX_PATH, or pass --package-path DIR)\n"
                "      urdf: package://mini_description/urdf/mini.urdf\n"
                "            ^\n" +
                ros_case + ": 1 error\n");
}

TEST(Lint, ReportsAMissingCaseFileWithExitCode2) {
  const RunResult result = RunCcert("lint cases/no_such_case.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "cases/no_such_case.yaml: error: cannot read case file: No such file or "
            "directory\ncases/no_such_case.yaml: 1 error\n");
}

// Issue 16: several files, each with its diagnostics or its problem, one summary line for all,
// the worst exit code.
TEST(Lint, LintsSeveralFilesWithOneSummaryLineAndTheWorstExitCode) {
  const std::string a = "cases/03_case_study_2_reformulated.yaml";
  const std::string b = "cases/10_panda_urdf_limits.yaml";
  const std::string bad = "tests/constraints/data/bad_missing_urdf.yaml";
  const RunResult valid = RunCcert("lint " + a + " " + b);
  EXPECT_EQ(valid.exit_code, 0) << valid.err;
  EXPECT_EQ(valid.out, RunCcert("lint " + a).out + RunCcert("lint " + b).out +
                           "lint: 2 case files: 2 valid, 0 with errors; 0 errors, 0 warnings\n");
  const RunResult mixed = RunCcert("lint " + a + " " + bad + " " + b + " cases/none.yaml");
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_EQ(mixed.out, RunCcert("lint " + a).out + RunCcert("lint " + b).out);
  EXPECT_EQ(mixed.err, RunCcert("lint " + bad).err +
                           "cases/none.yaml: error: cannot read case file: No such file or "
                           "directory\ncases/none.yaml: 1 error\n"
                           "lint: 4 case files: 2 valid, 2 with errors; 2 errors, 0 warnings\n");
  // One file: no summary beyond its own closing line.
  EXPECT_EQ(RunCcert("lint " + a).out.find("lint: "), std::string::npos);
}

TEST(Lint, TreatsBadUsageAsExitCode2) {
  EXPECT_EQ(RunCcert("").exit_code, 2);
  EXPECT_EQ(RunCcert("lint").exit_code, 2);
  EXPECT_EQ(RunCcert("lint --frobnicate cases/01_case_study_1.yaml").exit_code, 2);
  const RunResult missing = RunCcert("lint");
  EXPECT_EQ(missing.err, "CASE is required\nRun with --help for more information.\n");
}

// Issue 16: cases/README.md's table says for each bundled case the verdict `ccert check`
// prints; the golden reports (which the golden tests compare with ccert's) must agree with it.
TEST(Docs, TheCasesReadmeGivesEachCaseTheVerdictOfItsGoldenReport) {
  const std::string readme = ReadFile(fs::path(CCERT_SOURCE_DIR) / "cases" / "README.md");
  for (const std::string& c : BundledCases()) {
    const std::string stem = fs::path(c).stem().string();
    const size_t row = readme.find("\n| `" + stem + ".yaml` |");
    ASSERT_NE(row, std::string::npos) << stem << " has no row in cases/README.md";
    const std::string line = readme.substr(row + 1, readme.find('\n', row + 1) - row - 1);
    const std::string last = line.substr(line.rfind("| `", line.size() - 2) + 3);
    const std::string said = last.substr(0, last.find('`'));
    const std::string golden =
        ReadFile(fs::path(CCERT_SOURCE_DIR) / "tests" / "reports" / "golden" / (stem + ".json"));
    const size_t at = golden.find("\"verdict\": \"");
    ASSERT_NE(at, std::string::npos) << stem;
    const std::string verdict = golden.substr(at + 12, golden.find('"', at + 12) - at - 12);
    EXPECT_EQ(said, verdict) << stem << ": cases/README.md says " << said;
  }
}

TEST(Lint, PrintsHelpWithExitCode0) {
  const RunResult result = RunCcert("--help");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.out.find("lint"), std::string::npos);
}

}  // namespace
