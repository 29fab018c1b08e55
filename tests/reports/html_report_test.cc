// The HTML report: self-contained, escaped, tolerant of missing fields, and drawn by a real
// browser. The fixture is case study 2 from a real `ccert check` run with the announced
// per-joint fields added; regenerate it with tests/reports/data/regenerate.py.
#include "reports/html_report.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/internal/svg_plot.h"
#include "reports/json_report.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string& FixtureText() {
  static const std::string text = ReadFile(fs::path(CCERT_SOURCE_DIR) / "tests" / "reports" /
                                           "data" / "case_study_2_naive.report.json");
  return text;
}

const std::string& FixtureHtml() {
  static const std::string html = RenderHtmlReport(FixtureText());
  return html;
}

// The element that opens with `opening` (e.g. `<svg class="phase-plane"` plus attributes) up
// to its first `closing` tag; empty when absent.
std::string Element(const std::string& html, const std::string& opening,
                    const std::string& closing) {
  const size_t begin = html.find(opening);
  if (begin == std::string::npos) return "";
  const size_t end = html.find(closing, begin);
  return html.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

// The phase-plane <svg> element of `joint` (plain string search: std::regex recurses per
// character and overflows the stack on pages this size under AddressSanitizer).
std::string PhasePlaneOf(const std::string& html, const std::string& joint) {
  const std::string open = "<svg class=\"phase-plane\" id=\"";
  for (size_t at = html.find(open); at != std::string::npos; at = html.find(open, at + 1)) {
    const size_t id_end = html.find('"', at + open.size());
    if (id_end == std::string::npos) return "";
    if (html.compare(id_end, 14 + joint.size() + 1, "\" data-joint=\"" + joint + "\"") == 0) {
      const size_t end = html.find("</svg>", at);
      return html.substr(at, end == std::string::npos ? std::string::npos : end - at);
    }
  }
  return "";
}

// The opening tag that contains `marker`, or "".
std::string TagWith(const std::string& html, const std::string& marker) {
  const size_t at = html.find(marker);
  if (at == std::string::npos) return "";
  const size_t begin = html.rfind('<', at);
  const size_t end = html.find('>', at);
  if (begin == std::string::npos || end == std::string::npos) return "";
  return html.substr(begin, end - begin + 1);
}

// The value of attribute `name` in `tag`, or "".
std::string Attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const size_t end = tag.find('"', at + key.size());
  return end == std::string::npos ? "" : tag.substr(at + key.size(), end - at - key.size());
}

// The first two numbers of an SVG path "M x y L …", as text.
std::pair<std::string, std::string> PathStart(const std::string& d) {
  std::istringstream in(d);
  std::string x, y;
  if (!(in.get() == 'M')) return {};
  in >> x >> y;
  return {x, y};
}

// A one-analysis report in the announced format, for the tolerance and labelling tests.
json JointReport() {
  json states = json::array();
  for (int k = 0; k <= 4; ++k)
    states.push_back({{"q_rad", 0.2 * k},
                      {"qd_rad_per_s", 0.3 * k},
                      {"qdd_rad_per_s2", 0.0},
                      {"admissible_lower_rad_per_s", 0.3 * k - 0.01},
                      {"admissible_upper_rad_per_s", k == 4 ? 0.5 : 0.3 * k + 0.01}});
  json limits = {{"q_min_rad", -1.0},
                 {"q_max_rad", 1.0},
                 {"qd_min_rad_per_s", -1.5},
                 {"qd_max_rad_per_s", 1.5},
                 {"qdd_min_rad_per_s2", -2.0},
                 {"qdd_max_rad_per_s2", 2.0},
                 {"qddd_min_rad_per_s3", nullptr},
                 {"qddd_max_rad_per_s3", nullptr}};
  json analysis = {
      {"name", "joint_compatibility(j0)"},
      {"verdict", "incompatible"},
      {"evidence", "falsified"},
      {"reason", "they cross"},
      {"constraints", {"F_P(j0, upper)", "F_A(j0, lower)"}},
      {"metrics", {{"max_overshoot_rad", 0.56}, {"margin", "-inf"}}},
      {"witness",
       {{"joint", "j0"},
        {"initial_state", states.front()},
        {"controls_rad_per_s", {0.3, 0.6, 0.9, 1.2}},
        {"states", states},
        {"final_state", states.back()},
        {"crossing",
         {{"lower_bound_constraint", "F_A(j0, lower)"},
          {"lower_bound_where", "case.yaml:16"},
          {"upper_bound_constraint", "F_P(j0, upper)"},
          {"upper_bound_where", "case.yaml:14"},
          {"crossing_rad_per_s", 0.69}}}}},
      {"warnings", json::array()},
      {"recommendations", {"replace F_P by F_P'"}},
      {"kind", "joint_compatibility"},
      {"joint", {{"name", "j0"}, {"dt_s", 0.01}, {"limits", limits}}},
      {"phase_plane",
       {{"evidence", "sampled"},
        {"qdd_rad_per_s2", 0.0},
        {"q_rad", {-1.0, 0.0, 1.0}},
        {"qd_lower_rad_per_s", {-1.5, -1.5, nullptr}},
        {"qd_upper_rad_per_s", {1.5, 1.5, nullptr}},
        // The braking region's boundaries (three points each; the analysis
        // gives 121), and the witness's entry into it.
        {"ivs_towards_max",
         {{"q_rad", {1.0, 0.859375, 0.4375}}, {"qd_rad_per_s", {0.0, 0.75, 1.5}}}},
        {"ivs_towards_min",
         {{"q_rad", {-1.0, -0.859375, -0.4375}}, {"qd_rad_per_s", {0.0, -0.75, -1.5}}}},
        {"witness_ivs_entry_step", 4}}}};
  return {{"ccert_report", 1},         {"case", "one_joint"},
          {"case_file", "case.yaml"},  {"case_hash", "0123456789abcdef"},
          {"verdict", "incompatible"}, {"reason", "a joint's constraints conflict"},
          {"analyses", {analysis}},    {"not_analysed", json::array()}};
}

