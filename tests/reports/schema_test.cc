// reports/report.schema.json: real reports (FormatJsonReport of constructed CheckReports, with
// and without the announced per-joint fields) validate; broken ones are rejected. Runs
// scripts/validate-report.py (python3-jsonschema) on files under the build tree.
#include <gtest/gtest.h>

#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "analyzer/check.h"
#include "constraints/case_file.h"
#include "reports/json_report.h"
#include "reports/report_writer.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

using testing::Coupled;
using testing::Falsified;
using testing::FreshDir;
using testing::Incomplete;
using testing::Proved;
using testing::RunCommand;
using testing::WithJointFields;
using testing::WriteText;
using Json = nlohmann::ordered_json;

// Exit code of one run of validate-report.py on every document of `reports` (file name stem,
// text); its output in `*output`, one "DIR/STEM.json: /pointer: message" line per error.
// One run for many documents: importing jsonschema costs ~0.7 s.
int Validate(const std::vector<std::pair<std::string, std::string>>& reports, std::string* output) {
  const std::string dir = FreshDir("schema_test");
  std::string files;
  for (const auto& [stem, text] : reports) {
    WriteText(dir + "/" + stem + ".json", text);
    files += " " + dir + "/" + stem + ".json";
  }
  return RunCommand("python3 " CCERT_SOURCE_DIR "/scripts/validate-report.py" + files + " 2>&1",
                    output);
}

TEST(ReportSchema, AcceptsRealReports) {
  std::string output;
  EXPECT_EQ(Validate({{"falsified", FormatJsonReport(Falsified())},
                      {"proved", FormatJsonReport(Proved())},
                      {"incomplete", FormatJsonReport(Incomplete())},
                      {"falsified_joint", FormatJsonReport(WithJointFields(Falsified()))},
                      {"incomplete_joint", FormatJsonReport(WithJointFields(Incomplete()))}},
                     &output),
            0)
      << output;
}

