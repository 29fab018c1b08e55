// Distances, obstacle rows, collisions and continuous collision of model/geometry.h, against
// closed-form values, finite differences and FCL.
#include "model/geometry.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <fcl/narrowphase/collision_object.h>

#include "model/internal/analytic_distance.h"
#include "model/internal/fcl_geometry.h"
#include "model/kinematics.h"
#include "model/mesh_loader.h"

namespace ccert::model {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

Shape Box(const Vector3d& size) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = size;
  return s;
}
Shape Sphere(double radius) {
  Shape s;
  s.kind = ShapeKind::kSphere;
  s.radius = radius;
  return s;
}
Shape Capsule(double radius, double length) {
  Shape s;
  s.kind = ShapeKind::kCapsule;
  s.radius = radius;
  s.length = length;
  return s;
}
Shape Cylinder(double radius, double length) {
  Shape s = Capsule(radius, length);
  s.kind = ShapeKind::kCylinder;
  return s;
}
Shape HalfSpace(const Vector3d& normal, double offset) {
  Shape s;
  s.kind = ShapeKind::kHalfSpace;
  s.normal = normal;
  s.offset = offset;
  return s;
}
Shape BoxMesh(const Vector3d& size) {
  Shape s;
  s.kind = ShapeKind::kMesh;
  s.mesh_path = std::string(CCERT_SOURCE_DIR) + "/tests/model/data/unit_box.stl";
  s.mesh_scale = size;
  return s;
}

Isometry3d At(double x, double y, double z) {
  Isometry3d pose = Isometry3d::Identity();
  pose.translation() = Vector3d(x, y, z);
  return pose;
}
Isometry3d At(double x, double y, double z, double angle, const Vector3d& axis) {
  Isometry3d pose = At(x, y, z);
  pose.linear() = AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return pose;
}

CollisionElement Element(Shape shape, Isometry3d origin = Isometry3d::Identity()) {
  CollisionElement element;
  element.shape = std::move(shape);
  element.origin = origin;
  return element;
}

Obstacle MakeObstacle(std::string name, Shape shape, Isometry3d pose) {
  return Obstacle{std::move(name), Element(std::move(shape), pose)};
}

// One link "body" on a prismatic joint along world x, its frame at `pose` when q = 0.
RobotModel SlidingBody(const Shape& shape, const Isometry3d& pose) {
  ChainSpec chain;
  chain.name = "sliding_body";
  ChainJointSpec joint;
  joint.name = "slide";
  joint.link = "body";
  joint.type = JointType::kPrismatic;
  joint.origin = pose;
  joint.axis = pose.linear().transpose() * Vector3d::UnitX();
  joint.collisions.push_back(Element(shape));
  chain.joints.push_back(joint);
  LoadResult<RobotModel> robot = RobotModel::FromChain(chain);
  EXPECT_TRUE(robot.ok()) << robot.diagnostics.Format();
  return *robot.value;
}

// A revolute joint `name` moving link `link`, without collisions yet.
ChainJointSpec Joint(const std::string& name, const std::string& link, const Isometry3d& origin,
                     const Vector3d& axis) {
  ChainJointSpec joint;
  joint.name = name;
  joint.link = link;
  joint.origin = origin;
  joint.axis = axis;
  return joint;
}

