// Include lint (like Drake's library lint): a folder includes only folders below it in
// DESIGN.md §5, and a public header includes no third-party header but Eigen's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Dependency order, bottom first: a folder may include itself and folders before it.
const std::vector<std::string> kLayers = {"model",    "constraints", "reachability",
                                          "analyzer", "reports",     "controller"};

int Rank(const std::string& folder) {
  for (size_t i = 0; i < kLayers.size(); ++i)
    if (kLayers[i] == folder) return static_cast<int>(i);
  return -1;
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

// The `ccert` executable's entry point composes every library; it is the one file of a
// folder allowed to reach above it.
bool IsEntryPoint(const fs::path& relative) { return relative == fs::path("analyzer/main.cc"); }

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

TEST(Layering, NoFolderIncludesAFolderAboveIt) {
  const fs::path root = CCERT_SOURCE_DIR;
  std::vector<std::string> violations;
  for (const std::string& folder : kLayers) {
    for (const fs::path& file : SourcesOf(root / folder)) {
      const fs::path relative = fs::relative(file, root);
      if (IsEntryPoint(relative)) continue;
      for (const Include& inc : IncludesOf(file)) {
        if (inc.angled) continue;
        const std::string top = inc.target.substr(0, inc.target.find('/'));
        const int rank = Rank(top);
        if (rank > Rank(folder)) {
          violations.push_back(relative.string() + ":" + std::to_string(inc.line) +
                               ": includes \"" + inc.target + "\" from a folder above " + folder);
        }
      }
    }
  }
  EXPECT_TRUE(violations.empty()) << ::testing::PrintToString(violations);
}

TEST(Layering, PublicHeadersIncludeNoThirdPartyHeaderButEigen) {
  const fs::path root = CCERT_SOURCE_DIR;
  std::vector<std::string> violations;
  for (const std::string& folder : kLayers) {
    for (const fs::path& file : SourcesOf(root / folder)) {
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
  for (const std::string& folder : kLayers) {
    for (const fs::path& file : SourcesOf(root / folder)) {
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
