// The canonical report of `ccert check`: DIR/report.json (DESIGN.md §6). Deterministic:
// fixed key order, numbers with %.9g. Knows no analysis: a witness is a generic trace.
// nlohmann-json stays private to reports/.
#pragma once

#include <string>

#include "analyzer/verdict.h"

namespace ccert::reports {

/// The report as JSON text ("ccert_report": 1, "case", "verdict", "analyses", …).
std::string FormatJsonReport(const analyzer::CheckReport& report);

}  // namespace ccert::reports
