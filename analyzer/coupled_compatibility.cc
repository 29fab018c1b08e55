#include "analyzer/coupled_compatibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analyzer/reformulation.h"
#include "constraints/robot_evaluator.h"
#include "model/diagnostics.h"
#include "reachability/coupled_search.h"
#include "reachability/joint_system.h"
#include "reachability/zero_control_proof.h"

namespace ccert::analyzer {
namespace {

using model::FormatNineDigits;

// Boxes per row of the zero-control proof: a row whose bound is ≥ 0 on the domain needs a few
// (F_O: 1; F_P: 1 thanks to exact interval bounds); one that is not fails at a point at once.
constexpr long kMaxLeavesPerRow = 4096;

// The caveat every proof of this analysis rests on (Prop. 2 assumes f_O on the reachable set).
constexpr const char* kValidityCaveat =
    "this proof holds on every e-state within the joint limits with d_AB >= 0 for every pair; "
    "that the reachable states stay there is the validity of the constraints (Def. 2): F_O "
    "keeps d_AB >= 0 only to first order (links rotate between samples): validity(obstacles) "
    "bounds how far below 0 the distance can fall, and there F_O admits no u = 0";

std::string Where(const constraints::RowInfo& info) {
  if (info.where.file.empty()) return "";
  return info.where.file + ":" + std::to_string(info.where.line);
}

std::vector<int> CoupledRows(const constraints::Case& loaded) {
  std::vector<int> rows;
  for (const reachability::CoupledRow& c :
       reachability::ExtractJointSystems(loaded.constraints, loaded.schema).coupled)
    rows.push_back(c.row);
  return rows;
}

std::vector<std::string> AllLabels(const constraints::ConstraintSet& set) {
  std::vector<std::string> out;
  for (const constraints::RowInfo& r : set.rows()) out.push_back(r.label);
  return out;
}

// The witness as a generic trace: per-joint state and control columns, the approached pair's
// distance and speeds and the margin beside the states, the conflicting subset.
WitnessReport TraceOf(const constraints::RobotEvaluator& e, const reachability::CoupledWitness& w) {
  const constraints::Case& loaded = e.loaded();
  const auto& names = loaded.schema.joint_names;
  WitnessReport r;
  r.subject = e.PairLabel(w.pair);
  r.subject_kind = "pair";
  for (const std::string& name : names) {
    r.states.push_back({"q_" + name + "_rad", {}});
    r.states.push_back({"qd_" + name + "_rad_per_s", {}});
    r.states.push_back({"qdd_" + name + "_rad_per_s2", {}});
    r.controls.push_back({"u_" + name + "_rad_per_s", {}});
  }
  for (const constraints::RobotState& s : w.states) {
    for (size_t j = 0; j < names.size(); ++j) {
      r.states[3 * j].values.push_back(s.q[j]);
      r.states[3 * j + 1].values.push_back(s.qd[j]);
      r.states[3 * j + 2].values.push_back(s.qdd[j]);
    }
  }
  for (const std::vector<double>& u : w.controls)
    for (size_t j = 0; j < names.size(); ++j) r.controls[j].values.push_back(u[j]);
  r.annotations = {{"distance_m", {}},
                   {"approach_speed_m_per_s", {}},
                   {"allowed_approach_speed_m_per_s", {}},
                   {"absorbable_speed_m_per_s", {}},
                   {"margin_rad_per_s", {}}};
  for (const reachability::ApproachSample& s : w.samples) {
    r.annotations[0].values.push_back(s.distance);
    r.annotations[1].values.push_back(s.approach_speed);
    r.annotations[2].values.push_back(s.allowed_speed);
    r.annotations[3].values.push_back(s.absorbable);
    r.annotations[4].values.push_back(s.margin);
  }
  const auto& infos = loaded.constraints.rows();
  for (const reachability::ConflictMember& m : w.exact.conflict) {
    const constraints::RowInfo& info = infos[static_cast<size_t>(m.index)];
    r.conflict.push_back({"member", info.label, Where(info), m.multiplier});
  }
  r.crossing = {"margin_rad_per_s", w.samples.back().margin};
  r.strategy = w.strategy;
  char margins[96];
  std::snprintf(margins, sizeof margins, "%g (1 + |b|)|%g", reachability::kWitnessRowMargin,
                reachability::kWitnessMinCrossing);
  const std::string text(margins);
  const size_t bar = text.find('|');
  r.confirmation = "replayed from the initial state in double precision: every control keeps " +
                   text.substr(0, bar) +
                   " inside every active row at every step; the final admissible set's "
                   "Chebyshev margin is below -" +
                   text.substr(bar + 1) +
                   " rad/s and it is empty in exact rational arithmetic (CGAL)";
  r.best_effort = "brake every joint at full rate (its acceleration limit) from the final state";
  r.best_effort_metrics = {{"min_distance_m", w.braking_min_distance},
                           {"steps", static_cast<double>(w.braking_steps)}};
  r.initial_state_empty = w.controls.empty();
  return r;
}

std::string Members(const WitnessReport& trace) {
  std::vector<std::string> names;
  for (const ConflictRow& c : trace.conflict) names.push_back(c.constraint);
  return model::JoinNames(names);
}

void ReportProved(const constraints::Case& loaded, const reachability::ZeroControlResult& proof,
                  AnalysisReport* rep) {
  rep->verdict = Verdict::kCertified;
  rep->evidence = Evidence::kProved;
  rep->metrics.push_back({"rows_checked", static_cast<double>(proof.rows.size())});
  rep->metrics.push_back({"proof_leaves", static_cast<double>(proof.leaves)});
  rep->reason = "proved by the witness control u = 0 (Prop. 2): every one of the " +
                std::to_string(loaded.constraints.num_rows()) + " control rows admits u = 0 on " +
                reachability::kZeroControlDomain + ", so the admissible set is never empty there";
  rep->warnings.push_back(kValidityCaveat);
}

void ReportFalsified(constraints::RobotEvaluator& e, const reachability::CoupledSearchResult& s,
                     const constraints::Case& loaded, AnalysisReport* rep) {
  const reachability::CoupledWitness& w = s.witness;
  rep->witness = TraceOf(e, w);
  const WitnessReport& trace = *rep->witness;
  const reachability::ApproachSample& last = w.samples.back();
  rep->evidence = Evidence::kFalsified;
  bool reformulable = false;
  for (const reachability::ConflictMember& m : w.exact.conflict)
    reformulable =
        reformulable ||
        !ReformulationsOf(loaded.constraints.rows()[static_cast<size_t>(m.index)].builtin).empty();
  rep->verdict = reformulable ? Verdict::kIncompatible : Verdict::kAsbRequired;
  rep->remedy = reformulable ? Remedy::kReformulation : Remedy::kNone;
  rep->metrics = {{"witness_steps", static_cast<double>(w.controls.size())},
                  {"margin_rad_per_s", last.margin},
                  {"distance_m", last.distance},
                  {"approach_speed_m_per_s", last.approach_speed},
                  {"allowed_approach_speed_m_per_s", last.allowed_speed},
                  {"absorbable_speed_m_per_s", last.absorbable},
                  {"braking_min_distance_m", w.braking_min_distance},
                  {"approach_runs", static_cast<double>(s.runs)}};
  rep->reason = "a path of " + std::to_string(w.controls.size()) +
                " admissible steps from the initial state (replayed) reaches an instant-safe "
                "e-state where " +
                Members(trace) + " admit no common control (exact, CGAL): " + trace.subject +
                " is " + FormatNineDigits(last.distance) + " m from the obstacle, approaching at " +
                FormatNineDigits(last.approach_speed) + " m/s where its obstacle row admits " +
                FormatNineDigits(last.allowed_speed) +
                " m/s, and one step of full deceleration absorbs only " +
                FormatNineDigits(last.absorbable) + " m/s";
  if (reformulable) {
    for (const reachability::ConflictMember& m : w.exact.conflict) {
      const std::string& builtin = loaded.constraints.rows()[static_cast<size_t>(m.index)].builtin;
      const std::vector<std::string>& to = ReformulationsOf(builtin);
      if (!to.empty())
        rep->recommendations.push_back("replace " + builtin + " by " + model::JoinNames(to) +
                                       " (a known reformulation) and check again");
    }
  } else if (loaded.asb.kind == constraints::AsbKind::kNone) {
    rep->recommendations.push_back(
        "no reformulation is known for " + Members(trace) +
        " (Prop. 5): the controller needs an Alternative Safe Behaviour that brakes before the "
        "obstacle row and the acceleration limits conflict (asb: max_deceleration or mixable)");
  } else {
    rep->recommendations.push_back(
        "no reformulation is known for " + Members(trace) + " (Prop. 5): the configured ASB (" +
        constraints::AsbKindName(loaded.asb.kind) +
        ") must take over before this state; ccert cannot verify it yet (see not checked), so "
        "the verdict stays asb_required");
  }
  e.Evaluate(w.states.back());  // the geometry of the final state, for its distance method
  if (!e.DistanceIsAnalytic(w.pair))
    rep->warnings.push_back("the distance of " + trace.subject +
                            " comes from FCL (not a closed form): not guaranteed to 1e-9 m");
}

// "q = [...] rad, qd = [...] rad/s" of a state, for a candidate without a path.
std::string StateText(const constraints::RobotState& s) {
  auto list = [](const std::vector<double>& v) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + FormatNineDigits(v[i]);
    return out + "]";
  };
  return "q = " + list(s.q) + " rad, qd = " + list(s.qd) + " rad/s, qdd = " + list(s.qdd) +
         " rad/s2";
}

void ReportUnproved(const constraints::Case& loaded, const reachability::ZeroControlResult& proof,
                    const reachability::CoupledSearchResult& s, const std::string& budget_exhausted,
                    AnalysisReport* rep) {
  rep->verdict = Verdict::kInconclusive;
  rep->evidence = Evidence::kSampled;
  rep->metrics = {{"approach_runs", static_cast<double>(s.runs)},
                  {"states_visited", static_cast<double>(s.states_visited)},
                  {"min_margin_seen_rad_per_s", s.min_margin_seen},
                  {"optimiser_evaluations", static_cast<double>(s.optimiser_evaluations)},
                  {"optimiser_min_margin_rad_per_s", s.optimiser_min_margin},
                  {"states_sampled", static_cast<double>(s.samples_kept)},
                  {"min_margin_sampled_rad_per_s", s.min_margin_sampled},
                  {"candidates", static_cast<double>(s.candidates)}};
  rep->reason = "not proved: " + proof.failure + "; no witness path in " + s.description;
  if (s.optimiser_candidate) {
    std::vector<std::string> names;
    for (int row : s.optimiser_conflict)
      names.push_back(loaded.constraints.rows()[static_cast<size_t>(row)].label);
    rep->reason += "; the NLopt search found an instant-safe state where " +
                   model::JoinNames(names) +
                   " admit no common control (exact): " + StateText(*s.optimiser_candidate) +
                   ", but no path from the initial state to it: a candidate, not a witness";
  }
  if (s.candidates > 0) {
    rep->reason += "; " + std::to_string(s.candidates) +
                   " sampled states have an empty admissible set (confirmed exactly) but no "
                   "path from the initial state to them was found: candidates, not witnesses";
  } else {
    rep->reason += "; no sampled state has an empty admissible set (evidence, not a proof)";
  }
  if (s.deadline_hit) rep->reason = budget_exhausted + ": " + rep->reason;
}

class CoupledCompatibility final : public Analysis {
 public:
  AnalysisKind kind() const override { return AnalysisKind::kCoupledCompatibility; }