// Three revolute joints (z, y, y) with capsule links, a small arm.
RobotModel SmallArm() {
  ChainSpec chain;
  chain.name = "small_arm";
  const Isometry3d capsule_up = At(0, 0, 0.2);
  const Isometry3d capsule_along_x = At(0.2, 0, 0, kPi / 2, Vector3d::UnitY());
  ChainJointSpec j1 = Joint("j1", "l1", At(0, 0, 0.1), Vector3d::UnitZ());
  j1.collisions.push_back(Element(Capsule(0.05, 0.3), capsule_up));
  ChainJointSpec j2 = Joint("j2", "l2", At(0, 0, 0.4), Vector3d::UnitY());
  j2.collisions.push_back(Element(Capsule(0.04, 0.4), capsule_along_x));
  ChainJointSpec j3 = Joint("j3", "l3", At(0.4, 0, 0), Vector3d::UnitY());
  j3.collisions.push_back(Element(Capsule(0.03, 0.3), At(0.15, 0, 0, kPi / 2, Vector3d::UnitY())));
  j3.collisions.push_back(Element(Sphere(0.05), At(0.32, 0, 0)));
  chain.joints = {j1, j2, j3};
  LoadResult<RobotModel> robot = RobotModel::FromChain(chain);
  EXPECT_TRUE(robot.ok()) << robot.diagnostics.Format();
  return *robot.value;
}

// Distance of the single (body, obstacle) pair with the body at its q = 0 pose.
PairDistance BodyDistance(const Shape& body, const Isometry3d& body_pose, const Shape& obstacle,
                          const Isometry3d& obstacle_pose) {
  const RobotModel robot = SlidingBody(body, body_pose);
  LoadResult<CollisionScene> scene =
      CollisionScene::Create(robot, {MakeObstacle("obstacle", obstacle, obstacle_pose)});
  EXPECT_TRUE(scene.ok()) << scene.diagnostics.Format();
  KinematicsWorkspace kinematics(robot);
  ComputeLinkPoses(robot, Eigen::VectorXd::Zero(1), &kinematics);
  GeometryWorkspace workspace(*scene.value);
  DistanceResult result(*scene.value);
  ComputeDistances(*scene.value, kinematics, {}, &workspace, &result);
  EXPECT_EQ(result.pairs.size(), 1u);
  return result.pairs.at(0);
}

TEST(Distance, SphereToSphereIsCentreDistanceMinusRadii) {
  const PairDistance d =
      BodyDistance(Sphere(0.1), At(0.1, 0.2, 0.3), Sphere(0.25), At(1.1, -0.3, 0.7));
  const double expected = (Vector3d(1.0, -0.5, 0.4)).norm() - 0.35;
  EXPECT_NEAR(d.distance, expected, 1e-12);
  EXPECT_EQ(d.method, DistanceMethod::kAnalytic);
  EXPECT_NEAR((d.point_b - d.point_a).norm(), expected, 1e-12);
  EXPECT_NEAR(d.normal.dot(Vector3d(1.0, -0.5, 0.4).normalized()), 1.0, 1e-12);
}

TEST(Distance, SphereToBoxFaceAndCornerMatchClosedForm) {
  EXPECT_NEAR(BodyDistance(Sphere(0.1), At(0, 0, 0), Box({0.4, 0.4, 0.4}), At(1, 0, 0)).distance,
              0.7, 1e-12);
  // Nearest feature a corner of a box rotated by 90° about z (same box, same corner).
  const PairDistance corner = BodyDistance(Sphere(0.1), At(0, 0, 0), Box({0.2, 0.2, 0.2}),
                                           At(1, 1, 1, kPi / 2, Vector3d::UnitZ()));
  EXPECT_NEAR(corner.distance, std::sqrt(3.0) * 0.9 - 0.1, 1e-12);
  EXPECT_TRUE(corner.point_b.isApprox(Vector3d(0.9, 0.9, 0.9), 1e-12));
}

TEST(Distance, CapsuleToHalfSpaceUsesTheLowerEnd) {
  const double tilt = kPi / 6;
  const PairDistance d =
      BodyDistance(Capsule(0.05, 0.4), At(0.3, -0.2, 1.0, tilt, Vector3d::UnitY()),
                   HalfSpace({0, 0, 1}, 0.0), Isometry3d::Identity());
  EXPECT_NEAR(d.distance, 1.0 - 0.2 * std::cos(tilt) - 0.05, 1e-12);
  EXPECT_EQ(d.method, DistanceMethod::kAnalytic);
  EXPECT_TRUE(d.normal.isApprox(Vector3d(0, 0, -1), 1e-12));
  EXPECT_NEAR(d.point_b.z(), 0.0, 1e-12);
}

