// What `ccert lint CASE.yaml` prints (cli/lint.cc loads the case): the normalised problem —
// robot, δt, limits per joint, obstacles, envelopes, initial set, ASB and every compiled
// constraint with its expanded expression, equation and source line. Deterministic (stable
// order, fixed number formatting).
#pragma once

#include <string>

#include "constraints/case_file.h"

namespace ccert::analyzer {

/// The normalised problem of a loaded case, as `ccert lint` prints it. Numbers are printed
/// in the shortest form that reads back to the same double (std::to_chars), so the output
/// is exact and deterministic.
std::string FormatLint(const constraints::Case& loaded);

}  // namespace ccert::analyzer