// ---- Unit checks on the page text.

TEST(HtmlReport, IsOneSelfContainedPageWithoutExternalReferences) {
  const std::string& html = FixtureHtml();
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* forbidden :
       {"http://", "https://", "<script", "<link", "<img", "<iframe", "src=", "@import", "//fonts"})
    EXPECT_EQ(html.find(forbidden), std::string::npos) << forbidden;
  // Every url() is a reference inside the page (clip paths), never a fetch.
  for (size_t at = html.find("url("); at != std::string::npos; at = html.find("url(", at + 1))
    EXPECT_EQ(html.compare(at, 5, "url(#"), 0) << html.substr(at, 40);
  EXPECT_NE(html.find("Content-Security-Policy"), std::string::npos);
}

TEST(HtmlReport, OpensWithTheVerdictBannerThenTheSummaryThenEachAnalysis) {
  const std::string& html = FixtureHtml();
  const size_t banner = html.find("id=\"verdict-banner\"");
  const size_t summary = html.find("id=\"summary-table\"");
  const size_t first = html.find("id=\"analysis-0\"");
  ASSERT_NE(banner, std::string::npos);
  ASSERT_NE(summary, std::string::npos);
  ASSERT_NE(first, std::string::npos);
  EXPECT_LT(banner, summary);
  EXPECT_LT(summary, first);
  const std::string b = Element(html, "<header id=\"verdict-banner\"", "</header>");
  EXPECT_NE(b.find("data-verdict=\"incompatible\""), std::string::npos);
  EXPECT_NE(b.find("case_study_2_naive"), std::string::npos);
  EXPECT_NE(b.find("cb1131016d1e72bb"), std::string::npos);
  EXPECT_NE(
      b.find("a joint&#39;s constraints admit a reachable state with an empty admissible set"),
      std::string::npos);
  // The shared advice is listed once, for all six joints.
  EXPECT_NE(b.find("replace F_P by F_P&#39; (eq 26-29)"), std::string::npos);
  EXPECT_NE(b.find("(all 6 findings)"), std::string::npos);
  // Joints with the same result are one section: joint1 and joint2 (one witness), joint3 …
  // joint6 (another).
  EXPECT_NE(html.find("<h2>joint_compatibility(joint1, joint2) "), std::string::npos);
  EXPECT_NE(html.find("id=\"analysis-2\" data-name=\"joint_compatibility(joint3)\""),
            std::string::npos);
  EXPECT_NE(html.find("<h2>joint_compatibility(joint3 … joint6: 4 joints) "), std::string::npos);
  for (int i : {1, 3, 4, 5})
    EXPECT_EQ(html.find("id=\"analysis-" + std::to_string(i) + "\""), std::string::npos);
}

TEST(HtmlReport, SixJointsWithTheSameProblemAreOneRowAndOneSection) {
  const std::string html = RenderHtmlReport(FormatJsonReport(testing::SameProblemOnJoints(6)));
  EXPECT_EQ(testing::Count(html, "<section class=\"analysis"), 1u);
  const std::string section =
      Element(html, "<section class=\"analysis tone-bad\" id=\"analysis-0\"", "</section>");
  EXPECT_NE(section.find("data-group-size=\"6\""), std::string::npos) << section;
  EXPECT_NE(section.find("<h2>joint_compatibility(j0 … j5: 6 joints) "), std::string::npos)
      << section;
  EXPECT_NE(section.find("<p class=\"same-result\">The same result for each; details for "
                         "j0.</p>"),
            std::string::npos)
      << section;
  // One phase plane and one set of time series, of the first joint.
  EXPECT_EQ(testing::Count(html, "<svg class=\"phase-plane\""), 1u);
  EXPECT_FALSE(PhasePlaneOf(html, "j0").empty());
  EXPECT_EQ(testing::Count(html, "data-series=\"q\""), 1u);
  // One row in the summary, one link and one recommendation in the banner.
  const std::string table = Element(html, "<table id=\"summary-table\"", "</table>");
  EXPECT_EQ(testing::Count(table, "<tr class="), 1u) << table;
  EXPECT_NE(table.find(">joint_compatibility(j0 … j5: 6 joints)</a>"), std::string::npos) << table;
  const std::string b = Element(html, "<header id=\"verdict-banner\"", "</header>");
  EXPECT_NE(b.find("Not certified: 6 of 6 analyses \xE2\x80\x94 <a href=\"#analysis-0\">"
                   "joint_compatibility(j0 … j5: 6 joints)</a> (incompatible)</p>"),
            std::string::npos)
      << b;
  EXPECT_NE(b.find("<li>replace F_P by F_P&#39; (eq 26-29) <span class=\"applies\">("
                   "joint_compatibility(j0 … j5: 6 joints))</span></li>"),
            std::string::npos)
      << b;
  EXPECT_EQ(testing::Count(html, "replace F_P by F_P&#39;"), 2u);  // the banner and the section
  EXPECT_EQ(html.find("j1"), std::string::npos);
}

