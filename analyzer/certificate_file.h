// The certificate file of `ccert check --report-dir DIR` (DIR/certificate.txt): the case
// content hash and one section per analysis whose proofs it stores. The framing is read here;
// each section's lines are read by its analysis alone (Analysis::Verify). Line-based text:
//   ccert-certificate 3
//   case_hash 0123456789abcdef
//   section joint_compatibility
//   …lines of the joint analysis…
//   end_section joint_compatibility
// Lines starting with '#' are comments. Format 3 writes proof trees compactly (one byte per
// node, reachability/certificate.cc); format 2 files (a node per line) are still read.
// Depends on analyzer/analysis.h and model/ only.
#pragma once

#include <string>
#include <vector>

#include "analyzer/analysis.h"
#include "model/diagnostics.h"

namespace ccert::analyzer {

struct CertificateFile {
  std::string case_hash;  // 16 hex digits (constraints::FormatContentHash)
  std::vector<CertificateSection> sections;
  /// The run that wrote it (CheckReport's fields of the same names), written as a comment
  /// line when given; not read back (a comment, outside the proof).
  std::string ccert_version;
  std::string run_id;
  std::string run_started_utc;
};

/// The file's text; sections with an empty body are left out.
std::string FormatCertificateFile(const CertificateFile& certificate);

/// Parses FormatCertificateFile's text; every error at FILE:LINE:COL (`file` names the
/// source). Each section's first_line is the file line where its body starts. An unknown
/// analysis name, a repeated section or a missing end_section is an error; the bodies are
/// not read here.
model::LoadResult<CertificateFile> ParseCertificateFile(const std::string& text,
                                                        const std::string& file);

}  // namespace ccert::analyzer