TEST(Distance, HalfSpaceNormalIsNormalisedWithItsOffset) {
  // 2z <= 1 is z <= 0.5.
  const PairDistance d =
      BodyDistance(Sphere(0.1), At(0, 0, 2), HalfSpace({0, 0, 2}, 1.0), Isometry3d::Identity());
  EXPECT_NEAR(d.distance, 1.4, 1e-12);
}

TEST(Distance, BoxToBoxOnAnAxisMatchesClosedForm) {
  // Rotating the body about x keeps its x faces: the gap stays 1 - 0.1 - 0.25.
  for (double angle : {0.0, 0.3, 1.0}) {
    const PairDistance d = BodyDistance(Box({0.2, 0.2, 0.2}), At(0, 0, 0, angle, Vector3d::UnitX()),
                                        Box({0.5, 1.0, 1.0}), At(1, 0, 0));
    EXPECT_NEAR(d.distance, 0.65, 1e-9) << "angle " << angle;
    EXPECT_EQ(d.method, DistanceMethod::kFcl);
    EXPECT_NEAR(d.normal.x(), 1.0, 1e-6);
  }
}

TEST(Distance, CapsuleToBoxMatchesClosedForm) {
  // Segment x = y = 0, z in [-0.2, 0.2]; the box's nearest corner edge is at x = 0.9, z = 0.4.
  const PairDistance above =
      BodyDistance(Capsule(0.05, 0.4), At(0, 0, 0), Box({0.2, 0.2, 0.2}), At(1, 0, 0.5));
  EXPECT_NEAR(above.distance, std::sqrt(0.85) - 0.05, 1e-12);
  EXPECT_EQ(above.method, DistanceMethod::kAnalytic);
  const PairDistance side =
      BodyDistance(Capsule(0.05, 0.4), At(0, 0, 0), Box({0.2, 0.2, 0.2}), At(0.5, 0, 0.1));
  EXPECT_NEAR(side.distance, 0.35, 1e-12);
  const PairDistance tilted =
      BodyDistance(Capsule(0.05, 0.4), At(0, 0, 0, kPi / 4, Vector3d::UnitY()),
                   Box({0.2, 0.2, 0.2}), At(0, 0, 1));
  // Upper end at (0.2/√2, 0, 0.2/√2); box bottom face z = 0.9 covers x <= 0.1.
  const double end = 0.2 / std::sqrt(2.0);
  EXPECT_NEAR(tilted.distance, std::hypot(end - 0.1, 0.9 - end) - 0.05, 1e-12);
}

TEST(Distance, SphereToCapsuleAndCylinderMatchClosedForm) {
  EXPECT_NEAR(BodyDistance(Sphere(0.1), At(0, 0, 0), Capsule(0.05, 1.0), At(0.5, 0, 0.3)).distance,
              0.5 - 0.15, 1e-12);
  EXPECT_NEAR(BodyDistance(Sphere(0.1), At(0, 0, 0), Capsule(0.05, 1.0), At(0.5, 0, 0.8)).distance,
              std::hypot(0.5, 0.3) - 0.15, 1e-12);
  // Cylinder rim: centre offset 0.3 radially beyond r = 0.2 and 0.4 above the top face.
  EXPECT_NEAR(BodyDistance(Sphere(0.1), At(0, 0, 0), Cylinder(0.2, 0.2), At(0.5, 0, -0.5)).distance,
              std::hypot(0.3, 0.4) - 0.1, 1e-12);
}