  RowClaims Claim(const constraints::Case& loaded) const override {
    RowClaims claims;
    claims.rows = CoupledRows(loaded);
    return claims;
  }

  AnalysisOutcome Run(const constraints::Case& loaded,
                      const AnalysisContext& context) const override;

  VerifyOutcome Verify(const constraints::Case& loaded, const CertificateSection& section,
                       const std::string& file) const override;
};

AnalysisOutcome CoupledCompatibility::Run(const constraints::Case& loaded,
                                          const AnalysisContext& context) const {
  AnalysisOutcome outcome;
  outcome.certificate.kind = kind();
  if (CoupledRows(loaded).empty()) return outcome;
  AnalysisReport rep;
  rep.kind = kind();
  rep.name = "coupled_compatibility";
  rep.constraints = AllLabels(loaded.constraints);
  // 1. The witness control u = 0.
  if (context.progress) context.progress("coupled: witness control u = 0");
  const reachability::ZeroControlResult proof = reachability::ProveZeroControl(
      loaded.constraints, loaded.schema, kMaxLeavesPerRow, context.deadline);
  if (proof.deadline_hit || (!proof.proved && context.expired())) {
    rep.reason = context.BudgetExhausted() + ": not proved: " + proof.failure +
                 "; no falsification attempted";
    outcome.reports.push_back(std::move(rep));
    return outcome;
  }
  if (proof.proved) {
    ReportProved(loaded, proof, &rep);
    outcome.certificate.body = reachability::FormatZeroControlProof(loaded.constraints, proof);
    outcome.reports.push_back(std::move(rep));
    return outcome;
  }
  // 2. Falsification.
  if (loaded.schema.num_joints() > reachability::kMaxLpJoints) {
    rep.reason = "not proved: " + proof.failure +
                 "; no falsification: the coupled search "
                 "handles at most " +
                 std::to_string(reachability::kMaxLpJoints) + " joints, this case has " +
                 std::to_string(loaded.schema.num_joints());
    outcome.reports.push_back(std::move(rep));
    return outcome;
  }
  model::LoadResult<constraints::RobotEvaluator> evaluator =
      constraints::RobotEvaluator::Create(loaded);
  if (!evaluator.ok()) {
    rep.reason = "the collision scene could not be built: " + evaluator.diagnostics.Format();
    outcome.reports.push_back(std::move(rep));
    return outcome;
  }
  reachability::CoupledSearchOptions so;
  so.deadline = context.deadline;
  so.progress = context.progress;
  const reachability::CoupledSearchResult search =
      reachability::SearchCoupledWitness(&*evaluator.value, so);
  if (search.found) {
    ReportFalsified(*evaluator.value, search, loaded, &rep);
  } else {
    ReportUnproved(loaded, proof, search, context.BudgetExhausted(), &rep);
  }
  outcome.reports.push_back(std::move(rep));
  return outcome;
}

VerifyOutcome CoupledCompatibility::Verify(const constraints::Case& loaded,
                                           const CertificateSection& section,
                                           const std::string& file) const {
  VerifyOutcome out;
  if (CoupledRows(loaded).empty()) return out;
  if (section.body.empty()) {
    out.missing.push_back("the coupled constraint rows have no proof");
    return out;
  }
  const model::LoadResult<reachability::ZeroControlCheck> check =
      reachability::CheckZeroControlProof(section.body, file, section.first_line,
                                          loaded.constraints, loaded.schema);
  if (!check.ok()) {
    out.ok = false;
    out.error = check.diagnostics.Format();
    return out;
  }
  const std::string name = "  coupled_compatibility: ";
  if (check.value->ok) {
    out.lines.push_back(name + "proof re-checked (witness control u = 0 on " +
                        std::to_string(check.value->rows) + " rows, " +
                        std::to_string(check.value->leaves) + " leaves; " +
                        reachability::kZeroControlDomain + ")");
  } else {
    out.lines.push_back(name + "NOT re-proved: " + check.value->error);
    out.ok = false;
  }
  return out;
}

}  // namespace

std::unique_ptr<Analysis> MakeCoupledCompatibilityAnalysis() {
  return std::make_unique<CoupledCompatibility>();
}

}  // namespace ccert::analyzer
