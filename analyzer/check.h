// The analysis half of `ccert check` (DESIGN.md §3, §6): runs every analysis of the list
// (analyzer/analysis.h) on a loaded case, combines their verdicts, lists the rows no analysis
// covers and the analyses of §3 that do not exist yet (not_checked), and gathers the
// certificate sections; and the human summary the command prints.
// The command itself (options, report directory, exit code) is cli/check.cc.
#pragma once

#include <chrono>
#include <string>

#include "analyzer/analysis.h"
#include "analyzer/certificate_file.h"
#include "analyzer/verdict.h"
#include "constraints/case_file.h"

namespace ccert::analyzer {

/// Everything a check found: the report and the proofs behind it.
struct CheckResult {
  CheckReport report;
  CertificateFile certificate;  // the case hash and one section per analysis that proved
  /// True when the certificate holds at least one proof.
  bool has_certificate() const;
};

/// Runs every analysis on a loaded case. Never throws for analysis outcomes (an exception is
/// an internal error). `progress` (may be empty) receives progress lines, one call at a time.
/// Precondition: options.IsValid().
CheckResult AnalyzeCase(const constraints::Case& loaded, const AnalysisOptions& options,
                        const ProgressSink& progress = {});

/// This build's version ("0.1.0", the CMake project's).
const char* CcertVersion();

/// Stamps the report and its certificate with the run: CcertVersion(), `started` as
/// "YYYY-MM-DDTHH:MM:SSZ", and a run identifier, 16 hex digits of a hash of the case hash,
/// `started` (to the nanosecond) and, unless `reproducible`, the process id. A reproducible
/// run (SOURCE_DATE_EPOCH, cli/check.cc) gets the same identifier for the same case and time,
/// and its analyses lose their wall times (AnalysisReport::wall_time_s).
void StampRun(std::chrono::system_clock::time_point started, bool reproducible,
              CheckResult* result);

/// The human summary `ccert check` prints: one line per analysis, the verdict, witnesses and
/// recommendations, then a line per row not analysed ("  not analysed: …") and per analysis
/// not checked ("  not checked: …"). Deterministic.
std::string FormatCheckSummary(const CheckReport& report);

}  // namespace ccert::analyzer