TEST(Distance, PenetrationGivesANegativeDistance) {
  // Sphere centre 0.2 outside the box face, radius 0.3.
  const PairDistance sphere =
      BodyDistance(Sphere(0.3), At(0, 0, 0), Box({0.4, 0.4, 0.4}), At(0.4, 0, 0));
  EXPECT_NEAR(sphere.distance, -0.1, 1e-12);
  EXPECT_TRUE(sphere.normal.isApprox(Vector3d::UnitX(), 1e-12));
  // Sphere centre inside the box, 0.05 below the top face.
  const PairDistance inside =
      BodyDistance(Sphere(0.1), At(0, 0, 0.15), Box({1, 1, 0.4}), At(0, 0, 0));
  EXPECT_NEAR(inside.distance, -0.15, 1e-12);
  EXPECT_TRUE(inside.normal.isApprox(-Vector3d::UnitZ(), 1e-12));
  const PairDistance ground = BodyDistance(Box({0.2, 0.2, 0.2}), At(0, 0, 0.05),
                                           HalfSpace({0, 0, 1}, 0), Isometry3d::Identity());
  EXPECT_NEAR(ground.distance, -0.05, 1e-12);
  // Box-box overlap of 0.05 along x: FCL (EPA), approximate magnitude, reliable sign.
  const PairDistance boxes =
      BodyDistance(Box({0.2, 0.2, 0.2}), At(0, 0, 0), Box({0.2, 0.2, 0.2}), At(0.15, 0, 0));
  EXPECT_EQ(boxes.method, DistanceMethod::kFcl);
  EXPECT_LT(boxes.distance, 0.0);
  EXPECT_NEAR(boxes.distance, -0.05, 1e-4);
  EXPECT_NEAR(boxes.normal.x(), 1.0, 1e-3);
}

TEST(Distance, BoxMeshGivesTheDistanceOfTheBox) {
  const Vector3d size(0.2, 0.3, 0.4);
  for (const Isometry3d& pose : {At(0, 0, 0), At(0.1, 0.05, -0.1, 0.4, Vector3d(1, 2, 3))}) {
    const struct {
      Shape shape;
      Isometry3d where;
    } obstacles[] = {{Box({0.5, 1.0, 1.0}), At(1, 0, 0)},
                     {Sphere(0.1), At(0.3, 0.9, 0.2)},
                     {Capsule(0.05, 0.5), At(-0.6, 0.2, 0.1, 0.7, Vector3d::UnitX())},
                     {HalfSpace({0, 0, 1}, 0), At(0, 0, -1)}};
    for (const auto& obstacle : obstacles) {
      const PairDistance mesh = BodyDistance(BoxMesh(size), pose, obstacle.shape, obstacle.where);
      const PairDistance box = BodyDistance(Box(size), pose, obstacle.shape, obstacle.where);
      EXPECT_NEAR(mesh.distance, box.distance, 1e-6)
          << "obstacle kind " << static_cast<int>(obstacle.shape.kind);
      EXPECT_GT(mesh.distance, 0.0);
    }
  }
}

TEST(Distance, ClosedFormsAgreeWithFclOnRandomPoses) {
  std::mt19937 random(20240611);
  std::uniform_real_distribution<double> coordinate(-0.6, 0.6);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  auto random_pose = [&]() {
    return At(coordinate(random), coordinate(random), coordinate(random), angle(random),
              Vector3d(coordinate(random), coordinate(random), coordinate(random) + 1e-3));
  };
  const Shape shapes[] = {Sphere(0.1), Capsule(0.05, 0.4), Box({0.3, 0.2, 0.1}),
                          Cylinder(0.1, 0.3)};
  int compared = 0;
  for (const Shape& a : shapes) {
    for (const Shape& b : shapes) {
      if (!internal::HasAnalyticDistance(a.kind, b.kind)) continue;
      auto geometry_a = internal::MakeFclGeometry(a);
      auto geometry_b = internal::MakeFclGeometry(b);
      for (int trial = 0; trial < 100; ++trial) {
        const Isometry3d pa = random_pose();
        const Isometry3d pb = random_pose();
        internal::RawDistance exact, fcl_distance;
        if (!internal::AnalyticDistance(a, pa, b, pb, &exact)) continue;
        if (exact.distance < 0.01) continue;  // compare separated poses only
        const fcl::CollisionObjectd oa(geometry_a, fcl::Transform3d(pa.matrix()));
        const fcl::CollisionObjectd ob(geometry_b, fcl::Transform3d(pb.matrix()));
        ASSERT_TRUE(internal::FclDistance(oa, ob, /*proved_apart=*/false, &fcl_distance));
        ++compared;
        EXPECT_NEAR(exact.distance, fcl_distance.distance, 1e-6)
            << "kinds " << static_cast<int>(a.kind) << ", " << static_cast<int>(b.kind);
        EXPECT_NEAR((exact.b - exact.a).norm(), exact.distance, 1e-12);
        EXPECT_TRUE(exact.normal.isApprox((exact.b - exact.a).normalized(), 1e-9));
      }
    }
  }
  EXPECT_GT(compared, 300);
}

