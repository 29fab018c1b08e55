#include "controller/online_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "controller/braking.h"
#include "model/geometry.h"
#include "model/kinematics.h"

namespace ccert::controller {

const char* ToString(Behaviour behaviour) {
  switch (behaviour) {
    case Behaviour::kTask:
      return "task";
    case Behaviour::kAsb:
      return "asb";
    case Behaviour::kBrake:
      return "brake";
  }
  return "?";
}

const char* ToString(StepStatus status) {
  switch (status) {
    case StepStatus::kTask:
      return "task";
    case StepStatus::kAsbTriggered:
      return "asb_triggered";
    case StepStatus::kQpFailed:
      return "qp_failed";
    case StepStatus::kUnverified:
      return "unverified";
    case StepStatus::kBadState:
      return "bad_state";
  }
  return "?";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative tolerance of "q̇_dec satisfies a row" in Algorithm 2's damper test.
constexpr double kRowTolerance = 1e-9;

// Which joint e-state checks the case declares (f_P, f_V, f_A per joint and side).
struct JointChecks {
  bool q_upper = false, q_lower = false;
  bool qd_upper = false, qd_lower = false;
  bool qdd_upper = false, qdd_lower = false;
};

}  // namespace

struct OnlineController::Impl {
  Impl(const constraints::Case& c, const constraints::TaskSpec& t, ControllerOptions o,
       constraints::RobotEvaluator e, model::CollisionScene s)
      : loaded(c),
        task(t),
        options(o),
        evaluator(std::move(e)),
        scene(std::move(s)),
        kinematics(scene.robot()),
        geometry(scene),
        distances(scene),
        n(c.schema.num_joints()),
        m(c.constraints.num_rows()),
        qp(n, m, o.qp),
        hessian(n, n),
        gradient(n),
        a(m, n),
        b(m),
        x(n),
        jacobian(3, n),
        q_robot(n),
        plan(n),
        candidate1(n),
        candidate2(n) {}

  const constraints::Case& loaded;
  constraints::TaskSpec task;
  ControllerOptions options;
  constraints::RobotEvaluator evaluator;
  model::CollisionScene scene;
  model::KinematicsWorkspace kinematics;
  model::GeometryWorkspace geometry;
  model::DistanceResult distances;
  int n, m;
  QpSolver qp;
  Eigen::MatrixXd hessian;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd a;  // rows, column-major copy of the evaluator's row-major rows
  Eigen::VectorXd b;
  Eigen::VectorXd x;
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian;
  Eigen::VectorXd q_robot;
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d xdot_des = Eigen::Vector3d::Zero();

  bool asb = false, mixable = false;
  double dt = 0.0;
  constraints::ExecutionModel execution = constraints::ExecutionModel::kExact;
  double clearance = 0.0;  // e_c [m]
  std::vector<double> q_min, q_max, qd_min, qd_max, qdd_min, qdd_max;
  std::vector<JointChecks> joint_checks;
  std::vector<double> e_down1, e_up1, e_down2, e_up2, e_down_full, e_up_full;
  std::vector<int> scene_pair;     // scene pair of each schema pair
  std::vector<char> pair_checked;  // f_O declared for this schema pair
  std::vector<double> arms;        // pairs × joints lever arms
  std::vector<int> damper_rows;    // rows of the built-in F_C
  std::vector<char> row_off;       // per row: left out of this step's QP
  bool any_pair_checked = false;

  // The last checked ASB1 trajectory: the next control is plan.Velocity(·, plan_next).
  BrakingProfile plan, candidate1, candidate2;
  bool has_plan = false;
  int plan_next = 1;
  std::vector<double> predicted_q, predicted_qd;
  bool has_prediction = false;

  // ASB check scratch.
  std::vector<double> prefix_length;    // path length of each joint over P_0 → P_1 [rad]
  std::vector<int> sample_index;        // path index of each sample slot
  std::vector<double> sample_distance;  // slots × pairs
  std::vector<std::pair<int, int>> stack;
  std::vector<double> sample_cull;     // per scene pair: cull threshold of the next sample [m]
  std::vector<char> bound0;            // per schema pair: slot 0 holds a lower bound only (1: the
                                       // evaluator's, 2: refined)
  std::vector<double> segment_length;  // joints: path length of the segment [rad]
  std::vector<double> scratch;         // joints
  std::vector<double> decel;           // the braking control q̇_dec
  int queries = 0;

