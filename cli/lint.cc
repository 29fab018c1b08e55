// `ccert lint CASE…`: load, validate, print the normalised problem of each case, and one
// summary line for several.
#include <algorithm>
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

namespace {

struct LintCounts {
  int errors = 0, warnings = 0;
};

std::string Plural(int n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// One case: its diagnostics, its normalised problem and its closing line.
LintCounts LintOne(const std::string& case_path, std::ostream& out, std::ostream& err,
                   const std::vector<std::string>& package_path, bool annotate) {
  model::LoadResult<constraints::Case> loaded =
      constraints::LoadCaseFile(case_path, constraints::CaseLoadOptions{package_path});
  err << TerminalSafe(loaded.diagnostics.Format());
  if (annotate) out << DiagnosticAnnotations(loaded.diagnostics);
  LintCounts counts;
  for (const model::Diagnostic& d : loaded.diagnostics.items())
    counts.warnings += d.severity == model::Severity::kWarning ? 1 : 0;
  if (!loaded.ok()) {
    counts.errors = std::max(1, loaded.diagnostics.error_count());
    err << TerminalSafe(case_path) << ": " << Plural(counts.errors, "error") << "\n";
    return counts;
  }
  out << TerminalSafe(analyzer::FormatLint(*loaded.value));
  // One closing line a CI log can grep.
  const constraints::Case& c = *loaded.value;
  out << TerminalSafe(case_path) << ": valid: " << Plural(c.schema.num_joints(), "joint") << ", "
      << c.constraints.num_rows() << " control constraint rows, "
      << Plural(counts.warnings, "warning") << "\n";
  return counts;
}

}  // namespace

int RunLint(const std::vector<std::string>& case_paths, std::ostream& out, std::ostream& err,
            const std::vector<std::string>& package_path, const std::string& annotations) {
  const bool annotate = GithubAnnotationsOn(annotations);
  int invalid = 0;
  LintCounts total;
  for (const std::string& path : case_paths) {
    const LintCounts counts = LintOne(path, out, err, package_path, annotate);
    invalid += counts.errors > 0 ? 1 : 0;
    total.errors += counts.errors;
    total.warnings += counts.warnings;
  }
  const int n = static_cast<int>(case_paths.size());
  if (n > 1) {
    (invalid > 0 ? err : out) << "lint: " << Plural(n, "case file") << ": " << n - invalid
                              << " valid, " << invalid << " with errors; "
                              << Plural(total.errors, "error") << ", "
                              << Plural(total.warnings, "warning") << "\n";
  }
  return invalid > 0 ? analyzer::kExitBadInput : analyzer::kExitCertified;
}

int RunLint(const std::string& case_path, std::ostream& out, std::ostream& err,
            const std::vector<std::string>& package_path, const std::string& annotations) {
  return RunLint(std::vector<std::string>{case_path}, out, err, package_path, annotations);
}

}  // namespace ccert::cli
