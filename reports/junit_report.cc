#include "reports/junit_report.h"

#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "reports/internal/escape.h"
#include "reports/internal/report_view.h"

namespace ccert::reports {
namespace {

using internal::Array;
using internal::Find;
using internal::Json;
using internal::Number;
using internal::Short;
using internal::String;
using internal::Strings;

// XML-escaped `s` for a quoted attribute, or for character data when `attribute` is false.
std::string Xml(std::string_view s, bool attribute = true) {
  return internal::Escape(
      s, attribute ? internal::Escaping::kXmlAttribute : internal::Escaping::kXmlText);
}

std::string StateText(const Json* state) {
  if (state == nullptr) return "?";
  const auto v = [&](const char* key) {
    const std::optional<double> x = Number(*state, key);
    return x ? Short(*x) : std::string("?");
  };
  return "q = " + v("q_rad") + " rad, qd = " + v("qd_rad_per_s") +
         " rad/s, qdd = " + v("qdd_rad_per_s2") + " rad/s^2";
}

std::string Value(const Json* state, const std::string& key, const char* unit) {
  const std::optional<double> x = state ? Number(*state, key) : std::nullopt;
  return (x ? Short(*x) : std::string("?")) + " " + unit;
}

// The conflicting subset of a coupled witness as "A (where), B (where)".
std::string SubsetText(const Json& witness) {
  std::string s;
  for (const internal::SubsetMember& m : internal::ConflictingSubset(witness))
    s += (s.empty() ? "" : ", ") + m.constraint + (m.where.empty() ? "" : " (" + m.where + ")");
  return s;
}

// The witness of a coupled analysis: its conflicting subset, the pair and its geometry at the
// final state, every joint's final state, and the best effort.
void CoupledWitness(std::ostringstream& o, const Json& w) {
  const std::vector<internal::SubsetMember> subset = internal::ConflictingSubset(w);
  if (!subset.empty()) {
    o << "conflicting constraints (no common control at the final state):\n";
    for (const internal::SubsetMember& m : subset)
      o << "  " << m.constraint << (m.where.empty() ? "" : " (" + m.where + ")")
        << (m.multiplier.empty() ? "" : ", Farkas multiplier " + m.multiplier) << "\n";
  }
  if (const Json* c = Find(w, "crossing"))
    if (const std::optional<double> x = Number(*c, "margin_rad_per_s"))
      o << "  margin " << Short(*x) << " rad/s\n";
  o << "witness";
  if (const std::string pair = String(w, "pair"); !pair.empty()) o << " on pair " << pair;
  o << ": " << internal::CoupledSteps(w) << " steps\n";
  const Json& states = Array(w, "states");
  const Json* last = states.empty() ? Find(w, "final_state") : &states.back();
  o << "  final: distance " << Value(last, "distance_m", "m") << ", approach speed "
    << Value(last, "approach_speed_m_per_s", "m/s") << ", allowed approach speed "
    << Value(last, "allowed_approach_speed_m_per_s", "m/s") << ", absorbable speed "
    << Value(last, "absorbable_speed_m_per_s", "m/s") << "\n";
  for (const std::string& j : internal::CoupledJoints(w))
    o << "  " << j << ": q = " << Value(last, internal::JointPositionKey(j), "rad")
      << ", qd = " << Value(last, internal::JointVelocityKey(j), "rad/s")
      << ", qdd = " << Value(last, internal::JointAccelerationKey(j), "rad/s^2") << "\n";
  if (const Json* best = Find(w, "best_effort"))
    if (const std::optional<double> d = Number(*best, "min_distance_m"))
      o << "  braking from the final state, the pair's smallest distance is " << Short(*d)
        << " m\n";
}

// The plain-text body of a failure or error: what a CI log or test-report view shows.
std::string Body(const Json& a) {
  std::ostringstream o;
  o << String(a, "verdict", "unknown") << " (" << String(a, "evidence", "unknown evidence")
    << ")\n";
  if (const std::string reason = String(a, "reason"); !reason.empty()) o << reason << "\n";
  if (const Json* w = Find(a, "witness"); w != nullptr && internal::IsCoupled(a)) {
    CoupledWitness(o, *w);
  } else if (w != nullptr) {
    if (const Json* c = Find(*w, "crossing")) {
      o << "conflicting constraints:\n";
      for (const internal::CrossingBound& b : internal::CrossingBounds(*c))
        o << "  " << b.constraint << (b.where.empty() ? "" : " (" + b.where + ")") << ": " << b.side
          << " bound on u\n";
      if (const std::optional<double> x = Number(*c, "crossing_rad_per_s"))
        o << "  crossing by " << Short(*x) << " rad/s\n";
    }
    o << "witness";
    if (const std::string joint = String(*w, "joint"); !joint.empty()) o << " on " << joint;
    o << ": " << Array(*w, "controls_rad_per_s").size() << " steps\n"
      << "  initial: " << StateText(Find(*w, "initial_state")) << "\n"
      << "  final:   " << StateText(Find(*w, "final_state")) << "\n";
    if (const Json* best = Find(*w, "best_effort"))
      if (const std::optional<double> over = Number(*best, "max_overshoot_rad"))
        o << "  braking from the final state overshoots the position limit by " << Short(*over)
          << " rad\n";
  }
  const std::vector<std::string> recommendations = Strings(a, "recommendations");
  if (!recommendations.empty()) o << "recommendations:\n";
  for (const std::string& r : recommendations) o << "  - " << r << "\n";
  const std::vector<std::string> warnings = Strings(a, "warnings");
  if (!warnings.empty()) o << "warnings:\n";
  for (const std::string& w : warnings) o << "  - " << w << "\n";
  return o.str();
}

// The one-line message of a failure or error: the verdict and the reason; for a coupled witness
// also the pair, the steps and the conflicting subset (a test-report view often shows only it).
std::string Message(const Json& a, const std::string& verdict) {
  std::string m = verdict + ": " + String(a, "reason");
  const Json* w = Find(a, "witness");
  if (w == nullptr || !internal::IsCoupled(a)) return m;
  m += " (witness on pair " + String(*w, "pair", "?") + ": " +
       std::to_string(internal::CoupledSteps(*w)) + " steps";
  if (const std::string subset = SubsetText(*w); !subset.empty())
    m += "; conflicting subset: " + subset;
  return m + ")";
}

struct Counts {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  double time_s = 0.0;  // the sum of the testcases' times
};

// Seconds as JUnit writes them: fixed, three decimals ("0.042"); 0 for a missing, negative or
// non-finite time.
std::string Seconds(std::optional<double> s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s && *s > 0 && *s < 1e12 ? *s : 0.0);
  return text;
}

// ` file="F" line="L"` of a place in the case file (no line when unknown).
std::string FileLine(const internal::Location& at) {
  if (at.file.empty()) return "";
  return " file=\"" + Xml(at.file) + "\"" +
         (at.line > 0 ? " line=\"" + std::to_string(at.line) + "\"" : std::string());
}

// The <testcase> of analysis `a`, the `Counts::tests`-th (from 1) of the suite: at the line of
// its first conflicting row (a finding) or of its first constraint, timed by wall_time_s.
std::string Testcase(const Json& a, const std::string& case_name, const std::string& case_file,
                     Counts* counts) {
  ++counts->tests;
  const std::string verdict = String(a, "verdict", "unknown");
  const std::string name = String(a, "name", "analysis " + std::to_string(counts->tests));
  const std::optional<double> time = Number(a, "wall_time_s");
  counts->time_s += time && *time > 0 && *time < 1e12 ? *time : 0.0;
  std::string s = "    <testcase classname=\"" + Xml(case_name) + "\" name=\"" + Xml(name) + "\"" +
                  FileLine(internal::LocationOf(a, case_file)) + " time=\"" + Seconds(time) + "\"";
  const internal::VerdictGroup group = internal::GroupOf(verdict);
  if (group == internal::VerdictGroup::kCertified) {
    if (Strings(a, "warnings").empty()) return s + "/>\n";
    // A pass can still carry warnings (e.g. a tight bound); keep them visible.
    return s + ">\n      <system-out>" + Xml(Body(a), false) + "</system-out>\n    </testcase>\n";
  }
  // Findings fail; anything else not certified (inconclusive, unknown) is an error.
  const bool failure = group == internal::VerdictGroup::kFinding;
  const std::string element = failure ? "failure" : "error";
  (failure ? counts->failures : counts->errors) += 1;
  return s + ">\n      <" + element + " type=\"" + Xml(verdict) + "\" message=\"" +
         Xml(Message(a, verdict)) + "\">" + Xml(Body(a), false) + "</" + element +
         ">\n    </testcase>\n";
}

// The error testcase "not_analysed" listing the rows no analysis covered.
std::string NotAnalysedTestcase(const std::vector<std::string>& not_analysed,
                                const std::string& case_name, const std::string& case_file,
                                Counts* counts) {
  ++counts->tests;
  ++counts->errors;
  std::string body = "these constraint rows were not analysed:\n";
  for (const std::string& n : not_analysed) body += "  " + n + "\n";
  return "    <testcase classname=\"" + Xml(case_name) + "\" name=\"not_analysed\"" +
         FileLine({case_file, 0, 0}) +
         " time=\"0.000\">\n      <error type=\"not_analysed\" message=\"" +
         Xml(std::to_string(not_analysed.size()) +
             " constraint rows were not analysed, so the case cannot be certified") +
         "\">" + Xml(body, false) + "</error>\n    </testcase>\n";
}

// A skipped testcase for an analysis of DESIGN.md §3 that did not run (one entry of
// not_checked): visible in a test-report view as skipped, never a failure, so a certified case
// still passes. Named "not_checked: " and the entry up to its first ": ".
std::string NotCheckedTestcase(const std::string& entry, const std::string& case_name,
                               const std::string& case_file, Counts* counts) {
  ++counts->tests;
  ++counts->skipped;
  const std::string subject = entry.substr(0, entry.find(": "));
  return "    <testcase classname=\"" + Xml(case_name) + "\" name=\"" +
         Xml("not_checked: " + subject) + "\"" + FileLine({case_file, 0, 0}) +
         " time=\"0.000\">\n      <skipped message=\"" + Xml("not checked: " + entry) +
         "\"/>\n    </testcase>\n";
}

}  // namespace