  StepInfo info;

  double PathPosition(const constraints::RobotState& s, const BrakingProfile& p, bool prefix, int j,
                      int index) const {
    if (prefix) return index == 0 ? s.q[static_cast<size_t>(j)] : p.Position(j, index - 1);
    return p.Position(j, index);
  }
  // Path length of joint j between path indices ia < ib (monotone after P_1).
  double PathLength(const constraints::RobotState& s, const BrakingProfile& p, bool prefix, int j,
                    int ia, int ib) const {
    if (prefix && ia == 0)
      return prefix_length[static_cast<size_t>(j)] +
             std::abs(p.Position(j, ib - 1) - p.Position(j, 0));
    return std::abs(PathPosition(s, p, prefix, j, ib) - PathPosition(s, p, prefix, j, ia));
  }
  // The path length of every joint between ia and ib into segment_length, for Sweep.
  void SegmentLengths(const constraints::RobotState& s, const BrakingProfile& p, bool prefix,
                      int ia, int ib) {
    for (int j = 0; j < n; ++j)
      segment_length[static_cast<size_t>(j)] = PathLength(s, p, prefix, j, ia, ib);
  }
  // Δ_pair of the segment whose SegmentLengths were taken last.
  double Sweep(int pair) const {
    double sweep = 0.0;
    const double* r = arms.data() + static_cast<size_t>(pair) * static_cast<size_t>(n);
    for (int j = 0; j < n; ++j) {
      if (r[j] == 0.0) continue;
      sweep += r[j] * segment_length[static_cast<size_t>(j)];
    }
    return sweep * (1.0 + 1e-9) + 1e-12;
  }

  // Slot 0 of pair k, holding a lower bound only, gets a better value: first the evaluator's
  // tight bound (closed forms and hull bounds, no GJK) when it is > 0 and improves on the
  // stored one, else the exact distance at the current state (then bound0 is cleared).
  void Refine0(int k) {
    const size_t kk = static_cast<size_t>(k);
    if (bound0[kk] == 1) {
      bound0[kk] = 2;
      const double tight = evaluator.TightLowerBound(k);
      if (tight > 0.0 && tight > sample_distance[kk]) {
        sample_distance[kk] = tight;
        return;
      }
    }
    sample_distance[kk] = evaluator.ExactDistance(k);
    bound0[kk] = 0;
  }
  void SetSampleCull(int k, double cull) {
    if (!options.cull_far_pairs) return;  // every sample exact
    sample_cull[static_cast<size_t>(scene_pair[static_cast<size_t>(k)])] = cull;
  }

  // Distances of every schema pair at path index `index` into sample slot `slot`, pairs culled
  // at their sample_cull threshold (a lower bound above it is stored instead); false when a
  // distance is NaN or one below e_c.
  bool SampleDistances(const constraints::RobotState& s, const BrakingProfile& p, bool prefix,
                       int index, int slot) {
    for (int j = 0; j < n; ++j) q_robot[j] = PathPosition(s, p, prefix, j, index);
    model::ComputeLinkPoses(scene.robot(), q_robot, &kinematics);
    model::ComputeDistancesCulledPerPair(scene, kinematics, sample_cull, &geometry, &distances);
    ++queries;
    sample_index[static_cast<size_t>(slot)] = index;
    const int pairs = static_cast<int>(scene_pair.size());
    for (int k = 0; k < pairs; ++k) {
      const double d =
          distances.pairs[static_cast<size_t>(scene_pair[static_cast<size_t>(k)])].distance;
      sample_distance[static_cast<size_t>(slot * pairs + k)] = d;
      if (!pair_checked[static_cast<size_t>(k)]) continue;
      if (!(d >= clearance)) return false;  // NaN too
    }
    return true;
  }

