// The maximal joint deceleration of ASB1 (paper Sect. 4.5.1, eq 32) as pure functions of the
// case's limits, and the lever-arm bound on the Cartesian sweep of a joint-space motion that
// makes the online obstacle check of a braking trajectory sound with a few distance queries.
// Shared by the online controller and (later) the offline ASB analysis. Depends on
// constraints/ (execution model) and model/ (robot, scene) only; Eigen is not needed here.
#pragma once

#include <span>
#include <vector>

#include "constraints/case_file.h"
#include "model/geometry.h"
#include "model/robot_model.h"

namespace ccert::controller {

/// One step of eq 32 with the deceleration magnitudes given as velocity decrements per
/// step: e_down = factor·|q̈_m|·δt applies while v > 0, e_up = factor·q̈_M·δt while v < 0
/// [rad/s] (> 0). Returns v − e_down if v ≥ e_down, v + e_up if v ≤ −e_up, else 0. Exact
/// (one subtraction).
double BrakingStep(double v, double e_down, double e_up);

/// The ASB1 trajectory of every joint from a start state (index 0) under repeated eq 32:
/// v_i = sign(v_0)·max(|v_0| − i·e, 0) (e = e_down for v_0 > 0, e_up for v_0 < 0), which equals
/// i applications of BrakingStep in exact arithmetic (in doubles to ~1e-16 relative, so the
/// online fallback sends Velocity() of the stored profile, never re-derived controls).
/// Positions follow the execution model in closed form: exact / zoh_velocity q_{i+1} = q_i +
/// v_{i+1}δt, linear_ramp q_{i+1} = q_i + (v_i + v_{i+1})δt/2. Each joint moves monotonically
/// (no reversal) and stops at index StopIndex(j) = ⌈|v_0|/e⌉, then stays.
/// Preallocated for a number of joints; Reset does not allocate.
class BrakingProfile {
 public:
  explicit BrakingProfile(int num_joints);

  /// Starts the profile at positions q0 [rad] and velocities v0 [rad/s]; e_down, e_up as in
  /// BrakingStep, per joint, > 0; dt > 0 [s]. All spans have num_joints() entries.
  void Reset(std::span<const double> q0, std::span<const double> v0, std::span<const double> e_down,
             std::span<const double> e_up, double dt,
             constraints::ExecutionModel execution) noexcept;

  int num_joints() const { return static_cast<int>(q0_.size()); }
  /// First index where joint j's velocity is 0 (0 when it starts at rest).
  int StopIndex(int j) const { return stop_[static_cast<size_t>(j)]; }
  /// max_j StopIndex(j): the number of steps to a static e-state.
  int StopIndex() const { return stop_all_; }
  /// v_i of joint j [rad/s], i ≥ 0.
  double Velocity(int j, int i) const;
  /// q_i of joint j [rad], i ≥ 0.
  double Position(int j, int i) const;
  /// q̈_i = (v_i − v_{i−1})/δt of joint j for i ≥ 1 [rad/s²].
  double Acceleration(int j, int i) const;

 private:
  std::vector<double> q0_, speed_, sign_, e_;
  std::vector<int> stop_;
  int stop_all_ = 0;
  double dt_ = 0.0;
  bool ramp_ = false;
};

/// Lever arms of link `link` of `scene` (model::LinkLeverArms, which documents the bound):
/// for each active joint j, R_j with |ṗ| ≤ Σ_j R_j |q̇_j| for every point p of the link's
/// collision geometry, over every configuration within the joint limits. The argument of
/// model::CheckMotion, with ranges from the limits.
std::vector<double> LeverArms(const model::CollisionScene& scene, int link);

/// Path length of one joint over one period from velocity v0 to v1 [rad]: exact and
/// zoh_velocity |v1|δt; linear_ramp |v0 + v1|δt/2 without reversal, and
/// (v0² + v1²)δt / (2(|v0| + |v1|)) when the velocity changes sign inside the period.
double PeriodPathLength(double v0, double v1, double dt, constraints::ExecutionModel execution);

}  // namespace ccert::controller
