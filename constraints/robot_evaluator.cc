#include "constraints/robot_evaluator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "model/geometry.h"
#include "model/kinematics.h"

namespace ccert::constraints {

RobotState StepRobot(const RobotState& state, std::span<const double> u, double dt) {
  RobotState next = state;
  for (size_t j = 0; j < state.q.size(); ++j) {
    next.q[j] = state.q[j] + u[j] * dt;
    next.qd[j] = u[j];
    next.qdd[j] = (u[j] - state.qd[j]) / dt;
  }
  return next;
}

void OneJointIntervals(const ControlRows<double>& rows, double bound, std::vector<double>* lo,
                       std::vector<double>* hi) {
  const size_t n = static_cast<size_t>(rows.num_joints);
  lo->assign(n, -bound);
  hi->assign(n, bound);
  for (int r = 0; r < rows.num_rows(); ++r) {
    if (rows.active[static_cast<size_t>(r)] == Truth::kFalse) continue;
    const double* a = rows.a.data() + static_cast<size_t>(r) * n;
    int joint = -1, nonzeros = 0;
    for (size_t j = 0; j < n; ++j)
      if (a[j] != 0.0) {
        ++nonzeros;
        joint = static_cast<int>(j);
      }
    if (nonzeros != 1) continue;
    const size_t k = static_cast<size_t>(joint);
    const double limit = rows.b[static_cast<size_t>(r)] / a[joint];
    if (a[joint] > 0.0) {
      (*hi)[k] = std::min((*hi)[k], limit);
    } else {
      (*lo)[k] = std::max((*lo)[k], limit);
    }
  }
}

bool InstantSafe(const EStateValues<double>& checks) {
  return std::none_of(checks.satisfied.begin(), checks.satisfied.end(),
                      [](Truth t) { return t == Truth::kFalse; });
}

struct RobotEvaluator::Impl {
  Impl(const Case& c, model::CollisionScene s)
      : loaded(c),
        scene(std::move(s)),
        kinematics(scene.robot()),
        geometry(scene),
        distances(scene),
        scene_rows(scene.num_pairs(), scene.robot().num_dofs()),
        rows(MakeControlRows<double>(c.constraints)),
        checks(MakeEStateValues<double>(c.constraints)),
        q(scene.robot().num_dofs()) {}

  const Case& loaded;
  model::CollisionScene scene;
  model::KinematicsWorkspace kinematics;
  model::GeometryWorkspace geometry;
  model::DistanceResult distances;
  Eigen::MatrixXd scene_rows;         // J_AB of every scene pair
  std::vector<int> scene_pair;        // scene pair of each schema pair
  std::vector<double> distance, jab;  // schema order; jab is pairs × joints
  ControlRows<double> rows;
  EStateValues<double> checks;
  Eigen::VectorXd q;

