// Verdicts and evidence labels of ccert's analyses (DESIGN.md §3, §6), the plain report
// structures the analyses fill and reports/ renders, and the one function that combines the
// analyses' verdicts into the overall verdict. Standard library only: reports/ includes this
// header and analyzer/result_groups.h, nothing else of analyzer/ (no Eigen, no constraint
// types).
#pragma once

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
/// Every verdict, in the order above.
const std::vector<Verdict>& AllVerdicts();

/// How a result is backed: a sound proof, a replayed witness, or samples (never a proof).
enum class Evidence { kProved, kFalsified, kSampled };
/// "proved", "falsified", "sampled".
const char* EvidenceName(Evidence evidence);

/// What an analysis is about; report.json's "kind". Adding an analysis adds a value here and
/// its name in AnalysisKindName.
enum class AnalysisKind {
  kJointCompatibility,    // decoupled joint constraints, DESIGN.md §3.2
  kCoupledCompatibility,  // rows over several joints or the geometry (F_O, F_C), §3.3
  kValidity,              // validity between samples (Def. 2), §3.4
  kAsb,                   // the configured Alternative Safe Behaviour, §3.5
};
/// "joint_compatibility", "coupled_compatibility", "validity", "asb".
const char* AnalysisKindName(AnalysisKind kind);

/// What is known to fix a finding: it decides `incompatible` (a reformulation exists) against
/// `asb_required` (none does) in the overall verdict (DESIGN.md §6).
enum class Remedy {
  kNone,           // no finding, or no known fix
  kReformulation,  // a known reformulation (e.g. F_P → F_P') removes the conflict
};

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

/// One named column of a trace; the unit is in the key ("q_rad", "qd_rad_per_s").
struct TraceColumn {
  std::string key;
  std::vector<double> values;
};

/// A constraint row that takes part in a conflict, with its role ("lower_bound",
/// "upper_bound" for a joint's interval; "member" of a conflicting subset of a polytope) and
/// where the case file writes it ("case.yaml:14", or empty). `multiplier` is the exact Farkas
/// multiplier of a member ("p/q"), empty for a joint's bounds.
struct ConflictRow {
  std::string role;
  std::string constraint;
  std::string where;
  std::string multiplier;
};

/// A replayed witness of an empty admissible set, as a generic trace: renderers need no
/// knowledge of what the columns mean.
struct WitnessReport {
  std::string subject;  // what the trace is about, e.g. a joint name
  /// What kind of thing `subject` names, the key report.json writes it under: "joint", or
  /// "pair" for a (link, obstacle) pair's label.
  std::string subject_kind = "joint";
  /// The e-state σ_0 … σ_N (N + 1 values per column) and, beside it at the same instants,
  /// quantities that are not part of σ (e.g. the admissible interval [L, U]).
  std::vector<TraceColumn> states, annotations;
  /// The controls u_0 … u_{N−1} (N values per column); the key names the control and unit.
  std::vector<TraceColumn> controls;
  std::vector<ConflictRow> conflict;  // the rows whose bounds cross at σ_N
  Metric crossing;                    // by how much, e.g. {"crossing_rad_per_s", L − U}
  std::string strategy;               // how the witness was found
  std::string confirmation;           // how its replay confirmed it (empty: not said)
  /// What happens if the robot does its best from σ_N: a description and its numbers.
  std::string best_effort;
  std::vector<Metric> best_effort_metrics;
  bool initial_state_empty = false;  // σ_0 itself has an empty set

  size_t num_states() const { return states.empty() ? 0 : states.front().values.size(); }
  size_t num_controls() const { return controls.empty() ? 0 : controls.front().values.size(); }
  /// The column `key` of states, annotations or controls, or null.
  const TraceColumn* Column(const std::string& key) const;
  /// The conflicting row of `role`, or null.
  const ConflictRow* Conflict(const std::string& role) const;
};

/// The joint an analysis is about, for reports and plots.
struct JointInfo {
  std::string name;
  double dt = 0.0;  // control period [s]
  /// Limits of q [rad], q̇ [rad/s], q̈ [rad/s²], q⃛ [rad/s³]; ±∞ where the case gives none.
  std::vector<double> lower = std::vector<double>(4), upper = std::vector<double>(4);
};

/// A curve in the phase plane: q [rad] against q̇ [rad/s], point by point.
struct PhaseCurve {
  std::vector<double> q, qd;
};

/// The joint analysis' own optional payload, an illustration (evidence: sampled), not a proof:
/// - the (q, q̇) states at q̈ = `qdd` where the admissible interval is non-empty and the
///   e-state limits hold, sampled on a grid: for each q[i], the smallest and largest such q̇
///   of the grid (nullopt where there is none);
/// - the boundary of the inevitable-violation region of the continuous braking bound
///   (q + q̇²/(2|q̈_m|) > q_M for q̇ > 0, q − q̇²/(2 q̈_M) < q_m for q̇ < 0), towards each
///   position limit: 121 points from q̇ = 0 to the velocity limit, never beyond the other
///   position limit; absent where the joint cannot brake towards that limit;
/// - the first witness state inside that region, when a witness enters it.
struct PhasePlane {
  double qdd = 0.0;
  std::vector<double> q;
  std::vector<std::optional<std::pair<double, double>>> qd_range;
  std::optional<PhaseCurve> ivs_towards_max, ivs_towards_min;
  std::optional<size_t> witness_ivs_entry;
};

