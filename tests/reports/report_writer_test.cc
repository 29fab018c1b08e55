// The report directory: format selection, one set switched in whole (the certificate among
// it) after a failure or a kill at any step, no stale files from an earlier run, nothing
// written through a planted symlink, one writer at a time.
#include "reports/report_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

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

namespace fs = std::filesystem;

// The report files `dir` shows a reader, name → text: every report name in it that opens (a
// link into the store that points at nothing is absent, as it is to any reader).
std::map<std::string, std::string> Visible(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : Files(dir)) {
    const bool report = name == "report.json" || name == "report.md" || name == "report.html" ||
                        name == "junit.xml" || name == kCertificateFileName ||
                        (name.rfind("witness_", 0) == 0 && name.size() > 12);
    std::error_code ec;
    if (report && fs::is_regular_file(dir + "/" + name, ec))
      files[name] = ReadText(dir + "/" + name);
  }
  return files;
}

// Every file of a set agrees with its report.json: the rendered ones are exactly what
// report.json renders to (so the verdict, case and hash agree), the witness CSVs are those it
// has, and the certificate is there exactly when it names one.
void ExpectConsistent(const std::map<std::string, std::string>& files, const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_EQ(files.count("report.json"), 1u);
  const std::string& json = files.at("report.json");
  ASSERT_NE(json.find("\"verdict\": \""), std::string::npos);
  // Each names the run's case by its content hash, as report.json does.
  const size_t hash_at = json.find("\"case_hash\": \"");
  ASSERT_NE(hash_at, std::string::npos);
  const std::string hash = json.substr(hash_at + 14, 16);
  for (const char* name : {"report.md", "report.html", "junit.xml"})
    EXPECT_NE(files.at(name).find(hash), std::string::npos) << name << " lacks " << hash;
  std::set<std::string> expected = {"report.json", "report.md", "report.html", "junit.xml"};
  EXPECT_EQ(files.at("report.md"), RenderMarkdownReport(json));
  EXPECT_EQ(files.at("report.html"), RenderHtmlReport(json));
  EXPECT_EQ(files.at("junit.xml"), RenderJunitReport(json));
  for (const CsvTrace& t : RenderWitnessCsvs(json)) {
    expected.insert(t.file_name);
    EXPECT_EQ(files.count(t.file_name) ? files.at(t.file_name) : "", t.text) << t.file_name;
  }
  if (json.find("\"certificate\": \"certificate.txt\"") != std::string::npos)
    expected.insert(kCertificateFileName);
  std::set<std::string> names;
  for (const auto& f : files) names.insert(f.first);
  EXPECT_EQ(names, expected);
}

// The entries of `dir` that are not report names, the store, or "notes.txt": leftovers.
std::set<std::string> Leftovers(const std::string& dir, const std::set<std::string>& names) {
  std::set<std::string> left;
  for (const std::string& n : Files(dir))
    if (names.count(n) == 0 && n != "notes.txt") left.insert(n);
  for (const auto& e : fs::directory_iterator(dir + "/" + kReportStoreName))
    left.insert(std::string(kReportStoreName) + "/" + e.path().filename().string());
  return left;
}

// The steps of one run from `setup`, in order (WriteFaults::on_step).
std::vector<std::string> StepsOf(const std::function<std::string()>& setup,
                                 const analyzer::CheckReport& report) {
  const std::string dir = setup();
  std::vector<std::string> steps;
  WriteFaults faults;
  faults.on_step = [&](int, const std::string& what) { steps.push_back(what); };
  std::string error;
  EXPECT_TRUE(WriteReports(report, "the proof\n", dir, AllReportFormats(), &error, faults))
      << error;
  return steps;
}

// The index of the last step that switches `current`.
int SwitchStep(const std::vector<std::string>& steps) {
  int at = -1;
  for (size_t i = 0; i < steps.size(); ++i)
    if (steps[i].rfind("switch to ", 0) == 0) at = static_cast<int>(i);
  return at;
}

// An earlier set written by this writer (a falsified report, with a witness CSV, no
// certificate), and a file that is not ours.
std::string EarlierSet() {
  const std::string dir = FreshDir("writer_steps");
  std::string error;
  EXPECT_TRUE(WriteReports(Falsified(), "", dir, AllReportFormats(), &error)) << error;
  WriteText(dir + "/notes.txt", "not ours");
  return dir;
}

