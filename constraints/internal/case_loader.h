// The case-file loader's state and steps, shared by the files that read each section:
// case_loader.cc (the top level, control, params, hash), case_robot.cc (robot, chain,
// shapes, environment), case_limits.cc, case_constraints.cc, case_initial.cc (initial set
// and ASB). Private to constraints/; sees yaml-cpp through yaml_reader.h only, and must
// not depend on the compiler (constraint_set.cc) beyond CompileConstraints.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "constraints/case_file.h"
#include "constraints/internal/yaml_reader.h"
#include "constraints/prelude.h"
#include "model/diagnostics.h"

namespace ccert::constraints::internal {

// Limits of one kind for one joint, as read.
struct Bound {
  double min = 0.0;
  double max = 0.0;
  bool unlimited = false;  // no limit: a continuous joint's position from the description
  bool soft = false;       // the description's <safety_controller> soft limits
  bool written = false;    // numbers written in the case file (checked for plausibility)
};

enum class LimitKind { kPosition, kVelocity, kAcceleration, kJerk };

// What a limit kind is called under `limits:` ("position", "velocity", "acceleration",
// "jerk"), its unit, and the JointParameters fields it fills.
struct LimitKindInfo {
  const char* key;
  const char* unit;
  double JointParameters::*min;
  double JointParameters::*max;
  bool JointParameters::*has;
};
const LimitKindInfo& LimitInfo(LimitKind kind);

// The bytes of the file at `path`, or nullopt when it is not a readable regular file.
std::optional<std::string> ReadFileBytes(const std::string& path);

// Diagnostics from other loaders (the robot model) that point into the case file carry no
// source line: add it so every message shows the offending line and a caret.
void AddSourceLines(const std::string& file, const std::string& text,
                    model::Diagnostics* diagnostics);

// Stores a value that was read; false when reading failed, for `ok = Store(…) && ok`.
template <typename T>
bool Store(std::optional<T> read, T* target) {
  if (!read) return false;
  *target = std::move(*read);
  return true;
}

// Reads one case file into a Case, collecting every diagnostic in the source's list.
class CaseLoader {
 public:
  CaseLoader(const YamlSource& source, std::filesystem::path base_dir,
             model::PackageSearch packages)
      : source_(source), base_dir_(std::move(base_dir)), packages_(std::move(packages)) {}

  std::optional<Case> Load(const YAML::Node& root);

 private:
  void Error(const Value& value, const std::string& message) const {
    source_.Error(value.mark, message);
  }
  // Reports `error` as "PATH: error" at `at` unless it is empty; true when it is.
  bool Check(const Value& at, const std::string& path, const std::string& error) const;
  bool HasErrors() const { return source_.diagnostics()->has_errors(); }
  std::string Resolve(const std::string& relative) const {
    const std::filesystem::path path(relative);
    if (path.is_absolute()) return path.lexically_normal().string();
    return (base_dir_ / path).lexically_normal().string();
  }