TEST(HtmlReport, AdviceThatDiffersOnlyByItsJointIsListedOnceAsWrittenForTheFirst) {
  analyzer::CheckReport r = testing::SameProblemOnJoints(3);
  for (analyzer::AnalysisReport& a : r.analyses)
    a.recommendations = {testing::RenamedJoint("replace F_P(j0) by F_P'(j0)", a.joint->name)};
  std::string b =
      Element(RenderHtmlReport(FormatJsonReport(r)), "<header id=\"verdict-banner\"", "</header>");
  EXPECT_NE(b.find("<li>replace F_P(j0) by F_P&#39;(j0) <span class=\"applies\">("
                   "joint_compatibility(j0, j1, j2); as written for j0)</span></li>"),
            std::string::npos)
      << b;
  // j1 apart by its numbers: three sections, still one piece of advice.
  r.analyses[1].metrics[2].value = 0.57;
  b = Element(RenderHtmlReport(FormatJsonReport(r)), "<header id=\"verdict-banner\"", "</header>");
  EXPECT_NE(b.find("<li>replace F_P(j0) by F_P&#39;(j0) <span class=\"applies\">(all 3 "
                   "findings; as written for j0)</span></li>"),
            std::string::npos)
      << b;
  EXPECT_EQ(testing::Count(b, "replace F_P("), 1u) << b;
}

TEST(HtmlReport, JointsWithTheSameReasonButOtherNumbersGetASectionEach) {
  analyzer::CheckReport r = testing::SameProblemOnJoints(3);
  r.analyses[1].metrics[2].value = 0.57;  // j1 overshoots more
  const std::string html = RenderHtmlReport(FormatJsonReport(r));
  EXPECT_EQ(testing::Count(html, "<section class=\"analysis"), 3u);
  EXPECT_EQ(html.find("same-result\">"), std::string::npos);
  EXPECT_EQ(html.find("data-group-size"), std::string::npos);
  for (const char* joint : {"j0", "j1", "j2"}) EXPECT_FALSE(PhasePlaneOf(html, joint).empty());
  EXPECT_NE(html.find("(all 3 findings)"), std::string::npos);
}

TEST(HtmlReport, ACertifiedBannerSaysWhatTheVerdictDoesNotCover) {
  analyzer::CheckReport r = testing::Proved();
  r.not_checked.push_back(testing::kAsbNotChecked);
  const std::string html = RenderHtmlReport(FormatJsonReport(r));
  const std::string b = Element(html, "<header id=\"verdict-banner\"", "</header>");
  EXPECT_NE(b.find("<p class=\"verdict-meaning\">Every analysis that ran proved the constraint "
                   "set compatible (exit code 0). The verdict covers those analyses only.</p>"),
            std::string::npos)
      << b;
  EXPECT_NE(b.find("<div id=\"not-checked\" class=\"not-checked\"><h2>Not checked yet</h2><p>A "
                   "certified verdict does not cover these:</p><ul class=\"not-checked-list\">"
                   "<li>validity between samples (Def. 2, DESIGN.md §3.4): not analysed — no "
                   "analysis yet bounds f inside a control period under the case&#39;s execution "
                   "model (exact), nor the first-order error of F_O/F_C, nor sizes the envelopes "
                   "e_j, e_c</li><li>the configured ASB (max_deceleration): not verified "
                   "(DESIGN.md §3.5): no verdict rests on it</li></ul></div>"),
            std::string::npos)
      << b;
  EXPECT_EQ(html.find("safe by construction"), std::string::npos);
}

TEST(HtmlReport, EveryVerdictShowsWhatWasNotCheckedInTheBanner) {
  const std::string html = RenderHtmlReport(FormatJsonReport(testing::Falsified()));
  const std::string b = Element(html, "<header id=\"verdict-banner\"", "</header>");
  EXPECT_NE(b.find("<h2>Not checked yet</h2><p>No verdict of this report covers these:</p><ul "
                   "class=\"not-checked-list\"><li>validity between samples"),
            std::string::npos)
      << b;
  // A report without the list (an older one) shows no empty box.
  EXPECT_EQ(RenderHtmlReport(JointReport().dump()).find("not-checked\""), std::string::npos);
}

TEST(HtmlReport, NamesTheConflictingConstraintsWithTheirConfigLines) {
  const std::string section = Element(
      FixtureHtml(), "<section class=\"analysis tone-bad\" id=\"analysis-0\"", "</section>");
  const std::string conflict = Element(section, "<table class=\"conflict\">", "</table>");
  EXPECT_NE(conflict.find("F_A(joint1, lower)"), std::string::npos);
  EXPECT_NE(conflict.find("cases/02_case_study_2_naive.yaml:27"), std::string::npos);
  EXPECT_NE(conflict.find("F_P(joint1, upper)"), std::string::npos);
  EXPECT_NE(conflict.find("cases/02_case_study_2_naive.yaml:25"), std::string::npos);
  EXPECT_NE(conflict.find("1.49599993 rad/s"), std::string::npos);
  const std::string recs = Element(section, "<ol class=\"recommendations\">", "</ol>");
  EXPECT_NE(recs.find("replace F_P by F_P* (exact discrete braking bound)"), std::string::npos);
  EXPECT_NE(section.find("passes its position limit by 0.561 rad"), std::string::npos);
}

