// `ccert check --time-budget` on a case whose analysis takes far longer than the budget (a
// generated 300-joint chain under {F_P', F_V, F_A}: minutes without a budget). Issue 17: the
// budget overran 3–5× (500 joints: 96 s with a 30 s budget) because per-joint work ignored
// the deadline. The one timed test of the suite: it compares the elapsed time with the budget
// as a ratio, not a speed.
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "tests/reports/report_samples.h"

namespace ccert::cli {
namespace {

namespace testing = reports::testing;

// An inline chain of `joints` identical revolute joints, ±1 rad, ±1.5 rad/s, ±2 rad/s², 500 Hz.
std::string ChainCase(int joints) {
  std::string text = "ccert: 1\nname: long_chain\nrobot:\n  chain:\n    name: chain\n    joints:\n";
  std::string q;
  for (int i = 0; i < joints; ++i) {
    const std::string n = std::to_string(i);
    text += "      - {name: j" + n + ", link: l" + n +
            ", type: revolute, axis: [0, 0, 1], origin: {xyz: [0, 0, 0.1]}}\n";
    q += i == 0 ? "0" : ", 0";
  }
  return text +
         "control: {level: velocity, dt: 0.002, execution: exact}\n"
         "limits: {position: {min: -1, max: 1}, velocity: 1.5, acceleration: 2}\n"
         "estate_constraints:\n  - builtin: f_P\n  - builtin: f_V\n"
         "control_constraints:\n  - builtin: \"F_P'\"\n  - builtin: F_V\n  - builtin: F_A\n"
         "initial:\n  q: [" +
         q + "]\nasb: none\n";
}

// GCC defines __SANITIZE_ADDRESS__; clang (the sanitizer pass of .ci/run) has __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define CCERT_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define CCERT_TEST_SANITIZED 1
#endif
#endif
#if defined(CCERT_TEST_SANITIZED)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

TEST(TimeBudget, ALargeCaseEndsInconclusiveWithinTheBudgetAndSaysWhy) {
  constexpr double kBudget = 2.0;  // [s]
  // What the budget does not cover: loading and lowering the case before the analysis starts
  // (`ccert lint` of this case takes 0.3–0.5 s on a loaded 2-core machine), with headroom.
  constexpr double kStartupAllowance = 1.0;  // [s]
  const std::string dir = testing::FreshDir("time_budget_case");
  testing::WriteText(dir + "/case.yaml", ChainCase(300));
  CheckCommand command;
  command.case_path = dir + "/case.yaml";
  command.report_dir = dir + "/report";
  command.analysis.time_budget_s = kBudget;
  command.progress = false;
  std::ostringstream out, err;
  const auto start = std::chrono::steady_clock::now();
  const int exit_code = RunCheck(command, out, err);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(exit_code, analyzer::kExitInconclusive) << err.str();
  const std::string json = testing::ReadText(dir + "/report/report.json");
  EXPECT_NE(json.find("\"verdict\": \"inconclusive\""), std::string::npos);
  EXPECT_NE(json.find("\"reason\": \"time budget exhausted (2 s)"), std::string::npos);
  EXPECT_NE(out.str().find("time budget exhausted (2 s) before this joint was analysed"),
            std::string::npos);
  if (kSanitized)
    GTEST_SKIP() << "the elapsed/budget ratio is not checked under sanitizers: loading and "
                    "report writing run ~3x slower there and are outside the budget";
  EXPECT_LE(elapsed, 1.1 * kBudget + kStartupAllowance)
      << "elapsed " << elapsed << " s for a budget of " << kBudget << " s";
}

}  // namespace
}  // namespace ccert::cli
