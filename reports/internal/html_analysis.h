// What the HTML report (reports/html_report.cc and its parts internal/html_*.cc) reads of one
// analysis of report.json, read once through report_view, and the small pieces of HTML every
// part writes. Knows nothing of the analyzer: it reads report.json only.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "reports/internal/report_view.h"

namespace ccert::reports::internal {

/// Witnesses longer than this are decimated for drawing (first, last and extremes kept).
constexpr size_t kMaxDrawnPoints = 1500;
/// Significant digits of numbers in captions and states on the page.
constexpr int kCaptionDigits = 6;

/// joint.limits; a limit that is absent, null or infinite reads as none (it bounds nothing
/// that can be drawn) [rad, rad/s, rad/s², rad/s³].
struct JointLimits {
  std::optional<double> q_min, q_max, qd_min, qd_max, qdd_min, qdd_max, qddd_min, qddd_max;
};

/// witness.states and witness.controls_rad_per_s.
struct WitnessData {
  std::vector<double> q, qd, qdd, lower, upper;  // per state σ_0 … σ_N; NaN where absent
  std::vector<double> u;                         // per control u_0 … u_{N−1}
};

/// The witness of a coupled analysis (kind "coupled_compatibility"): every joint's trace under
/// its per-joint keys, and the pair's geometry at every state.
struct CoupledWitnessData {
  std::string pair;                 // witness.pair, e.g. "(body3, block)"
  std::vector<std::string> joints;  // in the order of initial_state
  /// Per joint (outer, as `joints`): q [rad], q̇ [rad/s], q̈ [rad/s²] per state σ_0 … σ_N, and
  /// the controls u_0 … u_{N−1} [rad/s]; NaN where absent.
  std::vector<std::vector<double>> q, qd, qdd, u;
  /// Per state [m, m/s, m/s, m/s, rad/s]; NaN where absent.
  std::vector<double> distance, approach, allowed, absorbable, margin;
};

/// A phase_plane curve: q_rad against qd_rad_per_s, point by point.
struct PhaseCurveData {
  std::vector<double> q, qd;  // of equal length; NaN where the report has no number
};

/// phase_plane: q_rad with its q̇ range, one entry per grid point; the boundary of the
/// inevitable-violation region towards each limit, and the witness's entry into it.
struct PhasePlaneData {
  std::vector<double> q, lower, upper;  // NaN where the report has null
  std::optional<double> qdd;
  std::optional<std::string> evidence;
  std::optional<PhaseCurveData> ivs_towards_max, ivs_towards_min;
  std::optional<size_t> witness_ivs_entry;
};

/// One analysis of the report as the page shows it.
struct AnalysisView {
  size_t index = 0;            // position in "analyses"; ids of the page's elements
  const Json* node = nullptr;  // the analysis object itself
  std::string name, verdict, evidence;
  std::optional<std::string> kind, joint_name;
  std::optional<JointLimits> limits;
  std::optional<double> dt;                   // joint.dt_s [s]
  const Json* witness = nullptr;              // the witness object, when there is one
  std::optional<WitnessData> series;          // a joint witness
  std::optional<CoupledWitnessData> coupled;  // a coupled witness instead
  std::optional<PhasePlaneData> phase_plane;
};

/// Reads analyses[`index`] = `a`; whatever is absent or mistyped stays empty.
AnalysisView ReadAnalysis(const Json& a, size_t index);

/// "good", "bad", "warn" or "unknown": the colour class of a verdict.
const char* Tone(std::string_view verdict);
/// Anything not certified: a finding, not proved, or an unknown verdict.
bool IsFinding(const AnalysisView& a);

/// `text` escaped for HTML text and quoted attributes.
std::string Html(std::string_view text);
/// Html(*text), or Html(fallback) when there is no text.
std::string Html(const std::optional<std::string>& text, std::string_view fallback);
/// <code>text</code>, escaped.
std::string Code(std::string_view text);
/// A paragraph saying what the report lacks.
std::string Missing(std::string_view what);
/// The verdict as a coloured badge.
std::string Badge(std::string_view verdict);
/// <`tag` class="`css_class`"> with one escaped <li> per item.
std::string HtmlList(std::string_view tag, std::string_view css_class,
                     const std::vector<std::string>& items);

}  // namespace ccert::reports::internal
