// CombineVerdicts as the table of DESIGN.md §6: the overall verdict from the analyses'
// verdicts, their remedies and the rows no analysis covers. Also the names and exit codes.
#include "analyzer/verdict.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ccert::analyzer {
namespace {

AnalysisReport A(Verdict verdict, Remedy remedy = Remedy::kNone) {
  AnalysisReport a;
  a.verdict = verdict;
  a.remedy = remedy;
  return a;
}

// A validity analysis (DESIGN.md §3.4) with `verdict`.
AnalysisReport Validity(Verdict verdict) {
  AnalysisReport a = A(verdict);
  a.kind = AnalysisKind::kValidity;
  return a;
}

struct Row {
  std::vector<AnalysisReport> analyses;
  size_t not_analysed;
  Verdict expected;
};

constexpr Verdict kC = Verdict::kCertified, kCA = Verdict::kCertifiedWithAsb,
                  kI = Verdict::kIncompatible, kR = Verdict::kAsbRequired, kV = Verdict::kInvalid,
                  kU = Verdict::kInconclusive;
constexpr Remedy kFix = Remedy::kReformulation;

TEST(CombineVerdicts, FollowsTheTableOfTheDesign) {
  const std::vector<Row> table = {
      // certified: every analysis proved, every row covered (also: nothing to analyse).
      {{A(kC), A(kC)}, 0, kC},
      {{}, 0, kC},
      // rows left unanalysed are never certified.
      {{A(kC)}, 3, kU},
      // inconclusive wherever an analysis is.
      {{A(kC), A(kU)}, 0, kU},
      // a finding with a known reformulation: incompatible, even beside one without.
      {{A(kC), A(kI, kFix)}, 0, kI},
      {{A(kI, kFix), A(kI)}, 0, kI},
      {{A(kI, kFix)}, 5, kI},
      // a finding without one: asb_required, from a falsified conflict or from an analysis
      // that cannot prove compatibility and knows no reformulation (Prop. 5).
      {{A(kI)}, 0, kR},
      {{A(kR), A(kU)}, 0, kR},
      // a finding outranks an inconclusive analysis.
      {{A(kU), A(kI, kFix)}, 0, kI},
      // a verified ASB covers findings and unproved compatibility, with every row covered.
      {{A(kI), A(kCA)}, 0, kCA},
      {{A(kU), A(kCA)}, 0, kCA},
      {{A(kI), A(kCA)}, 2, kR},
      {{A(kU), A(kCA)}, 2, kU},
      {{A(kC), A(kCA)}, 0, kC},
      {{A(kI), A(kCA), Validity(kC)}, 0, kCA},
      // ... but not a constraint whose validity between samples is undecided (an obstacle
      // row's, whose distances come from FCL): inconclusive, as without a conflict.
      {{A(kI), A(kCA), Validity(kU)}, 0, kU},
      {{A(kR), A(kCA), Validity(kU)}, 0, kU},
      {{A(kU), A(kCA), Validity(kU)}, 0, kU},
      // an invalid constraint outranks everything.
      {{A(kCA), A(kI, kFix), A(kV)}, 0, kV},
      {{A(kC), A(kV)}, 7, kV},
  };
  for (size_t i = 0; i < table.size(); ++i) {
    const Combined c = CombineVerdicts(table[i].analyses, table[i].not_analysed);
    EXPECT_EQ(c.verdict, table[i].expected)
        << "row " << i << ": got " << VerdictName(c.verdict) << ", " << c.reason;
    EXPECT_FALSE(c.reason.empty()) << "row " << i;
  }
}

TEST(CombineVerdicts, SaysWhyInTheWordsOfTheJointAnalysis) {
  EXPECT_EQ(CombineVerdicts({A(kI, kFix)}, 0).reason,
            "a joint's constraints admit a reachable state with an empty admissible set");
  EXPECT_EQ(CombineVerdicts({A(kC)}, 0).reason,
            "every joint's constraint set is proved compatible");
  EXPECT_EQ(CombineVerdicts({A(kC)}, 6).reason,
            "every joint is proved, but 6 coupled constraint rows were not analysed");
  EXPECT_EQ(CombineVerdicts({A(kU)}, 0).reason,
            "compatibility of some joint could be neither proved nor falsified");
}

TEST(CombineVerdicts, ACertifiedVerdictNamesTheAnalysesItRestsOn) {
  AnalysisReport joint, coupled;
  joint.verdict = coupled.verdict = Verdict::kCertified;
  joint.evidence = coupled.evidence = Evidence::kProved;
  coupled.kind = AnalysisKind::kCoupledCompatibility;
  const Combined c = CombineVerdicts({joint, joint, coupled}, 0);
  EXPECT_EQ(c.verdict, Verdict::kCertified);
  EXPECT_EQ(c.reason,
            "every constraint row is proved compatible, by joint_compatibility and "
            "coupled_compatibility (each analysis' warnings say what its proof assumes)");
}

TEST(Verdicts, NamesAndExitCodesAreThoseOfTheContract) {
  const std::vector<std::string> names = {
      "certified", "certified_with_asb", "incompatible", "asb_required", "invalid", "inconclusive"};
  const std::vector<int> codes = {0, 0, 1, 1, 1, 3};
  ASSERT_EQ(AllVerdicts().size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(VerdictName(AllVerdicts()[i]), names[i]);
    EXPECT_EQ(ExitCodeOf(AllVerdicts()[i]), codes[i]) << names[i];
  }
}

}  // namespace
}  // namespace ccert::analyzer
