// The HTML report: one self-contained page (inline CSS and SVG, no script, no network) that
// shows the verdict with what it does not cover (the analyses not checked), each analysis'
// conflicting constraints and recommendations and, per joint analysis, the phase plane and the
// witness over time (and, for a long witness, its last steps before the empty set).
// Consecutive joints with the same result are shown once (reports/internal/analysis_groups.h).
// It reads the canonical report.json text only, never analyzer structures,
// so any stored report renders. Standard library only here; nlohmann-json stays in the .cc.
#pragma once

#include <string>
#include <string_view>

namespace ccert::reports {

/// Renders `report_json` (the text of report.json, DESIGN.md §6) as one HTML document.
/// Tolerant: a missing field, an empty analyses list or text that is not JSON still give a
/// page, which says what is missing instead of drawing it; never throws on bad input. Every
/// string taken from the report is escaped. Plots show the report's numbers, except two
/// regions derived from its joint limits and labelled as such: the instant-safe box and the
/// inevitable-violation region of the continuous braking bound. Witnesses longer than
/// 1500 states are decimated for drawing only (first, last and per-bucket extremes kept).
/// Units as in report.json: [rad], [rad/s], [rad/s²], t = step × dt_s [s].
std::string RenderHtmlReport(std::string_view report_json);

}  // namespace ccert::reports
