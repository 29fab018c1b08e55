#include "reports/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/internal/escape.h"
#include "reports/internal/number_text.h"
#include "reports/internal/svg_plot.h"

namespace ccert::reports {
namespace {

using json = nlohmann::json;
using internal::Coord;
using internal::PlotArea;
using internal::Range;
using internal::Short;
using internal::Significant;

std::string Html(std::string_view text) {
  return internal::Escape(text, internal::Escaping::kHtml);
}

constexpr int kCaptionDigits = 6;  // numbers in captions and the state of a witness
constexpr size_t kMaxDrawnPoints = 1500;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- Tolerant access: a missing key or a wrong type gives nothing, never an exception.

const json* Field(const json* object, const char* key) {
  if (object == nullptr || !object->is_object()) return nullptr;
  const auto it = object->find(key);
  return it == object->end() ? nullptr : &*it;
}

const json* Array(const json* value) {
  return value != nullptr && value->is_array() ? value : nullptr;
}

// report.json writes non-finite numbers as the strings "inf", "-inf", "nan".
std::optional<double> Number(const json* value) {
  if (value == nullptr) return std::nullopt;
  if (value->is_number()) return value->get<double>();
  if (value->is_string()) {
    const std::string& s = value->get_ref<const std::string&>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s == "nan") return kNaN;
  }
  return std::nullopt;
}

double NumberOrNaN(const json* value) { return Number(value).value_or(kNaN); }

// Strings as they are, other scalars as JSON text; null and absent give nothing.
std::optional<std::string> Text(const json* value) {
  if (value == nullptr || value->is_null()) return std::nullopt;
  if (value->is_string()) return value->get<std::string>();
  return value->dump();
}

std::vector<std::string> Texts(const json* value) {
  std::vector<std::string> out;
  if (const json* a = Array(value)) {
    for (const json& item : *a)
      if (std::optional<std::string> t = Text(&item)) out.push_back(*t);
  }
  return out;
}

std::string Esc(const std::optional<std::string>& text, std::string_view fallback = "") {
  return Html(text ? std::string_view(*text) : fallback);
}

// ---- What one analysis holds, read once.

struct JointLimits {
  std::optional<double> q_min, q_max, qd_min, qd_max, qdd_min, qdd_max, qddd_min, qddd_max;
};

struct WitnessData {
  std::vector<double> q, qd, qdd, lower, upper;  // per state σ_0 … σ_N; NaN where absent
  std::vector<double> u;                         // per control u_0 … u_{N−1}
};

struct PhasePlaneData {
  std::vector<double> q, lower, upper;  // NaN where the report has null
  std::optional<double> qdd;
  std::optional<std::string> evidence;
};

struct Point {
  double q = kNaN, qd = kNaN;
  bool Finite() const { return std::isfinite(q) && std::isfinite(qd); }
};

struct Analysis {
  size_t index = 0;
  const json* node = nullptr;  // the analysis object itself
  std::string name, verdict, evidence;
  std::optional<std::string> kind, joint_name;
  std::optional<JointLimits> limits;
  std::optional<double> dt;
  const json* witness = nullptr;
  std::optional<WitnessData> series;
  std::optional<PhasePlaneData> phase_plane;
};

// An infinite limit bounds nothing that can be drawn: it reads as no limit.
std::optional<double> Limit(const json* limits, const char* key) {
  const std::optional<double> v = Number(Field(limits, key));
  return v && std::isfinite(*v) ? v : std::nullopt;
}

JointLimits ReadLimits(const json* l) {
  JointLimits out;
  out.q_min = Limit(l, "q_min_rad");
  out.q_max = Limit(l, "q_max_rad");
  out.qd_min = Limit(l, "qd_min_rad_per_s");
  out.qd_max = Limit(l, "qd_max_rad_per_s");
  out.qdd_min = Limit(l, "qdd_min_rad_per_s2");
  out.qdd_max = Limit(l, "qdd_max_rad_per_s2");
  out.qddd_min = Limit(l, "qddd_min_rad_per_s3");
  out.qddd_max = Limit(l, "qddd_max_rad_per_s3");
  return out;
}

std::optional<WitnessData> ReadSeries(const json* witness) {
  const json* states = Array(Field(witness, "states"));
  if (states == nullptr || states->empty()) return std::nullopt;
  WitnessData w;
  for (const json& s : *states) {
    w.q.push_back(NumberOrNaN(Field(&s, "q_rad")));
    w.qd.push_back(NumberOrNaN(Field(&s, "qd_rad_per_s")));
    w.qdd.push_back(NumberOrNaN(Field(&s, "qdd_rad_per_s2")));
    w.lower.push_back(NumberOrNaN(Field(&s, "admissible_lower_rad_per_s")));
    w.upper.push_back(NumberOrNaN(Field(&s, "admissible_upper_rad_per_s")));
  }
  if (const json* controls = Array(Field(witness, "controls_rad_per_s")))
    for (const json& u : *controls) w.u.push_back(NumberOrNaN(&u));
  return w;
}

std::optional<PhasePlaneData> ReadPhasePlane(const json* pp) {
  const json* q = Array(Field(pp, "q_rad"));
  if (q == nullptr) return std::nullopt;
  const json* lower = Array(Field(pp, "qd_lower_rad_per_s"));
  const json* upper = Array(Field(pp, "qd_upper_rad_per_s"));
  PhasePlaneData out;
  for (size_t i = 0; i < q->size(); ++i) {
    out.q.push_back(NumberOrNaN(&(*q)[i]));
    out.lower.push_back(lower != nullptr && i < lower->size() ? NumberOrNaN(&(*lower)[i]) : kNaN);
    out.upper.push_back(upper != nullptr && i < upper->size() ? NumberOrNaN(&(*upper)[i]) : kNaN);
  }
  out.qdd = Number(Field(pp, "qdd_rad_per_s2"));
  out.evidence = Text(Field(pp, "evidence"));
  return out;
}

Analysis ReadAnalysis(const json& a, size_t index) {
  Analysis out;
  out.index = index;
  out.node = &a;
  out.name = Text(Field(&a, "name")).value_or("analysis " + std::to_string(index + 1));
  out.verdict = Text(Field(&a, "verdict")).value_or("");
  out.evidence = Text(Field(&a, "evidence")).value_or("");
  out.kind = Text(Field(&a, "kind"));
  const json* joint = Field(&a, "joint");
  if (joint != nullptr && joint->is_object()) {
    out.joint_name = Text(Field(joint, "name"));
    out.dt = Number(Field(joint, "dt_s"));
    if (const json* l = Field(joint, "limits"); l != nullptr && l->is_object())
      out.limits = ReadLimits(l);
  }
  const json* w = Field(&a, "witness");
  if (w != nullptr && w->is_object()) {
    out.witness = w;
    out.series = ReadSeries(w);
    if (!out.joint_name) out.joint_name = Text(Field(w, "joint"));
  }
  out.phase_plane = ReadPhasePlane(Field(&a, "phase_plane"));
  return out;
}

// ---- Verdicts.

const char* Tone(std::string_view verdict) {
  if (verdict == "certified" || verdict == "certified_with_asb") return "good";
  if (verdict == "incompatible" || verdict == "asb_required" || verdict == "invalid") return "bad";
  if (verdict == "inconclusive") return "warn";
  return "unknown";
}

// What each overall verdict means for the reader (DESIGN.md §6).
const char* VerdictMeaning(std::string_view verdict) {
  if (verdict == "certified")
    return "Every analysis proved the constraint set safe by construction (exit code 0).";
  if (verdict == "certified_with_asb")
    return "Safe with the configured Alternative Safe Behaviour, which was verified (exit code 0).";
  if (verdict == "incompatible")
    return "A conflict was falsified with a replayed witness, and a known reformulation removes "
           "it (exit code 1).";
  if (verdict == "asb_required")
    return "A conflict was falsified, or compatibility could not be proved, and no reformulation "
           "is known: an Alternative Safe Behaviour must be configured and verified (exit code 1).";
  if (verdict == "invalid")
    return "A control constraint does not keep its e-state constraint between samples (exit "
           "code 1).";
  if (verdict == "inconclusive")
    return "Nothing conclusive: some analysis could neither prove nor falsify (exit code 3).";
  return "This verdict is not one of those DESIGN.md \xC2\xA7"
         "6 defines.";
}

bool IsFinding(const Analysis& a) { return std::string_view(Tone(a.verdict)) != "good"; }

std::string Badge(std::string_view verdict) {
  return "<span class=\"badge tone-" + std::string(Tone(verdict)) + "\">" +
         (verdict.empty() ? std::string("(no verdict)") : Html(verdict)) + "</span>";
}

std::string Missing(std::string_view what) { return "<p class=\"missing\">" + Html(what) + "</p>"; }

std::string Code(std::string_view text) { return "<code>" + Html(text) + "</code>"; }

// ---- Phase plane.

// Continuous braking bound: a state moving towards a position limit that cannot stop before it
// even at full deceleration (q + q̇²/(2|q̈_m|) > q_M, and the mirror for q̇ < 0).
bool InContinuousIvs(const JointLimits& l, double q, double qd) {
  if (qd > 0 && l.q_max && l.qdd_min && *l.qdd_min < 0)
    return q + qd * qd / (2 * -*l.qdd_min) > *l.q_max;
  if (qd < 0 && l.q_min && l.qdd_max && *l.qdd_max > 0)
    return q - qd * qd / (2 * *l.qdd_max) < *l.q_min;
  return false;
}

struct LegendEntry {
  std::string item;    // data-item
  std::string swatch;  // SVG drawn in a 24 × 14 box at the origin
  std::string label;   // already escaped
};

std::string Legend(const std::vector<LegendEntry>& entries, double x0, double y0, int columns,
                   double column_width) {
  std::string s = "<g class=\"legend\">";
  for (size_t i = 0; i < entries.size(); ++i) {
    const double x = x0 + static_cast<double>(i % static_cast<size_t>(columns)) * column_width;
    const double y = y0 + static_cast<double>(i / static_cast<size_t>(columns)) * 20.0;
    s += "<g class=\"legend-item\" data-item=\"" + entries[i].item + "\" transform=\"translate(" +
         Coord(x) + " " + Coord(y) + ")\">" + entries[i].swatch + "<text x=\"32\" y=\"11\">" +
         entries[i].label + "</text></g>";
  }
  return s + "</g>";
}

int LegendRows(size_t entries, int columns) {
  return static_cast<int>((entries + static_cast<size_t>(columns) - 1) /
                          static_cast<size_t>(columns));
}

// Polygons of the admissible region: for each run of grid points with a non-empty q̇ range,
// the upper boundary forwards and the lower one backwards.
std::string AdmissiblePath(const PlotArea& p, const PhasePlaneData& pp) {
  std::string d;
  const size_t n = pp.q.size();
  size_t i = 0;
  while (i < n) {
    auto usable = [&](size_t k) {
      return std::isfinite(pp.q[k]) && std::isfinite(pp.lower[k]) && std::isfinite(pp.upper[k]) &&
             pp.lower[k] <= pp.upper[k];
    };
    if (!usable(i)) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < n && usable(j + 1)) ++j;
    d += d.empty() ? "M" : " M";
    for (size_t k = i; k <= j; ++k)
      d += (k == i ? "" : " L") + Coord(p.X(pp.q[k])) + " " + Coord(p.Y(pp.upper[k]));
    for (size_t k = j + 1; k-- > i;)
      d += " L" + Coord(p.X(pp.q[k])) + " " + Coord(p.Y(pp.lower[k]));
    d += " Z";
    i = j + 1;
  }
  return d;
}

