// The plots of a coupled analysis's witness on the HTML page (reports/html_report.cc): the
// pair's distance, its approach speed against what F_O allows and what one step of braking
// absorbs, and every joint's q and control, over time. Reads report.json through AnalysisView
// only; knows nothing of the analyzer.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/internal/html_analysis.h"

namespace ccert::reports::internal {

/// The period δt [s] the witness's own numbers imply through q(k+1) = q(k) + u(k) δt (the
/// discrete model of DESIGN.md §2), when one δt explains every step of every joint to 1e-9;
/// nullopt when no control moves a joint or no single δt fits. Report data only, no physics.
std::optional<double> InferredPeriod(const CoupledWitnessData& w);

/// The four figures of `a.coupled` (distance, speeds, positions, controls) with a caption;
/// empty when `a` has no coupled witness. Appends to `notes` (plain text) what is not drawn.
std::string CoupledOverTime(const AnalysisView& a, std::vector<std::string>* notes);

/// The style rules of those figures, added to a page only when it shows one (a page without a
/// coupled analysis stays as it was).
extern const char* const kCoupledStyle;

}  // namespace ccert::reports::internal
