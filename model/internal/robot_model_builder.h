// Fills a RobotModel (it is the friend of RobotModel): links and joints from a loader, then
// checks the tree and applies an ActiveJointSelection, collecting diagnostics. Shared checks
// of joint limits, axes and shapes used by both the URDF loader and FromChain live here too.
// Internal to model/: depends on nothing but the standard library, Eigen and model/.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "model/diagnostics.h"
#include "model/robot_model.h"

namespace ccert::model {

class RobotModelBuilder {
 public:
  /// `source_text` is the text of the file the locations point into (for source lines in
  /// diagnostics); empty when unknown.
  RobotModelBuilder(std::string name, std::string source_file, std::string source_text);

  /// Appends a link / joint and returns its index. A joint's parent_link and child_link must
  /// be set by the caller to indices of links added before Build.
  int AddLink(Link link);
  int AddJoint(Joint joint);

  /// The source line of `where` when it points into the source text, else "".
  std::string SourceLine(const SourceLocation& where) const;
  void Error(const SourceLocation& where, std::string message, Diagnostics* diagnostics) const;

  /// Checks names (unique), the tree (one root, one parent per link, no cycle), and applies
  /// `selection`. Returns the model when neither this nor anything before it in
  /// `diagnostics` is an error. `robot_where` is cited for robot-wide problems.
  std::optional<RobotModel> Build(const ActiveJointSelection& selection,
                                  const SourceLocation& robot_where, Diagnostics* diagnostics);

 private:
  void ApplySelection(const ActiveJointSelection& selection, const SourceLocation& robot_where,
                      Diagnostics* diagnostics);
  // Steps of ApplySelection. SelectActiveJoints returns nullopt for a tree without a tip or
  // a list (nothing else is checked then); ApplyLockedPositions returns the locked joints.
  std::optional<std::vector<int>> SelectActiveJoints(const ActiveJointSelection& selection,
                                                     const SourceLocation& where,
                                                     Diagnostics* diagnostics);
  std::vector<int> ListedActiveJoints(const ActiveJointSelection& selection, int tip,
                                      const SourceLocation& where, Diagnostics* diagnostics);
  std::set<int> ApplyLockedPositions(const ActiveJointSelection& selection,
                                     const SourceLocation& where, Diagnostics* diagnostics);
  void CheckDefaultLockedPositions(const std::set<int>& locked, const SourceLocation& where,
                                   Diagnostics* diagnostics) const;
  // The movable joint `name` selected as `role` ("active", "locked"); -1 after an error
  // when it is unknown or fixed.
  int FindMovableJoint(const std::string& name, const std::string& role,
                       const SourceLocation& where, Diagnostics* diagnostics) const;
  // Movable joints from the root to `link`, root first.
  std::vector<int> PathJoints(int link) const;

  RobotModel model_;
  std::string source_file_;
  std::string source_text_;
};

/// Checks joint limits: finite where given, lower <= upper, velocity and effort >= 0
/// (velocity > 0 for a movable joint). Reports at `where` about joint `joint_name`.
void CheckJointLimits(const RobotModelBuilder& builder, const std::string& joint_name,
                      JointType type, const JointLimits& limits, const SourceLocation& where,
                      Diagnostics* diagnostics);

/// Normalises `axis` of a movable joint; a zero or non-finite axis is an error.
void CheckAndNormaliseAxis(const RobotModelBuilder& builder, const std::string& joint_name,
                           JointType type, Eigen::Vector3d* axis, const SourceLocation& where,
                           Diagnostics* diagnostics);

/// Checks the dimensions of a collision shape (positive, finite) and, for a mesh, that the
/// file exists. `owner` names the element in messages, e.g. "collision 'c' of link 'l'".
void CheckShape(const RobotModelBuilder& builder, const std::string& owner, const Shape& shape,
                const SourceLocation& where, Diagnostics* diagnostics);

/// Checks that an origin is finite and its rotation orthonormal.
void CheckOrigin(const RobotModelBuilder& builder, const std::string& owner,
                 const Eigen::Isometry3d& origin, const SourceLocation& where,
                 Diagnostics* diagnostics);

/// Formats a number for diagnostics: shortest text that reads back to the same double.
std::string FormatNumber(double value);

}  // namespace ccert::model
