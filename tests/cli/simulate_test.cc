// Tests of `ccert simulate` through the built binary (CCERT_BINARY_DIR/bin/ccert): the files it
// writes for a bundled experiment, what it prints, and its errors (exit 2).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

fs::path TempDir() {
  static int counter = 0;
  const fs::path dir =
      fs::temp_directory_path() /
      ("ccert_simulate_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::create_directories(dir);
  return dir;
}

// Runs `ccert ARGS` from the source directory.
RunResult RunCcert(const std::string& args) {
  const fs::path dir = TempDir();
  const std::string command = "cd '" CCERT_SOURCE_DIR "' && '" CCERT_BINARY_DIR "/bin/ccert' " +
                              args + " >'" + (dir / "out").string() + "' 2>'" +
                              (dir / "err").string() + "'";
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(dir / "out");
  result.err = ReadFile(dir / "err");
  fs::remove_all(dir);
  return result;
}

TEST(Simulate, Experiment3WritesTheTimeSeriesFiguresAndPage) {
  const fs::path out = TempDir() / "sim";
  const RunResult r = RunCcert("simulate cases/08_experiment_3.yaml --duration 1.5 -q --out '" +
                               out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");  // -q: no progress lines
  EXPECT_EQ(r.out.rfind("case experiment_3: simulated 1.5 s (750 steps of 0.002 s, execution "
                        "exact, ASB mixable)\n  no joint passed its position limit\n",
                        0),
            0u)
      << r.out;
  EXPECT_NE(r.out.find("never inside e_c = 0.05 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("written to " + out.string() +
                       ": simulation.csv, simulation.html, positions.svg, velocities.svg, "
                       "accelerations.svg, distances.svg\n"),
            std::string::npos)
      << r.out;
  const std::string csv = ReadFile(out / "simulation.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 752);  // stamp, header, 750 steps
  EXPECT_EQ(csv.rfind("# ccert ", 0), 0u);
  EXPECT_NE(csv.find("\nt_s,behaviour,qp_status,q_joint2_rad,"), std::string::npos);
  EXPECT_NE(csv.find(",d_body6_table_m"), std::string::npos);
  const std::string html = ReadFile(out / "simulation.html");
  EXPECT_NE(html.find("id=\"distances\""), std::string::npos);
  EXPECT_NE(html.find("<code>asb_steps</code>"), std::string::npos);
  for (const char* f : {"positions.svg", "velocities.svg", "accelerations.svg", "distances.svg"})
    EXPECT_EQ(ReadFile(out / f).rfind("<svg xmlns=", 0), 0u) << f;
  fs::remove_all(out.parent_path());
}

TEST(Simulate, NaivePositionLimitsPassTheLimitAndExitOne) {
  // Case 06 with F_P instead of F_P': the QP becomes infeasible and the fold-up overshoots.
  const fs::path dir = TempDir();
  std::string text = ReadFile(fs::path(CCERT_SOURCE_DIR) / "cases/06_experiment_1.yaml");
  text.replace(text.find("builtin: \"F_P'\""), 15, "builtin: F_P");
  text.replace(text.find("robots/arm_6dof.urdf"), 20,
               std::string(CCERT_SOURCE_DIR) + "/cases/robots/arm_6dof.urdf");
  std::ofstream((dir / "naive.yaml").string()) << text;
  const RunResult r = RunCcert("simulate -q '" + (dir / "naive.yaml").string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("a joint passed its position limit by 0.39"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the QP failed at "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing written (--out DIR"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(Simulate, ACaseWithoutTaskOrWithABadDurationIsBadInput) {
  const RunResult no_task = RunCcert("simulate cases/03_case_study_2_reformulated.yaml");
  EXPECT_EQ(no_task.exit_code, 2);
  EXPECT_EQ(no_task.err,
            "cases/03_case_study_2_reformulated.yaml: error: the case has no task: section; ccert "
            "simulate needs one (the motion asked of the controller, cases/README.md)\n");
  EXPECT_EQ(RunCcert("simulate cases/08_experiment_3.yaml --duration 0").exit_code, 2);
  EXPECT_EQ(RunCcert("simulate cases/08_experiment_3.yaml --execution sideways").exit_code, 2);
  EXPECT_EQ(RunCcert("simulate cases/missing.yaml").exit_code, 2);
}

}  // namespace
