#include "analyzer/joint_compatibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "analyzer/reformulation.h"
#include "model/diagnostics.h"
#include "reachability/certificate.h"
#include "reachability/joint_bmc.h"
#include "reachability/parallel.h"

namespace ccert::analyzer {
namespace {

using model::FormatNineDigits;
using reachability::InductionStatus;

std::string Where(const constraints::RowInfo& info) {
  if (info.where.file.empty()) return "";
  return info.where.file + ":" + std::to_string(info.where.line);
}

const constraints::RowInfo& RowOf(const constraints::ConstraintSet& set, int row) {
  return set.rows()[static_cast<size_t>(row)];
}

std::vector<std::string> Labels(const constraints::ConstraintSet& set,
                                const reachability::JointSystem& system) {
  std::vector<std::string> out;
  for (int r : system.rows) out.push_back(RowOf(set, r).label);
  return out;
}

bool UsesBuiltin(const constraints::ConstraintSet& set, const reachability::JointSystem& system,
                 const std::string& builtin) {
  for (int r : system.rows)
    if (RowOf(set, r).builtin == builtin) return true;
  return false;
}

// |q̈| δt² / 8: the asymptotic range F_P' gives up at each limit (eq 30) [rad].
double RangeLost(const reachability::JointSystem& system) {
  return std::max(std::fabs(system.limit_lower[2]), std::fabs(system.limit_upper[2])) * system.dt *
         system.dt / 8.0;
}

reachability::InductionOptions InductionOptionsOf(const AnalysisContext& context,
                                                  reachability::ProofCache* cache) {
  reachability::InductionOptions io;
  io.max_k = context.options.max_k;
  io.max_boxes = context.options.max_boxes;
  io.deadline = context.deadline;
  io.cache = cache;
  return io;
}

// ---- Reformulations of a falsified F_P --------------------------------------------------

struct Reformulated {
  constraints::ConstraintSet set;
  reachability::JointSystem system;
  reachability::InductionResult induction;
};

std::optional<Reformulated> AnalyseReformulation(const constraints::Case& loaded,
                                                 const std::string& from, const std::string& to,
                                                 int joint, const AnalysisContext& context,
                                                 reachability::ProofCache* cache, bool prove) {
  std::optional<constraints::ConstraintSet> set =
      Reformulate(loaded.schema, loaded.control_constraints, loaded.estate_constraints, from, to);
  if (!set) return std::nullopt;
  Reformulated r{std::move(*set), {}, {}};
  r.system =
      reachability::ExtractJointSystems(r.set, loaded.schema).joints[static_cast<size_t>(joint)];
  if (!prove) return r;
  reachability::InductionOptions io = InductionOptionsOf(context, cache);
  io.keep_tree = false;
  r.induction =
      reachability::ProveJointCompatibility(r.set, r.system, InitialBoxOf(loaded, joint), io);
  return r;
}

// Upper bound of the joint's upper position rows at q [rad/s] (the smallest of the rows that
// read q), for comparing formulations.
double UpperPositionBound(const constraints::ConstraintSet& set,
                          const reachability::JointSystem& system, double q) {
  reachability::JointRowEvaluator<double> rows(set, system);
  const auto& values = rows.Evaluate({q, 0.0, 0.0});
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < values.size(); ++k) {
    if ((reachability::RowReadDims(set, system.rows[k]) & 1) == 0) continue;
    if (values[k].active == constraints::Truth::kFalse || !(values[k].a > 0.0)) continue;
    best = std::min(best, values[k].b / values[k].a);
  }
  return best;
}

// Speed lost near the limit [rad/s]: `exact` (F_P*) minus `braking` (F_P') at the distances
// where the joint can still stop from full speed.
double SpeedLost(const Reformulated& braking, const Reformulated& exact,
                 const reachability::JointSystem& system) {
  const double d_stop =
      system.limit_upper[1] * system.limit_upper[1] / (2.0 * std::fabs(system.limit_lower[2]));
  double lost = 0.0;
  for (int i = 1; i <= 400; ++i) {
    const double q = system.limit_upper[0] - d_stop * i / 400.0;
    lost = std::max(lost, UpperPositionBound(exact.set, exact.system, q) -
                              UpperPositionBound(braking.set, braking.system, q));
  }
  return lost;
}

// F_P → F_P' re-analysed (proved or not, and what it costs), and F_P* as the tight
// alternative: the metrics and recommendations of a falsified F_P.
void RecommendBrakingBounds(const constraints::Case& loaded,
                            const reachability::JointSystem& system, const AnalysisContext& context,
                            reachability::ProofCache* cache, AnalysisReport& rep) {
  const std::vector<std::string>& to = ReformulationsOf("F_P");
  const bool analyse = !context.expired();
  const std::optional<Reformulated> p1 =
      AnalyseReformulation(loaded, "F_P", to[0], system.joint, context, cache, analyse);
  if (!p1) return;
  rep.remedy = Remedy::kReformulation;
  const double range_lost = RangeLost(system);
  const bool proved = p1->induction.status == InductionStatus::kProved;
  rep.metrics.push_back({"reformulated_F_P'_proved", proved ? 1.0 : 0.0});
  rep.metrics.push_back({"range_lost_rad", range_lost});
  if (proved) {
    rep.metrics.push_back({"reformulated_F_P'_k", static_cast<double>(p1->induction.k)});
    rep.metrics.push_back(
        {"reformulated_F_P'_min_margin_sampled_rad_per_s", p1->induction.step.min_width_sampled});
  }
  std::string speed_text;
  const std::optional<Reformulated> p2 =
      AnalyseReformulation(loaded, "F_P", to[1], system.joint, context, cache, false);
  if (p2 && std::isfinite(system.limit_upper[0])) {
    const double lost = SpeedLost(*p1, *p2, system);
    rep.metrics.push_back({"speed_lost_rad_per_s", lost});
    speed_text = ", and up to " + FormatNineDigits(lost) +
                 " rad/s of approach speed near the limit compared with the exact bound F_P*";
  }
  // Where to edit: the F_P entry of the case file and its replacement text.
  std::string edit;
  for (int r : system.rows) {
    const constraints::RowInfo& info = RowOf(loaded.constraints, r);
    if (info.builtin != "F_P" || info.where.line <= 0) continue;
    edit = " (edit " + Where(info) + ", the F_P entry, to `builtin: \"F_P'\"`)";
    break;
  }
  rep.recommendations.push_back(
      std::string("replace F_P by F_P' (eq 26-29)") + edit + ": " +
      (!analyse ? "not re-analysed, " + context.BudgetExhausted()
       : proved ? "re-analysed, proved compatible by k-induction (k = " +
                      std::to_string(p1->induction.k) + ", smallest admissible-interval width " +
                      FormatNineDigits(p1->induction.step.min_width_sampled) + " rad/s)"
                : std::string("re-analysed, not proved: ") + p1->induction.reason) +
      "; it costs " + FormatNineDigits(range_lost) +
      " rad of range at each limit (|qdd| dt^2 / 8)" + speed_text);
  rep.recommendations.push_back(
      "or replace F_P by F_P* (exact discrete braking bound): least conservative, but tight "
      "(the admissible interval is a single point on the fastest approach), so a "
      "double-precision controller can find it empty by rounding; add a slack");
}

// ---- The braking region of the phase plane ---------------------------------------------

// Whether the joint has a position limit above (below) and a finite acceleration that brakes
// towards it.
bool BrakesTowardsMax(const JointInfo& info) {
  return std::isfinite(info.upper[0]) && std::isfinite(info.lower[2]) && info.lower[2] < 0;
}
bool BrakesTowardsMin(const JointInfo& info) {
  return std::isfinite(info.lower[0]) && std::isfinite(info.upper[2]) && info.upper[2] > 0;
}

// The continuous braking bound: a state moving towards a position limit that cannot stop
// before it even at full deceleration (q + q̇²/(2|q̈_m|) > q_M, and the mirror for q̇ < 0).
bool InContinuousIvs(const JointInfo& info, double q, double qd) {
  if (qd > 0 && BrakesTowardsMax(info)) return q + qd * qd / (2 * -info.lower[2]) > info.upper[0];
  if (qd < 0 && BrakesTowardsMin(info)) return q - qd * qd / (2 * info.upper[2]) < info.lower[0];
  return false;
}

// The boundary of that region towards `q_limit` from q̇ = 0 to `qd_edge` (the velocity
// limit), never beyond `q_other`: 121 points.
PhaseCurve IvsBoundary(double q_limit, double q_other, double decel, double qd_edge) {
  constexpr int kSegments = 120;
  const double direction = qd_edge > 0 ? 1.0 : -1.0;  // towards q_max or q_min
  PhaseCurve curve;
  for (int i = 0; i <= kSegments; ++i) {
    const double qd = qd_edge * i / kSegments;
    const double q = q_limit - direction * qd * qd / (2 * decel);
    curve.q.push_back(direction > 0 ? std::max(q, q_other) : std::min(q, q_other));
    curve.qd.push_back(qd);
  }
  return curve;
}

// The first state of a witness inside the region of the continuous braking bound.
std::optional<size_t> IvsEntry(const JointInfo& info, const WitnessReport& w) {
  const TraceColumn* q = w.Column("q_rad");
  const TraceColumn* qd = w.Column("qd_rad_per_s");
  for (size_t k = 0; q != nullptr && qd != nullptr && k < q->values.size(); ++k)
    if (std::isfinite(q->values[k]) && std::isfinite(qd->values[k]) &&
        InContinuousIvs(info, q->values[k], qd->values[k]))
      return k;
  return std::nullopt;
}

// ---- Outcomes ---------------------------------------------------------------------------

// The witness's motion in words, with times in seconds: consecutive steps of the same kind
// (full acceleration, full braking, speeding up, slowing down, constant velocity) as one
// phase, e.g. "speeds up at its full acceleration (2 rad/s²) for 0.75 s to 1.5 rad/s, then
// holds 1.5 rad/s for 0.2 s, then brakes at its full rate for 0.068 s from t = 0.95 s".
std::string MotionInWords(const reachability::JointWitness& w, double qdd_min, double qdd_max,
                          double dt) {
  enum Kind { kFullAccel, kFullBrake, kSpeedUp, kSlowDown, kHold };
  const auto kind_of = [&](size_t k) {
    const double v0 = w.states[k][1], v1 = w.controls[k];
    const double a = (v1 - v0) / dt;
    const double scale = std::max(std::fabs(qdd_min), std::fabs(qdd_max));
    // A step whose change of speed is below the nine digits printed (the witness keeps its
    // controls a hair inside [L, U]) is told as holding, not as a phase of its own.
    if (std::fabs(a) <= 1e-9 * scale ||
        std::fabs(v1 - v0) <= 1e-9 * std::max({1.0, std::fabs(v0), std::fabs(v1)}))
      return kHold;
    const bool speeding = std::fabs(v1) > std::fabs(v0);
    const bool full = a > 0 ? a >= qdd_max * (1 - 1e-6) : a <= qdd_min * (1 - 1e-6);
    if (speeding) return full ? kFullAccel : kSpeedUp;
    return full ? kFullBrake : kSlowDown;
  };
  struct Phase {
    Kind kind;
    size_t begin, end;  // steps [begin, end)
  };
  std::vector<Phase> phases;
  for (size_t k = 0; k < w.controls.size(); ++k) {
    const Kind kind = kind_of(k);
    if (!phases.empty() && phases.back().kind == kind) {
      phases.back().end = k + 1;
    } else {
      phases.push_back({kind, k, k + 1});
    }
  }
  // Times to 6 significant digits (k·δt would print 0.19000000000000003).
  const auto seconds = [&](size_t steps) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g s", static_cast<double>(steps) * dt);
    return std::string(text);
  };
  const auto Nine = [](double x) { return FormatNineDigits(x); };
  std::string out;
  constexpr size_t kShown = 6;
  for (size_t i = 0; i < phases.size() && i < kShown; ++i) {
    const Phase& p = phases[i];
    const double v_end = w.controls[p.end - 1];
    std::string text;
    switch (p.kind) {
      case kFullAccel:
        text = "speeds up at its full acceleration";
        break;
      case kFullBrake:
        text = "brakes at its full rate";
        break;
      case kSpeedUp:
        text = "speeds up";
        break;
      case kSlowDown:
        text = "slows down";
        break;
      case kHold:
        text = "holds " + Nine(v_end) + " rad/s";
        break;
    }
    text += " for " + seconds(p.end - p.begin);
    if (p.begin > 0) text += " from t = " + seconds(p.begin);
    if (p.kind != kHold) text += " to " + Nine(v_end) + " rad/s";
    out += (i == 0 ? "" : ", then ") + text;
  }
  if (phases.size() > kShown) out += ", … (" + std::to_string(phases.size()) + " phases in all)";
  const reachability::JointState& last = w.states.back();
  return out + "; at t = " + seconds(w.controls.size()) + " it is at q = " + Nine(last[0]) +
         " rad, q̇ = " + Nine(last[1]) + " rad/s";
}