// Report files of an older ccert: regular files in DIR.
std::string OlderFiles() {
  const std::string dir = FreshDir("writer_steps");
  WriteText(dir + "/report.json", "{\"from\": \"an earlier run\"}");
  WriteText(dir + "/certificate.txt", "an earlier proof");
  WriteText(dir + "/witness_old.csv", "step\n0\n");
  WriteText(dir + "/notes.txt", "not ours");
  return dir;
}

// The new set: a proved report with its certificate.
std::map<std::string, std::string> NewSet() {
  const std::string dir = FreshDir("writer_new_set");
  std::string error;
  EXPECT_TRUE(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error))
      << error;
  return Visible(dir);
}

// After a failure or a kill, a run succeeds and leaves nothing but its set: the store holds
// `current` and one set, DIR no temporary and no name the set lacks.
void ExpectTheNextRunCleansUp(const std::string& dir,
                              const std::map<std::string, std::string>& want) {
  std::string error;
  ASSERT_TRUE(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error))
      << error;
  EXPECT_EQ(Visible(dir), want);
  std::set<std::string> names;
  for (const auto& f : want) names.insert(f.first);
  const std::set<std::string> left = Leftovers(dir, names);
  EXPECT_EQ(left.size(), 2u) << ::testing::PrintToString(left);
  EXPECT_EQ(left.count(std::string(kReportStoreName) + "/current"), 1u);
  EXPECT_EQ(ReadText(dir + "/notes.txt"), "not ours");
}

class WriteSteps : public ::testing::TestWithParam<bool> {
 protected:
  std::string Setup() const { return GetParam() ? OlderFiles() : EarlierSet(); }
};

TEST_P(WriteSteps, AFailureAtAnyStepLeavesTheWholeOldSetOrTheWholeNewOne) {
  const auto setup = [this] { return Setup(); };
  const std::vector<std::string> steps = StepsOf(setup, testing::Proved());
  const int switch_step = SwitchStep(steps);
  ASSERT_GE(switch_step, 0);
  const std::map<std::string, std::string> old_set = Visible(Setup());
  const std::map<std::string, std::string> new_set = NewSet();
  if (!GetParam()) ExpectConsistent(old_set, "old set");
  ExpectConsistent(new_set, "new set");
  for (size_t at = 0; at < steps.size(); ++at) {
    SCOPED_TRACE("failing step " + std::to_string(at) + ": " + steps[at]);
    const std::string dir = Setup();
    WriteFaults faults;
    faults.fail_at = static_cast<int>(at);
    std::string error;
    const bool ok =
        WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error, faults);
    if (static_cast<int>(at) <= switch_step) {
      EXPECT_FALSE(ok);
      EXPECT_EQ(Visible(dir), old_set);
      // Nothing of this run is left: only the store's current set (and an older ccert's
      // files, kept in a set when the failure came after they were).
      std::set<std::string> old_names;
      for (const auto& f : old_set) old_names.insert(f.first);
      for (const std::string& left : Leftovers(dir, old_names))
        EXPECT_TRUE(left == std::string(kReportStoreName) + "/current" ||
                    left.rfind(std::string(kReportStoreName) + "/set.", 0) == 0)
            << left;
    } else {
      EXPECT_EQ(Visible(dir), new_set);
      EXPECT_EQ(ok, steps[at] != "fsync the store") << error;  // cleanup failures are ignored
    }
    if (!ok) {
      const bool write = steps[at].rfind("write ", 0) == 0;
      EXPECT_NE(error.find(write ? ": No space left on device" : ": Input/output error"),
                std::string::npos)
          << error;
    }
    EXPECT_EQ(ReadText(dir + "/notes.txt"), "not ours");
    ExpectTheNextRunCleansUp(dir, new_set);
  }
}

TEST_P(WriteSteps, AKillAtAnyStepLeavesTheWholeOldSetOrTheWholeNewOne) {
  const auto setup = [this] { return Setup(); };
  const std::vector<std::string> steps = StepsOf(setup, testing::Proved());
  const int switch_step = SwitchStep(steps);
  const std::map<std::string, std::string> old_set = Visible(Setup());
  const std::map<std::string, std::string> new_set = NewSet();
  for (size_t at = 0; at <= steps.size(); ++at) {
    SCOPED_TRACE("killed before step " + std::to_string(at));
    const std::string dir = Setup();
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      WriteFaults faults;
      faults.on_step = [&](int index, const std::string&) {
        if (index == static_cast<int>(at)) _exit(9);
      };
      std::string error;
      const bool ok =
          WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error, faults);
      _exit(ok ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), at < steps.size() ? 9 : 0);
    EXPECT_EQ(Visible(dir), static_cast<int>(at) <= switch_step ? old_set : new_set);
    EXPECT_EQ(ReadText(dir + "/notes.txt"), "not ours");
    ExpectTheNextRunCleansUp(dir, new_set);
  }
}

