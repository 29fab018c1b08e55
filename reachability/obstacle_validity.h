// Validity between samples (Def. 2) of the obstacle rows F_O (eq 22) and F_C (eq 35–36):
// a sound bound on the error of their first-order linearisation of the distance d_AB over a
// control period, the envelope e_c it calls for, the largest δt for the case's e_c, and a
// dense-sampling / adversarial lower bound on the error. Standard library and project
// types only (no Eigen or FCL type); the geometry comes from model/ behind the .cc.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "constraints/case_file.h"

namespace ccert::reachability {

struct ObstacleValidityOptions {
  /// The sampling and adversarial search stop at this time (the sound bound is always
  /// computed; `complete` is false when the sampling was cut short). Default: no deadline.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Random states (q uniform in the joint limits, u at a random vertex of the velocity box,
  /// q̇ within the F_A band of u) simulated densely per analysis; each checks every pair.
  int samples = 32;
  /// Substeps per period of the dense simulation (≥ 100 is what Def. 2 checks call dense).
  int substeps = 100;
  /// Line scans q + s·u (s over the joint limits) from random states, `line_points` states
  /// each, simulated with `coarse_substeps`: they find the configurations where an element's
  /// closest point jumps (a capsule parallel to a face, tipping), which random states miss.
  int line_scans = 8;
  int line_points = 120;
  int coarse_substeps = 10;
  /// Random perturbations (q, one sign of u) of each pair's worst state after the scans.
  int adversarial_steps = 8;
  /// Seed of the sampler (std::mt19937_64); the same seed gives the same report.
  unsigned long long seed = 1;
  /// Relative tolerance of the branch-and-bound that bounds the links' angular speeds; a
  /// budget of boxes caps its time (the bound stays sound, only looser, when it runs out).
  double angular_speed_tolerance = 2e-3;
  int angular_speed_box_budget = 4000;
};

/// The analysis of one F_O or F_C row (one (link, obstacle) pair).
struct PairValidity {
  std::string link, obstacle;
  std::string row_label;  // the row's label in the constraint set, e.g. "F_O(body3, frame)"
  std::string builtin;    // "F_O" or "F_C"
  /// Sound bound [m] on the linearisation error over the period: for every q in the joint
  /// limits, every q̇ and u in the velocity box (and, for linear_ramp, |u − q̇| within the
  /// F_A band when F_A is in the set), and every t in [0, δt], the true signed distance is
  /// ≥ d − J_AB·(q(t) − q) − error_bound_m (q(t) the execution model's path).
  double error_bound_m = 0.0;
  /// Smallest e_c [m] that makes the row valid at the case's δt (sound upper bound): the true
  /// distance never falls more than this below what the row promises — 0 for F_O (f_O,
  /// eq 16–17), min(d(k), d_s) for F_C (the damper's security distance).
  double required_envelope_m = 0.0;
  /// Largest linearisation error found [m] (dense simulation, line scans and local perturbation,
  /// with the project's distances, over separated states only: D(t) ≥ 0 at the substep; a
  /// lower bound on error_bound_m, evidence only), and where.
  double observed_worst_m = 0.0;
  std::vector<double> q, qd, u;
  double at_time_s = 0.0;
  /// Largest δt [s] for which the case's e_c (Envelopes::cartesian) suffices (sound); 0 when
  /// no δt does (e.g. F_C's own overshoot), +inf when every δt up to 1 s does.
  double largest_dt_s = 0.0;
};

struct ObstacleValidity {
  std::vector<PairValidity> pairs;   // one per F_O / F_C row, in the set's row order
  double required_envelope_m = 0.0;  // max over pairs [m]
  double largest_dt_s = 0.0;         // min over pairs [s] (+inf when there is no pair)
  std::string method;                // one line: how the bound was obtained
  /// False when some geometric row could not be analysed (a user expression reading the
  /// geometry, a mesh link or obstacle, which are not convex) or the sampling hit the
  /// deadline; `reason_if_not` says which.
  bool complete = true;
  std::string reason_if_not;
};

/// Bounds the linearisation error of every F_O and F_C row of `loaded` under its execution
/// model (exact and zoh_velocity: q(t) = q + u t; linear_ramp: q(t) = q + q̇ t +
/// (u − q̇) t²/(2δt)). Soundness: `error_bound_m`, `required_envelope_m` and `largest_dt_s`
/// are sound for convex link elements and convex obstacles given exact geometry (the
/// derivation is in the .cc); `observed_worst_m` is sampled. Throws std::invalid_argument when
/// the case's scene cannot be built or a joint has no velocity limit (neither happens for a
/// case that loaded: case files require velocity limits).
ObstacleValidity AnalyseObstacleValidity(const constraints::Case& loaded,
                                         const ObstacleValidityOptions& options = {});

}  // namespace ccert::reachability
