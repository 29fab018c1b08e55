#include "reports/internal/html_coupled.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "reports/internal/svg_plot.h"

namespace ccert::reports::internal {
namespace {

// How many joints get a colour of their own; further joints reuse them in turn.
constexpr size_t kJointColours = 8;

// One curve of a plot.
struct Curve {
  std::string item;       // data-item of its legend entry
  std::string css_class;  // of its path and swatch
  std::string label;      // legend text, escaped already
  const std::vector<double>* t;
  const std::vector<double>* values;
};

// One plot: several curves against time, and an optional horizontal reference line.
struct PlotSpec {
  std::string key;      // data-series, and the end of the id
  std::string title;    // plain text
  std::string y_label;  // plain text
  std::vector<Curve> curves;
  std::optional<double> reference;
  std::string reference_label;  // plain text
};

std::string CurvesSvg(const AnalysisView& a, const PlotSpec& s, const std::string& x_label) {
  Range x, y;
  for (const Curve& c : s.curves) {
    const size_t n = std::min(c.t->size(), c.values->size());
    for (size_t k = 0; k < n; ++k) {
      if (!std::isfinite((*c.values)[k])) continue;
      x.Include((*c.t)[k]);
      y.Include((*c.values)[k]);
    }
  }
  if (x.empty || y.empty) return "";
  if (s.reference) y.Include(*s.reference);
  x.Pad(0.02);
  y.Pad(0.08);
  constexpr double kWidth = 600, kLeft = 70, kTop = 14, kPlotW = 510, kPlotH = 170;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, x, y);
  const std::string id = "series-" + std::to_string(a.index) + "-" + s.key;
  const std::string clip = "clip-" + id;
  std::vector<LegendEntry> legend;
  std::string body;
  if (s.reference) {
    body += p.HorizontalLine("limit-line", *s.reference);
    legend.push_back({"reference", LineSwatch("limit-line"), Html(s.reference_label)});
  }
  std::vector<LegendEntry> drawn;
  for (const Curve& c : s.curves) {
    const std::vector<size_t> idx = DecimateIndices(c.values->size(), {c.values}, kMaxDrawnPoints);
    const std::string d = p.PathData(*c.t, *c.values, idx);
    if (d.empty()) continue;
    body += "<path class=\"" + c.css_class + "\" data-item=\"" + c.item + "\" d=\"" + d + "\"/>";
    drawn.push_back({c.item, LineSwatch(c.css_class), c.label});
  }
  legend.insert(legend.begin(), drawn.begin(), drawn.end());
  const double legend_top = kTop + kPlotH + 48;
  const double height = legend_top + LegendRows(legend.size(), 2) * 20.0 + 6;
  std::string svg = "<svg class=\"time-series\" id=\"" + id + "\" data-series=\"" + s.key +
                    "\" data-pair=\"" + Html(a.coupled->pair) + "\" viewBox=\"0 0 " +
                    Coord(kWidth) + " " + Coord(height) + "\" role=\"img\"><title>" +
                    Html(s.title) + " of the witness</title><defs>" + p.ClipPath(clip) + "</defs>";
  svg += p.Axes(x_label, s.y_label);
  svg += "<g clip-path=\"url(#" + clip + ")\">" + body + "</g>";
  svg += Legend(legend, kLeft, legend_top, 2, 255);
  return svg + "</svg>";
}

std::string JointClass(size_t i) {
  return "coupled-line coupled-joint-" + std::to_string(i % kJointColours);
}

}  // namespace

