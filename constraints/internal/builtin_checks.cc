#include "constraints/internal/builtin_checks.h"

#include <algorithm>

#include "model/diagnostics.h"

namespace ccert::constraints::internal {

using model::JoinNames;
using model::Quoted;

namespace {

const char* ListName(ConstraintKind kind) {
  return kind == ConstraintKind::kControl ? "control" : "e-state";
}

const char* LoopName(ForEach for_each) {
  return for_each == ForEach::kPair ? "per pair" : "per joint";
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

std::string BuiltinNames(ConstraintKind kind) {
  std::vector<std::string> names;
  for (const Builtin& builtin : Builtins())
    if (builtin.kind == kind) names.emplace_back(builtin.name);
  return JoinNames(names);
}

const Builtin* LookUpBuiltin(const std::string& name, ConstraintKind kind, std::string* error) {
  const Builtin* builtin = FindBuiltin(name);
  if (builtin == nullptr) {
    *error = "unknown built-in " + Quoted(name) + "; the " + ListName(kind) + " built-ins are " +
             BuiltinNames(kind);
    return nullptr;
  }
  if (builtin->kind != kind) {
    *error = name + " is " +
             (kind == ConstraintKind::kControl
                  ? "an e-state constraint (f_*): list it under estate_constraints"
                  : "a control constraint (F_*): list it under control_constraints") +
             "; the " + ListName(kind) + " built-ins are " + BuiltinNames(kind);
    return nullptr;
  }
  return builtin;
}

std::string UnavailableError(const Builtin& builtin) {
  if (builtin.unavailable.empty()) return {};
  return "built-in `" + std::string(builtin.name) +
         "` is not available: " + std::string(builtin.unavailable);
}

std::string UserOnlyKeyError(std::string_view key, const Builtin& builtin) {
  return "'" + std::string(key) + "' is for user constraints; built-in " +
         std::string(builtin.name) + " is " + LoopName(builtin.for_each);
}

std::string JerkLimitsError(const Builtin& builtin, const EStateSchema& schema) {
  bool reads_jerk = false;
  for (const BuiltinInequality& inequality : builtin.inequalities)
    reads_jerk = reads_jerk || inequality.text.find("qddd_") != std::string_view::npos;
  bool has_jerk = !schema.joint_limits.empty();
  for (const JointParameters& p : schema.joint_limits) has_jerk = has_jerk && p.has_jerk;
  if (!reads_jerk || has_jerk) return {};
  return std::string(builtin.name) + " needs jerk limits (limits.jerk)";
}

std::string NoPairsError(const Builtin& builtin, const EStateSchema& schema) {
  if (builtin.for_each != ForEach::kPair || !schema.pairs.empty()) return {};
  return std::string(builtin.name) +
         " needs (link, obstacle) pairs, but there are none (links with collision geometry: " +
         JoinNames(schema.link_names) + "; obstacles: " + JoinNames(schema.obstacle_names) + ")";
}

std::string JointsKeyError(const std::string& name, ForEach for_each) {
  if (for_each == ForEach::kJoint) return {};
  return "'joints' applies to per-joint constraints; " + name + " is " +
         (for_each == ForEach::kPair ? "per pair" : "not per joint");
}

std::string PairsKeyError(const std::string& name, ForEach for_each) {
  if (for_each == ForEach::kPair) return {};
  return "'pairs' applies to per-pair constraints; " + name + " is " +
         (for_each == ForEach::kJoint ? "per joint" : "not per pair");
}

std::string UnknownJointError(const std::string& joint, const EStateSchema& schema) {
  if (schema.FindJoint(joint) >= 0) return {};
  return "unknown joint " + Quoted(joint) + "; the active joints are " +
         JoinNames(schema.joint_names);
}

std::string UnknownLinkError(const std::string& link, const EStateSchema& schema) {
  if (Contains(schema.link_names, link)) return {};
  return "unknown link " + Quoted(link) +
         "; the links with collision geometry moved by an active joint are " +
         JoinNames(schema.link_names);
}

std::string UnknownObstacleError(const std::string& obstacle, const EStateSchema& schema) {
  if (Contains(schema.obstacle_names, obstacle)) return {};
  return "unknown obstacle " + Quoted(obstacle) + "; the obstacles are " +
         JoinNames(schema.obstacle_names);
}

std::string UnknownParameterError(const Builtin& builtin, const std::string& parameter) {
  if (std::find(builtin.params.begin(), builtin.params.end(), parameter) != builtin.params.end())
    return {};
  const std::vector<std::string> takes(builtin.params.begin(), builtin.params.end());
  return std::string(builtin.name) + " has no parameter " + Quoted(parameter) +
         (takes.empty() ? std::string("; it takes none") : "; it takes " + JoinNames(takes));
}

std::string MissingParametersError(const Builtin& builtin,
                                   const std::vector<std::pair<std::string, double>>& given) {
  std::vector<std::string> missing;
  bool missing_damper = false;
  for (std::string_view key : builtin.params) {
    const bool found = std::any_of(given.begin(), given.end(),
                                   [&](const auto& parameter) { return parameter.first == key; });
    if (found) continue;
    missing.emplace_back(key);
    missing_damper = missing_damper || IsDamperParameter(key);
  }
  if (missing.empty()) return {};
  return std::string(builtin.name) + " needs the parameter" + (missing.size() > 1 ? "s " : " ") +
         JoinNames(missing) + (missing_damper ? ": give asb.damper {a, d_s, d_i} or params" : "");
}

bool IsDamperParameter(std::string_view key) { return key == "a" || key == "d_s" || key == "d_i"; }

}  // namespace ccert::constraints::internal
