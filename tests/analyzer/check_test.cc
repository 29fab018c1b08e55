// `ccert check` on one-joint cases of the paper's case study 2 (±1 rad, ±1.5 rad/s,
// ±2 rad/s², 500 Hz): F_P is incompatible with a replayed witness from rest and the F_P'
// recommendation; F_P' is certified with evidence "proved"; F_P* is inconclusive (tight),
// never incompatible; every report lists the analyses not checked (validity, a configured ASB).
#include "analyzer/check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "analyzer/result_groups.h"
#include "constraints/case_file.h"
#include "tests/analyzer/one_joint_case.h"

namespace ccert::analyzer {
namespace {

using testing::OneJointCase;

// The F_P' case with one more user row, "notch" (for each joint).
std::string NotchCase(const std::string& initial, const std::string& notch) {
  std::string text = OneJointCase("F_P'", initial);
  text.replace(
      text.find("initial:\n"), 9,
      "  - name: notch\n    for_each: joint\n    expression: \"" + notch + "\"\ninitial:\n");
  return text;
}

// `bmc_depth` 0: the default depth of the heuristic witness search.
CheckReport Analyze(const std::string& text, int bmc_depth = 0) {
  auto loaded = constraints::LoadCaseString(text, "one_joint.yaml");
  if (!loaded.ok()) throw std::runtime_error(loaded.diagnostics.Format());
  AnalysisOptions options;
  if (bmc_depth > 0) options.bmc_depth = bmc_depth;
  return AnalyzeCase(*loaded.value, options).report;
}

double First(const WitnessReport& w, const std::string& column) {
  return w.Column(column)->values.front();
}

double Last(const WitnessReport& w, const std::string& column) {
  return w.Column(column)->values.back();
}

const std::string& Conflicting(const WitnessReport& w, const std::string& role) {
  return w.Conflict(role)->constraint;
}

const Metric* Find(const AnalysisReport& a, const std::string& key) {
  for (const Metric& m : a.metrics)
    if (m.key == key) return &m;
  return nullptr;
}

TEST(Check, ThePhasePlaneCarriesTheBrakingRegionAndWhereTheWitnessEntersIt) {
  // ±1 rad, ±1.5 rad/s, ±2 rad/s²: at q̇ = 1.5 rad/s the joint needs 0.5625 rad to stop
  // (DESIGN.md §2), so the boundary towards q_M ends at q = 0.4375, and its mirror at −0.4375.
  const CheckReport r = Analyze(OneJointCase("F_P", "  q: [0]\n"));
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  const AnalysisReport& a = r.analyses[0];
  ASSERT_TRUE(a.phase_plane.has_value());
  ASSERT_TRUE(a.phase_plane->ivs_towards_max.has_value());
  ASSERT_TRUE(a.phase_plane->ivs_towards_min.has_value());
  const PhaseCurve& up = *a.phase_plane->ivs_towards_max;
  ASSERT_EQ(up.q.size(), 121u);
  ASSERT_EQ(up.qd.size(), 121u);
  EXPECT_EQ(up.q.front(), 1.0);
  EXPECT_EQ(up.qd.front(), 0.0);
  EXPECT_DOUBLE_EQ(up.qd.back(), 1.5);
  EXPECT_DOUBLE_EQ(up.q.back(), 1.0 - 0.5625);
  for (size_t i = 0; i < up.q.size(); ++i)  // on q + q̇²/4 = 1
    EXPECT_NEAR(up.q[i] + up.qd[i] * up.qd[i] / 4.0, 1.0, 1e-15) << i;
  EXPECT_DOUBLE_EQ(a.phase_plane->ivs_towards_min->q.back(), -1.0 + 0.5625);
  EXPECT_DOUBLE_EQ(a.phase_plane->ivs_towards_min->qd.back(), -1.5);
  // The naive witness from rest enters the region before its admissible set empties: the
  // entry is the first state with q + q̇²/4 > 1.
  ASSERT_TRUE(a.witness.has_value());
  ASSERT_TRUE(a.phase_plane->witness_ivs_entry.has_value());
  const size_t k = *a.phase_plane->witness_ivs_entry;
  const std::vector<double>& q = a.witness->Column("q_rad")->values;
  const std::vector<double>& qd = a.witness->Column("qd_rad_per_s")->values;
  ASSERT_LT(k, q.size());
  ASSERT_GT(k, 0u);
  EXPECT_GT(q[k] + qd[k] * qd[k] / 4.0, 1.0);
  EXPECT_LE(q[k - 1] + qd[k - 1] * qd[k - 1] / 4.0, 1.0);
}

TEST(Check, ABoundOnTheOtherSideStopsTheBrakingRegion) {
  // q ∈ [0.9, 1]: the boundary towards q_M would reach q = 0.4375; it stops at q_m = 0.9.
  std::string text = OneJointCase("F_P'", "  q: [0.95]\n");
  const std::string range = "position: {min: -1, max: 1}";
  ASSERT_NE(text.find(range), std::string::npos) << text;
  text.replace(text.find(range), range.size(), "position: {min: 0.9, max: 1}");
  const CheckReport r = Analyze(text);
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  ASSERT_TRUE(r.analyses[0].phase_plane.has_value());
  for (double q : r.analyses[0].phase_plane->ivs_towards_max->q) EXPECT_GE(q, 0.9);
}

TEST(Check, NaivePositionLimitIsIncompatibleWithAWitnessFromRest) {
  const CheckReport r = Analyze(OneJointCase("F_P", "  q: [0]\n"));
  EXPECT_EQ(r.verdict, Verdict::kIncompatible);
  EXPECT_EQ(ExitCodeOf(r.verdict), kExitFinding);
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  const AnalysisReport& a = r.analyses[0];
  EXPECT_EQ(a.evidence, Evidence::kFalsified);
  ASSERT_TRUE(a.witness.has_value());
  EXPECT_EQ(First(*a.witness, "q_rad"), 0.0);
  EXPECT_EQ(First(*a.witness, "qd_rad_per_s"), 0.0);
  EXPECT_EQ(Conflicting(*a.witness, "upper_bound"), "F_P(j0, upper)");
  EXPECT_EQ(Conflicting(*a.witness, "lower_bound"), "F_A(j0, lower)");
  const Metric* overshoot = Find(a, "max_overshoot_rad");
  ASSERT_NE(overshoot, nullptr);
  EXPECT_GE(overshoot->value, 0.560);
  EXPECT_LE(overshoot->value, 0.5625);
  const Metric* range = Find(a, "range_lost_rad");
  ASSERT_NE(range, nullptr);
  EXPECT_NEAR(range->value, 1e-6, 1e-15);
  const Metric* reformulated = Find(a, "reformulated_F_P'_proved");
  ASSERT_NE(reformulated, nullptr);
  EXPECT_EQ(reformulated->value, 1.0);
  ASSERT_FALSE(a.recommendations.empty());
  EXPECT_EQ(a.recommendations[0].rfind("replace F_P by F_P'", 0), 0u) << a.recommendations[0];
  // Issue 16: the line to edit (line 19 of OneJointCase holds `- builtin: "F_P"`) and the
  // replacement text, quoted because of the prime.
  EXPECT_NE(
      a.recommendations[0].find("(edit one_joint.yaml:19, the F_P entry, to `builtin: \"F_P'\"`)"),
      std::string::npos)
      << a.recommendations[0];
}

// Issue 16: the witness in words, with times in seconds. Case study 2's naive F_P at 500 Hz
// (±2 rad/s², ±1.5 rad/s): full acceleration from rest reaches 1.5 rad/s after 1.5 / 2 =
// 0.75 s; the run then holds, brakes and speeds up again until F_P and F_A cross at the limit.
TEST(Check, TheWitnessIsToldAsAMotionInSeconds) {
  const CheckReport r = Analyze(OneJointCase("F_P", "  q: [0]\n"));
  ASSERT_FALSE(r.analyses.empty());
  const std::string& reason = r.analyses[0].reason;
  EXPECT_NE(reason.find("): the joint speeds up at its full acceleration for 0.75 s to 1.5 rad/s"),
            std::string::npos)
      << reason;
  // The last hair of speed (controls sit 1e-12 inside [L, U]) is not a phase of its own.
  EXPECT_NE(reason.find("to 1.5 rad/s, then holds 1.5 rad/s for "), std::string::npos) << reason;
  EXPECT_NE(reason.find(" rad/s, where F_A(j0, lower)"), std::string::npos) << reason;
  EXPECT_NE(reason.find("it is at q = "), std::string::npos) << reason;
}

TEST(Check, BrakingAwarePositionLimitIsCertifiedByProof) {
  const CheckReport r = Analyze(OneJointCase("F_P'", "  q: [0]\n"));
  EXPECT_EQ(r.verdict, Verdict::kCertified) << r.reason << " / " << r.analyses[0].reason;
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  EXPECT_EQ(r.analyses[0].evidence, Evidence::kProved);
  const Metric* k = Find(r.analyses[0], "k");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->value, 1.0);
  const Metric* margin = Find(r.analyses[0], "min_margin_sampled_rad_per_s");
  ASSERT_NE(margin, nullptr);
  EXPECT_NEAR(margin->value, 1.07e-5, 0.02e-5);
  const Metric* range = Find(r.analyses[0], "range_lost_rad");
  ASSERT_NE(range, nullptr);
  EXPECT_NEAR(range->value, 1e-6, 1e-15);
}

TEST(Check, ACertifiedReportRestsOnTheValidityOfItsJointLimits) {
  const CheckReport r = Analyze(OneJointCase("F_P'", "  q: [0]\n"));
  EXPECT_EQ(r.verdict, Verdict::kCertified);
  ASSERT_EQ(r.analyses.size(), 2u);
  EXPECT_EQ(r.analyses[1].kind, AnalysisKind::kValidity);
  EXPECT_EQ(r.analyses[1].verdict, Verdict::kCertified);
  EXPECT_NE(r.reason.find("kept between samples (validity)"), std::string::npos) << r.reason;
  // Every e-state constraint of the case is a built-in joint limit: nothing is left unchecked.
  EXPECT_TRUE(r.not_checked.empty());
  EXPECT_EQ(FormatCheckSummary(r).find("not checked"), std::string::npos);
}

// Under linear_ramp the braking bound lets the position pass its limit inside a period (the
// ramp from q̇ to u overshoots q + u δt): with no envelope the case is invalid (exit 1) with the
// envelope that suffices; with e_j = 0.01 rad it is kept, but the samples beyond the limit lie
// outside the box the compatibility proof covers: inconclusive, not certified. The configured
// ASB is verified (asb analysis) but does not make an invalid envelope valid.
TEST(Check, ARampWithoutEnvelopeIsInvalidAndTheEnvelopeThatSufficesIsRecommended) {
  std::string text = OneJointCase("F_P'", "  q: [0]\n");
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"asb: none\n", "asb: max_deceleration\n"},
        {"execution: exact", "execution: linear_ramp"}}) {
    ASSERT_NE(text.find(from), std::string::npos) << text;
    text.replace(text.find(from), from.size(), to);
  }
  const CheckReport r = Analyze(text);
  EXPECT_EQ(r.verdict, Verdict::kInvalid) << r.reason;
  EXPECT_EQ(ExitCodeOf(r.verdict), kExitFinding);
  ASSERT_EQ(r.analyses.size(), 3u);
  EXPECT_EQ(r.analyses[2].kind, AnalysisKind::kAsb);
  EXPECT_EQ(r.analyses[2].verdict, Verdict::kCertifiedWithAsb) << r.analyses[2].reason;
  const AnalysisReport& v = r.analyses[1];
  EXPECT_EQ(v.verdict, Verdict::kInvalid);
  EXPECT_EQ(v.evidence, Evidence::kFalsified);
  ASSERT_FALSE(v.validity.empty());
  EXPECT_EQ(v.validity[0].status, "invalid");
  // One period from q = q_M braking from q̇ = |q̈| δt to 0: δt · |q̈| δt / 2 = 4e-6 rad.
  EXPECT_NEAR(v.validity[0].attained, 2.0 * 0.002 * 0.002 / 2.0, 1e-9);
  ASSERT_FALSE(v.recommendations.empty());
  EXPECT_NE(v.recommendations[0].find("set environment.envelopes.joint to at least"),
            std::string::npos)
      << v.recommendations[0];
  EXPECT_TRUE(r.not_checked.empty());
  const CheckReport enveloped = Analyze(text + "environment:\n  envelopes: {joint: 0.01}\n");
  EXPECT_EQ(enveloped.verdict, Verdict::kInconclusive) << enveloped.reason;
  ASSERT_EQ(enveloped.analyses.size(), 3u);
  EXPECT_NE(enveloped.analyses[1].reason.find("outside the limits' box"), std::string::npos)
      << enveloped.analyses[1].reason;
}

