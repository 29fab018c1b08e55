// The certificate file's framing: one section per analysis, read back with the line where each
// body starts; unknown, repeated, unterminated sections and other versions are located errors.
#include "analyzer/certificate_file.h"

#include <gtest/gtest.h>

#include <string>

namespace ccert::analyzer {
namespace {

std::string ErrorOf(const std::string& text) {
  const auto r = ParseCertificateFile(text, "cert.txt");
  EXPECT_FALSE(r.ok());
  return r.diagnostics.Format();
}

TEST(CertificateFile, RoundTripsItsSections) {
  CertificateFile file;
  file.case_hash = "0123456789abcdef";
  file.sections.push_back({AnalysisKind::kJointCompatibility, "joint 0 j0\nk 1\n", 0});
  const std::string text = FormatCertificateFile(file);
  EXPECT_EQ(text.rfind("ccert-certificate 3\n", 0), 0u);
  const auto parsed = ParseCertificateFile(text, "cert.txt");
  ASSERT_TRUE(parsed.ok()) << parsed.diagnostics.Format();
  EXPECT_EQ(parsed.value->case_hash, file.case_hash);
  ASSERT_EQ(parsed.value->sections.size(), 1u);
  EXPECT_EQ(parsed.value->sections[0].kind, AnalysisKind::kJointCompatibility);
  EXPECT_EQ(parsed.value->sections[0].body, "joint 0 j0\nk 1\n");
  // The body starts after the magic line, two comment lines, case_hash and `section`.
  EXPECT_EQ(parsed.value->sections[0].first_line, 6);
  EXPECT_EQ(FormatCertificateFile(*parsed.value), text);
}

TEST(CertificateFile, AcceptsCrlfLineEndsAndTrailingBlanks) {
  const auto parsed = ParseCertificateFile(
      "ccert-certificate 3 \r\ncase_hash 0123456789abcdef\t\r\nsection joint_compatibility\r\n"
      "joint 0 \"j0\"\r\nend_section joint_compatibility  \r\n",
      "cert.txt");
  ASSERT_TRUE(parsed.ok()) << parsed.diagnostics.Format();
  EXPECT_EQ(parsed.value->case_hash, "0123456789abcdef");
  ASSERT_EQ(parsed.value->sections.size(), 1u);
  EXPECT_EQ(parsed.value->sections[0].body, "joint 0 \"j0\"\n");
}

// Format 2 (proof nodes one per line) is still read; its sections' node lines are read by
// reachability/certificate.cc (test Certificate.FormatTwoNodeLinesAreStillRead).
TEST(CertificateFile, AFormatTwoFileIsStillRead) {
  const auto parsed = ParseCertificateFile(
      "ccert-certificate 2\ncase_hash 0123456789abcdef\nsection joint_compatibility\nX\n"
      "end_section joint_compatibility\n",
      "cert.txt");
  ASSERT_TRUE(parsed.ok()) << parsed.diagnostics.Format();
  ASSERT_EQ(parsed.value->sections.size(), 1u);
  EXPECT_EQ(parsed.value->sections[0].body, "X\n");
}

TEST(CertificateFile, AnEmptySectionIsLeftOut) {
  CertificateFile file;
  file.case_hash = "0123456789abcdef";
  file.sections.push_back({AnalysisKind::kJointCompatibility, "", 0});
  EXPECT_EQ(FormatCertificateFile(file).find("\nsection "), std::string::npos);
}

TEST(CertificateFile, MalformedFramingIsALocatedError) {
  const std::string head = "ccert-certificate 3\ncase_hash 0123456789abcdef\n";
  EXPECT_NE(ErrorOf("").find("cert.txt: error: empty file"), std::string::npos) << ErrorOf("");
  EXPECT_NE(ErrorOf("ccert-certificate 1\n")
                .find("cert.txt:1:1: error: expected "
                      "`ccert-certificate 3` (a certificate of "
                      "another format version: re-run ccert check)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "section magic\nend_section magic\n")
                .find("cert.txt:3:9: error: unknown analysis `magic`; known: "
                      "joint_compatibility"),
            std::string::npos);
  const std::string one = "section joint_compatibility\nend_section joint_compatibility\n";
  EXPECT_NE(ErrorOf(head + one + one).find("cert.txt:5:9: error: a second section"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "section joint_compatibility\njoint 0 j0\n").find("truncated"),
            std::string::npos);
  EXPECT_NE(ErrorOf("ccert-certificate 3\nsection joint_compatibility\n")
                .find("cert.txt:2:1: error: unexpected `section` here"),
            std::string::npos);
  EXPECT_NE(ErrorOf("ccert-certificate 3\n").find("no case_hash line"), std::string::npos);
}

}  // namespace
}  // namespace ccert::analyzer