  // The ASB check of one trajectory: path P_0 = s, then (prefix) P_1 = profile index 0, … or
  // (no prefix) P_0 = profile index 0, …; until the profile is static. See the class comment.
  bool CheckTrajectory(const constraints::RobotState& s, std::span<const double> u,
                       const BrakingProfile& p, bool prefix) {
    const int stop = p.StopIndex();
    const int last = prefix ? stop + 1 : stop;
    const double tol = options.joint_tolerance;
    // Joint checks: the state after u (prefix) or the current one, and the static end; every
    // joint is monotone in between, braking only lowers |q̇| and decelerates with at most
    // factor·|q̈| (factor ≤ 1).
    for (int j = 0; j < n; ++j) {
      const size_t k = static_cast<size_t>(j);
      const JointChecks& c = joint_checks[k];
      const double v = prefix ? u[k] : s.qd[k];
      const double acc = prefix ? (u[k] - s.qd[k]) / dt : s.qdd[k];
      for (int index : {prefix ? 1 : 0, last}) {
        const double q = PathPosition(s, p, prefix, j, index);
        if ((c.q_upper && q > q_max[k] + tol) || (c.q_lower && q < q_min[k] - tol)) return false;
      }
      if ((c.qd_upper && v > qd_max[k] + tol) || (c.qd_lower && v < qd_min[k] - tol)) return false;
      if ((c.qdd_upper && acc > qdd_max[k] + tol) || (c.qdd_lower && acc < qdd_min[k] - tol))
        return false;
    }
    if (!any_pair_checked) return true;
    const int pairs = static_cast<int>(scene_pair.size());
    // Slot 0: the current state, from the rows' evaluation. A pair the evaluator culled has
    // only a lower bound > 0 there (bound0). Every test below is monotone in a slot-0 value
    // (d ≥ e_c, d − Δ ≥ e_c, (d + d_b − Δ)/2 ≥ e_c), so a test a bound passes, the distance
    // passes too; where the bound fails, it is refined (Refine0: a tighter bound > 0, then the
    // exact distance, ExactDistance, the value an unculled evaluation has) and the test taken
    // again. Every decision is hence the one the exact distances give.
    sample_index[0] = 0;
    for (int k = 0; k < pairs; ++k) {
      const size_t kk = static_cast<size_t>(k);
      sample_distance[kk] = evaluator.DistanceLowerBound(k);
      bound0[kk] = evaluator.PairCulled(k) ? 1 : 0;
      if (!pair_checked[kk]) continue;
      while (bound0[kk] && !(sample_distance[kk] >= clearance)) Refine0(k);
      if (!(sample_distance[kk] >= clearance)) return false;
    }
    if (last == 0) return true;  // static: nothing moves
    // d(s) ≥ d_0 − Δ(0, s) ≥ d_0 − Δ(0, last): a pair that clears e_c by the whole sweep from
    // the current state alone needs no sample; when every pair does, none is taken.
    bool all_clear = true;
    SegmentLengths(s, p, prefix, 0, last);
    for (int k = 0; k < pairs; ++k) {
      const size_t kk = static_cast<size_t>(k);
      if (!pair_checked[kk]) continue;
      const double sweep = Sweep(k);
      SetSampleCull(k, clearance + sweep);
      while (bound0[kk] && !(sample_distance[kk] - sweep >= clearance)) Refine0(k);
      all_clear = all_clear && sample_distance[kk] - sweep >= clearance;
    }
    if (all_clear) return true;
    int slots = 1;
    if (queries >= options.max_distance_queries) return false;
    // Pair k culled at the end (bound > e_c + Δ_k(0, last)) passes every segment test that
    // involves that sample, since every stored value is ≥ e_c and each segment's Δ_k is at
    // most Δ_k(0, last): it needs no exact distance there.
    if (!SampleDistances(s, p, prefix, last, slots)) return false;
    ++slots;
    stack.clear();
    stack.emplace_back(0, 1);
    while (!stack.empty()) {
      const auto [sa, sb] = stack.back();
      stack.pop_back();
      const int ia = sample_index[static_cast<size_t>(sa)];
      const int ib = sample_index[static_cast<size_t>(sb)];
      bool ok = true;
      SegmentLengths(s, p, prefix, ia, ib);
      for (int k = 0; k < pairs; ++k) {
        const size_t kk = static_cast<size_t>(k);
        if (!pair_checked[kk]) continue;
        const double db = sample_distance[static_cast<size_t>(sb * pairs + k)];
        const double sweep = Sweep(k);
        SetSampleCull(k, clearance + sweep);
        const double* da = &sample_distance[static_cast<size_t>(sa * pairs + k)];
        while (sa == 0 && bound0[kk] && !((*da + db - sweep) / 2.0 >= clearance)) Refine0(k);
        ok = ok && (*da + db - sweep) / 2.0 >= clearance;
      }
      if (ok) continue;
      if (ib - ia <= 1 || queries >= options.max_distance_queries ||
          slots >= static_cast<int>(sample_index.size()))
        return false;
      const int mid = ia + (ib - ia) / 2;
      // Pair k culled at the midpoint is farther than e_c + Δ_k(ia, ib) ≥ e_c + the sweep of
      // either half (a proved lower bound), so both halves pass for it: only the near pairs
      // are computed.
      if (!SampleDistances(s, p, prefix, mid, slots)) return false;
      stack.emplace_back(slots, sb);
      stack.emplace_back(sa, slots);
      ++slots;
    }
    return true;
  }

