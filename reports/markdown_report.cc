#include "reports/markdown_report.h"

#include <algorithm>
#include <array>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "reports/csv_traces.h"
#include "reports/internal/analysis_groups.h"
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

std::string Text(std::string_view s) { return internal::Escape(s, internal::Escaping::kMarkdown); }
std::string Code(std::string_view s) { return internal::MarkdownCode(s); }

bool IsFindingVerdict(const std::string& v) {
  return internal::GroupOf(v) == internal::VerdictGroup::kFinding;
}
bool IsCertifiedVerdict(const std::string& v) {
  return internal::GroupOf(v) == internal::VerdictGroup::kCertified;
}

const char* Mark(const std::string& verdict) {
  if (IsCertifiedVerdict(verdict)) return "✅";
  if (IsFindingVerdict(verdict)) return "❌";
  return "⚠️";
}

// The answer to "can I deploy?" for each overall verdict. A certified verdict covers only the
// analyses that ran: WriteNotChecked says, right below, what it does not cover.
constexpr std::pair<std::string_view, const char*> kHeadlines[] = {
    {"certified", "✅ Certified compatible."},
    {"certified_with_asb",
     "✅ Certified compatible with the configured ASB: the analyses verified the alternative "
     "safe behaviour."},
    {"incompatible",
     "❌ Do not deploy: incompatible. The controller can reach a state with no admissible "
     "control; a known reformulation removes the conflict."},
    {"asb_required",
     "❌ Do not deploy without an ASB: asb_required. The constraints cannot be shown "
     "compatible and no reformulation is known; configure and verify an alternative safe "
     "behaviour."},
    {"invalid",
     "❌ Do not deploy: invalid. A constraint does not keep the robot within its limits "
     "between control steps."},
    {"inconclusive",
     "⚠️ Do not deploy yet: inconclusive. Nothing was found, but compatibility is not "
     "proved."},
};

std::string Headline(const std::string& verdict) {
  for (const auto& [name, headline] : kHeadlines)
    if (name == verdict) return headline;
  return "⚠️ Do not deploy: unknown verdict " + Code(verdict) + ".";
}

// The metric a reader looks at first; the others are listed under the analysis.
std::string KeyMetric(const Json& analysis) {
  static constexpr std::array kPreferred = {
      "max_overshoot_rad",
      "crossing_rad_per_s",
      "min_margin_proved_lower_bound_rad_per_s",
      "min_margin_rad_per_s",
      "min_margin_sampled_rad_per_s",
      "margin_rad_per_s",             // coupled analyses: the Chebyshev margin at the witness's end
      "required_joint_envelope_rad",  // validity: the e_j proved sufficient
  };
  const Json* metrics = Find(analysis, "metrics");
  if (metrics == nullptr) return "—";
  for (const char* key : kPreferred)
    if (const std::optional<double> v = Number(*metrics, key)) return Code(key) + " = " + Short(*v);
  return "—";
}

std::string Interval(const Json& state) {
  const std::optional<double> lo = Number(state, "admissible_lower_rad_per_s");
  const std::optional<double> hi = Number(state, "admissible_upper_rad_per_s");
  if (!lo || !hi) return "";
  // Appended piecewise: `"[" + std::string` trips GCC 12's false -Wrestrict at -O3.
  std::string text = "[";
  text += Short(*lo) + ", " + Short(*hi) + "]";
  if (*lo > *hi) text += " (empty)";
  return text;
}

std::string StateCell(const Json& state, std::string_view key) {
  const std::optional<double> v = Number(state, key);
  return v ? Short(*v) : "";
}

void WriteStateRow(std::ostringstream& o, const std::string& label, const Json& state) {
  o << "| " << label << " | " << StateCell(state, "q_rad") << " | "
    << StateCell(state, "qd_rad_per_s") << " | " << StateCell(state, "qdd_rad_per_s2") << " | "
    << Interval(state) << " |\n";
}

void WriteConflict(std::ostringstream& o, const Json& crossing) {
  std::string items;
  for (const internal::CrossingBound& b : internal::CrossingBounds(crossing))
    items += "- " + Code(b.constraint) + (b.where.empty() ? "" : " at " + Code(b.where)) +
             ": sets the " + b.side + " bound on u\n";
  if (items.empty()) return;
  o << "**Conflicting constraints** (they admit no common control at the final state of the "
       "witness):\n\n"
    << items << "\n";
}