  // PairCulling::kImpliedRows (empty otherwise).
  bool culling = false;
  std::vector<double> threshold;        // c_k per schema pair [m]
  std::vector<double> scene_threshold;  // per scene pair: c_k, −∞ for pairs outside the schema
  // Per schema pair, at the last Evaluate [m]: the distance, or for a culled pair its bound;
  // what the lowering reads when culling (a culled pair's rows are dropped after it).
  std::vector<double> lower_bound;
  std::vector<char> culled;           // per schema pair, at the last Evaluate
  std::vector<char> row_culled;       // per row, at the last Evaluate
  std::vector<int> row_pair;          // per row: its pair when culling may drop it, else -1
  std::vector<double> late_distance;  // ExactDistance of a culled pair
  std::vector<char> computed_late;    // late_distance is set (since the last Evaluate)
  std::vector<double> tight_bound;    // TightLowerBound of a culled pair
  std::vector<char> computed_tight;   // tight_bound is set (since the last Evaluate)
  model::PairDistance scratch;        // ExactDistance's result
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The culling thresholds c_k of every schema pair (RobotEvaluator's class comment): the
// largest threshold any of its rows or checks needs, +∞ when one of them is not a built-in
// whose implication is proved there. `arms[k]` are the lever arms of pair k's link.
std::vector<double> CullThresholds(const Case& c, const std::vector<std::vector<double>>& arms,
                                   std::vector<int>* row_pair) {
  const ConstraintSet& set = c.constraints;
  const EStateSchema& schema = c.schema;
  const size_t n = static_cast<size_t>(schema.num_joints());
  const size_t pairs = static_cast<size_t>(schema.num_pairs());
  std::vector<double> threshold(pairs, -kInf);
  row_pair->assign(static_cast<size_t>(set.num_rows()), -1);
  // |u_j| ≤ v_j wherever the unguarded F_V rows of joint j (both sides) hold.
  std::vector<char> up(n, 0), down(n, 0);
  for (int r = 0; r < set.num_rows(); ++r) {
    const RowInfo& info = set.rows()[static_cast<size_t>(r)];
    if (info.builtin != "F_V" || info.joint < 0 || info.reads_geometry ||
        set.row_programs()[static_cast<size_t>(r)].guard.size > 0)
      continue;
    (info.side == RowSide::kUpper ? up : down)[static_cast<size_t>(info.joint)] = 1;
  }
  std::vector<double> speed(n, kInf);
  for (size_t j = 0; j < n; ++j) {
    const JointParameters& l = schema.joint_limits[j];
    if (up[j] && down[j]) speed[j] = std::max(std::abs(l.qd_min), std::abs(l.qd_max));
  }
  auto disable_all = [&] {
    std::fill(threshold.begin(), threshold.end(), kInf);
    std::fill(row_pair->begin(), row_pair->end(), -1);
    return threshold;
  };
  for (int r = 0; r < set.num_rows(); ++r) {
    const RowInfo& info = set.rows()[static_cast<size_t>(r)];
    if (!info.reads_geometry) continue;
    if (info.pair < 0) return disable_all();  // reads pairs it does not name
    const size_t k = static_cast<size_t>(info.pair);
    double need = kInf;
    if (info.builtin == "F_O") {
      // F_O: J_AB u ≤ d/δt is implied by the F_V rows when d > V_k δt, V_k = Σ_j R_j v_j.
      double v = 0.0;
      for (size_t j = 0; j < n; ++j)
        if (arms[k][j] != 0.0) v += arms[k][j] * speed[j];  // +∞ without F_V on joint j
      need = v * schema.dt * (1.0 + 1e-9) + 1e-12;
    } else if (info.builtin == "F_C") {
      // F_C is active only where d ≤ d_i (the built-in's own guard; built-ins take no `when`).
      const ConstraintSpec& spec = c.control_constraints[static_cast<size_t>(info.spec_index)];
      for (const auto& [name, value] : spec.params)
        if (name == "d_i") need = value;
    }
    if (!std::isfinite(need) && need > 0.0) {
      threshold[k] = kInf;
      continue;
    }
    threshold[k] = std::max(threshold[k], need);
    (*row_pair)[static_cast<size_t>(r)] = info.pair;
  }
  for (const RowInfo& info : set.checks()) {
    if (!info.reads_geometry) continue;
    if (info.pair < 0) return disable_all();
    const size_t k = static_cast<size_t>(info.pair);
    // f_O, d ≥ 0, holds wherever the bound is > 0.
    threshold[k] = info.builtin == "f_O" ? std::max(threshold[k], 0.0) : kInf;
  }
  // A bound ≤ 0 does not bound a penetration depth: cull only pairs proved apart, so that
  // DistanceLowerBound is a lower bound (pairs nothing reads get threshold 0).
  for (double& t : threshold) t = std::max(t, 0.0);
  // A pair with a +∞ threshold keeps its rows.
  for (size_t r = 0; r < row_pair->size(); ++r) {
    const int k = (*row_pair)[r];
    if (k >= 0 && threshold[static_cast<size_t>(k)] == kInf) (*row_pair)[r] = -1;
  }
  return threshold;
}

}  // namespace

RobotEvaluator::RobotEvaluator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RobotEvaluator::~RobotEvaluator() = default;
RobotEvaluator::RobotEvaluator(RobotEvaluator&&) noexcept = default;
RobotEvaluator& RobotEvaluator::operator=(RobotEvaluator&&) noexcept = default;

model::LoadResult<RobotEvaluator> RobotEvaluator::Create(const Case& loaded, PairCulling culling) {
  model::LoadResult<RobotEvaluator> out;
  std::vector<model::Obstacle> obstacles;
  for (const model::CollisionElement& e : loaded.obstacles) obstacles.push_back({e.name, e});
  model::LoadResult<model::CollisionScene> scene =
      model::CollisionScene::Create(loaded.robot, std::move(obstacles));
  out.diagnostics = scene.diagnostics;
  if (!scene.ok()) return out;
  auto impl = std::make_unique<Impl>(loaded, std::move(*scene.value));
  const EStateSchema& schema = loaded.schema;
  const std::vector<model::LinkObstaclePair>& scene_pairs = impl->scene.pairs();
  for (const GeometricPair& p : schema.pairs) {
    const int link = loaded.robot.FindLink(schema.link_names[static_cast<size_t>(p.link)]);
    int found = -1;
    for (size_t i = 0; i < scene_pairs.size(); ++i)
      if (scene_pairs[i].link == link && scene_pairs[i].obstacle == p.obstacle)
        found = static_cast<int>(i);
    if (found < 0) {
      out.diagnostics.Error({loaded.file, 0, 0},
                            "internal: the pair (" +
                                schema.link_names[static_cast<size_t>(p.link)] + ", " +
                                schema.obstacle_names[static_cast<size_t>(p.obstacle)] +
                                ") has no collision geometry in the scene");
      return out;
    }
    impl->scene_pair.push_back(found);
  }
  const size_t n = static_cast<size_t>(schema.num_joints());
  impl->distance.assign(schema.pairs.size(), 0.0);
  impl->jab.assign(schema.pairs.size() * n, 0.0);
  const size_t pairs = schema.pairs.size();
  impl->lower_bound.assign(pairs, 0.0);
  impl->culled.assign(pairs, 0);
  impl->row_culled.assign(static_cast<size_t>(loaded.constraints.num_rows()), 0);
  impl->threshold.assign(pairs, kInf);
  if (culling == PairCulling::kImpliedRows &&
      impl->scene.robot().num_dofs() == schema.num_joints()) {
    std::vector<std::vector<double>> arms;
    for (size_t p = 0; p < pairs; ++p)
      arms.push_back(model::LinkLeverArms(
          impl->scene, scene_pairs[static_cast<size_t>(impl->scene_pair[p])].link));
    impl->threshold = CullThresholds(loaded, arms, &impl->row_pair);
    impl->scene_threshold.assign(scene_pairs.size(), -kInf);
    for (size_t p = 0; p < pairs; ++p)
      impl->scene_threshold[static_cast<size_t>(impl->scene_pair[p])] = impl->threshold[p];
    impl->late_distance.assign(pairs, 0.0);
    impl->computed_late.assign(pairs, 0);
    impl->tight_bound.assign(pairs, 0.0);
    impl->computed_tight.assign(pairs, 0);
    impl->culling = true;
  }
  out.value.emplace(RobotEvaluator(std::move(impl)));
  return out;
}

const Case& RobotEvaluator::loaded() const { return impl_->loaded; }
int RobotEvaluator::num_joints() const { return impl_->loaded.schema.num_joints(); }
int RobotEvaluator::num_pairs() const { return impl_->loaded.schema.num_pairs(); }

bool RobotEvaluator::Evaluate(const RobotState& state) {
  Impl& m = *impl_;
  const size_t n = static_cast<size_t>(num_joints());
  for (size_t j = 0; j < n; ++j) {
    if (!std::isfinite(state.q[j]) || !std::isfinite(state.qd[j]) || !std::isfinite(state.qdd[j]))
      return false;
    m.q[static_cast<Eigen::Index>(j)] = state.q[j];
  }
  if (!m.scene_pair.empty()) {
    model::ComputeLinkPoses(m.scene.robot(), m.q, &m.kinematics);
    if (m.culling) {
      model::ComputeDistancesCulledPerPair(m.scene, m.kinematics, m.scene_threshold, &m.geometry,
                                           &m.distances);
    } else {
      model::ComputeDistances(m.scene, m.kinematics, model::DistanceRequest{}, &m.geometry,
                              &m.distances);
    }
    model::ComputeObstacleRows(m.scene, m.kinematics, m.distances, &m.geometry, m.scene_rows);
    for (size_t p = 0; p < m.scene_pair.size(); ++p) {
      const int s = m.scene_pair[p];
      const model::PairDistance& d = m.distances.pairs[static_cast<size_t>(s)];
      if (m.culling) {
        // Culled: d.distance is a lower bound > c_k, never reported as the distance.
        const bool culled = d.method == model::DistanceMethod::kCulled;
        m.culled[p] = culled ? 1 : 0;
        m.computed_late[p] = 0;
        m.computed_tight[p] = 0;
        m.lower_bound[p] = d.distance;
        m.distance[p] = culled ? std::numeric_limits<double>::quiet_NaN() : d.distance;
        if (!culled && std::isnan(d.distance)) return false;
      } else {
        m.distance[p] = d.distance;
        m.lower_bound[p] = d.distance;
        if (std::isnan(m.distance[p])) return false;
      }
      for (size_t j = 0; j < n; ++j)
        m.jab[p * n + j] = m.scene_rows(s, static_cast<Eigen::Index>(j));
    }
  }
  const std::vector<double>& distances = m.culling ? m.lower_bound : m.distance;
  const EStateView<double> sigma{state.q, state.qd, state.qdd, distances, m.jab};
  LowerControlConstraints(m.loaded.constraints, sigma, &m.rows);
  EvaluateEStateConstraints(m.loaded.constraints, sigma, &m.checks);
  if (m.culling) {
    // The rows of a culled pair are implied (F_O) or inactive (F_C): drop them.
    for (size_t r = 0; r < m.row_pair.size(); ++r) {
      const int k = m.row_pair[r];
      const bool drop = k >= 0 && m.culled[static_cast<size_t>(k)];
      m.row_culled[r] = drop ? 1 : 0;
      if (!drop) continue;
      m.rows.active[r] = Truth::kFalse;
      m.rows.b[r] = std::numeric_limits<double>::infinity();
      std::fill_n(m.rows.a.begin() + static_cast<std::ptrdiff_t>(r * n), n, 0.0);
    }
  }
  for (double b : m.rows.b)
    if (std::isnan(b)) return false;
  for (double a : m.rows.a)
    if (!std::isfinite(a)) return false;
  return true;
}

const ControlRows<double>& RobotEvaluator::rows() const { return impl_->rows; }
const EStateValues<double>& RobotEvaluator::checks() const { return impl_->checks; }
double RobotEvaluator::distance(int pair) const {
  return impl_->distance[static_cast<size_t>(pair)];
}
std::span<const double> RobotEvaluator::jab(int pair) const {
  const size_t n = static_cast<size_t>(num_joints());
  return std::span<const double>(impl_->jab).subspan(static_cast<size_t>(pair) * n, n);
}
bool RobotEvaluator::PairCulled(int pair) const {
  return impl_->culled[static_cast<size_t>(pair)] != 0;
}
double RobotEvaluator::DistanceLowerBound(int pair) const {
  return impl_->lower_bound[static_cast<size_t>(pair)];
}
double RobotEvaluator::ExactDistance(int pair) {
  Impl& m = *impl_;
  const size_t p = static_cast<size_t>(pair);
  if (!m.culled[p]) return m.distance[p];
  if (!m.computed_late[p]) {
    // The kinematics workspace still holds the last Evaluate's poses. The rows stay dropped
    // (their implication holds at this distance too) and distance() stays NaN.
    model::ComputePairDistance(m.scene, m.kinematics, m.scene_pair[p], &m.geometry, &m.scratch);
    m.late_distance[p] = m.scratch.distance;
    m.computed_late[p] = 1;
  }
  return m.late_distance[p];
}
double RobotEvaluator::TightLowerBound(int pair) {
  Impl& m = *impl_;
  const size_t p = static_cast<size_t>(pair);
  if (!m.culled[p]) return m.distance[p];
  if (m.computed_late[p]) return m.late_distance[p];
  if (!m.computed_tight[p]) {
    m.tight_bound[p] = std::max(
        m.lower_bound[p],
        model::PairDistanceLowerBound(m.scene, m.kinematics, m.scene_pair[p], &m.geometry));
    m.computed_tight[p] = 1;
  }
  return m.tight_bound[p];
}
double RobotEvaluator::CullThreshold(int pair) const {
  return impl_->threshold[static_cast<size_t>(pair)];
}
bool RobotEvaluator::RowCulled(int row) const {
  return impl_->row_culled[static_cast<size_t>(row)] != 0;
}
bool RobotEvaluator::DistanceIsAnalytic(int pair) const {
  const int s = impl_->scene_pair[static_cast<size_t>(pair)];
  return impl_->distances.pairs[static_cast<size_t>(s)].method == model::DistanceMethod::kAnalytic;
}
std::string RobotEvaluator::PairLabel(int pair) const {
  const EStateSchema& schema = impl_->loaded.schema;
  const GeometricPair& p = schema.pairs[static_cast<size_t>(pair)];
  return "(" + schema.link_names[static_cast<size_t>(p.link)] + ", " +
         schema.obstacle_names[static_cast<size_t>(p.obstacle)] + ")";
}

}  // namespace ccert::constraints