TEST(HtmlReport, DrawsThePhasePlaneOfTheFalsifiedJointWithItsWitness) {
  const std::string svg = PhasePlaneOf(FixtureHtml(), "joint1");
  ASSERT_FALSE(svg.empty());
  for (const char* part :
       {"class=\"instant-safe-box\"", "class=\"ivs-region\"", "class=\"admissible-region\"",
        "class=\"witness-path\" data-states=\"523\"", "class=\"witness-start\"",
        "class=\"witness-final\" data-empty=\"true\"", "class=\"legend\"", "q [rad]",
        "q\xCC\x87 [rad/s]", "inevitable violation (continuous braking bound)",
        "admissible set non-empty (sampled at q\xCC\x88 = 0)"})
    EXPECT_NE(svg.find(part), std::string::npos) << part;
  // Sampled evidence is never called an invariant.
  EXPECT_EQ(svg.find("proved invariant"), std::string::npos);
}

TEST(HtmlReport, StartsTheWitnessPathAtTheStartMarker) {
  const std::string svg = PhasePlaneOf(FixtureHtml(), "joint1");
  const auto [x, y] = PathStart(Attribute(TagWith(svg, "class=\"witness-path\""), "d"));
  ASSERT_FALSE(x.empty());
  ASSERT_FALSE(y.empty());
  const std::string start = TagWith(svg, "class=\"witness-start\"");
  EXPECT_EQ(x, Attribute(start, "cx"));
  EXPECT_EQ(y, Attribute(start, "cy"));
}

TEST(HtmlReport, MarksWhereTheWitnessEntersTheInevitableViolationRegion) {
  // Recomputed here from the fixture: the first state with q + q̇²/(2|q̈_m|) > q_M.
  const json report = json::parse(FixtureText());
  const json& a = report["analyses"][0];
  const double q_max = a["joint"]["limits"]["q_max_rad"];
  const double decel = -a["joint"]["limits"]["qdd_min_rad_per_s2"].get<double>();
  int entry = -1;
  const json& states = a["witness"]["states"];
  for (size_t k = 0; k < states.size() && entry < 0; ++k) {
    const double q = states[k]["q_rad"], qd = states[k]["qd_rad_per_s"];
    if (qd > 0 && q + qd * qd / (2 * decel) > q_max) entry = static_cast<int>(k);
  }
  ASSERT_GT(entry, 0);
  const std::string svg = PhasePlaneOf(FixtureHtml(), "joint1");
  EXPECT_NE(svg.find("class=\"witness-ivs-entry\" data-step=\"" + std::to_string(entry) + "\""),
            std::string::npos);
}

TEST(HtmlReport, PlotsTheWitnessOverTimeAgainstItsLimitsAndAdmissibleInterval) {
  const std::string& html = FixtureHtml();
  for (const char* series : {"q", "qd", "qdd", "u"}) {
    const std::string svg = Element(
        html, "<svg class=\"time-series\" id=\"series-0-" + std::string(series) + "\"", "</svg>");
    ASSERT_FALSE(svg.empty()) << series;
    EXPECT_NE(svg.find("class=\"series-line\""), std::string::npos) << series;
    EXPECT_NE(svg.find("class=\"limit-line\""), std::string::npos) << series;
    EXPECT_NE(svg.find("t = step \xC3\x97 dt [s]"), std::string::npos) << series;
  }
  const std::string u = Element(html, "<svg class=\"time-series\" id=\"series-0-u\"", "</svg>");
  EXPECT_NE(u.find("class=\"admissible-band\""), std::string::npos);
  // Only the final state (step 522) has an empty interval.
  EXPECT_NE(u.find("class=\"empty-interval\" data-step=\"522\""), std::string::npos);
  EXPECT_NE(u.find("(1 state)"), std::string::npos);
}

TEST(HtmlReport, ZoomsOnTheLastStepsBeforeTheAdmissibleSetIsEmpty) {
  const std::string section = Element(
      FixtureHtml(), "<section class=\"analysis tone-bad\" id=\"analysis-0\"", "</section>");
  const std::string zoom =
      Element(section, "<svg class=\"time-series zoom-before-empty\"", "</svg>");
  ASSERT_FALSE(zoom.empty()) << section.substr(0, 2000);
  EXPECT_NE(zoom.find("data-joint=\"joint1\" data-first-step=\"472\" data-empty-step=\"522\""),
            std::string::npos)
      << zoom.substr(0, 400);
  // L and U at the 51 states 472 … 522, u at the 50 steps between them.
  EXPECT_EQ(testing::Count(Attribute(TagWith(zoom, "class=\"bound-lower\""), "d"), " L"), 50u);
  EXPECT_EQ(testing::Count(Attribute(TagWith(zoom, "class=\"bound-upper\""), "d"), " L"), 50u);
  EXPECT_EQ(testing::Count(Attribute(TagWith(zoom, "class=\"series-line\""), "d"), " L"), 49u);
  for (const char* part :
       {"class=\"admissible-band\"", "class=\"empty-line\"",
        "<g class=\"empty-interval\" data-step=\"522\">", "lower bound L", "upper bound U",
        "control u", "empty: L &gt; U at step 522", "t = step \xC3\x97 dt [s]"})
    EXPECT_NE(zoom.find(part), std::string::npos) << part;
  EXPECT_NE(section.find("<h3>The last steps before the empty set</h3>"), std::string::npos);
  EXPECT_NE(section.find("<figcaption>The last 50 steps before the admissible set is empty (steps "
                         "472 to 522, t = 0.944 s to t = 1.044 s)"),
            std::string::npos);
  // A witness of 4 steps is shown whole by the u plot: no zoom.
  EXPECT_EQ(RenderHtmlReport(JointReport().dump()).find("zoom-before-empty"), std::string::npos);
}

