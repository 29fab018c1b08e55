// The checks of how a constraint entry uses a built-in (F_P, F_P', F_A…: its name, list,
// keys and parameters) and names joints and pairs: the one wording of these errors, shared
// by the case-file loader (which prefixes the path of the part, `control_constraints[0].
// builtin: …`) and CompileConstraints (which cites the spec). Depends on the prelude and
// the e-state schema only; no YAML, no compilation.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "constraints/estate_schema.h"
#include "constraints/prelude.h"

namespace ccert::constraints::internal {

// The built-ins of one list, in prelude order: "F_P, F_V, …".
std::string BuiltinNames(ConstraintKind kind);

// The built-in `name` written in the list of `kind`; nullptr with *error set when it is
// unknown or belongs to the other list.
const Builtin* LookUpBuiltin(const std::string& name, ConstraintKind kind, std::string* error);

// Why `builtin` cannot be compiled (f_J), or "".
std::string UnavailableError(const Builtin& builtin);

// `key` (for_each, when) was given to a built-in: they are for user constraints.
std::string UserOnlyKeyError(std::string_view key, const Builtin& builtin);

// The built-in reads jerk limits (F_J) and `schema` has none, or "".
std::string JerkLimitsError(const Builtin& builtin, const EStateSchema& schema);

// A per-pair built-in in a schema without pairs, or "".
std::string NoPairsError(const Builtin& builtin, const EStateSchema& schema);

// `joints:` / `pairs:` on a constraint that does not loop over them, or "". `name` is the
// constraint's display name.
std::string JointsKeyError(const std::string& name, ForEach for_each);
std::string PairsKeyError(const std::string& name, ForEach for_each);

// An unknown name in `joints:` or `pairs:`, or "" when `schema` has it.
std::string UnknownJointError(const std::string& joint, const EStateSchema& schema);
std::string UnknownLinkError(const std::string& link, const EStateSchema& schema);
std::string UnknownObstacleError(const std::string& obstacle, const EStateSchema& schema);

// A parameter `builtin` does not take, or "".
std::string UnknownParameterError(const Builtin& builtin, const std::string& parameter);

// The parameters of `builtin` missing from `given` ("" when none): one message naming all.
std::string MissingParametersError(const Builtin& builtin,
                                   const std::vector<std::pair<std::string, double>>& given);

// True for a, d_s and d_i: the F_C parameters asb.damper supplies.
bool IsDamperParameter(std::string_view key);

}  // namespace ccert::constraints::internal
