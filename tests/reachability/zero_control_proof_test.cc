// The witness-control proof (u = 0 admissible on the whole domain, Prop. 2): proved for the
// naive set with the obstacle rows (case study 1), refuted at a real point of the domain for
// F_A when the joints cannot stop in one step, and re-checked from its certificate, which
// refuses tampering (a changed tree, a dropped row, a row of another case).
#include "reachability/zero_control_proof.h"

#include <gtest/gtest.h>

#include <string>

#include "constraints/case_file.h"
#include "tests/reachability/bundled_case.h"

namespace ccert::reachability {
namespace {

using testing::LoadBundledCase;

TEST(ZeroControlProof, ProvesCaseStudy1EveryRowInOneBox) {
  const constraints::Case c = LoadBundledCase("01_case_study_1.yaml");
  const ZeroControlResult r = ProveZeroControl(c.constraints, c.schema, 4096);
  ASSERT_TRUE(r.proved) << r.failure;
  ASSERT_EQ(static_cast<int>(r.rows.size()), c.constraints.num_rows());
  // F_P's bound (q_M − q)/δt is exactly 0 at q = q_M and F_O's d/δt at d = 0: proved ≥ 0 by
  // exact interval bounds, without bisection.
  for (const ZeroControlRowProof& p : r.rows) {
    EXPECT_EQ(p.tree, "L") << c.constraints.rows()[static_cast<size_t>(p.row)].label;
    EXPECT_GE(p.min_bound, 0.0);
  }
}

TEST(ZeroControlProof, RefutesARowAtARealPointOfTheDomain) {
  // Case study 3: F_P' (the first rows) bounds u below 0 within |q̈| δt²/8 = 1e-6 rad of the
  // limit (eq 30: the range it gives up), so u = 0 is not a witness on the whole domain.
  const constraints::Case c = LoadBundledCase("05_case_study_3.yaml");
  const ZeroControlResult r = ProveZeroControl(c.constraints, c.schema, 4096);
  EXPECT_FALSE(r.proved);
  EXPECT_NE(r.failure.find("u = 0 is not admissible where F_P'(joint1, upper)"), std::string::npos)
      << r.failure;
  EXPECT_NE(r.failure.find("q[joint1] = 0.99999"), std::string::npos) << r.failure;
}

TEST(ZeroControlProof, RefutesAccelerationLimitsWhenAJointCannotStopInOneStep) {
  // Case study 2 (naive): q̇_M = 1.5 rad/s > |q̈| δt = 0.004 rad/s, so F_A(j, upper)
  // u ≤ q̇ + q̈_M δt excludes u = 0 wherever q̇ < −0.004 rad/s.
  const constraints::Case c = LoadBundledCase("02_case_study_2_naive.yaml");
  const ZeroControlResult r = ProveZeroControl(c.constraints, c.schema, 4096);
  EXPECT_FALSE(r.proved);
  EXPECT_NE(r.failure.find("u = 0 is not admissible where F_A("), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("qd[joint1] = -"), std::string::npos) << r.failure;
}

TEST(ZeroControlProof, ProvesTheSlowPlanarArmWhereEveryJointStopsInOneStep) {
  const constraints::Case c = LoadBundledCase("12_planar_wall_slow.yaml");
  const ZeroControlResult r = ProveZeroControl(c.constraints, c.schema, 4096);
  EXPECT_TRUE(r.proved) << r.failure;
}

TEST(ZeroControlProof, CertificateRechecksAndRefusesTampering) {
  const constraints::Case c = LoadBundledCase("01_case_study_1.yaml");
  const ZeroControlResult r = ProveZeroControl(c.constraints, c.schema, 4096);
  ASSERT_TRUE(r.proved);
  const std::string body = FormatZeroControlProof(c.constraints, r);
  const auto ok = CheckZeroControlProof(body, "cert.txt", 5, c.constraints, c.schema);
  ASSERT_TRUE(ok.ok()) << ok.diagnostics.Format();
  EXPECT_TRUE(ok.value->ok) << ok.value->error;
  EXPECT_EQ(ok.value->rows, c.constraints.num_rows());

  // A dropped row: the proof no longer covers the case.
  std::string dropped = body;
  const size_t last = dropped.rfind("row \"");
  dropped.erase(last);
  const auto d = CheckZeroControlProof(dropped, "cert.txt", 5, c.constraints, c.schema);
  ASSERT_TRUE(d.ok());
  EXPECT_FALSE(d.value->ok);

  // A tree that splits where it should not still has to end every box with a proof.
  std::string split = body;
  split.replace(split.find(" tree L"), 7, " tree S0 L L");
  const auto s = CheckZeroControlProof(split, "cert.txt", 5, c.constraints, c.schema);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s.value->ok);  // the line's leaf count (1) no longer matches
  // A malformed line is a located diagnostic.
  const auto bad =
      CheckZeroControlProof("witness_control one\n", "cert.txt", 5, c.constraints, c.schema);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.diagnostics.Format().find("cert.txt:5:1: error"), std::string::npos)
      << bad.diagnostics.Format();

  // The proof of case 1 does not prove case 3's rows (F_A, F_P').
  const constraints::Case other = LoadBundledCase("05_case_study_3.yaml");
  const auto o = CheckZeroControlProof(body, "cert.txt", 5, other.constraints, other.schema);
  EXPECT_FALSE(o.ok() && o.value->ok);
}

}  // namespace
}  // namespace ccert::reachability