TEST(Check, TheNotCheckedLinesFollowTheNotAnalysedOnes) {
  CheckReport r;
  r.case_name = "c";
  r.case_hash = "0123456789abcdef";
  r.reason = "why";
  r.not_analysed = {"F_O(l, o): reads geometry"};
  r.not_checked = {"validity: not analysed"};
  EXPECT_EQ(FormatCheckSummary(r),
            "case c (0123456789abcdef): inconclusive\n  why\n  not analysed: F_O(l, o): reads "
            "geometry\n  not checked: validity: not analysed\n");
}

// Joints with the same problem and the same result are printed once (issue 16); a joint
// whose name is a prefix of another's (j1, j10) is not confused with it.
TEST(Check, TheSummaryPrintsTheSameResultOfConsecutiveJointsOnce) {
  CheckReport r;
  r.case_name = "c";
  r.case_hash = "0123456789abcdef";
  r.reason = "why";
  auto joint = [](const std::string& name, const std::string& reason) {
    AnalysisReport a;
    a.name = "joint_compatibility(" + name + ")";
    a.verdict = Verdict::kCertified;
    a.evidence = Evidence::kProved;
    a.reason = reason;
    a.recommendations = {"F_P(" + name + ") is fine"};
    a.joint = JointInfo{};
    a.joint->name = name;
    return a;
  };
  r.analyses = {joint("j1", "proved for j1"),  joint("j2", "proved for j2"),
                joint("j3", "proved for j3"),  joint("j4", "proved for j4"),
                joint("j10", "proved for j1"), joint("j11", "proved for j11")};
  EXPECT_EQ(FormatCheckSummary(r),
            "case c (0123456789abcdef): inconclusive\n  why\n"
            "  joint_compatibility(j1 … j4: 4 joints): certified (proved) — the same result for "
            "each; for j1:\n    proved for j1\n    recommendation: F_P(j1) is fine\n"
            "  joint_compatibility(j10): certified (proved)\n    proved for j1\n"
            "    recommendation: F_P(j10) is fine\n"
            "  joint_compatibility(j11): certified (proved)\n    proved for j11\n"
            "    recommendation: F_P(j11) is fine\n");
  r.analyses.resize(2);
  EXPECT_NE(FormatCheckSummary(r).find("  joint_compatibility(j1, j2): certified (proved) — the "
                                       "same result for each; for j1:\n"),
            std::string::npos)
      << FormatCheckSummary(r);
}

