// A constraint as the user wrote it in the case file, before compilation: a built-in by
// name with parameters, or a user expression, with where each part was written.
// Filled by the case-file loader, compiled by the expression DSL. No third-party types.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "model/diagnostics.h"

namespace ccert::constraints {

enum class ForEach {
  kNone,   // one instance; indices are written explicitly (q[0], q[j2])
  kJoint,  // one instance per active joint (or per listed joint); loop variable `j`
  kPair,   // one instance per (link, obstacle) pair (or per listed pair)
};

/// A piece of text from the case file with the location of its first character, so that
/// a diagnostic inside an expression can point at the right column.
struct SourceText {
  std::string text;
  model::SourceLocation where;
  std::string source_line;  // the file's line holding `where`, for carets
};

struct ConstraintSpec {
  std::string name;       // display name; defaults to the built-in's name (e.g. "F_P'")
  std::string builtin;    // e.g. "F_P", "F_P'", "F_P*", "F_V", "F_A", "F_J", "F_O", "F_C",
                          // "f_P", "f_V", "f_A", "f_J", "f_O"; empty for a user expression
  SourceText expression;  // user expression, e.g. "u[j] <= (q_max[j] - q[j]) / dt"
  SourceText when;        // optional guard (e-state only): the constraint applies only
                          // where it holds, e.g. "d <= d_i" for F_C
  ForEach for_each = ForEach::kNone;
  std::vector<std::string> joints;  // optional subset of active joints (kJoint)
  std::vector<std::pair<std::string, std::string>> pairs;  // optional subset (kPair)
  std::vector<std::pair<std::string, double>> params;      // built-in parameters (a, d_s…)
  model::SourceLocation where;  // the constraint's entry in the case file
};

}  // namespace ccert::constraints
