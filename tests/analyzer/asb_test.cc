// Tests of the ASB analysis (analyzer/asb.h): the experiments' ASBs are verified (the cases
// stay inconclusive: their obstacle rows' validity is undecided); each property that fails is
// named and leaves the verdict to the compatibility analyses; the certificate section is
// re-derived by verify-cert.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "analyzer/check.h"
#include "analyzer/verify_cert.h"
#include "constraints/case_file.h"

namespace ccert::analyzer {
namespace {

// cases/<file> with textual edits (each `from` must occur once), loaded.
constraints::Case Load(const std::string& file,
                       const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  const std::string path = std::string(CCERT_SOURCE_DIR) + "/cases/" + file;
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  model::LoadResult<constraints::Case> loaded = constraints::LoadCaseString(text, path);
  EXPECT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  return std::move(*loaded.value);
}

AnalysisOptions Quick() {
  AnalysisOptions options;
  options.max_boxes = 20000;
  return options;
}

const AnalysisReport* AsbReport(const CheckReport& report) {
  for (const AnalysisReport& a : report.analyses)
    if (a.kind == AnalysisKind::kAsb) return &a;
  return nullptr;
}

double MetricOf(const AnalysisReport& a, const std::string& key) {
  for (const Metric& m : a.metrics)
    if (m.key == key) return m.value;
  ADD_FAILURE() << "no metric " << key;
  return 0.0;
}

// The ASB is verified, but the case is not certified: the obstacle rows' validity between
// samples is undecided (FCL distances), and a verified ASB does not cover that.
void ExpectAsbVerifiedButValidityUndecided(const CheckReport& report) {
  EXPECT_EQ(report.verdict, Verdict::kInconclusive) << report.reason;
  EXPECT_NE(report.reason.find("the configured ASB is verified, but validity between samples"),
            std::string::npos)
      << report.reason;
  const AnalysisReport* asb = AsbReport(report);
  ASSERT_NE(asb, nullptr);
  EXPECT_EQ(asb->verdict, Verdict::kCertifiedWithAsb) << asb->reason;
  bool undecided = false;
  for (const AnalysisReport& a : report.analyses)
    undecided |= a.name == "validity(obstacles)" && a.verdict == Verdict::kInconclusive;
  EXPECT_TRUE(undecided);
}

TEST(AsbAnalysis, Experiment2sAlgorithm1IsVerified) {
  const constraints::Case c = Load("07_experiment_2.yaml");
  const CheckResult result = AnalyzeCase(c, Quick());
  ExpectAsbVerifiedButValidityUndecided(result.report);
  const AnalysisReport* asb = AsbReport(result.report);
  ASSERT_NE(asb, nullptr);
  EXPECT_EQ(asb->name, "asb(max_deceleration)");
  EXPECT_EQ(asb->evidence, Evidence::kProved);
  // Braking at 0.9 × 1 rad/s² from 1.5 rad/s at 2 ms: ⌈1.5 / (0.9 · 1 · 0.002)⌉ = ⌈833.3⌉.
  EXPECT_EQ(MetricOf(*asb, "stop_steps"), 834);
  EXPECT_DOUBLE_EQ(MetricOf(*asb, "stop_time_s"), 834 * 0.002);
  // q_{i+1} = q_i + v_{i+1} δt with v_i = 1.5 − 0.0018 i: δt Σ_{i=1}^{833} (1.5 − 0.0018 i).
  double distance = 0.0;
  for (int i = 1; i <= 833; ++i) distance += (1.5 - 0.0018 * i) * 0.002;
  EXPECT_NEAR(MetricOf(*asb, "max_braking_distance_rad"), distance, 1e-9);
  EXPECT_EQ(MetricOf(*asb, "pairs"), static_cast<double>(c.schema.num_pairs()));
  EXPECT_GT(MetricOf(*asb, "max_sweep_m"), 0.0);
  // The online check costs at most 13 evaluations of every pair, against one per braking state.
  EXPECT_EQ(MetricOf(*asb, "distance_queries_per_step_max"), 13.0 * c.schema.num_pairs());
  EXPECT_EQ(MetricOf(*asb, "distance_queries_per_step_every_braking_state"),
            834.0 * c.schema.num_pairs());
  EXPECT_TRUE(result.report.not_checked.empty() ||
              result.report.not_checked[0].find("the configured ASB") == std::string::npos);
}

TEST(AsbAnalysis, Experiment3sAlgorithm2IsVerified) {
  const CheckResult result = AnalyzeCase(Load("08_experiment_3.yaml"), Quick());
  ExpectAsbVerifiedButValidityUndecided(result.report);
  const AnalysisReport* asb = AsbReport(result.report);
  ASSERT_NE(asb, nullptr);
  EXPECT_EQ(asb->name, "asb(mixable)");
  EXPECT_NE(asb->reason.find("ASB2 at alpha 0.9"), std::string::npos) << asb->reason;
  // prediction_factor 1: ⌈1.5 / (1 · 1 · 0.002)⌉ = 750 steps.
  EXPECT_EQ(MetricOf(*asb, "stop_steps"), 750);
}

// Each property that fails is named; the overall verdict is then the compatibility one.
TEST(AsbAnalysis, AFailingPropertyIsNamedAndLeavesTheVerdictToCompatibility) {
  struct Broken {
    std::vector<std::pair<std::string, std::string>> edits;
    std::string because;
  };
  const std::vector<Broken> broken = {
      {{{"  q: [0, 0, 0, 0, 0, 0]", "  q: [0, 0, 0, 0, 0, 0]\n  qd: [0.1, 0, 0, 0, 0, 0]"}},
       "the initial set is not one static state"},
      {{{"  envelopes: {joint: 0.1, cartesian: 0.1}", "  envelopes: {joint: 0.1, cartesian: 2.0}"}},
       "the initial state is closer than e_c = 2 m to an obstacle: ("},
      {{{"  acceleration: 1.0                 # ±1.0 rad/s²", "  acceleration: 1.0\n  jerk: 50"},
        {"  - builtin: F_A\n", "  - builtin: F_A\n  - builtin: F_J\n"}},
       "the case limits the jerk of joint 'joint1' (50 rad/s³)"},
  };
  for (const Broken& b : broken) {
    const CheckResult result = AnalyzeCase(Load("07_experiment_2.yaml", b.edits), Quick());
    const AnalysisReport* asb = AsbReport(result.report);
    ASSERT_NE(asb, nullptr) << b.because;
    EXPECT_EQ(asb->verdict, Verdict::kInconclusive) << b.because;
    EXPECT_NE(asb->reason.find("is not verified: " + b.because), std::string::npos) << asb->reason;
    EXPECT_NE(result.report.verdict, Verdict::kCertifiedWithAsb) << b.because;
    EXPECT_NE(result.report.verdict, Verdict::kCertified) << b.because;
  }
}

TEST(AsbAnalysis, NoAsbNoAnalysis) {
  const CheckResult result = AnalyzeCase(Load("06_experiment_1.yaml"), Quick());
  EXPECT_EQ(AsbReport(result.report), nullptr);
  EXPECT_EQ(result.report.verdict, Verdict::kCertified);
}

// verify-cert on `text` for `c`: its exit code and what it printed.
std::pair<int, std::string> Verify(const constraints::Case& c, const std::string& text) {
  model::LoadResult<CertificateFile> parsed = ParseCertificateFile(text, "certificate.txt");
  EXPECT_TRUE(parsed.ok()) << parsed.diagnostics.Format();
  std::ostringstream out, err;
  const int code = VerifyCertificate(c, c.file, *parsed.value, "certificate.txt", out, err);
  return {code, out.str() + err.str()};
}

TEST(AsbAnalysis, VerifyCertReDerivesTheSectionAndRefusesAnEditedOne) {
  const constraints::Case c = Load("08_experiment_3.yaml");
  const CheckResult result = AnalyzeCase(c, Quick());
  std::string text = FormatCertificateFile(result.certificate);
  ASSERT_NE(text.find("section asb\nasb mixable prediction_factor 1 alpha 0.9"), std::string::npos)
      << text;
  const auto [ok_code, ok_text] = Verify(c, text);
  EXPECT_NE(ok_text.find("asb(mixable): re-derived (stops within 750 steps"), std::string::npos)
      << ok_text;
  text.replace(text.find("stop_steps 750"), 14, "stop_steps 700");
  const auto [bad_code, bad_text] = Verify(c, text);
  EXPECT_EQ(bad_code, 1);
  EXPECT_NE(bad_text.find("asb: the section does not match what the case gives"), std::string::npos)
      << bad_text;
}

}  // namespace
}  // namespace ccert::analyzer
