#include "reports/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analyzer/result_groups.h"
#include "reports/internal/analysis_groups.h"
#include "reports/internal/html_analysis.h"
#include "reports/internal/html_coupled.h"
#include "reports/internal/html_phase_plane.h"
#include "reports/internal/html_validity.h"
#include "reports/internal/html_witness.h"
#include "reports/internal/report_view.h"

namespace ccert::reports {
namespace {

using internal::AnalysisGroup;
using internal::AnalysisView;
using internal::Badge;
using internal::Code;
using internal::Find;
using internal::FindObject;
using internal::Html;
using internal::HtmlList;
using internal::IsFinding;
using internal::Json;
using internal::Missing;
using internal::Number;
using internal::NumberOf;
using internal::Short;
using internal::Significant;
using internal::Text;
using internal::TextOf;
using internal::Texts;
using internal::Tone;

// What each overall verdict means for the reader (DESIGN.md §6).
constexpr std::pair<std::string_view, const char*> kVerdictMeanings[] = {
    {"certified",
     "Every analysis that ran proved the constraint set compatible (exit code 0). The verdict "
     "covers those analyses only."},
    {"certified_with_asb",
     "Compatible given the configured Alternative Safe Behaviour, which an analysis verified "
     "(exit code 0). The verdict covers the analyses that ran only."},
    {"incompatible",
     "A conflict was falsified with a replayed witness, and a known reformulation removes "
     "it (exit code 1)."},
    {"asb_required",
     "A conflict was falsified, or compatibility could not be proved, and no reformulation "
     "is known: an Alternative Safe Behaviour must be configured and verified (exit code 1)."},
    {"invalid",
     "A control constraint does not keep its e-state constraint between samples (exit "
     "code 1)."},
    {"inconclusive",
     "Nothing conclusive: some analysis could neither prove nor falsify (exit code 3)."},
};

const char* VerdictMeaning(std::string_view verdict) {
  for (const auto& [name, meaning] : kVerdictMeanings)
    if (name == verdict) return meaning;
  return "This verdict is not one of those DESIGN.md \xC2\xA7"
         "6 defines.";
}

// The metrics in key order (as the page has always listed them), each as "KEY" and its value.
std::vector<std::pair<std::string, std::string>> SortedMetrics(const Json* metrics) {
  std::vector<std::pair<std::string, std::string>> out;
  if (metrics == nullptr || !metrics->is_object()) return out;
  for (const auto& [key, value] : metrics->items()) {
    const std::optional<double> v = NumberOf(value);
    out.emplace_back(key, v ? Short(*v) : Html(TextOf(value), "null"));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

std::string MetricsInline(const Json* metrics) {
  if (metrics == nullptr || !metrics->is_object() || metrics->empty()) return "\xE2\x80\x94";
  std::string s;
  for (const auto& [key, value] : SortedMetrics(metrics))
    s += "<span class=\"metric\">" + Code(key) + " = " + value + "</span> ";
  return s;
}

std::string ConflictSummary(const AnalysisView& a) {
  if (a.coupled) {
    std::string s;
    for (const internal::SubsetMember& m : internal::ConflictingSubset(*a.witness))
      s += (s.empty() ? "" : " with ") + Code(m.constraint);
    return s.empty() ? "\xE2\x80\x94" : s;
  }
  const Json* crossing = Find(a.witness, "crossing");
  const std::optional<std::string> lo =
      crossing ? Text(*crossing, "lower_bound_constraint") : std::nullopt;
  const std::optional<std::string> hi =
      crossing ? Text(*crossing, "upper_bound_constraint") : std::nullopt;
  if (!lo && !hi) return "\xE2\x80\x94";
  return Code(lo.value_or("?")) + " vs " + Code(hi.value_or("?"));
}

// A group of analyses as the page shows it: its views and its label.
struct GroupView {
  const AnalysisGroup* group;
  const AnalysisView* first;  // whose details are shown for the group
  std::string name;           // the label, or the lone analysis' name
};

// "What to change": each recommendation of the findings once, with where it applies (the same
// advice often applies to every joint). Advice that differs only by the joint it names (a group
// of joints with the same result, or joints apart by their numbers) is one entry, as written
// for the first of them.
std::string WhatToChange(const std::vector<GroupView>& findings, size_t finding_analyses) {
  struct Advice {
    std::string text, key;  // as written for `subject`; with `subject` taken out
    std::string subject;
    std::vector<std::string> where;
    size_t analyses = 0;
  };
  std::vector<Advice> advice;
  for (const GroupView& g : findings) {
    const std::string& subject = g.group->subject;
    for (const std::string& r : Texts(*g.first->node, "recommendations")) {
      const std::string key = analyzer::WithoutSubject(r, subject);
      auto it = std::find_if(advice.begin(), advice.end(),
                             [&](const Advice& entry) { return entry.key == key; });
      if (it == advice.end()) {
        advice.push_back({r, key, key == r ? "" : subject, {Html(g.name)}, g.group->size()});
      } else {
        it->where.push_back(Html(g.name));
        it->analyses += g.group->size();
      }
    }
  }
  std::string s = "<div class=\"what-to-change\"><h2>What to change</h2>";
  if (advice.empty())
    return s + Missing("The report gives no recommendation for these findings.") + "</div>";
  s += "<ol class=\"recommendations\">";
  for (const Advice& a : advice) {
    s += "<li>" + Html(a.text) + " <span class=\"applies\">(";
    if (a.analyses == finding_analyses && a.where.size() > 1) {
      s += "all " + std::to_string(a.analyses) + " findings";
    } else {
      for (size_t i = 0; i < a.where.size(); ++i) s += std::string(i == 0 ? "" : ", ") + a.where[i];
    }
    if (!a.subject.empty() && a.analyses > 1) s += "; as written for " + Html(a.subject);
    s += ")</span></li>";
  }
  return s + "</ol></div>";
}

std::string Banner(const Json& report, const std::vector<AnalysisView>& analyses,
                   const std::vector<GroupView>& groups) {
  const std::optional<std::string> verdict = Text(report, "verdict");
  const std::string v = verdict.value_or("");
  std::string s = "<header id=\"verdict-banner\" class=\"banner tone-" + std::string(Tone(v)) +
                  "\" data-verdict=\"" + Html(v) + "\">";
  s += "<div class=\"verdict-label\">ccert verdict</div><div class=\"verdict\">" +
       (verdict ? Html(*verdict) : std::string("(no verdict in the report)")) + "</div>";
  s += "<p class=\"verdict-meaning\">" + Html(VerdictMeaning(v)) + "</p>";
  s += "<dl class=\"case-id\"><dt>case</dt><dd>" + Html(Text(report, "case"), "(not given)") +
       "</dd><dt>file</dt><dd>" + Html(Text(report, "case_file"), "(not given)") +
       "</dd><dt>hash</dt><dd>" + Html(Text(report, "case_hash"), "(not given)") + "</dd>";
  if (std::optional<std::string> run = Text(report, "run_id"))
    s += "<dt>run</dt><dd>" + Html(*run) + " (ccert " + Html(Text(report, "ccert_version"), "?") +
         ", started " + Html(Text(report, "run_started_utc"), "?") + ")</dd>";
  s += "</dl>";
  if (std::optional<std::string> reason = Text(report, "reason"))
    s += "<p class=\"reason\">" + Html(*reason) + "</p>";
  else
    s += Missing("The report gives no reason.");

  std::vector<GroupView> findings;
  size_t finding_analyses = 0;
  for (const GroupView& g : groups)
    if (IsFinding(*g.first)) {
      findings.push_back(g);
      finding_analyses += g.group->size();
    }
  if (!findings.empty()) {
    s += "<p class=\"failing\">Not certified: " + std::to_string(finding_analyses) + " of " +
         std::to_string(analyses.size()) + " analyses \xE2\x80\x94 ";
    for (size_t i = 0; i < findings.size(); ++i)
      s += std::string(i == 0 ? "" : ", ") + "<a href=\"#analysis-" +
           std::to_string(findings[i].first->index) + "\">" + Html(findings[i].name) + "</a> (" +
           Html(findings[i].first->verdict) + ")";
    s += "</p>" + WhatToChange(findings, finding_analyses);
  }
  // The analyses of DESIGN.md §3 that did not run, in the banner: the verdict does not cover
  // them (for a certified one, right below its reason).
  if (const std::vector<std::string> not_checked = Texts(report, "not_checked");
      !not_checked.empty())
    s += "<div id=\"not-checked\" class=\"not-checked\"><h2>Not checked yet</h2><p>" +
         std::string(internal::GroupOf(v) == internal::VerdictGroup::kCertified
                         ? "A certified verdict does not cover these:"
                         : "No verdict of this report covers these:") +
         "</p>" + HtmlList("ul", "not-checked-list", not_checked) + "</div>";
  return s + "</header>";
}

std::string SummaryTable(const Json& report, const std::vector<AnalysisView>& analyses,
                         const std::vector<GroupView>& groups) {
  std::string s = "<section id=\"summary\"><h2>Analyses</h2>";
  const Json* analyses_json = Find(report, "analyses");
  if (analyses_json == nullptr || !analyses_json->is_array()) {
    s += Missing("The report has no analyses list.");
  } else if (analyses.empty()) {
    s += Missing("The report lists no analyses.");
  } else {
    s += "<table id=\"summary-table\" class=\"summary\"><thead><tr><th>analysis</th><th>verdict"
         "</th><th>evidence</th><th>conflict (lower vs upper bound)</th><th>key metrics</th>"
         "</tr></thead><tbody>";
    for (const GroupView& g : groups) {
      const AnalysisView& a = *g.first;
      s += "<tr class=\"tone-" + std::string(Tone(a.verdict)) + "\"><td><a href=\"#analysis-" +
           std::to_string(a.index) + "\">" + Html(g.name) + "</a></td><td>" + Badge(a.verdict) +
           "</td><td>" + (a.evidence.empty() ? std::string("(not given)") : Html(a.evidence)) +
           "</td><td>" + ConflictSummary(a) + "</td><td>" +
           MetricsInline(Find(*a.node, "metrics")) + "</td></tr>";
    }
    s += "</tbody></table>";
  }
  const std::vector<std::string> not_analysed = Texts(report, "not_analysed");
  if (!not_analysed.empty())
    s += "<h3>Not analysed</h3>" + HtmlList("ul", "not-analysed", not_analysed);
  return s + "</section>";
}

std::string StateText(const Json* state) {
  if (state == nullptr || !state->is_object()) return "(not given)";
  const auto number = [&](const char* key) {
    return Significant(Number(*state, key).value_or(std::nan("")), internal::kCaptionDigits);
  };
  return "q = " + number("q_rad") + " rad, q\xCC\x87 = " + number("qd_rad_per_s") +
         " rad/s, q\xCC\x88 = " + number("qdd_rad_per_s2") + " rad/s\xC2\xB2";
}

// The two crossing rows with their config lines, and by how much they cross.
std::string ConflictTable(const Json& crossing) {
  auto row = [&](const char* label, const char* name_key, const char* where_key) {
    return std::string("<tr><th>") + label + "</th><td>" +
           Code(Text(crossing, name_key).value_or("(not given)")) + "</td><td class=\"where\">" +
           Html(Text(crossing, where_key), "(no config line)") + "</td></tr>";
  };
  std::string s = "<table class=\"conflict\">" +
                  row("lower bound on u", "lower_bound_constraint", "lower_bound_where") +
                  row("upper bound on u", "upper_bound_constraint", "upper_bound_where");
  if (std::optional<double> x = Number(crossing, "crossing_rad_per_s"))
    s += "<tr><th>crossing</th><td colspan=\"2\">the lower bound exceeds the upper one by " +
         Short(*x) + " rad/s: no control satisfies both</td></tr>";
  return s + "</table>";
}

// The conflicting subset of a coupled witness with config lines and Farkas multipliers, and
// the margin of the admissible set at the final state.
std::string SubsetTable(const Json& witness) {
  const std::vector<internal::SubsetMember> subset = internal::ConflictingSubset(witness);
  if (subset.empty()) return Missing("The witness names no conflicting subset.");
  std::string s =
      "<p>These constraints admit no common control at the final state of the witness:</p>"
      "<table class=\"conflict subset\"><tr><th>constraint</th><th>where</th><th>Farkas "
      "multiplier</th></tr>";
  for (const internal::SubsetMember& m : subset)
    s += "<tr><td>" + Code(m.constraint) + "</td><td class=\"where\">" +
         (m.where.empty() ? std::string("(no config line)") : Html(m.where)) + "</td><td>" +
         (m.multiplier.empty() ? std::string("(not given)") : Html(m.multiplier)) + "</td></tr>";
  const Json* crossing = Find(witness, "crossing");
  if (std::optional<double> margin =
          crossing ? Number(*crossing, "margin_rad_per_s") : std::nullopt)
    s += "<tr><th>margin</th><td colspan=\"2\">" + Short(*margin) +
         " rad/s: the admissible set is " + (*margin < 0 ? "empty" : "not empty") + "</td></tr>";
  return s + "</table>";
}

std::string CoupledBestEffort(const Json& witness) {
  const Json* best = Find(witness, "best_effort");
  const std::optional<double> d = best ? Number(*best, "min_distance_m") : std::nullopt;
  if (!d) return "";
  std::string s = "<p class=\"best-effort\">Best effort from the final state (" +
                  Html(Text(*best, "description"), "braking") +
                  "): the smallest distance of the pair is " + Short(*d) + " m";
  if (std::optional<double> steps = Number(*best, "steps"))
    s += " within " + Short(*steps) + " steps";
  return s + ".</p>";
}

std::string BestEffort(const Json& witness) {
  const Json* best = Find(witness, "best_effort");
  const std::optional<double> over = best ? Number(*best, "max_overshoot_rad") : std::nullopt;
  if (!over) return "";
  std::string s = "<p class=\"best-effort\">Best effort from the final state (" +
                  Html(Text(*best, "description"), "braking") +
                  "): the joint passes its position limit by " + Short(*over) + " rad";
  if (std::optional<double> steps = Number(*best, "steps"))
    s += " within " + Short(*steps) + " steps";
  return s + ".</p>";
}

std::string Findings(const AnalysisView& a) {
  std::string s = "<div class=\"findings\"><h3>Conflicting constraints</h3>";
  if (a.witness == nullptr) {
    s += a.evidence == "falsified"
             ? Missing("The evidence is \"falsified\" but the report carries no witness.")
             : "<p class=\"none\">No witness: nothing was falsified.</p>";
  } else if (a.coupled) {
    s += SubsetTable(*a.witness) + CoupledBestEffort(*a.witness);
  } else {
    const Json* crossing = FindObject(*a.witness, "crossing");
    s += crossing == nullptr ? Missing("The witness names no crossing constraints.")
                             : ConflictTable(*crossing);
    s += BestEffort(*a.witness);
  }
  s += "<h3>Recommendations</h3>";
  const std::vector<std::string> recs = Texts(*a.node, "recommendations");
  if (recs.empty()) {
    s += IsFinding(a) ? Missing("The report gives no recommendation for this analysis.")
                      : "<p class=\"none\">None.</p>";
  } else {
    s += HtmlList("ol", "recommendations", recs);
  }
  s += "<h3>Warnings</h3>";
  const std::vector<std::string> warnings = Texts(*a.node, "warnings");
  s += warnings.empty() ? "<p class=\"none\">None.</p>" : HtmlList("ul", "warnings", warnings);
  return s + "</div>";
}

std::string YesNo(bool b) { return b ? "yes" : "no"; }

std::string WitnessDetails(const AnalysisView& a) {
  const Json& w = *a.witness;
  std::string s = "<tr><th>witness</th><td>joint " + Html(Text(w, "joint"), "(not given)") + ", " +
                  (a.series ? std::to_string(a.series->q.size()) + " states, " +
                                  std::to_string(a.series->u.size()) + " controls"
                            : std::string("no states")) +
                  "</td></tr>";
  if (std::optional<std::string> strategy = Text(w, "strategy"))
    s += "<tr><th>strategy</th><td>" + Html(*strategy) + "</td></tr>";
  s += "<tr><th>initial state</th><td>" + StateText(Find(w, "initial_state")) + "</td></tr>";
  s += "<tr><th>final state</th><td>" + StateText(Find(w, "final_state")) + "</td></tr>";
  if (std::optional<bool> ivs = internal::Bool(w, "initial_state_is_ivs"))
    s += "<tr><th>initial state already empty</th><td>" + YesNo(*ivs) + "</td></tr>";
  if (std::optional<bool> replayed = internal::Bool(w, "replayed"))
    s += "<tr><th>replayed</th><td>" + YesNo(*replayed) + "</td></tr>";
  if (std::optional<std::string> how = Text(w, "confirmation"))
    s += "<tr><th>confirmed</th><td>" + Html(*how) + "</td></tr>";
  return s;
}

// A coupled state: the pair's distance and speeds, then every joint's q, q̇, q̈.
std::string CoupledStateText(const AnalysisView& a, const Json* state) {
  if (state == nullptr || !state->is_object()) return "(not given)";
  const auto number = [&](const std::string& key) {
    return Significant(Number(*state, key).value_or(std::nan("")), internal::kCaptionDigits);
  };
  std::string s;
  if (Find(*state, "distance_m") != nullptr)
    s += "d = " + number("distance_m") + " m, approach speed " + number("approach_speed_m_per_s") +
         " m/s (allowed " + number("allowed_approach_speed_m_per_s") + " m/s, absorbable " +
         number("absorbable_speed_m_per_s") + " m/s)<br>";
  for (const std::string& j : a.coupled->joints)
    s += Html(j) + ": q = " + number(internal::JointPositionKey(j)) +
         " rad, q\xCC\x87 = " + number(internal::JointVelocityKey(j)) +
         " rad/s, q\xCC\x88 = " + number(internal::JointAccelerationKey(j)) + " rad/s\xC2\xB2<br>";
  return s;
}

std::string CoupledWitnessDetails(const AnalysisView& a) {
  const Json& w = *a.witness;
  const internal::CoupledWitnessData& c = *a.coupled;
  std::string s = "<tr><th>witness</th><td>pair " + Html(Text(w, "pair"), "(not given)") + ", " +
                  std::to_string(c.joints.size()) + " joints, " +
                  std::to_string(c.distance.size()) + " states, " +
                  std::to_string(internal::CoupledSteps(w)) + " controls</td></tr>";
  if (std::optional<std::string> strategy = Text(w, "strategy"))
    s += "<tr><th>strategy</th><td>" + Html(*strategy) + "</td></tr>";
  const Json& states = internal::Array(w, "states");
  s += "<tr><th>initial state</th><td>" +
       CoupledStateText(a, states.empty() ? Find(w, "initial_state") : &states.front()) +
       "</td></tr>";
  s += "<tr><th>final state</th><td>" +
       CoupledStateText(a, states.empty() ? Find(w, "final_state") : &states.back()) + "</td></tr>";
  if (std::optional<bool> ivs = internal::Bool(w, "initial_state_is_ivs"))
    s += "<tr><th>initial state already empty</th><td>" + YesNo(*ivs) + "</td></tr>";
  if (std::optional<bool> replayed = internal::Bool(w, "replayed"))
    s += "<tr><th>replayed</th><td>" + YesNo(*replayed) + "</td></tr>";
  return s;
}

std::string Details(const AnalysisView& a) {
  std::string s = "<div class=\"details\"><h3>Details</h3><table class=\"details\">";
  const std::vector<std::string> constraints = Texts(*a.node, "constraints");
  s += "<tr><th>constraints</th><td>";
  if (constraints.empty()) s += "(not given)";
  for (const std::string& c : constraints) s += Code(c) + " ";
  s += "</td></tr>";
  for (const auto& [key, value] : SortedMetrics(Find(*a.node, "metrics")))
    s += "<tr><th>" + Code(key) + "</th><td>" + value + "</td></tr>";
  if (a.coupled) {
    s += CoupledWitnessDetails(a);
  } else if (a.witness != nullptr) {
    s += WitnessDetails(a);
  }
  return s + "</table></div>";
}

// The phase plane and the witness over time of a joint analysis, the witness over time of a
// coupled one; notes on what is not drawn.
std::string Plots(const AnalysisView& a, std::vector<std::string>* notes) {
  const bool joint_kind =
      a.kind ? *a.kind == "joint_compatibility" : (a.series || a.limits || a.phase_plane);
  std::string plots;
  if (joint_kind) {
    if (!a.kind) notes->push_back("The analysis has no \"kind\"; drawn as a joint analysis.");
    if (std::optional<internal::PhasePlaneFigure> fig = internal::PhasePlane(a, notes))
      plots += "<h3>Phase plane</h3><figure class=\"plot\">" + fig->svg + "<figcaption>" +
               Html(fig->caption) + "</figcaption></figure>";
    if (a.series) {
      plots += "<h3>Witness over time</h3>" + internal::WitnessOverTime(a, notes);
      if (const std::string zoom = internal::ZoomBeforeEmpty(a); !zoom.empty())
        plots += "<h3>The last steps before the empty set</h3>" + zoom;
    } else if (a.witness != nullptr) {
      notes->push_back("The witness has no states: no time series.");
    }
  } else if (a.kind && *a.kind == "coupled_compatibility") {
    if (a.coupled) {
      plots += "<h3>Witness over time</h3>" + internal::CoupledOverTime(a, notes);
    } else {
      notes->push_back("No witness: nothing of this coupled analysis to plot.");
    }
  } else if (a.kind && *a.kind == "validity") {
    plots += internal::ValidityDetails(a, notes);
  } else if (a.kind) {
    notes->push_back("No plot for analyses of kind \"" + *a.kind + "\" yet.");
  } else {
    notes->push_back(
        "The analysis has no kind, joint limits, phase plane or witness: nothing "
        "to plot.");
  }
  if (a.witness != nullptr && Find(*a.witness, "distances") != nullptr)
    notes->push_back("The witness carries distances; this page does not plot them yet.");
  return plots;
}

// One section per group: the first analysis' data stand for every analysis of the group.
std::string AnalysisSection(const GroupView& g) {
  const AnalysisView& a = *g.first;
  const bool grouped = g.group->size() > 1;
  std::string s = "<section class=\"analysis tone-" + std::string(Tone(a.verdict)) +
                  "\" id=\"analysis-" + std::to_string(a.index) + "\" data-name=\"" + Html(a.name) +
                  "\" data-kind=\"" + Html(a.kind, "") + "\" data-verdict=\"" + Html(a.verdict) +
                  "\" data-evidence=\"" + Html(a.evidence) + "\"";
  if (grouped) s += " data-group-size=\"" + std::to_string(g.group->size()) + "\"";
  s += ">";
  s += "<h2>" + Html(g.name) + " " + Badge(a.verdict) + " <span class=\"evidence\">" +
       (a.evidence.empty() ? std::string("evidence not given") : Html(a.evidence)) + "</span></h2>";
  if (grouped) {
    std::string note = internal::SameResultNote(*g.group);
    note[0] = 'T';  // "The same result for each; …"
    s += "<p class=\"same-result\">" + Html(note) + ".</p>";
  }
  if (std::optional<std::string> reason = Text(*a.node, "reason"))
    s += "<p class=\"reason\">" + Html(*reason) + "</p>";
  s += Findings(a);
  std::vector<std::string> notes;
  s += Plots(a, &notes);
  if (!notes.empty()) s += HtmlList("ul", "missing-data", notes);
  return s + Details(a) + "</section>";
}

constexpr const char* kStyle = R"css(
:root { --bad: #b00020; --good: #1b7f3b; --warn: #a86400; --unknown: #555; --ink: #1d2330; }
* { box-sizing: border-box; }
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; color: var(--ink);
  margin: 0 auto; max-width: 1180px; padding: 16px 24px 48px; line-height: 1.45; background: #fff; }
code { font-family: ui-monospace, "DejaVu Sans Mono", monospace; font-size: 0.92em;
  background: #f2f4f7; padding: 0 3px; border-radius: 3px; }
h2 { margin: 1.2em 0 0.4em; } h3 { margin: 1em 0 0.3em; font-size: 1.05em; }
.banner { border-radius: 8px; padding: 16px 20px; color: #fff; background: var(--unknown); }
.banner.tone-bad { background: var(--bad); } .banner.tone-good { background: var(--good); }
.banner.tone-warn { background: var(--warn); }
.banner a { color: #fff; } .banner code { color: var(--ink); }
.verdict-label { text-transform: uppercase; letter-spacing: 0.08em; font-size: 0.8em; opacity: 0.9; }
.verdict { font-size: 2.1em; font-weight: 700; }
.case-id { display: grid; grid-template-columns: max-content 1fr; gap: 2px 12px; margin: 8px 0; }
.case-id dt { opacity: 0.85; } .case-id dd { margin: 0; font-family: ui-monospace, monospace; }
.what-to-change { background: #fff; color: var(--ink); border-radius: 6px; padding: 8px 16px;
  margin-top: 10px; }
.what-to-change h2 { margin: 0.3em 0; font-size: 1.2em; }
.not-checked { background: #fff7e0; color: var(--ink); border-left: 4px solid var(--warn);
  border-radius: 6px; padding: 8px 16px; margin-top: 10px; }
.not-checked h2 { margin: 0.3em 0; font-size: 1.2em; }
.recommendations li { font-weight: 600; margin: 4px 0; }
.recommendations .applies { font-weight: 400; color: #555; }
.same-result { font-style: italic; color: #333; }
table { border-collapse: collapse; }
.summary { width: 100%; } .summary th, .summary td, .details th, .details td, .conflict th,
.conflict td { border-bottom: 1px solid #dde1e7; padding: 4px 8px; text-align: left;
  vertical-align: top; }
.summary tr.tone-bad td:first-child { border-left: 4px solid var(--bad); }
.summary tr.tone-good td:first-child { border-left: 4px solid var(--good); }
.summary tr.tone-warn td:first-child { border-left: 4px solid var(--warn); }
.metric { white-space: nowrap; margin-right: 8px; }
.badge { display: inline-block; padding: 0 8px; border-radius: 10px; color: #fff;
  background: var(--unknown); font-size: 0.85em; font-weight: 600; }
.badge.tone-bad { background: var(--bad); } .badge.tone-good { background: var(--good); }
.badge.tone-warn { background: var(--warn); }
.evidence { font-size: 0.8em; font-weight: 400; color: #555; }
.analysis { border-top: 3px solid #dde1e7; margin-top: 28px; }
.analysis.tone-bad { border-top-color: var(--bad); }
.findings .recommendations { background: #fff7e0; border-left: 4px solid var(--warn);
  padding: 8px 8px 8px 32px; }
.where { font-family: ui-monospace, monospace; font-size: 0.9em; color: #444; }
.missing, .missing-data li { color: var(--warn); }
.none { color: #555; }
figure.plot { margin: 8px 0; } figure.plot svg { width: 100%; max-width: 760px; height: auto; }
figcaption { max-width: 760px; font-size: 0.92em; color: #333; }
.series-grid { display: grid; grid-template-columns: repeat(auto-fit, minmax(520px, 1fr)); gap: 4px 16px; }
svg text { font-family: system-ui, sans-serif; font-size: 12px; fill: #1d2330; }
svg .axis-label { font-size: 13px; } svg .tick-label { font-size: 11px; fill: #444; }
svg .grid { stroke: #e6e9ee; stroke-width: 1; } svg .tick { stroke: #444; }
svg .frame { fill: none; stroke: #444; stroke-width: 1; }
svg .instant-safe-box { fill: #e9f0fb; stroke: #34507a; stroke-width: 1.5; }
svg .admissible-region { fill: #2e9e4f; fill-opacity: 0.3; stroke: #2e9e4f; stroke-width: 1; }
svg .ivs-region { fill: #d7263d; fill-opacity: 0.38; stroke: #d7263d; stroke-width: 1; }
svg .limit-line { stroke: #b00020; stroke-width: 1.2; stroke-dasharray: 5 4; }
svg .witness-path { fill: none; stroke: #1f3a93; stroke-width: 2; stroke-linejoin: round; }
svg .witness-start { fill: #fff; stroke: #1f3a93; stroke-width: 2.5; }
svg .witness-final path { stroke: #000; stroke-width: 3; fill: none; }
svg .witness-ivs-entry { fill: #f08c00; stroke: #000; stroke-width: 1; }
svg .series-line { fill: none; stroke: #1f3a93; stroke-width: 1.6; }
svg .admissible-band { fill: #2e9e4f; fill-opacity: 0.3; stroke: #2e9e4f; stroke-width: 0.8; }
svg .empty-interval line { stroke: #b00020; stroke-width: 2.5; }
svg .empty-interval circle { fill: #b00020; }
svg .bound-lower { fill: none; stroke: #2e7d32; stroke-width: 1.8; }
svg .bound-upper { fill: none; stroke: #6a1b9a; stroke-width: 1.8; stroke-dasharray: 6 3; }
svg .empty-line { stroke: #b00020; stroke-width: 1; stroke-dasharray: 2 3; }
footer { margin-top: 40px; color: #666; font-size: 0.85em; }
)css";

// `extra_style`: rules appended to the style sheet (empty for a page of joint analyses only).
std::string Page(const std::string& title, const std::string& body,
                 const std::string& extra_style = "") {
  // The policy makes the browser refuse, and log, any load the page might attempt.
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "style-src 'unsafe-inline'\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         "<title>" +
         title + "</title><style>" + kStyle + extra_style + "</style></head><body>" + body +
         "<footer>Rendered by ccert from report.json. Self-contained: no script, no network. "
         "Regions marked \xE2\x80\x9C"
         "continuous braking bound\xE2\x80\x9D are computed here "
         "from the joint limits; everything else is the report's data.</footer></body></html>\n";
}

}  // namespace

std::string RenderHtmlReport(std::string_view report_json) {
  const std::optional<Json> parsed = internal::ParseJson(report_json);
  if (!parsed || !parsed->is_object()) {
    return Page("ccert report: unreadable",
                "<header id=\"verdict-banner\" class=\"banner tone-unknown\" data-verdict=\"\">"
                "<div class=\"verdict-label\">ccert verdict</div><div class=\"verdict\">"
                "(unreadable report)</div><p class=\"missing-report\">The input is not a JSON "
                "object, so there is nothing to show.</p></header>");
  }
  const Json& report = *parsed;
  std::vector<AnalysisView> analyses;
  for (const Json& a : internal::Array(report, "analyses"))
    analyses.push_back(internal::ReadAnalysis(a, analyses.size()));
  std::string body;
  const std::optional<double> version = Number(report, "ccert_report");
  if (!version || *version != 1)
    body += Missing(
        "This is not a version-1 ccert report (\"ccert_report\": 1); showing what "
        "is recognised.");
  const std::vector<AnalysisGroup> grouping =
      internal::GroupAnalyses(internal::Array(report, "analyses"));
  std::vector<GroupView> groups;
  for (const AnalysisGroup& g : grouping)
    groups.push_back({&g, &analyses[g.first], g.size() > 1 ? g.label : analyses[g.first].name});
  body += Banner(report, analyses, groups);
  body += SummaryTable(report, analyses, groups);
  for (const GroupView& g : groups) body += AnalysisSection(g);
  const std::string title = "ccert " + Html(Text(report, "case"), "report") + ": " +
                            Html(Text(report, "verdict"), "no verdict");
  const bool any_coupled = std::any_of(analyses.begin(), analyses.end(),
                                       [](const AnalysisView& a) { return a.coupled.has_value(); });
  const bool any_validity = std::any_of(
      analyses.begin(), analyses.end(),
      [](const AnalysisView& a) { return !internal::Array(*a.node, "validity").empty(); });
  return Page(title, body,
              std::string(any_coupled ? internal::kCoupledStyle : "") +
                  (any_validity ? internal::kValidityStyle : ""));
}

}  // namespace ccert::reports
