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

/// Evaluates the case's rows and e-state checks at point e-states. One per thread (it owns
/// kinematics and geometry workspaces); Evaluate does not allocate.
class RobotEvaluator {
 public:
  /// Builds the collision scene of `loaded` (robot links with geometry, obstacles) and maps
  /// the schema's pairs onto it. Errors of the scene (none for a case that loaded) are
  /// diagnostics. `loaded` must outlive the evaluator.
  static model::LoadResult<RobotEvaluator> Create(const Case& loaded);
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
  /// Signed distance of schema pair `pair` at the last Evaluate [m].
  double distance(int pair) const;
  /// J_AB of `pair` at the last Evaluate: num_joints() entries [m/rad]; J_AB·q̇ is the
  /// approach speed [m/s].
  std::span<const double> jab(int pair) const;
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