  void SelectDesiredVelocity(double t) {
    const std::vector<constraints::TaskSegment>& segments = task.segments;
    size_t i = 0;
    while (i + 1 < segments.size() && t >= segments[i].until) ++i;
    const constraints::TaskSegment& seg = segments[i];
    if (seg.kind == constraints::TaskSegmentKind::kVelocity) {
      xdot_des = seg.velocity;
    } else {
      xdot_des = seg.gain * (seg.target - point_world);
      const double speed = xdot_des.norm();
      if (speed > seg.max_speed) xdot_des *= seg.max_speed / speed;
    }
  }

  void Brake(const constraints::RobotState& s, std::span<double> u, bool full) {
    for (int j = 0; j < n; ++j) {
      const size_t k = static_cast<size_t>(j);
      u[k] = full ? BrakingStep(s.qd[k], e_down_full[k], e_up_full[k])
                  : BrakingStep(s.qd[k], e_down1[k], e_up1[k]);
    }
  }

  void Predict(const constraints::RobotState& s, std::span<const double> u) {
    for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
      predicted_q[k] = execution == constraints::ExecutionModel::kLinearRamp
                           ? s.q[k] + (s.qd[k] + u[k]) / 2.0 * dt
                           : s.q[k] + u[k] * dt;
      predicted_qd[k] = u[k];
    }
    has_prediction = true;
  }

  bool StateIsPredicted(const constraints::RobotState& s) const {
    if (!has_prediction) return false;
    for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
      if (std::abs(s.q[k] - predicted_q[k]) > 1e-9 * (1.0 + std::abs(s.q[k]))) return false;
      if (std::abs(s.qd[k] - predicted_qd[k]) > 1e-9 * (1.0 + std::abs(s.qd[k]))) return false;
    }
    return true;
  }

  StepStatus Step(double t, const constraints::RobotState& s, std::span<double> u);
};

