// reports/github_annotations.h: the workflow commands of a report, located at the conflicting
// row's line; escaping that no name or reason can break; certified analyses give none.
#include "reports/github_annotations.h"

#include <gtest/gtest.h>

#include <string>

#include "reports/json_report.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

TEST(GithubAnnotation, EscapesPropertiesAndMessageAsGithubRequires) {
  EXPECT_EQ(
      GithubAnnotation("error", "cases/a,b:c.yaml", 12, 5, "t: x, y", "50% done\r\nnext: a, b"),
      "::error file=cases/a%2Cb%3Ac.yaml,line=12,col=5,title=t%3A x%2C y::50%25 done%0D%0Anext: "
      "a, b\n");
  // No file: no line either (GitHub ignores a line without a file).
  EXPECT_EQ(GithubAnnotation("notice", "", 3, 1, "", "ok"), "::notice::ok\n");
  EXPECT_EQ(GithubAnnotation("warning", "f.yaml", 0, 7, "", "m"), "::warning file=f.yaml::m\n");
  // A newline in a name cannot start a second command.
  const std::string forged = GithubAnnotation("error", "x", 1, 0, "a\n::notice::", "b\n::error::c");
  EXPECT_EQ(forged.find('\n'), forged.size() - 1);
}

TEST(GithubAnnotations, AFindingIsAnErrorAtItsFirstConflictingRow) {
  const std::string out = RenderGithubAnnotations(FormatJsonReport(testing::Falsified()));
  EXPECT_EQ(
      out,
      "::error file=cases/one_joint.yaml,line=16,title=ccert%3A joint_compatibility(j0) "
      "incompatible::incompatible: after 2 admissible steps F_A(j0, lower) and F_P(j0, "
      "upper) admit no common control%0Arecommendation: replace F_P by F_P' (eq 26-29)\n"
      "::error file=cases/one_joint.yaml,title=ccert%3A one_joint incompatible::incompatible: "
      "a joint's constraints admit a reachable state with an empty admissible set\n");
}

TEST(GithubAnnotations, ACoupledFindingIsAtItsConflictingSubsetsFirstRow) {
  const std::string out = RenderGithubAnnotations(FormatJsonReport(testing::Coupled()));
  EXPECT_EQ(
      out.rfind("::error file=cases/coupled.yaml,line=33,title=ccert%3A coupled_compatibility ", 0),
      0u)
      << out;
}

TEST(GithubAnnotations, CertifiedGivesOneNoticeAndInconclusiveWarns) {
  EXPECT_EQ(
      RenderGithubAnnotations(FormatJsonReport(testing::Proved())),
      "::notice file=cases/one_joint_ok.yaml,title=ccert%3A one_joint_ok certified::certified: "
      "every joint's constraint set is proved compatible\n");
  const std::string out = RenderGithubAnnotations(FormatJsonReport(testing::Incomplete()));
  EXPECT_NE(
      out.find("::warning file=cases/one_joint_ok.yaml,title=ccert%3A joint_compatibility(j1) "
               "inconclusive::inconclusive: time budget of 1 s exhausted"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("::warning file=cases/one_joint_ok.yaml,title=ccert%3A two_joints not "
                     "analysed::1 constraint rows were not analysed (the verdict cannot be "
                     "certified):%0AF_O(body1, block): reads geometry (distance or J_AB)\n"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("::error"), std::string::npos) << out;
}

}  // namespace
}  // namespace ccert::reports
