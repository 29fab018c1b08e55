#include "analyzer/verify_cert.h"

#include <ostream>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/certificate_file.h"
#include "analyzer/verdict.h"
#include "constraints/case_file.h"

namespace ccert::analyzer {

int VerifyCertificate(const constraints::Case& c, const std::string& case_path,
                      const CertificateFile& cert, const std::string& certificate_path,
                      std::ostream& out, std::ostream& err) {
  const std::string hash = constraints::FormatContentHash(c.content_hash);
  if (cert.case_hash != hash) {
    out << "certificate " << certificate_path << " is for case content " << cert.case_hash
        << ", but " << case_path << " (with its robot and referenced files) hashes to " << hash
        << ": it proves nothing about this case; re-run ccert check\n";
    return kExitFinding;
  }
  // Every analysis re-checks its section; one without a section says what it leaves unproved.
  bool all_ok = true;
  std::vector<std::string> missing;
  for (const auto& analysis : AllAnalyses()) {
    CertificateSection section{analysis->kind(), "", 0};
    for (const CertificateSection& s : cert.sections)
      if (s.kind == analysis->kind()) section = s;
    const VerifyOutcome v = analysis->Verify(c, section, certificate_path);
    if (!v.error.empty()) {
      err << v.error;
      return kExitBadInput;
    }
    for (const std::string& line : v.lines) out << line << "\n";
    all_ok = all_ok && v.ok;
    missing.insert(missing.end(), v.missing.begin(), v.missing.end());
  }
  if (!all_ok) {
    out << "certificate " << certificate_path << ": invalid\n";
    return kExitFinding;
  }
  const Coverage coverage = CoverageOf(c);
  if (!missing.empty() || !coverage.not_analysed.empty()) {
    out << "certificate " << certificate_path << ": every proof in it re-checks, but it does "
        << "not cover the whole case:";
    for (const std::string& m : missing) out << " " << m << ";";
    if (!coverage.not_analysed.empty())
      out << " " << coverage.not_analysed.size() << " constraint rows no analysis covers;";
    out << " not certified\n";
    return kExitInconclusive;
  }
  out << "certificate " << certificate_path << ": valid; case " << c.name << " (" << hash
      << ") is certified: every constraint row is proved compatible by the proofs above\n";
  return kExitCertified;
}

}  // namespace ccert::analyzer