std::string WitnessReason(const reachability::JointWitness& w, const WitnessReport& trace,
                          const reachability::JointSystem& system, double dt) {
  const ConflictRow& lower = *trace.Conflict("lower_bound");
  const ConflictRow& upper = *trace.Conflict("upper_bound");
  std::string reason;
  if (trace.initial_state_empty) {
    reason =
        "the initial state is already an inevitable-violation state: its admissible "
        "set is empty (" +
        lower.constraint + " needs u >= " + FormatNineDigits(w.intervals.back().lower) +
        " rad/s, " + upper.constraint +
        " allows u <= " + FormatNineDigits(w.intervals.back().upper) + " rad/s)";
  } else {
    reason = "after " + std::to_string(w.controls.size()) + " admissible steps (" + w.strategy +
             "): the joint " + MotionInWords(w, system.limit_lower[2], system.limit_upper[2], dt) +
             ", where " + lower.constraint + (lower.where.empty() ? "" : " (" + lower.where + ")") +
             " and " + upper.constraint + (upper.where.empty() ? "" : " (" + upper.where + ")") +
             " admit no common control: they cross by " + FormatNineDigits(w.crossing) + " rad/s";
  }
  // An overshoot means something only when the braking started from a moving state and
  // stopped; otherwise the note says why there is none (or why it is only a lower bound).
  const bool partial = !w.overshoot_note.empty();
  if (w.overshoot > 0.0)
    reason += "; braking at full rate from there, the joint passes its position limit by " +
              std::string(partial ? "at least " : "") + FormatNineDigits(w.overshoot) + " rad";
  if (partial && w.overshoot > 0.0) {
    reason += " (" + w.overshoot_note + ")";
  } else if (partial) {
    reason += "; no overshoot: " + w.overshoot_note;
  }
  return reason;
}

