// Falsification of a coupled constraint set (DESIGN.md §3.3): approach strategies that drive
// one (link, obstacle) pair toward its obstacle as fast as the constraints admit (an LP per
// step) and try to land where the obstacle row and the joints' acceleration rows admit no
// common control; every path found is replayed from the initial state in double precision
// with a margin and its final emptiness confirmed exactly (CGAL) before it is a witness.
// Sampling of the joint-limit box (collision-free states) gives candidates without a path:
// evidence, never a witness.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "constraints/robot_evaluator.h"
#include "reachability/admissible_lp.h"

namespace ccert::reachability {

/// Relative margin every control of a witness keeps inside every row at replay:
/// a·u ≤ b − kWitnessRowMargin·(1 + |b|) [unit of the row]; it exceeds the rounding of the
/// rows' evaluation (analytic distances, kinematics: ~1e-15 relative).
inline constexpr double kWitnessRowMargin = 1e-9;
/// The final state of a witness must be empty by more than rounding: its Chebyshev margin
/// below −kWitnessMinCrossing [rad/s] in double precision, as well as empty exactly.
inline constexpr double kWitnessMinCrossing = 1e-9;

/// One state's numbers along a witness, for the approached pair.
struct ApproachSample {
  double distance = 0.0;        // d_AB [m]
  double approach_speed = 0.0;  // J_AB·q̇ [m/s], > 0 toward the obstacle
  double allowed_speed = 0.0;   // the obstacle row's bound on J_AB·u, d/δt for F_O [m/s]
  double absorbable = 0.0;      // largest decrease of J_AB·u in one step within the joints'
                                // acceleration limits [m/s]
  double margin = 0.0;          // Chebyshev margin of C_A [rad/s]; < 0 empty
};

struct CoupledWitness {
  std::vector<constraints::RobotState> states;  // σ_0 … σ_N
  std::vector<std::vector<double>> controls;    // u_0 … u_{N−1}, per joint [rad/s]
  std::vector<ApproachSample> samples;          // per state
  int pair = -1;                                // the approached schema pair
  std::string strategy;
  ExactLpResult exact;  // at σ_N: empty, with a minimal conflicting subset
  /// Braking every joint at full rate from σ_N until it stops: the smallest distance of the
  /// approached pair [m] (< 0: the link enters the obstacle) and the steps taken.
  double braking_min_distance = 0.0;
  int braking_steps = 0;
};

struct CoupledSearchOptions {
  /// Steps per approach run; 0 = from the problem: twice what it takes to cross the widest
  /// position range at the lowest velocity limit and then to brake (DESIGN.md §3).
  int max_steps = 0;
  int samples = 2000;  // states sampled in the joint-limit box when no path is found
  unsigned seed = 12345;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::function<void(const std::string&)> progress;  // one line per approach run
};

struct CoupledSearchResult {
  bool found = false;
  CoupledWitness witness;
  int runs = 0;                // approach runs tried
  long states_visited = 0;     // along every run
  int max_steps = 0;           // per run
  double min_margin_seen = 0;  // smallest Chebyshev margin met on any run [rad/s]
  /// Sampling when no path was found: states drawn, collision-free and instant-safe ones
  /// kept, how many of those had an empty set (fast LP, confirmed exactly): candidates.
  int samples_drawn = 0, samples_kept = 0, candidates = 0;
  double min_margin_sampled = 0;
  /// The NLopt margin search (reachability/coupled_optimise.h) when no path was found: its
  /// evaluations, smallest margin, and a candidate state with its exact conflict, if any.
  int optimiser_evaluations = 0;
  double optimiser_min_margin = 0;
  std::optional<constraints::RobotState> optimiser_candidate;
  std::vector<int> optimiser_conflict;  // rows of the candidate's minimal conflict
  bool deadline_hit = false;
  std::string description;  // what was searched, in one sentence
};

/// Searches for a replayed path from the initial state (the centre of the initial box) to an
/// instant-safe e-state with an empty admissible set. Deterministic for fixed options.
CoupledSearchResult SearchCoupledWitness(constraints::RobotEvaluator* evaluator,
                                         const CoupledSearchOptions& options);

/// Replays `witness` from its σ_0: every control keeps kWitnessRowMargin inside every active
/// row, every state satisfies the e-state checks, the states follow the exact-execution
/// step, and the final admissible set is empty by more than kWitnessMinCrossing in double
/// precision and empty exactly, with no box face in its conflict.
/// Empty string when it replays; otherwise what failed.
std::string ReplayCoupledWitness(constraints::RobotEvaluator* evaluator,
                                 const CoupledWitness& witness);

/// The LP bounds the coupled analysis decides emptiness in: |u_j| ≤ 1e6 (a box far beyond
/// any joint's limits that only keeps the LP bounded; a conflict that needs it is rejected).
LpBounds CoupledLpBounds(int num_joints);

}  // namespace ccert::reachability