StepStatus OnlineController::Impl::Step(double t, const constraints::RobotState& s,
                                        std::span<double> u) {
  info = StepInfo{};
  queries = 0;
  const bool predicted = StateIsPredicted(s);
  has_prediction = false;
  if (!evaluator.Evaluate(s)) {
    has_plan = false;
    Brake(s, u, !asb);
    for (int j = 0; j < n; ++j)
      if (!std::isfinite(u[static_cast<size_t>(j)])) u[static_cast<size_t>(j)] = 0.0;
    info.status = StepStatus::kBadState;
    info.sent = Behaviour::kBrake;
    return info.status;
  }
  // A checked ASB trajectory from this state: the stored plan if the state is the one
  // predicted, else braking from here, checked now.
  if (asb && !(has_plan && predicted)) {
    candidate1.Reset(s.q, s.qd, e_down1, e_up1, dt, execution);
    has_plan = CheckTrajectory(s, {}, candidate1, /*prefix=*/false);
    if (has_plan) {
      std::swap(plan, candidate1);
      plan_next = 1;
    }
  }

  // Task: point, Jacobian, desired velocity, objective.
  for (int j = 0; j < n; ++j) q_robot[j] = s.q[static_cast<size_t>(j)];
  model::ComputeLinkPoses(scene.robot(), q_robot, &kinematics);
  point_world = model::LinkPose(kinematics, task.link_index) * task.point;
  model::LinearPointJacobian(scene.robot(), kinematics, task.link_index, point_world, jacobian);
  SelectDesiredVelocity(t);
  TaskObjective(jacobian, xdot_des, task.regularisation, hessian, gradient);

  // Rows, with Algorithm 2's damper switching.
  const constraints::ControlRows<double>& rows = evaluator.rows();
  std::fill(row_off.begin(), row_off.end(), 0);
  if (mixable && !damper_rows.empty() &&
      options.damper_switching != DamperSwitching::kWhenInfeasible) {
    for (int j = 0; j < n; ++j) {
      const size_t k = static_cast<size_t>(j);
      decel[k] =
          has_plan ? plan.Velocity(j, plan_next) : BrakingStep(s.qd[k], e_down1[k], e_up1[k]);
    }
    bool all_hold = true;
    for (int r = 0; r < m; ++r) {
      if (rows.active[static_cast<size_t>(r)] == constraints::Truth::kFalse) continue;
      double lhs = 0.0;
      for (int j = 0; j < n; ++j)
        lhs += rows.a[static_cast<size_t>(r * n + j)] * decel[static_cast<size_t>(j)];
      const double rhs = rows.b[static_cast<size_t>(r)];
      const bool holds = lhs <= rhs + kRowTolerance * std::max(1.0, std::abs(rhs));
      if (holds) continue;
      all_hold = false;
      if (options.damper_switching == DamperSwitching::kPerRow) row_off[static_cast<size_t>(r)] = 2;
    }
    for (int r : damper_rows) {
      const bool off = options.damper_switching == DamperSwitching::kAllRows
                           ? !all_hold
                           : row_off[static_cast<size_t>(r)] == 2;
      row_off[static_cast<size_t>(r)] = off ? 1 : 0;
      if (off && rows.active[static_cast<size_t>(r)] != constraints::Truth::kFalse)
        info.damper_off = true;
    }
  }
  for (int r = 0; r < m; ++r) {
    const size_t rr = static_cast<size_t>(r);
    if (rows.active[rr] == constraints::Truth::kFalse || row_off[rr] == 1) {
      a.row(r).setZero();
      b[r] = kInf;
      continue;
    }
    for (int j = 0; j < n; ++j)
      a(r, j) = rows.a[rr * static_cast<size_t>(n) + static_cast<size_t>(j)];
    b[r] = rows.b[rr];
  }
  info.qp = qp.Solve(hessian, gradient, a, b, x);
  if (mixable && options.damper_switching == DamperSwitching::kWhenInfeasible &&
      info.qp == QpStatus::kInfeasible) {
    for (int r : damper_rows) {
      if (rows.active[static_cast<size_t>(r)] == constraints::Truth::kFalse) continue;
      a.row(r).setZero();
      b[r] = kInf;
      info.damper_off = true;
    }
    if (info.damper_off) info.qp = qp.Solve(hessian, gradient, a, b, x);
  }
  const bool optimal = info.qp == QpStatus::kOptimal;

  if (!asb) {
    if (optimal) {
      for (int j = 0; j < n; ++j) u[static_cast<size_t>(j)] = x[j];
      info.status = StepStatus::kTask;
      info.sent = Behaviour::kTask;
    } else {
      Brake(s, u, /*full=*/true);
      info.status = StepStatus::kQpFailed;
      info.sent = Behaviour::kBrake;
    }
    Predict(s, u);
    return info.status;
  }

  if (optimal) {
    for (int j = 0; j < n; ++j) {
      const size_t k = static_cast<size_t>(j);
      scratch[k] = x[j];
      prefix_length[k] = PeriodPathLength(s.qd[k], x[j], dt, execution);
      q_robot[j] = execution == constraints::ExecutionModel::kLinearRamp
                       ? s.q[k] + (s.qd[k] + x[j]) / 2.0 * dt
                       : s.q[k] + x[j] * dt;
    }
    std::span<const double> q1(q_robot.data(), static_cast<size_t>(n));
    // q_robot is overwritten by the samples: copy P_1 into the profile first.
    candidate1.Reset(q1, scratch, e_down1, e_up1, dt, execution);
    if (mixable) candidate2.Reset(q1, scratch, e_down2, e_up2, dt, execution);
    info.asb_stop_steps = candidate1.StopIndex();
    info.asb1_safe = CheckTrajectory(s, scratch, candidate1, /*prefix=*/true);
    if (mixable && info.asb1_safe)
      info.asb2_safe = CheckTrajectory(s, scratch, candidate2, /*prefix=*/true);
    if (info.asb1_safe && (!mixable || info.asb2_safe)) {
      for (int j = 0; j < n; ++j) u[static_cast<size_t>(j)] = scratch[static_cast<size_t>(j)];
      std::swap(plan, candidate1);
      has_plan = true;
      plan_next = 1;
      info.status = StepStatus::kTask;
      info.sent = Behaviour::kTask;
      info.distance_queries = queries;
      Predict(s, u);
      return info.status;
    }
  }
  info.distance_queries = queries;
  if (has_plan) {
    for (int j = 0; j < n; ++j) u[static_cast<size_t>(j)] = plan.Velocity(j, plan_next);
    ++plan_next;
    info.status = optimal ? StepStatus::kAsbTriggered : StepStatus::kQpFailed;
    info.sent = Behaviour::kAsb;
  } else {
    Brake(s, u, /*full=*/false);
    info.status = StepStatus::kUnverified;
    info.sent = Behaviour::kBrake;
  }
  Predict(s, u);
  return info.status;
}