// `csv_note`: what follows the CSV's name (e.g. that a group of joints shares it), or "".
void WriteWitness(std::ostringstream& o, const Json& w, const std::string& csv_name,
                  const std::string& csv_note) {
  const std::string joint = String(w, "joint");
  const size_t steps = Array(w, "controls_rad_per_s").size();
  o << "**Witness**";
  if (internal::Bool(w, "replayed").value_or(false)) o << " (replayed)";
  if (!joint.empty()) o << " on joint " << Code(joint);
  o << ": " << steps << " admissible steps";
  const std::string strategy = String(w, "strategy");
  if (!strategy.empty()) o << " (" << Text(strategy) << ")";
  o << ".\n\n";
  if (const std::string how = String(w, "confirmation"); !how.empty())
    o << "Confirmed: " << Text(how) << ".\n\n";

  const Json& states = Array(w, "states");
  const Json* initial = states.empty() ? Find(w, "initial_state") : &states.front();
  const Json* final_state = states.empty() ? Find(w, "final_state") : &states.back();
  if (initial != nullptr || final_state != nullptr) {
    o << "| state | q [rad] | q̇ [rad/s] | q̈ [rad/s²] | admissible u [rad/s] |\n"
         "|---|---|---|---|---|\n";
    if (initial != nullptr) WriteStateRow(o, "initial (step 0)", *initial);
    if (final_state != nullptr)
      WriteStateRow(o, "final (step " + std::to_string(steps) + ")", *final_state);
    o << "\n";
  }
  if (internal::Bool(w, "initial_state_is_ivs").value_or(false))
    o << "- The initial state already has an empty admissible set.\n";
  if (const Json* crossing = Find(w, "crossing"))
    if (const std::optional<double> c = Number(*crossing, "crossing_rad_per_s"))
      o << "- Crossing: the lower bound on u exceeds the upper bound by " << Short(*c)
        << " rad/s.\n";
  if (const Json* best = Find(w, "best_effort")) {
    if (const std::optional<double> over = Number(*best, "max_overshoot_rad")) {
      o << "- Overshoot: braking from the final state";
      if (const std::string how = String(*best, "description"); !how.empty())
        o << " (" << Text(how) << ")";
      o << ", the joint passes its position limit by " << Short(*over) << " rad";
      if (const std::optional<double> n = Number(*best, "steps"))
        o << " (" << Short(*n) << " steps)";
      o << ".\n";
    }
  }
  if (!csv_name.empty()) o << "- Every step: " << Code(csv_name) << csv_note << ".\n";
  o << "\n";
}

// A number of a coupled state with its unit, or "?" when absent.
std::string Quantity(const Json& state, std::string_view key, std::string_view unit) {
  const std::optional<double> v = Number(state, key);
  return (v ? Short(*v) : std::string("?")) + " " + std::string(unit);
}

