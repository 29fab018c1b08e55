// The report directory: format selection, complete-or-absent files (the certificate among
// them), no stale files from an earlier run.
#include "reports/report_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "reports/csv_traces.h"
#include "reports/html_report.h"
#include "reports/json_report.h"
#include "reports/junit_report.h"
#include "reports/markdown_report.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

using analyzer::Verdict;
using testing::Falsified;
using testing::Files;
using testing::FreshDir;
using testing::ReadText;
using testing::WriteText;

TEST(WriteReports, WritesEveryFormatRenderedFromTheJson) {
  const std::string dir = FreshDir("writer_all");
  std::string error;
  ASSERT_TRUE(WriteReports(Falsified(), "", dir, AllReportFormats(), &error)) << error;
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
  ASSERT_TRUE(WriteReports(Falsified(), "", dir, {ReportFormat::kJunit}, &error)) << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{"junit.xml", "witness_j0.csv", "notes.txt"}));
  ASSERT_TRUE(WriteReports(testing::Proved(), "the proof\n", dir, {ReportFormat::kJson}, &error))
      << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{"report.json", "certificate.txt", "notes.txt"}));
  EXPECT_EQ(ReadText(dir + "/certificate.txt"), "the proof\n");
  // A report without a certificate removes the one of an earlier run.
  ASSERT_TRUE(WriteReports(Falsified(), "", dir, {ReportFormat::kJson}, &error)) << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{"report.json", "witness_j0.csv", "notes.txt"}));
}

TEST(WriteReports, AFailedWriteLeavesNoReportThatLooksComplete) {
  const std::string dir = FreshDir("writer_fail");
  WriteText(dir + "/report.json", "{\"from\": \"an earlier run\"}");
  WriteText(dir + "/notes.txt", "not ours");
  // The temporary of report.md cannot be opened as a file: report.json's temporary is written
  // by then and must not be renamed into place.
  std::filesystem::create_directories(dir + "/.report.md.tmp/blocker");
  std::string error;
  EXPECT_FALSE(WriteReports(Falsified(), "", dir, AllReportFormats(), &error));
  EXPECT_EQ(error.rfind(dir + "/.report.md.tmp: cannot open for writing: ", 0), 0u) << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{".report.md.tmp", "notes.txt"}));
}

TEST(WriteReports, AnUnusableDirectoryIsAnError) {
  const std::string dir = FreshDir("writer_not_a_dir");
  WriteText(dir + "/file", "");
  std::string error;
  EXPECT_FALSE(WriteReports(Falsified(), "", dir + "/file/sub", {ReportFormat::kJson}, &error));
  EXPECT_EQ(error.rfind(dir + "/file/sub: ", 0), 0u) << error;
}

}  // namespace
}  // namespace ccert::reports