INSTANTIATE_TEST_SUITE_P(FromAnEarlierSetOrAnOlderCcertsFiles, WriteSteps, ::testing::Bool());

// The content and modification time of a file.
std::pair<std::string, timespec> Snapshot(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(stat(path.c_str(), &st), 0) << path;
  return {ReadText(path), st.st_mtim};
}

bool Same(const std::pair<std::string, timespec>& a, const std::pair<std::string, timespec>& b) {
  return a.first == b.first && a.second.tv_sec == b.second.tv_sec &&
         a.second.tv_nsec == b.second.tv_nsec;
}

TEST(WriteReports, ASymlinkPlantedAtAnyNameInTheDirectoryIsNotWrittenThrough) {
  const std::string dir = EarlierSet();
  const std::string outside = FreshDir("writer_planted_outside");
  WriteText(outside + "/victim.txt", "precious");
  const auto before = Snapshot(outside + "/victim.txt");
  const std::string store = dir + "/" + kReportStoreName;
  // Report names, temporary names of this and of an older ccert, and names in the store.
  for (const std::string& name :
       {dir + "/report.md", dir + "/certificate.txt", dir + "/witness_j0.csv",
        dir + "/.report.json.tmp", dir + "/.report.json.AAAAAA", dir + "/.junit.xml.BBBBBB",
        store + "/current.CCCCCC"}) {
    fs::remove(name);
    fs::create_symlink(outside + "/victim.txt", name);
  }
  for (const std::string& name : {store + "/set.DDDDDD", store + "/set.EEEEEE/"})
    fs::create_directory_symlink(outside, name.substr(0, name.find_last_not_of('/') + 1));
  std::string error;
  ASSERT_TRUE(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error))
      << error;
  EXPECT_TRUE(Same(Snapshot(outside + "/victim.txt"), before));
  EXPECT_EQ(Files(outside), (std::set<std::string>{"victim.txt"}));
  EXPECT_EQ(Visible(dir), NewSet());
  for (const char* name : {"report.md", "certificate.txt", "report.json"})
    EXPECT_EQ(fs::read_symlink(dir + "/" + name), fs::path(kReportStoreName) / "current" / name);
  // The planted links were removed, never followed.
  EXPECT_FALSE(fs::exists(fs::symlink_status(store + "/set.DDDDDD")));
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir + "/.report.json.AAAAAA")));

  // `current` itself planted as a link outside: replaced, not written through.
  fs::remove(store + "/current");
  fs::create_directory_symlink(outside, store + "/current");
  ASSERT_TRUE(WriteReports(Falsified(), "", dir, AllReportFormats(), &error)) << error;
  EXPECT_TRUE(Same(Snapshot(outside + "/victim.txt"), before));
  EXPECT_EQ(Files(outside), (std::set<std::string>{"victim.txt"}));
  ExpectConsistent(Visible(dir), "after a planted current");
}

TEST(WriteReports, AStoreThatIsASymlinkIsRefused) {
  const std::string dir = FreshDir("writer_planted_store");
  const std::string outside = FreshDir("writer_planted_store_outside");
  WriteText(outside + "/victim.txt", "precious");
  const auto before = Snapshot(outside + "/victim.txt");
  fs::create_directory_symlink(outside, dir + "/" + kReportStoreName);
  std::string error;
  EXPECT_FALSE(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error));
  EXPECT_EQ(error, dir + "/" + kReportStoreName +
                       ": cannot open the report store (a directory, not a symlink): " +
                       std::strerror(ENOTDIR));
  EXPECT_TRUE(Same(Snapshot(outside + "/victim.txt"), before));
  EXPECT_EQ(Files(outside), (std::set<std::string>{"victim.txt"}));
}

// Runs WriteReports in a child that cannot write `dir` (as nobody when the test runs as root,
// for whom permissions do not apply); returns its error text.
std::string ErrorWritingReadOnly(const std::string& dir) {
  int pipe_fds[2];
  EXPECT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  if (child == 0) {
    close(pipe_fds[0]);
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(2);
    std::string error;
    if (WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error))
      error = "succeeded";
    if (write(pipe_fds[1], error.data(), error.size()) < 0) _exit(3);
    _exit(0);
  }
  close(pipe_fds[1]);
  std::string text;
  char buffer[256];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof(buffer))) > 0;)
    text.append(buffer, static_cast<size_t>(n));
  close(pipe_fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  return text;
}

