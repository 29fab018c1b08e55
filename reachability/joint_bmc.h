// Bounded search for a witness of incompatibility of one joint (DESIGN.md §3.2): an admissible
// control sequence from the initial set to a state whose admissible interval is empty, each
// witness replayed in plain double precision and confirmed in interval arithmetic before it
// is reported, plus the violation it leads to if the robot then does its best.
// Depends on constraints/ and reachability/ only.
//
// Search: extremal strategies (always the upper bound U, always the lower bound L), bang-bang
// sequences with two switches (U^a L^m U^∞ and the mirror, a on a grid, m = 1 … 40) and
// seeded random sequences (bounds or uniform in [L, U]) from every corner and the centre of
// the initial box. This is evidence-driven and NOT complete: "no witness" proves nothing.
// The complete search is the branch and bound of the induction's base obligations
// (joint_induction.h: every admissible control from the whole initial set, k − 1 steps
// deep, then up to InductionOptions::bounded_steps when the set is not proved); its
// counterexamples become witnesses through WitnessFromControlFractions. A reported witness
// is real: every control is certainly inside the admissible interval of the state reached
// (interval replay from the exact initial state), and the final emptiness is certain in
// interval arithmetic.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "constraints/constraint_set.h"
#include "reachability/joint_induction.h"
#include "reachability/joint_system.h"

namespace ccert::reachability {

using JointState = std::array<double, kNumStateDims>;  // q [rad], q̇ [rad/s], q̈ [rad/s²]

struct JointWitness {
  std::vector<double> controls;               // u_0 … u_{N−1} [rad/s]
  std::vector<JointState> states;             // σ_0 … σ_N (double replay)
  std::vector<AdmissibleInterval> intervals;  // [L, U] at σ_0 … σ_N (the last is empty)
  int lower_row = -1, upper_row = -1;         // the rows whose bounds cross at σ_N
  double crossing = 0.0;                      // L − U at σ_N [rad/s], > 0
  bool confirmed = false;                     // interval replay confirmed every step
  std::string strategy;
  /// How the replay confirmed it, in words (the margin its controls keep), for the report.
  std::string confirmation;
  /// Best effort from σ_N: brake towards q̇ = 0 within the rows that do not read q (velocity,
  /// acceleration, jerk limits), until the joint stops. Position violation past the e-state
  /// limit [rad] (0 when none), steps taken, and the stopping state.
  /// At most BrakingStepCap steps. `overshoot_note` says why there is no overshoot to report
  /// (at rest, no admissible braking control) or why it is partial (the cap was reached);
  /// empty when the joint braked from a moving state to a stop.
  double overshoot = 0.0;
  int best_effort_steps = 0;
  JointState best_effort_final{};
  std::string overshoot_note;
};

/// The slack and the hard cap of the best-effort braking [steps].
inline constexpr int kBrakingSlackSteps = 100;
inline constexpr int kMaxBrakingSteps = 1'000'000;

/// The depth of the witness search when none is given: long enough to cross the position
/// range at the slowest speed limit and then to brake from it at the weakest acceleration
/// limit (range/(q̇_M δt) + q̇_M/(|q̈| δt); from rest at full acceleration when there is no
/// velocity limit), doubled, plus kBrakingSlackSteps; never below kMinWitnessDepth (the random
/// and bang-bang runs need room) nor above kMaxBrakingSteps. DESIGN.md §3: the depth scales
/// with the problem; at δt = 1e-4 s real witnesses are tens of thousands of steps long.
inline constexpr int kMinWitnessDepth = 4000;
int WitnessDepth(const JointSystem& system);

struct BmcOptions {
  int max_depth = 4000;  // steps per run; WitnessDepth(system) when the caller has no other
  int random_runs = 16;
  /// Steps simulated in all runs together after which the bang-bang and random variations
  /// stop (the extremal runs from every initial point always run in full). A count, not a
  /// time, so the search is the same on every machine; it bounds the cost of a deep search
  /// (q̇_M δt small against the range: hundreds of thousands of steps per run) without
  /// shortening any run.
  long max_total_steps = 20'000'000;
  std::uint64_t seed = 0x5eed;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

struct BmcResult {
  bool found = false;
  JointWitness witness;  // the confirmed witness with the largest overshoot
  int runs = 0;          // control sequences simulated
  int max_depth = 0;
  long total_steps = 0;         // steps simulated in all runs
  bool variations_cut = false;  // BmcOptions::max_total_steps stopped the variations
  std::string description;      // what was searched, for reports
};

/// Searches witnesses from the initial box. Sound: `found` only with a confirmed witness.
BmcResult SearchJointWitness(const constraints::ConstraintSet& set, const JointSystem& system,
                             const JointInitialBox& initial, const BmcOptions& options);

/// Replays `w` from w.states[0] with w.controls: recomputes every state in double, fills
/// the intervals, the crossing rows and amount, and sets `confirmed` when interval arithmetic
/// (outward rounding, from the exact initial state) shows every control admissible and the
/// final admissible set empty. Returns `confirmed`.
bool ReplayWitness(const constraints::ConstraintSet& set, const JointSystem& system,
                   JointWitness* w);

/// A witness from a point of a proof obligation (the base case's counterexample): from
/// `start`, step i takes u = L + θ_i (U − L) at the state reached, nudged strictly inside
/// [L, U] so that the interval replay can confirm it. Replays it and, when confirmed, fills
/// the best effort. Returns `confirmed`; `out` holds the attempt either way.
bool WitnessFromControlFractions(const constraints::ConstraintSet& set, const JointSystem& system,
                                 const JointState& start, const std::vector<double>& thetas,
                                 const std::string& strategy, JointWitness* out);

/// The most steps the best-effort braking from a state moving at `qd` [rad/s] takes: twice
/// the steps to stop from max(|qd|, q̇_M) at the weakest acceleration limit, plus
/// kBrakingSlackSteps, never more than kMaxBrakingSteps.
int BrakingStepCap(const JointSystem& system, double qd);

/// Fills the best-effort fields of a replayed witness.
void ComputeBestEffort(const constraints::ConstraintSet& set, const JointSystem& system,
                       JointWitness* w);

}  // namespace ccert::reachability
