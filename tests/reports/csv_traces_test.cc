// witness_<joint>.csv: one row per witness state; every number reads back to the same double.
#include "reports/csv_traces.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "reports/json_report.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

using testing::Coupled;
using testing::Falsified;
using testing::Proved;
using testing::WithJointFields;

constexpr const char* kHeader =
    "step,t_s,q_rad,qd_rad_per_s,qdd_rad_per_s2,u_rad_per_s,admissible_lower_rad_per_s,"
    "admissible_upper_rad_per_s";

std::vector<std::vector<std::string>> Rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

double Read(const std::string& cell) { return std::strtod(cell.c_str(), nullptr); }

TEST(CsvTraces, OneRowPerWitnessStateThatReadsBackExactly) {
  const analyzer::CheckReport report = Falsified();
  const std::vector<CsvTrace> traces = RenderWitnessCsvs(FormatJsonReport(report));
  ASSERT_EQ(traces.size(), 1u);
  EXPECT_EQ(traces[0].file_name, "witness_j0.csv");
  const auto rows = Rows(traces[0].text);
  const analyzer::WitnessReport& w = *report.analyses[0].witness;
  ASSERT_EQ(rows.size(), w.num_states() + 1);
  EXPECT_EQ(traces[0].text.substr(0, traces[0].text.find('\n')), kHeader);
  for (size_t k = 0; k < w.num_states(); ++k) {
    const std::vector<std::string>& r = rows[k + 1];
    ASSERT_EQ(r.size(), 8u) << k;
    EXPECT_EQ(r[0], std::to_string(k));
    EXPECT_EQ(r[1], "");  // no "joint": {"dt_s"} in this report
    for (size_t i = 0; i < 3; ++i)
      EXPECT_EQ(Read(r[2 + i]), w.states[i].values[k]) << k << " " << i;
    if (k < w.num_controls())
      EXPECT_EQ(Read(r[5]), w.controls[0].values[k]);
    else
      EXPECT_EQ(r[5], "");
    EXPECT_EQ(Read(r[6]), w.annotations[0].values[k]);
    EXPECT_EQ(Read(r[7]), w.annotations[1].values[k]);
  }
  // The values 9 digits would round: 0.1 + 0.2 and a control nudged 1e-12 inside its bound.
  EXPECT_EQ(rows[2][2], "0.30000000000000004");
  EXPECT_EQ(rows[1][5], "1.499999999999");
}

TEST(CsvTraces, TimeIsStepTimesTheJointPeriod) {
  const auto traces = RenderWitnessCsvs(FormatJsonReport(WithJointFields(Falsified())));
  ASSERT_EQ(traces.size(), 1u);
  const auto rows = Rows(traces[0].text);
  EXPECT_EQ(rows[1][1], "0");
  EXPECT_EQ(rows[2][1], "0.01");
  EXPECT_EQ(rows[3][1], "0.02");
}

// Issue 16: joints with the same problem have byte-identical traces: one file, shared.
TEST(CsvTraces, IdenticalTracesShareOneFileNamedAfterTheFirstAnalysis) {
  analyzer::CheckReport r = Falsified();
  r.analyses.push_back(r.analyses[0]);
  r.analyses.push_back(r.analyses[0]);
  r.analyses[1].witness->subject = "j1";
  r.analyses[2].witness->subject = "j2";
  r.analyses[2].witness->controls[0].values[0] += 0.25;  // j2's trace differs
  const auto traces = RenderWitnessCsvs(FormatJsonReport(r));
  ASSERT_EQ(traces.size(), 2u);
  EXPECT_EQ(traces[0].file_name, "witness_j0.csv");
  EXPECT_EQ(traces[0].analyses, (std::vector<size_t>{0, 1}));
  EXPECT_EQ(traces[1].file_name, "witness_j2.csv");
  EXPECT_EQ(traces[1].analyses, (std::vector<size_t>{2}));
}

TEST(CsvTraces, NoWitnessNoFile) {
  EXPECT_TRUE(RenderWitnessCsvs(FormatJsonReport(Proved())).empty());
}

