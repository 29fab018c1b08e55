// The witness over time on the HTML page (reports/html_report.cc): q, q̇, q̈ and the control u
// against step × dt, each with its limits, and u with the admissible interval [L, U] of every
// state. Reads report.json through AnalysisView only.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "reports/internal/html_analysis.h"

namespace ccert::reports::internal {

/// Steps shown before the admissible set becomes empty by ZoomBeforeEmpty.
constexpr size_t kZoomSteps = 50;

/// The admissible bounds L, U and the control u of `a`'s witness over the last kZoomSteps
/// steps before its first state with L > U, against step × dt, with a caption; "" when the
/// witness has no such state or it comes within kZoomSteps steps (the u plot of
/// WitnessOverTime shows it whole then).
std::string ZoomBeforeEmpty(const AnalysisView& a);

/// The grid of the four time series of `a`'s witness with their caption; "" when `a` has no
/// witness states. Appends to `notes` (plain text) what the report lacks for them.
std::string WitnessOverTime(const AnalysisView& a, std::vector<std::string>* notes);

}  // namespace ccert::reports::internal
