// The validity analysis on the HTML page (reports/html_report.cc): a table of its entries
// (each e-state limit side, its status, the sound bound, the one-period bound, the violation
// attained at a concrete period, what the case allows) and, for the position limit passed the
// most, a plot of the attaining period's motion against the limit and the allowed envelope.
// Reads report.json only; knows nothing of the analyzer.
#pragma once

#include <string>
#include <vector>

#include "reports/internal/html_analysis.h"

namespace ccert::reports::internal {

/// The table and the figure of `a`'s "validity" entries; empty when it has none. Appends to
/// `notes` (plain text) what is not drawn.
std::string ValidityDetails(const AnalysisView& a, std::vector<std::string>* notes);

/// The style rules of that figure, added to a page only when it shows one.
extern const char* const kValidityStyle;

}  // namespace ccert::reports::internal