TEST(HtmlReport, EscapesEveryStringFromTheReport) {
  json r = JointReport();
  r["case"] = "<script>alert(1)</script>";
  r["reason"] = "a \"quoted\" & 'single' reason";
  json& a = r["analyses"][0];
  a["name"] = "\"><svg onload=alert(2)>";
  a["joint"]["name"] = "j\"0<";
  a["recommendations"] = {"<b>bold</b>"};
  a["warnings"] = {"<i>warn</i>"};
  a["metrics"] = {{"<k>", "<v>"}};
  a["witness"]["crossing"]["lower_bound_where"] = "<img src=x>";
  const std::string html = RenderHtmlReport(r.dump());
  for (const char* raw :
       {"<script", "<svg onload", "<b>", "<i>", "<k>", "<v>", "<img", "data-joint=\"j\"0<\""})
    EXPECT_EQ(html.find(raw), std::string::npos) << raw;
  for (const char* escaped :
       {"&lt;script&gt;alert(1)&lt;/script&gt;", "a &quot;quoted&quot; &amp; &#39;single&#39;",
        "&quot;&gt;&lt;svg onload=alert(2)&gt;", "data-joint=\"j&quot;0&lt;\"",
        "&lt;b&gt;bold&lt;/b&gt;", "&lt;img src=x&gt;"})
    EXPECT_NE(html.find(escaped), std::string::npos) << escaped;
}

TEST(HtmlReport, LabelsTheAdmissibleRegionAnInvariantOnlyWhenProved) {
  json r = JointReport();
  r["analyses"][0]["evidence"] = "proved";
  r["analyses"][0]["verdict"] = "certified";
  const std::string proved = RenderHtmlReport(r.dump());
  EXPECT_NE(proved.find("proved invariant (boundary sampled on the grid)"), std::string::npos);
  r["analyses"][0]["evidence"] = "sampled";
  const std::string sampled = RenderHtmlReport(r.dump());
  EXPECT_EQ(sampled.find("proved invariant"), std::string::npos);
  EXPECT_NE(sampled.find("admissible set non-empty (sampled at q\xCC\x88 = 0)"), std::string::npos);
}

TEST(HtmlReport, SaysWhatIsMissingInsteadOfDrawingIt) {
  // Today's report.json: a witness, but no kind, joint or phase_plane.
  json r = JointReport();
  json& a = r["analyses"][0];
  a.erase("kind");
  a.erase("joint");
  a.erase("phase_plane");
  const std::string html = RenderHtmlReport(r.dump());
  const std::string svg = PhasePlaneOf(html, "j0");
  ASSERT_FALSE(svg.empty());
  EXPECT_NE(svg.find("class=\"witness-path\""), std::string::npos);
  for (const char* absent : {"instant-safe-box", "ivs-region", "admissible-region", "limit-line"})
    EXPECT_EQ(svg.find(absent), std::string::npos) << absent;
  for (const char* note :
       {"no joint limits for this analysis", "no phase_plane for this analysis",
        "no joint.dt_s: the time series run against the step", "has no &quot;kind&quot;"})
    EXPECT_NE(html.find(note), std::string::npos) << note;
  EXPECT_NE(html.find("<svg class=\"time-series\" id=\"series-0-u\""), std::string::npos);
}

TEST(HtmlReport, DrawsOnlyTheLimitsTheCaseGives) {
  json r = JointReport();
  json& limits = r["analyses"][0]["joint"]["limits"];
  limits["qd_min_rad_per_s"] = nullptr;
  limits["qd_max_rad_per_s"] = nullptr;
  limits["qdd_min_rad_per_s2"] = nullptr;
  // Without q̈_m the analysis gives no braking boundary towards q_max.
  r["analyses"][0]["phase_plane"].erase("ivs_towards_max");
  const std::string svg = PhasePlaneOf(RenderHtmlReport(r.dump()), "j0");
  ASSERT_FALSE(svg.empty());
  EXPECT_EQ(svg.find("instant-safe-box"), std::string::npos);
  EXPECT_NE(svg.find("limit-line"), std::string::npos);  // the position limits remain
  // Braking towards q_min still has a deceleration (q̈_M), towards q_max it has none: one region.
  const std::string ivs = Element(svg, "<path class=\"ivs-region\"", "/>");
  ASSERT_FALSE(ivs.empty());
  EXPECT_EQ(std::count(ivs.begin(), ivs.end(), 'Z'), 1);
}

