// Tests of the `ccert simulate` output (reports/simulation_report.h) on a small hand-made trace.
#include "reports/simulation_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace ccert::reports {
namespace {

// Two joints, one pair, four steps; the ASB is sent at steps 1 and 2.
SimulationTrace SmallTrace() {
  SimulationTrace t;
  t.case_name = "demo <1>";
  t.case_file = "cases/demo.yaml";
  t.stamp = "ccert 0.1.0, run 0123456789abcdef, started 2026-12-17T00:00:00Z, case 42";
  t.dt = 0.002;
  t.execution = "exact";
  t.asb = "max_deceleration";
  t.task = "point (body6, [0, 0, 0.1])";
  t.time = {0.0, 0.002, 0.004, 0.006};
  t.joints = {{"joint1", "rad", -1.0, 1.0, {0.0, 0.5, 0.9, 0.1 / 3.0}, {1, 2, 3, 4}, {5, 6, 7, 8}},
              {"slide", "m", -0.5, 0.5, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}}};
  t.pairs = {{"(body6, wheel)", {0.3, 0.2, 0.15, 0.12}}};
  t.envelope_cartesian = 0.1;
  t.behaviour = {"task", "asb1", "asb1", "task"};
  t.qp_status = {"optimal", "optimal", "infeasible", "optimal"};
  t.metrics = {{"asb_triggers", 1}, {"min_distance_m", 0.12}};
  t.notes = {"the distance stayed above e_c"};
  return t;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(SimulationCsv, NamesTheRunThenOneRowPerStepWithUnitsInTheHeader) {
  const std::vector<std::string> lines = Lines(RenderSimulationCsv(SmallTrace()));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0], "# " + SmallTrace().stamp);
  EXPECT_EQ(lines[1],
            "t_s,behaviour,qp_status,q_joint1_rad,qd_joint1_rad_s,qdd_joint1_rad_s2,q_slide_m,"
            "qd_slide_m_s,qdd_slide_m_s2,d_body6_wheel_m");
  EXPECT_EQ(lines[3], "0.002,asb1,optimal,0.5,2,6,0,0,0,0.2");
  // Shortest round-trip numbers: 1/30 reads back exactly.
  const std::string last = lines[5];
  const std::string q = last.substr(last.find("optimal,") + 8);
  EXPECT_EQ(std::strtod(q.c_str(), nullptr), 0.1 / 3.0);
}

TEST(SimulationFigures, DrawEveryJointTheLimitsTheEnvelopeAndTheAsbSpans) {
  const auto figures = RenderSimulationFigures(SmallTrace());
  ASSERT_EQ(figures.size(), 4u);
  EXPECT_EQ(figures[0].first, "positions.svg");
  EXPECT_EQ(figures[3].first, "distances.svg");
  for (const auto& [name, svg] : figures) {
    EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u) << name;
    EXPECT_NE(svg.find("class=\"asb-span\""), std::string::npos) << name;
  }
  EXPECT_NE(figures[0].second.find("position limits"), std::string::npos);
  EXPECT_NE(figures[0].second.find(">joint1<"), std::string::npos);
  EXPECT_NE(figures[0].second.find(">slide<"), std::string::npos);
  EXPECT_NE(figures[3].second.find("envelope e_c"), std::string::npos);
  EXPECT_NE(figures[3].second.find("(body6, wheel)"), std::string::npos);

  SimulationTrace no_pairs = SmallTrace();
  no_pairs.pairs.clear();
  no_pairs.behaviour = {"task", "task", "task", "task"};
  const auto three = RenderSimulationFigures(no_pairs);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[0].second.find("class=\"asb-span\""), std::string::npos);
}

TEST(SimulationHtml, IsSelfContainedEscapedAndHoldsTheFiguresAndMetrics) {
  const std::string html = RenderSimulationHtml(SmallTrace());
  EXPECT_NE(html.find("Simulation of demo &lt;1&gt;"), std::string::npos);
  EXPECT_EQ(html.find("demo <1>"), std::string::npos);
  EXPECT_NE(html.find("default-src 'none'"), std::string::npos);
  EXPECT_NE(html.find("<code>asb_triggers</code></td><td>1</td>"), std::string::npos);
  EXPECT_NE(html.find("id=\"distances\""), std::string::npos);
  EXPECT_NE(html.find("not a proof"), std::string::npos);
  EXPECT_NE(html.find("href=\"simulation.csv\""), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

}  // namespace
}  // namespace ccert::reports