// A scene of SmallArm against four obstacles of different kinds.
struct ArmScene {
  RobotModel robot = SmallArm();
  CollisionScene scene =
      *CollisionScene::Create(
           robot,
           {MakeObstacle("ball", Sphere(0.1), At(0.5, 0.4, 0.6)),
            MakeObstacle("crate", Box({0.3, 0.3, 0.2}), At(0.6, -0.5, 0.2)),
            MakeObstacle("bar", Capsule(0.03, 0.8), At(-0.4, 0, 0.5, kPi / 2, Vector3d::UnitX())),
            MakeObstacle("floor", HalfSpace({0, 0, 1}, -0.1), Isometry3d::Identity())})
           .value;
  KinematicsWorkspace kinematics{robot};
  GeometryWorkspace workspace{scene};
  DistanceResult distances{scene};

  const DistanceResult& DistancesAt(const Eigen::VectorXd& q, const DistanceRequest& request = {}) {
    ComputeLinkPoses(robot, q, &kinematics);
    ComputeDistances(scene, kinematics, request, &workspace, &distances);
    return distances;
  }
};

TEST(ObstacleRows, PredictTheRateOfChangeOfEveryDistance) {
  ArmScene arm;
  ASSERT_EQ(arm.scene.num_pairs(), 12);  // 3 links x 4 obstacles
  std::mt19937 random(7);
  std::uniform_real_distribution<double> joint(-1.5, 1.5);
  Eigen::MatrixXd rows(12, 3);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 30; ++trial) {
    const Eigen::VectorXd q = Eigen::Vector3d(joint(random), joint(random), joint(random));
    const Eigen::VectorXd qdot = Eigen::Vector3d(joint(random), joint(random), joint(random));
    const DistanceResult at_q = arm.DistancesAt(q);
    if (at_q.min_distance < 0.05) continue;  // away from contact
    ++checked;
    ComputeObstacleRows(arm.scene, arm.kinematics, at_q, &arm.workspace, rows);
    const double h = 1e-6;
    const DistanceResult plus = arm.DistancesAt(q + h * qdot);
    const DistanceResult minus = arm.DistancesAt(q - h * qdot);
    for (int i = 0; i < 12; ++i) {
      const double rate = (plus.pairs[i].distance - minus.pairs[i].distance) / (2 * h);
      // d/dt d = -J_AB q̇.
      EXPECT_NEAR(-rows.row(i).dot(qdot), rate, 1e-6) << "pair " << i << " trial " << trial;
    }
  }
  EXPECT_EQ(checked, 30);
}

