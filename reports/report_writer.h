// Writes the report directory of `ccert check --report-dir DIR`: report.json (canonical), the
// files rendered from it (report.md, report.html, junit.xml, witness_<subject>.csv) and the
// certificate, each complete or absent: the one writer of the directory. Standard library and
// analyzer/verdict.h only here.
#pragma once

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

/// Faults to inject into WriteReports, for tests: the index (in writing order) of the file
/// whose write fails as a full disk would, and of the rename that fails; −1 for none.
struct WriteFaults {
  int fail_write = -1;
  int fail_rename = -1;
};

/// Writes `formats` of `report`, every witness CSV and, when report.certificate_file names
/// one, `certificate` (the certificate file's text) into `dir` (created when missing). Every
/// file is first written under a fresh temporary name (".NAME.XXXXXX", created exclusively:
/// a file or symlink planted in `dir` is never written through), flushed to the disk, and
/// renamed once all are written, and report files of an earlier run that this run does not write
/// are removed, so DIR never mixes runs. On failure returns false with `error` set ("PATH: what
/// failed"), and removes the temporary files and every report file of this name set (report.json,
/// report.md, report.html, junit.xml, witness_*.csv, certificate.txt): nothing incomplete or
/// stale is left to look like this run's report. Other files in `dir` are never touched.
bool WriteReports(const analyzer::CheckReport& report, const std::string& certificate,
                  const std::string& dir, const std::vector<ReportFormat>& formats,
                  std::string* error, const WriteFaults& faults = {});

}  // namespace ccert::reports
