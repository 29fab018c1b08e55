// `ccert verify-cert CASE CERTIFICATE`: re-checks a proof certificate written by `ccert check`
// (reachability/certificate.h) against the case, independently of the search that produced
// it. Exit codes (DESIGN.md §6): 0 every joint with control constraints is re-proved and the
// case has no coupled rows left unanalysed; 1 the certificate does not prove what it claims
// (a tree fails, or it is for other case content); 2 bad input (case or certificate file);
// 3 every proof in it re-checks but it does not cover the whole case.
#pragma once

#include <iosfwd>
#include <string>

namespace ccert::analyzer {

int RunVerifyCert(const std::string& case_path, const std::string& certificate_path,
                  std::ostream& out, std::ostream& err);

}  // namespace ccert::analyzer
