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
