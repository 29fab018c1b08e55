// `ccert check CASE.yaml [--report-dir DIR]`: loads a case and runs the decoupled joint
// compatibility analysis on every joint (DESIGN.md §3.2), prints a summary, and hands the
// CheckReport to a writer (reports/json_report.h writes DIR/report.json; analyzer/ cannot
// include reports/, so main wires it). Exit codes of DESIGN.md §6. No CLI library here.
#pragma once

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/verdict.h"
#include "constraints/case_file.h"
#include "reachability/certificate.h"

namespace ccert::analyzer {

struct CheckOptions {
  std::string case_path;
  std::string report_dir;        // empty: no report is written
  double time_budget_s = 600.0;  // wall-clock budget [s]; exhausted ⇒ inconclusive
  int max_k = 2;                 // largest k of the k-induction
  /// Boxes per proof obligation; exhausted ⇒ inconclusive. Unlike the time budget it gives
  /// the same verdict on every machine.
  long max_boxes = 4'000'000;
  int bmc_depth = 4000;  // longest witness searched [steps]
  /// Progress lines on the error stream: only when it is a terminal (isatty(2)) if unset.
  std::optional<bool> progress;
  /// Writes the report into report_dir; returns false with a message on failure. When unset
  /// and report_dir is given, RunCheck fails with exit code 4 (reports::RunCheckCommand wires
  /// reports::WriteReports).
  std::function<bool(const CheckReport&, const std::string& dir, std::string* error)> write_report;
  /// Overall verdicts that give their exit code (ExitCodeOf); any other verdict exits 0.
  /// Bad input (2) and internal errors (4) are not verdicts and always give their code.
  std::vector<Verdict> fail_on = {Verdict::kIncompatible, Verdict::kAsbRequired, Verdict::kInvalid,
                                  Verdict::kInconclusive};
};

/// Runs the analyses on a loaded case. Never throws for analysis outcomes. When `certificate`
/// is given, it receives the case hash and the proof of every proved joint (a joint whose
/// proof tree was too large to keep is left out).
CheckReport AnalyzeCase(const constraints::Case& loaded, const CheckOptions& options,
                        std::ostream& err, reachability::Certificate* certificate = nullptr);

/// The human summary `ccert check` prints: one line per analysis, the verdict, witnesses and
/// recommendations. Deterministic.
std::string FormatCheckSummary(const CheckReport& report);

/// Loads options.case_path; bad input: every diagnostic on `err`, exit 2. Otherwise runs
/// AnalyzeCase, prints FormatCheckSummary on `out`, writes the report when report_dir is
/// given (and DIR/certificate.txt, reachability/certificate.h, when a joint is proved), and
/// returns the exit code of the overall verdict (0 certified, 1 finding,
/// 3 inconclusive; 0 when the verdict is not in options.fail_on; 4 when the report cannot be
/// written).
int RunCheck(const CheckOptions& options, std::ostream& out, std::ostream& err);

}  // namespace ccert::analyzer