// What the analyzer writes today, as `ccert check` renders it: kind, joint, phase plane,
// witness, certificate. A field added without the schema fails here.
TEST(ReportSchema, AcceptsWhatCcertCheckWrites) {
  std::vector<std::pair<std::string, std::string>> reports;
  for (const auto& [stem, text] : {std::pair{"compatible", testing::kCompatibleCase},
                                   std::pair{"incompatible", testing::kIncompatibleCase}}) {
    auto loaded = constraints::LoadCaseString(text, std::string(stem) + ".yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
    analyzer::AnalysisOptions options;
    options.time_budget_s = 0.5;
    analyzer::CheckResult result = analyzer::AnalyzeCase(*loaded.value, options);
    if (result.has_certificate()) result.report.certificate_file = kCertificateFileName;
    reports.emplace_back(stem, FormatJsonReport(result.report));
  }
  std::string output;
  EXPECT_EQ(Validate(reports, &output), 0) << output;
}

// Exit code of validating every document of `reports` against the schema alone (jsonschema,
// as validate-report.py does, without its invariants: those read the joint witness's
// controls_rad_per_s and do not know a coupled witness yet); one "DIR/STEM.json: /pointer:
// message" line per error in `*output`.
int ValidateSchemaOnly(const std::vector<std::pair<std::string, std::string>>& reports,
                       std::string* output) {
  const std::string dir = FreshDir("schema_test_coupled");
  WriteText(dir + "/validate.py",
            "import json, sys, jsonschema\n"
            "v = jsonschema.Draft202012Validator(json.load(open(sys.argv[1])))\n"
            "status = 0\n"
            "for path in sys.argv[2:]:\n"
            "    for e in v.iter_errors(json.load(open(path))):\n"
            "        where = '/' + '/'.join(str(p) for p in e.absolute_path)\n"
            "        print(f'{path}: {where}: {e.message}')\n"
            "        status = 1\n"
            "sys.exit(status)\n");
  std::string files;
  for (const auto& [stem, text] : reports) {
    WriteText(dir + "/" + stem + ".json", text);
    files += " " + dir + "/" + stem + ".json";
  }
  return RunCommand("python3 " + dir +
                        "/validate.py " CCERT_SOURCE_DIR "/reports/report.schema.json" + files +
                        " 2>&1",
                    output);
}

// The invariants validate-report.py checks on a joint witness, for a coupled one: every joint's
// controls one fewer than the states, initial_state and final_state the first and last states.
void ExpectCoupledInvariants(const Json& w) {
  const Json& states = w["states"];
  ASSERT_FALSE(states.empty());
  for (const auto& [key, value] : w.items()) {
    if (key.rfind("controls_", 0) == 0) {
      EXPECT_EQ(value.size() + 1, states.size()) << key;
    }
  }
  for (const auto& [key, index] :
       {std::pair{"initial_state", size_t{0}}, std::pair{"final_state", states.size() - 1}})
    for (const auto& [k, v] : w[key].items()) {
      EXPECT_EQ(states[index][k], v) << key << " " << k;
    }
}

TEST(ReportSchema, AcceptsACoupledReportAndKeepsItsInvariants) {
  const std::string text = FormatJsonReport(Coupled());
  std::string output;
  EXPECT_EQ(ValidateSchemaOnly({{"coupled", text}}, &output), 0) << output;
  const Json j = Json::parse(text);
  ASSERT_EQ(j["analyses"][1]["kind"], "coupled_compatibility");
  ExpectCoupledInvariants(j["analyses"][1]["witness"]);
  // The joint analysis of the same report still passes the whole validator.
  Json joint_only = j;
  joint_only["analyses"].erase(1);
  joint_only["verdict"] = "certified";
  EXPECT_EQ(Validate({{"joint_only", joint_only.dump(2)}}, &output), 0) << output;
}

TEST(ReportSchema, RejectsBrokenCoupledWitnessesAndKeepsTheJointWitnessStrict) {
  const std::vector<std::pair<std::string, std::function<void(Json&)>>> broken_coupled = {
      {"no_pair", [](Json& w) { w.erase("pair"); }},
      {"joint_key", [](Json& w) { w["joint"] = "joint1"; }},
      {"no_distance", [](Json& w) { w["states"][2].erase("distance_m"); }},
      {"bare_state_key", [](Json& w) { w["initial_state"]["q_rad"] = 0; }},
      {"crossing_bounds", [](Json& w) { w["crossing"]["lower_bound_constraint"] = "F_A"; }},
      {"subset_row", [](Json& w) { w["conflicting_subset"][0].erase("farkas_multiplier"); }},
      {"multiplier", [](Json& w) { w["conflicting_subset"][1]["farkas_multiplier"] = "two"; }},
      {"joint_best_effort", [](Json& w) { w["best_effort"]["max_overshoot_rad"] = 0.1; }},
      {"controls", [](Json& w) { w["controls_joint1_rad_per_s"] = 3; }},
  };
  std::vector<std::pair<std::string, std::string>> reports;
  for (const auto& [stem, edit] : broken_coupled) {
    Json j = Json::parse(FormatJsonReport(Coupled()));
    edit(j["analyses"][1]["witness"]);
    reports.emplace_back(stem, j.dump(2));
  }
  // A joint analysis's witness may not take the coupled form, nor carry a conflicting subset.
  Json as_pair = Json::parse(FormatJsonReport(Coupled()));
  as_pair["analyses"][1]["kind"] = "joint_compatibility";
  reports.emplace_back("joint_kind_with_pair", as_pair.dump(2));
  Json subset = Json::parse(FormatJsonReport(WithJointFields(Falsified())));
  subset["analyses"][0]["witness"]["conflicting_subset"] =
      as_pair["analyses"][1]["witness"]["conflicting_subset"];
  reports.emplace_back("joint_with_subset", subset.dump(2));
  std::string output;
  EXPECT_EQ(ValidateSchemaOnly(reports, &output), 1) << output;
  for (const auto& [stem, text] : reports) {
    const std::string where =
        stem == "joint_with_subset" ? "/analyses/0/witness" : "/analyses/1/witness";
    EXPECT_NE(output.find("/" + stem + ".json: " + where), std::string::npos)
        << stem << " not rejected at " << where << ":\n"
        << output;
  }
}

struct Broken {
  std::string stem;
  std::function<void(Json&)> edit;  // applied to the falsified report with the joint fields
  std::string where;                // the JSON pointer the validator must name
};

TEST(ReportSchema, RejectsBrokenReports) {
  const std::vector<Broken> broken = {
      {"verdict", [](Json& j) { j["verdict"] = "certifed"; }, "/verdict"},
      {"no_analyses", [](Json& j) { j.erase("analyses"); }, "/"},
      {"extra_key", [](Json& j) { j["extra"] = 1; }, "/"},
      {"hash", [](Json& j) { j["case_hash"] = "0123"; }, "/case_hash"},
      {"evidence", [](Json& j) { j["analyses"][0]["evidence"] = "guessed"; },
       "/analyses/0/evidence"},
      {"kind", [](Json& j) { j["analyses"][0]["kind"] = ""; }, "/analyses/0/kind"},
      {"metric", [](Json& j) { j["analyses"][0]["metrics"]["margin_rad"] = "big"; },
       "/analyses/0/metrics/margin_rad"},
      {"not_replayed", [](Json& j) { j["analyses"][0]["witness"]["replayed"] = false; },
       "/analyses/0/witness/replayed"},
      {"no_witness", [](Json& j) { j["analyses"][0].erase("witness"); }, "/analyses/0"},
      {"sampled_certified",  // nothing sampled is ever called certified
       [](Json& j) {
         j["analyses"][0]["verdict"] = "certified";
         j["analyses"][0]["evidence"] = "sampled";
       },
       "/analyses/0/evidence"},
      {"missing_limit",
       [](Json& j) { j["analyses"][0]["joint"]["limits"].erase("qd_max_rad_per_s"); },
       "/analyses/0/joint/limits"},
      {"period", [](Json& j) { j["analyses"][0]["joint"]["dt_s"] = 0; }, "/analyses/0/joint/dt_s"},
      // What only the invariants of validate-report.py catch:
      {"one_control_too_many",
       [](Json& j) { j["analyses"][0]["witness"]["controls_rad_per_s"].push_back(0.0); },
       "/analyses/0/witness"},
      {"final_state", [](Json& j) { j["analyses"][0]["witness"]["final_state"]["q_rad"] = 0.5; },
       "/analyses/0/witness/final_state"},
      {"phase_plane", [](Json& j) { j["analyses"][0]["phase_plane"]["q_rad"].push_back(2.0); },
       "/analyses/0/phase_plane"},
      {"overall_verdict", [](Json& j) { j["verdict"] = "certified"; },  // analysis incompatible
       "/verdict"},
  };
  std::vector<std::pair<std::string, std::string>> reports;
  for (const Broken& b : broken) {
    Json j = Json::parse(FormatJsonReport(WithJointFields(Falsified())));
    b.edit(j);
    reports.emplace_back(b.stem, j.dump(2));
  }
  std::string output;
  EXPECT_EQ(Validate(reports, &output), 1) << output;
  for (const Broken& b : broken)
    EXPECT_NE(output.find("/" + b.stem + ".json: " + b.where + ": "), std::string::npos)
        << b.stem << " not rejected at " << b.where << ":\n"
        << output;
}

TEST(ReportSchema, RejectsBareNonFiniteNumbers) {
  std::string text = FormatJsonReport(Falsified());
  const std::string key = "\"max_overshoot_rad\": 0.56";
  text.replace(text.find(key), key.size(), "\"max_overshoot_rad\": NaN");
  std::string output;
  EXPECT_EQ(Validate({{"nan", text}}, &output), 2) << output;
}

}  // namespace
}  // namespace ccert::reports
