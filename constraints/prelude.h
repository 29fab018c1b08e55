// The prelude: ccert's built-in constraints (DESIGN.md §2), each written in the constraint
// DSL itself so that a built-in and a user expression are compiled by exactly the same
// path. Each entry carries its paper equation number and a one-line description.
// Standard library only.
#pragma once

#include <string_view>
#include <vector>

#include "constraints/constraint_spec.h"

namespace ccert::constraints {

enum class ConstraintKind {
  kControl,  // F(σ, u): affine in u, lowered to rows of J_C u ≤ b
  kEState,   // f(σ): a test on the e-state at one instant, must not read u
};

/// One inequality of a built-in, in DSL text (`let …; lhs <= rhs`).
struct BuiltinInequality {
  enum class Side { kUpper, kLower } side;
  std::string_view text;
};

struct Builtin {
  std::string_view name;  // as written in a case file, e.g. "F_P'"
  ConstraintKind kind;
  ForEach for_each;
  std::string_view equation;             // paper equation numbers, e.g. "26–29"
  std::string_view description;          // one line
  std::vector<std::string_view> params;  // required ConstraintSpec::params, e.g. a, d_s, d_i
  std::string_view guard;                // `when` guard in DSL text; empty when none
  std::vector<BuiltinInequality> inequalities;
  /// Non-empty when the built-in cannot be compiled, with the reason (e.g. f_J: the jerk is
  /// not part of the e-state at one instant).
  std::string_view unavailable;
};

/// Every built-in, in a fixed order: F_P, F_V, F_A, F_P', F_P*, F_O, F_C, F_J, f_P, f_V,
/// f_A, f_J, f_O.
const std::vector<Builtin>& Builtins();

/// The built-in called `name`, or nullptr.
const Builtin* FindBuiltin(std::string_view name);

}  // namespace ccert::constraints