TEST(ObstacleRows, RowOfASlidingSphereIsItsApproachDirection) {
  const RobotModel robot = SlidingBody(Sphere(0.1), At(0, 0, 0));
  const CollisionScene scene =
      *CollisionScene::Create(robot, {MakeObstacle("wall", Box({0.1, 1, 1}), At(1, 0.2, 0))}).value;
  KinematicsWorkspace kinematics(robot);
  ComputeLinkPoses(robot, Eigen::VectorXd::Constant(1, 0.3), &kinematics);
  GeometryWorkspace workspace(scene);
  DistanceResult distances(scene);
  ComputeDistances(scene, kinematics, {}, &workspace, &distances);
  EXPECT_NEAR(distances.pairs[0].distance, 1 - 0.05 - 0.3 - 0.1, 1e-12);
  Eigen::MatrixXd rows(1, 1);
  ComputeObstacleRows(scene, kinematics, distances, &workspace, rows);
  EXPECT_NEAR(rows(0, 0), 1.0, 1e-12);  // moving towards the wall at 1 m/s approaches at 1 m/s
}

TEST(Culling, ReportsFarPairsAsLowerBoundsOnly) {
  ArmScene arm;
  const Eigen::VectorXd q = Eigen::Vector3d(0.3, -0.4, 0.8);
  const DistanceResult exact = arm.DistancesAt(q);
  std::vector<PairDistance> all = exact.pairs;
  const DistanceResult culled = arm.DistancesAt(q, DistanceRequest{0.2});
  int culled_count = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    if (culled.pairs[i].method == DistanceMethod::kCulled) {
      ++culled_count;
      EXPECT_GT(culled.pairs[i].distance, 0.2);
      EXPECT_LE(culled.pairs[i].distance, all[i].distance);
    } else {
      EXPECT_EQ(culled.pairs[i].distance, all[i].distance);
    }
    if (all[i].distance <= 0.2) {
      EXPECT_NE(culled.pairs[i].method, DistanceMethod::kCulled);
    }
  }
  EXPECT_GT(culled_count, 0);
  EXPECT_EQ(culled.min_distance, exact.min_distance);
}

TEST(Collisions, NameThePairsBelowTheMargin) {
  ArmScene arm;
  // Arm folded down onto the floor: l2 and l3 point down, at z ≈ 0.5 - 0.7 < -0.1 + r.
  ComputeLinkPoses(arm.robot, Eigen::Vector3d(0, kPi / 2, 0), &arm.kinematics);
  CollisionResult result;
  ComputeCollisions(arm.scene, arm.kinematics, {}, &arm.workspace, &result);
  EXPECT_TRUE(result.colliding);
  const int floor = arm.scene.FindObstacle("floor");
  ASSERT_EQ(floor, 3);
  ASSERT_FALSE(result.colliding_pairs.empty());
  for (int pair : result.colliding_pairs) EXPECT_EQ(arm.scene.pairs()[pair].obstacle, floor);
  ComputeLinkPoses(arm.robot, Eigen::Vector3d(0, 0, 0), &arm.kinematics);
  ComputeCollisions(arm.scene, arm.kinematics, {}, &arm.workspace, &result);
  EXPECT_FALSE(result.colliding);
  EXPECT_TRUE(result.colliding_pairs.empty());
}

// One revolute link (about z) carrying a capsule along x from 0 to 1 m, and a thin wall on
// the x axis that the link sweeps through between q = -0.5 and q = 0.5.
struct SweepScene {
  RobotModel robot;
  CollisionScene scene;
  GeometryWorkspace workspace;

  static RobotModel MakeRobot() {
    ChainSpec chain;
    chain.name = "sweeper";
    ChainJointSpec joint;
    joint.name = "j";
    joint.link = "blade";
    joint.axis = Vector3d::UnitZ();
    joint.collisions.push_back(
        Element(Capsule(0.02, 0.96), At(0.5, 0, 0, kPi / 2, Vector3d::UnitY())));
    chain.joints.push_back(joint);
    return *RobotModel::FromChain(chain).value;
  }
  SweepScene()
      : robot(MakeRobot()),
        scene(*CollisionScene::Create(robot,
                                      {MakeObstacle("wall", Box({0.5, 0.005, 0.2}), At(0.6, 0, 0))})
                   .value),
        workspace(scene) {}
};

