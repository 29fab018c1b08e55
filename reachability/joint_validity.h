// Validity between samples (Def. 2, DESIGN.md §3.4) of one joint's control rows: how far an
// e-state constraint of the joint (position, velocity, acceleration, jerk limit) can be
// violated inside a control period, and at the next sample, while every row of the joint
// holds, under the case's execution model. Sound upper bounds by interval branch-and-bound
// over the state box (natural and mean-value forms), with the state and control that attain
// the largest violation found at a point. Depends on constraints/ and reachability/ only.
//
// The execution models (constraints::ExecutionModel), with u = q̇(k+1) and τ ∈ [0, 1] the
// fraction of the period:
// - exact (the paper's assumption): the commanded velocity is reached at once and held,
//   q(τ) = q + u τ δt; the acceleration and the jerk are read as their finite differences
//   (u − q̇)/δt and ((u − q̇)/δt − q̈)/δt, i.e. the actuator is assumed to realise the step
//   within its limits.
// - zoh_velocity: the velocity jumps to u at the sample and holds: q as under exact, but the
//   acceleration is an impulse wherever u ≠ q̇, so no acceleration limit holds between samples.
// - linear_ramp: the velocity ramps from q̇ to u over the period: q(τ) = q + q̇ τ δt +
//   (u − q̇) τ² δt / 2, q̇(τ) between q̇ and u, the acceleration (u − q̇)/δt throughout.
// Under every model the jerk between samples is an impulse (the acceleration steps at each
// sample): it is read as the finite difference, and reports say so.
//
// Why envelopes make this an induction: under linear_ramp a sample can lie beyond the limit
// (by at most the envelope), and the next period starts there. AnalyseJointValidity proves an
// invariant box Q_e (each state dimension within its limits widened by e_d): from every state
// of Q_e with a non-empty admissible set, every admissible control lands in Q_e at the next
// sample; then it bounds the in-period violation over Q_e. By induction from an instant-safe
// σ0 the motion never leaves the limits by more than the reported bound.
#pragma once

#include <array>
#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "constraints/case_file.h"
#include "constraints/constraint_set.h"
#include "reachability/joint_system.h"

namespace ccert::reachability {

/// What a joint e-state limit bounds.
enum class ValidityQuantity { kPosition = 0, kVelocity = 1, kAcceleration = 2, kJerk = 3 };
/// "position", "velocity", "acceleration", "jerk".
const char* ValidityQuantityName(ValidityQuantity quantity);
/// "rad", "rad_per_s", "rad_per_s2", "rad_per_s3" (for report keys).
const char* ValidityUnitKey(ValidityQuantity quantity);

struct JointValidityOptions {
  constraints::ExecutionModel execution = constraints::ExecutionModel::kExact;
  /// Boxes per branch-and-bound; exhausted ⇒ the bound is the largest upper bound left.
  long max_boxes = 200'000;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// One side of one e-state limit to analyse.
struct ValidityAsk {
  ValidityQuantity quantity = ValidityQuantity::kPosition;
  int side = +1;       // +1 the upper limit, −1 the lower limit
  double limit = 0.0;  // the limit [unit of the quantity]
};

/// The worst violation of one side of one e-state limit.
struct ValidityBound {
  ValidityQuantity quantity = ValidityQuantity::kPosition;
  int side = +1;       // +1 the upper limit, −1 the lower limit
  double limit = 0.0;  // the limit [unit of the quantity]
  /// Sound upper bound of the violation s·(f(τ) − limit) over the period and the invariant
  /// box, over every admissible control [unit]; +∞ when no row bounds it (or impulsive).
  double bound = std::numeric_limits<double>::infinity();
  /// The same over one period from an instant-safe state only (Def. 2 as the paper states
  /// it); ≤ bound. Tighter: the invariant box also holds states no motion reaches.
  double one_period_bound = std::numeric_limits<double>::infinity();
  /// The largest violation found at a concrete instant-safe state (the limits' box, not the
  /// widened one) and admissible control: a lower bound of the worst violation. −∞ if none.
  double attained = -std::numeric_limits<double>::infinity();
  std::array<double, kNumStateDims> state{};  // σ = (q, q̇, q̈) of `attained`
  double control = 0.0;                       // u of `attained` [rad/s]
  double time_fraction = 1.0;                 // τ of `attained`, in [0, 1]
  int binding_row = -1;    // the row bounding u there (ConstraintSet row index), or -1
  bool impulsive = false;  // the model has no bounded value here (acceleration under ZOH)
  long boxes = 0;
  bool complete = true;  // false: the box budget or the deadline ended the search
};

struct JointValidityResult {
  /// One per e-state limit side the analysis was asked about, in the order asked.
  std::vector<ValidityBound> bounds;
  /// The invariant box's widening per state dimension (q, q̇, q̈) [rad, rad/s, rad/s²]:
  /// every reachable sample stays within the limits widened by this much.
  std::array<double, kNumStateDims> invariant_widening{};
  bool invariant_proved = false;
  int iterations = 0;
  std::string reason;  // when the invariant is not proved: why
};

/// The per-dimension resolution of the analysis: the proof domain D of the compatibility
/// analyses is the limits widened by kDomainSlack of their range, so violations up to this
/// much are within what every proof of ccert already allows.
double ValiditySlack(const JointSystem& system, int dim);
/// What a bound can be told from zero: 2 ValiditySlack (the invariant box starts at D, and the
/// in-period violation at D's edge is D's slack itself). A row whose bound is within this of
/// the allowed violation is valid to this resolution, as every proof of ccert is on D.
double ValidityResolution(const JointSystem& system, int dim);

/// Analyses the e-state limits `asked` (e.g. {kPosition, +1, q_max}) of one
/// joint under `options.execution`, with the joint's rows of `set` (the rows of other joints
/// and coupled rows can only shrink the admissible set: leaving them out over-approximates).
/// Requires finite limits on every state dimension the rows or the limits read; otherwise
/// returns no bounds and the reason.
JointValidityResult AnalyseJointValidity(const constraints::ConstraintSet& set,
                                         const JointSystem& system,
                                         const std::vector<ValidityAsk>& asked,
                                         const JointValidityOptions& options);

/// The in-period motion of the quantity at (σ, u) under `execution`, sampled at `samples`
/// instants τ = 0 … 1 (for the report's plot; not a proof).
std::vector<double> InPeriodMotion(ValidityQuantity quantity, constraints::ExecutionModel execution,
                                   const std::array<double, kNumStateDims>& state, double control,
                                   double dt, int samples);

}  // namespace ccert::reachability
