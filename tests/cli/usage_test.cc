// The command line itself, through the built binary: "did you mean" for a mistyped
// subcommand, long option or case-file key (exit 2, located for the key).
#include <gtest/gtest.h>

#include <string>

#include "tests/cli/run_ccert.h"

namespace ccert::cli {
namespace {

using testing::RunCcert;
using testing::RunResult;

TEST(Usage, AMistypedSubcommandSuggestsTheClosestOne) {
  const RunResult result = RunCcert("chek cases/01_case_study_1.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err,
            "ccert: error: unknown command 'chek'; did you mean 'check'?\n"
            "Run with --help for more information.\n");
  EXPECT_EQ(RunCcert("verify-crt a b").err,
            "ccert: error: unknown command 'verify-crt'; did you mean 'verify-cert'?\n"
            "Run with --help for more information.\n");
  // Nothing close: CLI11's own message, still exit 2.
  const RunResult far = RunCcert("frobnicate");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

TEST(Usage, AMistypedLongOptionSuggestsTheClosestOneOfItsSubcommand) {
  const RunResult quiet = RunCcert("check --quite cases/01_case_study_1.yaml");
  EXPECT_EQ(quiet.exit_code, 2);
  EXPECT_EQ(quiet.err,
            "ccert check: error: unknown option '--quite'; did you mean '--quiet'?\n"
            "Run with --help for more information.\n");
  const RunResult dir = RunCcert("check --report_dir=out cases/01_case_study_1.yaml");
  EXPECT_EQ(dir.exit_code, 2);
  EXPECT_EQ(dir.err,
            "ccert check: error: unknown option '--report_dir'; did you mean '--report-dir'?\n"
            "Run with --help for more information.\n");
  EXPECT_EQ(RunCcert("--verison").err,
            "ccert: error: unknown option '--verison'; did you mean '--version'?\n"
            "Run with --help for more information.\n");
  // An option of another subcommand is not suggested where it does not exist.
  const RunResult lint = RunCcert("lint --quiet cases/01_case_study_1.yaml");
  EXPECT_EQ(lint.exit_code, 2);
  EXPECT_EQ(lint.err.find("did you mean"), std::string::npos) << lint.err;
  // After `--` everything is a positional.
  EXPECT_EQ(RunCcert("lint -- --quite").err.find("did you mean"), std::string::npos);
}

TEST(Usage, AMistypedCaseFileKeySuggestsTheClosestAllowedKeyAtItsLine) {
  const RunResult result = RunCcert("lint tests/constraints/data/bad_many_errors.yaml");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("tests/constraints/data/bad_many_errors.yaml:14:3: error: unknown key "
                            "'jrek' in limits (did you mean 'jerk'?); expected one of: from, "
                            "position, velocity, acceleration, jerk\n"),
            std::string::npos)
      << result.err;
}

}  // namespace
}  // namespace ccert::cli
