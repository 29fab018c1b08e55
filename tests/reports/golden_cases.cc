// Golden reports, end to end: the `ccert` binary checks every case in cases/ with a
// deterministic budget (boxes, never wall-clock time) into a report directory. Its report.json
// must match tests/reports/golden/<case>.json (the same keys in the same order, the same
// strings, numbers equal to 1e-9 relative) and validate against reports/report.schema.json;
// the exit code must be the verdict's; the directory must hold exactly the files the report
// announces, each rendered from that report.json; and a certificate must re-check with
// `ccert verify-cert` (exit 0 when certified, 3 when its proofs leave part of the case out).
// One ctest per case (registered in tests/CMakeLists.txt with --gtest_filter). After an
// intended change, regenerate with CCERT_UPDATE_GOLDEN=1 and review the diff like code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <set>

#include "analyzer/verdict.h"
#include "reports/csv_traces.h"
#include "reports/html_report.h"
#include "reports/junit_report.h"
#include "reports/markdown_report.h"
#include "reports/report_writer.h"
#include "tests/reports/report_samples.h"

namespace ccert::reports {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// The budget of every golden run: large enough for every bundled proof, small enough that an
// inconclusive case ends in seconds; the same on every machine.
constexpr long kGoldenMaxBoxes = 300'000;

std::string Read(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// First difference between two JSON values, as "path: expected … got …"; empty when equal.
std::string Diff(const ordered_json& want, const ordered_json& got, const std::string& path) {
  if (want.is_number() && got.is_number()) {
    const double a = want.get<double>(), b = got.get<double>();
    if (a == b || std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b))) return "";
    return path + ": expected " + want.dump() + ", got " + got.dump();
  }
  if (want.type() != got.type())
    return path + ": expected " + want.dump().substr(0, 80) + ", got " + got.dump().substr(0, 80);
  if (want.is_object()) {
    auto w = want.begin();
    auto g = got.begin();
    for (; w != want.end() && g != got.end(); ++w, ++g) {
      if (w.key() != g.key()) return path + ": expected key " + w.key() + ", got " + g.key();
      const std::string d = Diff(w.value(), g.value(), path + "." + w.key());
      if (!d.empty()) return d;
    }
    if (w != want.end()) return path + ": missing key " + w.key();
    if (g != got.end()) return path + ": unexpected key " + g.key();
    return "";
  }
  if (want.is_array()) {
    if (want.size() != got.size())
      return path + ": expected " + std::to_string(want.size()) + " elements, got " +
             std::to_string(got.size());
    for (size_t i = 0; i < want.size(); ++i) {
      const std::string d = Diff(want[i], got[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return want == got ? "" : path + ": expected " + want.dump() + ", got " + got.dump();
}

std::vector<std::string> CaseStems() {
  std::vector<std::string> stems;
  for (const auto& e : fs::directory_iterator(fs::path(CCERT_SOURCE_DIR) / "cases"))
    if (e.path().extension() == ".yaml") stems.push_back(e.path().stem().string());
  std::sort(stems.begin(), stems.end());
  return stems;
}

// Runs `ccert ARGS` in the source tree (paths in the report as a user in the repository root
// writes them); returns the exit code, stdout and stderr in `out`, `err`.
int RunCcert(const std::string& args, const fs::path& out, const fs::path& err) {
  const std::string command = "cd '" CCERT_SOURCE_DIR "' && '" CCERT_BINARY_DIR "/bin/ccert' " +
                              args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

analyzer::Verdict VerdictNamed(const std::string& name) {
  for (analyzer::Verdict v : analyzer::AllVerdicts())
    if (name == analyzer::VerdictName(v)) return v;
  ADD_FAILURE() << "unknown verdict " << name;
  return analyzer::Verdict::kInconclusive;
}

// Every file of the report directory is the one the report announces, rendered from it.
void ExpectConsistentDirectory(const fs::path& dir, const std::string& json,
                               const ordered_json& report) {
  std::set<std::string> expected = {"report.json", "report.md", "report.html", "junit.xml"};
  EXPECT_EQ(Read(dir / "report.md"), RenderMarkdownReport(json));
  EXPECT_EQ(Read(dir / "report.html"), RenderHtmlReport(json));
  EXPECT_EQ(Read(dir / "junit.xml"), RenderJunitReport(json));
  for (const CsvTrace& t : RenderWitnessCsvs(json)) {
    expected.insert(t.file_name);
    EXPECT_EQ(Read(dir / t.file_name), t.text) << t.file_name;
  }
  if (report.contains("certificate")) expected.insert(report["certificate"].get<std::string>());
  EXPECT_EQ(testing::Files(dir.string()), expected);
  // Every file names the run that wrote the directory.
  ASSERT_TRUE(report.contains("run_id"));
  const std::string run = report["run_id"].get<std::string>();
  for (const std::string& file : expected)
    EXPECT_NE(Read(dir / file).find(run), std::string::npos)
        << file << " does not name run " << run;
}

// The report without what changes from run to run (run_id, run_started_utc, each analysis'
// wall_time_s): the part a golden file holds. ccert_version stays: a new version is a reviewed
// change of every golden.
ordered_json WithoutRun(ordered_json report) {
  report.erase("run_id");
  report.erase("run_started_utc");
  if (report.contains("analyses") && report["analyses"].is_array())
    for (ordered_json& a : report["analyses"])
      if (a.is_object()) a.erase("wall_time_s");
  return report;
}

class GoldenReport : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenReport, MatchesTheCheckedInReport) {
  const std::string stem = GetParam();
  const fs::path root(CCERT_SOURCE_DIR);
  const fs::path run = fs::path(CCERT_BINARY_DIR) / "golden" / stem;
  fs::remove_all(run);
  fs::create_directories(run);
  const fs::path dir = run / "report";
  const int exit_code =
      RunCcert("check cases/" + stem + ".yaml --report-dir '" + dir.string() +
                   "' --time-budget 1e9 --max-boxes " + std::to_string(kGoldenMaxBoxes),
               run / "stdout.txt", run / "stderr.txt");
  ASSERT_TRUE(fs::exists(dir / "report.json")) << Read(run / "stderr.txt");
  const std::string text = Read(dir / "report.json");
  const ordered_json report = ordered_json::parse(text);
  const std::string verdict = report["verdict"].get<std::string>();
  EXPECT_EQ(exit_code, analyzer::ExitCodeOf(VerdictNamed(verdict))) << Read(run / "stderr.txt");
  EXPECT_EQ(Read(run / "stdout.txt")
                .rfind("case " + report["case"].get<std::string>() + " (" +
                           report["case_hash"].get<std::string>() + "): " + verdict + "\n",
                       0),
            0u)
      << Read(run / "stdout.txt");
  ExpectConsistentDirectory(dir, text, report);
  if (report.contains("certificate")) {
    const int verified =
        RunCcert("verify-cert cases/" + stem + ".yaml '" +
                     (dir / report["certificate"].get<std::string>()).string() + "'",
                 run / "verify.txt", run / "verify_err.txt");
    EXPECT_EQ(verified,
              verdict == "certified" ? analyzer::kExitCertified : analyzer::kExitInconclusive)
        << Read(run / "verify.txt") << Read(run / "verify_err.txt");
  }

  const fs::path golden = root / "tests" / "reports" / "golden" / (stem + ".json");
  const fs::path actual = dir / "report.json";
  if (const char* update = std::getenv("CCERT_UPDATE_GOLDEN"); update && *update == '1') {
    std::ofstream(golden, std::ios::binary) << WithoutRun(report).dump(2) << "\n";
    GTEST_SKIP() << "wrote " << golden;
  }
  // The report validates against the shipped JSON Schema (and the invariants it cannot say).
  const std::string validate = "python3 '" + (root / "scripts" / "validate-report.py").string() +
                               "' '" + actual.string() + "'";
  EXPECT_EQ(std::system(validate.c_str()), 0) << validate;
  ASSERT_TRUE(fs::exists(golden)) << "no golden report " << golden
                                  << "; create it with CCERT_UPDATE_GOLDEN=1";
  const std::string d =
      Diff(WithoutRun(ordered_json::parse(Read(golden))), WithoutRun(report), stem + ".json");
  EXPECT_TRUE(d.empty()) << d << "\n(the actual report is " << actual << ")";
}

INSTANTIATE_TEST_SUITE_P(Cases, GoldenReport, ::testing::ValuesIn(CaseStems()),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace ccert::reports
