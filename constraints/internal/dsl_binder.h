// Name binding of the constraint DSL: a syntax tree plus the schema and the for_each
// instance (joint j or pair) → bound tree (constraints/internal/dsl_ir.h). Parameters are
// folded to constants here. Errors are collected with their byte offset. Standard library.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "constraints/estate_schema.h"
#include "constraints/internal/dsl_ir.h"
#include "constraints/internal/dsl_parser.h"

namespace ccert::constraints::internal {

// A name-binding error at byte `offset` of the text: the same shape as a syntax error.
using BindError = SyntaxError;

struct BindContext {
  const EStateSchema* schema = nullptr;
  const std::vector<std::pair<std::string, double>>* local_params = nullptr;  // spec params
  int joint = -1;  // `j` of `for_each: joint`, else -1
  int pair = -1;   // the pair of `for_each: pair`, else -1
  /// The text is a built-in's from the prelude: only then is `equal_forms(a, b)` bound (the
  /// claim that a and b are one real function is the prelude's, checked by its tests; from a
  /// case's text an error in it would be unsound).
  bool prelude = false;
};

/// Binds a parsed inequality (its `let`s, lhs and rhs). Returns false with errors when a
/// name cannot be bound; the trees are then incomplete.
bool BindInequality(const Inequality& inequality, const BindContext& context, IrPtr* lhs,
                    IrPtr* rhs, std::vector<BindError>* errors);

/// The inequality as text with every index and implicit pair made explicit, e.g.
/// "let d = q_max[2] - q[2]; u[2] <= d / dt".
std::string ExpandedText(const Inequality& inequality, const BindContext& context);

/// True for a name the expression language defines itself (dt, j, let, q, qd, qdd, u, the
/// limits such as q_max, and the functions): a user parameter of that name would never be
/// read.
bool IsReservedName(const std::string& name);

}  // namespace ccert::constraints::internal
