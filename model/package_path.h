// ROS `package://PKG/path` URIs in robot descriptions: where packages are searched
// (--package-path, ROS_PACKAGE_PATH, AMENT_PREFIX_PATH) and the lookup. Used by the URDF
// loader (meshes) and the case-file loader (the robot file). Standard library only.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ccert::model {

/// The directories searched for a ROS package, in this order (the first match wins):
/// `option_dirs` (the CLI's --package-path, in the order given), then `ros_package_path`
/// (ROS 1 style: each DIR is itself the package when it is named PKG and holds package.xml,
/// else DIR/PKG or DIR/*/PKG holding package.xml), then `ament_prefix_path` (ROS 2 install
/// prefixes: PREFIX/share/PKG). `option_dirs` are searched as `ros_package_path` entries.
struct PackageSearch {
  std::vector<std::string> option_dirs;
  std::vector<std::string> ros_package_path;
  std::vector<std::string> ament_prefix_path;

  /// `option_dirs` plus ROS_PACKAGE_PATH and AMENT_PREFIX_PATH of the environment (split at
  /// ':'; empty entries are skipped).
  static PackageSearch FromEnvironment(std::vector<std::string> option_dirs = {});
};

/// True when `uri` starts with "package://".
bool IsPackageUri(std::string_view uri);

/// The directory of package `name`, or nullopt when no searched directory has it.
std::optional<std::string> FindPackage(const std::string& name, const PackageSearch& search);

/// The file a `package://PKG/rest` URI names (PKG's directory / rest, lexically normal), or
/// nullopt with `*error` saying why: no package name or path, or "package 'PKG' not found"
/// followed by every directory searched.
std::optional<std::string> ResolvePackageUri(const std::string& uri, const PackageSearch& search,
                                             std::string* error);

}  // namespace ccert::model
