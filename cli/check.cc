// `ccert check CASE`: loads the case, runs every analysis (analyzer/check.h), prints the
// summary, writes the report directory (reports/report_writer.h) with the certificate, and
// turns the overall verdict into the exit code.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ostream>
#include <string>
#include <string_view>

#include "analyzer/certificate_file.h"
#include "analyzer/check.h"
#include "cli/commands.h"
#include "constraints/case_file.h"
#include "reports/csv_traces.h"
#include "reports/github_annotations.h"
#include "reports/json_report.h"

namespace ccert::cli {
namespace {

std::vector<std::string_view> SplitCommas(std::string_view list) {
  std::vector<std::string_view> items;
  while (true) {
    const size_t comma = list.find(',');
    items.push_back(list.substr(0, comma));
    if (comma == std::string_view::npos) return items;
    list.remove_prefix(comma + 1);
  }
}

// Where the reports went: "reports in DIR: report.json, …", or that none were written.
// `traces`: the witness CSV files (joints with the same trace share one).
std::string ClosingLine(const analyzer::CheckReport& report, const CheckCommand& command,
                        size_t traces) {
  if (command.report_dir.empty())
    return "no report written (--report-dir DIR writes report.json, report.md, report.html, "
           "junit.xml)";
  std::string files;
  for (reports::ReportFormat f : command.formats)
    files += std::string(files.empty() ? "" : ", ") + reports::ReportFileName(f);
  if (traces > 0)
    files += ", " + std::to_string(traces) + " witness trace" + (traces == 1 ? "" : "s") + " (CSV)";
  if (!report.certificate_file.empty()) files += ", " + report.certificate_file;
  return "reports in " + command.report_dir + ": " + files;
}

}  // namespace

std::string TerminalSafe(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\n' && c != '\t') || byte == 0x7f) {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::vector<analyzer::Verdict> CheckCommand::DefaultFailOn() {
  return {analyzer::Verdict::kIncompatible, analyzer::Verdict::kAsbRequired,
          analyzer::Verdict::kInvalid, analyzer::Verdict::kInconclusive};
}

bool ParseReportFormats(std::string_view list, std::vector<reports::ReportFormat>* formats,
                        std::string* error) {
  const std::vector<reports::ReportFormat> all = reports::AllReportFormats();
  std::vector<reports::ReportFormat> chosen;
  for (std::string_view item : SplitCommas(list)) {
    const auto it = std::find_if(all.begin(), all.end(), [&](reports::ReportFormat f) {
      return item == reports::ReportFormatName(f);
    });
    if (it == all.end()) {
      *error = "--format: unknown format '" + std::string(item) +
               "'; valid formats: json, md, html, junit (comma-separated)";
      return false;
    }
    if (std::find(chosen.begin(), chosen.end(), *it) == chosen.end()) chosen.push_back(*it);
  }
  // Write in the canonical order, whatever order the list names them.
  std::sort(chosen.begin(), chosen.end());
  *formats = std::move(chosen);
  return true;
}

bool ParseFailOn(std::string_view list, std::vector<analyzer::Verdict>* verdicts,
                 std::string* error) {
  if (list == "none") {
    verdicts->clear();
    return true;
  }
  const std::vector<analyzer::Verdict>& all = analyzer::AllVerdicts();
  std::vector<analyzer::Verdict> chosen;
  for (std::string_view item : SplitCommas(list)) {
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](auto v) { return item == analyzer::VerdictName(v); });
    if (it == all.end()) {
      std::string names;
      for (analyzer::Verdict v : all) names += std::string(analyzer::VerdictName(v)) + ", ";
      *error = "--fail-on: unknown verdict '" + std::string(item) +
               "'; valid verdicts: " + names.substr(0, names.size() - 2) +
               " (comma-separated), or none";
      return false;
    }
    if (std::find(chosen.begin(), chosen.end(), *it) == chosen.end()) chosen.push_back(*it);
  }
  *verdicts = std::move(chosen);
  return true;
}

