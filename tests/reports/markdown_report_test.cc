// report.md: verdict first, the analyses table, findings with their conflicting constraints
// and witness, rendered from report.json text only and tolerant of absent fields.
#include "reports/markdown_report.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "analyzer/check.h"
#include "reports/json_report.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

using testing::Coupled;
using testing::Falsified;
using testing::Incomplete;
using testing::Proved;
using testing::WithJointFields;

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

TEST(MarkdownReport, OpensWithTheDeployAnswer) {
  EXPECT_EQ(FirstLine(RenderMarkdownReport(FormatJsonReport(Falsified()))),
            "## ❌ Do not deploy: incompatible. The controller can reach a state with no "
            "admissible control; a known reformulation removes the conflict.");
  EXPECT_EQ(FirstLine(RenderMarkdownReport(FormatJsonReport(Proved()))),
            "## ✅ Certified compatible.");
  EXPECT_EQ(
      FirstLine(RenderMarkdownReport(FormatJsonReport(Incomplete()))),
      "## ⚠️ Do not deploy yet: inconclusive. Nothing was found, but compatibility is not "
      "proved.");
}

TEST(MarkdownReport, ACertifiedVerdictSaysRightBelowItWhatItDoesNotCover) {
  analyzer::CheckReport r = Proved();
  r.not_checked.push_back(testing::kAsbNotChecked);
  const std::string md = RenderMarkdownReport(FormatJsonReport(r));
  EXPECT_EQ(md.rfind(std::string("## ✅ Certified compatible.\n\n"
                                 "every joint's constraint set is proved compatible\n\n"
                                 "**Not checked yet** (a certified verdict does not cover "
                                 "these):\n\n- ") +
                         testing::kValidityNotChecked + "\n- " + testing::kAsbNotChecked +
                         "\n\nCase `one_joint_ok`",
                     0),
            0u)
      << md;
  EXPECT_EQ(md.find("Can deploy"), std::string::npos);
}

TEST(MarkdownReport, EveryVerdictListsWhatWasNotCheckedNearTheTop) {
  for (const analyzer::CheckReport& r : {Falsified(), Incomplete(), Coupled()}) {
    const std::string md = RenderMarkdownReport(FormatJsonReport(r));
    const size_t at =
        md.find(std::string("**Not checked yet** (no verdict of this report covers these):\n\n- ") +
                testing::kValidityNotChecked + "\n\n");
    EXPECT_NE(at, std::string::npos) << md;
    EXPECT_LT(at, md.find("### Analyses")) << md;
  }
  analyzer::CheckReport none = Proved();
  none.not_checked.clear();  // a report that lists nothing: no empty heading
  EXPECT_EQ(RenderMarkdownReport(FormatJsonReport(none)).find("Not checked"), std::string::npos);
}

TEST(MarkdownReport, NamesTheCertificateWhenThereIsOne) {
  EXPECT_NE(RenderMarkdownReport(FormatJsonReport(Proved()))
                .find("Proof certificate: `certificate.txt` (re-checked independently by "
                      "`ccert verify-cert`).\n"),
            std::string::npos);
  EXPECT_EQ(RenderMarkdownReport(FormatJsonReport(Falsified())).find("certificate"),
            std::string::npos);
}

TEST(MarkdownReport, TabulatesEveryAnalysisWithItsKeyMetric) {
  const std::string md = RenderMarkdownReport(FormatJsonReport(Incomplete()));
  EXPECT_NE(
      md.find("| analysis | constraint set | evidence | verdict | key metric |\n"
              "|---|---|---|---|---|\n"
              "| `joint_compatibility(j0)` | `F_P*(j0, upper)`, `F_A(j0, lower)` | proved | "
              "✅ certified | `min_margin_proved_lower_bound_rad_per_s` = 1.07e-05 |\n"
              "| `joint_compatibility(j1)` | `F_P'(j1, upper)` | sampled | ⚠️ inconclusive "
              "| `min_margin_sampled_rad_per_s` = inf |\n"),
      std::string::npos)
      << md;
  EXPECT_NE(
      md.find("## Not proved\n\n### ⚠️ `joint_compatibility(j1)`: inconclusive (sampled)"),
      std::string::npos);
  // A certified analysis with a warning still shows it.
  EXPECT_NE(md.find("## Notes on certified analyses"), std::string::npos);
  EXPECT_NE(md.find("- F_P\\* is tight"), std::string::npos);
  EXPECT_NE(md.find("## Not analysed\n"), std::string::npos);
  EXPECT_NE(md.find("- F_O(body1, block): reads geometry (distance or J_AB)\n"), std::string::npos);
}

