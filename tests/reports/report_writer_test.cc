// The report directory: format selection, complete-or-absent files (the certificate among
// them), no stale files from an earlier run.
#include "reports/report_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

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
  // Every write and every rename of the set fails in turn (fault injection): each time the
  // directory keeps no report file (neither this run's nor the earlier one's) and no
  // temporary, and the other files are untouched.
  const analyzer::CheckReport report = testing::Proved();
  const std::vector<ReportFormat> formats = AllReportFormats();
  const size_t files = formats.size() + 1;  // and the certificate
  for (int fail_rename = 0; fail_rename < 2; ++fail_rename) {
    for (size_t at = 0; at < files; ++at) {
      const std::string dir = FreshDir("writer_fail");
      WriteText(dir + "/report.json", "{\"from\": \"an earlier run\"}");
      WriteText(dir + "/certificate.txt", "an earlier proof");
      WriteText(dir + "/notes.txt", "not ours");
      WriteFaults faults;
      (fail_rename ? faults.fail_rename : faults.fail_write) = static_cast<int>(at);
      std::string error;
      EXPECT_FALSE(WriteReports(report, "the proof\n", dir, formats, &error, faults));
      EXPECT_NE(error.find(fail_rename ? "Input/output error" : "write failed: No space left"),
                std::string::npos)
          << error;
      EXPECT_EQ(Files(dir), (std::set<std::string>{"notes.txt"})) << at << " " << fail_rename;
      EXPECT_EQ(ReadText(dir + "/notes.txt"), "not ours");
    }
  }
}

TEST(WriteReports, AFileOrSymlinkPlantedAtATemporaryNameIsNotWrittenThrough) {
  const std::string dir = FreshDir("writer_planted");
  const std::string outside = FreshDir("writer_planted_outside") + "/victim.txt";
  WriteText(outside, "precious");
  // The names an earlier ccert used for its temporaries, and the report names themselves.
  for (const char* name : {".report.json.tmp", ".certificate.txt.tmp", ".junit.xml.tmp",
                           "report.md", "certificate.txt"})
    std::filesystem::create_symlink(outside, dir + "/" + name);
  std::string error;
  ASSERT_TRUE(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error))
      << error;
  EXPECT_EQ(ReadText(outside), "precious");
  for (const char* name : {"report.md", "certificate.txt", "report.json"})
    EXPECT_TRUE(std::filesystem::is_regular_file(std::filesystem::symlink_status(dir + "/" + name)))
        << name;
  EXPECT_EQ(ReadText(dir + "/certificate.txt"), "the proof\n");
}

TEST(WriteReports, ASecondWriterIntoTheSameDirectoryFailsAndWritesNothing) {
  const std::string dir = FreshDir("writer_locked");
  std::string error;
  ASSERT_TRUE(WriteReports(Falsified(), "", dir, {ReportFormat::kJson}, &error)) << error;
  const std::string first = ReadText(dir + "/report.json");
  // Another run holds the directory (as WriteReports does while it writes).
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_FALSE(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error));
  EXPECT_NE(error.find("another ccert check is writing this report directory"), std::string::npos)
      << error;
  EXPECT_EQ(Files(dir), (std::set<std::string>{"report.json", "witness_j0.csv"}));
  EXPECT_EQ(ReadText(dir + "/report.json"), first);
  close(fd);
  EXPECT_TRUE(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error))
      << error;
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