int RunCheck(const CheckCommand& command, std::ostream& out, std::ostream& err) {
  std::string invalid;
  if (!command.analysis.IsValid(&invalid)) {
    err << "ccert check: error: " << invalid << "\n";
    return analyzer::kExitBadInput;
  }
  // When the run started: now, or SOURCE_DATE_EPOCH (reproducible-builds.org) for reports
  // that are byte-identical across runs.
  auto started = std::chrono::system_clock::now();
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  const bool reproducible = epoch != nullptr && *epoch != '\0';
  if (reproducible) {
    const std::string_view digits(epoch);
    if (digits.size() > 12 || digits.find_first_not_of("0123456789") != std::string_view::npos) {
      err << "ccert check: error: SOURCE_DATE_EPOCH must be a number of seconds since "
             "1970-01-01 UTC, got '"
          << TerminalSafe(digits) << "'\n";
      return analyzer::kExitBadInput;
    }
    started = std::chrono::system_clock::time_point(std::chrono::seconds(std::stoll(epoch)));
  }
  model::LoadResult<constraints::Case> loaded = constraints::LoadCaseFile(
      command.case_path, constraints::CaseLoadOptions{command.package_path});
  // Errors, and the warnings and notes of a valid case (never dropped silently).
  err << TerminalSafe(loaded.diagnostics.Format());
  // Not with --json: stdout then carries report.json alone.
  const bool annotate = GithubAnnotationsOn(command.annotations) && !command.json;
  if (annotate) out << DiagnosticAnnotations(loaded.diagnostics);
  if (!loaded.ok()) return analyzer::kExitBadInput;
  using Verbosity = CheckCommand::Verbosity;
  const bool quiet = command.verbosity == Verbosity::kQuiet;
  const bool verbose = command.verbosity == Verbosity::kVerbose;
  const bool progress = command.progress.value_or(!quiet);
  const bool terminal = isatty(2) != 0 && !verbose;
  analyzer::ProgressSink sink;
  if (progress && terminal) {
    sink = [&err](const std::string& line) {
      err << "\r" << TerminalSafe(line) << "\x1b[K" << std::flush;
    };
  } else if (progress) {
    // A log: whole lines, rate-limited unless verbose (the first after the interval).
    auto last = std::chrono::steady_clock::now();
    sink = [&err, last, verbose](const std::string& line) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (!verbose && std::chrono::duration<double>(now - last).count() < kProgressLogInterval)
        return;
      last = now;
      err << "ccert: " << TerminalSafe(line) << "\n" << std::flush;
    };
  }
  analyzer::CheckResult result = analyzer::AnalyzeCase(*loaded.value, command.analysis, sink);
  if (progress && terminal) err << "\r\x1b[K" << std::flush;
  analyzer::StampRun(started, reproducible, &result);
  analyzer::CheckReport& report = result.report;
  const bool write = !command.report_dir.empty();
  if (write && result.has_certificate()) report.certificate_file = reports::kCertificateFileName;
  // The human text goes to stdout, or to stderr when stdout carries report.json.
  std::ostream& human = command.json ? err : out;
  std::string summary = analyzer::FormatCheckSummary(report);
  if (quiet) summary = summary.substr(0, summary.find('\n') + 1);
  human << TerminalSafe(summary);
  const std::string json = reports::FormatJsonReport(report);
  if (command.json) out << json;
  if (annotate) out << reports::RenderGithubAnnotations(json);
  if (write) {
    const std::string certificate =
        report.certificate_file.empty() ? "" : analyzer::FormatCertificateFile(result.certificate);
    std::string error;
    if (!reports::WriteReports(report, certificate, command.report_dir, command.formats, &error)) {
      err << "ccert: error: cannot write the report: " << TerminalSafe(error) << "\n";
      return analyzer::kExitInternalError;
    }
  }
  if (!quiet)
    human << TerminalSafe(ClosingLine(report, command, reports::RenderWitnessCsvs(json).size()))
          << "\n";
  const bool fails = std::find(command.fail_on.begin(), command.fail_on.end(), report.verdict) !=
                     command.fail_on.end();
  return fails ? analyzer::ExitCodeOf(report.verdict) : analyzer::kExitCertified;
}

}  // namespace ccert::cli
