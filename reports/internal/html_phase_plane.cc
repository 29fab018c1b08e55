#include "reports/internal/html_phase_plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ccert::reports::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A boundary closed along the position limit it starts at.
std::optional<std::vector<PhasePoint>> IvsPolygon(const PhaseCurveData& boundary) {
  std::vector<PhasePoint> polygon = {{boundary.q.front(), 0}};
  for (size_t i = 0; i < boundary.q.size(); ++i) polygon.push_back({boundary.q[i], boundary.qd[i]});
  polygon.push_back({boundary.q.front(), boundary.qd.back()});
  for (const PhasePoint& pt : polygon)
    if (!pt.Finite()) return std::nullopt;
  return polygon;
}

// The start and final state of the witness: its states, else its initial_state and final_state.
std::pair<PhasePoint, PhasePoint> WitnessEnds(const AnalysisView& a) {
  if (a.series) {
    const WitnessData& w = *a.series;
    return {{w.q.front(), w.qd.front()}, {w.q.back(), w.qd.back()}};
  }
  static const Json kNoState;
  const auto point = [&](const char* key) {
    const Json* s = Find(a.witness, key);
    const Json& state = s != nullptr ? *s : kNoState;
    return PhasePoint{Number(state, "q_rad").value_or(kNaN),
                      Number(state, "qd_rad_per_s").value_or(kNaN)};
  };
  if (a.witness == nullptr) return {{kNaN, kNaN}, {kNaN, kNaN}};
  return {point("initial_state"), point("final_state")};
}

// What the plot shows: the limits, the witness, the phase_plane and the witness's ends, padded.
std::optional<std::pair<Range, Range>> Extent(const AnalysisView& a, const JointLimits& l,
                                              const std::pair<PhasePoint, PhasePoint>& ends) {
  Range x, y;
  for (const auto& v : {l.q_min, l.q_max})
    if (v) x.Include(*v);
  for (const auto& v : {l.qd_min, l.qd_max})
    if (v) y.Include(*v);
  if (a.series) {
    for (double v : a.series->q) x.Include(v);
    for (double v : a.series->qd) y.Include(v);
  }
  if (a.phase_plane) {
    for (double v : a.phase_plane->q) x.Include(v);
    for (double v : a.phase_plane->lower) y.Include(v);
    for (double v : a.phase_plane->upper) y.Include(v);
  }
  for (const PhasePoint& pt : {ends.first, ends.second}) {
    x.Include(pt.q);
    y.Include(pt.qd);
  }
  if (x.empty || y.empty) return std::nullopt;
  x.Pad(0.06);
  y.Pad(0.08);
  return std::pair{x, y};
}

// What goes into the clipped plot area, and the legend entries that explain it, in order.
struct Drawing {
  std::string body;
  std::vector<LegendEntry> legend;
};

void DrawInstantSafeBox(const PlotArea& p, const AnalysisView& a, const JointLimits& l,
                        Drawing* out, std::vector<std::string>* notes) {
  const bool has_box =
      l.q_min && l.q_max && l.qd_min && l.qd_max && *l.q_min < *l.q_max && *l.qd_min < *l.qd_max;
  if (has_box) {
    out->body += "<rect class=\"instant-safe-box\" x=\"" + Coord(p.X(*l.q_min)) + "\" y=\"" +
                 Coord(p.Y(*l.qd_max)) + "\" width=\"" + Coord(p.X(*l.q_max) - p.X(*l.q_min)) +
                 "\" height=\"" + Coord(p.Y(*l.qd_min) - p.Y(*l.qd_max)) + "\"/>";
    out->legend.push_back({"instant-safe-box", RectSwatch("instant-safe-box"),
                           "instant-safe S<tspan baseline-shift=\"sub\">A</tspan> (position and "
                           "velocity limits)"});
  } else if (a.limits) {
    notes->push_back(
        "The joint limits lack a finite position or velocity bound: the "
        "instant-safe box is not drawn, only the limits given.");
  }
}