TEST(HtmlReport, RendersReportsWithoutWitnessOrAnalyses) {
  json r = JointReport();
  r["analyses"][0].erase("witness");
  r["analyses"][0]["evidence"] = "falsified";
  std::string html = RenderHtmlReport(r.dump());
  EXPECT_NE(html.find("the report carries no witness"), std::string::npos);
  EXPECT_EQ(html.find("class=\"witness-path\""), std::string::npos);
  EXPECT_NE(html.find("class=\"phase-plane\""), std::string::npos);  // limits and phase_plane

  r["analyses"] = json::array();
  html = RenderHtmlReport(r.dump());
  EXPECT_NE(html.find("The report lists no analyses."), std::string::npos);
  EXPECT_NE(html.find("id=\"verdict-banner\""), std::string::npos);

  r.erase("analyses");
  r.erase("verdict");
  html = RenderHtmlReport(r.dump());
  EXPECT_NE(html.find("The report has no analyses list."), std::string::npos);
  EXPECT_NE(html.find("(no verdict in the report)"), std::string::npos);
}

TEST(HtmlReport, NeverThrowsOnMalformedInput) {
  for (const char* text :
       {"", "not json", "[]", "null", "{\"analyses\": 3}", "{\"ccert_report\": \"1\"}",
        "{\"analyses\": [1, \"x\", null, [], {\"name\": 5, \"witness\": {\"states\": \"no\"}}]}",
        "{\"analyses\": [{\"kind\": 7, \"joint\": {\"limits\": [1]}, \"phase_plane\": "
        "{\"q_rad\": [0, 1], \"qd_lower_rad_per_s\": [\"x\"]}, \"witness\": {\"states\": [{}], "
        "\"controls_rad_per_s\": [null]}}]}",
        "{\"analyses\": [{\"witness\": {\"states\": [{\"q_rad\": \"nan\", \"qd_rad_per_s\": "
        "\"inf\"}]}, \"metrics\": {\"m\": {\"nested\": [1]}}}]}",
        "{\"analyses\": [{\"joint\": {\"limits\": {\"q_min_rad\": 1e300, \"q_max_rad\": -1e300, "
        "\"qdd_min_rad_per_s2\": -1e-300}}, \"witness\": {\"states\": [{\"q_rad\": 1e308, "
        "\"qd_rad_per_s\": -1e308}]}}]}",
        "{\"analyses\": [{\"kind\": \"coupled_compatibility\", \"witness\": {\"initial_state\": "
        "{\"q_a_rad\": 1, \"q__rad\": 2}, \"states\": [1, {\"q_a_rad\": \"x\"}, []], "
        "\"controls_a_rad_per_s\": \"no\", \"conflicting_subset\": [3, {\"constraint\": 4}], "
        "\"crossing\": 2, \"best_effort\": []}}, {\"kind\": \"coupled_compatibility\", "
        "\"witness\": {\"states\": []}}]}"}) {
    std::string html;
    EXPECT_NO_THROW(html = RenderHtmlReport(text)) << text;
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u) << text;
    EXPECT_NE(html.find("</html>"), std::string::npos) << text;
  }
  EXPECT_NE(RenderHtmlReport("not json").find("(unreadable report)"), std::string::npos);
}

TEST(HtmlReport, NotesDistanceDataItDoesNotPlotYet) {
  json r = JointReport();
  r["analyses"][0]["kind"] = "obstacle_compatibility";
  r["analyses"][0]["witness"]["distances"] = json::array({0.1, 0.05});
  const std::string html = RenderHtmlReport(r.dump());
  EXPECT_EQ(html.find("class=\"phase-plane\""), std::string::npos);
  EXPECT_NE(html.find("No plot for analyses of kind &quot;obstacle_compatibility&quot; yet."),
            std::string::npos);
  EXPECT_NE(html.find("The witness carries distances; this page does not plot them yet."),
            std::string::npos);
}

// ---- A coupled analysis (kind coupled_compatibility): a pair, every joint, no phase plane.

const std::string& CoupledHtml() {
  static const std::string html = RenderHtmlReport(FormatJsonReport(testing::Coupled()));
  return html;
}

// The number of points of SVG path data "M x y L x y …".
size_t PathPoints(const std::string& d) {
  return d.empty() ? 0 : 1 + static_cast<size_t>(std::count(d.begin(), d.end(), 'L'));
}

// The path data of the path with data-item `item` in `svg`, or "".
std::string PathOf(const std::string& svg, const std::string& item) {
  return Attribute(TagWith(svg, "data-item=\"" + item + "\" d=\""), "d");
}

TEST(HtmlReport, NamesTheConflictingSubsetOfACoupledWitnessWithMultipliers) {
  const std::string& html = CoupledHtml();
  const std::string section =
      Element(html, "<section class=\"analysis tone-bad\" id=\"analysis-1\"", "</section>");
  ASSERT_FALSE(section.empty()) << html;
  EXPECT_NE(section.find("data-kind=\"coupled_compatibility\""), std::string::npos);
  for (const char* expected :
       {"These constraints admit no common control at the final state of the witness:",
        "<tr><td><code>F_O(body3, block)</code></td><td class=\"where\">cases/coupled.yaml:33"
        "</td><td>1/3</td></tr>",
        "<tr><td><code>F_A(joint2, lower)</code></td><td class=\"where\">cases/coupled.yaml:32"
        "</td><td>2/3</td></tr>",
        "-0.0121 rad/s: the admissible set is empty",
        "the smallest distance of the pair is -0.003 m within 240 steps",
        "<tr><th>witness</th><td>pair (body3, block), 3 joints, 4 states, 3 controls</td></tr>",
        "joint2: q = 0.285 rad, q\xCC\x87 = -0.75 rad/s"})
    EXPECT_NE(section.find(expected), std::string::npos) << expected << "\n---\n" << section;
  // The summary row names the subset; no joint-only table or phase plane.
  EXPECT_NE(html.find("<code>F_O(body3, block)</code> with <code>F_A(joint2, lower)</code>"),
            std::string::npos);
  for (const char* absent :
       {"lower bound on u", "No plot for analyses of kind", "phase-plane", "(not given)"})
    EXPECT_EQ(section.find(absent), std::string::npos) << absent;
}