TEST(MarkdownReport, ShowsTheConflictWitnessAndRecommendationsOfAFinding) {
  const std::string md = RenderMarkdownReport(FormatJsonReport(Falsified()));
  for (const char* expected : {
           "## Findings\n\n### ❌ `joint_compatibility(j0)`: incompatible (falsified)\n",
           "- `F_A(j0, lower)` at `cases/one_joint.yaml:16`: sets the lower bound on u\n"
           "- `F_P(j0, upper)` at `cases/one_joint.yaml:14`: sets the upper bound on u\n",
           "**Witness** (replayed) on joint `j0`: 2 admissible steps (always the upper bound).",
           "| initial (step 0) | 0 | 0 | 0 | [-0.004, 0.004] |\n"
           "| final (step 2) | 0.999 | 1.5 | 0 | [1.496, 0.5] (empty) |\n",
           "- Crossing: the lower bound on u exceeds the upper bound by 0.996 rad/s.\n",
           "the joint passes its position limit by 0.56 rad (375 steps).\n",
           "- Every step: `witness_j0.csv`.\n",
           "**Recommendations**\n\n1. replace F_P by F_P' (eq 26-29)\n",
           "**Warnings**\n\n- the witness saturates F_V\n",
       })
    EXPECT_NE(md.find(expected), std::string::npos) << expected << "\n---\n" << md;
}

TEST(MarkdownReport, ShowsACoupledWitnessByPairWithItsConflictingSubsetAndEveryJoint) {
  const std::string md = RenderMarkdownReport(FormatJsonReport(Coupled()));
  for (const char* expected : {
           "| `coupled_compatibility` | `F_V(joint1)`, `F_A(joint2, lower)`, `F_O(body3, block)` "
           "| falsified | ❌ asb_required | `margin_rad_per_s` = -0.0121 |\n",
           "## Findings\n\n### ❌ `coupled_compatibility`: asb_required (falsified)\n",
           "**Witness** (replayed) on pair `(body3, block)`: 3 admissible steps (approach "
           "(body3, block) as fast as the constraints admit).\n\n",
           "At the final state (step 3): distance 0.0004 m · approach speed 0.61 m/s · allowed "
           "approach speed 0.04 m/s · absorbable in one step 0.0043 m/s · margin -0.0121 rad/s "
           "(empty).\n\n",
           "**Conflicting constraints** (these constraints admit no common control at the final "
           "state of the witness):\n\n"
           "- `F_O(body3, block)` at `cases/coupled.yaml:33`, Farkas multiplier `1/3`\n"
           "- `F_A(joint2, lower)` at `cases/coupled.yaml:32`, Farkas multiplier `2/3`\n\n",
           "| final state (step 3) | q [rad] | q̇ [rad/s] | q̈ [rad/s²] |\n"
           "|---|---|---|---|\n"
           "| `joint1` | 0.03 | 1.5 | 50 |\n"
           "| `joint2` | 0.285 | -0.75 | -25 |\n"
           "| `joint3` | -0.197 | 0.2 | 10 |\n\n",
           "- Best effort from the final state (brake every joint at full rate from the final "
           "state): the smallest distance of the pair is -0.003 m (240 steps); below 0 the link "
           "and the obstacle overlap.\n",
           "- Every step: `witness_body3_block.csv`.\n",
           "**Recommendations**\n\n1. configure and verify an ASB (ASB1: full joint "
           "deceleration)\n",
       })
    EXPECT_NE(md.find(expected), std::string::npos) << expected << "\n---\n" << md;
  // No joint-witness table with empty cells, no crossing of two bounds.
  for (const char* absent :
       {"admissible u [rad/s]", "| |", "sets the lower bound", "Crossing:", "on joint"})
    EXPECT_EQ(md.find(absent), std::string::npos) << absent << "\n---\n" << md;
}

