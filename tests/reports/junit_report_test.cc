// junit.xml: one testcase per analysis, failures for findings, errors for what is not proved,
// a skipped testcase per analysis not checked, and well-formed XML whatever the report's strings
// hold (checked by Python's XML parsers).
#include "reports/junit_report.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "reports/json_report.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

using testing::Coupled;
using testing::Falsified;
using testing::FreshDir;
using testing::Incomplete;
using testing::Proved;
using testing::RunCommand;
using testing::WriteText;

// Parses `xml` with xml.dom.minidom (strict: exit 1 on any well-formedness error), then prints
// the attribute `attribute` of the first element `element`, as ElementTree decodes it.
int ParseWithPython(const std::string& xml, const std::string& element,
                    const std::string& attribute, std::string* value) {
  const std::string dir = FreshDir("junit_report_test");
  WriteText(dir + "/junit.xml", xml);
  const std::string script =
      "import sys, xml.dom.minidom, xml.etree.ElementTree as ET\n"
      "xml.dom.minidom.parse(sys.argv[1])\n"
      "e = ET.parse(sys.argv[1]).getroot().find('.//' + sys.argv[2])\n"
      "sys.stdout.buffer.write(e.get(sys.argv[3]).encode('utf-8'))\n";
  WriteText(dir + "/parse.py", script);
  return RunCommand(
      "python3 " + dir + "/parse.py " + dir + "/junit.xml " + element + " " + attribute + " 2>&1",
      value);
}

TEST(JunitReport, FailsFindingsAndPassesProofs) {
  const std::string falsified = RenderJunitReport(FormatJsonReport(Falsified()));
  EXPECT_NE(falsified.find("<testsuite name=\"one_joint\" tests=\"2\" failures=\"1\" "
                           "errors=\"0\" skipped=\"1\""),
            std::string::npos)
      << falsified;
  // At the first conflicting row's line; no time measured in the sample.
  EXPECT_NE(falsified.find("<testcase classname=\"one_joint\" name=\"joint_compatibility(j0)\" "
                           "file=\"cases/one_joint.yaml\" line=\"16\" time=\"0.000\">\n"
                           "      <failure type=\"incompatible\" message=\""
                           "incompatible: after 2 admissible steps"),
            std::string::npos)
      << falsified;
  for (const char* body : {"  F_A(j0, lower) (cases/one_joint.yaml:16): lower bound on u\n",
                           "  initial: q = 0 rad, qd = 0 rad/s, qdd = 0 rad/s^2\n",
                           "  final:   q = 0.999 rad, qd = 1.5 rad/s, qdd = 0 rad/s^2\n",
                           "recommendations:\n  - replace F_P by F_P' (eq 26-29)\n",
                           "warnings:\n  - the witness saturates F_V\n"})
    EXPECT_NE(falsified.find(body), std::string::npos) << body;

  const std::string proved = RenderJunitReport(FormatJsonReport(Proved()));
  EXPECT_NE(proved.find("failures=\"0\" errors=\"0\""), std::string::npos);
  EXPECT_EQ(proved.find("<failure"), std::string::npos);
  EXPECT_NE(proved.find("<system-out>certified (proved)"), std::string::npos) << proved;
  EXPECT_NE(proved.find("<property name=\"certificate\" value=\"certificate.txt\"/>"),
            std::string::npos);
  EXPECT_EQ(falsified.find("certificate"), std::string::npos);
}

