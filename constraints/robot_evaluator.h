// Every control row of a case, joint rows and coupled rows together, evaluated at a point
// e-state of the whole robot: q, q̇, q̈ of every active joint and the geometry (distance d_AB
// and row J_AB of every (link, obstacle) pair) computed from q by model/; and the
// exact-execution step of the whole robot. The one evaluator of the analyzer's searches
// (reachability/) and of the online controller (controller/), so that both see the rows the
// DSL lowers in the same way. No Eigen or FCL type appears here; the scene and workspaces are
// behind a pointer.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "constraints/case_file.h"
#include "constraints/constraint_set.h"
#include "model/diagnostics.h"

namespace ccert::constraints {

/// A point e-state of the robot's joints; the geometry follows from q.
struct RobotState {
  std::vector<double> q, qd, qdd;  // per active joint [rad], [rad/s], [rad/s²]
};

/// The exact-execution step of every joint (paper's model): q' = q + u δt, q̇' = u,
/// q̈' = (u − q̇)/δt.
RobotState StepRobot(const RobotState& state, std::span<const double> u, double dt);

/// The interval [lo_j, hi_j] of u_j that the active rows on joint j alone (one non-zero
/// coefficient: F_P', F_V, F_A, …) admit, within ±`bound`; lo_j > hi_j when they conflict.
void OneJointIntervals(const ControlRows<double>& rows, double bound, std::vector<double>* lo,
                       std::vector<double>* hi);

/// True when no e-state check is violated (kFalse) in `checks`.
bool InstantSafe(const EStateValues<double>& checks);

/// How RobotEvaluator::Evaluate treats the geometry of the (link, obstacle) pairs.
enum class PairCulling {
  /// Every pair's distance and J_AB are computed (the analyzer's searches, the simulator).
  kNone,
  /// The online controller's mode: a pair whose cheap lower bound on the distance (bounding
  /// ball of each link element against the obstacle's bounding box, no GJK) exceeds the
  /// pair's CullThreshold is culled: its exact distance and J_AB are not computed, and its
  /// rows, which that bound proves implied by the other rows, are dropped (RowCulled).
  kImpliedRows,
};

/// Evaluates the case's rows and e-state checks at point e-states. One per thread (it owns
/// kinematics and geometry workspaces); Evaluate does not allocate.
///
/// Culling (PairCulling::kImpliedRows). The threshold c_k of pair k is the largest of what
/// its rows and checks need, and +∞ (never culled) when any row or check that reads its
/// geometry is not one of these built-ins (or reads a pair it does not name):
///  - F_O (eq 22), J_AB u ≤ d/δt. J_AB = n_ABᵀ J_lin(A) with |n_AB| = 1 and A on the link, so
///    J_AB u ≤ |ṗ_A| ≤ Σ_j R_j |u_j| (R_j: model::LinkLeverArms). When the case declares F_V
///    on both sides of every joint j with R_j > 0 (rows u_j ≤ q̇_max,j and u_j ≥ q̇_min,j, no
///    guard), every u those rows admit has |u_j| ≤ v_j = max(|q̇_min,j|, |q̇_max,j|), hence
///    J_AB u ≤ V_k = Σ_j R_j v_j. With c_k = V_k δt (1 + 1e-9) + 1e-12 m, d ≥ lower bound
///    > c_k gives d/δt > V_k ≥ J_AB u: the F_V rows imply the F_O row, and dropping it leaves
///    the admissible set C_A unchanged. Without F_V on such a joint, c_k = +∞.
///  - F_C (eq 35–36), active only where d ≤ d_i: c_k ≥ d_i, so a culled F_C row is one whose
///    guard is false at the exact distance (d ≥ bound > d_i), i.e. inactive anyway.
///  - f_O, d ≥ 0: c_k ≥ 0, so the check holds at the exact distance; its `value` in checks()
///    is computed from the bound, not from the distance.
/// Given an exact distance ≥ the bound, a culled step's rows admit exactly the controls the
/// unculled rows admit. For kFcl pairs the unculled rows use FCL's distance, which is not
/// guaranteed (model/geometry.h): the two agree unless FCL errs by more than the gap between
/// the bound and c_k. A culled pair's distance is never reported: distance() is NaN there;
/// DistanceLowerBound() gives the bound, ExactDistance() computes the distance on demand.
class RobotEvaluator {
 public:
  /// Builds the collision scene of `loaded` (robot links with geometry, obstacles) and maps
  /// the schema's pairs onto it. Errors of the scene (none for a case that loaded) are
  /// diagnostics. `loaded` must outlive the evaluator.
  static model::LoadResult<RobotEvaluator> Create(const Case& loaded,
                                                  PairCulling culling = PairCulling::kNone);
  ~RobotEvaluator();
  RobotEvaluator(RobotEvaluator&&) noexcept;
  RobotEvaluator& operator=(RobotEvaluator&&) noexcept;
  RobotEvaluator(const RobotEvaluator&) = delete;
  RobotEvaluator& operator=(const RobotEvaluator&) = delete;

