#include "analyzer/check.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "analyzer/joint_compatibility.h"
#include "reachability/joint_system.h"

namespace ccert::analyzer {
namespace {

std::string Format(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

reachability::JointInitialBox InitialBoxOf(const constraints::Case& c, int joint) {
  reachability::JointInitialBox b;
  const auto& in = c.initial;
  auto at = [joint](const Eigen::VectorXd& v) { return joint < v.size() ? v[joint] : 0.0; };
  b.box = {reachability::Interval(at(in.q_min), at(in.q_max)),
           reachability::Interval(at(in.qd_min), at(in.qd_max)),
           reachability::Interval(at(in.qdd_min), at(in.qdd_max))};
  return b;
}

}  // namespace

CheckReport AnalyzeCase(const constraints::Case& loaded, const CheckOptions& options,
                        std::ostream& err) {
  CheckReport report;
  report.case_name = loaded.name;
  report.case_file = loaded.file;
  report.case_hash = constraints::FormatContentHash(loaded.content_hash);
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
  jo.bmc_depth = options.bmc_depth;
  jo.deadline = deadline;
  if (progress)
    jo.progress = [&err](const std::string& line) {
      err << "\r" << line << "\x1b[K" << std::flush;
    };
  bool any_falsified = false, all_proved = true, any_reformulation = false;
  for (const reachability::JointSystem& system : ex.joints) {
    JointAnalysis a = AnalyzeJoint(set, loaded.schema, system, InitialBoxOf(loaded, system.joint),
                                   loaded.control_constraints, loaded.estate_constraints, jo);
    if (std::chrono::steady_clock::now() > deadline && !a.proved && !a.falsified)
      a.report.reason =
          "time budget of " + Format(options.time_budget_s) + " s exhausted: " + a.report.reason;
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
  const CheckReport report = AnalyzeCase(*loaded.value, options, err);
  out << FormatCheckSummary(report);
  if (!options.report_dir.empty()) {
    if (!options.write_report) {
      err << "ccert: internal error: no report writer configured\n";
      return kExitInternalError;
    }
    std::string error;
    if (!options.write_report(report, options.report_dir, &error)) {
      err << "ccert: error: cannot write the report: " << error << "\n";
      return kExitInternalError;
    }
  }
  return ExitCodeOf(report.verdict);
}

}  // namespace ccert::analyzer
