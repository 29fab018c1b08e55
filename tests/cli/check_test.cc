// `ccert check` as a command: --format and --fail-on parsing and defaults, exit codes on two fast
// cases, option validation, bad input and write failures, the chosen formats.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analyzer/check.h"
#include "cli/commands.h"
#include "tests/reports/report_samples.h"

namespace ccert::cli {
namespace {

using analyzer::Verdict;
using reports::AllReportFormats;
using reports::ReportFormat;
namespace testing = reports::testing;
using testing::Files;
using testing::FreshDir;
using testing::ReadText;
using testing::WriteText;

TEST(ReportFormats, ParsesNamesInAnyOrderOnce) {
  std::vector<ReportFormat> formats;
  std::string error;
  ASSERT_TRUE(ParseReportFormats("json,md,html,junit", &formats, &error));
  EXPECT_EQ(formats, AllReportFormats());
  ASSERT_TRUE(ParseReportFormats("junit,json,junit", &formats, &error));
  EXPECT_EQ(formats, (std::vector<ReportFormat>{ReportFormat::kJson, ReportFormat::kJunit}));
}

TEST(ReportFormats, AnUnknownNameIsAnErrorNamingTheValidOnes) {
  std::vector<ReportFormat> formats = {ReportFormat::kHtml};
  std::string error;
  EXPECT_FALSE(ParseReportFormats("json,pdf", &formats, &error));
  EXPECT_EQ(error,
            "--format: unknown format 'pdf'; valid formats: json, md, html, junit "
            "(comma-separated)");
  EXPECT_EQ(formats, std::vector<ReportFormat>{ReportFormat::kHtml});  // untouched
  EXPECT_FALSE(ParseReportFormats("", &formats, &error));
  EXPECT_FALSE(ParseReportFormats("json,", &formats, &error));
  EXPECT_FALSE(ParseReportFormats("JSON", &formats, &error));
}

TEST(FailOn, ParsesVerdictNamesOrNone) {
  std::vector<Verdict> verdicts;
  std::string error;
  ASSERT_TRUE(ParseFailOn("incompatible,asb_required", &verdicts, &error));
  EXPECT_EQ(verdicts, (std::vector<Verdict>{Verdict::kIncompatible, Verdict::kAsbRequired}));
  ASSERT_TRUE(ParseFailOn("none", &verdicts, &error));
  EXPECT_TRUE(verdicts.empty());
  EXPECT_FALSE(ParseFailOn("incompatible,unsafe", &verdicts, &error));
  EXPECT_EQ(error,
            "--fail-on: unknown verdict 'unsafe'; valid verdicts: certified, certified_with_asb, "
            "incompatible, asb_required, invalid, inconclusive (comma-separated), or none");
  EXPECT_FALSE(ParseFailOn("", &verdicts, &error));
}

TEST(FailOn, TheDefaultIsEveryVerdictButTheCertifiedOnes) {
  EXPECT_EQ(CheckCommand().fail_on,
            (std::vector<Verdict>{Verdict::kIncompatible, Verdict::kAsbRequired, Verdict::kInvalid,
                                  Verdict::kInconclusive}));
}

class Check : public ::testing::Test {
 protected:
  // Runs `ccert check` on `case_text`; returns the exit code.
  int Run(const char* case_text, std::vector<Verdict> fail_on,
          std::vector<ReportFormat> formats = AllReportFormats(), std::string report_dir = "") {
    const std::string dir = FreshDir("check_command_case");
    WriteText(dir + "/case.yaml", case_text);
    CheckCommand command;
    command.case_path = dir + "/case.yaml";
    command.report_dir = report_dir;
    command.formats = std::move(formats);
    // Generous: a full run takes ~0.5 s on an idle machine, and a budget near that made the
    // report depend on the machine's load (validity analysed or not) and two runs differ.
    command.analysis.time_budget_s = 30;
    command.progress = false;
    command.fail_on = std::move(fail_on);
    return RunCheck(command, out_, err_);
  }
  std::ostringstream out_, err_;
};

TEST_F(Check, AFindingExitsOneOnlyWhenItsVerdictIsListed) {
  const std::vector<Verdict> defaults = CheckCommand::DefaultFailOn();
  EXPECT_EQ(Run(testing::kIncompatibleCase, defaults), analyzer::kExitFinding) << err_.str();
  EXPECT_NE(out_.str().find("one_joint_naive ("), std::string::npos);
  EXPECT_NE(out_.str().find("): incompatible\n"), std::string::npos) << out_.str();
  EXPECT_EQ(Run(testing::kIncompatibleCase, {Verdict::kIncompatible}), analyzer::kExitFinding);
  EXPECT_EQ(Run(testing::kIncompatibleCase, {Verdict::kAsbRequired, Verdict::kInconclusive}),
            analyzer::kExitCertified);
  EXPECT_EQ(Run(testing::kIncompatibleCase, {}), analyzer::kExitCertified);
}

TEST_F(Check, ACertifiedCaseExitsZeroWhateverTheList) {
  EXPECT_EQ(Run(testing::kCompatibleCase, {Verdict::kCertified, Verdict::kInconclusive}),
            analyzer::kExitCertified)
      << out_.str();
  EXPECT_NE(out_.str().find("): certified\n"), std::string::npos) << out_.str();
}

TEST_F(Check, BadInputAndWriteFailuresIgnoreTheList) {
  EXPECT_EQ(Run("ccert: 1\nname: [\n", {}), analyzer::kExitBadInput);
  const std::string dir = FreshDir("check_command_unwritable");
  WriteText(dir + "/file", "");
  // The incompatible case: no certificate is written before the report.
  EXPECT_EQ(Run(testing::kIncompatibleCase, {}, AllReportFormats(), dir + "/file/sub"),
            analyzer::kExitInternalError);
  EXPECT_NE(err_.str().find("ccert: error: cannot write the report: " + dir + "/file/sub: "),
            std::string::npos)
      << err_.str();
}

// The files of a run of the incompatible case but certificate.txt, which is written when an
// analysis is proved (here validity).
std::set<std::string> ReportFiles(const std::string& dir) {
  std::set<std::string> names = Files(dir);
  names.erase("certificate.txt");
  return names;
}

TEST_F(Check, ALosingConcurrentRunExitsFourAndLeavesTheWinnersSet) {
  const std::string dir = FreshDir("check_command_locked");
  ASSERT_EQ(Run(testing::kIncompatibleCase, {}, {ReportFormat::kJson}, dir),
            analyzer::kExitCertified)
      << err_.str();
  const std::string first = ReadText(dir + "/report.json");
  // Another run holds the directory while it writes.
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  err_.str("");
  EXPECT_EQ(Run(testing::kCompatibleCase, {}, AllReportFormats(), dir),
            analyzer::kExitInternalError);
  close(fd);
  EXPECT_NE(err_.str().find("ccert: error: cannot write the report: " + dir +
                            ": another ccert check is writing this report directory ("),
            std::string::npos)
      << err_.str();
  EXPECT_EQ(ReportFiles(dir), (std::set<std::string>{"report.json", "witness_j0.csv"}));
  EXPECT_EQ(ReadText(dir + "/report.json"), first);
}

TEST_F(Check, WritesTheChosenFormatsAndTheWitnessTrace) {
  const std::string dir = FreshDir("check_command_md");
  EXPECT_EQ(Run(testing::kIncompatibleCase, {}, {ReportFormat::kMarkdown}, dir),
            analyzer::kExitCertified);
  EXPECT_EQ(ReportFiles(dir), (std::set<std::string>{"report.md", "witness_j0.csv"}));
  EXPECT_EQ(ReadText(dir + "/report.md").rfind("## ❌ Do not deploy: incompatible.", 0), 0u);
}

// Restores an environment variable on destruction.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST_F(Check, EveryFileNamesTheRunAndSourceDateEpochMakesItReproducible) {
  const auto run_of = [](const std::string& dir) {
    const std::string json = ReadText(dir + "/report.json");
    const size_t at = json.find("\"run_id\": \"");
    return at == std::string::npos ? std::string() : json.substr(at + 11, 16);
  };
  const ScopedEnv unset("SOURCE_DATE_EPOCH", nullptr);
  const std::string a = FreshDir("check_command_run_a"), b = FreshDir("check_command_run_b");
  ASSERT_EQ(Run(testing::kIncompatibleCase, {}, AllReportFormats(), a), analyzer::kExitCertified);
  ASSERT_EQ(Run(testing::kIncompatibleCase, {}, AllReportFormats(), b), analyzer::kExitCertified);
  const std::string run = run_of(a);
  ASSERT_EQ(run.size(), 16u) << ReadText(a + "/report.json");
  EXPECT_NE(run_of(b), run);  // two runs, two identifiers
  for (const std::string& file : Files(a))
    EXPECT_NE(ReadText(a + "/" + file).find(run), std::string::npos) << file;
  EXPECT_NE(ReadText(a + "/report.json")
                .find("\"ccert_version\": \"" + std::string(analyzer::CcertVersion())),
            std::string::npos);
  // Each analysis' wall time, in report.json and as JUnit's time; the testcase at its line.
  EXPECT_NE(ReadText(a + "/report.json").find("\"wall_time_s\": "), std::string::npos);
  const std::string junit = ReadText(a + "/junit.xml");
  EXPECT_NE(junit.find("name=\"joint_compatibility(j0)\" file=\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("/case.yaml\" line=\""), std::string::npos) << junit;
  EXPECT_EQ(junit.find("time=\"0\""), std::string::npos) << junit;