// A joint conflict (naive F_P) covered by a verified ASB, with every validity proved (exact
// execution): certified_with_asb, exit 0.
TEST(Check, AVerifiedAsbCoversAJointConflictWhenEverythingElseIsProved) {
  std::string text = OneJointCase("F_P", "  q: [0]\n");
  text.replace(text.find("asb: none\n"), 10, "asb: max_deceleration\n");
  const CheckReport r = Analyze(text);
  EXPECT_EQ(r.verdict, Verdict::kCertifiedWithAsb) << r.reason;
  EXPECT_EQ(ExitCodeOf(r.verdict), 0);
  ASSERT_EQ(r.analyses.size(), 3u);
  EXPECT_EQ(r.analyses[0].verdict, Verdict::kIncompatible);
  EXPECT_EQ(r.analyses[1].verdict, Verdict::kCertified);  // validity under exact execution
}

// The rule the summary shares with report.md and report.html (analyzer/result_groups.h).
TEST(ResultGroups, TakeTheSubjectOutAsAWholeWordAndGroupOnlyRunsOfEqualKeys) {
  EXPECT_EQ(SubjectOf("joint_compatibility(j3)"), "j3");
  EXPECT_EQ(SubjectOf("coupled_compatibility"), "");
  EXPECT_EQ(SubjectOf(""), "");
  EXPECT_EQ(WithoutSubject("F_P(j1, upper), j10, xj1, j1", "j1"),
            "F_P(\x01, upper), j10, xj1, \x01");
  EXPECT_EQ(WithoutSubject("j1", ""), "j1");
  const std::vector<std::string> none, recommendation = {"replace F_P(j1)"};
  EXPECT_EQ(ResultKey({"joint_compatibility", "certified", "proved", "why", &none, &none, ""}), "");
  const std::vector<std::string> rec2 = {"replace F_P(j2)"};
  EXPECT_EQ(ResultKey({"k", "v", "e", "F_P(j1)", &none, &recommendation, "j1"}),
            ResultKey({"k", "v", "e", "F_P(j2)", &none, &rec2, "j2"}));
  EXPECT_NE(ResultKey({"k", "v", "e", "F_P(j1)", &none, &recommendation, "j1"}),
            ResultKey({"k", "v", "sampled", "F_P(j2)", &none, &rec2, "j2"}));

  const std::vector<ResultGroup> groups = GroupConsecutive({"a", "a", "", "", "b", "a"});
  ASSERT_EQ(groups.size(), 5u);
  EXPECT_EQ(groups[0].first, 0u);
  EXPECT_EQ(groups[0].end, 2u);
  EXPECT_EQ(groups[1].size(), 1u);  // an empty key is never grouped
  EXPECT_EQ(groups[2].size(), 1u);
  EXPECT_EQ(groups[4].first, 5u);

  EXPECT_EQ(GroupLabel({"joint_compatibility(j1)"}, true), "joint_compatibility(j1)");
  EXPECT_EQ(GroupLabel({"validity(j1)", "validity(j2)", "validity(j3)"}, false),
            "validity(j1, j2, j3)");
  EXPECT_EQ(GroupLabel({"v(a)", "v(b)", "v(c)", "v(d)"}, false), "v(a … d: 4)");
  EXPECT_EQ(GroupLabel({"v(a)", "v(b)", "v(c)", "v(d)"}, true), "v(a … d: 4 joints)");
}