TEST(MarkdownReport, SixJointsWithTheSameProblemAreOneRowAndOneSection) {
  const std::string md = RenderMarkdownReport(FormatJsonReport(testing::SameProblemOnJoints(6)));
  for (const char* expected : {
           "| `joint_compatibility(j0 … j5: 6 joints)` | `F_P(j0, upper)`, `F_A(j0, lower)` | "
           "falsified | ❌ incompatible | `max_overshoot_rad` = 0.56 |\n\n",
           "## Findings\n\n### ❌ `joint_compatibility(j0 … j5: 6 joints)`: incompatible "
           "(falsified) — the same result for each; details for `j0`\n\n"
           "after 2 admissible steps F_A(j0, lower) and F_P(j0, upper) admit no common control\n",
           "**Witness** (replayed) on joint `j0`: 2 admissible steps",
           "- Every step: `witness_j0.csv` (the same trace for all 6).\n",
           "**Recommendations**\n\n1. replace F_P by F_P' (eq 26-29)\n",
       })
    EXPECT_NE(md.find(expected), std::string::npos) << expected << "\n---\n" << md;
  EXPECT_EQ(testing::Count(md, "joint_compatibility("), 2u) << md;  // the row and the section
  EXPECT_EQ(testing::Count(md, "replace F_P by F_P'"), 1u) << md;
  EXPECT_EQ(testing::Count(md, "**Witness**"), 1u) << md;
  for (const char* absent : {"j1", "j5)`:", "witness_j1.csv"})
    EXPECT_EQ(md.find(absent), std::string::npos) << absent << "\n---\n" << md;

  // Two or three are named one by one.
  const std::string two = RenderMarkdownReport(FormatJsonReport(testing::SameProblemOnJoints(2)));
  EXPECT_NE(two.find("### ❌ `joint_compatibility(j0, j1)`: incompatible (falsified) — the same "
                     "result for each; details for `j0`\n"),
            std::string::npos)
      << two;
  EXPECT_NE(two.find("(the same trace for all 2)"), std::string::npos) << two;
}

TEST(MarkdownReport, JointsWithTheSameReasonButOtherNumbersAreShownEach) {
  analyzer::CheckReport r = testing::SameProblemOnJoints(3);
  r.analyses[1].metrics[2].value = 0.57;  // j1 overshoots more: its numbers differ
  // The terminal prints the same reason once; the page shows numbers, so j1 stands alone.
  EXPECT_NE(analyzer::FormatCheckSummary(r).find("joint_compatibility(j0, j1, j2):"),
            std::string::npos)
      << analyzer::FormatCheckSummary(r);
  const std::string md = RenderMarkdownReport(FormatJsonReport(r));
  for (const char* expected : {
           "### ❌ `joint_compatibility(j0)`: incompatible (falsified)\n\n",
           "### ❌ `joint_compatibility(j1)`: incompatible (falsified)\n\n",
           "### ❌ `joint_compatibility(j2)`: incompatible (falsified)\n\n",
           "| `joint_compatibility(j1)` | `F_P(j1, upper)`, `F_A(j1, lower)` | falsified | ❌ "
           "incompatible | `max_overshoot_rad` = 0.57 |\n",
       })
    EXPECT_NE(md.find(expected), std::string::npos) << expected << "\n---\n" << md;
  EXPECT_EQ(md.find("the same result"), std::string::npos) << md;
  // Their traces are the same, so they still share one CSV (reports/csv_traces.h).
  EXPECT_EQ(testing::Count(md, "- Every step: `witness_j0.csv`.\n"), 3u) << md;

  // Different joint limits also keep them apart, as does another witness.
  r = testing::SameProblemOnJoints(2);
  r.analyses[1].joint->upper[0] = 1.1;
  EXPECT_EQ(RenderMarkdownReport(FormatJsonReport(r)).find("the same result"), std::string::npos);
  r = testing::SameProblemOnJoints(2);
  r.analyses[1].witness->states[0].values[1] = 0.31;
  EXPECT_EQ(RenderMarkdownReport(FormatJsonReport(r)).find("the same result"), std::string::npos);
}