// The region of the continuous braking bound between q̇ = 0 and `qd_edge` (the velocity limit
// or the plot edge), towards the limit `q_limit`, never beyond `q_other` on the far side.
std::string IvsPath(const PlotArea& p, double q_limit, double q_other, double decel,
                    double qd_edge) {
  constexpr int kSegments = 120;
  const double direction = qd_edge > 0 ? 1.0 : -1.0;  // towards q_max or q_min
  std::string d = "M" + Coord(p.X(q_limit)) + " " + Coord(p.Y(0));
  for (int i = 0; i <= kSegments; ++i) {
    const double qd = qd_edge * i / kSegments;
    double q = q_limit - direction * qd * qd / (2 * decel);
    q = direction > 0 ? std::max(q, q_other) : std::min(q, q_other);
    d += " L" + Coord(p.X(q)) + " " + Coord(p.Y(qd));
  }
  return d + " L" + Coord(p.X(q_limit)) + " " + Coord(p.Y(qd_edge)) + " Z";
}

struct PhasePlaneFigure {
  std::string svg;
  std::string caption;  // plain text, escaped where it is placed
};

std::optional<PhasePlaneFigure> PhasePlane(const Analysis& a, std::vector<std::string>* notes) {
  const JointLimits none;
  const JointLimits& l = a.limits ? *a.limits : none;
  const WitnessData* w = a.series ? &*a.series : nullptr;
  const PhasePlaneData* pp = a.phase_plane ? &*a.phase_plane : nullptr;

  Point start, final_point;
  if (w != nullptr) {
    start = {w->q.front(), w->qd.front()};
    final_point = {w->q.back(), w->qd.back()};
  } else if (a.witness != nullptr) {
    const json* s0 = Field(a.witness, "initial_state");
    const json* sn = Field(a.witness, "final_state");
    start = {NumberOrNaN(Field(s0, "q_rad")), NumberOrNaN(Field(s0, "qd_rad_per_s"))};
    final_point = {NumberOrNaN(Field(sn, "q_rad")), NumberOrNaN(Field(sn, "qd_rad_per_s"))};
  }

  Range x, y;
  for (const auto& v : {l.q_min, l.q_max})
    if (v) x.Include(*v);
  for (const auto& v : {l.qd_min, l.qd_max})
    if (v) y.Include(*v);
  if (w != nullptr) {
    for (double v : w->q) x.Include(v);
    for (double v : w->qd) y.Include(v);
  }
  if (pp != nullptr) {
    for (double v : pp->q) x.Include(v);
    for (double v : pp->lower) y.Include(v);
    for (double v : pp->upper) y.Include(v);
  }
  for (const Point& pt : {start, final_point}) {
    x.Include(pt.q);
    y.Include(pt.qd);
  }
  if (x.empty || y.empty) {
    notes->push_back(
        "No phase plane: the report gives neither joint limits nor a witness nor a "
        "phase_plane for this analysis.");
    return std::nullopt;
  }
  x.Pad(0.06);
  y.Pad(0.08);

  constexpr double kWidth = 760, kLeft = 80, kTop = 20, kPlotW = 640, kPlotH = 380;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, x, y);
  const std::string clip = "clip-pp-" + std::to_string(a.index);
  std::vector<LegendEntry> legend;
  std::string body;

  const bool has_box =
      l.q_min && l.q_max && l.qd_min && l.qd_max && *l.q_min < *l.q_max && *l.qd_min < *l.qd_max;
  if (has_box) {
    body += "<rect class=\"instant-safe-box\" x=\"" + Coord(p.X(*l.q_min)) + "\" y=\"" +
            Coord(p.Y(*l.qd_max)) + "\" width=\"" + Coord(p.X(*l.q_max) - p.X(*l.q_min)) +
            "\" height=\"" + Coord(p.Y(*l.qd_min) - p.Y(*l.qd_max)) + "\"/>";
    legend.push_back({"instant-safe-box",
                      "<rect class=\"instant-safe-box\" width=\"24\" height=\"14\"/>",
                      "instant-safe S<tspan baseline-shift=\"sub\">A</tspan> (position and "
                      "velocity limits)"});
  } else if (a.limits) {
    notes->push_back(
        "The joint limits lack a finite position or velocity bound: the "
        "instant-safe box is not drawn, only the limits given.");
  }

  bool admissible_drawn = false;
  if (pp != nullptr) {
    const std::string d = AdmissiblePath(p, *pp);
    std::string label;
    if (a.evidence == "proved") {
      label = "proved invariant";
      if (pp->evidence == "sampled") label += " (boundary sampled on the grid)";
    } else {
      label = "admissible set non-empty (sampled";
      if (pp->qdd) label += " at q\xCC\x88 = " + Significant(*pp->qdd, kCaptionDigits);
      label += ")";
    }
    if (!d.empty()) {
      admissible_drawn = true;
      body += "<path class=\"admissible-region\" data-evidence=\"" + Html(a.evidence) + "\" d=\"" +
              d + "\"/>";
      legend.push_back({"admissible-region",
                        "<rect class=\"admissible-region\" width=\"24\" height=\"14\"/>",
                        Html(label)});
    } else {
      notes->push_back("The phase_plane holds no grid point with a non-empty admissible set.");
    }
  } else {
    notes->push_back(
        "The report has no phase_plane for this analysis: the admissible region "
        "is not drawn.");
  }

  std::string ivs;
  if (l.q_max && l.qdd_min && *l.qdd_min < 0) {
    const double top = l.qd_max ? *l.qd_max : y.hi;
    if (top > 0) ivs += IvsPath(p, *l.q_max, l.q_min.value_or(x.lo), -*l.qdd_min, top);
  }
  if (l.q_min && l.qdd_max && *l.qdd_max > 0) {
    const double bottom = l.qd_min ? *l.qd_min : y.lo;
    if (bottom < 0)
      ivs += (ivs.empty() ? "" : " ") +
             IvsPath(p, *l.q_min, l.q_max.value_or(x.hi), *l.qdd_max, bottom);
  }
  if (!ivs.empty()) {
    body += "<path class=\"ivs-region\" d=\"" + ivs + "\"/>";
    std::string label = "inevitable violation (continuous braking bound)";
    if (l.qddd_min || l.qddd_max) label += "; jerk limits enlarge it";
    legend.push_back(
        {"ivs-region", "<rect class=\"ivs-region\" width=\"24\" height=\"14\"/>", Html(label)});
    if (admissible_drawn)
      legend.push_back({"overlap",
                        "<rect class=\"admissible-region\" width=\"24\" height=\"14\"/>"
                        "<rect class=\"ivs-region\" width=\"24\" height=\"14\"/>",
                        "overlap: admitted, yet cannot stop in time"});
  } else if (a.limits) {
    notes->push_back(
        "The joint limits lack a position limit or a braking acceleration: the "
        "inevitable-violation region is not drawn.");
  } else {
    notes->push_back(
        "The report gives no joint limits for this analysis: neither the "
        "instant-safe box nor the inevitable-violation region is drawn.");
  }

  bool any_limit_line = false;
  for (const auto& v : {l.q_min, l.q_max}) {
    if (!v || !std::isfinite(*v)) continue;
    const std::string xs = Coord(p.X(*v));
    body += "<line class=\"limit-line\" x1=\"" + xs + "\" y1=\"" + Coord(kTop) + "\" x2=\"" + xs +
            "\" y2=\"" + Coord(kTop + kPlotH) + "\"/>";
    any_limit_line = true;
  }
  for (const auto& v : {l.qd_min, l.qd_max}) {
    if (!v || !std::isfinite(*v)) continue;
    const std::string ys = Coord(p.Y(*v));
    body += "<line class=\"limit-line\" x1=\"" + Coord(kLeft) + "\" y1=\"" + ys + "\" x2=\"" +
            Coord(kLeft + kPlotW) + "\" y2=\"" + ys + "\"/>";
    any_limit_line = true;
  }
  if (any_limit_line)
    legend.push_back({"limit-line",
                      "<line class=\"limit-line\" x1=\"0\" y1=\"7\" x2=\"24\" y2=\"7\"/>",
                      "limits"});

  std::string caption;
  std::optional<size_t> ivs_entry;
  bool final_empty = false;
  if (w != nullptr) {
    const std::vector<size_t> idx =
        internal::DecimateIndices(w->q.size(), {&w->q, &w->qd}, kMaxDrawnPoints);
    const std::string d = p.PathData(w->q, w->qd, idx);
    if (!d.empty()) {
      body += "<path class=\"witness-path\" data-states=\"" + std::to_string(w->q.size()) +
              "\" data-drawn=\"" + std::to_string(idx.size()) + "\" d=\"" + d + "\"/>";
      legend.push_back({"witness-path",
                        "<line class=\"witness-path\" x1=\"0\" y1=\"7\" x2=\"24\" y2=\"7\"/>",
                        "witness trajectory (" + std::to_string(w->q.size()) + " states)"});
    }
    if (a.limits) {
      for (size_t k = 0; k < w->q.size(); ++k) {
        if (std::isfinite(w->q[k]) && std::isfinite(w->qd[k]) &&
            InContinuousIvs(l, w->q[k], w->qd[k])) {
          ivs_entry = k;
          break;
        }
      }
    }
    final_empty = w->lower.back() > w->upper.back();
  }
  if (ivs_entry) {
    const double cx = p.X(w->q[*ivs_entry]), cy = p.Y(w->qd[*ivs_entry]);
    body += "<path class=\"witness-ivs-entry\" data-step=\"" + std::to_string(*ivs_entry) +
            "\" d=\"M" + Coord(cx) + " " + Coord(cy - 7) + " L" + Coord(cx + 7) + " " + Coord(cy) +
            " L" + Coord(cx) + " " + Coord(cy + 7) + " L" + Coord(cx - 7) + " " + Coord(cy) +
            " Z\"/>";
    legend.push_back({"witness-ivs-entry",
                      "<path class=\"witness-ivs-entry\" d=\"M12 1 L18 7 L12 13 L6 7 Z\"/>",
                      "witness enters the inevitable-violation region"});
  }
  if (start.Finite()) {
    body += "<circle class=\"witness-start\" cx=\"" + Coord(p.X(start.q)) + "\" cy=\"" +
            Coord(p.Y(start.qd)) + "\" r=\"6\"/>";
    legend.push_back({"witness-start",
                      "<circle class=\"witness-start\" cx=\"12\" cy=\"7\" r=\"5\"/>",
                      "witness start \xCF\x83<tspan baseline-shift=\"sub\">0</tspan>"});
  }
  if (final_point.Finite()) {
    const double cx = p.X(final_point.q), cy = p.Y(final_point.qd);
    body += "<g class=\"witness-final\" data-empty=\"" +
            std::string(final_empty ? "true" : "false") + "\"><path d=\"M" + Coord(cx - 7) + " " +
            Coord(cy - 7) + " L" + Coord(cx + 7) + " " + Coord(cy + 7) + " M" + Coord(cx - 7) +
            " " + Coord(cy + 7) + " L" + Coord(cx + 7) + " " + Coord(cy - 7) + "\"/></g>";
    legend.push_back({"witness-final",
                      "<g class=\"witness-final\"><path d=\"M6 1 L18 13 M6 13 L18 1\"/></g>",
                      final_empty ? "final state: admissible set empty" : "final state"});
  }

  const std::string id = "phase-plane-" + std::to_string(a.index);
  const int rows = LegendRows(legend.size(), 2);
  const double legend_top = kTop + kPlotH + 52;
  const double height = legend_top + rows * 20.0 + 8;
  std::string svg = "<svg class=\"phase-plane\" id=\"" + id + "\" data-joint=\"" +
                    Esc(a.joint_name) + "\" viewBox=\"0 0 " + Coord(kWidth) + " " + Coord(height) +
                    "\" role=\"img\" aria-labelledby=\"" + id + "-title\"><title id=\"" + id +
                    "-title\">Phase plane of " + Esc(a.joint_name, a.name) + "</title><defs>" +
                    p.ClipPath(clip) + "</defs>";
  svg += p.Axes("q [rad]", "q\xCC\x87 [rad/s]");
  svg += "<g clip-path=\"url(#" + clip + ")\">" + body + "</g>";
  svg += Legend(legend, kLeft, legend_top, 2, 330);
  svg += "</svg>";

  if (w != nullptr) {
    caption += "The witness (" + std::to_string(w->q.size()) +
               " states) starts at (q, q\xCC\x87) = (" + Significant(start.q, kCaptionDigits) +
               " rad, " + Significant(start.qd, kCaptionDigits) + " rad/s) and ends at (" +
               Significant(final_point.q, kCaptionDigits) + " rad, " +
               Significant(final_point.qd, kCaptionDigits) + " rad/s)";
    if (final_empty)
      caption += ", where the admissible set is empty (L = " +
                 Significant(w->lower.back(), kCaptionDigits) +
                 " > U = " + Significant(w->upper.back(), kCaptionDigits) + " rad/s)";
    caption += ". ";
    if (ivs_entry) {
      caption += "It enters the inevitable-violation region (continuous braking bound) at step " +
                 std::to_string(*ivs_entry);
      if (a.dt)
        caption +=
            " (t = " + Significant(static_cast<double>(*ivs_entry) * *a.dt, kCaptionDigits) + " s)";
      caption +=
          ": from there no admissible control can stop the joint before its position limit. ";
    }
  }
  if (pp != nullptr && a.evidence != "proved")
    caption +=
        "The green region is where the admissible set is non-empty on a grid at q\xCC\x88 = " +
        (pp->qdd ? Significant(*pp->qdd, kCaptionDigits) : std::string("(not given)")) +
        ": sampled evidence, not an invariant. ";
  if (!ivs.empty() && admissible_drawn)
    caption +=
        "Where green and red overlap, the constraints admit states that cannot stop "
        "before the position limit even braking at full rate (continuous braking bound). ";
  if (w != nullptr && w->q.size() > kMaxDrawnPoints)
    caption += "The path is decimated for drawing (first, last and extremes kept). ";
  return PhasePlaneFigure{svg, caption};
}