  const Case& loaded() const;
  int num_joints() const;
  int num_pairs() const;  // the schema's pairs, in its order

  /// Computes the geometry at state.q and then every control row a(σ)·u ≤ b(σ) and every
  /// e-state check at `state`. False (rows unusable) when a distance is NaN or q is not
  /// finite. Distances are exact for analytic shape pairs and FCL's otherwise (see
  /// model/geometry.h: FCL distances are not guaranteed).
  bool Evaluate(const RobotState& state);

  const ControlRows<double>& rows() const;
  const EStateValues<double>& checks() const;
  /// Signed distance of schema pair `pair` at the last Evaluate [m]; NaN when the pair was
  /// culled (PairCulled).
  double distance(int pair) const;
  /// J_AB of `pair` at the last Evaluate: num_joints() entries [m/rad]; J_AB·q̇ is the
  /// approach speed [m/s]. Zero when the pair was culled.
  std::span<const double> jab(int pair) const;
  /// True when the last Evaluate culled `pair` (PairCulling::kImpliedRows only).
  bool PairCulled(int pair) const;
  /// A lower bound on the distance of `pair` at the last Evaluate [m]: distance() when the
  /// pair was computed, the culling bound (> CullThreshold) when it was culled. Sound given
  /// the geometry (bounding balls and boxes, no iterative solver).
  double DistanceLowerBound(int pair) const;
  /// A lower bound on the distance of `pair` at the last Evaluate [m], at least
  /// DistanceLowerBound and without GJK (model::PairDistanceLowerBound: closed forms where
  /// they exist, hull bounds elsewhere); the distance when it is known (computed, or by
  /// ExactDistance since). Remembered until the next Evaluate. Does not allocate.
  double TightLowerBound(int pair);
  /// The distance of `pair` at the last Evaluate's configuration [m]: distance() when it was
  /// computed, else computed now (exactly what PairCulling::kNone would have given; no J_AB,
  /// rows unchanged, remembered until the next Evaluate). Does not allocate.
  double ExactDistance(int pair);
  /// The culling threshold c_k of `pair` [m] (see the class comment): +∞ with kNone or when
  /// some row or check of the pair cannot be shown implied.
  double CullThreshold(int pair) const;
  /// True when control row `row` was dropped at the last Evaluate because its pair was
  /// culled (then rows().active[row] is kFalse, a = 0, b = +∞).
  bool RowCulled(int row) const;
  /// True when the distance of `pair` came from a closed form (exact up to rounding).
  bool DistanceIsAnalytic(int pair) const;
  /// "(link, obstacle)" of schema pair `pair`.
  std::string PairLabel(int pair) const;

 private:
  struct Impl;
  explicit RobotEvaluator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ccert::constraints