std::string RenderJunitReport(std::string_view report_json) {
  const Json report = internal::ParseReport(report_json);
  const std::string case_name = String(report, "case", "unnamed");
  const std::string case_file = String(report, "case_file");
  Counts counts;
  std::string cases;
  for (const Json& a : Array(report, "analyses"))
    cases += Testcase(a, case_name, case_file, &counts);
  if (const std::vector<std::string> not_analysed = Strings(report, "not_analysed");
      !not_analysed.empty())
    cases += NotAnalysedTestcase(not_analysed, case_name, case_file, &counts);
  for (const std::string& n : Strings(report, "not_checked"))
    cases += NotCheckedTestcase(n, case_name, case_file, &counts);

  std::ostringstream o;
  const std::string totals = " tests=\"" + std::to_string(counts.tests) + "\" failures=\"" +
                             std::to_string(counts.failures) + "\" errors=\"" +
                             std::to_string(counts.errors) + "\" skipped=\"" +
                             std::to_string(counts.skipped) + "\"";
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"ccert\"" << totals << ">\n"
    << "  <testsuite name=\"" << Xml(case_name) << "\"" << totals << " time=\""
    << Seconds(counts.time_s) << "\">\n"
    << "    <properties>\n";
  for (const char* key : {"verdict", "reason", "case_file", "case_hash", "certificate",
                          "ccert_version", "run_id", "run_started_utc"})
    if (Find(report, key) != nullptr)
      o << "      <property name=\"" << key << "\" value=\"" << Xml(String(report, key))
        << "\"/>\n";
  o << "    </properties>\n" << cases << "  </testsuite>\n</testsuites>\n";
  return o.str();
}

}  // namespace ccert::reports
