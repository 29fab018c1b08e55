// DIR/junit.xml: the report as JUnit XML for the test-report views of CI systems (GitLab,
// GitHub Actions reporters, Jenkins). Rendered from report.json. Standard library only here.
#pragma once

#include <string>
#include <string_view>

namespace ccert::reports {

/// JUnit XML for the report.json text `report_json`: one <testsuite> named after the case,
/// one <testcase> per analysis (classname = case name, name = analysis name, file = the case
/// file, line = the line of its first conflicting row for a finding, else of its first
/// constraint (the analysis' `where`), time = its wall_time_s with three decimals, 0.000 when
/// the report has none, e.g. with SOURCE_DATE_EPOCH; the suite's time is their sum):
///   certified, certified_with_asb      pass;
///   incompatible, asb_required, invalid <failure type=VERDICT message=REASON>;
///   inconclusive (or any other verdict) <error type=VERDICT message=REASON>: not proved is not
///                                        a pass, and must not look like a skipped test;
/// plus a testcase "not_analysed" with an <error> when constraint rows were not analysed
/// (they make the overall verdict inconclusive), and one <skipped message="not checked: …">
/// testcase "not_checked: SUBJECT" per entry of not_checked (an analysis of DESIGN.md §3 that
/// did not run: shown, never failing a certified case). Bodies hold the reason, conflicting
/// constraints, witness summary, recommendations and warnings. Text is XML-escaped; characters
/// XML 1.0 forbids (control characters) become U+FFFD. Deterministic. Throws
/// std::invalid_argument when `report_json` is not a ccert report.
std::string RenderJunitReport(std::string_view report_json);

}  // namespace ccert::reports