OnlineController::OnlineController(const constraints::Case& loaded,
                                   const constraints::TaskSpec& task, ControllerOptions options) {
  model::LoadResult<constraints::RobotEvaluator> evaluator = constraints::RobotEvaluator::Create(
      loaded, options.cull_far_pairs ? constraints::PairCulling::kImpliedRows
                                     : constraints::PairCulling::kNone);
  if (!evaluator.ok())
    throw std::runtime_error("OnlineController: " + evaluator.diagnostics.Format());
  std::vector<model::Obstacle> obstacles;
  for (const model::CollisionElement& e : loaded.obstacles) obstacles.push_back({e.name, e});
  model::LoadResult<model::CollisionScene> scene =
      model::CollisionScene::Create(loaded.robot, std::move(obstacles));
  if (!scene.ok()) throw std::runtime_error("OnlineController: " + scene.diagnostics.Format());

  constraints::TaskSpec resolved = task;
  if (resolved.link_index < 0) resolved.link_index = loaded.robot.FindLink(resolved.link);
  if (resolved.link_index < 0 ||
      resolved.link_index >= static_cast<int>(loaded.robot.links().size()))
    throw std::invalid_argument("OnlineController: unknown task link '" + task.link + "'");
  if (resolved.segments.empty())
    throw std::invalid_argument("OnlineController: the task has no segment");
  if (!(resolved.regularisation > 0.0))
    throw std::invalid_argument("OnlineController: the task regularisation must be > 0");
  if (loaded.robot.num_dofs() != loaded.schema.num_joints())
    throw std::invalid_argument("OnlineController: robot and schema joints differ");

  impl_ = std::make_unique<Impl>(loaded, resolved, options, std::move(*evaluator.value),
                                 std::move(*scene.value));
  Impl& m = *impl_;
  bool moved = false;
  for (int j = 0; j < m.n; ++j) moved = moved || m.kinematics.DofMovesLink(j, resolved.link_index);
  if (!moved)
    throw std::invalid_argument("OnlineController: no active joint moves the task link '" +
                                task.link + "'");

  const constraints::EStateSchema& schema = loaded.schema;
  const size_t n = static_cast<size_t>(m.n);
  m.dt = schema.dt;
  m.execution = loaded.control.execution;
  m.asb = loaded.asb.kind != constraints::AsbKind::kNone;
  m.mixable = loaded.asb.kind == constraints::AsbKind::kMixable;
  m.clearance = loaded.envelopes.cartesian;
  const double pf = loaded.asb.prediction_factor, alpha = loaded.asb.alpha;
  if (m.asb && !(pf > 0.0 && pf <= 1.0))
    throw std::invalid_argument("OnlineController: asb.prediction_factor must be in (0, 1]");
  if (m.mixable && !(alpha > 0.0 && alpha <= 1.0))
    throw std::invalid_argument("OnlineController: asb.alpha must be in (0, 1]");
  for (size_t j = 0; j < n; ++j) {
    const constraints::JointParameters& l = schema.joint_limits[j];
    m.q_min.push_back(l.q_min);
    m.q_max.push_back(l.q_max);
    m.qd_min.push_back(l.qd_min);
    m.qd_max.push_back(l.qd_max);
    m.qdd_min.push_back(l.qdd_min);
    m.qdd_max.push_back(l.qdd_max);
    const bool finite = std::isfinite(l.qdd_min) && std::isfinite(l.qdd_max);
    if (m.asb && !finite)
      throw std::invalid_argument("OnlineController: the ASB needs acceleration limits of joint " +
                                  schema.joint_names[j]);
    // Without limits (asb: none), the fallback brakes to rest in one step.
    const double down = finite ? -l.qdd_min * m.dt : kInf;
    const double up = finite ? l.qdd_max * m.dt : kInf;
    m.e_down_full.push_back(down);
    m.e_up_full.push_back(up);
    m.e_down1.push_back(pf * down);
    m.e_up1.push_back(pf * up);
    m.e_down2.push_back(alpha * down);
    m.e_up2.push_back(alpha * up);
  }
  m.joint_checks.assign(n, {});
  const size_t pairs = static_cast<size_t>(schema.num_pairs());
  m.pair_checked.assign(pairs, 0);
  for (const constraints::RowInfo& check : loaded.constraints.checks()) {
    const bool upper = check.side == constraints::RowSide::kUpper;
    if (check.joint >= 0 &&
        (check.builtin == "f_P" || check.builtin == "f_V" || check.builtin == "f_A")) {
      JointChecks& c = m.joint_checks[static_cast<size_t>(check.joint)];
      if (check.builtin == "f_P") (upper ? c.q_upper : c.q_lower) = true;
      if (check.builtin == "f_V") (upper ? c.qd_upper : c.qd_lower) = true;
      if (check.builtin == "f_A") (upper ? c.qdd_upper : c.qdd_lower) = true;
    } else if (check.pair >= 0 && check.builtin == "f_O") {
      m.pair_checked[static_cast<size_t>(check.pair)] = 1;
      m.any_pair_checked = true;
    } else if (m.asb) {
      throw std::invalid_argument(
          "OnlineController: the ASB check supports the e-state "
          "built-ins f_P, f_V, f_A and f_O only, not '" +
          check.label + "'");
    }
  }
  // Schema pairs onto the scene's pairs, and their lever arms.
  const std::vector<model::LinkObstaclePair>& scene_pairs = m.scene.pairs();
  for (const constraints::GeometricPair& p : schema.pairs) {
    const int link = loaded.robot.FindLink(schema.link_names[static_cast<size_t>(p.link)]);
    int found = -1;
    for (size_t i = 0; i < scene_pairs.size(); ++i)
      if (scene_pairs[i].link == link && scene_pairs[i].obstacle == p.obstacle)
        found = static_cast<int>(i);
    if (found < 0) throw std::runtime_error("OnlineController: a schema pair has no geometry");
    m.scene_pair.push_back(found);
    const std::vector<double> arms = LeverArms(m.scene, link);
    m.arms.insert(m.arms.end(), arms.begin(), arms.end());
  }
  for (int r = 0; r < loaded.constraints.num_rows(); ++r)
    if (loaded.constraints.rows()[static_cast<size_t>(r)].builtin == "F_C")
      m.damper_rows.push_back(r);
  m.row_off.assign(static_cast<size_t>(m.m), 0);
  m.predicted_q.assign(n, 0.0);
  m.predicted_qd.assign(n, 0.0);
  m.prefix_length.assign(n, 0.0);
  m.scratch.assign(n, 0.0);
  m.decel.assign(n, 0.0);
  const size_t slots = static_cast<size_t>(std::max(options.max_distance_queries, 0) + 2);
  m.sample_index.assign(slots, 0);
  // Pairs without f_O are never tested along a trajectory: only their bound is sampled.
  m.sample_cull.assign(scene_pairs.size(), options.cull_far_pairs ? -kInf : kInf);
  m.bound0.assign(pairs, 0);
  m.segment_length.assign(n, 0.0);
  m.sample_distance.assign(slots * pairs, 0.0);
  m.stack.reserve(slots + 2);
}

OnlineController::~OnlineController() = default;
OnlineController::OnlineController(OnlineController&&) noexcept = default;
OnlineController& OnlineController::operator=(OnlineController&&) noexcept = default;

int OnlineController::num_joints() const { return impl_->n; }
void OnlineController::Reset() noexcept {
  impl_->has_plan = false;
  impl_->has_prediction = false;
}
StepStatus OnlineController::Step(double t, const constraints::RobotState& state,
                                  std::span<double> u) noexcept {
  return impl_->Step(t, state, u);
}
const StepInfo& OnlineController::info() const { return impl_->info; }
const constraints::RobotEvaluator& OnlineController::evaluator() const { return impl_->evaluator; }
Eigen::Vector3d OnlineController::task_point() const { return impl_->point_world; }
Eigen::Vector3d OnlineController::desired_velocity() const { return impl_->xdot_des; }

}  // namespace ccert::controller
