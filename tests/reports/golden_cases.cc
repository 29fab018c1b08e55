// Golden reports: every case in cases/ is analysed with a deterministic budget (boxes, never
// wall-clock time) and its report.json must match tests/reports/golden/<case>.json: the same
// keys in the same order, the same strings, numbers equal to 1e-9 relative, and validate
// against reports/report.schema.json. One ctest per
// case (registered in tests/CMakeLists.txt with --gtest_filter). After an intended change,
// regenerate with CCERT_UPDATE_GOLDEN=1 and review the diff like code.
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

#include "analyzer/check.h"
#include "constraints/case_file.h"
#include "reports/json_report.h"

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

class GoldenReport : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenReport, MatchesTheCheckedInReport) {
  const std::string stem = GetParam();
  // Case paths as a user in the repository root writes them, so that the report is the same
  // wherever the tree is checked out.
  const fs::path root(CCERT_SOURCE_DIR);
  const fs::path previous = fs::current_path();
  fs::current_path(root);
  auto loaded = constraints::LoadCaseFile("cases/" + stem + ".yaml");
  fs::current_path(previous);
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics.Format();
  analyzer::CheckOptions options;
  options.progress = false;
  options.time_budget_s = 1e9;
  options.max_boxes = kGoldenMaxBoxes;
  std::ostringstream err;
  const std::string text = FormatJsonReport(analyzer::AnalyzeCase(*loaded.value, options, err));

  const fs::path golden = root / "tests" / "reports" / "golden" / (stem + ".json");
  const fs::path actual = fs::path(CCERT_BINARY_DIR) / "golden" / (stem + ".json");
  fs::create_directories(actual.parent_path());
  std::ofstream(actual, std::ios::binary) << text;
  if (const char* update = std::getenv("CCERT_UPDATE_GOLDEN"); update && *update == '1') {
    std::ofstream(golden, std::ios::binary) << text;
    GTEST_SKIP() << "wrote " << golden;
  }
  // The report validates against the shipped JSON Schema (and the invariants it cannot say).
  const std::string validate = "python3 '" + (root / "scripts" / "validate-report.py").string() +
                               "' '" + actual.string() + "'";
  EXPECT_EQ(std::system(validate.c_str()), 0) << validate;
  ASSERT_TRUE(fs::exists(golden)) << "no golden report " << golden
                                  << "; create it with CCERT_UPDATE_GOLDEN=1";
  const std::string d =
      Diff(ordered_json::parse(Read(golden)), ordered_json::parse(text), stem + ".json");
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
