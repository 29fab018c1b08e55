#include "analyzer/check.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "analyzer/result_groups.h"

namespace ccert::analyzer {

namespace {

// The analyses of DESIGN.md §3 that do not exist yet, as they apply to `loaded`: the report's
// not_checked. `asb_verified`: the ASB analysis verified the configured ASB.
std::vector<std::string> NotCheckedOf(const constraints::Case& loaded, bool asb_verified) {
  std::vector<std::string> not_checked;
  // The validity analysis covers the built-in joint limits and the obstacle rows; say what
  // else the case has.
  std::vector<std::string> user;
  for (const constraints::RowInfo& c : loaded.constraints.checks()) {
    if (c.builtin == "f_P" || c.builtin == "f_V" || c.builtin == "f_A" || c.builtin == "f_J")
      continue;
    if (!c.reads_geometry) user.push_back(c.label);  // geometric: validity(obstacles)
  }
  const auto join = [](const std::vector<std::string>& labels) {
    std::string out;
    for (size_t i = 0; i < labels.size() && i < 6; ++i) out += (i ? ", " : "") + labels[i];
    if (labels.size() > 6) out += ", … (" + std::to_string(labels.size()) + " in all)";
    return out;
  };
  if (!user.empty())
    not_checked.push_back("validity between samples (Def. 2) of the user e-state constraints (" +
                          join(user) + "): not analysed — only the built-in joint limits are");
  if (loaded.asb.kind != constraints::AsbKind::kNone && !asb_verified)
    not_checked.push_back(std::string("the configured ASB (") +
                          constraints::AsbKindName(loaded.asb.kind) +
                          "): not verified (see the asb analysis): no verdict rests on it");
  return not_checked;
}

// "FILE:LINE" of the first of `labels` that names a row or check of the case, or empty.
std::string WhereOfFirst(const constraints::Case& loaded, const std::vector<std::string>& labels) {
  for (const std::string& label : labels)
    for (const auto* rows : {&loaded.constraints.rows(), &loaded.constraints.checks()})
      for (const constraints::RowInfo& r : *rows)
        if (r.label == label && !r.where.file.empty() && r.where.line > 0)
          return r.where.file + ":" + std::to_string(r.where.line);
  return "";
}

}  // namespace

bool CheckResult::has_certificate() const {
  return std::any_of(certificate.sections.begin(), certificate.sections.end(),
                     [](const CertificateSection& s) { return !s.body.empty(); });
}

CheckResult AnalyzeCase(const constraints::Case& loaded, const AnalysisOptions& options,
                        const ProgressSink& progress) {
  CheckResult result;
  CheckReport& report = result.report;
  report.case_name = loaded.name;
  report.case_file = loaded.file;
  report.case_hash = constraints::FormatContentHash(loaded.content_hash);
  result.certificate.case_hash = report.case_hash;
  report.not_analysed = CoverageOf(loaded).not_analysed;

  // Analyses report progress from worker threads: one line at a time.
  std::mutex progress_mutex;
  ProgressSink serial;
  if (progress)
    serial = [&progress_mutex, &progress](const std::string& line) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(line);
    };
  const AnalysisContext context{options,
                                std::chrono::steady_clock::now() +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(options.time_budget_s)),
                                serial};
  for (const auto& analysis : AllAnalyses()) {
    const auto start = std::chrono::steady_clock::now();
    AnalysisOutcome outcome = analysis->Run(loaded, context);
    // Reports the analysis did not time one by one share its wall time equally.
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto untimed = std::count_if(outcome.reports.begin(), outcome.reports.end(),
                                       [](const AnalysisReport& a) { return !a.wall_time_s; });
    for (AnalysisReport& a : outcome.reports) {
      if (!a.wall_time_s) a.wall_time_s = elapsed / static_cast<double>(untimed);
      if (a.where.empty()) a.where = WhereOfFirst(loaded, a.constraints);
      report.analyses.push_back(std::move(a));
    }
    if (!outcome.certificate.body.empty())
      result.certificate.sections.push_back(std::move(outcome.certificate));
  }
  const Combined combined = CombineVerdicts(report.analyses, report.not_analysed.size());
  report.verdict = combined.verdict;
  report.reason = combined.reason;
  // Coverage, not a downgrade: the verdict above does not read it.
  report.not_checked = NotCheckedOf(
      loaded,
      std::any_of(report.analyses.begin(), report.analyses.end(),
                  [](const AnalysisReport& a) { return a.verdict == Verdict::kCertifiedWithAsb; }));
  return result;
}

const char* CcertVersion() { return CCERT_VERSION; }

void StampRun(std::chrono::system_clock::time_point started, bool reproducible,
              CheckResult* result) {
  CheckReport& report = result->report;
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(started.time_since_epoch()).count();
  std::string key = report.case_hash + " " + std::to_string(ns);
  if (!reproducible) key += " " + std::to_string(getpid());
  // FNV-1a, 64 bits: an identifier that tells runs apart, not a security measure.
  uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : key) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  char id[17];
  std::snprintf(id, sizeof id, "%016llx", static_cast<unsigned long long>(h));
  const std::time_t seconds = std::chrono::system_clock::to_time_t(started);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  report.ccert_version = result->certificate.ccert_version = CcertVersion();
  report.run_id = result->certificate.run_id = id;
  report.run_started_utc = result->certificate.run_started_utc = when;
  // A reproducible report does not depend on how fast the machine was.
  if (reproducible)
    for (AnalysisReport& a : report.analyses) a.wall_time_s.reset();
}

namespace {

// What the summary prints of an analysis, keyed by the rule every report groups by
// (analyzer/result_groups.h).
std::string ResultKeyOf(const AnalysisReport& a) {
  const std::string subject = SubjectOf(a.name);
  return ResultKey({AnalysisKindName(a.kind), VerdictName(a.verdict), EvidenceName(a.evidence),
                    a.reason, &a.warnings, &a.recommendations, subject});
}

}  // namespace

std::string FormatCheckSummary(const CheckReport& report) {
  std::ostringstream o;
  o << "case " << report.case_name << " (" << report.case_hash
    << "): " << VerdictName(report.verdict) << "\n  " << report.reason << "\n";
  const std::vector<AnalysisReport>& analyses = report.analyses;
  std::vector<std::string> keys;
  for (const AnalysisReport& a : analyses) keys.push_back(ResultKeyOf(a));
  // Consecutive analyses with the same result are printed once.
  for (const ResultGroup& g : GroupConsecutive(keys)) {
    const AnalysisReport& a = analyses[g.first];
    std::vector<std::string> names;
    for (size_t k = g.first; k < g.end; ++k) names.push_back(analyses[k].name);
    o << "  " << GroupLabel(names, a.joint.has_value()) << ": " << VerdictName(a.verdict) << " ("
      << EvidenceName(a.evidence) << ")";
    if (g.size() > 1) o << " — the same result for each; for " << SubjectOf(a.name) << ":";
    o << "\n    " << a.reason << "\n";
    for (const std::string& w : a.warnings) o << "    warning: " << w << "\n";
    for (const std::string& r : a.recommendations) o << "    recommendation: " << r << "\n";
  }
  for (const std::string& n : report.not_analysed) o << "  not analysed: " << n << "\n";
  for (const std::string& n : report.not_checked) o << "  not checked: " << n << "\n";
  return o.str();
}

}  // namespace ccert::analyzer