TEST(CheckMotion, FindsACollisionThatBothEndpointsMiss) {
  SweepScene sweep;
  KinematicsWorkspace kinematics(sweep.robot);
  CollisionResult at_end;
  for (double q : {-0.5, 0.5}) {
    ComputeLinkPoses(sweep.robot, Eigen::VectorXd::Constant(1, q), &kinematics);
    ComputeCollisions(sweep.scene, kinematics, {}, &sweep.workspace, &at_end);
    EXPECT_FALSE(at_end.colliding);
  }
  MotionResult result;
  CheckMotion(sweep.scene, Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5),
              {}, &sweep.workspace, &result);
  ASSERT_EQ(result.verdict, MotionVerdict::kColliding) << result.reason;
  EXPECT_LT(result.contact_distance, 0.0);
  EXPECT_LE(result.free_until, result.contact_time);
  // First contact: the capsule surface (radius 0.02) reaches the wall's near lower edge
  // (x = 0.35, y = -0.0025) when 0.35·sin(|q| - atan(0.0025 / 0.35)) = 0.02; s = q + 0.5.
  const double q_contact = -(std::asin(0.02 / std::hypot(0.35, 0.0025)) + std::atan2(0.0025, 0.35));
  const double s_contact = q_contact + 0.5;
  EXPECT_LE(result.free_until, s_contact);
  EXPECT_GE(result.contact_time, s_contact);
  EXPECT_LT(result.contact_time - result.free_until, 1e-4);
  // The reported configuration really collides.
  ComputeLinkPoses(sweep.robot, result.contact_configuration, &kinematics);
  ComputeCollisions(sweep.scene, kinematics, {}, &sweep.workspace, &at_end);
  EXPECT_TRUE(at_end.colliding);
}

TEST(CheckMotion, ProvesAClearlyFreeMotionFree) {
  SweepScene sweep;
  MotionResult result;
  CheckMotion(sweep.scene, Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 2.5), {},
              &sweep.workspace, &result);
  EXPECT_EQ(result.verdict, MotionVerdict::kCollisionFree) << result.reason;
  EXPECT_EQ(result.free_until, 1.0);
  EXPECT_GT(result.distance_evaluations, 1);
}

TEST(CheckMotion, ProvesAnArmMotionFreeOrFindsItsCollision) {
  ArmScene arm;
  MotionResult result;
  CheckMotion(arm.scene, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, -0.3, 0.5), {},
              &arm.workspace, &result);
  EXPECT_EQ(result.verdict, MotionVerdict::kCollisionFree) << result.reason;
  // Folding down hits the floor.
  CheckMotion(arm.scene, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, kPi / 2, 0), {},
              &arm.workspace, &result);
  ASSERT_EQ(result.verdict, MotionVerdict::kColliding);
  EXPECT_EQ(arm.scene.pairs()[result.pair].obstacle, arm.scene.FindObstacle("floor"));
  EXPECT_GT(result.contact_time, 0.0);
}