// A confirmed witness: the finding, the violation it leads to, and the reformulations of the
// crossing rows where one is known.
void ReportFalsified(const constraints::Case& loaded, const reachability::JointSystem& system,
                     const reachability::JointWitness& w, const AnalysisContext& context,
                     reachability::ProofCache* cache, JointAnalysis& out) {
  const constraints::ConstraintSet& set = loaded.constraints;
  AnalysisReport& rep = out.report;
  out.falsified = true;
  rep.verdict = Verdict::kIncompatible;
  rep.evidence = Evidence::kFalsified;
  rep.witness = JointWitnessTrace(set, system, w);
  rep.metrics.push_back({"witness_steps", static_cast<double>(w.controls.size())});
  rep.metrics.push_back({"crossing_rad_per_s", w.crossing});
  rep.metrics.push_back({"max_overshoot_rad", w.overshoot});
  rep.reason = WitnessReason(w, *rep.witness, system, loaded.control.dt);
  if (rep.phase_plane) rep.phase_plane->witness_ivs_entry = IvsEntry(*rep.joint, *rep.witness);
  const bool reformulable =
      (w.upper_row >= 0 && !ReformulationsOf(RowOf(set, w.upper_row).builtin).empty()) ||
      (w.lower_row >= 0 && !ReformulationsOf(RowOf(set, w.lower_row).builtin).empty());
  if (reformulable && context.options.analyse_reformulations &&
      !loaded.control_constraints.empty()) {
    RecommendBrakingBounds(loaded, system, context, cache, rep);
  } else {
    rep.recommendations.push_back("no reformulation is known for " +
                                  rep.witness->Conflict("lower_bound")->constraint + " against " +
                                  rep.witness->Conflict("upper_bound")->constraint +
                                  ": reformulate the constraints or guarantee an ASB");
  }
}