// True when the unprivileged child can reach `dir` at all: a build tree under a private
// directory (mktemp -d is 0700) is not searchable for it, and then the first open of DIR
// itself fails, with the same reason but an earlier message.
bool Searchable(const std::string& dir) {
  for (std::filesystem::path p = std::filesystem::path(dir).parent_path(); !p.empty();
       p = p.parent_path()) {
    struct stat st;
    if (stat(p.c_str(), &st) != 0 || (st.st_mode & S_IXOTH) == 0) return false;
    if (p == p.root_path()) break;
  }
  return true;
}

TEST(WriteReports, AReadOnlyDirectoryIsAnErrorWithTheSystemsReason) {
  const std::string fresh = FreshDir("writer_read_only_fresh");
  ASSERT_EQ(chmod(fresh.c_str(), 0555), 0);
  const std::string denied = std::string(": ") + std::strerror(EACCES);
  EXPECT_EQ(ErrorWritingReadOnly(fresh),
            Searchable(fresh)
                ? fresh + "/" + kReportStoreName + ": cannot create the report store" + denied
                : fresh + denied);
  const std::string earlier = EarlierSet();
  const auto old_set = Visible(earlier);
  ASSERT_EQ(chmod(earlier.c_str(), 0555), 0);
  ASSERT_EQ(chmod((earlier + "/" + kReportStoreName).c_str(), 0555), 0);
  EXPECT_EQ(ErrorWritingReadOnly(earlier),
            Searchable(earlier) ? earlier + "/" + kReportStoreName +
                                      ": cannot create a temporary directory" + denied
                                : earlier + denied);
  EXPECT_EQ(Visible(earlier), old_set);
  chmod(fresh.c_str(), 0755);
  chmod(earlier.c_str(), 0755);
  chmod((earlier + "/" + kReportStoreName).c_str(), 0755);
}

TEST(WriteReports, OfTwoConcurrentWritersOneWritesItsWholeSetAndTheOtherFails) {
  const std::string dir = EarlierSet();
  const std::map<std::string, std::string> new_set = NewSet();
  // The first writer stops just before its switch until the second has tried.
  int ready[2], go[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(go), 0);
  const pid_t first = fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    WriteFaults faults;
    faults.on_step = [&](int, const std::string& what) {
      if (what.rfind("switch to ", 0) != 0) return;
      char c = 'r';
      if (write(ready[1], &c, 1) != 1 || read(go[0], &c, 1) != 1) _exit(2);
    };
    std::string error;
    _exit(WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error, faults)
              ? 0
              : 1);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  std::string error;
  EXPECT_FALSE(WriteReports(Falsified(), "", dir, {ReportFormat::kJson}, &error));
  EXPECT_EQ(error, dir + ": another ccert check is writing this report directory (" +
                       std::strerror(EWOULDBLOCK) + "); nothing was written");
  ASSERT_EQ(write(go[1], &c, 1), 1);
  int status = 0;
  ASSERT_EQ(waitpid(first, &status, 0), first);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_EQ(Visible(dir), new_set);
  for (int fd : {ready[0], ready[1], go[0], go[1]}) close(fd);
}

TEST(WriteReports, AWriterWhoseDirectoryIsReplacedWhileItWritesFails) {
  const std::map<std::string, std::string> new_set = NewSet();
  for (const char* when : {"fsync DIR", "fsync the store"}) {
    SCOPED_TRACE(when);
    const std::string dir = EarlierSet();
    const std::map<std::string, std::string> old_set = Visible(dir);
    fs::remove_all(dir + ".moved");
    WriteFaults faults;
    faults.on_step = [&](int, const std::string& what) {
      if (what != when) return;
      fs::rename(dir, dir + ".moved");  // another run moves it away and starts afresh
      fs::create_directory(dir);
      WriteText(dir + "/report.json", "the other run's");
    };
    std::string error;
    EXPECT_FALSE(
        WriteReports(testing::Proved(), "the proof\n", dir, AllReportFormats(), &error, faults));
    EXPECT_EQ(error, dir + ": another ccert run replaced " + dir + " while this one was writing");
    EXPECT_EQ(Files(dir), (std::set<std::string>{"report.json"}));
    EXPECT_EQ(ReadText(dir + "/report.json"), "the other run's");
    // The moved directory holds one whole set: the old one before the switch, else the new.
    EXPECT_EQ(Visible(dir + ".moved"), std::string(when) == "fsync DIR" ? old_set : new_set);
  }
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
  EXPECT_EQ(Files(dir + "/" + kReportStoreName).size(), 2u);  // current and its set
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