TEST(HtmlReport, PlotsACoupledWitnessDistanceSpeedsAndEveryJointOverTime) {
  const std::string& html = CoupledHtml();
  const std::string distance =
      Element(html, "<svg class=\"time-series\" id=\"series-1-distance\"", "</svg>");
  ASSERT_FALSE(distance.empty()) << html;
  EXPECT_NE(distance.find("data-pair=\"(body3, block)\""), std::string::npos);
  EXPECT_EQ(PathPoints(PathOf(distance, "distance")), 4u) << distance;
  EXPECT_NE(distance.find("class=\"limit-line\""), std::string::npos);  // contact, d = 0
  // δt is inferred from q(k+1) = q(k) + u(k) δt and said so on the axis.
  EXPECT_NE(distance.find("t = step \xC3\x97 \xCE\xB4t [s], \xCE\xB4t = 0.01 s inferred from q "
                          "and u"),
            std::string::npos);
  // The distance falls: the last point is lower on the plot (larger SVG y) than the first.
  const auto [x0, y0] = PathStart(PathOf(distance, "distance"));
  EXPECT_EQ(x0, "79.8");  // t = 0: 70 + 510 × 0.0006 / 0.0312, [0, 0.03 s] padded by 2 %
  const std::string d = PathOf(distance, "distance");
  EXPECT_GT(std::stod(d.substr(d.rfind(' ') + 1)), std::stod(y0));

  const std::string speeds =
      Element(html, "<svg class=\"time-series\" id=\"series-1-speeds\"", "</svg>");
  for (const char* item : {"approach", "allowed", "absorbable"})
    EXPECT_EQ(PathPoints(PathOf(speeds, item)), 4u) << item << "\n" << speeds;
  const std::string q = Element(html, "<svg class=\"time-series\" id=\"series-1-q\"", "</svg>");
  const std::string u = Element(html, "<svg class=\"time-series\" id=\"series-1-u\"", "</svg>");
  for (const char* joint : {"joint1", "joint2", "joint3"}) {
    EXPECT_EQ(PathPoints(PathOf(q, std::string("q-") + joint)), 4u) << joint << "\n" << q;
    EXPECT_EQ(PathPoints(PathOf(u, std::string("u-") + joint)), 3u) << joint << "\n" << u;
    EXPECT_NE(q.find(std::string("<text x=\"32\" y=\"11\">q ") + joint + "</text>"),
              std::string::npos);
  }
  EXPECT_NE(html.find("svg .coupled-joint-0 {"), std::string::npos);  // its style rules
  EXPECT_EQ(html.find("No plot for analyses of kind"), std::string::npos);
}

TEST(HtmlReport, PlotsACoupledWitnessAgainstTheStepWhenNoPeriodFits) {
  analyzer::CheckReport r = testing::Coupled();
  r.analyses[1].witness->controls[0].values[1] = 7.0;  // q no longer follows u
  const std::string html = RenderHtmlReport(FormatJsonReport(r));
  const std::string distance =
      Element(html, "<svg class=\"time-series\" id=\"series-1-distance\"", "</svg>");
  EXPECT_NE(distance.find(">step</text>"), std::string::npos) << distance;
  EXPECT_NE(html.find("the time series run against the step"), std::string::npos);
}

TEST(HtmlReport, AJointOnlyPageCarriesNoCoupledStyle) {
  EXPECT_EQ(FixtureHtml().find("coupled"), std::string::npos);
  EXPECT_EQ(RenderHtmlReport(JointReport().dump()).find("coupled"), std::string::npos);
}

TEST(HtmlReport, DecimatesLongWitnessesForDrawingOnly) {
  json r = JointReport();
  json states = json::array();
  for (int k = 0; k < 10000; ++k)
    states.push_back({{"q_rad", -1.0 + 2.0 * k / 10000.0},
                      {"qd_rad_per_s", k == 7777 ? 1.4 : 0.5},
                      {"qdd_rad_per_s2", 0.0},
                      {"admissible_lower_rad_per_s", 0.4},
                      {"admissible_upper_rad_per_s", 0.6}});
  r["analyses"][0]["witness"]["states"] = states;
  const std::string svg = PhasePlaneOf(RenderHtmlReport(r.dump()), "j0");
  const std::string drawn = Attribute(TagWith(svg, "data-states=\"10000\""), "data-drawn");
  ASSERT_FALSE(drawn.empty());
  EXPECT_LE(std::stoi(drawn), 1502);
  EXPECT_NE(svg.find("(10000 states)"), std::string::npos);
}

