#include "reports/simulation_report.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>

#include "reports/internal/escape.h"
#include "reports/internal/number_text.h"
#include "reports/internal/svg_plot.h"

namespace ccert::reports {
namespace {

using internal::Coord;
using internal::LegendEntry;
using internal::PlotArea;
using internal::Range;

std::string Html(std::string_view text) {
  return internal::Escape(text, internal::Escaping::kHtml);
}

// A CSV column name: letters, digits and '_' kept, anything else '_'.
std::string Column(std::string_view text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    out += keep ? c : '_';
  }
  while (out.find("__") != std::string::npos) out.erase(out.find("__"), 1);
  while (!out.empty() && out.back() == '_') out.pop_back();
  while (!out.empty() && out.front() == '_') out.erase(0, 1);
  return out;
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string Field(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The colours of the series of one figure, in order (colour-blind-safe, Okabe–Ito).
constexpr const char* kColours[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                    "#e69f00", "#56b4e9", "#000000", "#f0e442"};
constexpr size_t kNumColours = sizeof(kColours) / sizeof(kColours[0]);
// Beyond the colours, series repeat them with a dash pattern.
std::string SeriesStyle(size_t i) {
  std::string style = "stroke:" + std::string(kColours[i % kNumColours]);
  if (i >= kNumColours) style += ";stroke-dasharray:6 3";
  return style;
}

constexpr const char* kSvgStyle = R"css(
text { font-family: system-ui, sans-serif; font-size: 12px; fill: #1d2330; }
.axis-label { font-size: 13px; } .tick-label { font-size: 11px; fill: #444; }
.grid { stroke: #e6e9ee; stroke-width: 1; } .tick { stroke: #444; }
.frame { fill: none; stroke: #444; stroke-width: 1; }
.limit-line { stroke: #b00020; stroke-width: 1.2; stroke-dasharray: 5 4; }
.envelope-line { stroke: #f08c00; stroke-width: 1.4; stroke-dasharray: 7 3; }
.zero-line { stroke: #b00020; stroke-width: 1.2; }
.series { fill: none; stroke-width: 1.4; }
.asb-span { fill: #f08c00; fill-opacity: 0.16; stroke: none; }
.title { font-size: 14px; font-weight: 600; }
)css";

// One curve of a figure.
struct Curve {
  std::string label;
  const std::vector<double>* values;
};

// A horizontal reference line of a figure.
struct Reference {
  std::string css_class;
  double y;
  std::string label;
};

// The runs of consecutive steps [begin, end) at which something other than the task was sent.
std::vector<std::pair<size_t, size_t>> AsbSpans(const SimulationTrace& trace) {
  std::vector<std::pair<size_t, size_t>> spans;
  const size_t n = std::min(trace.behaviour.size(), trace.time.size());
  for (size_t k = 0; k < n;) {
    if (trace.behaviour[k] == "task") {
      ++k;
      continue;
    }
    size_t end = k;
    while (end < n && trace.behaviour[end] != "task") ++end;
    spans.emplace_back(k, end);
    k = end;
  }
  return spans;
}

std::string Figure(const SimulationTrace& trace, const std::string& id, const std::string& title,
                   const std::string& y_label, const std::vector<Curve>& curves,
                   const std::vector<Reference>& references) {
  Range x, y;
  for (double t : trace.time) x.Include(t);
  if (!trace.time.empty()) x.Include(trace.time.back() + trace.dt);
  for (const Curve& c : curves)
    for (double v : *c.values) y.Include(v);
  // A reference far outside the data (a limit the motion never nears) would flatten it: such
  // lines are drawn only when within one data span of the data.
  const Range data = y;
  const double span = data.empty ? 1.0 : std::max(data.hi - data.lo, 1e-9);
  std::vector<Reference> drawn;
  for (const Reference& r : references) {
    if (!std::isfinite(r.y)) continue;
    if (!data.empty && (r.y < data.lo - span || r.y > data.hi + span)) continue;
    y.Include(r.y);
    drawn.push_back(r);
  }
  if (x.empty || y.empty) return "";
  x.Pad(0.01);
  y.Pad(0.06);
  constexpr double kWidth = 760, kLeft = 72, kTop = 30, kPlotW = 660, kPlotH = 240;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, x, y);
  std::string body;
  std::vector<LegendEntry> legend;
  const std::vector<std::pair<size_t, size_t>> spans = AsbSpans(trace);
  for (const auto& [begin, end] : spans) {
    const double t0 = trace.time[begin];
    const double t1 = end < trace.time.size() ? trace.time[end] : trace.time.back() + trace.dt;
    body += "<rect class=\"asb-span\" x=\"" + Coord(p.X(t0)) + "\" y=\"" + Coord(p.top()) +
            "\" width=\"" + Coord(std::max(p.X(t1) - p.X(t0), 0.6)) + "\" height=\"" +
            Coord(p.height()) + "\"/>";
  }
  if (!spans.empty()) legend.push_back({"asb-span", internal::RectSwatch("asb-span"), "ASB sent"});
  std::map<std::string, bool> reference_labelled;
  for (const Reference& r : drawn) {
    body += p.HorizontalLine(r.css_class, r.y);
    if (!reference_labelled[r.label]) {
      reference_labelled[r.label] = true;
      legend.push_back({r.css_class, internal::LineSwatch(r.css_class), Html(r.label)});
    }
  }
  for (size_t i = 0; i < curves.size(); ++i) {
    const std::vector<size_t> idx =
        internal::DecimateIndices(curves[i].values->size(), {curves[i].values}, 4000);
    const std::string d = p.PathData(trace.time, *curves[i].values, idx);
    if (d.empty()) continue;
    body += "<path class=\"series\" style=\"" + SeriesStyle(i) + "\" d=\"" + d + "\"/>";
    legend.push_back({"series",
                      "<line x1=\"0\" y1=\"7\" x2=\"24\" y2=\"7\" class=\"series\" style=\"" +
                          SeriesStyle(i) + "\"/>",
                      Html(curves[i].label)});
  }
  const double legend_top = kTop + kPlotH + 50;
  const double height = legend_top + internal::LegendRows(legend.size(), 3) * 20.0 + 6;
  const std::string clip = "clip-" + id;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"simulation-figure\" id=\"" +
                    id + "\" viewBox=\"0 0 " + Coord(kWidth) + " " + Coord(height) +
                    "\" role=\"img\"><title>" + Html(title) + "</title><style>" + kSvgStyle +
                    "</style><defs>" + p.ClipPath(clip) + "</defs>";
  svg += "<text class=\"title\" x=\"" + Coord(kLeft) + "\" y=\"18\">" + Html(title) + "</text>";
  svg += p.Axes("t [s]", y_label);
  svg += "<g clip-path=\"url(#" + clip + ")\">" + body + "</g>";
  svg += internal::Legend(legend, kLeft, legend_top, 3, 220);
  return svg + "</svg>\n";
}

// The unit of the joints when they share one, else "unit".
std::string JointUnit(const SimulationTrace& trace) {
  std::string unit;
  for (const SimulationTrace::Joint& j : trace.joints) {
    if (unit.empty()) unit = j.unit;
    if (unit != j.unit) return "rad or m";
  }
  return unit.empty() ? "rad" : unit;
}

}  // namespace

std::string RenderSimulationCsv(const SimulationTrace& trace) {
  std::string out = "# " + trace.stamp + "\n";
  out += "t_s,behaviour,qp_status";
  for (const SimulationTrace::Joint& j : trace.joints) {
    const std::string n = Column(j.name), u = j.unit.empty() ? "rad" : j.unit;
    out += ",q_" + n + "_" + u + ",qd_" + n + "_" + u + "_s,qdd_" + n + "_" + u + "_s2";
  }
  for (const SimulationTrace::Pair& p : trace.pairs) out += ",d_" + Column(p.label) + "_m";
  out += "\n";
  const auto at = [](const std::vector<double>& v, size_t k) {
    return k < v.size() ? internal::Exact(v[k]) : std::string("nan");
  };
  for (size_t k = 0; k < trace.time.size(); ++k) {
    out += internal::Exact(trace.time[k]);
    out += "," + Field(k < trace.behaviour.size() ? trace.behaviour[k] : "");
    out += "," + Field(k < trace.qp_status.size() ? trace.qp_status[k] : "");
    for (const SimulationTrace::Joint& j : trace.joints)
      out += "," + at(j.q, k) + "," + at(j.qd, k) + "," + at(j.qdd, k);
    for (const SimulationTrace::Pair& p : trace.pairs) out += "," + at(p.distance, k);
    out += "\n";
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> RenderSimulationFigures(
    const SimulationTrace& trace) {
  const std::string unit = JointUnit(trace);
  std::vector<Curve> q, qd, qdd;
  std::vector<Reference> limits;
  for (const SimulationTrace::Joint& j : trace.joints) {
    q.push_back({j.name, &j.q});
    qd.push_back({j.name, &j.qd});
    qdd.push_back({j.name, &j.qdd});
    limits.push_back({"limit-line", j.q_min, "position limits"});
    limits.push_back({"limit-line", j.q_max, "position limits"});
  }
  std::vector<std::pair<std::string, std::string>> out;
  out.emplace_back("positions.svg",
                   Figure(trace, "positions", "Joint positions q", "q [" + unit + "]", q, limits));
  out.emplace_back("velocities.svg", Figure(trace, "velocities", "Joint velocities sent q\xCC\x87",
                                            "q\xCC\x87 [" + unit + "/s]", qd, {}));
  out.emplace_back("accelerations.svg",
                   Figure(trace, "accelerations", "Joint accelerations q\xCC\x88",
                          "q\xCC\x88 [" + unit + "/s\xC2\xB2]", qdd, {}));
  if (!trace.pairs.empty()) {
    std::vector<Curve> d;
    for (const SimulationTrace::Pair& p : trace.pairs) d.push_back({p.label, &p.distance});
    std::vector<Reference> references = {{"zero-line", 0.0, "contact (d = 0)"}};
    if (trace.envelope_cartesian > 0.0)
      references.push_back({"envelope-line", trace.envelope_cartesian, "envelope e_c"});
    out.emplace_back("distances.svg", Figure(trace, "distances", "Distances to the obstacles",
                                             "d [m]", d, references));
  }
  return out;
}

std::string RenderSimulationHtml(const SimulationTrace& trace) {
  std::string body = "<h1>Simulation of " + Html(trace.case_name) + "</h1>";
  body += "<dl class=\"case-id\"><dt>case</dt><dd>" + Html(trace.case_file) + "</dd>";
  body += "<dt>run</dt><dd>" + Html(trace.stamp) + "</dd>";
  body += "<dt>period</dt><dd>" + Html(internal::Short(trace.dt)) + " s</dd>";
  body += "<dt>execution</dt><dd>" + Html(trace.execution) + "</dd>";
  body += "<dt>ASB</dt><dd>" + Html(trace.asb) + "</dd>";
  body += "<dt>task</dt><dd>" + Html(trace.task) + "</dd>";
  body += "<dt>steps</dt><dd>" + std::to_string(trace.time.size()) + "</dd></dl>";
  body +=
      "<p class=\"caveat\">A simulation shows one run of the reference controller; it is not a "
      "proof. The certificate comes from <code>ccert check</code>.</p>";
  if (!trace.notes.empty()) {
    body += "<ul class=\"notes\">";
    for (const std::string& n : trace.notes) body += "<li>" + Html(n) + "</li>";
    body += "</ul>";
  }
  body += "<h2>Summary</h2><table class=\"metrics\"><tr><th>metric</th><th>value</th></tr>";
  for (const auto& [name, value] : trace.metrics)
    body += "<tr><td><code>" + Html(name) + "</code></td><td>" + Html(internal::Short(value)) +
            "</td></tr>";
  body += "</table><p>Time series: <a href=\"simulation.csv\">simulation.csv</a>.</p>";
  body += "<h2>Figures</h2>";
  for (const auto& [name, svg] : RenderSimulationFigures(trace))
    body += "<figure class=\"plot\">" + svg + "<figcaption>" + Html(name) +
            " (shaded: steps at which the ASB was sent)</figcaption></figure>";
  const std::string style = R"css(
body { font-family: system-ui, sans-serif; max-width: 900px; margin: 24px auto; padding: 0 16px;
  color: #1d2330; }
.case-id { display: grid; grid-template-columns: max-content 1fr; gap: 2px 12px; }
.case-id dd { margin: 0; font-family: ui-monospace, monospace; }
.caveat { background: #fff7e0; border-left: 4px solid #b26a00; padding: 6px 12px; }
table.metrics td, table.metrics th { border-bottom: 1px solid #dde1e7; padding: 3px 10px;
  text-align: left; }
figure.plot svg { width: 100%; height: auto; }
)css";
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "style-src 'unsafe-inline'\"><title>ccert simulate: " +
         Html(trace.case_name) + "</title><style>" + style + "</style></head><body>" + body +
         "</body></html>\n";
}

}  // namespace ccert::reports
