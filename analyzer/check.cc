#include "analyzer/check.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <ostream>
#include <sstream>

#include "analyzer/joint_compatibility.h"
#include "reachability/joint_system.h"
#include "reachability/parallel.h"
#include "reachability/proof_cache.h"

namespace ccert::analyzer {
namespace {

std::string Format(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

constexpr const char* kCertificateFile = "certificate.txt";

// Writes the certificate through a temporary file, so that a file of that name is always
// complete.
bool WriteCertificate(const reachability::Certificate& certificate,
                      const std::filesystem::path& path, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) {
    *error = path.parent_path().string() + ": " + ec.message();
    return false;
  }
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << reachability::FormatCertificate(certificate);
    if (!f.flush()) {
      *error = tmp.string() + ": write failed";
      return false;
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    *error = path.string() + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

CheckReport AnalyzeCase(const constraints::Case& loaded, const CheckOptions& options,
                        std::ostream& err, reachability::Certificate* certificate) {
  CheckReport report;
  report.case_name = loaded.name;
  report.case_file = loaded.file;
  report.case_hash = constraints::FormatContentHash(loaded.content_hash);
  if (certificate != nullptr) *certificate = {report.case_hash, {}};
  const bool progress = options.progress.value_or(isatty(2) != 0);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(options.time_budget_s));
  const constraints::ConstraintSet& set = loaded.constraints;
  const reachability::JointExtraction ex = reachability::ExtractJointSystems(set, loaded.schema);
  for (const reachability::CoupledRow& c : ex.coupled)
    report.not_analysed.push_back(set.rows()[static_cast<size_t>(c.row)].label + ": " + c.reason);

  JointAnalysisOptions jo;
  jo.max_k = options.max_k;
  jo.max_boxes = options.max_boxes;
  jo.bmc_depth = options.bmc_depth;
  jo.deadline = deadline;
  // Joints with the same problem (equal limits and constraints) share proofs: one searches,
  // the others re-check its tree.
  reachability::ProofCache proof_cache;
  jo.proof_cache = &proof_cache;
  if (progress)
    jo.progress = [&err](const std::string& line) {
      err << "\r" << line << "\x1b[K" << std::flush;
    };
  bool any_falsified = false, all_proved = true, any_reformulation = false;
  // Joints are independent problems: analysed on every core, reported in joint order.
  std::vector<JointAnalysis> results(ex.joints.size());
  {
    std::mutex progress_mutex;
    JointAnalysisOptions shared = jo;
    if (jo.progress)
      shared.progress = [&progress_mutex, &jo](const std::string& line) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        jo.progress(line);
      };
    // An exception in a worker is rethrown here (main reports it as an internal error): it
    // must not terminate the process from another thread.
    reachability::ParallelFor(ex.joints.size(), [&](size_t j) {
      const reachability::JointSystem& system = ex.joints[j];
      results[j] = AnalyzeJoint(set, loaded.schema, system, InitialBoxOf(loaded, system.joint),
                                loaded.control_constraints, loaded.estate_constraints, shared);
    });
  }
  for (size_t j = 0; j < ex.joints.size(); ++j) {
    const reachability::JointSystem& system = ex.joints[j];
    JointAnalysis& a = results[j];
    if (std::chrono::steady_clock::now() > deadline && !a.proved && !a.falsified)
      a.report.reason =
          "time budget of " + Format(options.time_budget_s) + " s exhausted: " + a.report.reason;
    if (certificate != nullptr && a.proved && !system.rows.empty()) {
      if (auto proof = reachability::CertificateOf(system, a.induction))
        certificate->joints.push_back(std::move(*proof));
      else
        a.report.warnings.push_back(
            "the proof tree was too large to keep: no certificate for this joint");
    }
    any_falsified = any_falsified || a.falsified;
    all_proved = all_proved && a.proved;
    any_reformulation =
        any_reformulation || (a.falsified && !a.report.recommendations.empty() &&
                              a.report.recommendations.front().rfind("replace", 0) == 0);
    report.analyses.push_back(std::move(a.report));
  }
  if (progress) err << "\r\x1b[K" << std::flush;
  if (any_falsified) {
    report.verdict = any_reformulation ? Verdict::kIncompatible : Verdict::kAsbRequired;
    report.reason = "a joint's constraints admit a reachable state with an empty admissible set";
  } else if (all_proved && ex.coupled.empty()) {
    report.verdict = Verdict::kCertified;
    report.reason = "every joint's constraint set is proved compatible";
  } else if (all_proved) {
    report.verdict = Verdict::kInconclusive;
    report.reason = "every joint is proved, but " + std::to_string(ex.coupled.size()) +
                    " coupled constraint rows were not analysed";
  } else {
    report.verdict = Verdict::kInconclusive;
    report.reason = "compatibility of some joint could be neither proved nor falsified";
  }
  return report;
}

std::string FormatCheckSummary(const CheckReport& report) {
  std::ostringstream o;
  o << "case " << report.case_name << " (" << report.case_hash
    << "): " << VerdictName(report.verdict) << "\n  " << report.reason << "\n";
  for (const AnalysisReport& a : report.analyses) {
    o << "  " << a.name << ": " << VerdictName(a.verdict) << " (" << EvidenceName(a.evidence)
      << ")\n    " << a.reason << "\n";
    for (const std::string& w : a.warnings) o << "    warning: " << w << "\n";
    for (const std::string& r : a.recommendations) o << "    recommendation: " << r << "\n";
  }
  for (const std::string& n : report.not_analysed) o << "  not analysed (coupled): " << n << "\n";
  return o.str();
}

int RunCheck(const CheckOptions& options, std::ostream& out, std::ostream& err) {
  model::LoadResult<constraints::Case> loaded = constraints::LoadCaseFile(options.case_path);
  if (!loaded.ok()) {
    err << loaded.diagnostics.Format();
    return kExitBadInput;
  }
  reachability::Certificate certificate;
  CheckReport report = AnalyzeCase(*loaded.value, options, err, &certificate);
  if (!options.report_dir.empty() && !certificate.joints.empty())
    report.certificate_file = kCertificateFile;
  out << FormatCheckSummary(report);
  if (!options.report_dir.empty()) {
    if (!options.write_report) {
      err << "ccert: internal error: no report writer configured\n";
      return kExitInternalError;
    }
    std::string error;
    // A certificate from an earlier run must not stand beside a report that has none, nor
    // survive a report that could not be written.
    const std::filesystem::path certificate_path =
        std::filesystem::path(options.report_dir) / kCertificateFile;
    std::error_code ignored;
    std::filesystem::remove(certificate_path, ignored);
    if (!report.certificate_file.empty() &&
        !WriteCertificate(certificate, certificate_path, &error)) {
      err << "ccert: error: cannot write the certificate: " << error << "\n";
      return kExitInternalError;
    }
    if (!options.write_report(report, options.report_dir, &error)) {
      std::filesystem::remove(certificate_path, ignored);
      err << "ccert: error: cannot write the report: " << error << "\n";
      return kExitInternalError;
    }
  }
  const bool fails = std::find(options.fail_on.begin(), options.fail_on.end(), report.verdict) !=
                     options.fail_on.end();
  return fails ? ExitCodeOf(report.verdict) : kExitCertified;
}

}  // namespace ccert::analyzer