TEST(CsvTraces, FileNamesStayInsideTheDirectoryAndDoNotCollide) {
  EXPECT_EQ(WitnessCsvFileName("../etc/passwd"), "witness_.._etc_passwd.csv");
  EXPECT_EQ(WitnessCsvFileName("arm/joint 1"), "witness_arm_joint_1.csv");
  analyzer::CheckReport r = Falsified();
  r.analyses.push_back(r.analyses[0]);
  r.analyses.push_back(r.analyses[0]);
  r.analyses[1].witness->subject = "j0";
  r.analyses[2].witness->subject = "j/0";  // sanitises to j_0, still unique
  // Different traces (identical ones share a file, below).
  r.analyses[1].witness->controls[0].values[0] += 0.25;
  r.analyses[2].witness->controls[0].values[0] += 0.5;
  const auto traces = RenderWitnessCsvs(FormatJsonReport(r));
  ASSERT_EQ(traces.size(), 3u);
  EXPECT_EQ(traces[0].file_name, "witness_j0.csv");
  EXPECT_EQ(traces[1].file_name, "witness_j0_2.csv");
  EXPECT_EQ(traces[2].file_name, "witness_j_0.csv");
}

TEST(CsvTraces, TheColumnsAreThoseOfTheTraceWhateverTheyAre) {
  // A trace of another analysis: two joints' positions, two controls, one annotation.
  analyzer::CheckReport r = Falsified();
  analyzer::WitnessReport& w = *r.analyses[0].witness;
  w.states = {{"q_j0_rad", {0.0, 0.5}}, {"q_j1_rad", {1.0, 1.5}}};
  w.controls = {{"u_j0_rad_per_s", {0.25}}, {"u_j1_rad_per_s", {-0.25}}};
  w.annotations = {{"margin_rad_per_s", {0.125, -0.5}}};
  const auto rows = Rows(RenderWitnessCsvs(FormatJsonReport(r))[0].text);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"step", "t_s", "q_j0_rad", "q_j1_rad", "u_j0_rad_per_s",
                                      "u_j1_rad_per_s", "margin_rad_per_s"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"0", "", "0", "1", "0.25", "-0.25", "0.125"}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"1", "", "0.5", "1.5", "", "", "-0.5"}));
}

TEST(CsvTraces, ACoupledWitnessHasEveryJointsColumnsAndIsNamedAfterItsPair) {
  const analyzer::CheckReport report = Coupled();
  const std::vector<CsvTrace> traces = RenderWitnessCsvs(FormatJsonReport(report));
  ASSERT_EQ(traces.size(), 1u);  // the proved joint analysis has no witness
  EXPECT_EQ(traces[0].file_name, "witness_body3_block.csv");
  const auto rows = Rows(traces[0].text);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{
                         "step",
                         "t_s",
                         "q_joint1_rad",
                         "qd_joint1_rad_per_s",
                         "qdd_joint1_rad_per_s2",
                         "q_joint2_rad",
                         "qd_joint2_rad_per_s",
                         "qdd_joint2_rad_per_s2",
                         "q_joint3_rad",
                         "qd_joint3_rad_per_s",
                         "qdd_joint3_rad_per_s2",
                         "u_joint1_rad_per_s",
                         "u_joint2_rad_per_s",
                         "u_joint3_rad_per_s",
                         "distance_m",
                         "approach_speed_m_per_s",
                         "allowed_approach_speed_m_per_s",
                         "absorbable_speed_m_per_s",
                         "margin_rad_per_s",
                     }));
  const analyzer::WitnessReport& w = *report.analyses[1].witness;
  for (size_t k = 0; k < 4; ++k) {
    const std::vector<std::string>& r = rows[k + 1];
    ASSERT_EQ(r.size(), 19u) << k;
    EXPECT_EQ(r[0], std::to_string(k));
    EXPECT_EQ(r[1], "");  // a coupled analysis has no "joint": {"dt_s"}
    for (size_t i = 0; i < 9; ++i) EXPECT_EQ(Read(r[2 + i]), w.states[i].values[k]) << k << i;
    for (size_t i = 0; i < 3; ++i) {
      if (k < 3)
        EXPECT_EQ(Read(r[11 + i]), w.controls[i].values[k]) << k << i;
      else
        EXPECT_EQ(r[11 + i], "");
    }
    for (size_t i = 0; i < 5; ++i) EXPECT_EQ(Read(r[14 + i]), w.annotations[i].values[k]) << k << i;
  }
  EXPECT_EQ(rows[4][18], "-0.0121");
}

TEST(CsvTraces, NonFiniteValuesAreSpelledOut) {
  analyzer::CheckReport r = Falsified();
  r.analyses[0].witness->annotations[1].values[2] = -std::numeric_limits<double>::infinity();
  const auto rows = Rows(RenderWitnessCsvs(FormatJsonReport(r))[0].text);
  EXPECT_EQ(rows[3][7], "-inf");
}

}  // namespace
}  // namespace ccert::reports
