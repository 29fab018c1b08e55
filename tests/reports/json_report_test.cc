// report.json: the fields of DESIGN.md §6 in a fixed order with fixed number formatting.
#include "reports/json_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reports/report_writer.h"

namespace ccert::reports {
namespace {

analyzer::CheckReport Sample() {
  analyzer::CheckReport r;
  r.case_name = "one_joint";
  r.case_file = "one_joint.yaml";
  r.case_hash = "0123456789abcdef";
  r.verdict = analyzer::Verdict::kIncompatible;
  r.reason = "a joint's constraints admit a reachable state with an empty admissible set";
  analyzer::AnalysisReport a;
  a.name = "joint_compatibility(j0)";
  a.verdict = analyzer::Verdict::kIncompatible;
  a.evidence = analyzer::Evidence::kFalsified;
  a.constraints = {"F_P(j0, upper)", "F_A(j0, lower)"};
  a.metrics = {{"max_overshoot_rad", 0.56}, {"range_lost_rad", 1e-6}};
  analyzer::WitnessReport w;
  w.subject = "j0";
  w.states = {{"q_rad", {0.0, 0.999}}, {"qd_rad_per_s", {0.0, 1.5}}, {"qdd_rad_per_s2", {0, 0}}};
  w.controls = {{"u_rad_per_s", {1.5}}};
  w.annotations = {{"admissible_lower_rad_per_s", {-0.004, 1.496}},
                   {"admissible_upper_rad_per_s", {0.004, 0.5}}};
  w.conflict = {{"lower_bound", "F_A(j0, lower)", "", ""},
                {"upper_bound", "F_P(j0, upper)", "", ""}};
  w.crossing = {"crossing_rad_per_s", 0.996};
  w.best_effort_metrics = {{"max_overshoot_rad", 0.56}};
  a.witness = w;
  a.recommendations = {"replace F_P by F_P'"};
  r.analyses.push_back(a);
  return r;
}

TEST(JsonReport, HoldsTheContractFieldsInOrder) {
  const std::string text = FormatJsonReport(Sample());
  const auto j = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(j["ccert_report"], 1);
  EXPECT_EQ(j["case"], "one_joint");
  EXPECT_EQ(j["verdict"], "incompatible");
  ASSERT_EQ(j["analyses"].size(), 1u);
  const auto& a = j["analyses"][0];
  EXPECT_EQ(a["name"], "joint_compatibility(j0)");
  EXPECT_EQ(a["evidence"], "falsified");
  EXPECT_EQ(a["metrics"]["max_overshoot_rad"], 0.56);
  EXPECT_EQ(a["witness"]["crossing"]["crossing_rad_per_s"], 0.996);
  EXPECT_EQ(a["witness"]["controls_rad_per_s"].size(), 1u);
  EXPECT_EQ(a["witness"]["final_state"]["q_rad"], 0.999);
  EXPECT_EQ(a["recommendations"][0], "replace F_P by F_P'");
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys,
            (std::vector<std::string>{"ccert_report", "case", "case_file", "case_hash", "verdict",
                                      "reason", "analyses", "not_analysed", "not_checked"}));
  EXPECT_EQ(j["not_checked"], nlohmann::ordered_json::array());
}

TEST(JsonReport, ListsWhatWasNotCheckedAfterWhatWasNotAnalysed) {
  analyzer::CheckReport r = Sample();
  r.verdict = analyzer::Verdict::kCertified;
  r.not_analysed = {"F_O(body1, block): reads geometry (distance or J_AB)"};
  r.not_checked = {"validity between samples (Def. 2, DESIGN.md §3.4): not analysed — …",
                   "the configured ASB (mixable): not verified (DESIGN.md §3.5): no verdict "
                   "rests on it"};
  const std::string text = FormatJsonReport(r);
  EXPECT_NE(
      text.find("  \"not_analysed\": [\n"
                "    \"F_O(body1, block): reads geometry (distance or J_AB)\"\n"
                "  ],\n"
                "  \"not_checked\": [\n"
                "    \"validity between samples (Def. 2, DESIGN.md §3.4): not analysed — …\",\n"
                "    \"the configured ASB (mixable): not verified (DESIGN.md §3.5): no verdict "
                "rests on it\"\n"
                "  ]\n"),
      std::string::npos)
      << text;
}

TEST(JsonReport, WitnessStatesAndControlsReadBackBitForBit) {
  analyzer::CheckReport r = Sample();
  // A control nudged 1e-12 inside its bound, as the witness search does: 9 digits would
  // round it onto (or past) the bound.
  const double nudged = 1.5 - 1e-12;
  const double state = 0.1 + 0.2;  // 0.30000000000000004
  r.analyses[0].witness->controls[0].values = {nudged};
  r.analyses[0].witness->states[0].values[1] = state;
  const auto j = nlohmann::ordered_json::parse(FormatJsonReport(r));
  const auto& w = j["analyses"][0]["witness"];
  EXPECT_EQ(w["controls_rad_per_s"][0].get<double>(), nudged);
  EXPECT_EQ(w["final_state"]["q_rad"].get<double>(), state);
  EXPECT_EQ(w["states"][1]["q_rad"].get<double>(), state);
}

TEST(JsonReport, IsDeterministicAndWritesReportJson) {
  EXPECT_EQ(FormatJsonReport(Sample()), FormatJsonReport(Sample()));
  const std::string dir = std::string(CCERT_BINARY_DIR) + "/json_report_test_out";
  std::string error;
  ASSERT_TRUE(WriteReports(Sample(), "", dir, {ReportFormat::kJson}, &error)) << error;
  std::ifstream f(dir + "/report.json");
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_EQ(text.str(), FormatJsonReport(Sample()));
}

}  // namespace
}  // namespace ccert::reports
