// Hot loop of the analyzer and the controller: link poses, every (link, obstacle) distance
// and every F_O row J_AB for a 6-DOF arm (cases/robots/arm_6dof.urdf) against 10 obstacles
// (4 boxes, 3 spheres, 2 capsules, a floor half-space), plus one continuous check of a 2 ms
// step. Run from a RelWithDebInfo/Release build:
//   model_benchmark --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "model/geometry.h"
#include "model/kinematics.h"
#include "model/robot_model.h"

namespace ccert::model {
namespace {

Obstacle Make(std::string name, ShapeKind kind, const Eigen::Vector3d& where, double a,
              double b = 0.0, double c = 0.0) {
  Obstacle obstacle;
  obstacle.name = std::move(name);
  Shape& shape = obstacle.element.shape;
  shape.kind = kind;
  if (kind == ShapeKind::kBox) shape.size = Eigen::Vector3d(a, b, c);
  if (kind == ShapeKind::kSphere) shape.radius = a;
  if (kind == ShapeKind::kCapsule) {
    shape.radius = a;
    shape.length = b;
  }
  obstacle.element.origin.translation() = where;
  return obstacle;
}

struct Setup {
  RobotModel robot;
  CollisionScene scene;
  std::vector<Eigen::VectorXd> configurations;

  static RobotModel LoadArm() {
    LoadResult<RobotModel> robot =
        RobotModel::FromUrdfFile(std::string(CCERT_SOURCE_DIR) + "/cases/robots/arm_6dof.urdf");
    if (!robot.ok()) {
      std::fprintf(stderr, "%s", robot.diagnostics.Format().c_str());
      std::abort();
    }
    return *robot.value;
  }
  static std::vector<Obstacle> Obstacles() {
    std::vector<Obstacle> obstacles = {
        Make("table", ShapeKind::kBox, {0.7, 0.0, 0.2}, 0.4, 0.8, 0.05),
        Make("shelf", ShapeKind::kBox, {-0.5, 0.6, 0.6}, 0.3, 0.2, 0.6),
        Make("wall", ShapeKind::kBox, {0.0, -0.9, 0.5}, 2.0, 0.05, 1.0),
        Make("crate", ShapeKind::kBox, {-0.6, -0.4, 0.15}, 0.3, 0.3, 0.3),
        Make("lamp", ShapeKind::kSphere, {0.4, 0.4, 1.1}, 0.1),
        Make("ball", ShapeKind::kSphere, {0.6, -0.4, 0.5}, 0.08),
        Make("head", ShapeKind::kSphere, {-0.3, -0.6, 1.0}, 0.12),
        Make("pole", ShapeKind::kCapsule, {0.8, 0.6, 0.5}, 0.04, 1.0),
        Make("bar", ShapeKind::kCapsule, {-0.8, 0.0, 0.8}, 0.03, 0.6),
        Make("floor", ShapeKind::kHalfSpace, {0.0, 0.0, -0.01}, 0.0),
    };
    obstacles[8].element.origin.linear() =
        Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitX()).toRotationMatrix();
    return obstacles;
  }
  static CollisionScene MakeScene(const RobotModel& robot) {
    LoadResult<CollisionScene> scene = CollisionScene::Create(robot, Obstacles());
    if (!scene.ok()) {
      std::fprintf(stderr, "%s", scene.diagnostics.Format().c_str());
      std::abort();
    }
    return *scene.value;
  }
  Setup() : robot(LoadArm()), scene(MakeScene(robot)) {
    std::mt19937 random(12345);
    std::uniform_real_distribution<double> joint(-1.0, 1.0);
    for (int i = 0; i < 64; ++i) {
      Eigen::VectorXd q(robot.num_dofs());
      for (int j = 0; j < q.size(); ++j) q(j) = joint(random);
      configurations.push_back(q);
    }
  }
};

const Setup& TheSetup() {
  static const Setup setup;
  return setup;
}

// All link poses + all distances + all J_AB rows, every pair exact (or culled beyond
// state.range(0) millimetres when non-zero).
void BM_PosesDistancesRows(benchmark::State& state) {
  const Setup& setup = TheSetup();
  KinematicsWorkspace kinematics(setup.robot);
  GeometryWorkspace workspace(setup.scene);
  DistanceResult distances(setup.scene);
  Eigen::MatrixXd rows(setup.scene.num_pairs(), setup.robot.num_dofs());
  DistanceRequest request;
  if (state.range(0) > 0) request.cull_distance = 1e-3 * static_cast<double>(state.range(0));
  size_t k = 0;
  int culled = 0;
  for (auto _ : state) {
    ComputeLinkPoses(setup.robot, setup.configurations[k++ % setup.configurations.size()],
                     &kinematics);
    ComputeDistances(setup.scene, kinematics, request, &workspace, &distances);
    ComputeObstacleRows(setup.scene, kinematics, distances, &workspace, rows);
    benchmark::DoNotOptimize(rows.data());
    for (const PairDistance& pair : distances.pairs)
      culled += pair.method == DistanceMethod::kCulled ? 1 : 0;
  }
  state.counters["pairs"] = setup.scene.num_pairs();
  state.counters["culled_per_call"] =
      static_cast<double>(culled) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PosesDistancesRows)->Arg(0)->Arg(100)->Unit(benchmark::kMicrosecond);

// Continuous check of one 2 ms step at 1.5 rad/s on every joint.
void BM_CheckMotionOneStep(benchmark::State& state) {
  const Setup& setup = TheSetup();
  GeometryWorkspace workspace(setup.scene);
  MotionResult result;
  size_t k = 0;
  int free = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q0 = setup.configurations[k++ % setup.configurations.size()];
    const Eigen::VectorXd q1 = q0.array() + 1.5 * 0.002;
    CheckMotion(setup.scene, q0, q1, {}, &workspace, &result);
    free += result.verdict == MotionVerdict::kCollisionFree ? 1 : 0;
  }
  state.counters["free_fraction"] =
      static_cast<double>(free) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CheckMotionOneStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ccert::model

BENCHMARK_MAIN();
