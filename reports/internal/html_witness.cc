#include "reports/internal/html_witness.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

#include "reports/internal/svg_plot.h"

namespace ccert::reports::internal {
namespace {

struct SeriesSpec {
  std::string key;      // data-series
  std::string title;    // HTML, escaped already
  std::string y_label;  // plain text
  const std::vector<double>* values;
  const std::vector<double>* t;  // one per value [s] or [step]
  std::optional<double> lo_limit, hi_limit;
  std::string limits_label;
  bool band = false;  // draw [L, U] per state (u only)
};

// The data ranges of one series plot, padded; nullopt when nothing is finite.
std::optional<std::pair<Range, Range>> SeriesExtent(const WitnessData& w, const SeriesSpec& s,
                                                    const std::vector<double>& t_states) {
  Range x, y;
  for (double v : *s.t) x.Include(v);
  for (double v : *s.values) y.Include(v);
  if (s.lo_limit) y.Include(*s.lo_limit);
  if (s.hi_limit) y.Include(*s.hi_limit);
  if (s.band) {
    for (double v : t_states) x.Include(v);
    // Far bounds (F_P is 500 rad/s away mid-range at 2 ms) would flatten the plot; they are
    // clipped instead.
    const Range base = y;
    const double span = base.empty ? 1.0 : std::max(base.hi - base.lo, 1e-9);
    for (const std::vector<double>* b : {&w.lower, &w.upper})
      for (double v : *b)
        if (base.empty || (v > base.lo - span && v < base.hi + span)) y.Include(v);
  }
  if (x.empty || y.empty) return std::nullopt;
  x.Pad(0.02);
  y.Pad(0.08);
  return std::pair{x, y};
}

// The admissible interval [L, U] of every state as a band (into `body`) and a red bar at each
// of the first 50 states where it is empty (into `markers`, drawn unclipped).
void DrawAdmissibleBand(const PlotArea& p, const WitnessData& w,
                        const std::vector<double>& t_states, std::string* body,
                        std::string* markers, std::vector<LegendEntry>* legend) {
  const std::vector<size_t> idx =
      DecimateIndices(t_states.size(), {&w.lower, &w.upper}, kMaxDrawnPoints);
  const std::string d = p.BandPath(t_states, w.lower, w.upper, idx);
  if (!d.empty()) {
    *body += "<path class=\"admissible-band\" d=\"" + d + "\"/>";
    legend->push_back(
        {"admissible-band", RectSwatch("admissible-band"), "admissible interval [L, U]"});
  }
  constexpr size_t kMaxMarkers = 50;
  size_t empty_count = 0;
  const auto y_in_area = [&](double v) {
    return Coord(std::clamp(p.Y(v), p.top(), p.top() + p.height()));
  };
  for (size_t k = 0; k < t_states.size(); ++k) {
    if (!(w.lower[k] > w.upper[k])) continue;
    if (++empty_count > kMaxMarkers) continue;
    const std::string xs = Coord(p.X(t_states[k]));
    *markers += "<g class=\"empty-interval\" data-step=\"" + std::to_string(k) + "\"><line x1=\"" +
                xs + "\" y1=\"" + y_in_area(w.upper[k]) + "\" x2=\"" + xs + "\" y2=\"" +
                y_in_area(w.lower[k]) + "\"/><circle cx=\"" + xs + "\" cy=\"" +
                y_in_area(w.lower[k]) + "\" r=\"5\"/></g>";
  }
  if (empty_count > 0)
    legend->push_back({"empty-interval",
                       "<g class=\"empty-interval\"><line x1=\"12\" y1=\"0\" x2=\"12\" y2=\"14\"/>"
                       "<circle cx=\"12\" cy=\"3\" r=\"3\"/></g>",
                       "empty: L &gt; U (" + std::to_string(empty_count) + " state" +
                           (empty_count == 1 ? "" : "s") + ")"});
}

std::string SeriesSvg(const AnalysisView& a, const SeriesSpec& s,
                      const std::vector<double>& t_states, const std::string& x_label) {
  const WitnessData& w = *a.series;
  const std::optional<std::pair<Range, Range>> extent = SeriesExtent(w, s, t_states);
  if (!extent) return "";
  constexpr double kWidth = 600, kLeft = 70, kTop = 14, kPlotW = 510, kPlotH = 170;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, extent->first, extent->second);
  const std::string id = "series-" + std::to_string(a.index) + "-" + s.key;
  const std::string clip = "clip-" + id;
  std::vector<LegendEntry> legend;
  std::string body;
  std::string markers;  // drawn unclipped, so a marker on the plot edge stays whole
  if (s.band) DrawAdmissibleBand(p, w, t_states, &body, &markers, &legend);

