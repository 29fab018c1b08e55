// The report directory: format selection, complete-or-absent files, no stale files from an
// earlier run, and the exit codes of --fail-on through RunCheckCommand on two fast cases.
#include "reports/report_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "reports/csv_traces.h"
#include "reports/html_report.h"
#include "reports/json_report.h"
#include "reports/junit_report.h"
#include "reports/markdown_report.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

namespace fs = std::filesystem;
using analyzer::Verdict;
using testing::Falsified;
using testing::FreshDir;
using testing::ReadText;
using testing::WriteText;

std::set<std::string> Files(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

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
  EXPECT_EQ(analyzer::CheckOptions().fail_on,
            (std::vector<Verdict>{Verdict::kIncompatible, Verdict::kAsbRequired, Verdict::kInvalid,
                                  Verdict::kInconclusive}));
}

TEST(WriteReports, WritesEveryFormatRenderedFromTheJson) {
  const std::string dir = FreshDir("writer_all");
  std::string error;
  ASSERT_TRUE(WriteReports(Falsified(), dir, AllReportFormats(), &error)) << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{"report.json", "report.md", "report.html",
                                               "junit.xml", "witness_j0.csv"}));
  const std::string json = FormatJsonReport(Falsified());
  EXPECT_EQ(ReadText(dir + "/report.json"), json);
  EXPECT_EQ(ReadText(dir + "/report.md"), RenderMarkdownReport(json));
  EXPECT_EQ(ReadText(dir + "/report.html"), RenderHtmlReport(json));
  EXPECT_EQ(ReadText(dir + "/junit.xml"), RenderJunitReport(json));
  EXPECT_EQ(ReadText(dir + "/witness_j0.csv"), RenderWitnessCsvs(json)[0].text);
}

TEST(WriteReports, WritesOnlyTheChosenFormatsAndRemovesThoseOfAnEarlierRun) {
  const std::string dir = FreshDir("writer_select");
  WriteText(dir + "/report.md", "earlier run");
  WriteText(dir + "/witness_old_joint.csv", "earlier run");
  WriteText(dir + "/notes.txt", "not ours");
  std::string error;
  ASSERT_TRUE(WriteReports(Falsified(), dir, {ReportFormat::kJunit}, &error)) << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{"junit.xml", "witness_j0.csv", "notes.txt"}));
  ASSERT_TRUE(WriteReports(testing::Proved(), dir, {ReportFormat::kJson}, &error)) << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{"report.json", "notes.txt"}));
}

TEST(WriteReports, AFailedWriteLeavesNoReportThatLooksComplete) {
  const std::string dir = FreshDir("writer_fail");
  WriteText(dir + "/report.json", "{\"from\": \"an earlier run\"}");
  WriteText(dir + "/notes.txt", "not ours");
  // The temporary of report.md cannot be opened as a file: report.json's temporary is written
  // by then and must not be renamed into place.
  fs::create_directories(dir + "/.report.md.tmp/blocker");
  std::string error;
  EXPECT_FALSE(WriteReports(Falsified(), dir, AllReportFormats(), &error));
  EXPECT_EQ(error.rfind(dir + "/.report.md.tmp: cannot open for writing: ", 0), 0u) << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{".report.md.tmp", "notes.txt"}));
}

TEST(WriteReports, AnUnusableDirectoryIsAnError) {
  const std::string dir = FreshDir("writer_not_a_dir");
  WriteText(dir + "/file", "");
  std::string error;
  EXPECT_FALSE(WriteReports(Falsified(), dir + "/file/sub", {ReportFormat::kJson}, &error));
  EXPECT_EQ(error.rfind(dir + "/file/sub: ", 0), 0u) << error;
}

class CheckCommand : public ::testing::Test {
 protected:
  // Runs `ccert check` on `case_text`; returns the exit code.
  int Check(const char* case_text, std::vector<Verdict> fail_on,
            std::vector<ReportFormat> formats = AllReportFormats(), std::string report_dir = "") {
    const std::string dir = FreshDir("check_command_case");
    WriteText(dir + "/case.yaml", case_text);
    analyzer::CheckOptions options;
    options.case_path = dir + "/case.yaml";
    options.report_dir = report_dir;
    options.time_budget_s = 0.5;  // the falsification does not need it; the re-analysis stops
    options.progress = false;
    options.fail_on = std::move(fail_on);
    return RunCheckCommand(options, out_, err_, formats);
  }
  std::ostringstream out_, err_;
};

TEST_F(CheckCommand, AFindingExitsOneOnlyWhenItsVerdictIsListed) {
  const std::vector<Verdict> defaults = analyzer::CheckOptions().fail_on;
  EXPECT_EQ(Check(testing::kIncompatibleCase, defaults), analyzer::kExitFinding) << err_.str();
  EXPECT_NE(out_.str().find("one_joint_naive ("), std::string::npos);
  EXPECT_NE(out_.str().find("): incompatible\n"), std::string::npos) << out_.str();
  EXPECT_EQ(Check(testing::kIncompatibleCase, {Verdict::kIncompatible}), analyzer::kExitFinding);
  EXPECT_EQ(Check(testing::kIncompatibleCase, {Verdict::kAsbRequired, Verdict::kInconclusive}),
            analyzer::kExitCertified);
  EXPECT_EQ(Check(testing::kIncompatibleCase, {}), analyzer::kExitCertified);
}

TEST_F(CheckCommand, ACertifiedCaseExitsZeroWhateverTheList) {
  EXPECT_EQ(Check(testing::kCompatibleCase, {Verdict::kCertified, Verdict::kInconclusive}),
            analyzer::kExitCertified)
      << out_.str();
  EXPECT_NE(out_.str().find("): certified\n"), std::string::npos) << out_.str();
}

TEST_F(CheckCommand, BadInputAndWriteFailuresIgnoreTheList) {
  EXPECT_EQ(Check("ccert: 1\nname: [\n", {}), analyzer::kExitBadInput);
  const std::string dir = FreshDir("check_command_unwritable");
  WriteText(dir + "/file", "");
  // The incompatible case: no certificate is written before the report.
  EXPECT_EQ(Check(testing::kIncompatibleCase, {}, AllReportFormats(), dir + "/file/sub"),
            analyzer::kExitInternalError);
  EXPECT_NE(err_.str().find("ccert: error: cannot write the report: " + dir + "/file/sub: "),
            std::string::npos)
      << err_.str();
}

TEST_F(CheckCommand, WritesTheChosenFormatsAndTheWitnessTrace) {
  const std::string dir = FreshDir("check_command_md");
  EXPECT_EQ(Check(testing::kIncompatibleCase, {}, {ReportFormat::kMarkdown}, dir),
            analyzer::kExitCertified);
  EXPECT_EQ(Files(dir), (std::set<std::string>{"report.md", "witness_j0.csv"}));
  EXPECT_EQ(ReadText(dir + "/report.md").rfind("## ❌ Do not deploy: incompatible.", 0), 0u);
}

}  // namespace
}  // namespace ccert::reports