  bool CheckVersion(const Value& root);
  std::optional<ControlSettings> ReadControl(const Value& value);
  bool ReadRobot(const Value& value, Case* out);
  std::optional<model::ChainSpec> ReadChain(const Value& value);
  // Steps of ReadChain.
  bool ReadCollisions(const Value& list, std::vector<model::CollisionElement>* out);
  std::optional<model::ChainJointSpec> ReadChainJoint(const Value& item);
  bool ReadJointLimits(const Value& value, model::JointLimits* out);
  std::optional<Eigen::Isometry3d> ReadPose(const Value& value);
  std::optional<model::CollisionElement> ReadShapeElement(const Value& value, bool obstacle);
  std::optional<Eigen::Vector3d> ReadVector3(const Value& value);
  // Steps of ReadShapeElement. ReadShapeDimensions and ReadMeshShape take and return the
  // element's `ok` so far (a mesh is loaded only when everything else read).
  bool CheckShapeKeys(const MapReader& map, model::ShapeKind shape);
  bool ReadShapeDimensions(const MapReader& map, bool ok, model::CollisionElement* out);
  bool ReadPositive(const MapReader& map, std::string_view key, bool allow_zero, double* target);
  bool ReadBoxSize(const MapReader& map, model::Shape* shape);
  bool ReadHalfSpace(const MapReader& map, model::Shape* shape);
  bool ReadMeshShape(const MapReader& map, bool ok, model::CollisionElement* out);
  bool ReadLimits(const Value& value, Case* out);
  // Limits by kind and active joint from `limits.from` (a joint_limits.yaml), falling back
  // for position and velocity to the robot description (as MoveIt does); nullopt where
  // neither gives one, nullopt overall when the file does not read.
  using FileBounds = std::vector<std::optional<Bound>>;
  std::optional<std::array<FileBounds, 4>> ReadLimitsFile(const Value& from, Case* out);
  // `fallback` (from limits.from, or null) gives the joints a per-joint mapping leaves out.
  std::optional<std::vector<Bound>> ReadLimitKind(const Value& value, LimitKind kind,
                                                  const model::RobotModel& robot,
                                                  const FileBounds* fallback);
  std::optional<Bound> ReadBound(const Value& value, LimitKind kind, const model::Joint& joint);
  // The description's own limit of `kind` (position, velocity) for `joint`, if any.
  std::optional<Bound> DescriptionBound(LimitKind kind, const model::Joint& joint) const;
  void WarnUnlimited(const Value& at, const std::string& joint) const;
  // Plausibility warnings (never errors) on limits written in the case file: more than 10
  // times the description's (degrees?), a revolute range beyond a full turn.
  void CheckPlausible(const Value& entry, LimitKind kind, const model::RobotModel& robot,
                      const std::vector<Bound>& bounds) const;
  bool ReadEnvironment(const Value& value, Case* out);
  bool ReadParams(const Value& value, Case* out);
  void FillGeometry(Case* out);
  bool ReadConstraints(const Value& value, bool control, const Case& c,
                       std::vector<ConstraintSpec>* out);
  // Steps of ReadConstraints: one entry of `list`, and its parts.
  std::optional<ConstraintSpec> ReadConstraint(const Value& item, const Value& list,
                                               ConstraintKind kind, const Case& c,
                                               std::set<std::string>* user_names);
  const Builtin* ReadBuiltinName(const Value& builtin, ConstraintKind kind);
  bool CheckBuiltinUse(const MapReader& map, const Value& builtin, const Builtin& info,
                       const EStateSchema& schema);
  bool ReadUserConstraint(const MapReader& map, const Value& list, const Value& expression,
                          ConstraintSpec* spec, std::set<std::string>* user_names);
  bool ReadConstraintText(const Value& value, SourceText* out);
  bool ReadJointSubset(const Value& item, const Value& joints, const EStateSchema& schema,
                       ConstraintSpec* spec);
  bool ReadPairSubset(const Value& item, const Value& pairs, const EStateSchema& schema,
                      ConstraintSpec* spec);
  bool ReadBuiltinParams(const MapReader& map, const Value& builtin, const Builtin& info,
                         const Case& c, ConstraintSpec* spec);
  bool ReadInitial(const Value& value, Case* out);
  // A warning for each joint whose initial box holds a state that cannot stop before its
  // position limit (the discrete braking distance, F_A's deceleration): an inevitable
  // violation, explained in numbers.
  void WarnInevitableViolation(const MapReader& initial, const Case& c) const;
  std::optional<AsbSettings> ReadAsb(const Value& value);
  // `task:` and its parts (constraints/internal/case_task.cc); need the robot.
  bool ReadTask(const Value& value, Case* out);
  bool ReadTaskPoint(const Value& value, const Case& c, TaskSpec* out);
  std::optional<TaskSegment> ReadTaskSegment(const Value& value, double previous_end);
  std::optional<DamperParameters> ReadDamper(const Value& value);
  void Hash(const YAML::Node& root, Case* out);

  const YamlSource& source_;
  std::filesystem::path base_dir_;
  model::PackageSearch packages_;  // for package:// URIs
  bool environment_ok_ = true;     // false: obstacles are missing, so are their pairs
                                // The limits were read (initial values are checked against them).
  bool limits_ok_ = false;
};

}  // namespace ccert::constraints::internal
