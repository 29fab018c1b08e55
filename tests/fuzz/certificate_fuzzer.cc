// libFuzzer target for the certificate file: arbitrary bytes (and, seeded with certificates
// that `ccert check` wrote, mutated ones) go through ParseCertificateFile and, when they
// parse, through VerifyCertificate against one bundled case loaded once
// (cases/01_case_study_1.yaml). Nothing may crash, hang or leak; a parse failure must carry
// a message, and the re-check must end in one of the exit codes of DESIGN.md §6.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "analyzer/certificate_file.h"
#include "analyzer/verdict.h"
#include "analyzer/verify_cert.h"
#include "constraints/case_file.h"

#ifndef CCERT_SOURCE_DIR
#define CCERT_SOURCE_DIR "."
#endif

namespace {

namespace analyzer = ccert::analyzer;
namespace constraints = ccert::constraints;

constexpr const char* kCasePath = CCERT_SOURCE_DIR "/cases/01_case_study_1.yaml";

const constraints::Case& BundledCase() {
  static const constraints::Case* const loaded = [] {
    ccert::model::LoadResult<constraints::Case> result = constraints::LoadCaseFile(kCasePath);
    if (!result.ok()) std::abort();  // the bundled case must load
    return new constraints::Case(std::move(*result.value));
  }();
  return *loaded;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (std::size_t{1} << 16)) return 0;
  const constraints::Case& c = BundledCase();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const ccert::model::LoadResult<analyzer::CertificateFile> parsed =
      analyzer::ParseCertificateFile(text, "certificate.txt");
  if (parsed.ok() != parsed.value.has_value()) std::abort();
  if (!parsed.ok()) {
    if (!parsed.diagnostics.has_errors() || parsed.diagnostics.Format().empty()) std::abort();
    return 0;
  }
  std::ostringstream out, err;
  const int code =
      analyzer::VerifyCertificate(c, kCasePath, *parsed.value, "certificate.txt", out, err);
  if (code != analyzer::kExitCertified && code != analyzer::kExitFinding &&
      code != analyzer::kExitBadInput && code != analyzer::kExitInconclusive) {
    std::abort();
  }
  if (code == analyzer::kExitBadInput && err.str().empty()) std::abort();
  return 0;
}
