#include "reports/json_report.h"

#include <cmath>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "reports/internal/report_view.h"

namespace ccert::reports {
namespace {

using ordered_json = nlohmann::ordered_json;

// %.9g as a JSON number (non-finite values become strings, which JSON cannot hold as numbers).
ordered_json Number(double x) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : x < 0 ? "-inf" : "nan";
  return ordered_json::parse(internal::Short(x));
}

// The shortest text that reads back to the same double (nlohmann's dump), for the values a
// user replays: witness states and controls must replay from the file exactly, not from a
// 9-digit rounding that can push a saturated control outside its bound.
ordered_json ExactNumber(double x) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : x < 0 ? "-inf" : "nan";
  return ordered_json(x);
}

// The state columns of a trace at instant k, as an object.
ordered_json StateAt(const std::vector<analyzer::TraceColumn>& columns, size_t k) {
  ordered_json j = ordered_json::object();
  for (const analyzer::TraceColumn& c : columns) j[c.key] = ExactNumber(c.values[k]);
  return j;
}

// A control column "u_<rest>" is written as the array "controls_<rest>".
std::string ControlsKey(const std::string& key) {
  return "controls" + (key.rfind("u_", 0) == 0 ? key.substr(1) : "_" + key);
}

ordered_json Witness(const analyzer::WitnessReport& w) {
  ordered_json j = ordered_json::object();
  const size_t n = w.num_states();
  j[w.subject_kind] = w.subject;
  j["initial_state"] = StateAt(w.states, 0);
  j["initial_state_is_ivs"] = w.initial_state_empty;
  for (const analyzer::TraceColumn& c : w.controls) {
    ordered_json values = ordered_json::array();
    for (double u : c.values) values.push_back(ExactNumber(u));
    j[ControlsKey(c.key)] = values;
  }
  ordered_json states = ordered_json::array();
  for (size_t k = 0; k < n; ++k) {
    ordered_json s = StateAt(w.states, k);
    for (const analyzer::TraceColumn& c : w.annotations) s[c.key] = ExactNumber(c.values[k]);
    states.push_back(s);
  }
  j["states"] = states;
  j["final_state"] = StateAt(w.states, n - 1);
  ordered_json crossing = ordered_json::object();
  ordered_json subset = ordered_json::array();
  for (const analyzer::ConflictRow& r : w.conflict) {
    if (r.role == "member") {
      ordered_json m = ordered_json::object();
      m["constraint"] = r.constraint;
      m["where"] = r.where;
      m["farkas_multiplier"] = r.multiplier;
      subset.push_back(m);
      continue;
    }
    crossing[r.role + "_constraint"] = r.constraint;
    crossing[r.role + "_where"] = r.where;
  }
  crossing[w.crossing.key] = Number(w.crossing.value);
  j["crossing"] = crossing;
  if (!subset.empty()) j["conflicting_subset"] = subset;
  j["strategy"] = w.strategy;
  ordered_json best = ordered_json::object();
  best["description"] = w.best_effort;
  for (const analyzer::Metric& m : w.best_effort_metrics) best[m.key] = Number(m.value);
  j["best_effort"] = best;
  j["replayed"] = true;
  if (!w.confirmation.empty()) j["confirmation"] = w.confirmation;
  return j;
}

// A limit: null when the case gives none (±∞).
ordered_json Limit(double x) { return std::isfinite(x) ? Number(x) : ordered_json(nullptr); }

ordered_json Joint(const analyzer::JointInfo& info) {
  ordered_json j = ordered_json::object();
  j["name"] = info.name;
  j["dt_s"] = Number(info.dt);
  ordered_json limits = ordered_json::object();
  static constexpr const char* kUnits[4] = {"rad", "rad_per_s", "rad_per_s2", "rad_per_s3"};
  static constexpr const char* kNames[4] = {"q", "qd", "qdd", "qddd"};
  for (size_t d = 0; d < 4; ++d) {
    limits[std::string(kNames[d]) + "_min_" + kUnits[d]] = Limit(info.lower[d]);
    limits[std::string(kNames[d]) + "_max_" + kUnits[d]] = Limit(info.upper[d]);
  }
  j["limits"] = limits;
  return j;
}