// Issue 16: every testcase names the case file and the line of its first constraint (a proof)
// or of its first conflicting row (a finding), and the time the analysis took; the suite's
// time is their sum.
TEST(JunitReport, TestcasesHaveFileLineAndTheirWallTime) {
  analyzer::CheckReport proved = Proved();
  ASSERT_EQ(proved.analyses.size(), 1u);
  proved.analyses[0].where = "cases/one_joint_ok.yaml:21";
  proved.analyses[0].wall_time_s = 1.2346;
  proved.analyses.push_back(proved.analyses[0]);
  proved.analyses[1].name = "second";
  proved.analyses[1].where = "";
  proved.analyses[1].wall_time_s = 0.5;
  const std::string xml = RenderJunitReport(FormatJsonReport(proved));
  EXPECT_NE(xml.find("name=\"joint_compatibility(j0)\" file=\"cases/one_joint_ok.yaml\" "
                     "line=\"21\" time=\"1.235\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"second\" file=\"cases/one_joint_ok.yaml\" time=\"0.500\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("skipped=\"1\" time=\"1.735\">"), std::string::npos) << xml;
  // A finding is at its first conflicting row even when its first constraint is elsewhere.
  analyzer::CheckReport falsified = Falsified();
  falsified.analyses[0].where = "cases/one_joint.yaml:3";
  falsified.analyses[0].wall_time_s = 0.0626;
  const std::string failing = RenderJunitReport(FormatJsonReport(falsified));
  EXPECT_NE(failing.find("file=\"cases/one_joint.yaml\" line=\"16\" time=\"0.063\""),
            std::string::npos)
      << failing;
  std::string line;
  ASSERT_EQ(ParseWithPython(failing, "testcase", "line", &line), 0) << line;
  EXPECT_EQ(line, "16");
}

TEST(JunitReport, ACoupledFailureNamesThePairTheStepsAndTheConflictingSubset) {
  const std::string xml = RenderJunitReport(FormatJsonReport(Coupled()));
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\" errors=\"0\""), std::string::npos) << xml;
  std::string message;
  ASSERT_EQ(ParseWithPython(xml, "failure", "message", &message), 0) << message << "\n" << xml;
  EXPECT_EQ(message,
            "asb_required: after 3 admissible steps F_O(body3, block) and F_A(joint2, lower) "
            "admit no common control (witness on pair (body3, block): 3 steps; conflicting "
            "subset: F_O(body3, block) (cases/coupled.yaml:33), F_A(joint2, lower) "
            "(cases/coupled.yaml:32))");
  for (const char* body :
       {"conflicting constraints (no common control at the final state):\n"
        "  F_O(body3, block) (cases/coupled.yaml:33), Farkas multiplier 1/3\n"
        "  F_A(joint2, lower) (cases/coupled.yaml:32), Farkas multiplier 2/3\n"
        "  margin -0.0121 rad/s\n"
        "witness on pair (body3, block): 3 steps\n"
        "  final: distance 0.0004 m, approach speed 0.61 m/s, allowed approach speed 0.04 m/s, "
        "absorbable speed 0.0043 m/s\n"
        "  joint1: q = 0.03 rad, qd = 1.5 rad/s, qdd = 50 rad/s^2\n"
        "  joint2: q = 0.285 rad, qd = -0.75 rad/s, qdd = -25 rad/s^2\n"
        "  joint3: q = -0.197 rad, qd = 0.2 rad/s, qdd = 10 rad/s^2\n"
        "  braking from the final state, the pair's smallest distance is -0.003 m\n"})
    EXPECT_NE(xml.find(body), std::string::npos) << body << "\n---\n" << xml;
  // Nothing of the joint witness's keys: no unknown state, no zero-step count.
  for (const char* absent : {"q = ?", "0 steps", "bound on u"})
    EXPECT_EQ(xml.find(absent), std::string::npos) << absent;
}

TEST(JunitReport, InconclusiveAndUnanalysedRowsAreErrors) {
  const std::string xml = RenderJunitReport(FormatJsonReport(Incomplete()));
  EXPECT_NE(xml.find("tests=\"4\" failures=\"0\" errors=\"2\" skipped=\"1\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"joint_compatibility(j1)\" file=\"cases/one_joint_ok.yaml\" "
                     "time=\"0.000\">\n      <error "
                     "type=\"inconclusive\""),
            std::string::npos);
  EXPECT_NE(xml.find("name=\"not_analysed\" file=\"cases/one_joint_ok.yaml\" time=\"0.000\">\n"
                     "      <error type=\"not_analysed\" "
                     "message=\"1 constraint rows were not analysed"),
            std::string::npos);
  // Not proved is an error, never skipped: the one skipped testcase is the not_checked entry.
  const size_t skipped = xml.find("<skipped");
  ASSERT_NE(skipped, std::string::npos);
  EXPECT_EQ(xml.find("<skipped", skipped + 1), std::string::npos);
  EXPECT_LT(xml.rfind("name=\"not_checked: ", skipped), skipped);
  EXPECT_GT(skipped, xml.find("name=\"not_analysed\""));
}

