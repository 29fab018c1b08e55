// DIR/report.md: the report for a pull-request comment, rendered from report.json (the
// canonical report, reports/json_report.h): verdict first with what it does not cover (the
// analyses not checked), a table of analyses, then every finding with its conflicting
// constraints, witness, recommendations and warnings; consecutive joints with the same result
// once (reports/internal/analysis_groups.h).
// Standard library only in this header.
#pragma once

#include <string>
#include <string_view>

namespace ccert::reports {

/// Markdown (GitHub-flavoured) for the report.json text `report_json`. Deterministic: the
/// order of report.json, numbers with %.9g. Fields a report lacks (older or newer format)
/// are left out, never guessed. Text from the report is escaped, so a case or constraint
/// name cannot inject markup. Throws std::invalid_argument when `report_json` is not JSON or
/// lacks "ccert_report": 1.
std::string RenderMarkdownReport(std::string_view report_json);

}  // namespace ccert::reports
