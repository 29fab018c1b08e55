// The reference online controller (DESIGN.md §4): per control period, the case's rows at the
// current e-state (constraints::RobotEvaluator, the analyzer's own lowering), the task QP of
// eq 2–3 (QpSolver), and the Alternative Safe Behaviours of Sect. 4.5: Algorithm 1 (ASB1,
// maximal joint deceleration) and Algorithm 2 (ASB1 + ASB2 with α, the F_C damper switched
// off when the braking control violates the rows). May depend on constraints/ and model/ only;
// no third-party type but Eigen appears here.
#pragma once

#include <memory>
#include <span>

#include "constraints/case_file.h"
#include "constraints/robot_evaluator.h"
#include "controller/qp_solver.h"

namespace ccert::controller {

/// Which control was sent in a step.
enum class Behaviour {
  kTask,   // the QP solution u (its ASB check passed, or no ASB is configured)
  kAsb,    // the next control of the last checked ASB1 trajectory (Algorithm 1/2 step 4.2)
  kBrake,  // eq 32 braking with no verified trajectory behind it (no ASB configured and the
           // QP failed, the first ASB check failed, or a bad state)
};

/// Returns "task", "asb" or "brake".
const char* ToString(Behaviour behaviour);

/// Outcome of OnlineController::Step.
enum class StepStatus {
  kTask,          // the QP solution was sent (ASB checks passed, or asb: none)
  kAsbTriggered,  // the QP was solved but an ASB check of its u failed: the ASB was sent
  kQpFailed,      // the QP was not optimal (status in StepInfo::qp): the ASB (or, with asb:
                  // none, eq 32 braking) was sent
  kUnverified,    // no checked ASB trajectory exists from this state (first step from an
                  // unsafe or moving state, or the state left the prediction): eq 32
                  // braking was sent without proof
  kBadState,      // the rows could not be evaluated (non-finite state or distance): eq 32
                  // braking was sent
};

/// Returns "task", "asb_triggered", "qp_failed", "unverified" or "bad_state".
const char* ToString(StepStatus status);

/// How Algorithm 2 switches F_C (rows of the built-in F_C) off.
enum class DamperSwitching {
  /// The paper's Algorithm 2: when the ASB1 braking control q̇_dec violates any row of the
  /// full set {F_P…, F_O, F_C}, every F_C row is left out of this step's QP.
  kAllRows,
  /// Only the F_C rows that q̇_dec violates are left out (a less conservative variant).
  kPerRow,
  /// The exact form of the test the paper approximates ("is the set with F_C compatible?"):
  /// the QP is solved with every F_C row, and solved again without them only when it is
  /// infeasible. q̇_dec is not consulted.
  kWhenInfeasible,
};

struct ControllerOptions {
  QpSettings qp;
  DamperSwitching damper_switching = DamperSwitching::kAllRows;
  /// Distance evaluations (of every pair at one configuration) one ASB check may spend on
  /// refining the swept bound before it gives up and reports the trajectory unsafe.
  int max_distance_queries = 12;
  /// Tolerance on the joint limits of the e-states checked along an ASB trajectory
  /// [rad, rad/s, rad/s²]: the QP's u satisfies F_V, F_A only up to its feasibility tolerance.
  double joint_tolerance = 1e-9;
  /// Culling of far (link, obstacle) pairs (constraints::PairCulling::kImpliedRows and the
  /// ASB samples' per-pair thresholds; see the class comment). false computes every distance
  /// exactly, in the rows and in every ASB sample: the reference the culled step equals
  /// (tests/controller/pair_culling_test.cc), several times slower among many obstacles.
  bool cull_far_pairs = true;
};

/// What one Step did, for logs and the simulator's time series.
struct StepInfo {
  StepStatus status = StepStatus::kUnverified;
  Behaviour sent = Behaviour::kBrake;
  QpStatus qp = QpStatus::kBadInput;
  bool asb1_safe = false;    // the ASB1 trajectory after the QP's u passed its check
  bool asb2_safe = false;    // the ASB2 trajectory passed (kMixable; false otherwise)
  bool damper_off = false;   // some F_C row was left out of the QP (Algorithm 2)
  int asb_stop_steps = 0;    // steps of the ASB1 trajectory after u until it is static
  int distance_queries = 0;  // distance evaluations spent by the ASB checks
};

/// The controller of one case and task. Construction validates and allocates; Step never
/// throws and never allocates in ccert code: with analytic distances only (case 08) it makes
/// no allocation at all, but FCL allocates inside the distance queries of the kFcl pairs it
/// computes (case 07, whose wheel is a cylinder: ~0.1 operator new calls per step on average
/// with the far pairs culled, ~35 without, measured by tests/controller/online_controller_test.cc),
/// which ccert cannot avoid without replacing FCL's GJK for those shape pairs.
///
/// ASB-safe e-state (the "instant-safe" test of Algorithms 1 and 2, step 3). A state of an ASB
/// trajectory is ASB-safe when every e-state check the case declares holds, where f_O is
/// strengthened to distance ≥ e_c (environment.envelopes.cartesian; the paper's Sect. 5.1.2:
/// the controller treats e_c as the obstacle's surface): f_P q_min ≤ q ≤ q_max, f_V
/// |q̇| ≤ q̇_M, f_A q̈_m ≤ q̈ ≤ q̈_M (up to ControllerOptions::joint_tolerance), f_O for every
/// schema pair, over the continuous motion (not only at the sampled instants; the joint
/// checks are at the instants, which bounds the continuous motion too since every joint is
/// monotone along the trajectory — except inside the first period under linear_ramp when u
/// reverses q̇, where the excursion is not checked against f_P). Cases with
/// other e-state checks (user expressions) and an ASB are rejected at construction.
///
/// The obstacle check of a trajectory (path P_0 = current state, P_1 = after u, P_2… the
/// braking states until static). Every joint moves monotonically along it (braking continues
/// in the direction of u; under linear_ramp the first period may reverse, counted in its path
/// length), so between two path points a, b joint j travels L_j(a, b) = |q_b − q_a| (plus the
/// reversal), and every point of link ℓ moves by at most Δ_ℓ(a, b) = Σ_j R_j(ℓ)·L_j(a, b)
/// (LeverArms; |ṗ| ≤ Σ_j R_j|q̇_j|). For any point s between a and b, Δ(a, s) + Δ(s, b) =
/// Δ(a, b), and the separation distance to a fixed obstacle can only shrink by the
/// displacement of the link's points, so d(s) ≥ max(d_a − Δ(a, s), d_b − Δ(s, b)) ≥
/// (d_a + d_b − Δ(a, b))/2 (for separated ends; a penetration in between makes the
/// separation 0, so a bound ≥ e_c ≥ 0 excludes it; tests/controller/braking_test.cc checks it
/// against dense sampling).
/// The check takes the distances at P_0 (from the rows' evaluation) and accepts the whole
/// trajectory at once when d_0 − Δ(P_0, end) ≥ e_c for every pair; otherwise it evaluates the
/// distances at the static end state, accepts a segment when d_a, d_b ≥ e_c and (d_a + d_b − Δ)/2 ≥
/// e_c for every pair, and otherwise bisects it at a braking index, up to max_distance_queries
/// evaluations (then the trajectory counts as unsafe: conservative). Pairs whose lower bound
/// exceeds e_c + Δ of the whole path are culled (their bound is a proved lower bound). Sound given
/// the distances: exact for analytic pairs, NOT guaranteed for kFcl pairs (FCL can overestimate,
/// see model/geometry.h), and Δ is inflated by 1e-9 relative + 1e-12 m against the rounding of the
/// closed-form positions.
///
/// Culling (ControllerOptions::cull_far_pairs, on by default). The rows come from a
/// RobotEvaluator in PairCulling::kImpliedRows mode: a pair whose bounding-ball lower bound
/// exceeds its threshold (F_O: the largest approach speed the F_V rows allow, Σ_j R_j q̇_M,j,
/// times δt; F_C: d_i; f_O: 0) is not computed, and its rows, implied by the F_V rows (F_O) or
/// inactive (F_C), are left out of the QP, which therefore has the same admissible set and
/// minimiser. The ASB check reads the bound of such a pair at P_0 and only when the bound fails
/// a test (every test is monotone in it) refines it: first a tighter bound without GJK
/// (RobotEvaluator::TightLowerBound), then the exact distance. Each sample culls pair
/// k at e_c + its own sweep Δ_k of the segment (a culled pair passes every test of that
/// segment's halves). So the step sends the same control with the same status as with every
/// distance computed, given distances at least the bounds (FCL's are not guaranteed); a NaN
/// that FCL would give for a culled pair is not seen.
///
/// First step. Step relies on a checked ASB from the current state. With no such trajectory
/// (the first step, or a state that is not the one the last step predicted), it checks the
/// braking trajectory from the current state itself (u = one eq-32 step); when that passes
/// the step continues as usual (the QP's u may be sent), otherwise it sends that braking
/// control with kUnverified. A static initial state that is ASB-safe always passes.
class OnlineController {
 public:
  /// Builds the controller for `loaded` (which must outlive it) and `task`. Throws
  /// std::invalid_argument on a task link that does not exist or is not moved by an active
  /// joint, an ASB with a joint without acceleration limits, factors outside (0, 1], or an
  /// ASB with e-state checks other than the built-ins f_P, f_V, f_A, f_O; std::runtime_error
  /// when the scene cannot be built.
  OnlineController(const constraints::Case& loaded, const constraints::TaskSpec& task,
                   ControllerOptions options = {});
  ~OnlineController();
  OnlineController(OnlineController&&) noexcept;
  OnlineController& operator=(OnlineController&&) noexcept;

  int num_joints() const;
  /// Forgets the checked ASB trajectory (the next Step checks braking from its state).
  void Reset() noexcept;

  /// One control period at time t [s] from `state` (q [rad], q̇ [rad/s], q̈ [rad/s²] of every
  /// active joint): writes the control u = q̇(k+1) [rad/s] to be sent (num_joints() entries).
  /// Never throws; does not allocate (see the class comment on FCL).
  StepStatus Step(double t, const constraints::RobotState& state, std::span<double> u) noexcept;

  /// Details of the last Step.
  const StepInfo& info() const;
  /// The rows' evaluator (distances, J_AB and rows at the last Step's state). With
  /// cull_far_pairs, a culled pair's distance() is NaN and its rows are dropped (see
  /// constraints::RobotEvaluator: DistanceLowerBound, ExactDistance); for every pair's
  /// distance use a separate evaluator in PairCulling::kNone mode, as the simulator does.
  const constraints::RobotEvaluator& evaluator() const;
  /// Task point position at the last Step's state and the desired velocity used [m], [m/s].
  Eigen::Vector3d task_point() const;
  Eigen::Vector3d desired_velocity() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ccert::controller
