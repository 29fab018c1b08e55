// The e-state schema of a case: which joints, limits and geometric pairs exist, by name.
// The expression DSL binds names against it; the case-file loader fills it.
// Depends on model/ only for SourceLocation; no third-party type appears here.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "model/diagnostics.h"

namespace ccert::constraints {

/// Limits of one active joint, as the DSL names them (`q_min[j]`, `q_max[j]`, `qd_min[j]`,
/// `qd_max[j]`, `qdd_min[j]`, `qdd_max[j]`, `qddd_min[j]`, `qddd_max[j]`). Units [rad],
/// [rad/s], [rad/s²], [rad/s³] (or [m]… for prismatic joints). Minima are negative, maxima
/// positive; an absent limit is infinite (and `has_*` is false).
struct JointParameters {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double q_min = -kInf, q_max = kInf;
  double qd_min = -kInf, qd_max = kInf;
  double qdd_min = -kInf, qdd_max = kInf;
  double qddd_min = -kInf, qddd_max = kInf;
  bool has_position = false, has_velocity = false, has_acceleration = false, has_jerk = false;
};

/// A user parameter (`params:` in the case file), usable by name in expressions.
struct Parameter {
  std::string name;
  double value = 0.0;
  model::SourceLocation where;
};

/// A (robot link, obstacle) pair: distance d_AB and its row J_AB (DESIGN.md §2, eq 22).
struct GeometricPair {
  int link = -1;      // index into EStateSchema::link_names
  int obstacle = -1;  // index into EStateSchema::obstacle_names
};

struct EStateSchema {
  std::vector<std::string> joint_names;       // active joints, in the order of q
  std::vector<JointParameters> joint_limits;  // same order
  double dt = 0.0;                            // control period δt [s], > 0
  std::vector<Parameter> params;              // user parameters
  std::vector<std::string> link_names;        // robot links with collision geometry
  std::vector<std::string> obstacle_names;
  std::vector<GeometricPair> pairs;  // every (link, obstacle) pair the geometry computes

  int num_joints() const { return static_cast<int>(joint_names.size()); }
  int num_pairs() const { return static_cast<int>(pairs.size()); }
  /// Index of the pair (link, obstacle) by names, or -1.
  int FindPair(const std::string& link, const std::string& obstacle) const;
  /// Index of the joint by name, or -1.
  int FindJoint(const std::string& name) const;
};

}  // namespace ccert::constraints