TEST(JunitReport, ListsWhatWasNotCheckedAsSkippedWithoutFailingACertifiedCase) {
  analyzer::CheckReport r = Proved();
  r.not_checked.push_back(testing::kAsbNotChecked);
  const std::string xml = RenderJunitReport(FormatJsonReport(r));
  EXPECT_NE(xml.find("<testsuite name=\"one_joint_ok\" tests=\"3\" failures=\"0\" errors=\"0\" "
                     "skipped=\"2\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("    <testcase classname=\"one_joint_ok\" name=\"not_checked: validity "
                     "between samples (Def. 2, DESIGN.md §3.4)\" file=\"cases/one_joint_ok.yaml\" "
                     "time=\"0.000\">\n      <skipped "
                     "message=\"not checked: validity between samples (Def. 2, DESIGN.md §3.4): "
                     "not analysed — no analysis yet bounds f inside a control period under the "
                     "case&apos;s execution model (exact), nor the first-order error of F_O/F_C, "
                     "nor sizes the envelopes e_j, e_c\"/>\n    </testcase>\n"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"not_checked: the configured ASB (max_deceleration)\" "
                     "file=\"cases/one_joint_ok.yaml\" time=\"0.000\">\n      <skipped "
                     "message=\"not checked: the configured ASB "
                     "(max_deceleration): not verified (DESIGN.md §3.5): no verdict rests on "
                     "it\"/>"),
            std::string::npos)
      << xml;
  EXPECT_EQ(xml.find("<failure"), std::string::npos);
  EXPECT_EQ(xml.find("<error"), std::string::npos);
  std::string message;
  ASSERT_EQ(ParseWithPython(xml, "skipped", "message", &message), 0) << message << "\n" << xml;
  EXPECT_EQ(message, std::string("not checked: ") + testing::kValidityNotChecked);
}

TEST(JunitReport, ParsesAsXmlWithTheHostileStringIntact) {
  analyzer::CheckReport r = Falsified();
  const std::string hostile = "a<b>&c\"d'e]]>f\n\tq̇ &amp; <!-- x --> <![CDATA[ y ]]>";
  r.case_name = hostile;
  r.analyses[0].name = hostile;
  r.analyses[0].reason = hostile;
  r.analyses[0].recommendations = {hostile};
  const std::string xml = RenderJunitReport(FormatJsonReport(r));
  std::string value;
  ASSERT_EQ(ParseWithPython(xml, "testcase", "classname", &value), 0) << value << "\n" << xml;
  EXPECT_EQ(value, hostile);
  ASSERT_EQ(ParseWithPython(xml, "failure", "message", &value), 0) << value;
  EXPECT_EQ(value, "incompatible: " + hostile);
}

TEST(JunitReport, ReplacesCharactersXmlCannotHold) {
  analyzer::CheckReport r = Falsified();
  r.case_name = std::string("bell\x07 nul") + '\0' + " end\xEF\xBF\xBF";
  const std::string xml = RenderJunitReport(FormatJsonReport(r));
  std::string value;
  ASSERT_EQ(ParseWithPython(xml, "testcase", "classname", &value), 0) << value;
  EXPECT_EQ(value, "bell\xEF\xBF\xBD nul\xEF\xBF\xBD end\xEF\xBF\xBD");
}

TEST(JunitReport, TheParserCheckRejectsMalformedXml) {
  std::string value;
  EXPECT_NE(ParseWithPython("<testsuites><testcase classname=\"a<b\"/></testsuites>", "testcase",
                            "classname", &value),
            0);
}

TEST(JunitReport, RejectsTextThatIsNotAReport) {
  EXPECT_THROW(RenderJunitReport("not json"), std::invalid_argument);
}

}  // namespace
}  // namespace ccert::reports