  const ScopedEnv epoch("SOURCE_DATE_EPOCH", "1797000000");
  const std::string c = FreshDir("check_command_run_c"), d = FreshDir("check_command_run_d");
  ASSERT_EQ(Run(testing::kIncompatibleCase, {}, AllReportFormats(), c), analyzer::kExitCertified);
  ASSERT_EQ(Run(testing::kIncompatibleCase, {}, AllReportFormats(), d), analyzer::kExitCertified);
  EXPECT_NE(ReadText(c + "/report.json").find("\"run_started_utc\": \"2026-12-11T"),
            std::string::npos)
      << ReadText(c + "/report.json");
  for (const std::string& file : Files(c))
    EXPECT_EQ(ReadText(c + "/" + file), ReadText(d + "/" + file)) << file;
  // Reproducible: no wall times (they depend on the machine).
  EXPECT_EQ(ReadText(c + "/report.json").find("wall_time_s"), std::string::npos);
  EXPECT_NE(ReadText(c + "/junit.xml").find(" time=\"0.000\""), std::string::npos);

  const ScopedEnv bad("SOURCE_DATE_EPOCH", "yesterday");
  err_.str("");
  EXPECT_EQ(
      Run(testing::kIncompatibleCase, {}, AllReportFormats(), FreshDir("check_command_run_e")),
      analyzer::kExitBadInput);
  EXPECT_NE(err_.str().find("SOURCE_DATE_EPOCH must be a number of seconds"), std::string::npos)
      << err_.str();
}

TEST_F(Check, GithubAnnotationsFollowTheOptionAndGithubActions) {
  const ScopedEnv ci("GITHUB_ACTIONS", "true");
  EXPECT_TRUE(GithubAnnotationsOn("auto"));
  EXPECT_FALSE(GithubAnnotationsOn("none"));
  ASSERT_EQ(Run(testing::kIncompatibleCase, {}), analyzer::kExitCertified);
  const std::string out = out_.str();
  EXPECT_NE(out.find("\n::error file="), std::string::npos) << out;
  EXPECT_NE(out.find(",title=ccert%3A joint_compatibility(j0) incompatible::incompatible: "),
            std::string::npos)
      << out;
  const ScopedEnv local("GITHUB_ACTIONS", nullptr);
  EXPECT_FALSE(GithubAnnotationsOn("auto"));
  EXPECT_TRUE(GithubAnnotationsOn("github"));
  out_.str("");
  ASSERT_EQ(Run(testing::kIncompatibleCase, {}), analyzer::kExitCertified);
  EXPECT_EQ(out_.str().find("::error"), std::string::npos);
  // Bad input: one annotation per diagnostic, at its line and column.
  std::ostringstream lint_out, lint_err;
  const std::string dir = FreshDir("check_command_annotations");
  WriteText(dir + "/bad.yaml", "ccert: 1\nname: [\n");
  EXPECT_EQ(RunLint(dir + "/bad.yaml", lint_out, lint_err, {}, "github"), analyzer::kExitBadInput);
  EXPECT_EQ(lint_out.str().rfind("::error file=" + dir + "/bad.yaml,line=", 0), 0u)
      << lint_out.str();
}

TEST(CheckOutput, QuietJsonVerboseAndTheClosingLine) {
  const std::string dir = FreshDir("check_command_output");
  WriteText(dir + "/case.yaml", testing::kIncompatibleCase);
  CheckCommand command;
  command.case_path = dir + "/case.yaml";
  command.analysis.time_budget_s = 0.5;
  command.annotations = "none";
  std::ostringstream out, err;
  // Default, no report directory: the summary, then where the reports went (nowhere).
  command.progress = false;
  EXPECT_EQ(RunCheck(command, out, err), analyzer::kExitFinding);
  EXPECT_NE(out.str().find("\nno report written (--report-dir DIR writes report.json"),
            std::string::npos)
      << out.str();
  // --quiet: the verdict line only.
  out.str("");
  command.verbosity = CheckCommand::Verbosity::kQuiet;
  command.report_dir = dir + "/reports";
  EXPECT_EQ(RunCheck(command, out, err), analyzer::kExitFinding);
  const std::string quiet = out.str();
  EXPECT_EQ(std::count(quiet.begin(), quiet.end(), '\n'), 1) << quiet;
  EXPECT_EQ(out.str().rfind("case one_joint_naive (", 0), 0u) << out.str();
  // --json: report.json on stdout, byte for byte the file, even where annotations would be
  // printed; the summary on stderr.
  out.str("");
  err.str("");
  command.verbosity = CheckCommand::Verbosity::kNormal;
  command.json = true;
  command.annotations = "github";
  EXPECT_EQ(RunCheck(command, out, err), analyzer::kExitFinding);
  EXPECT_EQ(out.str(), ReadText(dir + "/reports/report.json"));
  EXPECT_NE(err.str().find("): incompatible\n"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("reports in " + dir +
                           "/reports: report.json, report.md, report.html, "
                           "junit.xml, 1 witness trace (CSV)"),
            std::string::npos)
      << err.str();
  // --verbose, not a terminal: every progress line on its own line.
  err.str("");
  command.json = false;
  command.progress.reset();
  command.verbosity = CheckCommand::Verbosity::kVerbose;
  EXPECT_EQ(RunCheck(command, out, err), analyzer::kExitFinding);
  EXPECT_NE(err.str().find("ccert: joint j0: witness search\n"), std::string::npos) << err.str();
  EXPECT_EQ(err.str().find('\r'), std::string::npos);
}

TEST(TerminalSafe, EscapesControlCharactersButNewlinesAndTabs) {
  EXPECT_EQ(TerminalSafe("joint \x1b[31mred\x1b[0m\r\b\x7f\n\tok \xc3\xa4"),
            "joint \\x1b[31mred\\x1b[0m\\x0d\\x08\\x7f\n\tok \xc3\xa4");
}

TEST_F(Check, ANameWithAnEscapeSequenceIsPrintedEscaped) {
  std::string text = testing::kCompatibleCase;
  const std::string name = "name: one_joint_ok";
  ASSERT_NE(text.find(name), std::string::npos);
  text.replace(text.find(name), name.size(), "name: \"ok\\e[2J\"");  // YAML \e is ESC
  const std::string dir = FreshDir("check_escape");
  WriteText(dir + "/case.yaml", text);
  CheckCommand command;
  command.case_path = dir + "/case.yaml";
  command.progress = false;
  command.analysis.time_budget_s = 0.5;
  RunCheck(command, out_, err_);
  EXPECT_EQ(out_.str().find('\x1b'), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("case ok\\x1b[2J ("), std::string::npos) << out_.str() << err_.str();
}

TEST_F(Check, InvalidOptionsAreAUsageError) {
  CheckCommand command;
  command.case_path = "/nonexistent/case.yaml";
  command.analysis.max_k = 0;
  EXPECT_EQ(RunCheck(command, out_, err_), analyzer::kExitBadInput);
  EXPECT_EQ(err_.str(), "ccert check: error: max_k must be between 1 and 8, got 0\n");
}

// The warnings of a valid case are printed before its analysis, never dropped (issue 16).
TEST_F(Check, PrintsTheWarningsOfAValidCase) {
  const std::string data = std::string(CCERT_SOURCE_DIR) + "/tests/constraints/data";
  CheckCommand command;
  command.case_path = data + "/ros_continuous.yaml";
  command.package_path = {data + "/ros_ws"};
  command.progress = false;
  command.analysis.time_budget_s = 30;
  EXPECT_EQ(RunCheck(command, out_, err_), analyzer::kExitCertified) << err_.str();
  EXPECT_EQ(err_.str(), command.case_path +
                            ":13:9: warning: limits.from: joint 'joint3' is continuous: the robot "
                            "description gives it no position limit, so it has none here (ccert "
                            "does not invent one; q_min/q_max, F_P and f_P cannot be used on it: "
                            "give limits.position {min, max} for it to bound it)\n"
                            "      from: joint_limits.yaml\n"
                            "            ^\n");
  EXPECT_NE(out_.str().find("case mini_continuous ("), std::string::npos) << out_.str();
}

TEST_F(Check, AMissingCaseFileExitsWithTwo) {
  CheckCommand command;
  command.case_path = "/nonexistent/case.yaml";
  command.progress = false;
  EXPECT_EQ(RunCheck(command, out_, err_), analyzer::kExitBadInput);
  EXPECT_NE(err_.str().find("/nonexistent/case.yaml: error: cannot read case file: No such file "
                            "or directory\n"),
            std::string::npos)
      << err_.str();
}

TEST_F(Check, ADirectoryGivenAsTheCaseFileSaysSoAndExitsWithTwo) {
  CheckCommand command;
  command.case_path = FreshDir("check_case_is_a_directory");
  command.progress = false;
  EXPECT_EQ(RunCheck(command, out_, err_), analyzer::kExitBadInput);
  EXPECT_NE(err_.str().find(command.case_path + ": error: cannot read case file: is a directory\n"),
            std::string::npos)
      << err_.str();
}

}  // namespace
}  // namespace ccert::cli