void ReportProved(const constraints::ConstraintSet& set, const reachability::JointSystem& system,
                  const reachability::InductionResult& ind, JointAnalysis& out) {
  AnalysisReport& rep = out.report;
  out.proved = true;
  rep.verdict = Verdict::kCertified;
  rep.evidence = Evidence::kProved;
  rep.metrics.push_back({"k", static_cast<double>(ind.k)});
  // The smallest admissible-interval width met while proving (sampled at box points: the
  // proved bound is the next metric).
  rep.metrics.push_back({"min_margin_sampled_rad_per_s", ind.step.min_width_sampled});
  rep.metrics.push_back({"min_margin_proved_lower_bound_rad_per_s", ind.step.min_margin_proved});
  rep.metrics.push_back({"proof_leaves", static_cast<double>(ind.step.leaves)});
  if (UsesBuiltin(set, system, "F_P'"))
    rep.metrics.push_back({"range_lost_rad", RangeLost(system)});
  rep.reason = "proved by " + std::to_string(ind.k) +
               "-induction over the joint's e-state limits: every admissible step from a state "
               "with a non-empty admissible set reaches one";
  long exact = ind.step.exact_leaves;
  for (const reachability::BnbOutcome& b : ind.base) exact += b.exact_leaves;
  if (exact > 0) {
    rep.metrics.push_back({"exact_leaves", static_cast<double>(exact)});
    rep.reason += " (" + std::to_string(exact) +
                  " of the proof's boxes decided in exact rational arithmetic, where the margin "
                  "is exactly 0)";
    rep.warnings.push_back(
        "proved with margin exactly 0: on some reachable states the admissible interval is a "
        "single point (or a bound is met with equality), so a double-precision controller can "
        "find the set empty by rounding; a braking bound computed with a deceleration slightly "
        "below the limit (e.g. 0.999999 |qdd_min|) leaves a margin, as F_P' does");
  }
}