/// What the validity analysis (DESIGN.md §3.4) found for one side of one e-state constraint:
/// how far the motion can pass the limit inside a period while every control row holds.
struct ValidityEntry {
  std::string estate_constraint;  // the e-state check's label, e.g. "f_P(j1, upper)"
  std::string quantity;           // "position", "velocity", "acceleration", "jerk"
  std::string unit;               // "rad", "rad_per_s", "rad_per_s2", "rad_per_s3"
  std::string execution;          // the execution model: "exact", "zoh_velocity", "linear_ramp"
  /// "valid" (proved), "invalid" (falsified: a concrete period passes the allowed violation)
  /// or "inconclusive".
  std::string status;
  Evidence evidence = Evidence::kSampled;
  double limit = 0.0;       // the limit [unit]
  double allowed = 0.0;     // the violation the case allows: e_j for positions, else 0 [unit]
  double resolution = 0.0;  // what the analysis cannot tell from 0 [unit]
  /// Sound upper bound of the violation over every reachable period (closed loop) [unit].
  double bound = 0.0;
  /// The same over one period from an instant-safe state (Def. 2 as stated) [unit].
  double one_period_bound = 0.0;
  /// The largest violation of a concrete period from an instant-safe state, re-checked in
  /// interval arithmetic (a lower bound of the worst) [unit]; −∞ when none was found.
  double attained = 0.0;
  /// The attaining period: σ = (q, q̇, q̈), the control and the instant of the violation.
  std::vector<double> state;
  double control = 0.0;
  double time_s = 0.0;
  std::vector<std::string> protected_by;  // the row bounding the control there
  /// The quantity over the attaining period, for plots: instants [s] and values [unit].
  std::vector<double> motion_time_s, motion_value;
  std::string note;  // what the number means under this model, when it needs saying
};

/// One analysis (e.g. the decoupled compatibility of one joint).
struct AnalysisReport {
  AnalysisKind kind = AnalysisKind::kJointCompatibility;
  std::string name;
  Verdict verdict = Verdict::kInconclusive;
  Evidence evidence = Evidence::kSampled;
  Remedy remedy = Remedy::kNone;         // for a finding: is a reformulation known?
  std::vector<std::string> constraints;  // labels of the rows involved
  /// Where the case file writes the first of `constraints` ("case.yaml:25"), or empty.
  std::string where;
  std::vector<Metric> metrics;
  std::optional<WitnessReport> witness;
  std::vector<std::string> recommendations;
  std::vector<std::string> warnings;
  std::string reason;  // why, in one sentence (for inconclusive: what is missing)
  std::optional<JointInfo> joint;
  std::optional<PhasePlane> phase_plane;
  std::vector<ValidityEntry> validity;  // the validity analysis' entries
  /// Wall-clock time this analysis took [s], measured by the check (for JUnit's `time`);
  /// unset when not measured, and in a reproducible run (SOURCE_DATE_EPOCH), whose report
  /// must not depend on the machine. Not a result: goldens and report.md leave it out.
  std::optional<double> wall_time_s;
};

/// Everything `ccert check` found.
struct CheckReport {
  std::string case_name;
  std::string case_file;
  std::string case_hash;  // 16 hex digits
  /// Which run wrote this report (every file of a report directory names it): the ccert
  /// version, an identifier of the run (16 hex digits) and when it started, in UTC
  /// ("2026-12-17T15:40:03Z"). Empty when no run stamped the report (e.g. in tests).
  std::string ccert_version;
  std::string run_id;
  std::string run_started_utc;
  Verdict verdict = Verdict::kInconclusive;
  std::string reason;
  std::vector<AnalysisReport> analyses;
  std::vector<std::string> not_analysed;  // "F_O(link6, wheel): reads geometry …"
  /// Analyses of DESIGN.md §3 that did not run for this case, one sentence each ("validity
  /// between samples (Def. 2, DESIGN.md §3.4): not analysed — …"). A statement of coverage:
  /// it does not change the verdict, and a certified verdict does not cover these.
  std::vector<std::string> not_checked;
  /// The certificate file written beside the report (relative to it), or empty.
  std::string certificate_file;
};

/// The overall verdict and its reason, from the analyses' verdicts and how many constraint
/// rows no analysis covers (DESIGN.md §6). Pure; in order of precedence:
/// - `invalid` when any analysis is invalid;
/// - with a finding (an analysis `incompatible` or `asb_required`): `certified_with_asb`
///   when an analysis verified the configured ASB and every row is covered, else
///   `incompatible` when some finding has a known reformulation (Remedy::kReformulation),
///   else `asb_required`;
/// - `inconclusive` when any analysis is, or when rows were not analysed (unless the ASB is
///   verified and every row covered: `certified_with_asb`);
/// - `certified` when every analysis is certified and every row is covered.
struct Combined {
  Verdict verdict = Verdict::kInconclusive;
  std::string reason;
};
Combined CombineVerdicts(const std::vector<AnalysisReport>& analyses, size_t not_analysed);

}  // namespace ccert::analyzer
