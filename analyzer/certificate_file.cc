#include "analyzer/certificate_file.h"

#include <algorithm>
#include <optional>
#include <sstream>

namespace ccert::analyzer {
namespace {

constexpr const char* kMagic = "ccert-certificate 3";
// The format before compact proof trees: its sections are still read.
constexpr const char* kMagicFormat2 = "ccert-certificate 2";

std::optional<AnalysisKind> KindNamed(const std::string& name) {
  for (const auto& analysis : AllAnalyses())
    if (name == AnalysisKindName(analysis->kind())) return analysis->kind();
  return std::nullopt;
}

std::string KnownKinds() {
  std::vector<std::string> names;
  for (const auto& analysis : AllAnalyses()) names.push_back(AnalysisKindName(analysis->kind()));
  return model::JoinNames(names);
}

// The first word of a line (after leading blanks) and the rest.
std::pair<std::string, std::string> Words(const std::string& line) {
  const size_t start = line.find_first_not_of(" \t\r");
  if (start == std::string::npos) return {"", ""};
  const size_t end = line.find_first_of(" \t\r", start);
  if (end == std::string::npos) return {line.substr(start), ""};
  const size_t rest = line.find_first_not_of(" \t\r", end);
  std::string tail = rest == std::string::npos ? "" : line.substr(rest);
  while (!tail.empty() && (tail.back() == ' ' || tail.back() == '\t' || tail.back() == '\r'))
    tail.pop_back();
  return {line.substr(start, end - start), tail};
}

}  // namespace

std::string FormatCertificateFile(const CertificateFile& certificate) {
  std::ostringstream o;
  o << kMagic << "\n";
  o << "# Proofs of ccert check, one section per analysis; re-check them with\n"
       "# `ccert verify-cert CASE CERTIFICATE` (no search: every proof is re-derived).\n";
  if (!certificate.run_id.empty())
    o << "# written by ccert " << certificate.ccert_version << ", run " << certificate.run_id
      << ", started " << certificate.run_started_utc << "\n";
  o << "case_hash " << certificate.case_hash << "\n";
  for (const CertificateSection& s : certificate.sections) {
    if (s.body.empty()) continue;
    o << "section " << AnalysisKindName(s.kind) << "\n" << s.body;
    o << "end_section " << AnalysisKindName(s.kind) << "\n";
  }
  return o.str();
}

model::LoadResult<CertificateFile> ParseCertificateFile(const std::string& text,
                                                        const std::string& file) {
  model::LoadResult<CertificateFile> result;
  CertificateFile cert;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](int column, const std::string& message) {
    result.diagnostics.Error({file, line_no, column}, message, line);
    return result;
  };
  bool have_magic = false, have_hash = false;
  CertificateSection* open = nullptr;
  while (std::getline(in, line)) {
    ++line_no;
    // CRLF line ends and trailing blanks (an editor's, a transfer's) change nothing.
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
      line.pop_back();
    const auto [key, rest] = Words(line);
    if (open != nullptr) {
      if (key == "end_section") {
        if (rest != AnalysisKindName(open->kind))
          return fail(1,
                      std::string("expected `end_section ") + AnalysisKindName(open->kind) + "`");
        open = nullptr;
      } else {
        open->body += line + "\n";
      }
      continue;
    }
    if (key.empty() || key[0] == '#') continue;
    if (!have_magic) {
      if (line != kMagic && line != kMagicFormat2)
        return fail(1, std::string("expected `") + kMagic +
                           "` (a certificate of another format version: re-run ccert check)");
      have_magic = true;
    } else if (key == "case_hash" && !rest.empty() && rest.find(' ') == std::string::npos &&
               !have_hash) {
      cert.case_hash = rest;
      have_hash = true;
    } else if (key == "section" && have_hash) {
      const std::optional<AnalysisKind> kind = KindNamed(rest);
      if (!kind) return fail(9, "unknown analysis `" + rest + "`; known: " + KnownKinds());
      if (std::any_of(cert.sections.begin(), cert.sections.end(),
                      [&](const CertificateSection& s) { return s.kind == *kind; }))
        return fail(9, "a second section " + rest);
      cert.sections.push_back({*kind, "", line_no + 1});
      open = &cert.sections.back();
    } else {
      return fail(1, "unexpected `" + key + "` here");
    }
  }
  if (!have_magic) return fail(1, std::string("empty file: expected `") + kMagic + "`");
  if (open != nullptr)
    return fail(1, std::string("the file ends inside section ") + AnalysisKindName(open->kind) +
                       " (truncated certificate)");
  if (!have_hash) return fail(1, "no case_hash line");
  result.value = std::move(cert);
  return result;
}

}  // namespace ccert::analyzer
