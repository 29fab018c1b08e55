// Verdicts and evidence labels of ccert's analyses (DESIGN.md §3, §6), and the plain report
// structures the analyses fill and reports/ serialises. Standard library only.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ccert::analyzer {

/// Overall and per-analysis verdicts (DESIGN.md §6).
enum class Verdict {
  kCertified,
  kCertifiedWithAsb,
  kIncompatible,
  kAsbRequired,
  kInvalid,
  kInconclusive,
};
/// "certified", "certified_with_asb", "incompatible", "asb_required", "invalid",
/// "inconclusive".
const char* VerdictName(Verdict verdict);

/// How a result is backed: a sound proof, a replayed witness, or samples (never a proof).
enum class Evidence { kProved, kFalsified, kSampled };
/// "proved", "falsified", "sampled".
const char* EvidenceName(Evidence evidence);

/// Exit codes of `ccert check` and `ccert verify-cert` (DESIGN.md §6).
inline constexpr int kExitCertified = 0;
inline constexpr int kExitFinding = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInconclusive = 3;
inline constexpr int kExitInternalError = 4;

/// The exit code of an overall verdict.
int ExitCodeOf(Verdict verdict);

/// A number with its unit in the key, e.g. {"max_overshoot_rad", 0.561}.
struct Metric {
  std::string key;
  double value = 0.0;
};

/// A replayed witness of an empty admissible set (one joint).
struct WitnessReport {
  std::string joint;
  std::vector<std::array<double, 3>> states;  // σ_0 … σ_N: q [rad], q̇ [rad/s], q̈ [rad/s²]
  std::vector<double> controls;               // u_0 … u_{N−1} [rad/s]
  std::vector<std::pair<double, double>> intervals;  // [L, U] at σ_0 … σ_N [rad/s]
  std::string lower_constraint, upper_constraint;    // labels of the crossing rows
  std::string lower_where, upper_where;              // "case.yaml:14"
  double crossing = 0.0;                             // L − U at σ_N [rad/s]
  double overshoot = 0.0;                            // best-effort position violation [rad]
  int best_effort_steps = 0;
  std::string strategy;
  bool initial_state_empty = false;  // σ_0 itself has an empty set
};

/// The joint an analysis is about, for reports and plots.
struct JointInfo {
  std::string name;
  double dt = 0.0;  // control period [s]
  /// Limits of q [rad], q̇ [rad/s], q̈ [rad/s²], q⃛ [rad/s³]; ±∞ where the case gives none.
  std::array<double, 4> lower{}, upper{};
};

/// The (q, q̇) states at q̈ = `qdd` where the admissible interval is non-empty and the e-state
/// limits hold, sampled on a grid: for each q[i], the smallest and largest such q̇ of the
/// grid (nullopt where there is none). An illustration (evidence: sampled), not a proof.
struct PhasePlane {
  double qdd = 0.0;
  std::vector<double> q;
  std::vector<std::optional<std::pair<double, double>>> qd_range;
};

/// One analysis (e.g. the decoupled compatibility of one joint).
struct AnalysisReport {
  std::string kind;  // "joint_compatibility"
  std::string name;
  Verdict verdict = Verdict::kInconclusive;
  Evidence evidence = Evidence::kSampled;
  std::vector<std::string> constraints;  // labels of the rows involved
  std::vector<Metric> metrics;
  std::optional<WitnessReport> witness;
  std::vector<std::string> recommendations;
  std::vector<std::string> warnings;
  std::string reason;  // why, in one sentence (for inconclusive: what is missing)
  std::optional<JointInfo> joint;
  std::optional<PhasePlane> phase_plane;
};

/// Everything `ccert check` found.
struct CheckReport {
  std::string case_name;
  std::string case_file;
  std::string case_hash;  // 16 hex digits
  Verdict verdict = Verdict::kInconclusive;
  std::string reason;
  std::vector<AnalysisReport> analyses;
  std::vector<std::string> not_analysed;  // "F_O(link6, wheel): reads geometry …"
  /// The certificate file written beside the report (relative to it), or empty.
  std::string certificate_file;
};

}  // namespace ccert::analyzer
