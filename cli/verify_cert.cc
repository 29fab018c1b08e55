// `ccert verify-cert CASE CERTIFICATE`: loads both files and re-checks the certificate
// (analyzer/verify_cert.h).
#include <cstdint>
#include <optional>
#include <ostream>
#include <sstream>

#include "analyzer/certificate_file.h"
#include "analyzer/verdict.h"
#include "analyzer/verify_cert.h"
#include "cli/commands.h"
#include "constraints/case_file.h"
#include "model/text_file.h"

namespace ccert::cli {
namespace {

// The largest certificate read [bytes]: far above any proof the box budgets let a search
// keep (a few MB for the bundled cases), far below what would exhaust memory.
constexpr std::uintmax_t kMaxCertificateBytes = std::uintmax_t{1} << 30;

}  // namespace

int RunVerifyCert(const std::string& case_path, const std::string& certificate_path,
                  std::ostream& out, std::ostream& err,
                  const std::vector<std::string>& package_path) {
  model::LoadResult<constraints::Case> loaded =
      constraints::LoadCaseFile(case_path, constraints::CaseLoadOptions{package_path});
  if (!loaded.ok()) {
    err << TerminalSafe(loaded.diagnostics.Format());
    return analyzer::kExitBadInput;
  }
  std::string why;
  // A FIFO or a device (/dev/zero) is never opened, so it can neither block nor run on.
  const std::optional<std::string> text =
      model::ReadTextFile(certificate_path, &why, kMaxCertificateBytes);
  if (!text) {
    err << TerminalSafe(certificate_path)
        << ":1:1: error: cannot read the certificate file: " << TerminalSafe(why) << "\n";
    return analyzer::kExitBadInput;
  }
  const model::LoadResult<analyzer::CertificateFile> parsed =
      analyzer::ParseCertificateFile(*text, certificate_path);
  if (!parsed.ok()) {
    err << TerminalSafe(parsed.diagnostics.Format());
    return analyzer::kExitBadInput;
  }
  std::ostringstream checked, problems;
  const int code = analyzer::VerifyCertificate(*loaded.value, case_path, *parsed.value,
                                               certificate_path, checked, problems);
  out << TerminalSafe(checked.str());
  err << TerminalSafe(problems.str());
  return code;
}

}  // namespace ccert::cli