TEST(CollisionScene, ReportsEveryBadShapeAndName) {
  ChainSpec chain;
  chain.name = "bad";
  ChainJointSpec joint;
  joint.name = "j";
  joint.link = "l";
  joint.collisions.push_back(Element(HalfSpace({0, 0, 1}, 0)));
  joint.collisions.back().where = {"robot.urdf", 4, 5};
  chain.joints.push_back(joint);
  LoadResult<RobotModel> robot = RobotModel::FromChain(chain);
  ASSERT_TRUE(robot.ok()) << robot.diagnostics.Format();
  std::vector<Obstacle> obstacles = {
      MakeObstacle("flat", Box({1, 0, 1}), At(0, 0, 0)),
      MakeObstacle("tilted", HalfSpace({0, 0, 0}, 1), At(0, 0, 0)),
      MakeObstacle("flat", Sphere(-1), At(0, 0, 0)),
      MakeObstacle("ghost", Shape{}, At(0, 0, 0)),
  };
  obstacles[3].element.shape.kind = ShapeKind::kMesh;
  obstacles[3].element.shape.mesh_path = "no/such/mesh.stl";
  for (size_t i = 0; i < obstacles.size(); ++i)
    obstacles[i].element.where = {"case.yaml", static_cast<int>(10 + i), 3};
  const LoadResult<CollisionScene> scene =
      CollisionScene::Create(*robot.value, obstacles, SceneOptions{{{"l", "nothing"}}});
  EXPECT_FALSE(scene.ok());
  EXPECT_EQ(scene.diagnostics.Format(),
            "robot.urdf:4:5: error: collision #0 of link 'l': a half_space cannot be robot "
            "geometry (only obstacles may be unbounded)\n"
            "case.yaml:10:3: error: obstacle 'flat': box size must be finite and > 0 in every "
            "axis, got (1, 0, 1)\n"
            "case.yaml:11:3: error: obstacle 'tilted': half_space normal must be finite and "
            "non-zero, got (0, 0, 0)\n"
            "case.yaml:12:3: error: duplicate obstacle name 'flat'\n"
            "case.yaml:12:3: error: obstacle 'flat': sphere radius must be finite and > 0, got "
            "-1\n"
            "case.yaml:13:3: error: cannot open mesh file 'no/such/mesh.stl': no such file\n"
            "<input>: error: excluded pair names unknown obstacle 'nothing'\n");
}

TEST(CollisionScene, ExcludesNamedPairs) {
  ArmScene arm;
  const CollisionScene scene =
      *CollisionScene::Create(arm.robot, arm.scene.obstacles(), SceneOptions{{{"l1", "floor"}}})
           .value;
  EXPECT_EQ(scene.num_pairs(), 11);
  for (const LinkObstaclePair& pair : scene.pairs())
    EXPECT_FALSE(pair.link == arm.robot.FindLink("l1") &&
                 pair.obstacle == scene.FindObstacle("floor"));
  EXPECT_EQ(scene.FindObstacle("nothing"), -1);
  EXPECT_EQ(scene.collision_links(), (std::vector<int>{1, 2, 3}));
}

TEST(Distance, PairsOnLinksNoJointMovesAreExactAndConstant) {
  // A base sphere (link "base", moved by no joint) and one sliding body.
  ChainSpec chain;
  chain.name = "based";
  chain.base_collisions.push_back(Element(Sphere(0.1)));
  ChainJointSpec joint;
  joint.name = "slide";
  joint.link = "body";
  joint.type = JointType::kPrismatic;
  joint.axis = Vector3d::UnitX();
  joint.collisions.push_back(Element(Sphere(0.05)));
  chain.joints.push_back(joint);
  LoadResult<RobotModel> robot = RobotModel::FromChain(chain);
  ASSERT_TRUE(robot.ok()) << robot.diagnostics.Format();
  LoadResult<CollisionScene> scene =
      CollisionScene::Create(*robot.value, {MakeObstacle("ball", Sphere(0.2), At(0, 1.0, 0))});
  ASSERT_TRUE(scene.ok()) << scene.diagnostics.Format();
  ASSERT_EQ(scene.value->num_pairs(), 2);
  KinematicsWorkspace kinematics(*robot.value);
  GeometryWorkspace workspace(*scene.value);
  DistanceResult result(*scene.value);
  for (const double q : {0.0, 0.3, -0.7}) {
    ComputeLinkPoses(*robot.value, Eigen::VectorXd::Constant(1, q), &kinematics);
    ComputeDistances(*scene.value, kinematics, {}, &workspace, &result);
    const int base = robot.value->FindLink("base");
    for (int p = 0; p < scene.value->num_pairs(); ++p) {
      const double expected =
          scene.value->pairs()[p].link == base ? 1.0 - 0.1 - 0.2 : std::hypot(q, 1.0) - 0.05 - 0.2;
      EXPECT_NEAR(result.pairs[p].distance, expected, 1e-12) << "pair " << p << " q " << q;
    }
  }
}

}  // namespace
}  // namespace ccert::model