  bool any_limit = false;
  for (const auto& v : {s.lo_limit, s.hi_limit}) {
    if (!v || !std::isfinite(*v)) continue;
    body += p.HorizontalLine("limit-line", *v);
    any_limit = true;
  }
  const std::vector<size_t> idx = DecimateIndices(s.values->size(), {s.values}, kMaxDrawnPoints);
  const std::string d = p.PathData(*s.t, *s.values, idx);
  if (!d.empty()) {
    body += "<path class=\"series-line\" d=\"" + d + "\"/>";
    legend.insert(legend.begin(), LegendEntry{"series-line", LineSwatch("series-line"), s.title});
  }
  if (any_limit) legend.push_back({"limit-line", LineSwatch("limit-line"), Html(s.limits_label)});

  const double legend_top = kTop + kPlotH + 48;
  const double height = legend_top + LegendRows(legend.size(), 2) * 20.0 + 6;
  std::string svg = "<svg class=\"time-series\" id=\"" + id + "\" data-series=\"" + s.key +
                    "\" data-joint=\"" + Html(a.joint_name, "") + "\" viewBox=\"0 0 " +
                    Coord(kWidth) + " " + Coord(height) + "\" role=\"img\">" + "<title>" + s.title +
                    " of the witness</title><defs>" + p.ClipPath(clip) + "</defs>";
  svg += p.Axes(x_label, s.y_label);
  svg += "<g clip-path=\"url(#" + clip + ")\">" + body + "</g>" + markers;
  svg += Legend(legend, kLeft, legend_top, 2, 255);
  return svg + "</svg>";
}

// The first state where the admissible interval is empty (L > U), or nullopt.
std::optional<size_t> FirstEmptyState(const WitnessData& w) {
  for (size_t k = 0; k < w.lower.size() && k < w.upper.size(); ++k)
    if (w.lower[k] > w.upper[k]) return k;
  return std::nullopt;
}

// L, U and u over the last kZoomSteps steps before the first empty state `empty`: the interval
// closing on the control. Far bounds are clipped as in SeriesExtent.
std::string ZoomSvg(const AnalysisView& a, size_t empty, double dt, const std::string& x_label) {
  const WitnessData& w = *a.series;
  const size_t first = empty > kZoomSteps ? empty - kZoomSteps : 0;
  std::vector<double> t, lower, upper, t_u, u;
  for (size_t k = first; k <= empty; ++k) {
    t.push_back(static_cast<double>(k) * dt);
    lower.push_back(w.lower[k]);
    upper.push_back(w.upper[k]);
    if (k < empty && k < w.u.size()) {
      t_u.push_back(static_cast<double>(k) * dt);
      u.push_back(w.u[k]);
    }
  }
  Range x, base;
  for (double v : t) x.Include(v);
  for (double v : u) base.Include(v);
  base.Include(lower.back());
  base.Include(upper.back());
  if (x.empty || base.empty) return "";
  Range y = base;
  const double span = std::max(base.hi - base.lo, 1e-9);
  for (const std::vector<double>* b : {&lower, &upper})
    for (double v : *b)
      if (v > base.lo - span && v < base.hi + span) y.Include(v);
  x.Pad(0.02);
  y.Pad(0.08);
  constexpr double kWidth = 760, kLeft = 70, kTop = 14, kPlotW = 670, kPlotH = 200;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, x, y);
  const std::string id = "zoom-" + std::to_string(a.index);
  std::vector<size_t> all(t.size()), all_u(t_u.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = k;
  for (size_t k = 0; k < all_u.size(); ++k) all_u[k] = k;
  std::vector<LegendEntry> legend;
  std::string body;
  if (const std::string d = p.BandPath(t, lower, upper, all); !d.empty()) {
    body += "<path class=\"admissible-band\" d=\"" + d + "\"/>";
    legend.push_back({"admissible-band", RectSwatch("admissible-band"), "admissible [L, U]"});
  }
  body += "<path class=\"bound-lower\" d=\"" + p.PathData(t, lower, all) + "\"/>";
  legend.push_back({"bound-lower", LineSwatch("bound-lower"), "lower bound L"});
  body += "<path class=\"bound-upper\" d=\"" + p.PathData(t, upper, all) + "\"/>";
  legend.push_back({"bound-upper", LineSwatch("bound-upper"), "upper bound U"});
  if (const std::string d = p.PathData(t_u, u, all_u); !d.empty()) {
    body += "<path class=\"series-line\" d=\"" + d + "\"/>";
    legend.push_back({"series-line", LineSwatch("series-line"), "control u"});
  }
  body += p.VerticalLine("empty-line", t.back());
  const auto y_in_area = [&](double v) {
    return Coord(std::clamp(p.Y(v), p.top(), p.top() + p.height()));
  };
  const std::string xs = Coord(p.X(t.back()));
  const std::string marker = "<g class=\"empty-interval\" data-step=\"" + std::to_string(empty) +
                             "\"><line x1=\"" + xs + "\" y1=\"" + y_in_area(upper.back()) +
                             "\" x2=\"" + xs + "\" y2=\"" + y_in_area(lower.back()) +
                             "\"/><circle cx=\"" + xs + "\" cy=\"" + y_in_area(lower.back()) +
                             "\" r=\"5\"/></g>";
  legend.push_back({"empty-interval",
                    "<g class=\"empty-interval\"><line x1=\"12\" y1=\"0\" x2=\"12\" y2=\"14\"/>"
                    "<circle cx=\"12\" cy=\"3\" r=\"3\"/></g>",
                    "empty: L &gt; U at step " + std::to_string(empty)});
  const double legend_top = kTop + kPlotH + 48;
  const double height = legend_top + LegendRows(legend.size(), 3) * 20.0 + 6;
  std::string svg = "<svg class=\"time-series zoom-before-empty\" id=\"" + id +
                    "\" data-series=\"zoom\" data-joint=\"" + Html(a.joint_name, "") +
                    "\" data-first-step=\"" + std::to_string(first) + "\" data-empty-step=\"" +
                    std::to_string(empty) + "\" viewBox=\"0 0 " + Coord(kWidth) + " " +
                    Coord(height) + "\" role=\"img\"><title>The admissible interval closing on " +
                    "the control before it is empty</title><defs>" + p.ClipPath("clip-" + id) +
                    "</defs>";
  svg += p.Axes(x_label, "L, U, u [rad/s]");
  svg += "<g clip-path=\"url(#clip-" + id + ")\">" + body + "</g>" + marker;
  svg += Legend(legend, kLeft, legend_top, 3, 220);
  return svg + "</svg>";
}

}  // namespace