// ---- Time series of the witness.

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

std::string SeriesSvg(const Analysis& a, const SeriesSpec& s, const std::vector<double>& t_states,
                      const std::string& x_label) {
  const WitnessData& w = *a.series;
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
  if (x.empty || y.empty) return "";
  x.Pad(0.02);
  y.Pad(0.08);

  constexpr double kWidth = 600, kLeft = 70, kTop = 14, kPlotW = 510, kPlotH = 170;
  const PlotArea p(kLeft, kTop, kPlotW, kPlotH, x, y);
  const std::string id = "series-" + std::to_string(a.index) + "-" + s.key;
  const std::string clip = "clip-" + id;
  std::vector<LegendEntry> legend;
  std::string body;
  std::string markers;  // drawn unclipped, so a marker on the plot edge stays whole

  size_t empty_count = 0;
  if (s.band) {
    const std::vector<size_t> idx =
        internal::DecimateIndices(t_states.size(), {&w.lower, &w.upper}, kMaxDrawnPoints);
    std::string d;
    size_t i = 0;
    auto usable = [&](size_t k) {
      return std::isfinite(w.lower[k]) && std::isfinite(w.upper[k]) && w.lower[k] <= w.upper[k];
    };
    while (i < idx.size()) {
      if (!usable(idx[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j + 1 < idx.size() && usable(idx[j + 1])) ++j;
      d += d.empty() ? "M" : " M";
      for (size_t k = i; k <= j; ++k)
        d +=
            (k == i ? "" : " L") + Coord(p.X(t_states[idx[k]])) + " " + Coord(p.Y(w.upper[idx[k]]));
      for (size_t k = j + 1; k-- > i;)
        d += " L" + Coord(p.X(t_states[idx[k]])) + " " + Coord(p.Y(w.lower[idx[k]]));
      d += " Z";
      i = j + 1;
    }
    if (!d.empty()) {
      body += "<path class=\"admissible-band\" d=\"" + d + "\"/>";
      legend.push_back({"admissible-band",
                        "<rect class=\"admissible-band\" width=\"24\" height=\"14\"/>",
                        "admissible interval [L, U]"});
    }
    constexpr size_t kMaxMarkers = 50;
    for (size_t k = 0; k < t_states.size(); ++k) {
      if (!(w.lower[k] > w.upper[k])) continue;
      if (++empty_count > kMaxMarkers) continue;
      const std::string xs = Coord(p.X(t_states[k]));
      auto y_in_area = [&](double v) { return Coord(std::clamp(p.Y(v), kTop, kTop + kPlotH)); };
      markers += "<g class=\"empty-interval\" data-step=\"" + std::to_string(k) + "\"><line x1=\"" +
                 xs + "\" y1=\"" + y_in_area(w.upper[k]) + "\" x2=\"" + xs + "\" y2=\"" +
                 y_in_area(w.lower[k]) + "\"/><circle cx=\"" + xs + "\" cy=\"" +
                 y_in_area(w.lower[k]) + "\" r=\"5\"/></g>";
    }
    if (empty_count > 0)
      legend.push_back({"empty-interval",
                        "<g class=\"empty-interval\"><line x1=\"12\" y1=\"0\" x2=\"12\" y2=\"14\"/>"
                        "<circle cx=\"12\" cy=\"3\" r=\"3\"/></g>",
                        "empty: L &gt; U (" + std::to_string(empty_count) + " state" +
                            (empty_count == 1 ? "" : "s") + ")"});
  }

  bool any_limit = false;
  for (const auto& v : {s.lo_limit, s.hi_limit}) {
    if (!v || !std::isfinite(*v)) continue;
    const std::string ys = Coord(p.Y(*v));
    body += "<line class=\"limit-line\" x1=\"" + Coord(kLeft) + "\" y1=\"" + ys + "\" x2=\"" +
            Coord(kLeft + kPlotW) + "\" y2=\"" + ys + "\"/>";
    any_limit = true;
  }
  const std::vector<size_t> idx =
      internal::DecimateIndices(s.values->size(), {s.values}, kMaxDrawnPoints);
  const std::string d = p.PathData(*s.t, *s.values, idx);
  if (!d.empty()) {
    body += "<path class=\"series-line\" d=\"" + d + "\"/>";
    legend.insert(
        legend.begin(),
        LegendEntry{"series-line",
                    "<line class=\"series-line\" x1=\"0\" y1=\"7\" x2=\"24\" y2=\"7\"/>", s.title});
  }
  if (any_limit)
    legend.push_back({"limit-line",
                      "<line class=\"limit-line\" x1=\"0\" y1=\"7\" x2=\"24\" y2=\"7\"/>",
                      Html(s.limits_label)});

  const double legend_top = kTop + kPlotH + 48;
  const double height = legend_top + LegendRows(legend.size(), 2) * 20.0 + 6;
  std::string svg = "<svg class=\"time-series\" id=\"" + id + "\" data-series=\"" + s.key +
                    "\" data-joint=\"" + Esc(a.joint_name) + "\" viewBox=\"0 0 " + Coord(kWidth) +
                    " " + Coord(height) + "\" role=\"img\">" + "<title>" + s.title +
                    " of the witness</title><defs>" + p.ClipPath(clip) + "</defs>";
  svg += p.Axes(x_label, s.y_label);
  svg += "<g clip-path=\"url(#" + clip + ")\">" + body + "</g>" + markers;
  svg += Legend(legend, kLeft, legend_top, 2, 255);
  return svg + "</svg>";
}

std::string TimeSeries(const Analysis& a, std::vector<std::string>* notes) {
  if (!a.series) return "";
  const WitnessData& w = *a.series;
  const double dt = a.dt && *a.dt > 0 ? *a.dt : 1.0;
  const std::string x_label = a.dt && *a.dt > 0 ? "t = step \xC3\x97 dt [s]" : "step";
  if (!(a.dt && *a.dt > 0))
    notes->push_back("The report gives no joint.dt_s: the time series run against the step.");
  std::vector<double> t_states(w.q.size()), t_controls(w.u.size());
  for (size_t k = 0; k < t_states.size(); ++k) t_states[k] = static_cast<double>(k) * dt;
  for (size_t k = 0; k < t_controls.size(); ++k) t_controls[k] = static_cast<double>(k) * dt;
  const JointLimits none;
  const JointLimits& l = a.limits ? *a.limits : none;
  std::vector<SeriesSpec> specs = {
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

// ---- Page sections.

std::string MetricsInline(const json* metrics) {
  std::string s;
  if (metrics == nullptr || !metrics->is_object() || metrics->empty()) return "\xE2\x80\x94";
  for (const auto& [key, value] : metrics->items()) {
    const std::optional<double> v = Number(&value);
    s += "<span class=\"metric\">" + Code(key) + " = " +
         (v ? Short(*v) : Esc(Text(&value), "null")) + "</span> ";
  }
  return s;
}

std::string ConflictSummary(const Analysis& a) {
  const json* crossing = Field(a.witness, "crossing");
  const std::optional<std::string> lo = Text(Field(crossing, "lower_bound_constraint"));
  const std::optional<std::string> hi = Text(Field(crossing, "upper_bound_constraint"));
  if (!lo && !hi) return "\xE2\x80\x94";
  return Code(lo.value_or("?")) + " vs " + Code(hi.value_or("?"));
}

std::string Banner(const json& report, const std::vector<Analysis>& analyses) {
  const std::optional<std::string> verdict = Text(Field(&report, "verdict"));
  const std::string v = verdict.value_or("");
  std::string s = "<header id=\"verdict-banner\" class=\"banner tone-" + std::string(Tone(v)) +
                  "\" data-verdict=\"" + Html(v) + "\">";
  s += "<div class=\"verdict-label\">ccert verdict</div><div class=\"verdict\">" +
       (verdict ? Html(*verdict) : std::string("(no verdict in the report)")) + "</div>";
  s += "<p class=\"verdict-meaning\">" + Html(VerdictMeaning(v)) + "</p>";
  s += "<dl class=\"case-id\"><dt>case</dt><dd>" +
       Esc(Text(Field(&report, "case")), "(not given)") + "</dd><dt>file</dt><dd>" +
       Esc(Text(Field(&report, "case_file")), "(not given)") + "</dd><dt>hash</dt><dd>" +
       Esc(Text(Field(&report, "case_hash")), "(not given)") + "</dd></dl>";
  if (std::optional<std::string> reason = Text(Field(&report, "reason")))
    s += "<p class=\"reason\">" + Html(*reason) + "</p>";
  else
    s += Missing("The report gives no reason.");

  std::vector<const Analysis*> findings;
  for (const Analysis& a : analyses)
    if (IsFinding(a)) findings.push_back(&a);
  if (!findings.empty()) {
    s += "<p class=\"failing\">Not certified: " + std::to_string(findings.size()) + " of " +
         std::to_string(analyses.size()) + " analyses \xE2\x80\x94 ";
    for (size_t i = 0; i < findings.size(); ++i)
      s += std::string(i == 0 ? "" : ", ") + "<a href=\"#analysis-" +
           std::to_string(findings[i]->index) + "\">" + Html(findings[i]->name) + "</a> (" +
           Html(findings[i]->verdict) + ")";
    s += "</p>";
    // The same advice often applies to every joint: list each text once, with where it applies.
    std::vector<std::pair<std::string, std::vector<const Analysis*>>> advice;
    for (const Analysis* a : findings) {
      for (const std::string& r : Texts(Field(a->node, "recommendations"))) {
        auto it = std::find_if(advice.begin(), advice.end(),
                               [&](const auto& entry) { return entry.first == r; });
        if (it == advice.end()) {
          advice.push_back({r, {a}});
        } else {
          it->second.push_back(a);
        }
      }
    }
    s += "<div class=\"what-to-change\"><h2>What to change</h2>";
    if (advice.empty()) {
      s += Missing("The report gives no recommendation for these findings.");
    } else {
      s += "<ol class=\"recommendations\">";
      for (const auto& [text, where] : advice) {
        s += "<li>" + Html(text) + " <span class=\"applies\">(";
        if (where.size() == findings.size() && findings.size() > 1) {
          s += "all " + std::to_string(where.size()) + " findings";
        } else {
          for (size_t i = 0; i < where.size(); ++i)
            s += std::string(i == 0 ? "" : ", ") + Html(where[i]->name);
        }
        s += ")</span></li>";
      }
      s += "</ol>";
    }
    s += "</div>";
  }
  return s + "</header>";
}

std::string SummaryTable(const json& report, const std::vector<Analysis>& analyses,
                         const json* analyses_json) {
  std::string s = "<section id=\"summary\"><h2>Analyses</h2>";
  if (analyses_json == nullptr) {
    s += Missing("The report has no analyses list.");
  } else if (analyses.empty()) {
    s += Missing("The report lists no analyses.");
  } else {
    s += "<table id=\"summary-table\" class=\"summary\"><thead><tr><th>analysis</th><th>verdict"
         "</th><th>evidence</th><th>conflict (lower vs upper bound)</th><th>key metrics</th>"
         "</tr></thead><tbody>";
    for (const Analysis& a : analyses) {
      s += "<tr class=\"tone-" + std::string(Tone(a.verdict)) + "\"><td><a href=\"#analysis-" +
           std::to_string(a.index) + "\">" + Html(a.name) + "</a></td><td>" + Badge(a.verdict) +
           "</td><td>" + (a.evidence.empty() ? std::string("(not given)") : Html(a.evidence)) +
           "</td><td>" + ConflictSummary(a) + "</td><td>" +
           MetricsInline(Field(a.node, "metrics")) + "</td></tr>";
    }
    s += "</tbody></table>";
  }
  const std::vector<std::string> not_analysed = Texts(Field(&report, "not_analysed"));
  if (!not_analysed.empty()) {
    s += "<h3>Not analysed</h3><ul class=\"not-analysed\">";
    for (const std::string& n : not_analysed) s += "<li>" + Html(n) + "</li>";
    s += "</ul>";
  }
  return s + "</section>";
}

std::string StateText(const json* state) {
  if (state == nullptr || !state->is_object()) return "(not given)";
  return "q = " + Significant(NumberOrNaN(Field(state, "q_rad")), kCaptionDigits) +
         " rad, q\xCC\x87 = " +
         Significant(NumberOrNaN(Field(state, "qd_rad_per_s")), kCaptionDigits) +
         " rad/s, q\xCC\x88 = " +
         Significant(NumberOrNaN(Field(state, "qdd_rad_per_s2")), kCaptionDigits) +
         " rad/s\xC2\xB2";
}

std::string Findings(const Analysis& a) {
  std::string s = "<div class=\"findings\"><h3>Conflicting constraints</h3>";
  if (a.witness == nullptr) {
    s += a.evidence == "falsified"
             ? Missing("The evidence is \"falsified\" but the report carries no witness.")
             : "<p class=\"none\">No witness: nothing was falsified.</p>";
  } else {
    const json* c = Field(a.witness, "crossing");
    if (c == nullptr || !c->is_object()) {
      s += Missing("The witness names no crossing constraints.");
    } else {
      auto row = [&](const char* label, const char* name_key, const char* where_key) {
        return std::string("<tr><th>") + label + "</th><td>" +
               Code(Text(Field(c, name_key)).value_or("(not given)")) +
               "</td><td class=\"where\">" + Esc(Text(Field(c, where_key)), "(no config line)") +
               "</td></tr>";
      };
      s += "<table class=\"conflict\">" +
           row("lower bound on u", "lower_bound_constraint", "lower_bound_where") +
           row("upper bound on u", "upper_bound_constraint", "upper_bound_where");
      if (std::optional<double> x = Number(Field(c, "crossing_rad_per_s")))
        s += "<tr><th>crossing</th><td colspan=\"2\">the lower bound exceeds the upper one by " +
             Short(*x) + " rad/s: no control satisfies both</td></tr>";
      s += "</table>";
    }
    const json* best = Field(a.witness, "best_effort");
    if (std::optional<double> over = Number(Field(best, "max_overshoot_rad"))) {
      s += "<p class=\"best-effort\">Best effort from the final state (" +
           Esc(Text(Field(best, "description")), "braking") +
           "): the joint passes its position limit by " + Short(*over) + " rad";
      if (std::optional<double> steps = Number(Field(best, "steps")))
        s += " within " + Short(*steps) + " steps";
      s += ".</p>";
    }
  }
  s += "<h3>Recommendations</h3>";
  const std::vector<std::string> recs = Texts(Field(a.node, "recommendations"));
  if (recs.empty()) {
    s += IsFinding(a) ? Missing("The report gives no recommendation for this analysis.")
                      : "<p class=\"none\">None.</p>";
  } else {
    s += "<ol class=\"recommendations\">";
    for (const std::string& r : recs) s += "<li>" + Html(r) + "</li>";
    s += "</ol>";
  }
  s += "<h3>Warnings</h3>";
  const std::vector<std::string> warnings = Texts(Field(a.node, "warnings"));
  if (warnings.empty()) {
    s += "<p class=\"none\">None.</p>";
  } else {
    s += "<ul class=\"warnings\">";
    for (const std::string& x : warnings) s += "<li>" + Html(x) + "</li>";
    s += "</ul>";
  }
  return s + "</div>";
}

std::string Details(const Analysis& a) {
  std::string s = "<div class=\"details\"><h3>Details</h3><table class=\"details\">";
  const std::vector<std::string> constraints = Texts(Field(a.node, "constraints"));
  s += "<tr><th>constraints</th><td>";
  if (constraints.empty()) s += "(not given)";
  for (const std::string& c : constraints) s += Code(c) + " ";
  s += "</td></tr>";
  const json* metrics = Field(a.node, "metrics");
  if (metrics != nullptr && metrics->is_object()) {
    for (const auto& [key, value] : metrics->items()) {
      const std::optional<double> v = Number(&value);
      s += "<tr><th>" + Code(key) + "</th><td>" + (v ? Short(*v) : Esc(Text(&value), "null")) +
           "</td></tr>";
    }
  }
  if (a.witness != nullptr) {
    const json* w = a.witness;
    s += "<tr><th>witness</th><td>joint " + Esc(Text(Field(w, "joint")), "(not given)") + ", " +
         (a.series ? std::to_string(a.series->q.size()) + " states, " +
                         std::to_string(a.series->u.size()) + " controls"
                   : std::string("no states")) +
         "</td></tr>";
    if (std::optional<std::string> strategy = Text(Field(w, "strategy")))
      s += "<tr><th>strategy</th><td>" + Html(*strategy) + "</td></tr>";
    s += "<tr><th>initial state</th><td>" + StateText(Field(w, "initial_state")) + "</td></tr>";
    s += "<tr><th>final state</th><td>" + StateText(Field(w, "final_state")) + "</td></tr>";
    if (const json* ivs = Field(w, "initial_state_is_ivs"); ivs != nullptr && ivs->is_boolean())
      s += "<tr><th>initial state already empty</th><td>" +
           std::string(ivs->get<bool>() ? "yes" : "no") + "</td></tr>";
    if (const json* r = Field(w, "replayed"); r != nullptr && r->is_boolean())
      s += "<tr><th>replayed</th><td>" + std::string(r->get<bool>() ? "yes" : "no") + "</td></tr>";
  }
  return s + "</table></div>";
}

std::string AnalysisSection(const Analysis& a) {
  std::vector<std::string> notes;
  const bool joint_kind =
      a.kind ? *a.kind == "joint_compatibility" : (a.series || a.limits || a.phase_plane);
  std::string s = "<section class=\"analysis tone-" + std::string(Tone(a.verdict)) +
                  "\" id=\"analysis-" + std::to_string(a.index) + "\" data-name=\"" + Html(a.name) +
                  "\" data-kind=\"" + Esc(a.kind) + "\" data-verdict=\"" + Html(a.verdict) +
                  "\" data-evidence=\"" + Html(a.evidence) + "\">";
  s += "<h2>" + Html(a.name) + " " + Badge(a.verdict) + " <span class=\"evidence\">" +
       (a.evidence.empty() ? std::string("evidence not given") : Html(a.evidence)) + "</span></h2>";
  if (std::optional<std::string> reason = Text(Field(a.node, "reason")))
    s += "<p class=\"reason\">" + Html(*reason) + "</p>";
  s += Findings(a);

  std::string plots;
  if (joint_kind) {
    if (!a.kind) notes.push_back("The analysis has no \"kind\"; drawn as a joint analysis.");
    if (std::optional<PhasePlaneFigure> fig = PhasePlane(a, &notes))
      plots += "<h3>Phase plane</h3><figure class=\"plot\">" + fig->svg + "<figcaption>" +
               Html(fig->caption) + "</figcaption></figure>";
    if (a.series) {
      plots += "<h3>Witness over time</h3>" + TimeSeries(a, &notes);
    } else if (a.witness != nullptr) {
      notes.push_back("The witness has no states: no time series.");
    }
  } else if (a.kind) {
    notes.push_back("No plot for analyses of kind \"" + *a.kind + "\" yet.");
  } else {
    notes.push_back(
        "The analysis has no kind, joint limits, phase plane or witness: nothing "
        "to plot.");
  }
  if (a.witness != nullptr && Field(a.witness, "distances") != nullptr)
    notes.push_back("The witness carries distances; this page does not plot them yet.");
  s += plots;
  if (!notes.empty()) {
    s += "<ul class=\"missing-data\">";
    for (const std::string& n : notes) s += "<li>" + Html(n) + "</li>";
    s += "</ul>";
  }
  s += Details(a);
  return s + "</section>";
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
.recommendations li { font-weight: 600; margin: 4px 0; }
.recommendations .applies { font-weight: 400; color: #555; }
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
footer { margin-top: 40px; color: #666; font-size: 0.85em; }
)css";

std::string Page(const std::string& title, const std::string& body) {
  // The policy makes the browser refuse, and log, any load the page might attempt.
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "style-src 'unsafe-inline'\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         "<title>" +
         title + "</title><style>" + kStyle + "</style></head><body>" + body +
         "<footer>Rendered by ccert from report.json. Self-contained: no script, no network. "
         "Regions marked \xE2\x80\x9C"
         "continuous braking bound\xE2\x80\x9D are computed here "
         "from the joint limits; everything else is the report's data.</footer></body></html>\n";
}

}  // namespace

std::string RenderHtmlReport(std::string_view report_json) {
  const json report = json::parse(report_json.begin(), report_json.end(), nullptr, false);
  if (report.is_discarded() || !report.is_object()) {
    return Page("ccert report: unreadable",
                "<header id=\"verdict-banner\" class=\"banner tone-unknown\" data-verdict=\"\">"
                "<div class=\"verdict-label\">ccert verdict</div><div class=\"verdict\">"
                "(unreadable report)</div><p class=\"missing-report\">The input is not a JSON "
                "object, so there is nothing to show.</p></header>");
  }
  std::vector<Analysis> analyses;
  const json* analyses_json = Array(Field(&report, "analyses"));
  if (analyses_json != nullptr) {
    for (size_t i = 0; i < analyses_json->size(); ++i)
      analyses.push_back(ReadAnalysis((*analyses_json)[i], i));
  }
  std::string body;
  const std::optional<double> version = Number(Field(&report, "ccert_report"));
  if (!version || *version != 1)
    body += Missing(
        "This is not a version-1 ccert report (\"ccert_report\": 1); showing what "
        "is recognised.");
  body += Banner(report, analyses);
  body += SummaryTable(report, analyses, analyses_json);
  for (const Analysis& a : analyses) body += AnalysisSection(a);
  const std::string title = "ccert " + Esc(Text(Field(&report, "case")), "report") + ": " +
                            Esc(Text(Field(&report, "verdict")), "no verdict");
  return Page(title, body);
}

}  // namespace ccert::reports
