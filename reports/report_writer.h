// Writes the report directory of `ccert check --report-dir DIR`: report.json (canonical), the
// files rendered from it (report.md, report.html, junit.xml, witness_<subject>.csv) and the
// certificate, switched in as one set with one rename(2), so a reader sees the whole old set or
// the whole new set, never a mix. Standard library, POSIX and analyzer/verdict.h only here.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analyzer/verdict.h"

namespace ccert::reports {

/// The certificate's file name in the report directory.
inline constexpr const char* kCertificateFileName = "certificate.txt";

/// The formats of --format; witness CSVs are not one of them (they are written whenever a
/// witness exists).
enum class ReportFormat { kJson, kMarkdown, kHtml, kJunit };

/// "json", "md", "html", "junit".
const char* ReportFormatName(ReportFormat format);

/// Every format, in the order above (the default of --format).
std::vector<ReportFormat> AllReportFormats();

/// The file a format is written to: "report.json", "report.md", "report.html", "junit.xml".
const char* ReportFileName(ReportFormat format);

/// The directory inside DIR that holds the report sets: DIR/.ccert-report/set.XXXXXX/ (one
/// per run, complete before it is used) and DIR/.ccert-report/current, a symlink to the set
/// in use. Each report name in DIR is a symlink into it, DIR/NAME -> .ccert-report/current/NAME,
/// so replacing `current` (one rename) switches every file at once.
inline constexpr const char* kReportStoreName = ".ccert-report";

/// Fault injection, for tests. WriteReports numbers its steps 0, 1, … in the order it takes
/// them (creating the set directory, each file's write and fsync, the fsync of the set, each
/// name's link, the fsync of DIR, the switch, the fsync of the store, each removal of the
/// cleanup) and calls `on_step(index, what)` before each ("write report.md"; a test may
/// `_exit` there to simulate a kill). The step `fail_at` fails as if its system call had
/// failed (ENOSPC for a write, EIO otherwise); −1 for none.
struct WriteFaults {
  int fail_at = -1;
  std::function<void(int index, const std::string& what)> on_step;
};

/// Writes `formats` of `report`, every witness CSV and, when report.certificate_file names
/// one, `certificate` (the certificate file's text) into `dir` (created when missing), as one
/// set: every file is written into a fresh private directory of the store (kReportStoreName;
/// created exclusively, files opened O_CREAT|O_EXCL|O_NOFOLLOW, each file and the directory
/// fsync'd), DIR/NAME is made a symlink to .ccert-report/current/NAME for each NAME of the set,
/// and `current` is then replaced by one rename(2). Readers of DIR/report.json, DIR/report.md,
/// … therefore see the complete earlier set until that rename and the complete new set after
/// it; a name the current set lacks does not open (a dangling link, removed after the switch).
/// Report files of an older ccert (regular files) are first moved into a set of their own by
/// hard links, so the switch from them is atomic too. After the switch the earlier sets, the
/// names the new set lacks and the leftovers of killed runs are removed; a failure there is
/// ignored (the next run retries). Nothing is ever written or removed through a symlink.
///
/// One writer at a time: an exclusive flock on `dir` is held throughout; a second writer
/// fails at once ("another ccert check is writing this report directory"), and a writer that
/// finds `dir` replaced by another directory before or after its switch fails ("another ccert
/// run replaced DIR while this one was writing"). On failure returns false with `error` set
/// ("PATH: what failed: strerror text"); before the switch, DIR still shows the earlier set.
/// Other files in `dir` are never touched.
bool WriteReports(const analyzer::CheckReport& report, const std::string& certificate,
                  const std::string& dir, const std::vector<ReportFormat>& formats,
                  std::string* error, const WriteFaults& faults = {});

}  // namespace ccert::reports