// Neither proved nor falsified: why, and what is proved all the same.
void ReportUnproved(const reachability::InductionResult& ind, const reachability::BmcResult& bmc,
                    AnalysisReport& rep) {
  rep.verdict = Verdict::kInconclusive;
  rep.evidence = Evidence::kSampled;
  rep.reason = ind.reason;
  if (ind.status != InductionStatus::kBaseViolation && ind.bounded_steps >= 0) {
    // The base obligations cover every admissible control from the whole initial set: a
    // proved bound on how soon a violation can occur, whatever the verdict.
    rep.metrics.push_back({"bounded_check_steps", static_cast<double>(ind.bounded_steps)});
    rep.reason += "; proved for every admissible control: no state reachable within " +
                  std::to_string(ind.bounded_steps) + " steps has an empty admissible set";
  }
  rep.reason += "; no witness in " + bmc.description;
  if (ind.status == InductionStatus::kTight) {
    rep.metrics.push_back({"min_margin_rad_per_s", 0.0});
    rep.warnings.push_back(
        "the admissible interval shrinks to a single point (margin 0 within rounding): a "
        "double-precision controller can find it empty; add a slack to the position bound or "
        "use F_P'");
  }
}

// The base case's counterexample is a point (σ0, θ_0 … θ_{m−1}) where every hypothesis holds
// in interval arithmetic: its path is a witness once replayed.
std::optional<reachability::JointWitness> BaseCaseWitness(
    const constraints::ConstraintSet& set, const reachability::JointSystem& system,
    const reachability::JointInitialBox& initial, const reachability::BnbOutcome& f) {
  const reachability::JointState start = reachability::StartOfPoint(
      system, f.point, {initial.box[0].mid(), initial.box[1].mid(), initial.box[2].mid()});
  const auto v = std::min(f.point.size(), static_cast<size_t>(system.num_tracked()));
  const std::vector<double> thetas(f.point.begin() + static_cast<std::ptrdiff_t>(v), f.point.end());
  reachability::JointWitness w;
  if (!reachability::WitnessFromControlFractions(
          set, system, start, thetas,
          "found by the complete bounded check of the proof's base case (" +
              std::to_string(f.steps) + " steps, every admissible control)",
          &w))
    return std::nullopt;
  return w;
}