std::string ZoomBeforeEmpty(const AnalysisView& a) {
  if (!a.series) return "";
  const std::optional<size_t> empty = FirstEmptyState(*a.series);
  // A short witness is already shown whole by the u plot.
  if (!empty || *empty <= kZoomSteps) return "";
  const bool has_dt = a.dt && *a.dt > 0;
  const double dt = has_dt ? *a.dt : 1.0;
  const std::string svg = ZoomSvg(a, *empty, dt, has_dt ? "t = step \xC3\x97 dt [s]" : "step");
  if (svg.empty()) return "";
  const auto at = [&](size_t k) {
    return has_dt ? "t = " + Significant(static_cast<double>(k) * dt, kCaptionDigits) + " s"
                  : "step " + std::to_string(k);
  };
  return "<figure class=\"plot zoom\">" + svg + "<figcaption>The last " +
         std::to_string(kZoomSteps) + " steps before the admissible set is empty (steps " +
         std::to_string(*empty - kZoomSteps) + " to " + std::to_string(*empty) + ", " +
         at(*empty - kZoomSteps) + " to " + at(*empty) +
         "): the lower bound L and the upper bound U on u close in on the control until L &gt; "
         "U and no control satisfies every constraint.</figcaption></figure>";
}

std::string WitnessOverTime(const AnalysisView& a, std::vector<std::string>* notes) {
  if (!a.series) return "";
  const WitnessData& w = *a.series;
  const bool has_dt = a.dt && *a.dt > 0;
  const double dt = has_dt ? *a.dt : 1.0;
  const std::string x_label = has_dt ? "t = step \xC3\x97 dt [s]" : "step";
  if (!has_dt)
    notes->push_back("The report gives no joint.dt_s: the time series run against the step.");
  std::vector<double> t_states(w.q.size()), t_controls(w.u.size());
  for (size_t k = 0; k < t_states.size(); ++k) t_states[k] = static_cast<double>(k) * dt;
  for (size_t k = 0; k < t_controls.size(); ++k) t_controls[k] = static_cast<double>(k) * dt;
  const JointLimits l = a.limits.value_or(JointLimits{});
  const std::vector<SeriesSpec> specs = {
      {"q", "q", "q [rad]", &w.q, &t_states, l.q_min, l.q_max, "position limits", false},
      {"qd", "q\xCC\x87", "q\xCC\x87 [rad/s]", &w.qd, &t_states, l.qd_min, l.qd_max,
       "velocity limits", false},
      {"qdd", "q\xCC\x88", "q\xCC\x88 [rad/s\xC2\xB2]", &w.qdd, &t_states, l.qdd_min, l.qdd_max,
       "acceleration limits", false},
      {"u", "control u", "u [rad/s]", &w.u, &t_controls, l.qd_min, l.qd_max, "velocity limits",
       true},
  };
  std::string out = "<div class=\"series-grid\">";
  for (const SeriesSpec& s : specs) {
    const std::string svg = SeriesSvg(a, s, t_states, x_label);
    if (svg.empty()) {
      notes->push_back("The witness has no finite " + s.key + " values to plot.");
      continue;
    }
    out += "<figure class=\"plot\">" + svg + "</figure>";
  }
  return out +
         "</div><p class=\"series-caption\">u(k) is the commanded velocity q\xCC\x87(k+1), "
         "applied from t = k dt; the band is the admissible interval [L, U] at each state, and "
         "a red bar marks a state where L &gt; U, i.e. no control satisfies every constraint.</p>";
}

}  // namespace ccert::reports::internal
