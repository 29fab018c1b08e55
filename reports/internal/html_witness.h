// The witness over time on the HTML page (reports/html_report.cc): q, q̇, q̈ and the control u
// against step × dt, each with its limits, and u with the admissible interval [L, U] of every
// state. Reads report.json through AnalysisView only.
#pragma once

#include <string>
#include <vector>

#include "reports/internal/html_analysis.h"

namespace ccert::reports::internal {

/// The grid of the four time series of `a`'s witness with their caption; "" when `a` has no
/// witness states. Appends to `notes` (plain text) what the report lacks for them.
std::string WitnessOverTime(const AnalysisView& a, std::vector<std::string>* notes);

}  // namespace ccert::reports::internal
