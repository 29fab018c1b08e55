// `ccert verify-cert CASE CERTIFICATE`: loads both files and re-checks the certificate
// (analyzer/verify_cert.h).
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

std::optional<std::string> ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

}  // namespace

int RunVerifyCert(const std::string& case_path, const std::string& certificate_path,
                  std::ostream& out, std::ostream& err) {
  model::LoadResult<constraints::Case> loaded = constraints::LoadCaseFile(case_path);
  if (!loaded.ok()) {
    err << loaded.diagnostics.Format();
    return analyzer::kExitBadInput;
  }
  const std::optional<std::string> text = ReadFile(certificate_path);
  if (!text) {
    err << certificate_path << ":1:1: error: cannot open the certificate file\n";
    return analyzer::kExitBadInput;
  }
  const model::LoadResult<analyzer::CertificateFile> parsed =
      analyzer::ParseCertificateFile(*text, certificate_path);
  if (!parsed.ok()) {
    err << parsed.diagnostics.Format();
    return analyzer::kExitBadInput;
  }
  return analyzer::VerifyCertificate(*loaded.value, case_path, *parsed.value, certificate_path, out,
                                     err);
}

}  // namespace ccert::cli
