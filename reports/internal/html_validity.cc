#include "reports/internal/html_validity.h"

#include <cmath>
#include <optional>

#include "reports/internal/svg_plot.h"

namespace ccert::reports::internal {
namespace {

std::string UnitText(const std::string& quantity) {
  if (quantity == "distance") return "m";
  if (quantity == "velocity") return "rad/s";
  if (quantity == "acceleration") return "rad/s²";
  if (quantity == "jerk") return "rad/s³";
  return "rad";
}

std::string UnitKey(const std::string& quantity) {
  if (quantity == "distance") return "m";
  if (quantity == "velocity") return "rad_per_s";
  if (quantity == "acceleration") return "rad_per_s2";
  if (quantity == "jerk") return "rad_per_s3";
  return "rad";
}

std::string Cell(const Json& e, const std::string& key) {
  const std::optional<double> v = Number(e, key);
  return v ? Short(*v) : "—";
}

const char* StatusTone(const std::string& status) {
  if (status == "valid") return "good";
  if (status == "invalid") return "bad";
  return "warn";
}

// The motion of the entry's attaining period against its limit, the allowed violation and
// the sound bound (y in the quantity's unit, x in ms).
std::string MotionSvg(const AnalysisView& a, const Json& e, std::vector<std::string>* notes) {
  const Json* motion = FindObject(e, "in_period_motion");
  const std::string quantity = String(e, "quantity");
  const std::string u = "_" + UnitKey(quantity);
  if (motion == nullptr) {
    notes->push_back("No in-period motion for " + String(e, "estate_constraint") + ".");
    return "";
  }
  std::vector<double> t = NumbersOrNaN(*motion, "time_s");
  const std::vector<double> v = NumbersOrNaN(*motion, "value" + u);
  for (double& x : t) x *= 1e3;
  const std::optional<double> limit = Number(e, "limit" + u);
  const std::optional<double> allowed = Number(e, "allowed_violation" + u);
  const std::optional<double> bound = Number(e, "violation_bound" + u);
  const bool upper = String(e, "estate_constraint").find("lower") == std::string::npos;
  const double side = upper ? 1.0 : -1.0;
  Range x, y;
  for (size_t k = 0; k < t.size() && k < v.size(); ++k) {
    x.Include(t[k]);
    y.Include(v[k]);
  }
  if (x.empty || y.empty || !limit) {
    notes->push_back("The in-period motion of " + String(e, "estate_constraint") +
                     " has no finite values to draw.");
    return "";
  }
  y.Include(*limit);
  if (allowed && std::isfinite(*allowed)) y.Include(*limit + side * *allowed);
  if (bound && std::isfinite(*bound)) y.Include(*limit + side * *bound);
  x.Pad(0.02);
  y.Pad(0.08);
  constexpr double kWidth = 600, kLeft = 90, kTop = 14, kPlotW = 490, kPlotH = 200;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, x, y);
  const std::string id = "validity-" + std::to_string(a.index);
  std::vector<LegendEntry> legend;
  std::string body;
  std::vector<size_t> idx;
  for (size_t k = 0; k < t.size() && k < v.size(); ++k) idx.push_back(k);
  body +=
      "<path class=\"validity-motion\" data-item=\"motion\" d=\"" + p.PathData(t, v, idx) + "\"/>";
  legend.push_back(
      {"motion", LineSwatch("validity-motion"), Html(quantity + " over the worst period found")});
  body += p.HorizontalLine("limit-line", *limit);
  legend.push_back({"limit", LineSwatch("limit-line"), Html("limit " + Short(*limit))});
  if (allowed && std::isfinite(*allowed) && *allowed > 0.0) {
    body += p.HorizontalLine("validity-allowed", *limit + side * *allowed);
    legend.push_back({"allowed", LineSwatch("validity-allowed"),
                      Html("allowed (envelope " + Short(*allowed) + ")")});
  }
  if (bound && std::isfinite(*bound) && *bound > 0.0) {
    body += p.HorizontalLine("validity-bound", *limit + side * *bound);
    legend.push_back({"bound", LineSwatch("validity-bound"),
                      Html("proved bound (" + Short(*bound) + " past the limit)")});
  }
  const double legend_top = kTop + kPlotH + 48;
  const double height = legend_top + LegendRows(legend.size(), 2) * 20.0 + 6;
  std::string svg = "<svg class=\"validity-plot\" id=\"" + id + "\" viewBox=\"0 0 " +
                    Coord(kWidth) + " " + Coord(height) + "\" role=\"img\"><title>" +
                    Html(String(e, "estate_constraint")) + " inside one period</title><defs>" +
                    p.ClipPath("clip-" + id) + "</defs>";
  svg += p.Axes("time in the period [ms]", quantity + " [" + UnitText(quantity) + "]");
  svg += "<g clip-path=\"url(#clip-" + id + ")\">" + body + "</g>";
  svg += Legend(legend, kLeft, legend_top, 2, 255);
  return svg + "</svg>";
}

}  // namespace