JointInfo InfoOf(const constraints::EStateSchema& schema, const reachability::JointSystem& system) {
  const constraints::JointParameters& lim = schema.joint_limits[static_cast<size_t>(system.joint)];
  JointInfo info;
  info.name = system.joint_name;
  info.dt = system.dt;
  info.lower = {lim.q_min, lim.qd_min, lim.qdd_min, lim.qddd_min};
  info.upper = {lim.q_max, lim.qd_max, lim.qdd_max, lim.qddd_max};
  return info;
}

// The phase plane of the report at q̈ = 0 on a 201 × 401 grid over the position and velocity
// limits, with the region of the continuous braking bound; none when either is unbounded or
// the time budget runs out while sampling it.
std::optional<PhasePlane> SamplePhasePlane(const constraints::ConstraintSet& set,
                                           const reachability::JointSystem& system,
                                           const JointInfo& info, const AnalysisContext& context) {
  constexpr int kPositions = 201, kVelocities = 401;
  for (size_t d = 0; d < 2; ++d)
    if (!std::isfinite(info.lower[d]) || !std::isfinite(info.upper[d]) ||
        !(info.lower[d] < info.upper[d]))
      return std::nullopt;
  reachability::JointRowEvaluator<double> rows(set, system);
  PhasePlane plane;
  const bool acceleration_ok = info.lower[2] <= 0.0 && 0.0 <= info.upper[2];
  for (int i = 0; i < kPositions; ++i) {
    if (context.expired()) return std::nullopt;  // a picture, not a result: left out
    const double q = i + 1 == kPositions
                         ? info.upper[0]
                         : info.lower[0] + (info.upper[0] - info.lower[0]) * i / (kPositions - 1);
    std::optional<std::pair<double, double>> range;
    for (int k = 0; k < kVelocities && acceleration_ok; ++k) {
      const double qd = k + 1 == kVelocities ? info.upper[1]
                                             : info.lower[1] + (info.upper[1] - info.lower[1]) * k /
                                                                   (kVelocities - 1);
      if (reachability::PointAdmissibleInterval(system, rows.Evaluate({q, qd, 0.0})).empty())
        continue;
      if (!range) range = std::pair{qd, qd};
      range->first = std::min(range->first, qd);
      range->second = std::max(range->second, qd);
    }
    plane.q.push_back(q);
    plane.qd_range.push_back(range);
  }
  if (BrakesTowardsMax(info) && info.upper[1] > 0)
    plane.ivs_towards_max =
        IvsBoundary(info.upper[0], info.lower[0], -info.lower[2], info.upper[1]);
  if (BrakesTowardsMin(info) && info.lower[1] < 0)
    plane.ivs_towards_min = IvsBoundary(info.lower[0], info.upper[0], info.upper[2], info.lower[1]);
  return plane;
}

// ---- The analysis behind the seam -------------------------------------------------------

class JointCompatibility final : public Analysis {
 public:
  AnalysisKind kind() const override { return AnalysisKind::kJointCompatibility; }

  RowClaims Claim(const constraints::Case& loaded) const override {
    const reachability::JointExtraction ex =
        reachability::ExtractJointSystems(loaded.constraints, loaded.schema);
    RowClaims claims;
    for (const reachability::JointSystem& s : ex.joints)
      claims.rows.insert(claims.rows.end(), s.rows.begin(), s.rows.end());
    for (const reachability::CoupledRow& c : ex.coupled)
      claims.declined.emplace_back(c.row, c.reason);
    return claims;
  }

  AnalysisOutcome Run(const constraints::Case& loaded,
                      const AnalysisContext& context) const override;

  VerifyOutcome Verify(const constraints::Case& loaded, const CertificateSection& section,
                       const std::string& file) const override;
};