// Returns whether the region is drawn.
bool DrawAdmissibleRegion(const PlotArea& p, const AnalysisView& a, Drawing* out,
                          std::vector<std::string>* notes) {
  if (!a.phase_plane) {
    notes->push_back(
        "The report has no phase_plane for this analysis: the admissible region "
        "is not drawn.");
    return false;
  }
  const PhasePlaneData& pp = *a.phase_plane;
  std::vector<size_t> every(pp.q.size());
  for (size_t i = 0; i < every.size(); ++i) every[i] = i;
  const std::string d = p.BandPath(pp.q, pp.lower, pp.upper, every);
  if (d.empty()) {
    notes->push_back("The phase_plane holds no grid point with a non-empty admissible set.");
    return false;
  }
  std::string label;
  if (a.evidence == "proved") {
    label = "proved invariant";
    if (pp.evidence == "sampled") label += " (boundary sampled on the grid)";
  } else {
    label = "admissible set non-empty (sampled";
    if (pp.qdd) label += " at q\xCC\x88 = " + Significant(*pp.qdd, kCaptionDigits);
    label += ")";
  }
  out->body += "<path class=\"admissible-region\" data-evidence=\"" + Html(a.evidence) + "\" d=\"" +
               d + "\"/>";
  out->legend.push_back({"admissible-region", RectSwatch("admissible-region"), Html(label)});
  return true;
}

std::string PolygonPath(const PlotArea& p, const std::vector<PhasePoint>& polygon) {
  std::string d;
  for (const PhasePoint& pt : polygon)
    d += (d.empty() ? "M" : " L") + Coord(p.X(pt.q)) + " " + Coord(p.Y(pt.qd));
  return d + " Z";
}

// Returns whether the region is drawn.
bool DrawIvsRegion(const PlotArea& p, const AnalysisView& a, const JointLimits& l,
                   const ContinuousIvsRegion& ivs, bool admissible_drawn, Drawing* out,
                   std::vector<std::string>* notes) {
  if (ivs.polygons.empty()) {
    notes->push_back(!a.limits ? "The report gives no joint limits for this analysis: neither the "
                                 "instant-safe box nor the inevitable-violation region is drawn."
                     : a.phase_plane
                         ? "The joint limits lack a position limit or a braking acceleration: the "
                           "inevitable-violation region is not drawn."
                         : "The report gives no phase_plane for this analysis: the "
                           "inevitable-violation region is not drawn.");
    return false;
  }
  std::string d;
  for (const std::vector<PhasePoint>& polygon : ivs.polygons)
    d += (d.empty() ? "" : " ") + PolygonPath(p, polygon);
  out->body += "<path class=\"ivs-region\" d=\"" + d + "\"/>";
  std::string label = "inevitable violation (continuous braking bound)";
  if (l.qddd_min || l.qddd_max) label += "; jerk limits enlarge it";
  out->legend.push_back({"ivs-region", RectSwatch("ivs-region"), Html(label)});
  if (admissible_drawn)
    out->legend.push_back({"overlap", RectSwatch("admissible-region") + RectSwatch("ivs-region"),
                           "overlap: admitted, yet cannot stop in time"});
  return true;
}

void DrawLimitLines(const PlotArea& p, const JointLimits& l, Drawing* out) {
  bool any_limit_line = false;
  for (const auto& v : {l.q_min, l.q_max}) {
    if (!v || !std::isfinite(*v)) continue;
    out->body += p.VerticalLine("limit-line", *v);
    any_limit_line = true;
  }
  for (const auto& v : {l.qd_min, l.qd_max}) {
    if (!v || !std::isfinite(*v)) continue;
    out->body += p.HorizontalLine("limit-line", *v);
    any_limit_line = true;
  }
  if (any_limit_line) out->legend.push_back({"limit-line", LineSwatch("limit-line"), "limits"});
}

