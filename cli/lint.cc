// `ccert lint CASE`: load, validate, print the normalised problem.
#include <cstdlib>
#include <ostream>
#include <string>
#include <string_view>

#include "analyzer/lint.h"
#include "analyzer/verdict.h"
#include "cli/commands.h"
#include "constraints/case_file.h"
#include "reports/github_annotations.h"

namespace ccert::cli {

bool GithubAnnotationsOn(const std::string& choice) {
  if (choice == "github") return true;
  if (choice == "none") return false;
  const char* ci = std::getenv("GITHUB_ACTIONS");
  return ci != nullptr && std::string_view(ci) == "true";
}

std::string DiagnosticAnnotations(const model::Diagnostics& diagnostics) {
  std::string out;
  size_t shown = 0;
  for (const model::Diagnostic& d : diagnostics.items()) {
    if (shown++ == model::kMaxDiagnosticsShown) break;
    const char* level = d.severity == model::Severity::kError     ? "error"
                        : d.severity == model::Severity::kWarning ? "warning"
                                                                  : "notice";
    out += reports::GithubAnnotation(level, d.where.file, d.where.line, d.where.column,
                                     std::string("ccert: ") + level, d.message);
  }
  return out;
}

int RunLint(const std::string& case_path, std::ostream& out, std::ostream& err,
            const std::vector<std::string>& package_path, const std::string& annotations) {
  model::LoadResult<constraints::Case> loaded =
      constraints::LoadCaseFile(case_path, constraints::CaseLoadOptions{package_path});
  err << TerminalSafe(loaded.diagnostics.Format());
  if (GithubAnnotationsOn(annotations)) out << DiagnosticAnnotations(loaded.diagnostics);
  if (!loaded.ok()) {
    const int errors = loaded.diagnostics.error_count();
    err << TerminalSafe(case_path) << ": " << errors << " error" << (errors == 1 ? "" : "s")
        << "\n";
    return analyzer::kExitBadInput;
  }
  out << TerminalSafe(analyzer::FormatLint(*loaded.value));
  // One closing line a CI log can grep.
  const constraints::Case& c = *loaded.value;
  int warnings = 0;
  for (const model::Diagnostic& d : loaded.diagnostics.items())
    warnings += d.severity == model::Severity::kWarning ? 1 : 0;
  out << TerminalSafe(case_path) << ": valid: " << c.schema.num_joints() << " joint"
      << (c.schema.num_joints() == 1 ? "" : "s") << ", " << c.constraints.num_rows()
      << " control constraint rows, " << warnings << " warning" << (warnings == 1 ? "" : "s")
      << "\n";
  return analyzer::kExitCertified;
}

}  // namespace ccert::cli
