// `ccert lint CASE.yaml`: loads and validates a case file, then prints the normalised
// problem — robot, δt, limits per joint, obstacles, envelopes, initial set, ASB and every
// compiled constraint with its expanded expression, equation and source line. Output is
// deterministic (stable order, fixed number formatting). No CLI library appears here.
#pragma once

#include <iosfwd>
#include <string>

#include "constraints/case_file.h"

namespace ccert::analyzer {

/// Exit codes of `ccert lint` (DESIGN.md §6).
inline constexpr int kLintValid = 0;
inline constexpr int kLintBadInput = 2;

/// The normalised problem of a loaded case, as `ccert lint` prints it. Numbers are printed
/// in the shortest form that reads back to the same double (std::to_chars), so the output
/// is exact and deterministic.
std::string FormatLint(const constraints::Case& loaded);

/// Loads `case_path`; when it is valid writes FormatLint to `out` (plus any warnings to
/// `err`) and returns kLintValid, otherwise writes every diagnostic to `err` and returns
/// kLintBadInput. Does not catch: an internal error propagates to main.
int RunLint(const std::string& case_path, std::ostream& out, std::ostream& err);

}  // namespace ccert::analyzer
