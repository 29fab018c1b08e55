// The certificate of a proved case re-checks (VerifyCertificate, behind `ccert verify-cert`):
// the paper's case study 2 with F_P' for one joint (500 Hz). The certificate of other case
// content, a tampered one, a malformed one and one of the old format are refused with their
// exit codes.
#include "analyzer/verify_cert.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "analyzer/certificate_file.h"
#include "analyzer/check.h"
#include "analyzer/verdict.h"
#include "constraints/case_file.h"
#include "tests/analyzer/one_joint_case.h"

namespace ccert::analyzer {
namespace {

std::string Case(double velocity) { return testing::OneJointCase("F_P'", "  q: [0]\n", velocity); }

void Write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

std::string Read(const std::filesystem::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// What `ccert check --report-dir` does for the certificate: analyse, then write the file.
CheckReport CheckAndWriteCertificate(const std::filesystem::path& case_path,
                                     const std::filesystem::path& certificate_path) {
  auto loaded = constraints::LoadCaseFile(case_path.string());
  if (!loaded.ok()) throw std::runtime_error(loaded.diagnostics.Format());
  const CheckResult result = AnalyzeCase(*loaded.value, AnalysisOptions());
  if (result.has_certificate()) {
    std::filesystem::create_directories(certificate_path.parent_path());
    Write(certificate_path, FormatCertificateFile(result.certificate));
  }
  return result.report;
}

// What `ccert verify-cert` does: load both files, then re-check.
int Verify(const std::filesystem::path& case_path, const std::filesystem::path& certificate_path,
           std::ostream& out, std::ostream& err) {
  auto loaded = constraints::LoadCaseFile(case_path.string());
  if (!loaded.ok()) throw std::runtime_error(loaded.diagnostics.Format());
  const auto parsed = ParseCertificateFile(Read(certificate_path), certificate_path.string());
  if (!parsed.ok()) {
    err << parsed.diagnostics.Format();
    return kExitBadInput;
  }
  return VerifyCertificate(*loaded.value, case_path.string(), *parsed.value,
                           certificate_path.string(), out, err);
}

TEST(VerifyCert, ReChecksTheCertificateOfAProvedCase) {
  const auto dir = std::filesystem::path(CCERT_BINARY_DIR) / "verify_cert_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto case_path = dir / "case.yaml";
  Write(case_path, Case(1.5));

  const auto cert = dir / "report" / "certificate.txt";
  ASSERT_EQ(CheckAndWriteCertificate(case_path, cert).verdict, Verdict::kCertified);
  ASSERT_TRUE(std::filesystem::exists(cert));

  std::ostringstream vout, verr;
  EXPECT_EQ(Verify(case_path, cert, vout, verr), kExitCertified) << vout.str() << verr.str();
  EXPECT_NE(vout.str().find("joint_compatibility(j0): proof re-checked (k = 1"), std::string::npos)
      << vout.str();
  EXPECT_NE(vout.str().find("valid"), std::string::npos);

  // Other case content: the hash differs, the certificate proves nothing about it.
  const auto other = dir / "other.yaml";
  Write(other, Case(1.6));
  std::ostringstream oout, oerr;
  EXPECT_EQ(Verify(other, cert, oout, oerr), kExitFinding);
  EXPECT_NE(oout.str().find("proves nothing about this case"), std::string::npos) << oout.str();

  // A tampered proof: the first proved leaf of the step claimed pruned.
  std::string text = Read(cert);
  const size_t step = text.find("obligation 1 ");
  ASSERT_NE(step, std::string::npos);
  const size_t tree = text.find("\nT ", step);
  ASSERT_NE(tree, std::string::npos);
  const size_t leaf = text.find('P', tree + 3);
  ASSERT_LT(leaf, text.find('\n', tree + 1));
  text[leaf] = 'X';
  const auto tampered = dir / "tampered.txt";
  Write(tampered, text);
  std::ostringstream tout, terr;
  EXPECT_EQ(Verify(case_path, tampered, tout, terr), kExitFinding);
  EXPECT_NE(tout.str().find("NOT re-proved"), std::string::npos) << tout.str();

  // A malformed section: bad input with the file's line and column.
  const auto garbage = dir / "garbage.txt";
  const size_t hash = Read(cert).find("case_hash ");
  Write(garbage, "ccert-certificate 3\n" + Read(cert).substr(hash, 27) +
                     "section joint_compatibility\njoint zero j0\nend_section "
                     "joint_compatibility\n");
  std::ostringstream gout, gerr;
  EXPECT_EQ(Verify(case_path, garbage, gout, gerr), kExitBadInput);
  EXPECT_NE(gerr.str().find("garbage.txt:4:7: error: expected a joint index"), std::string::npos)
      << gerr.str();

  // The format of an earlier version: bad input that says what to do.
  const auto old = dir / "old.txt";
  Write(old, "ccert-certificate 1\ncase_hash 0\n");
  std::ostringstream vout1, verr1;
  EXPECT_EQ(Verify(case_path, old, vout1, verr1), kExitBadInput);
  EXPECT_NE(verr1.str().find("old.txt:1:1: error: expected `ccert-certificate 3`"),
            std::string::npos)
      << verr1.str();
}

TEST(VerifyCert, JointsWithTheSameProblemShareAProofThatIsValidForEach) {
  // Two equal joints at 100 Hz: one searches the proof, the other re-checks it for its own
  // rows; both are reported alike and the certificate re-checks each tree on its own.
  std::string text = Case(1.5);
  text.replace(text.find("dt: 0.002"), 9, "dt: 0.01");
  const std::string one = "      - {name: j0, link: l0, type: revolute, axis: [0, 0, 1]}\n";
  text.replace(text.find(one), one.size(),
               one + "      - {name: j1, link: l1, type: revolute, axis: [0, 0, 1]}\n");
  text.replace(text.find("  q: [0]"), 8, "  q: [0, 0]");
  const auto dir = std::filesystem::path(CCERT_BINARY_DIR) / "verify_cert_test_shared";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto case_path = dir / "case.yaml";
  Write(case_path, text);
  const CheckReport report =
      CheckAndWriteCertificate(case_path, dir / "report" / "certificate.txt");
  ASSERT_EQ(report.verdict, Verdict::kCertified);
  ASSERT_EQ(report.analyses.size(), 4u);  // two compatibility analyses, then two validity ones
  ASSERT_EQ(report.analyses[0].metrics.size(), report.analyses[1].metrics.size());
  for (size_t i = 0; i < report.analyses[0].metrics.size(); ++i) {
    EXPECT_EQ(report.analyses[0].metrics[i].key, report.analyses[1].metrics[i].key);
    EXPECT_EQ(report.analyses[0].metrics[i].value, report.analyses[1].metrics[i].value)
        << report.analyses[0].metrics[i].key;
  }
  std::ostringstream vout, verr;
  EXPECT_EQ(Verify(case_path, dir / "report" / "certificate.txt", vout, verr), kExitCertified)
      << vout.str() << verr.str();
  EXPECT_NE(vout.str().find("joint_compatibility(j0): proof re-checked"), std::string::npos);
  EXPECT_NE(vout.str().find("joint_compatibility(j1): proof re-checked"), std::string::npos);
}

}  // namespace
}  // namespace ccert::analyzer
