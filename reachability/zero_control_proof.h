// The witness-control proof of compatibility (paper Prop. 2, DESIGN.md §3.3): u = 0 is
// admissible at every e-state of a domain that contains the reachable set, so C_A is never
// empty there. Every row a(σ)·u ≤ b(σ) holds at u = 0 iff b(σ) ≥ 0 (or its guard is false);
// each row is proved by interval branch-and-bound over the e-state variables it reads, and
// the proof is a bisection tree per row that CheckZeroControlProof re-checks by evaluation
// only (no search). Standard library and constraints/ types only.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "constraints/estate_schema.h"
#include "model/diagnostics.h"

namespace ccert::reachability {

/// The domain of the proof, which must contain the reachable e-states: every joint within its
/// e-state limits (q, q̇, q̈; unbounded where the case gives none) and every pair's distance
/// d ≥ 0 (no collision, f_O); J_AB unbounded. That the reachable states stay there is the
/// validity of the constraints (Def. 2), which this proof does not establish.
inline constexpr const char* kZeroControlDomain =
    "every e-state within the joint limits (position, velocity, acceleration) with d_AB >= 0 "
    "for every (link, obstacle) pair";

struct ZeroControlRowProof {
  int row = -1;
  bool proved = false;
  std::string tree;  // preorder: "L" a proved leaf, "S<v>" a split of variable v
  long leaves = 0;
  double min_bound = 0;  // smallest lower bound of b (or +∞: guard false) over the leaves
  std::string failure;   // why not proved: a counterexample point, or the budget
};

struct ZeroControlResult {
  bool proved = false;
  std::vector<ZeroControlRowProof> rows;  // one per control row, in row order, up to the first
                                          // failure
  long leaves = 0;
  std::string failure;  // the first row's failure, with its label
  bool deadline_hit = false;
};

/// The largest leaf budget per row ProveZeroControl accepts (and a certificate may use).
inline constexpr long kMaxZeroControlLeaves = 100000;

/// Proves, row by row, that u = 0 satisfies every control row of `set` on the domain of
/// `schema` (kZeroControlDomain). Stops at the first row that fails; a point of the domain
/// where b < 0 (guard active) is a counterexample: u = 0 is then not a witness control.
/// At most `max_leaves` (≤ kMaxZeroControlLeaves) leaves per row; past `deadline` it stops
/// unproved with `deadline_hit`.
ZeroControlResult ProveZeroControl(
    const constraints::ConstraintSet& set, const constraints::EStateSchema& schema, long max_leaves,
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

/// The certificate body of a proved result: a header line and one line per row
/// ("row "LABEL" leaves N tree T").
std::string FormatZeroControlProof(const constraints::ConstraintSet& set,
                                   const ZeroControlResult& result);

struct ZeroControlCheck {
  bool ok = false;
  std::string error;  // which row failed to re-check, or a missing row
  int rows = 0;
  long leaves = 0;
  double min_bound = 0;  // smallest lower bound of b met [unit of the row]
};

/// Parses a body written by FormatZeroControlProof (lines from `first_line` of `file`, for
/// diagnostics) and re-checks it against `set` and `schema`: every control row of the set
/// has exactly one tree, and every leaf of every tree evaluates to b ≥ 0 (or a false guard)
/// in interval arithmetic. A malformed body is a diagnostic.
model::LoadResult<ZeroControlCheck> CheckZeroControlProof(const std::string& body,
                                                          const std::string& file, int first_line,
                                                          const constraints::ConstraintSet& set,
                                                          const constraints::EStateSchema& schema);

}  // namespace ccert::reachability
