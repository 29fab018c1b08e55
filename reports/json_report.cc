#include "reports/json_report.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace ccert::reports {
namespace {

using ordered_json = nlohmann::ordered_json;

// %.9g as a JSON number (non-finite values become strings, which JSON cannot hold as numbers).
ordered_json Number(double x) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : x < 0 ? "-inf" : "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return ordered_json::parse(buf);
}

// The shortest text that reads back to the same double (nlohmann's dump), for the values a
// user replays: witness states and controls must replay from the file exactly, not from a
// 9-digit rounding that can push a saturated control outside its bound.
ordered_json ExactNumber(double x) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : x < 0 ? "-inf" : "nan";
  return ordered_json(x);
}

ordered_json State(const std::array<double, 3>& s) {
  ordered_json j = ordered_json::object();
  j["q_rad"] = ExactNumber(s[0]);
  j["qd_rad_per_s"] = ExactNumber(s[1]);
  j["qdd_rad_per_s2"] = ExactNumber(s[2]);
  return j;
}

ordered_json Witness(const analyzer::WitnessReport& w) {
  ordered_json j = ordered_json::object();
  j["joint"] = w.joint;
  j["initial_state"] = State(w.states.front());
  j["initial_state_is_ivs"] = w.initial_state_empty;
  ordered_json controls = ordered_json::array();
  for (double u : w.controls) controls.push_back(ExactNumber(u));
  j["controls_rad_per_s"] = controls;
  ordered_json states = ordered_json::array();
  for (size_t k = 0; k < w.states.size(); ++k) {
    ordered_json s = State(w.states[k]);
    s["admissible_lower_rad_per_s"] = ExactNumber(w.intervals[k].first);
    s["admissible_upper_rad_per_s"] = ExactNumber(w.intervals[k].second);
    states.push_back(s);
  }
  j["states"] = states;
  j["final_state"] = State(w.states.back());
  ordered_json crossing = ordered_json::object();
  crossing["lower_bound_constraint"] = w.lower_constraint;
  crossing["lower_bound_where"] = w.lower_where;
  crossing["upper_bound_constraint"] = w.upper_constraint;
  crossing["upper_bound_where"] = w.upper_where;
  crossing["crossing_rad_per_s"] = Number(w.crossing);
  j["crossing"] = crossing;
  j["strategy"] = w.strategy;
  ordered_json best = ordered_json::object();
  best["description"] = "brake at full rate within the velocity, acceleration and jerk limits";
  best["max_overshoot_rad"] = Number(w.overshoot);
  best["steps"] = w.best_effort_steps;
  j["best_effort"] = best;
  j["replayed"] = true;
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
  return j;
}

}  // namespace

std::string FormatJsonReport(const analyzer::CheckReport& report) {
  ordered_json j = ordered_json::object();
  j["ccert_report"] = 1;
  j["case"] = report.case_name;
  j["case_file"] = report.case_file;
  j["case_hash"] = report.case_hash;
  j["verdict"] = analyzer::VerdictName(report.verdict);
  j["reason"] = report.reason;
  ordered_json analyses = ordered_json::array();
  for (const analyzer::AnalysisReport& a : report.analyses) {
    ordered_json x = ordered_json::object();
    x["kind"] = a.kind;
    x["name"] = a.name;
    x["verdict"] = analyzer::VerdictName(a.verdict);
    x["evidence"] = analyzer::EvidenceName(a.evidence);
    x["reason"] = a.reason;
    x["constraints"] = a.constraints;
    ordered_json metrics = ordered_json::object();
    for (const analyzer::Metric& m : a.metrics) metrics[m.key] = Number(m.value);
    x["metrics"] = metrics;
    if (a.witness) x["witness"] = Witness(*a.witness);
    x["warnings"] = a.warnings;
    x["recommendations"] = a.recommendations;
    if (a.joint) x["joint"] = Joint(*a.joint);
    if (a.phase_plane) x["phase_plane"] = Plane(*a.phase_plane);
    analyses.push_back(x);
  }
  j["analyses"] = analyses;
  j["not_analysed"] = report.not_analysed;
  if (!report.certificate_file.empty()) j["certificate"] = report.certificate_file;
  return j.dump(2) + "\n";
}

int RunCheckCommand(analyzer::CheckOptions options, std::ostream& out, std::ostream& err,
                    const std::vector<ReportFormat>& formats) {
  options.write_report = [formats](const analyzer::CheckReport& report, const std::string& dir,
                                   std::string* error) {
    return WriteReports(report, dir, formats, error);
  };
  return analyzer::RunCheck(options, out, err);
}

}  // namespace ccert::reports