AnalysisOutcome JointCompatibility::Run(const constraints::Case& loaded,
                                        const AnalysisContext& context) const {
  const reachability::JointExtraction ex =
      reachability::ExtractJointSystems(loaded.constraints, loaded.schema);
  // Joints with the same problem (equal limits and constraints) share proofs: one searches,
  // the others re-check its tree.
  reachability::ProofCache proof_cache;
  // Joints are independent problems: analysed on every core, reported in joint order. An
  // exception in a worker is rethrown here: it must not terminate the process from another
  // thread.
  std::vector<JointAnalysis> results(ex.joints.size());
  reachability::ParallelFor(ex.joints.size(), [&](size_t j) {
    const auto start = std::chrono::steady_clock::now();
    results[j] = AnalyzeJoint(loaded, ex.joints[j], context, &proof_cache);
    results[j].report.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  AnalysisOutcome outcome;
  std::vector<reachability::JointCertificate> proofs;
  for (size_t j = 0; j < ex.joints.size(); ++j) {
    const reachability::JointSystem& system = ex.joints[j];
    JointAnalysis& a = results[j];
    if (context.expired() && !a.proved && !a.falsified &&
        a.report.reason.rfind(kTimeBudgetExhausted, 0) != 0)
      a.report.reason = context.BudgetExhausted() + ": " + a.report.reason;
    if (a.proved && !system.rows.empty()) {
      if (auto proof = reachability::CertificateOf(system, a.induction))
        proofs.push_back(std::move(*proof));
      else
        a.report.warnings.push_back(
            "the proof tree was too large to keep: no certificate for this joint");
    }
    outcome.reports.push_back(std::move(a.report));
  }
  outcome.certificate.kind = kind();
  if (!proofs.empty()) outcome.certificate.body = reachability::FormatJointProofs(proofs);
  return outcome;
}

VerifyOutcome JointCompatibility::Verify(const constraints::Case& loaded,
                                         const CertificateSection& section,
                                         const std::string& file) const {
  VerifyOutcome out;
  const model::LoadResult<std::vector<reachability::JointCertificate>> parsed =
      reachability::ParseJointProofs(section.body, file, section.first_line);
  if (!parsed.ok()) {
    out.ok = false;
    out.error = parsed.diagnostics.Format();
    return out;
  }
  const auto checks =
      reachability::CheckCertificate(*parsed.value, loaded.constraints, loaded.schema,
                                     [&loaded](int joint) { return InitialBoxOf(loaded, joint); });
  std::vector<std::string> covered;
  for (const reachability::JointCertificateCheck& check : checks) {
    const std::string name = "  joint_compatibility(" + check.joint_name + "): ";
    if (check.ok) {
      out.lines.push_back(
          name + "proof re-checked (k = " + std::to_string(check.k) + ", " +
          std::to_string(check.leaves) + " leaves" +
          (check.exact_leaves > 0 ? " of which " + std::to_string(check.exact_leaves) +
                                        " decided again in exact arithmetic"
                                  : std::string()) +
          ", admissible-interval width >= " + FormatNineDigits(check.min_margin) + " rad/s)");
      covered.push_back(check.joint_name);
    } else {
      out.lines.push_back(name + "NOT re-proved: " + check.error);
      out.ok = false;
    }
  }
  const reachability::JointExtraction ex =
      reachability::ExtractJointSystems(loaded.constraints, loaded.schema);
  for (const reachability::JointSystem& s : ex.joints)
    if (!s.rows.empty() && std::find(covered.begin(), covered.end(), s.joint_name) == covered.end())
      out.missing.push_back("joint " + s.joint_name + " has no proof");
  return out;
}

}  // namespace

std::unique_ptr<Analysis> MakeJointCompatibilityAnalysis() {
  return std::make_unique<JointCompatibility>();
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

WitnessReport JointWitnessTrace(const constraints::ConstraintSet& set,
                                const reachability::JointSystem& system,
                                const reachability::JointWitness& w) {
  WitnessReport r;
  r.subject = system.joint_name;
  r.states = {{"q_rad", {}}, {"qd_rad_per_s", {}}, {"qdd_rad_per_s2", {}}};
  for (const auto& s : w.states)
    for (size_t d = 0; d < 3; ++d) r.states[d].values.push_back(s[d]);
  r.annotations = {{"admissible_lower_rad_per_s", {}}, {"admissible_upper_rad_per_s", {}}};
  for (const auto& ai : w.intervals) {
    r.annotations[0].values.push_back(ai.lower);
    r.annotations[1].values.push_back(ai.upper);
  }
  r.controls = {{"u_rad_per_s", w.controls}};
  r.conflict = {{"lower_bound", "", "", ""}, {"upper_bound", "", "", ""}};
  if (w.lower_row >= 0)
    r.conflict[0] = {"lower_bound", RowOf(set, w.lower_row).label, Where(RowOf(set, w.lower_row)),
                     ""};
  if (w.upper_row >= 0)
    r.conflict[1] = {"upper_bound", RowOf(set, w.upper_row).label, Where(RowOf(set, w.upper_row)),
                     ""};
  r.crossing = {"crossing_rad_per_s", w.crossing};
  r.strategy = w.strategy;
  r.confirmation = w.confirmation;
  r.best_effort = "brake at full rate within the velocity, acceleration and jerk limits";
  if (!w.overshoot_note.empty()) r.best_effort += " (" + w.overshoot_note + ")";
  r.best_effort_metrics = {{"max_overshoot_rad", w.overshoot},
                           {"steps", static_cast<double>(w.best_effort_steps)}};
  r.initial_state_empty = w.controls.empty();
  return r;
}

JointAnalysis AnalyzeJoint(const constraints::Case& loaded, const reachability::JointSystem& system,
                           const AnalysisContext& context, reachability::ProofCache* cache) {
  const constraints::ConstraintSet& set = loaded.constraints;
  const reachability::JointInitialBox initial = InitialBoxOf(loaded, system.joint);
  JointAnalysis out;
  AnalysisReport& rep = out.report;
  rep.kind = AnalysisKind::kJointCompatibility;
  rep.name = "joint_compatibility(" + system.joint_name + ")";
  rep.constraints = Labels(set, system);
  rep.joint = InfoOf(loaded.schema, system);
  if (!system.rows.empty() && context.expired()) {
    rep.verdict = Verdict::kInconclusive;
    rep.evidence = Evidence::kSampled;
    rep.reason = context.BudgetExhausted() + " before this joint was analysed";
    return out;
  }
  rep.phase_plane = SamplePhasePlane(set, system, *rep.joint, context);
  if (system.rows.empty()) {
    rep.verdict = Verdict::kCertified;
    rep.evidence = Evidence::kProved;
    rep.reason = "no control constraint bounds this joint";
    out.proved = true;
    return out;
  }
  // 1. Witness search first: a falsified set needs no proof attempt.
  if (context.progress) context.progress("joint " + system.joint_name + ": witness search");
  reachability::BmcOptions bo;
  bo.max_depth = context.options.bmc_depth > 0 ? context.options.bmc_depth
                                               : reachability::WitnessDepth(system);
  bo.deadline = context.deadline;
  const reachability::BmcResult bmc = reachability::SearchJointWitness(set, system, initial, bo);
  if (bmc.found) {
    ReportFalsified(loaded, system, bmc.witness, context, cache, out);
    return out;
  }
  if (context.expired()) {
    rep.verdict = Verdict::kInconclusive;
    rep.evidence = Evidence::kSampled;
    rep.reason = context.BudgetExhausted() + " in the witness search: no witness in " +
                 bmc.description + "; no proof attempted";
    return out;
  }
  // 2. k-induction, with the bounded check that follows an induction which does not prove.
  reachability::InductionOptions io = InductionOptionsOf(context, cache);
  if (context.progress) {
    io.progress = [name = system.joint_name, progress = context.progress](int k, int m,
                                                                          long boxes) {
      progress("joint " + name + ": " +
               (k > 0 ? "k-induction k=" + std::to_string(k) + " m=" : "bounded check m=") +
               std::to_string(m) + ", " + std::to_string(boxes) + " boxes");
    };
  }
  out.induction = reachability::ProveJointCompatibility(set, system, initial, io);
  const reachability::InductionResult& ind = out.induction;
  rep.metrics.push_back({"boxes", static_cast<double>(ind.total_boxes)});
  rep.metrics.push_back({"bmc_runs", static_cast<double>(bmc.runs)});
  if (ind.status == InductionStatus::kProved) {
    ReportProved(set, system, ind, out);
    return out;
  }
  ReportUnproved(ind, bmc, rep);
  if (ind.status == InductionStatus::kBaseViolation) {
    if (auto w = BaseCaseWitness(set, system, initial, ind.last_failure)) {
      ReportFalsified(loaded, system, *w, context, cache, out);
      return out;
    }
    rep.reason = ind.reason +
                 " (found by the proof's base case; its replay in double precision "
                 "did not confirm it, so it is not reported as a witness)";
  }
  return out;
}

}  // namespace ccert::analyzer
