// The re-check behind `ccert verify-cert CASE CERTIFICATE` (cli/verify_cert.cc loads the
// files): a certificate written by `ccert check` (analyzer/certificate_file.h) against the case,
// independently of the searches that produced it: every analysis re-checks its own section
// (Analysis::Verify). Exit codes (DESIGN.md §6): 0 every proof re-checks and together they cover
// every row of the case; 1 the certificate does not prove what it claims (a proof fails, or it is
// for other case content); 2 bad input (case or certificate file); 3 every proof in it re-checks
// but it does not cover the case.
#pragma once

#include <iosfwd>
#include <string>

#include "analyzer/certificate_file.h"
#include "constraints/case_file.h"

namespace ccert::analyzer {

/// Re-checks `certificate` (read from `certificate_path`) against the case loaded from
/// `case_path`; writes a line per proof and the conclusion to `out`, a malformed section's
/// diagnostics to `err`. Returns the exit code above.
int VerifyCertificate(const constraints::Case& loaded, const std::string& case_path,
                      const CertificateFile& certificate, const std::string& certificate_path,
                      std::ostream& out, std::ostream& err);

}  // namespace ccert::analyzer
