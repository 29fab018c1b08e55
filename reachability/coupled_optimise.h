// Global search of the coupled over-approximation for an empty admissible set (DESIGN.md
// §3.3): NLopt minimises the Chebyshev margin r(σ) over the joint-limit box of (q, q̇, q̈),
// collision-free and instant-safe states only — a global phase (CRS2 with local mutation)
// then a local one (BOBYQA) from the best point. A state found with r < 0, confirmed exactly,
// is a candidate only: no path from the initial state is known, so it is evidence (sampled),
// never a witness. NLopt stays in the .cc.
#pragma once

#include <chrono>
#include <optional>
#include <vector>

#include "constraints/robot_evaluator.h"
#include "reachability/admissible_lp.h"

namespace ccert::reachability {

struct MarginSearchOptions {
  int global_evaluations = 20000;
  int local_evaluations = 4000;
  unsigned seed = 12345;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct MarginSearchResult {
  int evaluations = 0;
  /// Smallest margin met on an instant-safe state [rad/s] (+∞ when none was met).
  double min_margin = 0.0;
  constraints::RobotState best;  // where
  /// When min_margin < 0 and the exact LP confirms the emptiness (without the LP's box): the
  /// candidate's conflict.
  std::optional<ExactLpResult> candidate;
};

/// True when `state` (evaluated last by `evaluator`) is outside the joint-level reachable set
/// for sure, so a search of the coupled problem may skip it: a joint whose deceleration F_A
/// bounds cannot stop before its position limit even in continuous time
/// (q + q̇|q̇|/(2|q̈|) beyond it), or a joint's own one-joint rows admit no control (a
/// joint-level conflict, which the joint analysis decides).
bool OutsideJointReach(const constraints::RobotEvaluator& evaluator,
                       const constraints::RobotState& state);

/// True when some row of `rows` reads several joints or the geometry.
bool IsCoupledConflict(const constraints::ConstraintSet& set, const std::vector<int>& rows);

/// Deterministic for fixed options (NLopt's generator is seeded with options.seed).
MarginSearchResult SearchMinimumMargin(constraints::RobotEvaluator* evaluator,
                                       const MarginSearchOptions& options);

}  // namespace ccert::reachability
