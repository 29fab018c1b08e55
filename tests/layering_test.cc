// Include lint (like Drake's library lint): a folder includes only the folders the map of
// DESIGN.md §5 allows it, and a public header includes no third-party header but Eigen's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The folders of the house and, for each, the folders it may include besides itself
// (DESIGN.md §5): cli → everything; reports → analyzer (its report types only, checked
// below); analyzer → reachability, controller, constraints, model; controller →
// constraints, model; reachability → constraints, model; constraints → model.
const std::map<std::string, std::set<std::string>> kAllowed = {
    {"model", {}},
    {"constraints", {"model"}},
    {"reachability", {"constraints", "model"}},
    {"controller", {"constraints", "model"}},
    {"analyzer", {"reachability", "controller", "constraints", "model"}},
    {"reports", {"analyzer"}},
    {"cli", {"reports", "analyzer", "controller", "reachability", "constraints", "model"}},
};

// The headers of analyzer/ that reports/ may include: the report types, and the rule by which
// every human report groups joints with the same result (standard library only, both).
const std::set<std::string> kReportTypes = {"analyzer/verdict.h", "analyzer/result_groups.h"};

// Why `folder` may not include `target` (a path from the repository root), or empty.
std::string Violation(const std::string& folder, const std::string& target) {
  const std::string top = target.substr(0, target.find('/'));
  if (top == folder || kAllowed.count(top) == 0) return "";
  if (kAllowed.at(folder).count(top) == 0)
    return "the map does not let " + folder + " include " + top;
  if (folder == "reports" && top == "analyzer" && kReportTypes.count(target) == 0)
    return "reports may include analyzer's report types only (analyzer/verdict.h, "
           "analyzer/result_groups.h)";
  return "";
}

struct Include {
  std::string target;
  bool angled;
  int line;
};

std::vector<Include> IncludesOf(const fs::path& file) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  std::ifstream in(file);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::smatch m;
    if (std::regex_search(line, m, kInclude)) out.push_back({m[2], m[1] == "<", number});
  }
  return out;
}

std::vector<fs::path> SourcesOf(const fs::path& folder) {
  std::vector<fs::path> out;
  if (!fs::exists(folder)) return out;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const auto ext = entry.path().extension();
    if (ext == ".h" || ext == ".cc") out.push_back(entry.path());
  }
  return out;
}

bool IsPublicHeader(const fs::path& relative) {
  if (relative.extension() != ".h") return false;
  for (const auto& part : relative)
    if (part == "internal") return false;
  return true;
}

// Standard headers have no slash and no extension; Eigen is the linear-algebra vocabulary.
bool AllowedInPublicHeader(const std::string& target) {
  if (target.rfind("Eigen/", 0) == 0) return true;
  return target.find('/') == std::string::npos && target.find('.') == std::string::npos;
}

TEST(Layering, TheMapAllowsTheArrowsOfTheDesignAndNoOther) {
  EXPECT_EQ(Violation("cli", "reports/report_writer.h"), "");
  EXPECT_EQ(Violation("analyzer", "controller/qp.h"), "");
  EXPECT_EQ(Violation("reports", "analyzer/verdict.h"), "");
  EXPECT_EQ(Violation("reports", "analyzer/result_groups.h"), "");
  EXPECT_NE(Violation("reports", "analyzer/check.h"), "");
  EXPECT_NE(Violation("reports", "model/diagnostics.h").find("does not let reports"),
            std::string::npos);
  EXPECT_NE(Violation("analyzer", "reports/json_report.h"), "");
  EXPECT_NE(Violation("analyzer", "cli/commands.h"), "");
  EXPECT_NE(Violation("controller", "reachability/interval.h"), "");
  EXPECT_NE(Violation("model", "constraints/case_file.h"), "");
  EXPECT_EQ(Violation("model", "model/internal/fcl_geometry.h"), "");
}

TEST(Layering, EveryIncludeFollowsTheMap) {
  const fs::path root = CCERT_SOURCE_DIR;
  std::vector<std::string> violations;
  for (const auto& [folder, allowed] : kAllowed) {
    for (const fs::path& file : SourcesOf(root / folder)) {
      const fs::path relative = fs::relative(file, root);
      for (const Include& inc : IncludesOf(file)) {
        if (inc.angled) continue;
        const std::string why = Violation(folder, inc.target);
        if (!why.empty())
          violations.push_back(relative.string() + ":" + std::to_string(inc.line) + ": \"" +
                               inc.target + "\": " + why);
      }
    }
  }
  EXPECT_TRUE(violations.empty()) << ::testing::PrintToString(violations);
}

TEST(Layering, PublicHeadersIncludeNoThirdPartyHeaderButEigen) {
  const fs::path root = CCERT_SOURCE_DIR;
  std::vector<std::string> violations;
  for (const auto& entry : kAllowed) {
    for (const fs::path& file : SourcesOf(root / entry.first)) {
      const fs::path relative = fs::relative(file, root);
      if (!IsPublicHeader(relative)) continue;
      for (const Include& inc : IncludesOf(file)) {
        if (inc.angled && !AllowedInPublicHeader(inc.target)) {
          violations.push_back(relative.string() + ":" + std::to_string(inc.line) + ": <" +
                               inc.target + "> in a public header");
        }
      }
    }
  }
  EXPECT_TRUE(violations.empty()) << ::testing::PrintToString(violations);
}

TEST(Layering, EveryIncludeStartsAtTheRepositoryRoot) {
  const fs::path root = CCERT_SOURCE_DIR;
  std::vector<std::string> violations;
  for (const auto& entry : kAllowed) {
    for (const fs::path& file : SourcesOf(root / entry.first)) {
      for (const Include& inc : IncludesOf(file)) {
        if (inc.angled) continue;
        if (!fs::exists(root / inc.target)) {
          violations.push_back(fs::relative(file, root).string() + ":" + std::to_string(inc.line) +
                               ": \"" + inc.target + "\" is not a path from the repository root");
        }
      }
    }
  }
  EXPECT_TRUE(violations.empty()) << ::testing::PrintToString(violations);
}

}  // namespace
