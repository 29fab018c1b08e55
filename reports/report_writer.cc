#include "reports/report_writer.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "reports/csv_traces.h"
#include "reports/html_report.h"
#include "reports/json_report.h"
#include "reports/junit_report.h"
#include "reports/markdown_report.h"

namespace ccert::reports {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCurrent = "current";
constexpr const char* kSetPrefix = "set.";
constexpr const char* kCurrentTempPrefix = "current.";
constexpr size_t kSuffixLength = 6;

// A file of the report set, whichever run wrote it.
bool IsReportFile(const std::string& name) {
  for (ReportFormat f : AllReportFormats())
    if (name == ReportFileName(f)) return true;
  if (name == kCertificateFileName) return true;
  return name.size() > 12 && name.rfind("witness_", 0) == 0 &&
         name.compare(name.size() - 4, 4, ".csv") == 0;
}

// A temporary name of a report file: ".NAME.XXXXXX" (this writer's links, an older ccert's
// files).
bool IsReportTemporary(const std::string& name) {
  if (name.size() < kSuffixLength + 3 || name[0] != '.') return false;
  const size_t dot = name.size() - kSuffixLength - 1;
  return name[dot] == '.' && IsReportFile(name.substr(1, dot - 1));
}

bool HasPrefix(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

std::string ErrnoText() { return std::strerror(errno); }

// A descriptor closed on scope exit.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() { Reset(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      Reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  int get() const { return fd_; }
  bool ok() const { return fd_ >= 0; }
  // Closes now; false (errno set) when close fails.
  bool Close() {
    const int fd = std::exchange(fd_, -1);
    return fd < 0 || close(fd) == 0;
  }

 private:
  void Reset() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }
  int fd_;
};

// The process's umask, read without changing it where /proc says it (umask(2) can only be
// read by setting it, which races with other threads creating files).
mode_t ProcessUmask() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (HasPrefix(line, "Umask:"))
      return static_cast<mode_t>(std::strtol(line.c_str() + 6, nullptr, 8));
  const mode_t mask = umask(0);
  umask(mask);
  return mask;
}

std::string RandomSuffix() {
  static constexpr char kChars[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
  thread_local std::mt19937_64 engine{std::random_device{}()};
  std::uniform_int_distribution<size_t> pick(0, sizeof(kChars) - 2);
  std::string s(kSuffixLength, 'X');
  for (char& c : s) c = kChars[pick(engine)];
  return s;
}

// Creates `create(name)` under a fresh name PREFIX + 6 random characters, retrying while the
// name exists (what mkdtemp and mkstemp do, relative to a directory descriptor: mkdtemp has no
// *at form, and a path would be resolved again through whatever DIR holds by then). mkdirat,
// symlinkat and O_EXCL never follow a symlink at the name. False with errno set on failure.
template <typename Create>
bool CreateFresh(const std::string& prefix, std::string* name, Create create) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    *name = prefix + RandomSuffix();
    if (create(*name)) return true;
    if (errno != EEXIST) return false;
  }
  return false;
}

// The target of the symlink `name` in `dir_fd`; false when it is absent or not a symlink.
bool ReadLinkAt(int dir_fd, const std::string& name, std::string* target) {
  char buffer[4096];
  const ssize_t n = readlinkat(dir_fd, name.c_str(), buffer, sizeof(buffer));
  if (n < 0 || static_cast<size_t>(n) >= sizeof(buffer)) return false;
  target->assign(buffer, static_cast<size_t>(n));
  return true;
}