const char* const kCoupledStyle = R"css(svg .coupled-line { fill: none; stroke-width: 1.6; }
svg .coupled-distance { stroke: #1f3a93; } svg .coupled-approach { stroke: #1f3a93; }
svg .coupled-allowed { stroke: #b00020; stroke-dasharray: 6 3; }
svg .coupled-absorbable { stroke: #2e9e4f; stroke-dasharray: 2 3; }
svg .coupled-joint-0 { stroke: #1f3a93; } svg .coupled-joint-1 { stroke: #d7263d; }
svg .coupled-joint-2 { stroke: #2e9e4f; } svg .coupled-joint-3 { stroke: #f08c00; }
svg .coupled-joint-4 { stroke: #6a3d9a; } svg .coupled-joint-5 { stroke: #17becf; }
svg .coupled-joint-6 { stroke: #8c564b; } svg .coupled-joint-7 { stroke: #555; }
)css";

std::optional<double> InferredPeriod(const CoupledWitnessData& w) {
  // Candidates from the steps that move a joint clearly; the median, then checked on every step.
  std::vector<double> candidates;
  for (size_t j = 0; j < w.joints.size(); ++j) {
    const std::vector<double>&q = w.q[j], &u = w.u[j];
    for (size_t k = 0; k < u.size() && k + 1 < q.size(); ++k) {
      const double dq = q[k + 1] - q[k];
      if (std::isfinite(dq) && std::isfinite(u[k]) && std::abs(u[k]) > 1e-9 && std::abs(dq) > 1e-12)
        candidates.push_back(dq / u[k]);
    }
  }
  if (candidates.empty()) return std::nullopt;
  std::nth_element(candidates.begin(), candidates.begin() + candidates.size() / 2,
                   candidates.end());
  const double dt = candidates[candidates.size() / 2];
  if (!(dt > 0) || !std::isfinite(dt)) return std::nullopt;
  for (size_t j = 0; j < w.joints.size(); ++j) {
    const std::vector<double>&q = w.q[j], &u = w.u[j];
    for (size_t k = 0; k < u.size() && k + 1 < q.size(); ++k) {
      if (!std::isfinite(q[k]) || !std::isfinite(q[k + 1]) || !std::isfinite(u[k])) continue;
      if (std::abs(q[k] + u[k] * dt - q[k + 1]) > 1e-9 * (1.0 + std::abs(q[k + 1])))
        return std::nullopt;
    }
  }
  return dt;
}

std::string CoupledOverTime(const AnalysisView& a, std::vector<std::string>* notes) {
  if (!a.coupled) return "";
  const CoupledWitnessData& w = *a.coupled;
  const size_t n = w.distance.size();
  if (n == 0) {
    notes->push_back("The witness has no states: no time series.");
    return "";
  }
  const std::optional<double> dt = InferredPeriod(w);
  const std::string x_label =
      dt ? "t = step \xC3\x97 \xCE\xB4t [s], \xCE\xB4t = " + Significant(*dt, kCaptionDigits) +
               " s inferred from q and u"
         : "step";
  if (!dt)
    notes->push_back(
        "No single period \xCE\xB4t explains the witness's q and u (q(k+1) = q(k) + u(k) "
        "\xCE\xB4t): the time series run against the step.");
  std::vector<double> t_states(n), t_controls;
  for (size_t k = 0; k < n; ++k) t_states[k] = static_cast<double>(k) * dt.value_or(1.0);
  size_t controls = 0;
  for (const std::vector<double>& u : w.u) controls = std::max(controls, u.size());
  t_controls.resize(controls);
  for (size_t k = 0; k < controls; ++k) t_controls[k] = static_cast<double>(k) * dt.value_or(1.0);

  std::vector<PlotSpec> specs;
  specs.push_back({"distance",
                   "distance",
                   "distance d [m]",
                   {{"distance", "coupled-line coupled-distance",
                     "signed distance of " + Html(w.pair), &t_states, &w.distance}},
                   0.0,
                   "contact (d = 0)"});
  specs.push_back({"speeds",
                   "approach speed",
                   "speed [m/s]",
                   {{"approach", "coupled-line coupled-approach", "approach speed J_AB q\xCC\x87",
                     &t_states, &w.approach},
                    {"allowed", "coupled-line coupled-allowed", "allowed by F_O: d/\xCE\xB4t",
                     &t_states, &w.allowed},
                    {"absorbable", "coupled-line coupled-absorbable",
                     "absorbable in one braking step", &t_states, &w.absorbable}},
                   std::nullopt,
                   ""});
  PlotSpec positions{"q", "joint positions", "q [rad]", {}, std::nullopt, ""};
  PlotSpec commands{"u", "joint controls", "u [rad/s]", {}, std::nullopt, ""};
  for (size_t j = 0; j < w.joints.size(); ++j) {
    positions.curves.push_back(
        {"q-" + Html(w.joints[j]), JointClass(j), "q " + Html(w.joints[j]), &t_states, &w.q[j]});
    commands.curves.push_back(
        {"u-" + Html(w.joints[j]), JointClass(j), "u " + Html(w.joints[j]), &t_controls, &w.u[j]});
  }
  specs.push_back(std::move(positions));
  specs.push_back(std::move(commands));

  std::string out = "<div class=\"series-grid\">";
  for (const PlotSpec& s : specs) {
    const std::string svg = CurvesSvg(a, s, x_label);
    if (svg.empty()) {
      notes->push_back("The witness has no finite " + s.key + " values to plot.");
      continue;
    }
    out += "<figure class=\"plot\">" + svg + "</figure>";
  }
  return out +
         "</div><p class=\"series-caption\">The pair's signed distance d, its approach speed "
         "J_AB q\xCC\x87 against the speed F_O admits for the next step (d/\xCE\xB4t) and the "
         "speed one step of full joint deceleration can take off, and every joint's position "
         "and control u(k) = q\xCC\x87(k+1), applied from step k. " +
         std::string(dt ? "Time is step \xC3\x97 \xCE\xB4t, with \xCE\xB4t computed here from "
                          "the witness's q and u (q(k+1) = q(k) + u(k) \xCE\xB4t)."
                        : "Time is the step index.") +
         "</p>";
}

}  // namespace ccert::reports::internal
