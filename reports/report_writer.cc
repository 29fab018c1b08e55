#include "reports/report_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <utility>

#include "reports/csv_traces.h"
#include "reports/html_report.h"
#include "reports/json_report.h"
#include "reports/junit_report.h"
#include "reports/markdown_report.h"

namespace ccert::reports {
namespace {

namespace fs = std::filesystem;

// A file of the report set, whichever run wrote it.
bool IsReportFile(const std::string& name) {
  for (ReportFormat f : AllReportFormats())
    if (name == ReportFileName(f)) return true;
  if (name == kCertificateFileName) return true;
  return name.size() > 12 && name.rfind("witness_", 0) == 0 &&
         name.compare(name.size() - 4, 4, ".csv") == 0;
}

std::string ErrnoText() { return std::strerror(errno); }

// Writes `text` to a new file ".NAME.XXXXXX" in `dir` (mkstemp: a fresh name created with
// O_EXCL, so a file or symlink planted at a predictable name is never written through),
// readable like the files beside it, flushed to the disk; its path in `path`. `fault`: fail
// as a full disk would (fault injection for tests).
bool WriteTemporary(const fs::path& dir, const std::string& name, const std::string& text,
                    bool fault, fs::path* path, std::string* error) {
  std::string name_template = (dir / ("." + name + ".XXXXXX")).string();
  const int fd = mkstemp(name_template.data());
  if (fd < 0) {
    *error = name_template + ": cannot create a temporary file: " + ErrnoText();
    return false;
  }
  *path = name_template;
  const mode_t mask = umask(0);
  umask(mask);
  bool ok = fchmod(fd, 0666 & ~mask) == 0;
  for (size_t done = 0; ok && done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<size_t>(n);
  }
  if (ok && fault) {
    errno = ENOSPC;
    ok = false;
  }
  ok = ok && fsync(fd) == 0;
  const std::string write_error = ok ? "" : ErrnoText();
  if (close(fd) != 0 && ok) {
    *error = path->string() + ": write failed: " + ErrnoText();
    return false;
  }
  if (!ok) *error = path->string() + ": write failed: " + write_error;
  return ok;
}

// An exclusive, non-blocking flock on the directory itself (no lock file is left behind).
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir)
      : fd_(open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) {
      why_ = ErrnoText();
    } else if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      why_ = ErrnoText();
      close(fd_);
      fd_ = -1;
    }
  }
  ~DirectoryLock() {
    if (fd_ >= 0) close(fd_);
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  bool held() const { return fd_ >= 0; }
  const std::string& why() const { return why_; }

 private:
  int fd_;
  std::string why_;
};

// The report files in `dir`, listed before any is removed (removing while iterating a
// directory leaves unspecified which entries are seen).
std::vector<fs::path> ReportFilesIn(const fs::path& dir, std::error_code& ec) {
  std::vector<fs::path> found;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (IsReportFile(it->path().filename().string())) found.push_back(it->path());
  return found;
}

// Removes every report file in `dir` and the temporaries named, ignoring errors: used on the
// failure path, where the first error is the one reported.
void RemoveReportFiles(const fs::path& dir, const std::vector<fs::path>& temporaries) {
  std::error_code ec;
  for (const fs::path& t : temporaries) fs::remove(t, ec);
  for (const fs::path& p : ReportFilesIn(dir, ec)) fs::remove(p, ec);
}

}  // namespace

const char* ReportFormatName(ReportFormat format) {
  switch (format) {
    case ReportFormat::kJson:
      return "json";
    case ReportFormat::kMarkdown:
      return "md";
    case ReportFormat::kHtml:
      return "html";
    case ReportFormat::kJunit:
      return "junit";
  }
  return "json";
}

const char* ReportFileName(ReportFormat format) {
  switch (format) {
    case ReportFormat::kJson:
      return "report.json";
    case ReportFormat::kMarkdown:
      return "report.md";
    case ReportFormat::kHtml:
      return "report.html";
    case ReportFormat::kJunit:
      return "junit.xml";
  }
  return "report.json";
}

std::vector<ReportFormat> AllReportFormats() {
  return {ReportFormat::kJson, ReportFormat::kMarkdown, ReportFormat::kHtml, ReportFormat::kJunit};
}

bool WriteReports(const analyzer::CheckReport& report, const std::string& certificate,
                  const std::string& dir, const std::vector<ReportFormat>& formats,
                  std::string* error, const WriteFaults& faults) {
  const fs::path root(dir);
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) {
    *error = dir + ": " + ec.message();
    return false;
  }
  // One writer at a time: a second run into the same directory fails instead of mixing its
  // files with the first's (the lock is released when the descriptor closes).
  const DirectoryLock lock(root);
  if (!lock.held()) {
    *error = dir + ": another ccert check is writing this report directory (" + lock.why() +
             "); nothing was written";
    return false;
  }
  // Render everything before touching the directory.
  const std::string json = FormatJsonReport(report);
  std::vector<std::pair<std::string, std::string>> files;  // name, text
  for (ReportFormat f : formats) {
    switch (f) {
      case ReportFormat::kJson:
        files.emplace_back(ReportFileName(f), json);
        break;
      case ReportFormat::kMarkdown:
        files.emplace_back(ReportFileName(f), RenderMarkdownReport(json));
        break;
      case ReportFormat::kHtml:
        files.emplace_back(ReportFileName(f), RenderHtmlReport(json));
        break;
      case ReportFormat::kJunit:
        files.emplace_back(ReportFileName(f), RenderJunitReport(json));
        break;
    }
  }
  for (CsvTrace& t : RenderWitnessCsvs(json))
    files.emplace_back(std::move(t.file_name), std::move(t.text));
  if (!report.certificate_file.empty()) files.emplace_back(report.certificate_file, certificate);

  std::vector<fs::path> temporaries;
  const auto fail = [&] {
    RemoveReportFiles(root, temporaries);
    return false;
  };
  for (size_t i = 0; i < files.size(); ++i) {
    fs::path temporary;
    const bool written =
        WriteTemporary(root, files[i].first, files[i].second,
                       faults.fail_write == static_cast<int>(i), &temporary, error);
    if (!temporary.empty()) temporaries.push_back(temporary);
    if (!written) return fail();
  }
  std::set<std::string> written;
  for (const auto& file : files) written.insert(file.first);
  const std::vector<fs::path> earlier = ReportFilesIn(root, ec);
  if (ec) {
    *error = dir + ": " + ec.message();
    return fail();
  }
  for (const fs::path& p : earlier) {
    if (written.count(p.filename().string()) != 0) continue;
    fs::remove(p, ec);
    if (ec) {
      *error = p.string() + ": cannot remove the file of an earlier run: " + ec.message();
      return fail();
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (faults.fail_rename == static_cast<int>(i))
      ec = std::make_error_code(std::errc::io_error);
    else
      fs::rename(temporaries[i], root / files[i].first, ec);
    if (ec) {
      *error = (root / files[i].first).string() + ": " + ec.message();
      return fail();
    }
  }
  return true;
}

}  // namespace ccert::reports