TEST(MarkdownReport, AJointNamedLikeANumberDoesNotMakeNumbersEqual) {
  // Joint "1" with x = 1 and joint "2" with x = 2: their names are taken out of the texts,
  // never out of the numbers.
  const std::string md = RenderMarkdownReport(
      R"j({"ccert_report": 1, "verdict": "incompatible", "analyses": [)j"
      R"j({"kind": "joint_compatibility", "name": "joint_compatibility(1)", "verdict": )j"
      R"j("incompatible", "evidence": "falsified", "reason": "joint 1 cannot stop", )j"
      R"j("metrics": {"x": 1}},)j"
      R"j({"kind": "joint_compatibility", "name": "joint_compatibility(2)", "verdict": )j"
      R"j("incompatible", "evidence": "falsified", "reason": "joint 2 cannot stop", )j"
      R"j("metrics": {"x": 2}}]})j");
  EXPECT_EQ(md.find("the same result"), std::string::npos) << md;
  EXPECT_NE(md.find("`x` = 2"), std::string::npos) << md;
}

TEST(MarkdownReport, OnlyConsecutiveJointsWithTheSameResultAreGrouped) {
  analyzer::CheckReport r = testing::SameProblemOnJoints(4);
  r.analyses[2].reason = "another reason";
  const std::string md = RenderMarkdownReport(FormatJsonReport(r));
  for (const char* expected : {"| `joint_compatibility(j0, j1)` |", "| `joint_compatibility(j2)` |",
                               "| `joint_compatibility(j3)` |"})
    EXPECT_NE(md.find(expected), std::string::npos) << expected << "\n---\n" << md;
}

TEST(MarkdownReport, ShowsTheAnnouncedJointLimitsAndLeavesOutNullOnes) {
  const std::string md = RenderMarkdownReport(FormatJsonReport(WithJointFields(Falsified())));
  EXPECT_NE(md.find("**Joint** `j0`: δt 0.01 s · q ∈ [-1, 1] rad · q̇ ∈ [-1.5, 1.5] rad/s · "
                    "q̈ ∈ [-2, 2] rad/s².\n"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("q⃛"), std::string::npos);
  // Without the fields there is no joint line at all.
  EXPECT_EQ(RenderMarkdownReport(FormatJsonReport(Falsified())).find("**Joint**"),
            std::string::npos);
}

TEST(MarkdownReport, EscapesMarkupFromTheReport) {
  analyzer::CheckReport r = Falsified();
  r.case_name = "x`y|z";
  r.reason = "<img src=x onerror=alert(1)> *bold* [link](http://e) | cell _em_ snake_case";
  r.analyses[0].constraints = {"F|P"};
  const std::string md = RenderMarkdownReport(FormatJsonReport(r));
  EXPECT_NE(md.find("Case ``x`y\\|z``"), std::string::npos) << md;
  EXPECT_NE(md.find("\\<img src=x onerror=alert(1)\\> \\*bold\\* \\[link\\](http://e) \\| cell "
                    "\\_em\\_ snake_case"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("<img"), md.find("\\<img") + 1);  // only escaped, once
  EXPECT_NE(md.find("| `F\\|P` |"), std::string::npos);
}

TEST(MarkdownReport, IsDeterministicAndToleratesAMinimalReport) {
  const std::string json = FormatJsonReport(Falsified());
  EXPECT_EQ(RenderMarkdownReport(json), RenderMarkdownReport(json));
  const std::string md = RenderMarkdownReport(
      R"({"ccert_report": 1, "analyses": [{"witness": {"crossing": 3}}, 7, {"metrics": []}]})");
  EXPECT_EQ(FirstLine(md), "## ⚠️ Do not deploy: unknown verdict `unknown`.");
  EXPECT_NE(md.find("| `analysis` | — | — | ⚠️ unknown | — |"), std::string::npos) << md;
}

TEST(MarkdownReport, RejectsTextThatIsNotAReport) {
  EXPECT_THROW(RenderMarkdownReport("{"), std::invalid_argument);
  EXPECT_THROW(RenderMarkdownReport(R"({"ccert_report": 2})"), std::invalid_argument);
  EXPECT_THROW(RenderMarkdownReport("[]"), std::invalid_argument);
}

}  // namespace
}  // namespace ccert::reports