TEST(DecimateIndices, KeepsFirstLastAndEveryExtreme) {
  std::vector<double> a(100000, 0.0), b(100000, 1.0);
  a[31337] = 5.0;
  b[77777] = -5.0;
  a[500] = std::nan("");
  const std::vector<size_t> idx = internal::DecimateIndices(a.size(), {&a, &b}, 1000);
  EXPECT_LE(idx.size(), 1002u);
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  for (size_t must : {size_t{0}, size_t{31337}, size_t{77777}, size_t{99999}})
    EXPECT_TRUE(std::binary_search(idx.begin(), idx.end(), must)) << must;
  EXPECT_EQ(internal::DecimateIndices(10, {&a}, 1000).size(), 10u);
}

// ---- The page in a real browser.

// Decodes the first `rows` rows of an 8-bit RGB(A) PNG; prints width, height, distinct colours
// and the pixels of the verdict banner's red (#b00020).
constexpr const char* kPngProbe = R"py(
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat = 8, []
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    pos += 12 + n
    if kind == b"IHDR":
        w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
    elif kind == b"IDAT":
        idat.append(body)
assert depth == 8 and ctype in (2, 6), (depth, ctype)
bpp = 3 if ctype == 2 else 4
stride, rows = w * bpp, min(h, int(sys.argv[2]))
raw = zlib.decompressobj().decompress(b"".join(idat), rows * (stride + 1))
prev, colours = bytearray(stride), {}
for r in range(rows):
    f = raw[r * (stride + 1)]
    line = bytearray(raw[r * (stride + 1) + 1:(r + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b = prev[i]
        c = prev[i - bpp] if i >= bpp else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + b) & 255
        elif f == 3: line[i] = (line[i] + ((a + b) >> 1)) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    for i in range(0, stride, bpp):
        k = bytes(line[i:i + 3])
        colours[k] = colours.get(k, 0) + 1
    prev = line
print(w, h, len(colours), colours.get(bytes([176, 0, 32]), 0))
)py";

std::vector<std::string> ConsoleLines(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find(":CONSOLE") != std::string::npos) out.push_back(line);
  return out;
}

TEST(HtmlReportInBrowser, ChromiumDrawsThePhasePlaneWithoutConsoleMessages) {
  const fs::path chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) {
    if (std::getenv("CI") != nullptr) FAIL() << chromium << " is missing (Debian package chromium)";
    GTEST_SKIP() << chromium << " is missing; install Debian's chromium to run this test";
  }
  std::string pattern = (fs::temp_directory_path() / "ccert_html_XXXXXX").string();
  ASSERT_NE(mkdtemp(pattern.data()), nullptr);
  const fs::path dir = pattern;
  std::ofstream(dir / "report.html") << FixtureHtml();
  // A page that breaks the same policy proves the log really carries console messages.
  std::ofstream(dir / "canary.html")
      << "<!DOCTYPE html><html><head><meta http-equiv=\"Content-Security-Policy\" "
         "content=\"default-src 'none'\"></head><body><img src=\"canary.png\"></body></html>";
  std::ofstream(dir / "png_probe.py") << kPngProbe;

  const std::string d = dir.string();
  const std::string browser = chromium.string() +
                              " --headless --no-sandbox --disable-gpu --no-first-run"
                              " --disable-background-networking --disable-component-update"
                              " --disable-extensions --enable-logging=stderr --v=0";
  // Both pages load in parallel (each chromium start costs ~3 s), then the screenshot is probed.
  const std::string command =
      browser + " --user-data-dir='" + d + "/profile-page' --dump-dom --screenshot='" + d +
      "/page.png' --window-size=1200,2000 'file://" + d + "/report.html' > '" + d +
      "/dom.html' 2> '" + d + "/page.log' & page=$!; " + browser + " --user-data-dir='" + d +
      "/profile-canary' --dump-dom 'file://" + d + "/canary.html' > /dev/null 2> '" + d +
      "/canary.log' & canary=$!; wait $page && wait $canary && python3 '" + d + "/png_probe.py' '" +
      d + "/page.png' 160 > '" + d + "/probe.txt'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  ASSERT_FALSE(ConsoleLines(ReadFile(dir / "canary.log")).empty())
      << "chromium did not log the canary's console message; the check below would be blind";
  const std::vector<std::string> messages = ConsoleLines(ReadFile(dir / "page.log"));
  EXPECT_TRUE(messages.empty()) << messages.size() << " console messages, first: " << messages[0];

  const std::string dom = ReadFile(dir / "dom.html");
  const std::string svg = PhasePlaneOf(dom, "joint1");
  ASSERT_FALSE(svg.empty()) << "no phase plane for joint1 in the browser's DOM";
  const std::string path = TagWith(svg, "<path class=\"witness-path\"");
  const std::string path_d = Attribute(path, "d");
  EXPECT_FALSE(PathStart(path_d).second.empty()) << path;
  EXPECT_NE(path_d.find(" L"), std::string::npos) << path;

  // A blank 1200 × 2000 screenshot is ~11 kB with one colour.
  EXPECT_GT(fs::file_size(dir / "page.png"), 100000u);
  int width = 0, height = 0, colours = 0, banner_red = 0;
  std::istringstream(ReadFile(dir / "probe.txt")) >> width >> height >> colours >> banner_red;
  EXPECT_EQ(width, 1200);
  EXPECT_EQ(height, 2000);
  EXPECT_GE(colours, 32);
  EXPECT_GE(banner_red, 20000);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace ccert::reports
