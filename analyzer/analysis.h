// The seam every analysis of DESIGN.md §3 plugs into: an Analysis says which constraint rows
// of a case it covers, runs (its reports and its certificate section) and re-checks its
// certificate section. analyzer/analyses.cc holds the one list of all analyses; the rows no
// analysis claims are the report's `not_analysed` (Coverage). Also the one options struct of
// every analysis. No CLI library and nothing of reports/ here.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analyzer/verdict.h"
#include "constraints/case_file.h"

namespace ccert::analyzer {

/// The options of every analysis, with one set of defaults.
struct AnalysisOptions {
  double time_budget_s = 600.0;  // wall-clock budget [s]; exhausted ⇒ inconclusive
  int max_k = 2;                 // largest k of the k-induction
  /// Boxes per proof obligation; exhausted ⇒ inconclusive. Unlike the time budget it gives
  /// the same verdict on every machine.
  long max_boxes = 4'000'000;
  /// Longest witness searched [steps]; 0: from each joint's problem (reachability::WitnessDepth:
  /// crossing the range at the slowest speed and braking, doubled; at least 4000).
  int bmc_depth = 0;
  /// Analyse known reformulations (F_P → F_P', F_P*) of a falsified constraint set.
  bool analyse_reformulations = true;

  /// The largest k the k-induction supports (the interval jet's dimensions).
  static constexpr int kMaxK = 8;
  /// True when every field is in range; otherwise false with `error` naming the field, its
  /// value and the valid range ("max_k must be between 1 and 8, got 0").
  bool IsValid(std::string* error) const;
};

/// A progress line (no newline), e.g. "joint j0: k-induction k=1 m=1, 20480 boxes". Called
/// from worker threads, one call at a time.
using ProgressSink = std::function<void(const std::string&)>;

/// The reason every piece of work cut short by the deadline starts with.
inline constexpr char kTimeBudgetExhausted[] = "time budget exhausted";

/// What a running analysis is given besides the case.
struct AnalysisContext {
  const AnalysisOptions& options;
  std::chrono::steady_clock::time_point deadline;  // from options.time_budget_s
  ProgressSink progress;                           // empty: no progress lines

  /// True once the deadline has passed: every long loop checks it, and the work it leaves
  /// ends inconclusive with a reason that starts with kTimeBudgetExhausted.
  bool expired() const { return std::chrono::steady_clock::now() > deadline; }
  /// "time budget exhausted (2 s)".
  std::string BudgetExhausted() const;
};

/// The rows of a case's constraint set an analysis covers, and the rows it saw but leaves to
/// others with the reason ("reads geometry (distance or J_AB)").
struct RowClaims {
  std::vector<int> rows;  // indices into Case::constraints.rows()
  std::vector<std::pair<int, std::string>> declined;
};

/// An analysis' part of the certificate file: lines of text only it reads (analyzer/
/// certificate_file.h frames them as one section per analysis).
struct CertificateSection {
  AnalysisKind kind = AnalysisKind::kJointCompatibility;
  std::string body;    // the section's lines, each ending with a newline
  int first_line = 0;  // line of the file where body starts (for FILE:LINE:COL), 0 if new
};

/// What Run returns: one report per subject (e.g. per joint) and the certificate section of
/// what it proved (empty body when nothing was proved).
struct AnalysisOutcome {
  std::vector<AnalysisReport> reports;
  CertificateSection certificate;
};

/// What Verify returns: a line per re-checked proof, whether every proof in the section
/// re-checks, and what the analysis covers that the section does not prove.
struct VerifyOutcome {
  std::vector<std::string> lines;  // "  joint_compatibility(j0): proof re-checked (…)"
  bool ok = true;
  std::vector<std::string> missing;  // "joint j3 has no proof"
  std::string error;                 // a malformed section: "FILE:LINE:COL: error: …"
};

class Analysis {
 public:
  virtual ~Analysis() = default;
  virtual AnalysisKind kind() const = 0;
  /// The rows of `loaded` this analysis covers when it runs. Cheap; no search.
  virtual RowClaims Claim(const constraints::Case& loaded) const = 0;
  /// Analyses the claimed rows. Never throws for analysis outcomes: a proof is `proved`, a
  /// witness is replayed before it is `falsified`, anything else is `inconclusive`.
  virtual AnalysisOutcome Run(const constraints::Case& loaded,
                              const AnalysisContext& context) const = 0;
  /// Re-checks a certificate section written by Run for the same case, without searching.
  /// `file` names the certificate for error locations.
  virtual VerifyOutcome Verify(const constraints::Case& loaded, const CertificateSection& section,
                               const std::string& file) const = 0;
};

/// Every analysis, in report order (analyzer/analyses.cc: adding one is one line there).
const std::vector<std::unique_ptr<Analysis>>& AllAnalyses();

/// Which rows of a case the analyses cover, computed once from their claims.
struct Coverage {
  /// Rows no analysis claims, as "LABEL: REASON" in row order (the report's not_analysed).
  std::vector<std::string> not_analysed;
};
Coverage CoverageOf(const constraints::Case& loaded);

}  // namespace ccert::analyzer
