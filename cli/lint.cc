// `ccert lint CASE`: load, validate, print the normalised problem.
#include <ostream>

#include "analyzer/lint.h"
#include "analyzer/verdict.h"
#include "cli/commands.h"
#include "constraints/case_file.h"

namespace ccert::cli {

int RunLint(const std::string& case_path, std::ostream& out, std::ostream& err,
            const std::vector<std::string>& package_path) {
  model::LoadResult<constraints::Case> loaded =
      constraints::LoadCaseFile(case_path, constraints::CaseLoadOptions{package_path});
  err << TerminalSafe(loaded.diagnostics.Format());
  if (!loaded.ok()) {
    const int errors = loaded.diagnostics.error_count();
    err << TerminalSafe(case_path) << ": " << errors << " error" << (errors == 1 ? "" : "s")
        << "\n";
    return analyzer::kExitBadInput;
  }
  out << TerminalSafe(analyzer::FormatLint(*loaded.value));
  return analyzer::kExitCertified;
}

}  // namespace ccert::cli
