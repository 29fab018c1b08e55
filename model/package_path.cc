#include "model/package_path.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "model/diagnostics.h"

namespace ccert::model {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitPath(const char* value) {
  std::vector<std::string> out;
  if (value == nullptr) return out;
  const std::string text(value);
  size_t begin = 0;
  while (begin <= text.size()) {
    size_t end = text.find(':', begin);
    if (end == std::string::npos) end = text.size();
    if (end > begin) out.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

bool IsPackageDir(const fs::path& dir) {
  std::error_code error;
  return fs::is_directory(dir, error) && fs::is_regular_file(dir / "package.xml", error);
}

// A ROS_PACKAGE_PATH-style entry: DIR itself, DIR/NAME, or DIR/*/NAME (one level nested, the
// subdirectories in name order so that the result does not depend on the file system).
std::optional<fs::path> FindIn(const fs::path& dir, const std::string& name) {
  if (dir.filename() == name && IsPackageDir(dir)) return dir;
  if (IsPackageDir(dir / name)) return dir / name;
  std::error_code error;
  if (!fs::is_directory(dir, error)) return std::nullopt;
  std::vector<fs::path> children;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    if (it->is_directory(error)) children.push_back(it->path());
  }
  std::sort(children.begin(), children.end());
  for (const fs::path& child : children)
    if (IsPackageDir(child / name)) return child / name;
  return std::nullopt;
}

}  // namespace

PackageSearch PackageSearch::FromEnvironment(std::vector<std::string> option_dirs) {
  PackageSearch search;
  search.option_dirs = std::move(option_dirs);
  search.ros_package_path = SplitPath(std::getenv("ROS_PACKAGE_PATH"));
  search.ament_prefix_path = SplitPath(std::getenv("AMENT_PREFIX_PATH"));
  return search;
}

bool IsPackageUri(std::string_view uri) { return uri.substr(0, 10) == "package://"; }

std::optional<std::string> FindPackage(const std::string& name, const PackageSearch& search) {
  for (const auto* dirs : {&search.option_dirs, &search.ros_package_path}) {
    for (const std::string& dir : *dirs) {
      if (auto found = FindIn(fs::path(dir), name)) return found->lexically_normal().string();
    }
  }
  for (const std::string& prefix : search.ament_prefix_path) {
    const fs::path dir = fs::path(prefix) / "share" / name;
    std::error_code error;
    if (fs::is_directory(dir, error)) return dir.lexically_normal().string();
  }
  return std::nullopt;
}

std::optional<std::string> ResolvePackageUri(const std::string& uri, const PackageSearch& search,
                                             std::string* error) {
  const std::string rest = IsPackageUri(uri) ? uri.substr(10) : uri;
  const size_t slash = rest.find('/');
  const std::string name = rest.substr(0, slash);
  if (name.empty() || slash == std::string::npos || slash + 1 == rest.size()) {
    *error = "'" + uri + "' must be package://PACKAGE/PATH";
    return std::nullopt;
  }
  if (std::optional<std::string> dir = FindPackage(name, search)) {
    return (fs::path(*dir) / rest.substr(slash + 1)).lexically_normal().string();
  }
  std::vector<std::string> searched;
  for (const std::string& d : search.option_dirs) searched.push_back("--package-path " + d);
  for (const std::string& d : search.ros_package_path) searched.push_back("ROS_PACKAGE_PATH " + d);
  for (const std::string& d : search.ament_prefix_path)
    searched.push_back("AMENT_PREFIX_PATH " + (fs::path(d) / "share").string());
  *error = "package " + Quoted(name) + " of '" + uri + "' not found; searched: " +
           (searched.empty() ? std::string("nothing (set ROS_PACKAGE_PATH or AMENT_PREFIX_PATH, "
                                           "or pass --package-path DIR)")
                             : JoinNames(searched));
  return std::nullopt;
}

}  // namespace ccert::model