// The witness's path, where it enters the IVS region, its start and its final state.
void DrawWitness(const PlotArea& p, const AnalysisView& a,
                 const std::pair<PhasePoint, PhasePoint>& ends, std::optional<size_t> ivs_entry,
                 bool final_empty, Drawing* out) {
  if (a.series) {
    const WitnessData& w = *a.series;
    const std::vector<size_t> idx = DecimateIndices(w.q.size(), {&w.q, &w.qd}, kMaxDrawnPoints);
    const std::string d = p.PathData(w.q, w.qd, idx);
    if (!d.empty()) {
      out->body += "<path class=\"witness-path\" data-states=\"" + std::to_string(w.q.size()) +
                   "\" data-drawn=\"" + std::to_string(idx.size()) + "\" d=\"" + d + "\"/>";
      out->legend.push_back({"witness-path", LineSwatch("witness-path"),
                             "witness trajectory (" + std::to_string(w.q.size()) + " states)"});
    }
  }
  if (ivs_entry) {
    const double cx = p.X(a.series->q[*ivs_entry]), cy = p.Y(a.series->qd[*ivs_entry]);
    out->body += "<path class=\"witness-ivs-entry\" data-step=\"" + std::to_string(*ivs_entry) +
                 "\" d=\"M" + Coord(cx) + " " + Coord(cy - 7) + " L" + Coord(cx + 7) + " " +
                 Coord(cy) + " L" + Coord(cx) + " " + Coord(cy + 7) + " L" + Coord(cx - 7) + " " +
                 Coord(cy) + " Z\"/>";
    out->legend.push_back({"witness-ivs-entry",
                           "<path class=\"witness-ivs-entry\" d=\"M12 1 L18 7 L12 13 L6 7 Z\"/>",
                           "witness enters the inevitable-violation region"});
  }
  const auto& [start, final_point] = ends;
  if (start.Finite()) {
    out->body += "<circle class=\"witness-start\" cx=\"" + Coord(p.X(start.q)) + "\" cy=\"" +
                 Coord(p.Y(start.qd)) + "\" r=\"6\"/>";
    out->legend.push_back({"witness-start",
                           "<circle class=\"witness-start\" cx=\"12\" cy=\"7\" r=\"5\"/>",
                           "witness start \xCF\x83<tspan baseline-shift=\"sub\">0</tspan>"});
  }
  if (final_point.Finite()) {
    const double cx = p.X(final_point.q), cy = p.Y(final_point.qd);
    out->body += "<g class=\"witness-final\" data-empty=\"" +
                 std::string(final_empty ? "true" : "false") + "\"><path d=\"M" + Coord(cx - 7) +
                 " " + Coord(cy - 7) + " L" + Coord(cx + 7) + " " + Coord(cy + 7) + " M" +
                 Coord(cx - 7) + " " + Coord(cy + 7) + " L" + Coord(cx + 7) + " " + Coord(cy - 7) +
                 "\"/></g>";
    out->legend.push_back({"witness-final",
                           "<g class=\"witness-final\"><path d=\"M6 1 L18 13 M6 13 L18 1\"/></g>",
                           final_empty ? "final state: admissible set empty" : "final state"});
  }
}

std::string PhasePlaneSvg(const AnalysisView& a, const PlotArea& p, const Drawing& drawing,
                          double width) {
  const std::string id = "phase-plane-" + std::to_string(a.index);
  const std::string clip = "clip-pp-" + std::to_string(a.index);
  const int rows = LegendRows(drawing.legend.size(), 2);
  const double legend_top = p.top() + p.height() + 52;
  const double height = legend_top + rows * 20.0 + 8;
  std::string svg = "<svg class=\"phase-plane\" id=\"" + id + "\" data-joint=\"" +
                    Html(a.joint_name, "") + "\" viewBox=\"0 0 " + Coord(width) + " " +
                    Coord(height) + "\" role=\"img\" aria-labelledby=\"" + id +
                    "-title\"><title id=\"" + id + "-title\">Phase plane of " +
                    Html(a.joint_name, a.name) + "</title><defs>" + p.ClipPath(clip) + "</defs>";
  svg += p.Axes("q [rad]", "q\xCC\x87 [rad/s]");
  svg += "<g clip-path=\"url(#" + clip + ")\">" + drawing.body + "</g>";
  svg += Legend(drawing.legend, p.left(), legend_top, 2, 330);
  return svg + "</svg>";
}