TEST(Check, ExactBrakingBoundIsInconclusiveAsTightNeverIncompatible) {
  const CheckReport r = Analyze(OneJointCase("F_P*", "  q: [0]\n"));
  EXPECT_EQ(r.verdict, Verdict::kInconclusive);
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  EXPECT_NE(r.analyses[0].reason.find("tight: margin 0 within rounding"), std::string::npos)
      << r.analyses[0].reason;
  ASSERT_FALSE(r.analyses[0].warnings.empty());
  EXPECT_NE(r.analyses[0].warnings[0].find("double-precision controller"), std::string::npos);
}

TEST(Check, InitialStateAlreadyInevitablyViolatingIsReportedAsSuch) {
  const CheckReport r = Analyze(OneJointCase("F_P'", "  q: [0.9]\n  qd: [1.5]\n"));
  EXPECT_EQ(r.verdict, Verdict::kAsbRequired);
  ASSERT_TRUE(r.analyses[0].witness.has_value());
  EXPECT_TRUE(r.analyses[0].witness->initial_state_empty);
  EXPECT_EQ(
      r.analyses[0].reason.rfind("the initial state is already an inevitable-violation state", 0),
      0u)
      << r.analyses[0].reason;
}

// Issue 17: two user rows that do not read q contradict each other, so the set is empty at
// rest at q = 0. The best-effort braking has no control to brake with: it ends at once and
// no overshoot is reported (it used to drift for 10^6 steps and report ~1799 rad).
TEST(Check, AnEmptySetAtRestReportsWhyThereIsNoOvershootInsteadOfDrifting) {
  auto loaded = constraints::LoadCaseFile(std::string(CCERT_SOURCE_DIR) +
                                          "/tests/analyzer/data/empty_admissible_set_at_rest.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  const CheckReport r = AnalyzeCase(*loaded.value, AnalysisOptions{}).report;
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  const AnalysisReport& a = r.analyses[0];
  ASSERT_TRUE(a.witness.has_value());
  EXPECT_TRUE(a.witness->initial_state_empty);
  ASSERT_NE(Find(a, "max_overshoot_rad"), nullptr);
  EXPECT_EQ(Find(a, "max_overshoot_rad")->value, 0.0);
  EXPECT_EQ(a.witness->best_effort_metrics[1].key, "steps");
  EXPECT_EQ(a.witness->best_effort_metrics[1].value, 0.0);
  EXPECT_EQ(a.reason.find("passes its position limit"), std::string::npos) << a.reason;
  const std::string why =
      "; no overshoot: the velocity, acceleration and jerk rows admit no control at the final "
      "state: there is no braking to measure an overshoot by";
  EXPECT_EQ(a.reason.substr(a.reason.size() - std::min(a.reason.size(), why.size())), why)
      << a.reason;
}

TEST(Check, AViolationInsideTheInitialSetIsAReplayedWitnessFromTheProofsBaseCase) {
  // The user's "notch" row empties the admissible set only near q = 0.35, inside the initial
  // box but at none of its corners or its centre: the heuristic search (one step deep here)
  // misses it, the base case of the induction covers every initial state and finds it.
  const CheckReport r = Analyze(
      NotchCase("  q: {min: [0.2], max: [0.8]}\n", "u[j] <= 10 * abs(q[j] - 0.35) - 0.1"), 1);
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  const AnalysisReport& a = r.analyses[0];
  EXPECT_EQ(a.evidence, Evidence::kFalsified) << a.reason;
  ASSERT_TRUE(a.witness.has_value());
  const double q0 = First(*a.witness, "q_rad");
  EXPECT_GT(q0, 0.35 - 0.0096);
  EXPECT_LT(q0, 0.35 + 0.0096);
  EXPECT_EQ(Conflicting(*a.witness, "upper_bound"), "notch(j0)");
  EXPECT_EQ(Conflicting(*a.witness, "lower_bound"), "F_A(j0, lower)");
  EXPECT_GT(a.witness->crossing.value, 0.0);
  EXPECT_EQ(r.verdict, Verdict::kAsbRequired);
}

TEST(Check, AViolationThreeStepsAwayIsFoundByTheCompleteBoundedCheck) {
  // From rest, q̇ grows by at most 2 rad/s² × 2 ms per step: the notch (empty near
  // q̇ = 0.01 rad/s) is out of reach for two steps and reachable in three, and only by
  // controls inside the admissible interval (full acceleration overshoots it). The
  // heuristic search is one step deep here and the induction (k ≤ 2) finds only
  // counterexamples to induction; the bounded check from the initial state finds it.
  const CheckReport r =
      Analyze(NotchCase("  q: [0]\n", "u[j] <= 100 * abs(qd[j] - 0.01) - 0.1"), 1);
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  const AnalysisReport& a = r.analyses[0];
  EXPECT_EQ(a.evidence, Evidence::kFalsified) << a.reason;
  ASSERT_TRUE(a.witness.has_value());
  EXPECT_EQ(a.witness->num_controls(), 3u);
  EXPECT_NEAR(Last(*a.witness, "qd_rad_per_s"), 0.01, 0.0011);
  EXPECT_EQ(Conflicting(*a.witness, "upper_bound"), "notch(j0)");
  EXPECT_GT(a.witness->crossing.value, 0.0);
}

TEST(Check, AnUnprovedSetReportsHowFarTheBoundedCheckProvedIt) {
  // F_P* is tight (inconclusive); the bounded check still proves the first steps.
  const CheckReport r = Analyze(OneJointCase("F_P*", "  q: [0]\n"));
  ASSERT_EQ(r.analyses.size(), 2u);  // the joint's compatibility, then its validity
  const AnalysisReport& a = r.analyses[0];
  EXPECT_EQ(a.verdict, Verdict::kInconclusive);
  const Metric* steps = Find(a, "bounded_check_steps");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(steps->value, 4.0);
  EXPECT_NE(a.reason.find("no state reachable within 4 steps has an empty admissible set"),
            std::string::npos)
      << a.reason;
}

}  // namespace
}  // namespace ccert::analyzer