// The names in the directory `dir_fd` (without "." and ".."), listed before anything is
// removed; false with errno set on failure.
bool ListAt(int dir_fd, std::vector<std::string>* names) {
  names->clear();
  const int copy = openat(dir_fd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (copy < 0) return false;
  DIR* d = fdopendir(copy);
  if (d == nullptr) {
    close(copy);
    return false;
  }
  errno = 0;
  while (const dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") names->push_back(name);
  }
  const int saved = errno;
  closedir(d);
  errno = saved;
  return saved == 0;
}

// The kind of the entry `name` in `dir_fd`, not following a symlink (0 when absent).
mode_t KindAt(int dir_fd, const std::string& name) {
  struct stat st;
  if (fstatat(dir_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return 0;
  return st.st_mode & S_IFMT;
}

// Removes the set directory `name` of the store: its files, then itself. Never follows a
// symlink (a symlink at `name` is removed itself) and never descends into a subdirectory (a
// set with one is left in place). False with errno set on failure.
bool RemoveSetAt(int store_fd, const std::string& name) {
  if (KindAt(store_fd, name) != S_IFDIR) return unlinkat(store_fd, name.c_str(), 0) == 0;
  const Fd set(openat(store_fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
  if (!set.ok()) return false;
  std::vector<std::string> files;
  if (!ListAt(set.get(), &files)) return false;
  for (const std::string& f : files)
    if (unlinkat(set.get(), f.c_str(), 0) != 0) return false;
  return unlinkat(store_fd, name.c_str(), AT_REMOVEDIR) == 0;
}

bool WriteAll(int fd, const std::string& text) {
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// An exclusive, non-blocking flock on the directory itself (no lock file is left behind). The
// descriptor is also the one every later step works relative to.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir)
      : fd_(open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (!fd_.ok()) {
      why_ = ErrnoText();
    } else if (flock(fd_.get(), LOCK_EX | LOCK_NB) != 0) {
      why_ = ErrnoText();
      fd_ = Fd();
    }
  }
  bool held() const { return fd_.ok(); }
  int fd() const { return fd_.get(); }
  const std::string& why() const { return why_; }

 private:
  Fd fd_;
  std::string why_;
};

// One run of WriteReports once the directory is locked and the files are rendered.
class SetWriter {
 public:
  SetWriter(std::string dir, int dir_fd, const WriteFaults& faults, std::string* error)
      : dir_(std::move(dir)), dir_fd_(dir_fd), faults_(faults), error_(error) {}

  bool Write(const std::vector<std::pair<std::string, std::string>>& files) {
    if (fstat(dir_fd_, &dir_stat_) != 0) return Fail(dir_, "cannot stat", ErrnoText());
    if (!OpenStore()) return false;
    if (!MigrateRegularFiles()) return false;
    std::string previous;
    ReadLinkAt(store_.get(), kCurrent, &previous);

    // The new set, complete and on the disk before anything points at it.
    if (!Step("create the set directory") ||
        !CreateFresh(kSetPrefix, &set_name_, [&](const std::string& n) {
          return mkdirat(store_.get(), n.c_str(), 0700) == 0;
        }))
      return Fail(Store(), "cannot create a temporary directory", ErrnoText());
    const Fd set(
        openat(store_.get(), set_name_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (!set.ok()) return Abandon(Store() + "/" + set_name_, "cannot open", ErrnoText());
    std::set<std::string> names;
    for (const auto& [name, text] : files) {
      names.insert(name);
      const std::string path = Store() + "/" + set_name_ + "/" + name;
      if (name.find('/') != std::string::npos || !IsReportFile(name))
        return Abandon(path, "not a report file name", "refused");
      if (!Step("write " + name)) return Abandon(path, "write failed", ErrnoText());
      Fd fd(openat(set.get(), name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                   0666));
      if (!fd.ok() || !WriteAll(fd.get(), text)) return Abandon(path, "write failed", ErrnoText());
      if (!Step("fsync " + name) || fsync(fd.get()) != 0 || !fd.Close())
        return Abandon(path, "write failed", ErrnoText());
    }
    if (fchmod(set.get(), 0777 & ~ProcessUmask()) != 0 || !Step("fsync the set directory") ||
        fsync(set.get()) != 0)
      return Abandon(Store() + "/" + set_name_, "cannot flush the directory", ErrnoText());

    // DIR/NAME -> .ccert-report/current/NAME for every name of the new set. Until the switch a
    // new name points at nothing in the current set and does not open: the earlier set shows.
    for (const std::string& name : names)
      if (!Link(name)) return false;
    if (!Step("fsync DIR") || fsync(dir_fd_) != 0)
      return Abandon(dir_, "cannot flush the directory", ErrnoText());

    // The switch: one rename of a fresh symlink over `current`.
    if (!StillTheDirectory()) return Replaced(false);
    std::string now;
    ReadLinkAt(store_.get(), kCurrent, &now);
    if (now != previous) return Replaced(false);
    if (!Switch(set_name_)) return false;
    const std::string switched = set_name_;
    set_name_.clear();  // no longer ours to remove on failure
    if (!Step("fsync the store") || fsync(store_.get()) != 0)
      return Fail(Store(), "cannot flush the directory", ErrnoText());
    if (!StillTheDirectory()) return Replaced(true);

    CleanUp(switched, names);
    return true;
  }

 private:
  // Another run (or anything else) put another directory at `dir_` while this one wrote.
  bool Replaced(bool switched) {
    const std::string what = "another ccert run replaced " + dir_ + " while this one was writing";
    return switched ? Fail(dir_, what, "") : Abandon(dir_, what, "");
  }

  std::string Store() const { return dir_ + "/" + kReportStoreName; }

  // Counts a step and calls the test hook; false (errno set) when the fault is injected here.
  bool Step(const std::string& what) {
    const int index = step_++;
    if (faults_.on_step) faults_.on_step(index, what);
    if (index != faults_.fail_at) return true;
    errno = HasPrefix(what, "write") ? ENOSPC : EIO;
    return false;
  }

  bool Fail(const std::string& path, const std::string& what, const std::string& why) {
    *error_ = path + ": " + what + (why.empty() ? "" : ": " + why);
    return false;
  }

  // Fails before the switch: removes this run's set, its temporary links and the links it
  // made that point at nothing, so DIR shows the earlier set as it was.
  bool Abandon(const std::string& path, const std::string& what, const std::string& why) {
    Fail(path, what, why);
    if (!set_name_.empty()) RemoveSetAt(store_.get(), set_name_);
    for (const std::string& name : created_links_) {
      struct stat st;
      if (fstatat(dir_fd_, name.c_str(), &st, 0) != 0 && errno == ENOENT)
        unlinkat(dir_fd_, name.c_str(), 0);
    }
    return false;
  }

  // Whether `dir_` still names the directory this run locked.
  bool StillTheDirectory() const {
    struct stat st;
    return stat(dir_.c_str(), &st) == 0 && st.st_dev == dir_stat_.st_dev &&
           st.st_ino == dir_stat_.st_ino;
  }

  bool OpenStore() {
    if (mkdirat(dir_fd_, kReportStoreName, 0777) != 0 && errno != EEXIST)
      return Fail(Store(), "cannot create the report store", ErrnoText());
    store_ = Fd(openat(dir_fd_, kReportStoreName, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (!store_.ok())
      return Fail(Store(), "cannot open the report store (a directory, not a symlink)",
                  ErrnoText());
    return true;
  }

  static std::string LinkTarget(const std::string& name) {
    return std::string(kReportStoreName) + "/" + kCurrent + "/" + name;
  }

  // Makes DIR/NAME the symlink into `current` (unless it is already): a fresh symlink renamed
  // over whatever NAME is (a planted symlink is replaced, never followed; a directory fails).
  bool Link(const std::string& name) {
    std::string target;
    if (ReadLinkAt(dir_fd_, name, &target) && target == LinkTarget(name)) return true;
    const std::string path = dir_ + "/" + name;
    std::string temporary;
    if (!Step("link " + name) ||
        !CreateFresh("." + name + ".", &temporary, [&](const std::string& n) {
          return symlinkat(LinkTarget(name).c_str(), dir_fd_, n.c_str()) == 0;
        }))
      return Abandon(path, "cannot create a temporary link", ErrnoText());
    if (renameat(dir_fd_, temporary.c_str(), dir_fd_, name.c_str()) != 0) {
      const std::string why = ErrnoText();
      unlinkat(dir_fd_, temporary.c_str(), 0);
      return Abandon(path, "cannot link into the report store", why);
    }
    created_links_.push_back(name);
    return true;
  }

  // Points `current` at `set`: a fresh symlink renamed over it.
  bool Switch(const std::string& set) {
    std::string temporary;
    if (!Step("switch to " + set) ||
        !CreateFresh(kCurrentTempPrefix, &temporary, [&](const std::string& n) {
          return symlinkat(set.c_str(), store_.get(), n.c_str()) == 0;
        }))
      return Abandon(Store() + "/" + kCurrent, "cannot switch to the new set", ErrnoText());
    if (renameat(store_.get(), temporary.c_str(), store_.get(), kCurrent) != 0) {
      const std::string why = ErrnoText();
      unlinkat(store_.get(), temporary.c_str(), 0);
      return Abandon(Store() + "/" + kCurrent, "cannot switch to the new set", why);
    }
    return true;
  }

  // Report files of an older ccert (regular files in DIR): hard-linked into a set of their own
  // and switched to, then replaced by links into it, so they stay readable, unchanged, until
  // the new set replaces them as a whole.
  bool MigrateRegularFiles() {
    std::vector<std::string> names;
    if (!ListAt(dir_fd_, &names)) return Fail(dir_, "cannot list", ErrnoText());
    std::vector<std::string> regular;
    for (const std::string& n : names)
      if (IsReportFile(n) && KindAt(dir_fd_, n) == S_IFREG) regular.push_back(n);
    if (regular.empty()) return true;
    if (!Step("create the set directory of the earlier files") ||
        !CreateFresh(kSetPrefix, &set_name_, [&](const std::string& n) {
          return mkdirat(store_.get(), n.c_str(), 0700) == 0;
        }))
      return Fail(Store(), "cannot create a temporary directory", ErrnoText());
    const Fd set(
        openat(store_.get(), set_name_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (!set.ok()) return Abandon(Store() + "/" + set_name_, "cannot open", ErrnoText());
    for (const std::string& n : regular)
      if (!Step("keep " + n) || linkat(dir_fd_, n.c_str(), set.get(), n.c_str(), 0) != 0)
        return Abandon(dir_ + "/" + n, "cannot keep the earlier file", ErrnoText());
    if (fchmod(set.get(), 0777 & ~ProcessUmask()) != 0 || fsync(set.get()) != 0)
      return Abandon(Store() + "/" + set_name_, "cannot flush the directory", ErrnoText());
    if (!Switch(set_name_)) return false;
    set_name_.clear();
    for (const std::string& n : regular)
      if (!Link(n)) return false;
    created_links_.clear();
    if (fsync(store_.get()) != 0 || fsync(dir_fd_) != 0)
      return Fail(dir_, "cannot flush the directory", ErrnoText());
    return true;
  }

  // After the switch: removes the earlier sets and those of killed runs, stale temporary
  // links, and the names the new set lacks. Failures are ignored: the new set is in place, and
  // the next run removes what is left.
  void CleanUp(const std::string& current, const std::set<std::string>& names) {
    std::vector<std::string> entries;
    if (ListAt(store_.get(), &entries))
      for (const std::string& e : entries)
        if (e != current && (HasPrefix(e, kSetPrefix) || HasPrefix(e, kCurrentTempPrefix)) &&
            Step("remove " + std::string(kReportStoreName) + "/" + e))
          RemoveSetAt(store_.get(), e);
    if (ListAt(dir_fd_, &entries))
      for (const std::string& e : entries) {
        const bool stale = (IsReportFile(e) && names.count(e) == 0) || IsReportTemporary(e);
        const mode_t kind = KindAt(dir_fd_, e);
        if (stale && (kind == S_IFLNK || kind == S_IFREG) && Step("remove " + e))
          unlinkat(dir_fd_, e.c_str(), 0);
      }
    fsync(store_.get());
    fsync(dir_fd_);
  }

  const std::string dir_;
  const int dir_fd_;
  const WriteFaults& faults_;
  std::string* const error_;
  struct stat dir_stat_ {};
  Fd store_;
  std::string set_name_;  // this run's set until it is switched to
  std::vector<std::string> created_links_;
  int step_ = 0;
};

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

  return SetWriter(dir, lock.fd(), faults, error).Write(files);
}

}  // namespace ccert::reports
