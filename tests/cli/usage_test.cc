// The command line itself, through the built binary: "did you mean" for a mistyped
// subcommand, long option or case-file key (exit 2, located for the key); the bash completion
// script (run by bash) and the man page, both generated from the command line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// The subcommands `ccert --help` lists, in order.
std::vector<std::string> HelpSubcommands() {
  const std::string help = RunCcert("--help").out;
  std::vector<std::string> names;
  const size_t start = help.find("Subcommands:\n");
  EXPECT_NE(start, std::string::npos) << help;
  std::istringstream lines(help.substr(start + 13));
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string name;
    if (words >> name) names.push_back(name);
  }
  return names;
}

// Runs the completion function of `script` in bash on the command line `words` (the last is the
// word being completed) and returns COMPREPLY, one per line.
std::string Complete(const std::string& script, const std::string& words) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/ccert_completion_" + std::to_string(::getpid()) + ".bash";
  std::ofstream(path) << script;
  const std::string command = "bash -c 'source \"" + path + "\"; COMP_WORDS=(" + words +
                              "); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _ccert; printf \"%s\\n\" "
                              "\"${COMPREPLY[@]}\"'";
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return "popen failed";
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  pclose(pipe);
  return out;
}

TEST(Completion, TheBashScriptCompletesEverySubcommandAndItsOptions) {
  const RunResult result = RunCcert("completion bash");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string& script = result.out;
  const std::vector<std::string> subcommands = HelpSubcommands();
  ASSERT_EQ(subcommands, (std::vector<std::string>{"lint", "check", "verify-cert", "simulate",
                                                   "init", "completion"}));
  for (const std::string& s : subcommands)
    EXPECT_NE(script.find("    " + s + ")\n"), std::string::npos) << s << "\n" << script;
  // Run by bash: subcommands, options of the subcommand typed, the values of an option.
  EXPECT_EQ(Complete(script, "ccert ch"), "check\n");
  EXPECT_EQ(Complete(script, "ccert \"\""),
            "lint\ncheck\nverify-cert\nsimulate\ninit\ncompletion\n-h\n"
            "--help\n--version\n");
  EXPECT_EQ(Complete(script, "ccert check --qu"), "--quiet\n");
  EXPECT_EQ(Complete(script, "ccert check --report"), "--report-dir\n");
  EXPECT_EQ(Complete(script, "ccert lint --qu"), "\n");  // not an option of lint
  EXPECT_EQ(Complete(script, "ccert check --annotations g"), "github\n");
  EXPECT_EQ(Complete(script, "ccert init cases/robots/arm_6dof.urdf --joint"), "--joint-limits\n");
  EXPECT_EQ(Complete(script, "ccert completion b"), "bash\n");
  EXPECT_EQ(RunCcert("completion zsh").exit_code, 2);
}

TEST(ManPage, ListsEverySubcommandWithItsOptionsAndTheExitStatus) {
  const RunResult result = RunCcert("man");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string& page = result.out;
  EXPECT_EQ(page.rfind(".\\\" The ccert man page", 0), 0u) << page.substr(0, 200);
  EXPECT_NE(page.find(".TH CCERT 1 \"\" \"ccert "), std::string::npos);
  for (const std::string& s : HelpSubcommands()) {
    std::string roff;  // hyphens are escaped in roff
    for (const char c : s) roff += c == '-' ? std::string("\\-") : std::string(1, c);
    EXPECT_NE(page.find(".SS \"ccert " + roff + "\"\n"), std::string::npos) << s;
  }
  for (const char* option :
       {"\\fB\\-\\-report\\-dir\\fR \\fIVALUE\\fR", "\\fB\\-q\\fR, \\fB\\-\\-quiet\\fR",
        "\\fB\\-\\-joint\\-limits\\fR", "\\fB\\-\\-fail\\-on\\fR", ".SH EXIT STATUS\n"})
    EXPECT_NE(page.find(option), std::string::npos) << option;
  // The man subcommand itself is hidden from --help and the page.
  EXPECT_EQ(RunCcert("--help").out.find(" man "), std::string::npos);
  EXPECT_EQ(page.find(".SS \"ccert man\""), std::string::npos);
  // It renders (groff, when installed, reports no warning).
  if (std::system("command -v groff >/dev/null 2>&1") == 0) {
    const RunResult rendered = RunCcert("man | groff -man -Tutf8 -ww -z");
    EXPECT_EQ(rendered.exit_code, 0);
    EXPECT_EQ(rendered.err, "");
  }
}

}  // namespace
}  // namespace ccert::cli