// The witness of a coupled analysis: the pair, the steps, the geometry at the final state, the
// conflicting subset with its Farkas multipliers, and every joint's final state.
void WriteCoupledWitness(std::ostringstream& o, const Json& w, const std::string& csv_name) {
  const std::string pair = String(w, "pair");
  const size_t steps = internal::CoupledSteps(w);
  o << "**Witness**";
  if (internal::Bool(w, "replayed").value_or(false)) o << " (replayed)";
  if (!pair.empty()) o << " on pair " << Code(pair);
  o << ": " << steps << " admissible steps";
  const std::string strategy = String(w, "strategy");
  if (!strategy.empty()) o << " (" << Text(strategy) << ")";
  o << ".\n\n";

  const Json& states = Array(w, "states");
  const Json* final_state = states.empty() ? Find(w, "final_state") : &states.back();
  if (final_state != nullptr) {
    o << "At the final state (step " << steps << "): distance "
      << Quantity(*final_state, "distance_m", "m") << " · approach speed "
      << Quantity(*final_state, "approach_speed_m_per_s", "m/s") << " · allowed approach speed "
      << Quantity(*final_state, "allowed_approach_speed_m_per_s", "m/s")
      << " · absorbable in one step " << Quantity(*final_state, "absorbable_speed_m_per_s", "m/s");
    if (const std::optional<double> margin = Number(*final_state, "margin_rad_per_s"))
      o << " · margin " << Short(*margin) << " rad/s" << (*margin < 0 ? " (empty)" : "");
    o << ".\n\n";
  }

  const std::vector<internal::SubsetMember> subset = internal::ConflictingSubset(w);
  if (!subset.empty()) {
    o << "**Conflicting constraints** (these constraints admit no common control at the final "
         "state of the witness):\n\n";
    for (const internal::SubsetMember& m : subset) {
      o << "- " << Code(m.constraint);
      if (!m.where.empty()) o << " at " << Code(m.where);
      if (!m.multiplier.empty()) o << ", Farkas multiplier " << Code(m.multiplier);
      o << "\n";
    }
    o << "\n";
  }

  const std::vector<std::string> joints = internal::CoupledJoints(w);
  if (final_state != nullptr && !joints.empty()) {
    o << "| final state (step " << steps << ") | q [rad] | q̇ [rad/s] | q̈ [rad/s²] |\n"
      << "|---|---|---|---|\n";
    for (const std::string& j : joints)
      o << "| " << Code(j) << " | " << StateCell(*final_state, internal::JointPositionKey(j))
        << " | " << StateCell(*final_state, internal::JointVelocityKey(j)) << " | "
        << StateCell(*final_state, internal::JointAccelerationKey(j)) << " |\n";
    o << "\n";
  }

  if (internal::Bool(w, "initial_state_is_ivs").value_or(false))
    o << "- The initial state already has an empty admissible set.\n";
  if (const Json* best = Find(w, "best_effort")) {
    if (const std::optional<double> d = Number(*best, "min_distance_m")) {
      o << "- Best effort from the final state";
      if (const std::string how = String(*best, "description"); !how.empty())
        o << " (" << Text(how) << ")";
      o << ": the smallest distance of the pair is " << Short(*d) << " m";
      if (const std::optional<double> n = Number(*best, "steps"))
        o << " (" << Short(*n) << " steps)";
      o << (*d < 0 ? "; below 0 the link and the obstacle overlap" : "") << ".\n";
    }
  }
  if (!csv_name.empty()) o << "- Every step: " << Code(csv_name) << ".\n";
  o << "\n";
}

void WriteJoint(std::ostringstream& o, const Json& joint) {
  struct Row {
    const char* symbol;
    const char* lo;
    const char* hi;
    const char* unit;
  };
  static constexpr std::array kRows = {
      Row{"q", "q_min_rad", "q_max_rad", "rad"},
      Row{"q̇", "qd_min_rad_per_s", "qd_max_rad_per_s", "rad/s"},
      Row{"q̈", "qdd_min_rad_per_s2", "qdd_max_rad_per_s2", "rad/s²"},
      Row{"q⃛", "qddd_min_rad_per_s3", "qddd_max_rad_per_s3", "rad/s³"},
  };
  std::vector<std::string> parts;
  if (const std::optional<double> dt = Number(joint, "dt_s"))
    parts.push_back("δt " + Short(*dt) + " s");
  if (const Json* limits = Find(joint, "limits")) {
    for (const Row& r : kRows) {
      const std::optional<double> lo = Number(*limits, r.lo), hi = Number(*limits, r.hi);
      if (!lo && !hi) continue;
      parts.push_back(std::string(r.symbol) + " ∈ [" + (lo ? Short(*lo) : "−∞") + ", " +
                      (hi ? Short(*hi) : "∞") + "] " + r.unit);
    }
  }
  if (parts.empty()) return;
  o << "**Joint**";
  const std::string name = String(joint, "name");
  if (!name.empty()) o << " " << Code(name);
  o << ": ";
  for (size_t i = 0; i < parts.size(); ++i) o << (i ? " · " : "") << parts[i];
  o << ".\n\n";
}

void WriteList(std::ostringstream& o, const char* title, const std::vector<std::string>& items,
               bool numbered) {
  if (items.empty()) return;
  o << "**" << title << "**\n\n";
  for (size_t i = 0; i < items.size(); ++i)
    o << (numbered ? std::to_string(i + 1) + ". " : std::string("- ")) << Text(items[i]) << "\n";
  o << "\n";
}

void WriteMetrics(std::ostringstream& o, const Json& analysis) {
  const Json* metrics = Find(analysis, "metrics");
  if (metrics == nullptr || !metrics->is_object() || metrics->empty()) return;
  o << "**Metrics**: ";
  bool first = true;
  for (auto it = metrics->begin(); it != metrics->end(); ++it) {
    const std::optional<double> v = internal::NumberOf(it.value());
    if (!v) continue;
    o << (first ? "" : " · ") << Code(it.key()) << " = " << Short(*v);
    first = false;
  }
  o << "\n\n";
}

