#include "analyzer/verify_cert.h"

#include <cstdio>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>

#include "analyzer/joint_compatibility.h"
#include "analyzer/verdict.h"
#include "constraints/case_file.h"
#include "reachability/certificate.h"

namespace ccert::analyzer {

int RunVerifyCert(const std::string& case_path, const std::string& certificate_path,
                  std::ostream& out, std::ostream& err) {
  model::LoadResult<constraints::Case> loaded = constraints::LoadCaseFile(case_path);
  if (!loaded.ok()) {
    err << loaded.diagnostics.Format();
    return kExitBadInput;
  }
  std::ifstream f(certificate_path, std::ios::binary);
  if (!f) {
    err << certificate_path << ":1:1: error: cannot open the certificate file\n";
    return kExitBadInput;
  }
  std::ostringstream text;
  text << f.rdbuf();
  const model::LoadResult<reachability::Certificate> parsed =
      reachability::ParseCertificate(text.str(), certificate_path);
  if (!parsed.ok()) {
    err << parsed.diagnostics.Format();
    return kExitBadInput;
  }
  const constraints::Case& c = *loaded.value;
  const reachability::Certificate& cert = *parsed.value;
  const std::string hash = constraints::FormatContentHash(c.content_hash);
  if (cert.case_hash != hash) {
    out << "certificate " << certificate_path << " is for case content " << cert.case_hash
        << ", but " << case_path << " (with its robot and referenced files) hashes to " << hash
        << ": it proves nothing about this case; re-run ccert check\n";
    return kExitFinding;
  }
  const auto checks = reachability::CheckCertificate(
      cert, c.constraints, c.schema, [&c](int joint) { return InitialBoxOf(c, joint); });
  bool all_ok = true;
  std::set<std::string> covered;
  for (const auto& check : checks) {
    if (check.ok) {
      char margin[64];
      std::snprintf(margin, sizeof margin, "%.9g", check.min_margin);
      out << "  joint_compatibility(" << check.joint_name << "): proof re-checked (k = " << check.k
          << ", " << check.leaves << " leaves, admissible-interval width >= " << margin
          << " rad/s)\n";
      covered.insert(check.joint_name);
    } else {
      out << "  joint_compatibility(" << check.joint_name << "): NOT re-proved: " << check.error
          << "\n";
      all_ok = false;
    }
  }
  if (!all_ok) {
    out << "certificate " << certificate_path << ": invalid\n";
    return kExitFinding;
  }
  const reachability::JointExtraction ex =
      reachability::ExtractJointSystems(c.constraints, c.schema);
  std::vector<std::string> missing;
  for (const reachability::JointSystem& s : ex.joints)
    if (!s.rows.empty() && covered.count(s.joint_name) == 0) missing.push_back(s.joint_name);
  if (!missing.empty() || !ex.coupled.empty()) {
    out << "certificate " << certificate_path << ": every proof in it re-checks, but it does "
        << "not cover the whole case:";
    for (const std::string& m : missing) out << " joint " << m << " has no proof;";
    if (!ex.coupled.empty())
      out << " " << ex.coupled.size() << " coupled constraint rows are outside joint proofs;";
    out << " not certified\n";
    return kExitInconclusive;
  }
  out << "certificate " << certificate_path << ": valid; case " << c.name << " (" << hash
      << ") is certified: every joint's constraint set is proved compatible\n";
  return kExitCertified;
}

}  // namespace ccert::analyzer