ordered_json Plane(const analyzer::PhasePlane& plane) {
  ordered_json j = ordered_json::object();
  j["evidence"] = "sampled";
  j["qdd_rad_per_s2"] = Number(plane.qdd);
  ordered_json q = ordered_json::array(), lower = ordered_json::array(),
               upper = ordered_json::array();
  for (size_t i = 0; i < plane.q.size(); ++i) {
    q.push_back(Number(plane.q[i]));
    const auto& range = plane.qd_range[i];
    lower.push_back(range ? Number(range->first) : ordered_json(nullptr));
    upper.push_back(range ? Number(range->second) : ordered_json(nullptr));
  }
  j["q_rad"] = q;
  j["qd_lower_rad_per_s"] = lower;
  j["qd_upper_rad_per_s"] = upper;
  for (const auto& [key, curve] : {std::pair{"ivs_towards_max", &plane.ivs_towards_max},
                                   std::pair{"ivs_towards_min", &plane.ivs_towards_min}}) {
    if (!*curve) continue;
    ordered_json c = ordered_json::object(), cq = ordered_json::array(),
                 cqd = ordered_json::array();
    for (double x : (*curve)->q) cq.push_back(ExactNumber(x));
    for (double x : (*curve)->qd) cqd.push_back(ExactNumber(x));
    c["q_rad"] = cq;
    c["qd_rad_per_s"] = cqd;
    j[key] = c;
  }
  if (plane.witness_ivs_entry) j["witness_ivs_entry_step"] = *plane.witness_ivs_entry;
  return j;
}

// The validity analysis' entries: numbers keyed with their unit.
ordered_json Validity(const std::vector<analyzer::ValidityEntry>& entries) {
  ordered_json out = ordered_json::array();
  for (const analyzer::ValidityEntry& e : entries) {
    ordered_json j = ordered_json::object();
    const std::string u = "_" + e.unit;
    j["estate_constraint"] = e.estate_constraint;
    j["quantity"] = e.quantity;
    j["execution"] = e.execution;
    j["status"] = e.status;
    j["evidence"] = analyzer::EvidenceName(e.evidence);
    j["limit" + u] = Number(e.limit);
    j["allowed_violation" + u] = Number(e.allowed);
    j["resolution" + u] = Number(e.resolution);
    j["violation_bound" + u] = Number(e.bound);
    j["one_period_violation_bound" + u] = Number(e.one_period_bound);
    j["attained_violation" + u] = Number(e.attained);
    if (!e.state.empty()) {
      ordered_json at = ordered_json::object();
      at["q_rad"] = ExactNumber(e.state[0]);
      at["qd_rad_per_s"] = ExactNumber(e.state[1]);
      at["qdd_rad_per_s2"] = ExactNumber(e.state[2]);
      at["u_rad_per_s"] = ExactNumber(e.control);
      at["time_s"] = Number(e.time_s);
      j["attained_at"] = at;
    }
    j["protected_by"] = e.protected_by;
    if (!e.motion_time_s.empty()) {
      ordered_json motion = ordered_json::object(), t = ordered_json::array(),
                   v = ordered_json::array();
      for (double x : e.motion_time_s) t.push_back(Number(x));
      for (double x : e.motion_value) v.push_back(Number(x));
      motion["time_s"] = t;
      motion["value" + u] = v;
      j["in_period_motion"] = motion;
    }
    if (!e.note.empty()) j["note"] = e.note;
    out.push_back(j);
  }
  return out;
}

}  // namespace

std::string FormatJsonReport(const analyzer::CheckReport& report) {
  ordered_json j = ordered_json::object();
  j["ccert_report"] = 1;
  j["case"] = report.case_name;
  j["case_file"] = report.case_file;
  j["case_hash"] = report.case_hash;
  if (!report.run_id.empty()) {
    j["ccert_version"] = report.ccert_version;
    j["run_id"] = report.run_id;
    j["run_started_utc"] = report.run_started_utc;
  }
  j["verdict"] = analyzer::VerdictName(report.verdict);
  j["reason"] = report.reason;
  ordered_json analyses = ordered_json::array();
  for (const analyzer::AnalysisReport& a : report.analyses) {
    ordered_json x = ordered_json::object();
    x["kind"] = analyzer::AnalysisKindName(a.kind);
    x["name"] = a.name;
    x["verdict"] = analyzer::VerdictName(a.verdict);
    x["evidence"] = analyzer::EvidenceName(a.evidence);
    x["reason"] = a.reason;
    x["constraints"] = a.constraints;
    if (!a.where.empty()) x["where"] = a.where;
    ordered_json metrics = ordered_json::object();
    for (const analyzer::Metric& m : a.metrics) metrics[m.key] = Number(m.value);
    x["metrics"] = metrics;
    if (a.witness) x["witness"] = Witness(*a.witness);
    x["warnings"] = a.warnings;
    x["recommendations"] = a.recommendations;
    if (a.joint) x["joint"] = Joint(*a.joint);
    if (a.phase_plane) x["phase_plane"] = Plane(*a.phase_plane);
    if (!a.validity.empty()) x["validity"] = Validity(a.validity);
    if (a.wall_time_s) x["wall_time_s"] = Number(*a.wall_time_s);
    analyses.push_back(x);
  }
  j["analyses"] = analyses;
  j["not_analysed"] = report.not_analysed;
  j["not_checked"] = report.not_checked;
  if (!report.certificate_file.empty()) j["certificate"] = report.certificate_file;
  return j.dump(2) + "\n";
}

}  // namespace ccert::reports
