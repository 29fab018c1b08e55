// `ccert check` writes a certificate for a proved case and `ccert verify-cert` re-checks it:
// the paper's case study 2 with F_P' for one joint (500 Hz). The certificate of other case
// content, a tampered one and a malformed one are refused with their exit codes.
#include "analyzer/verify_cert.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "analyzer/check.h"
#include "analyzer/verdict.h"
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

TEST(VerifyCert, ReChecksTheCertificateOfAProvedCase) {
  const auto dir = std::filesystem::path(CCERT_BINARY_DIR) / "verify_cert_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto case_path = dir / "case.yaml";
  Write(case_path, Case(1.5));

  CheckOptions options;
  options.case_path = case_path.string();
  options.report_dir = (dir / "report").string();
  options.progress = false;
  options.write_report = [](const CheckReport&, const std::string&, std::string*) { return true; };
  std::ostringstream out, err;
  ASSERT_EQ(RunCheck(options, out, err), kExitCertified) << out.str() << err.str();
  const auto cert = dir / "report" / "certificate.txt";
  ASSERT_TRUE(std::filesystem::exists(cert));
  EXPECT_FALSE(std::filesystem::exists(dir / "report" / "certificate.txt.tmp"));

  std::ostringstream vout, verr;
  EXPECT_EQ(RunVerifyCert(case_path.string(), cert.string(), vout, verr), kExitCertified)
      << vout.str() << verr.str();
  EXPECT_NE(vout.str().find("joint_compatibility(j0): proof re-checked (k = 1"), std::string::npos)
      << vout.str();
  EXPECT_NE(vout.str().find("valid"), std::string::npos);

  // Other case content: the hash differs, the certificate proves nothing about it.
  const auto other = dir / "other.yaml";
  Write(other, Case(1.6));
  std::ostringstream oout, oerr;
  EXPECT_EQ(RunVerifyCert(other.string(), cert.string(), oout, oerr), kExitFinding);
  EXPECT_NE(oout.str().find("proves nothing about this case"), std::string::npos) << oout.str();

  // A tampered proof: the first proved leaf of the step claimed pruned.
  std::string text = Read(cert);
  const size_t step = text.find("obligation 1 ");
  ASSERT_NE(step, std::string::npos);
  const size_t leaf = text.find("\nP ", step);
  ASSERT_NE(leaf, std::string::npos);
  text.replace(leaf + 1, text.find('\n', leaf + 1) - leaf - 1, "X");
  const auto tampered = dir / "tampered.txt";
  Write(tampered, text);
  std::ostringstream tout, terr;
  EXPECT_EQ(RunVerifyCert(case_path.string(), tampered.string(), tout, terr), kExitFinding);
  EXPECT_NE(tout.str().find("NOT re-proved"), std::string::npos) << tout.str();

  // A malformed file: bad input with file and line.
  const auto garbage = dir / "garbage.txt";
  Write(garbage, "ccert-certificate 1\ncase_hash 0\njoint zero j0\n");
  std::ostringstream gout, gerr;
  EXPECT_EQ(RunVerifyCert(case_path.string(), garbage.string(), gout, gerr), kExitBadInput);
  EXPECT_NE(gerr.str().find("garbage.txt:3:7: error: expected a joint index"), std::string::npos)
      << gerr.str();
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
  CheckOptions options;
  options.case_path = case_path.string();
  options.report_dir = (dir / "report").string();
  options.progress = false;
  CheckReport report;
  options.write_report = [&report](const CheckReport& r, const std::string&, std::string*) {
    report = r;
    return true;
  };
  std::ostringstream out, err;
  ASSERT_EQ(RunCheck(options, out, err), kExitCertified) << out.str() << err.str();
  ASSERT_EQ(report.analyses.size(), 2u);
  ASSERT_EQ(report.analyses[0].metrics.size(), report.analyses[1].metrics.size());
  for (size_t i = 0; i < report.analyses[0].metrics.size(); ++i) {
    EXPECT_EQ(report.analyses[0].metrics[i].key, report.analyses[1].metrics[i].key);
    EXPECT_EQ(report.analyses[0].metrics[i].value, report.analyses[1].metrics[i].value)
        << report.analyses[0].metrics[i].key;
  }
  std::ostringstream vout, verr;
  EXPECT_EQ(
      RunVerifyCert(case_path.string(), (dir / "report" / "certificate.txt").string(), vout, verr),
      kExitCertified)
      << vout.str() << verr.str();
  EXPECT_NE(vout.str().find("joint_compatibility(j0): proof re-checked"), std::string::npos);
  EXPECT_NE(vout.str().find("joint_compatibility(j1): proof re-checked"), std::string::npos);
}

}  // namespace
}  // namespace ccert::analyzer
