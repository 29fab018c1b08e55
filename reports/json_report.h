// The canonical report of `ccert check`: DIR/report.json (DESIGN.md §6). Deterministic:
// fixed key order, numbers with %.9g. nlohmann-json stays private to reports/.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "analyzer/check.h"
#include "analyzer/verdict.h"
#include "reports/report_writer.h"

namespace ccert::reports {

/// The report as JSON text ("ccert_report": 1, "case", "verdict", "analyses", …).
std::string FormatJsonReport(const analyzer::CheckReport& report);

/// `ccert check` with the report writer wired in: analyzer::RunCheck with
/// options.write_report = WriteReports(…, formats, …) (reports/report_writer.h). Returns the
/// exit code (DESIGN.md §6, narrowed by options.fail_on).
int RunCheckCommand(analyzer::CheckOptions options, std::ostream& out, std::ostream& err,
                    const std::vector<ReportFormat>& formats = AllReportFormats());

}  // namespace ccert::reports
