// libFuzzer target for the URDF loader: arbitrary bytes (and, seeded with the bundled robots,
// mutated URDFs) go through RobotModel::FromUrdfString; a model that loads is then used as
// the analyses use it: forward kinematics and Jacobians at a few configurations and the
// distances of its collision elements to a box. Nothing may crash, hang or leak, and the
// result must be consistent: a value exactly when there is no error, a message for every
// failure. Mesh files resolve against the bundled cases/robots/ folder.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "model/diagnostics.h"
#include "model/geometry.h"
#include "model/kinematics.h"
#include "model/robot_model.h"

#ifndef CCERT_SOURCE_DIR
#define CCERT_SOURCE_DIR "."
#endif

namespace {

namespace model = ccert::model;

// Joint limits clamped to a bounded range: continuous and prismatic joints may be unbounded.
double Clamp(double v) { return std::isfinite(v) ? std::fmax(-10.0, std::fmin(10.0, v)) : 0.0; }

void UseModel(const model::RobotModel& robot) {
  const int n = robot.num_dofs();
  if (n > 64) return;  // a valid but very wide tree: keep one run short
  model::Obstacle box;
  box.name = "block";
  box.element.shape.kind = model::ShapeKind::kBox;
  box.element.shape.size = Eigen::Vector3d(0.3, 0.3, 0.3);
  box.element.origin.translation() = Eigen::Vector3d(0.0, 0.8, 0.15);
  model::LoadResult<model::CollisionScene> scene = model::CollisionScene::Create(robot, {box});
  if (!scene.ok() && !scene.diagnostics.has_errors()) std::abort();

  model::KinematicsWorkspace kinematics(robot);
  std::vector<Eigen::VectorXd> configurations(3, Eigen::VectorXd::Zero(n));
  for (int dof = 0; dof < n; ++dof) {
    configurations[1][dof] = Clamp(robot.dof_limits(dof).lower);
    configurations[2][dof] = Clamp(robot.dof_limits(dof).upper);
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, n);
  for (const Eigen::VectorXd& q : configurations) {
    model::ComputeLinkPoses(robot, q, &kinematics);
    for (int link = 0; link < kinematics.num_links(); ++link) {
      const Eigen::Vector3d point = model::LinkPose(kinematics, link).translation();
      model::PointJacobian(robot, kinematics, link, point, jacobian);
    }
    if (!scene.ok()) continue;
    model::GeometryWorkspace geometry(*scene.value);
    model::DistanceResult distances(*scene.value);
    model::ComputeDistances(*scene.value, kinematics, {}, &geometry, &distances);
    Eigen::MatrixXd rows(scene.value->num_pairs(), n);
    model::ComputeObstacleRows(*scene.value, kinematics, distances, &geometry, rows);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (std::size_t{1} << 16)) return 0;
  const std::string xml(reinterpret_cast<const char*>(data), size);
  const model::LoadResult<model::RobotModel> result =
      model::RobotModel::FromUrdfString(xml, CCERT_SOURCE_DIR "/cases/robots/fuzz.urdf");
  if (result.ok() != result.value.has_value()) std::abort();
  if (!result.ok() && !result.diagnostics.has_errors()) std::abort();
  for (const model::Diagnostic& d : result.diagnostics.items()) {
    if (d.message.empty()) std::abort();
  }
  if (!result.ok() && result.diagnostics.Format().empty()) std::abort();
  if (result.ok()) UseModel(*result.value);
  return 0;
}
