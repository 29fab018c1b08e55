// Loads a case with the installed ccert libraries, analyses it and prints the verdict and
// the first line of its Markdown report. Exit 0 when the verdict is `certified`.
#include <cstdio>
#include <string>

#include "analyzer/check.h"
#include "constraints/case_file.h"
#include "reports/json_report.h"
#include "reports/markdown_report.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer CASE.yaml\n");
    return 2;
  }
  const auto loaded = ccert::constraints::LoadCaseFile(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s", loaded.diagnostics.Format().c_str());
    return 2;
  }
  const ccert::analyzer::CheckResult result =
      ccert::analyzer::AnalyzeCase(*loaded.value, ccert::analyzer::AnalysisOptions{});
  const std::string markdown =
      ccert::reports::RenderMarkdownReport(ccert::reports::FormatJsonReport(result.report));
  std::printf("ccert %s: %s: %s\n%s\n", ccert::analyzer::CcertVersion(),
              result.report.case_name.c_str(), ccert::analyzer::VerdictName(result.report.verdict),
              markdown.substr(0, markdown.find('\n')).c_str());
  return result.report.verdict == ccert::analyzer::Verdict::kCertified ? 0 : 1;
}