std::string UnitText(const std::string& quantity) {
  if (quantity == "distance") return "m";
  if (quantity == "velocity") return "rad/s";
  if (quantity == "acceleration") return "rad/s²";
  if (quantity == "jerk") return "rad/s³";
  return "rad";
}

// The validity analysis' entries: per e-state limit side, how far a period can pass it.
void WriteValidity(std::ostringstream& o, const Json& a) {
  const Json& entries = Array(a, "validity");
  if (entries.empty()) return;
  o << "| e-state constraint | execution | status | bound (closed loop) | bound (one period) | "
       "attained | allowed |\n|---|---|---|---|---|---|---|\n";
  for (const Json& e : entries) {
    const std::string quantity = String(e, "quantity");
    const std::string unit = UnitText(quantity);
    std::string key = unit == "rad"      ? "_rad"
                      : unit == "rad/s"  ? "_rad_per_s"
                      : unit == "rad/s²" ? "_rad_per_s2"
                                         : "_rad_per_s3";
    const auto cell = [&](const char* name) {
      const std::optional<double> v = Number(e, std::string(name) + key);
      return v ? Short(*v) : std::string("—");
    };
    o << "| " << Code(String(e, "estate_constraint")) << " | " << Text(String(e, "execution"))
      << " | " << Text(String(e, "status")) << " (" << Text(String(e, "evidence")) << ") | "
      << cell("violation_bound") << " " << unit << " | " << cell("one_period_violation_bound")
      << " | " << cell("attained_violation") << " | " << cell("allowed_violation") << " |\n";
  }
  o << "\n";
}

// The name of a group's row and heading: its label, or the lone analysis' name.
std::string GroupName(const internal::AnalysisGroup& g, const Json& analyses) {
  return g.size() > 1 ? g.label : String(analyses[g.first], "name", "analysis");
}

// The analyses of `g` (its first one's details shown for all). `csv_names`: the file
// RenderWitnessCsvs names for each analysis' witness.
void WriteAnalysis(std::ostringstream& o, const Json& analyses, const internal::AnalysisGroup& g,
                   const std::vector<std::string>& csv_names) {
  const std::string& csv_name = csv_names[g.first];
  bool shared = g.size() > 1;
  for (size_t k = g.first; k < g.end; ++k) shared = shared && csv_names[k] == csv_name;
  const std::string csv_note =
      shared ? " (the same trace for all " + std::to_string(g.size()) + ")" : "";
  const Json& a = analyses[g.first];
  const std::string verdict = String(a, "verdict", "unknown");
  o << "### " << Mark(verdict) << " " << Code(GroupName(g, analyses)) << ": " << Text(verdict)
    << " (" << Text(String(a, "evidence", "unknown evidence")) << ")";
  if (g.size() > 1) o << " — the same result for each; details for " << Code(g.subject);
  o << "\n\n";
  const std::string reason = String(a, "reason");
  if (!reason.empty()) o << Text(reason) << "\n\n";
  if (const Json* w = Find(a, "witness")) {
    if (internal::IsCoupled(a)) {
      WriteCoupledWitness(o, *w, csv_name);
    } else {
      if (const Json* crossing = Find(*w, "crossing")) WriteConflict(o, *crossing);
      WriteWitness(o, *w, csv_name, csv_note);
    }
  }
  if (const Json* joint = Find(a, "joint")) WriteJoint(o, *joint);
  WriteValidity(o, a);
  WriteMetrics(o, a);
  WriteList(o, "Recommendations", Strings(a, "recommendations"), true);
  WriteList(o, "Warnings", Strings(a, "warnings"), false);
}

// The analyses of DESIGN.md §3 that did not run (report.json's not_checked), for every
// verdict: a certified one does not cover them.
void WriteNotChecked(std::ostringstream& o, const Json& report) {
  const std::vector<std::string> not_checked = Strings(report, "not_checked");
  if (not_checked.empty()) return;
  o << "**Not checked yet** ("
    << (IsCertifiedVerdict(String(report, "verdict")) ? "a certified verdict does not cover these"
                                                      : "no verdict of this report covers these")
    << "):\n\n";
  for (const std::string& n : not_checked) o << "- " << Text(n) << "\n";
  o << "\n";
}

