// The case file (YAML, format version `ccert: 1`): one certification problem — robot,
// control period, limits, environment, constraints, initial set, ASB — loaded into a Case.
// The schema is documented field by field in cases/README.md. yaml-cpp stays private to
// constraints/ (no YAML type appears here); bad input is collected as diagnostics.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "constraints/constraint_set.h"
#include "constraints/constraint_spec.h"
#include "constraints/estate_schema.h"
#include "model/diagnostics.h"
#include "model/robot_model.h"
#include "model/shape.h"

namespace ccert::constraints {

/// The kinematic level the controller works at. Only the velocity level exists:
/// u(k) = q̇(k+1), applied for one period δt.
enum class ControlLevel { kVelocity };

/// How the actuators execute u within a period, for the validity analysis (Def. 2):
/// `exact` (the discrete model: q(k+1) = q(k) + u δt), `zoh_velocity` (the velocity jumps
/// to u at kδt and holds), `linear_ramp` (the velocity ramps linearly from q̇(k) to u).
enum class ExecutionModel { kExact, kZohVelocity, kLinearRamp };

/// Returns "velocity".
const char* ControlLevelName(ControlLevel level);
/// Returns "exact", "zoh_velocity" or "linear_ramp".
const char* ExecutionModelName(ExecutionModel model);

/// `control:` of the case file.
struct ControlSettings {
  ControlLevel level = ControlLevel::kVelocity;
  double dt = 0.0;  // control period δt [s], > 0
  ExecutionModel execution = ExecutionModel::kExact;
  model::SourceLocation where;
};

/// `robot:` of the case file, as written: where the robot comes from and which joints move.
struct RobotSource {
  std::string urdf;       // path as written (relative to the case file); empty for `chain`
  std::string urdf_path;  // the path the loader opened (case folder / urdf)
  bool inline_chain = false;
  std::vector<std::string> active_joints;  // empty: every joint up to `tip` (or the chain)
  std::string tip;                         // tip link; empty when not given
  std::vector<std::pair<std::string, double>> locked;  // non-active joints [rad] or [m]
  model::SourceLocation where;
};

/// `environment.envelopes`: margins the validity analysis may use [rad], [m]; 0 when
/// absent (no tolerance, the strictest reading).
struct Envelopes {
  double joint = 0.0;      // e_j around joint position limits [rad]
  double cartesian = 0.0;  // e_c around obstacles [m]
  model::SourceLocation where;
};

/// `initial:` — the initial e-state σ0 as a box (a point when min == max), in the order of
/// the active joints. q̇ and q̈ are 0 when the case file does not give them.
struct InitialSet {
  Eigen::VectorXd q_min, q_max;      // [rad] or [m]
  Eigen::VectorXd qd_min, qd_max;    // [rad/s] or [m/s]
  Eigen::VectorXd qdd_min, qdd_max;  // [rad/s²] or [m/s²]
  model::SourceLocation where;

