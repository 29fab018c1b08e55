// The exact side of reachability/admissible_lp.h: a system a u ≤ b of doubles decided by
// CGAL's LP solver in exact arithmetic. This header is CGAL-free; exact_lp.cc is the only
// translation unit of ccert that includes CGAL (it adds -frounding-math to this folder).
#pragma once

#include <gmpxx.h>

#include <vector>

#include "reachability/admissible_lp.h"

namespace ccert::reachability::internal {

// Rows a u ≤ b (a dense row-major, members.size() rows × num_joints; every a finite, b
// finite or −∞) and, per row, what it stands for in the caller's input (multiplier empty).
struct ExactSystem {
  int num_joints = 0;
  std::vector<double> a;
  std::vector<double> b;
  std::vector<ConflictMember> members;
};

// Shape, and when empty a minimal conflict with exact Farkas multipliers (Σλ = 1) re-checked
// in rational arithmetic before it is returned; a feasible verdict is re-checked the same way
// on CGAL's solution point. conflicting_rows is left to the caller. Throws std::logic_error
// if a re-check fails (a solver bug, never a property of the input).
ExactLpResult SolveExact(const ExactSystem& system);

// Multipliers μ ≥ 0 with c[v] + Σ_j μ_j g[j][v] ≥ 0 for every v (rational data; CGAL's LP in
// exact rationals). True with *mu set when they exist; the multipliers are re-checked in
// rational arithmetic before they are returned (std::logic_error if the check fails, a
// solver bug). False when the system has no solution.
bool FindNonNegativeMultipliers(const std::vector<mpq_class>& c,
                                const std::vector<std::vector<mpq_class>>& g,
                                std::vector<mpq_class>* mu);

}  // namespace ccert::reachability::internal
