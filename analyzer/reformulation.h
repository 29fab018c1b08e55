// Reformulation as a step of its own (DESIGN.md §3.6): which built-in constraints have a known
// replacement (F_P → F_P', F_P*), and the case's constraint set with one built-in replaced,
// compiled again. Any analysis that finds a conflict may ask for it. Depends on constraints/.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "constraints/constraint_spec.h"
#include "constraints/estate_schema.h"

namespace ccert::analyzer {

/// The built-ins known to replace `builtin` without the conflict it causes, most recommended
/// first ("F_P" → {"F_P'", "F_P*"}); empty when none is known.
const std::vector<std::string>& ReformulationsOf(const std::string& builtin);

/// The case's constraints with every use of built-in `from` replaced by `to` (a spec named
/// after the built-in takes the new name), compiled against `schema`; nullopt when no control
/// spec uses `from` or the result does not compile.
std::optional<constraints::ConstraintSet> Reformulate(
    const constraints::EStateSchema& schema,
    const std::vector<constraints::ConstraintSpec>& control_specs,
    const std::vector<constraints::ConstraintSpec>& estate_specs, const std::string& from,
    const std::string& to);

}  // namespace ccert::analyzer