std::string PhasePlaneCaption(const AnalysisView& a, const std::pair<PhasePoint, PhasePoint>& ends,
                              std::optional<size_t> ivs_entry, bool final_empty, bool ivs_drawn,
                              bool admissible_drawn) {
  std::string caption;
  if (a.series) {
    const WitnessData& w = *a.series;
    const auto number = [](double x) { return Significant(x, kCaptionDigits); };
    caption += "The witness (" + std::to_string(w.q.size()) +
               " states) starts at (q, q\xCC\x87) = (" + number(ends.first.q) + " rad, " +
               number(ends.first.qd) + " rad/s) and ends at (" + number(ends.second.q) + " rad, " +
               number(ends.second.qd) + " rad/s)";
    if (final_empty)
      caption += ", where the admissible set is empty (L = " + number(w.lower.back()) +
                 " > U = " + number(w.upper.back()) + " rad/s)";
    caption += ". ";
    if (ivs_entry) {
      caption += "It enters the inevitable-violation region (continuous braking bound) at step " +
                 std::to_string(*ivs_entry);
      if (a.dt) caption += " (t = " + number(static_cast<double>(*ivs_entry) * *a.dt) + " s)";
      caption +=
          ": from there no admissible control can stop the joint before its position limit. ";
    }
  }
  if (a.phase_plane && a.evidence != "proved")
    caption +=
        "The green region is where the admissible set is non-empty on a grid at q\xCC\x88 = " +
        (a.phase_plane->qdd ? Significant(*a.phase_plane->qdd, kCaptionDigits)
                            : std::string("(not given)")) +
        ": sampled evidence, not an invariant. ";
  if (ivs_drawn && admissible_drawn)
    caption +=
        "Where green and red overlap, the constraints admit states that cannot stop "
        "before the position limit even braking at full rate (continuous braking bound). ";
  if (a.series && a.series->q.size() > kMaxDrawnPoints)
    caption += "The path is decimated for drawing (first, last and extremes kept). ";
  return caption;
}

}  // namespace

bool PhasePoint::Finite() const { return std::isfinite(q) && std::isfinite(qd); }

ContinuousIvsRegion IvsRegionOf(const AnalysisView& a) {
  ContinuousIvsRegion out;
  if (!a.phase_plane) return out;
  for (const auto* boundary : {&a.phase_plane->ivs_towards_max, &a.phase_plane->ivs_towards_min})
    if (*boundary)
      if (auto polygon = IvsPolygon(**boundary)) out.polygons.push_back(std::move(*polygon));
  if (a.series && a.phase_plane->witness_ivs_entry &&
      *a.phase_plane->witness_ivs_entry < a.series->q.size())
    out.witness_entry = a.phase_plane->witness_ivs_entry;
  return out;
}

std::optional<PhasePlaneFigure> PhasePlane(const AnalysisView& a, std::vector<std::string>* notes) {
  const JointLimits l = a.limits.value_or(JointLimits{});
  const std::pair<PhasePoint, PhasePoint> ends = WitnessEnds(a);
  const std::optional<std::pair<Range, Range>> extent = Extent(a, l, ends);
  if (!extent) {
    notes->push_back(
        "No phase plane: the report gives neither joint limits nor a witness nor a "
        "phase_plane for this analysis.");
    return std::nullopt;
  }
  constexpr double kWidth = 760, kLeft = 80, kTop = 20, kPlotW = 640, kPlotH = 380;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, extent->first, extent->second);
  const ContinuousIvsRegion ivs = IvsRegionOf(a);
  const bool final_empty = a.series && a.series->lower.back() > a.series->upper.back();

  Drawing drawing;
  DrawInstantSafeBox(p, a, l, &drawing, notes);
  const bool admissible_drawn = DrawAdmissibleRegion(p, a, &drawing, notes);
  const bool ivs_drawn = DrawIvsRegion(p, a, l, ivs, admissible_drawn, &drawing, notes);
  DrawLimitLines(p, l, &drawing);
  DrawWitness(p, a, ends, ivs.witness_entry, final_empty, &drawing);
  return PhasePlaneFigure{
      PhasePlaneSvg(a, p, drawing, kWidth),
      PhasePlaneCaption(a, ends, ivs.witness_entry, final_empty, ivs_drawn, admissible_drawn)};
}

}  // namespace ccert::reports::internal
