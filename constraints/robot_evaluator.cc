#include "constraints/robot_evaluator.h"

#include <algorithm>
#include <cmath>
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
};

RobotEvaluator::RobotEvaluator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RobotEvaluator::~RobotEvaluator() = default;
RobotEvaluator::RobotEvaluator(RobotEvaluator&&) noexcept = default;
RobotEvaluator& RobotEvaluator::operator=(RobotEvaluator&&) noexcept = default;

model::LoadResult<RobotEvaluator> RobotEvaluator::Create(const Case& loaded) {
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
    model::ComputeDistances(m.scene, m.kinematics, model::DistanceRequest{}, &m.geometry,
                            &m.distances);
    model::ComputeObstacleRows(m.scene, m.kinematics, m.distances, &m.geometry, m.scene_rows);
    for (size_t p = 0; p < m.scene_pair.size(); ++p) {
      const int s = m.scene_pair[p];
      m.distance[p] = m.distances.pairs[static_cast<size_t>(s)].distance;
      if (std::isnan(m.distance[p])) return false;
      for (size_t j = 0; j < n; ++j)
        m.jab[p * n + j] = m.scene_rows(s, static_cast<Eigen::Index>(j));
    }
  }
  const EStateView<double> sigma{state.q, state.qd, state.qdd, m.distance, m.jab};
  LowerControlConstraints(m.loaded.constraints, sigma, &m.rows);
  EvaluateEStateConstraints(m.loaded.constraints, sigma, &m.checks);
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