// The verdict, the reason, what was not checked, and what was checked (case, file, hash,
// certificate).
void WriteHeadline(std::ostringstream& o, const Json& report) {
  o << "## " << Headline(String(report, "verdict", "unknown")) << "\n\n";
  const std::string reason = String(report, "reason");
  if (!reason.empty()) o << Text(reason) << "\n\n";
  WriteNotChecked(o, report);
  o << "Case " << Code(String(report, "case", "unnamed"));
  if (const std::string file = String(report, "case_file"); !file.empty())
    o << " from " << Code(file);
  if (const std::string hash = String(report, "case_hash"); !hash.empty())
    o << " (content hash " << Code(hash) << ")";
  o << ".";
  if (const std::string run = String(report, "run_id"); !run.empty())
    o << " Written by ccert " << Code(String(report, "ccert_version")) << ", run " << Code(run)
      << ", started " << Code(String(report, "run_started_utc")) << ".";
  o << "\n\n";
  if (const std::string certificate = String(report, "certificate"); !certificate.empty())
    o << "Proof certificate: " << Code(certificate) << " (re-checked independently by "
      << Code("ccert verify-cert") << ").\n\n";
}

// The file RenderWitnessCsvs names for each analysis' witness ("" for one without), in order.
std::vector<std::string> CsvNames(std::string_view report_json, const Json& analyses) {
  std::vector<std::string> csv_names(analyses.size());
  for (const CsvTrace& trace : RenderWitnessCsvs(report_json))
    for (size_t i : trace.analyses)
      if (i < csv_names.size()) csv_names[i] = trace.file_name;
  return csv_names;
}

void WriteAnalysesTable(std::ostringstream& o, const Json& analyses,
                        const std::vector<internal::AnalysisGroup>& groups) {
  o << "### Analyses\n\n";
  if (analyses.empty()) {
    o << "No analysis ran.\n\n";
    return;
  }
  o << "| analysis | constraint set | evidence | verdict | key metric |\n"
       "|---|---|---|---|---|\n";
  for (const internal::AnalysisGroup& g : groups) {
    const Json& a = analyses[g.first];
    const std::vector<std::string> constraints = Strings(a, "constraints");
    std::string set;
    for (size_t i = 0; i < constraints.size(); ++i) set += (i ? ", " : "") + Code(constraints[i]);
    const std::string v = String(a, "verdict", "unknown");
    o << "| " << Code(GroupName(g, analyses)) << " | " << (set.empty() ? "—" : set) << " | "
      << Text(String(a, "evidence", "—")) << " | " << Mark(v) << " " << Text(v) << " | "
      << KeyMetric(a) << " |\n";
  }
  o << "\n";
}

// Findings first, then what is not decided, then notes on what passed.
// A group of joints with the same result is one entry, named after its first joint.
void WriteSections(std::ostringstream& o, const Json& analyses,
                   const std::vector<internal::AnalysisGroup>& groups,
                   const std::vector<std::string>& csv_names) {
  const auto section = [&](const char* title, auto select) {
    bool any = false;
    for (const internal::AnalysisGroup& g : groups) {
      if (!select(analyses[g.first])) continue;
      if (!any) o << "## " << title << "\n\n";
      any = true;
      WriteAnalysis(o, analyses, g, csv_names);
    }
  };
  section("Findings", [](const Json& a) { return IsFindingVerdict(String(a, "verdict")); });
  section("Not proved", [](const Json& a) {
    const std::string v = String(a, "verdict");
    return !IsFindingVerdict(v) && !IsCertifiedVerdict(v);
  });
  section("Notes on certified analyses", [](const Json& a) {
    return IsCertifiedVerdict(String(a, "verdict")) &&
           (!Array(a, "warnings").empty() || !Array(a, "recommendations").empty());
  });
}

}  // namespace

std::string RenderMarkdownReport(std::string_view report_json) {
  const Json report = internal::ParseReport(report_json);
  std::ostringstream o;
  WriteHeadline(o, report);
  const Json& analyses = Array(report, "analyses");
  const std::vector<internal::AnalysisGroup> groups = internal::GroupAnalyses(analyses);
  WriteAnalysesTable(o, analyses, groups);
  WriteSections(o, analyses, groups, CsvNames(report_json, analyses));
  const std::vector<std::string> not_analysed = Strings(report, "not_analysed");
  if (!not_analysed.empty()) {
    o << "## Not analysed\n\n"
      << "These constraint rows were not analysed, so the case cannot be certified:\n\n";
    for (const std::string& n : not_analysed) o << "- " << Text(n) << "\n";
    o << "\n";
  }
  o << "<sub>Rendered from report.json by ccert. Evidence: *proved* is a sound proof, "
       "*falsified* a replayed witness, *sampled* no violation found in samples (never a "
       "proof).</sub>\n";
  return o.str();
}

}  // namespace ccert::reports