const char* const kValidityStyle =
    R"css(svg .validity-motion { fill: none; stroke: #1f3a93; stroke-width: 2; }
svg .validity-allowed { stroke: #a86400; stroke-width: 1.2; stroke-dasharray: 2 3; }
svg .validity-bound { stroke: #6a3d9a; stroke-width: 1.2; stroke-dasharray: 8 3; }
.validity td.tone-good { color: var(--good); } .validity td.tone-bad { color: var(--bad); }
.validity td.tone-warn { color: var(--warn); }
)css";

std::string ValidityDetails(const AnalysisView& a, std::vector<std::string>* notes) {
  const Json& entries = Array(*a.node, "validity");
  if (entries.empty()) return "";
  std::string s =
      "<h3>E-state limits between samples</h3><table class=\"details validity\"><tr><th>e-state "
      "constraint</th><th>execution</th><th>status</th><th>bound (closed loop)</th><th>bound "
      "(one period, Def. 2)</th><th>attained</th><th>allowed</th><th>protected by</th></tr>";
  const Json* worst = nullptr;
  double worst_value = -INFINITY;
  for (const Json& e : entries) {
    const std::string quantity = String(e, "quantity");
    const std::string u = "_" + UnitKey(quantity);
    const std::string status = String(e, "status", "unknown");
    std::string by;
    for (const std::string& r : Strings(e, "protected_by"))
      by += (by.empty() ? "" : ", ") + Code(r);
    s += "<tr><td>" + Code(String(e, "estate_constraint")) + "</td><td>" +
         Html(String(e, "execution")) + "</td><td class=\"tone-" + StatusTone(status) + "\">" +
         Html(status) + " (" + Html(String(e, "evidence")) + ")</td><td>" +
         Cell(e, "violation_bound" + u) + " " + Html(UnitText(quantity)) + "</td><td>" +
         Cell(e, "one_period_violation_bound" + u) + "</td><td>" +
         Cell(e, "attained_violation" + u) + "</td><td>" + Cell(e, "allowed_violation" + u) +
         "</td><td>" + (by.empty() ? "—" : by) + "</td></tr>";
    const std::optional<double> attained = Number(e, "attained_violation" + u);
    if (quantity == "position" && attained && std::isfinite(*attained) && *attained > worst_value) {
      worst_value = *attained;
      worst = &e;
    }
  }
  s += "</table>";
  for (const Json& e : entries)
    if (const std::string note = String(e, "note"); !note.empty())
      s += "<p class=\"note\">" + Code(String(e, "estate_constraint")) + ": " + Html(note) + "</p>";
  if (worst != nullptr) {
    const std::string svg = MotionSvg(a, *worst, notes);
    if (!svg.empty())
      s += "<h3>Worst period found</h3><figure class=\"plot\">" + svg +
           "<figcaption>The position over the period from an instant-safe state that passes " +
           Code(String(*worst, "estate_constraint")) +
           " the most (found by the analysis and re-checked; a lower bound of the worst). The "
           "dashed lines are the limit, the proved bound over every reachable period and the "
           "envelope the case allows.</figcaption></figure>";
  } else {
    notes->push_back("No position limit with an attaining period: no in-period plot.");
  }
  return s;
}

}  // namespace ccert::reports::internal