  /// True when every min equals its max.
  bool IsPoint() const;
};

/// The Alternative Safe Behaviour the controller guarantees (Sect. 3.4, 4.5).
enum class AsbKind {
  kNone,             // no ASB: the constraint set must be compatible on its own
  kMaxDeceleration,  // ASB1, Algorithm 1: full joint deceleration
  kMixable,          // ASB1 + ASB2 (α q̈), Algorithm 2, optionally with the F_C damper
};

/// Returns "none", "max_deceleration" or "mixable".
const char* AsbKindName(AsbKind kind);

/// Faverjon–Tournassoud velocity damper F_C (eq 35–36).
struct DamperParameters {
  double a = 0.0;    // convergence speed [m/s], > 0
  double d_s = 0.0;  // security distance [m], >= 0
  double d_i = 0.0;  // influence distance [m], > d_s
  model::SourceLocation where;
};

struct AsbSettings {
  AsbKind kind = AsbKind::kNone;
  /// ASB1 predicts its stop with prediction_factor · q̈ limits, in (0, 1]; 1 when absent
  /// (experiment 2 uses 0.9 with |q̈| = 1 rad/s², i.e. 0.9 rad/s²).
  double prediction_factor = 1.0;
  /// ASB2 decelerates with alpha · q̈ limits, in (0, 1] (kMixable only).
  double alpha = 1.0;
  std::optional<DamperParameters> damper;  // for F_C
  model::SourceLocation where;
};

/// How the desired velocity of the task point is given in one task segment.
enum class TaskSegmentKind {
  kVelocity,  // a constant Cartesian velocity
  kTarget,    // a setpoint: ẋ_des = gain · (target − x), its norm capped at max_speed
};

/// `task.segments[i]`: from the end of the previous segment (0 s for the first) until
/// `until`, the desired Cartesian velocity ẋ_des of the task point (world frame).
struct TaskSegment {
  TaskSegmentKind kind = TaskSegmentKind::kVelocity;
  double until = 0.0;                                          // [s], > the previous segment's
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // kVelocity [m/s]
  Eigen::Vector3d target = Eigen::Vector3d::Zero();            // kTarget [m]
  double gain = 1.0;                                           // kTarget [1/s], > 0
  double max_speed = std::numeric_limits<double>::infinity();  // kTarget [m/s], > 0
  model::SourceLocation where;
};

/// `task:` (optional, read by `ccert simulate` only): the motion the reference controller is
/// asked for (eq 2: minimise ‖ẋ_des − J_T u‖² + ε‖u‖² under the control constraints), a
/// desired Cartesian velocity of one point rigidly attached to a link, piecewise in time.
struct TaskSpec {
  std::string link;                                 // the link the point is attached to
  int link_index = -1;                              // into robot.links()
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // in the link's frame [m]
  /// ε of the objective [m²/rad²], > 0 (controller::TaskObjective); 1e-6 when absent.
  double regularisation = 1e-6;
  std::vector<TaskSegment> segments;  // at least one, `until` increasing
  model::SourceLocation where;
  /// The end of the last segment [s]: how long `ccert simulate` runs unless told otherwise.
  double duration() const { return segments.empty() ? 0.0 : segments.back().until; }
};

/// One certification problem, validated.
struct Case {
  std::string name;
  std::string file;  // the case file's path as given to the loader
  model::RobotModel robot;
  RobotSource robot_source;
  ControlSettings control;
  /// Active joints, their limits (position, velocity, acceleration and, when given, jerk),
  /// δt, user parameters, links with collision geometry moved by an active joint,
  /// obstacles, and every (link, obstacle) pair.
  EStateSchema schema;
  std::vector<model::CollisionElement> obstacles;  // origin = world pose; meshes loaded
  Envelopes envelopes;
  std::vector<ConstraintSpec> estate_constraints;   // the f (eq 10–17), as written
  std::vector<ConstraintSpec> control_constraints;  // the F, as written
  /// Both lists compiled against `schema` (CompileConstraints): the rows J_C u <= b and the
  /// e-state checks the analyses evaluate.
  ConstraintSet constraints;
  InitialSet initial;
  AsbSettings asb;
  std::optional<TaskSpec> task;  // absent when the case has no `task:` section
  /// FNV-1a 64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3) over the normalised
  /// case file (its YAML data without comments, layout or style, and without `task:`: see
  /// cases/README.md), then, for every file it references in order (the URDF, the
  /// joint-limits file, the URDF's mesh files in link order, the obstacle mesh files in
  /// order), the file's size as 8 little-endian bytes followed by its bytes. Independent of
  /// where the files are.
  std::uint64_t content_hash = 0;
  std::vector<std::string> referenced_files;  // the files hashed after the case file
  /// `limits.from` (a MoveIt / ros2_control joint_limits.yaml) as opened; empty when absent.
  std::string joint_limits_file;
};

/// How a case is loaded.
struct CaseLoadOptions {
  /// Directories searched first for `package://PKG/…` (the robot file and its meshes; the
  /// CLI's --package-path), before ROS_PACKAGE_PATH and AMENT_PREFIX_PATH
  /// (model::PackageSearch).
  std::vector<std::string> package_path;
};

/// Loads and validates the case file at `path`. Every problem found is a diagnostic
/// `FILE:LINE:COL: error: …` (syntax, unknown or missing keys, wrong types, non-finite
/// numbers, inconsistent limits, unknown names, URDF and mesh errors, constraint
/// compilation errors). The value is set only when there is no error. Never throws for bad
/// input.
model::LoadResult<Case> LoadCaseFile(const std::string& path, const CaseLoadOptions& options = {});

/// As LoadCaseFile, from `text`; `file_name` is used in diagnostics and files the case
/// references are resolved relative to its folder.
model::LoadResult<Case> LoadCaseString(const std::string& text, const std::string& file_name,
                                       const CaseLoadOptions& options = {});

/// FNV-1a 64 of `bytes`, continuing from `state` (the offset basis to start).
std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t state = 0xcbf29ce484222325ULL);

/// The content hash as 16 lowercase hex digits.
std::string FormatContentHash(std::uint64_t hash);

}  // namespace ccert::constraints
