// `ccert verify-cert CASE CERTIFICATE`: loads both files and re-checks the certificate
// (analyzer/verify_cert.h).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>

#include "analyzer/certificate_file.h"
#include "analyzer/verdict.h"
#include "analyzer/verify_cert.h"
#include "cli/commands.h"
#include "constraints/case_file.h"

namespace ccert::cli {
namespace {

// The largest certificate read [bytes]: far above any proof the box budgets let a search
// keep (a few MB for the bundled cases), far below what would exhaust memory.
constexpr std::uintmax_t kMaxCertificateBytes = std::uintmax_t{1} << 30;

// The text of a regular file of at most kMaxCertificateBytes; otherwise nullopt with the
// reason. A FIFO or a device (/dev/zero) is never opened, so it can neither block nor run on.
std::optional<std::string> ReadCertificate(const std::string& path, std::string* why) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    *why = "cannot open the certificate file" + (ec ? ": " + ec.message() : std::string());
    return std::nullopt;
  }
  if (!std::filesystem::is_regular_file(status)) {
    *why = "not a regular file: a certificate is the certificate.txt of a report directory";
    return std::nullopt;
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxCertificateBytes) {
    *why = ec ? "cannot read the certificate file: " + ec.message()
              : "the file has " + std::to_string(size) + " bytes, more than the " +
                    std::to_string(kMaxCertificateBytes) + " a certificate may have";
    return std::nullopt;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    *why = "cannot open the certificate file";
    return std::nullopt;
  }
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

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
  const std::optional<std::string> text = ReadCertificate(certificate_path, &why);
  if (!text) {
    err << TerminalSafe(certificate_path) << ":1:1: error: " << why << "\n";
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
