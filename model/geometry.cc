#include "model/geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fcl/narrowphase/collision_object.h>

#include "model/diagnostics.h"
#include "model/internal/analytic_distance.h"
#include "model/internal/fcl_geometry.h"
#include "model/mesh_loader.h"

namespace ccert::model {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using internal::RawDistance;

// One collision element of a link, validated, with its FCL geometry.
struct ElementGeometry {
  int link = -1;
  int element = -1;  // index into links()[link].collisions
  Shape shape;       // meshes loaded
  Isometry3d origin = Isometry3d::Identity();
  double shape_radius = 0.0;  // ball around the element frame origin containing the shape
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  std::vector<Shape> hulls;  // shapes containing `shape` (same frame), see HullShapes
};

struct ObstacleGeometry {
  Shape shape;  // meshes loaded, half-space normal unit
  Isometry3d pose = Isometry3d::Identity();
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  Eigen::AlignedBox3d box;                        // world bounding box (unused for half-spaces)
  Vector3d half_space_normal = Vector3d::Zero();  // world, for half-spaces
  double half_space_offset = 0.0;
  std::vector<Shape> hulls;  // shapes containing `shape` (same pose), see HullShapes
};

struct CollisionScene::Impl {
  RobotModel robot;
  std::vector<Obstacle> obstacles;
  std::vector<ElementGeometry> elements;
  std::vector<std::vector<int>> link_elements;  // per link: indices into elements
  std::vector<ObstacleGeometry> obstacle_geometry;
  std::vector<LinkObstaclePair> pairs;
  std::vector<int> collision_links;
  std::vector<double> link_radius;
  // Pairs whose link no active joint moves have a constant distance: computed exactly once
  // at Create (static_pair[i] is then true and static_distance[i] holds the result).
  std::vector<bool> static_pair;
  std::vector<PairDistance> static_distance;
};

struct GeometryWorkspace::Impl {
  std::shared_ptr<const CollisionScene::Impl> scene;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> element_objects;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacle_objects;
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian;
  KinematicsWorkspace kinematics;
  Eigen::VectorXd q;
  explicit Impl(const RobotModel& robot) : kinematics(robot) {}
};

namespace {

std::string Num(double value) { return FormatShortest(value); }

std::string Vec(const Vector3d& v) {
  return "(" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + ")";
}

bool Positive(double value) { return std::isfinite(value) && value > 0.0; }

// Validates `shape` in place (normalises half-space normals, loads meshes). `owner` names it.
bool CheckSceneShape(const std::string& owner, Shape* shape, const CollisionElement& element,
                     bool allow_half_space, Diagnostics* diagnostics) {
  const SourceLocation& at = element.where;
  const int errors_before = diagnostics->error_count();
  auto error = [&](const std::string& message) { diagnostics->Error(at, owner + ": " + message); };
  switch (shape->kind) {
    case ShapeKind::kBox:
      if (!(shape->size.array().isFinite().all() && (shape->size.array() > 0.0).all()))
        error("box size must be finite and > 0 in every axis, got " + Vec(shape->size));
      break;
    case ShapeKind::kSphere:
      if (!Positive(shape->radius))
        error("sphere radius must be finite and > 0, got " + Num(shape->radius));
      break;
    case ShapeKind::kCylinder:
      if (!Positive(shape->radius))
        error("cylinder radius must be finite and > 0, got " + Num(shape->radius));
      if (!Positive(shape->length))
        error("cylinder length must be finite and > 0, got " + Num(shape->length));
      break;
    case ShapeKind::kCapsule:
      if (!Positive(shape->radius))
        error("capsule radius must be finite and > 0, got " + Num(shape->radius));
      if (!(std::isfinite(shape->length) && shape->length >= 0.0))
        error("capsule length must be finite and >= 0, got " + Num(shape->length));
      break;
    case ShapeKind::kHalfSpace: {
      if (!allow_half_space) {
        error("a half_space cannot be robot geometry (only obstacles may be unbounded)");
        break;
      }
      const double norm = shape->normal.stableNorm();  // no overflow for huge entries
      if (!(shape->normal.allFinite() && norm > 0.0 && std::isfinite(norm))) {
        error("half_space normal must be finite and non-zero, got " + Vec(shape->normal));
      } else if (!std::isfinite(shape->offset)) {
        error("half_space offset must be finite, got " + Num(shape->offset));
      } else {
        shape->normal /= norm;
        shape->offset /= norm;
      }
      break;
    }
    case ShapeKind::kMesh: {
      if (shape->mesh_triangles.empty()) {
        if (!LoadMesh(shape, at, diagnostics)) break;
      }
      const int count = static_cast<int>(shape->mesh_vertices.size());
      for (const Eigen::Vector3i& t : shape->mesh_triangles) {
        if ((t.array() < 0).any() || (t.array() >= count).any()) {
          error("mesh '" + shape->mesh_path + "' has a triangle index out of range");
          break;
        }
      }
      for (const Vector3d& v : shape->mesh_vertices) {
        if (!v.allFinite()) {
          error("mesh '" + shape->mesh_path + "' has a non-finite vertex");
          break;
        }
      }
      break;
    }
  }
  const Isometry3d& origin = element.origin;
  if (!origin.matrix().allFinite()) {
    error("origin must be finite");
  } else if (!(origin.linear().transpose() * origin.linear())
                  .isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
             origin.linear().determinant() < 0.0) {
    error("origin rotation must be a rotation matrix");
  }
  return diagnostics->error_count() == errors_before;
}

double ShapeRadius(const Shape& shape) {
  switch (shape.kind) {
    case ShapeKind::kBox:
      return 0.5 * shape.size.norm();
    case ShapeKind::kSphere:
      return shape.radius;
    case ShapeKind::kCylinder:
      return std::hypot(shape.radius, 0.5 * shape.length);
    case ShapeKind::kCapsule:
      return shape.radius + 0.5 * shape.length;
    case ShapeKind::kHalfSpace:
      return std::numeric_limits<double>::infinity();
    case ShapeKind::kMesh: {
      double r = 0.0;
      for (const Vector3d& v : shape.mesh_vertices) r = std::max(r, v.norm());
      return r;
    }
  }
  return std::numeric_limits<double>::infinity();
}

// Shapes that contain `shape` in its own frame and have closed-form distances to more kinds:
// a cylinder (radius r, length L, axis z) lies inside the capsule of radius r around its axis
// segment of length L and inside the box 2r × 2r × L. None for the other kinds.
std::vector<Shape> HullShapes(const Shape& shape) {
  std::vector<Shape> hulls;
  if (shape.kind == ShapeKind::kCylinder) {
    Shape capsule;
    capsule.kind = ShapeKind::kCapsule;
    capsule.radius = shape.radius;
    capsule.length = shape.length;
    hulls.push_back(capsule);
    Shape box;
    box.kind = ShapeKind::kBox;
    box.size = Vector3d(2.0 * shape.radius, 2.0 * shape.radius, shape.length);
    hulls.push_back(box);
  }
  return hulls;
}

fcl::Transform3d ToFcl(const Isometry3d& pose) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = pose.linear();
  t.translation() = pose.translation();
  return t;
}

// Lower bound on the distance between the ball (centre, radius) and obstacle `o`.
double BallLowerBound(const ObstacleGeometry& o, const Vector3d& centre, double radius) {
  if (o.shape.kind == ShapeKind::kHalfSpace)
    return o.half_space_normal.dot(centre) - o.half_space_offset - radius;
  const Vector3d outside =
      (o.box.min() - centre).cwiseMax(centre - o.box.max()).cwiseMax(Vector3d::Zero());
  return outside.norm() - radius;
}

// A lower bound on the distance between element `element` at `pose` and `obstacle` whose
// pair has no closed form, from closed forms between shapes containing them (HullShapes):
// every point of the element lies in its hull and every point of the obstacle in its hull,
// so the distance between the hulls is at most theirs. The largest such bound, less 1e-10 m
// against the rounding of the closed forms; −∞ when no hull pair has a closed form.
double HullLowerBound(const ElementGeometry& element, const Isometry3d& pose,
                      const ObstacleGeometry& obstacle) {
  double bound = -std::numeric_limits<double>::infinity();
  auto try_pair = [&](const Shape& a, const Shape& b) {
    if (!internal::HasAnalyticDistance(a.kind, b.kind)) return;
    RawDistance raw;
    if (internal::AnalyticDistance(a, pose, b, obstacle.pose, &raw) && std::isfinite(raw.distance))
      bound = std::max(bound, raw.distance - 1e-10);
  };
  for (const Shape& b : obstacle.hulls) try_pair(element.shape, b);
  for (const Shape& a : element.hulls) {
    try_pair(a, obstacle.shape);
    for (const Shape& b : obstacle.hulls) try_pair(a, b);
  }
  return bound;
}

// Exact (analytic or FCL) signed distance between element `e` at `pose` and obstacle `o`.
DistanceMethod ElementDistance(const CollisionScene::Impl& scene, GeometryWorkspace::Impl* ws,
                               int e, int o, const Isometry3d& pose, bool proved_apart,
                               RawDistance* out) {
  const ElementGeometry& element = scene.elements[static_cast<size_t>(e)];
  const ObstacleGeometry& obstacle = scene.obstacle_geometry[static_cast<size_t>(o)];
  if (internal::AnalyticDistance(element.shape, pose, obstacle.shape, obstacle.pose, out))
    return DistanceMethod::kAnalytic;
  fcl::CollisionObjectd* object = ws->element_objects[static_cast<size_t>(e)].get();
  object->setTransform(ToFcl(pose));
  if (!internal::FclDistance(*object, *ws->obstacle_objects[static_cast<size_t>(o)], proved_apart,
                             out)) {
    out->distance = std::numeric_limits<double>::quiet_NaN();
    out->normal.setZero();
  }
  return DistanceMethod::kFcl;
}

// Distance of one pair with link poses from `kinematics`; culls when every element's lower
// bound exceeds `cull`. With `hull_bounds`, an element whose ball bound does not exceed
// `cull` and whose distance would take FCL gets the tighter HullLowerBound for that test (the
// exact distance computed, when it is, is the same).
void PairDistanceAt(const CollisionScene::Impl& scene, const KinematicsWorkspace& kinematics,
                    GeometryWorkspace::Impl* ws, const LinkObstaclePair& pair, double cull,
                    PairDistance* out, bool hull_bounds = false) {
  const Isometry3d& link_pose = kinematics.link_poses()[static_cast<size_t>(pair.link)];
  const std::vector<int>& elements = scene.link_elements[static_cast<size_t>(pair.link)];
  const ObstacleGeometry& obstacle = scene.obstacle_geometry[static_cast<size_t>(pair.obstacle)];
  // Lower bounds first (cheap), so elements that cannot be nearest are skipped exactly.
  constexpr int kMaxStack = 16;
  double bounds_stack[kMaxStack];
  const int n = static_cast<int>(elements.size());
  double min_bound = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const ElementGeometry& element = scene.elements[static_cast<size_t>(elements[k])];
    const Vector3d centre = link_pose * element.origin.translation();
    const double bound = BallLowerBound(obstacle, centre, element.shape_radius);
    if (k < kMaxStack) bounds_stack[k] = bound;
    double cull_bound = bound;
    if (hull_bounds && !(bound > cull) &&
        !internal::HasAnalyticDistance(element.shape.kind, obstacle.shape.kind))
      cull_bound = std::max(bound, HullLowerBound(element, link_pose * element.origin, obstacle));
    min_bound = std::min(min_bound, cull_bound);
  }
  if (min_bound > cull) {
    *out = PairDistance{};
    out->distance = min_bound;
    return;
  }
  double best = std::numeric_limits<double>::infinity();
  bool have = false;
  for (int k = 0; k < n; ++k) {
    const int e = elements[k];
    const ElementGeometry& element = scene.elements[static_cast<size_t>(e)];
    if (k < kMaxStack && have && bounds_stack[k] >= best) continue;
    RawDistance raw;
    const bool proved_apart = k < kMaxStack && bounds_stack[k] > 0.0;
    const DistanceMethod method = ElementDistance(scene, ws, e, pair.obstacle,
                                                  link_pose * element.origin, proved_apart, &raw);
    if (!have || raw.distance < best || std::isnan(raw.distance)) {
      have = true;
      best = raw.distance;
      out->distance = raw.distance;
      out->point_a = raw.a;
      out->point_b = raw.b;
      out->normal = raw.normal;
      out->link_element = element.element;
      out->method = method;
      if (std::isnan(raw.distance)) return;  // unusable: report it, do not hide it
    }
  }
}

GeometryWorkspace::Impl* CheckScene(const CollisionScene::Impl& scene,
                                    const KinematicsWorkspace& kinematics,
                                    GeometryWorkspace* workspace) {
  if (workspace == nullptr) throw std::invalid_argument("geometry workspace is null");
  if (workspace->impl().scene.get() != &scene)
    throw std::invalid_argument("geometry workspace does not belong to the scene");
  if (kinematics.num_links() != static_cast<int>(scene.robot.links().size()) ||
      kinematics.num_dofs() != scene.robot.num_dofs())
    throw std::invalid_argument("kinematics workspace does not belong to the scene's robot");
  return &workspace->impl();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// CollisionScene

LoadResult<CollisionScene> CollisionScene::Create(const RobotModel& robot,
                                                  std::vector<Obstacle> obstacles,
                                                  const SceneOptions& options) {
  LoadResult<CollisionScene> result;
  Diagnostics& diagnostics = result.diagnostics;
  auto impl = std::make_shared<Impl>(Impl{robot, {}, {}, {}, {}, {}, {}, {}, {}, {}});
  const std::vector<Link>& links = robot.links();
  impl->link_elements.resize(links.size());
  impl->link_radius.assign(links.size(), 0.0);

  for (size_t l = 0; l < links.size(); ++l) {
    const Link& link = links[l];
    for (size_t c = 0; c < link.collisions.size(); ++c) {
      const CollisionElement& element = link.collisions[c];
      ElementGeometry geometry;
      geometry.link = static_cast<int>(l);
      geometry.element = static_cast<int>(c);
      geometry.shape = element.shape;
      geometry.origin = element.origin;
      const std::string owner =
          "collision " + (element.name.empty() ? "#" + std::to_string(c) : Quoted(element.name)) +
          " of link " + Quoted(link.name);
      if (!CheckSceneShape(owner, &geometry.shape, element, /*allow_half_space=*/false,
                           &diagnostics))
        continue;
      geometry.shape_radius = ShapeRadius(geometry.shape);
      geometry.hulls = HullShapes(geometry.shape);
      impl->link_radius[l] = std::max(impl->link_radius[l],
                                      element.origin.translation().norm() + geometry.shape_radius);
      impl->link_elements[l].push_back(static_cast<int>(impl->elements.size()));
      impl->elements.push_back(std::move(geometry));
    }
  }

  for (size_t o = 0; o < obstacles.size(); ++o) {
    Obstacle& obstacle = obstacles[o];
    const std::string owner = "obstacle " + Quoted(obstacle.name);
    if (obstacle.name.empty())
      diagnostics.Error(obstacle.element.where, "obstacle #" + std::to_string(o) + " has no name");
    for (size_t p = 0; p < o; ++p) {
      if (!obstacle.name.empty() && obstacles[p].name == obstacle.name) {
        diagnostics.Error(obstacle.element.where,
                          "duplicate obstacle name " + Quoted(obstacle.name));
        break;
      }
    }
    ObstacleGeometry geometry;
    geometry.shape = obstacle.element.shape;
    geometry.pose = obstacle.element.origin;
    if (CheckSceneShape(owner, &geometry.shape, obstacle.element, /*allow_half_space=*/true,
                        &diagnostics)) {
      // Keep the validated shape (normalised normal, loaded mesh) in the public copy too.
      obstacle.element.shape = geometry.shape;
    }
    impl->obstacle_geometry.push_back(std::move(geometry));
  }

  std::vector<std::pair<int, int>> excluded;
  for (const auto& [link_name, obstacle_name] : options.excluded_pairs) {
    const int link = robot.FindLink(link_name);
    int obstacle = -1;
    for (size_t o = 0; o < obstacles.size(); ++o)
      if (obstacles[o].name == obstacle_name) obstacle = static_cast<int>(o);
    if (link < 0)
      diagnostics.Error(robot.links().empty() ? SourceLocation{} : robot.links()[0].where,
                        "excluded pair names unknown link " + Quoted(link_name));
    if (obstacle < 0)
      diagnostics.Error({}, "excluded pair names unknown obstacle " + Quoted(obstacle_name));
    excluded.emplace_back(link, obstacle);
  }
  if (diagnostics.has_errors()) return result;

  for (size_t o = 0; o < obstacles.size(); ++o) {
    ObstacleGeometry& geometry = impl->obstacle_geometry[o];
    geometry.fcl = internal::MakeFclGeometry(geometry.shape);
    geometry.hulls = HullShapes(geometry.shape);
    if (geometry.shape.kind == ShapeKind::kHalfSpace) {
      geometry.half_space_normal = geometry.pose.linear() * geometry.shape.normal;
      geometry.half_space_offset =
          geometry.shape.offset + geometry.half_space_normal.dot(geometry.pose.translation());
    } else {
      fcl::CollisionObjectd object(geometry.fcl, ToFcl(geometry.pose));
      object.computeAABB();
      const fcl::AABBd& aabb = object.getAABB();
      geometry.box = Eigen::AlignedBox3d(aabb.min_, aabb.max_);
    }
  }
  for (ElementGeometry& element : impl->elements)
    element.fcl = internal::MakeFclGeometry(element.shape);

  for (size_t l = 0; l < links.size(); ++l) {
    if (impl->link_elements[l].empty()) continue;
    impl->collision_links.push_back(static_cast<int>(l));
    for (size_t o = 0; o < obstacles.size(); ++o) {
      const std::pair<int, int> key(static_cast<int>(l), static_cast<int>(o));
      if (std::find(excluded.begin(), excluded.end(), key) != excluded.end()) continue;
      impl->pairs.push_back({static_cast<int>(l), static_cast<int>(o)});
    }
  }
  impl->obstacles = std::move(obstacles);

  // Distances of pairs on links that no active joint moves (the base, links behind locked
  // joints) never change: compute them once, exactly, here.
  impl->static_pair.assign(impl->pairs.size(), false);
  impl->static_distance.assign(impl->pairs.size(), PairDistance{});
  const KinematicsWorkspace rest_pose(impl->robot);  // poses at q = 0 (locked joints locked)
  std::vector<bool> link_moves(links.size(), false);
  for (size_t l = 0; l < links.size(); ++l)
    for (int dof = 0; dof < impl->robot.num_dofs(); ++dof)
      if (rest_pose.DofMovesLink(dof, static_cast<int>(l))) link_moves[l] = true;
  {
    GeometryWorkspace::Impl ws(impl->robot);
    ws.scene = impl;
    for (const ElementGeometry& element : impl->elements)
      ws.element_objects.push_back(std::make_unique<fcl::CollisionObjectd>(element.fcl));
    for (const ObstacleGeometry& obstacle : impl->obstacle_geometry)
      ws.obstacle_objects.push_back(
          std::make_unique<fcl::CollisionObjectd>(obstacle.fcl, ToFcl(obstacle.pose)));
    ws.jacobian.setZero(3, impl->robot.num_dofs());
    for (size_t i = 0; i < impl->pairs.size(); ++i) {
      if (link_moves[static_cast<size_t>(impl->pairs[i].link)]) continue;
      PairDistanceAt(*impl, rest_pose, &ws, impl->pairs[i], std::numeric_limits<double>::infinity(),
                     &impl->static_distance[i]);
      impl->static_pair[i] = true;
    }
  }
  result.value = CollisionScene(std::move(impl));
  return result;
}

const RobotModel& CollisionScene::robot() const { return impl_->robot; }
const std::vector<Obstacle>& CollisionScene::obstacles() const { return impl_->obstacles; }
const std::vector<LinkObstaclePair>& CollisionScene::pairs() const { return impl_->pairs; }
const std::vector<int>& CollisionScene::collision_links() const { return impl_->collision_links; }

int CollisionScene::FindObstacle(std::string_view name) const {
  for (size_t o = 0; o < impl_->obstacles.size(); ++o)
    if (impl_->obstacles[o].name == name) return static_cast<int>(o);
  return -1;
}

double CollisionScene::LinkBoundingRadius(int link) const {
  if (link < 0 || link >= static_cast<int>(impl_->link_radius.size()))
    throw std::out_of_range("link index out of range");
  return impl_->link_radius[static_cast<size_t>(link)];
}

// ---------------------------------------------------------------------------------------
// GeometryWorkspace

GeometryWorkspace::GeometryWorkspace(const CollisionScene& scene)
    : impl_(std::make_unique<Impl>(scene.impl_->robot)) {
  impl_->scene = scene.impl_;
  for (const ElementGeometry& element : scene.impl_->elements) {
    impl_->element_objects.push_back(std::make_unique<fcl::CollisionObjectd>(element.fcl));
  }
  for (const ObstacleGeometry& obstacle : scene.impl_->obstacle_geometry) {
    impl_->obstacle_objects.push_back(
        std::make_unique<fcl::CollisionObjectd>(obstacle.fcl, ToFcl(obstacle.pose)));
  }
  impl_->jacobian.setZero(3, scene.robot().num_dofs());
  impl_->q.setZero(scene.robot().num_dofs());
}

GeometryWorkspace::~GeometryWorkspace() = default;
GeometryWorkspace::GeometryWorkspace(GeometryWorkspace&&) noexcept = default;
GeometryWorkspace& GeometryWorkspace::operator=(GeometryWorkspace&&) noexcept = default;

// ---------------------------------------------------------------------------------------
// Queries

DistanceResult::DistanceResult(const CollisionScene& scene)
    : pairs(static_cast<size_t>(scene.num_pairs())) {}

namespace {

// ComputeDistances with the cull threshold of pair i = cull(i).
template <typename Cull>
void DistancesCulledBy(const CollisionScene::Impl& impl, const KinematicsWorkspace& kinematics,
                       GeometryWorkspace::Impl* ws, const Cull& cull, bool hull_bounds,
                       DistanceResult* result) {
  if (result == nullptr || result->pairs.size() != impl.pairs.size())
    throw std::invalid_argument("distance result is not sized for the scene");
  result->min_distance = std::numeric_limits<double>::infinity();
  result->closest_pair = -1;
  bool unusable = false;
  for (size_t i = 0; i < impl.pairs.size(); ++i) {
    PairDistance& pair = result->pairs[i];
    if (impl.static_pair[i]) {
      pair = impl.static_distance[i];
    } else {
      PairDistanceAt(impl, kinematics, ws, impl.pairs[i], cull(i), &pair, hull_bounds);
    }
    if (unusable) continue;
    if (std::isnan(pair.distance)) {
      unusable = true;  // a NaN must not be hidden behind a finite minimum
      result->min_distance = pair.distance;
      result->closest_pair = static_cast<int>(i);
    } else if (pair.distance < result->min_distance) {
      result->min_distance = pair.distance;
      result->closest_pair = static_cast<int>(i);
    }
  }
}

}  // namespace

void ComputeDistances(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                      const DistanceRequest& request, GeometryWorkspace* workspace,
                      DistanceResult* result) {
  const CollisionScene::Impl& impl = scene.impl();
  GeometryWorkspace::Impl* ws = CheckScene(impl, kinematics, workspace);
  DistancesCulledBy(
      impl, kinematics, ws, [&](size_t) { return request.cull_distance; }, false, result);
}

void ComputeDistancesCulledPerPair(const CollisionScene& scene,
                                   const KinematicsWorkspace& kinematics,
                                   std::span<const double> pair_cull_distance,
                                   GeometryWorkspace* workspace, DistanceResult* result) {
  const CollisionScene::Impl& impl = scene.impl();
  GeometryWorkspace::Impl* ws = CheckScene(impl, kinematics, workspace);
  if (pair_cull_distance.size() != impl.pairs.size())
    throw std::invalid_argument("one cull distance per pair is needed");
  DistancesCulledBy(
      impl, kinematics, ws, [&](size_t i) { return pair_cull_distance[i]; }, true, result);
}

void ComputePairDistance(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                         int pair, GeometryWorkspace* workspace, PairDistance* result) {
  const CollisionScene::Impl& impl = scene.impl();
  GeometryWorkspace::Impl* ws = CheckScene(impl, kinematics, workspace);
  if (pair < 0 || pair >= static_cast<int>(impl.pairs.size()) || result == nullptr)
    throw std::invalid_argument("ComputePairDistance: pair index out of range or null result");
  const size_t i = static_cast<size_t>(pair);
  if (impl.static_pair[i]) {
    *result = impl.static_distance[i];
  } else {
    PairDistanceAt(impl, kinematics, ws, impl.pairs[i], std::numeric_limits<double>::infinity(),
                   result);
  }
}

double PairDistanceLowerBound(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                              int pair, GeometryWorkspace* workspace) {
  const CollisionScene::Impl& impl = scene.impl();
  CheckScene(impl, kinematics, workspace);
  if (pair < 0 || pair >= static_cast<int>(impl.pairs.size()))
    throw std::invalid_argument("PairDistanceLowerBound: pair index out of range");
  const size_t i = static_cast<size_t>(pair);
  if (impl.static_pair[i]) return impl.static_distance[i].distance;
  const LinkObstaclePair& p = impl.pairs[i];
  const Isometry3d& link_pose = kinematics.link_poses()[static_cast<size_t>(p.link)];
  const ObstacleGeometry& obstacle = impl.obstacle_geometry[static_cast<size_t>(p.obstacle)];
  double bound = std::numeric_limits<double>::infinity();
  for (int e : impl.link_elements[static_cast<size_t>(p.link)]) {
    const ElementGeometry& element = impl.elements[static_cast<size_t>(e)];
    const Isometry3d pose = link_pose * element.origin;
    double element_bound =
        BallLowerBound(obstacle, link_pose * element.origin.translation(), element.shape_radius);
    RawDistance raw;
    if (internal::HasAnalyticDistance(element.shape.kind, obstacle.shape.kind)) {
      if (internal::AnalyticDistance(element.shape, pose, obstacle.shape, obstacle.pose, &raw) &&
          !std::isnan(raw.distance))
        element_bound = raw.distance;
    } else {
      element_bound = std::max(element_bound, HullLowerBound(element, pose, obstacle));
    }
    bound = std::min(bound, element_bound);
  }
  return bound;
}

namespace {

// Walks the joints from `link` to the root. `reach` bounds |p − o| for the points p of the
// link, o on the first joint's axis; `visit(dof, prismatic, reach)` is called for each joint
// with that bound, which then grows by the joint's origin offset and, for a prismatic joint,
// by its largest extension `extension(joint, dof)` (a locked one: its locked position).
template <typename Extension, typename Visit>
void WalkToRoot(const RobotModel& robot, int link, double reach, Extension extension, Visit visit) {
  int current = link;
  while (true) {
    const int j = robot.links()[static_cast<size_t>(current)].parent_joint;
    if (j < 0) break;
    const Joint& joint = robot.joints()[static_cast<size_t>(j)];
    const int dof = robot.dof_of_joint()[static_cast<size_t>(j)];
    const bool prismatic = joint.type == JointType::kPrismatic;
    visit(dof, prismatic, reach);
    reach += joint.origin.translation().norm();
    if (prismatic)
      reach += dof >= 0 ? extension(joint, dof)
                        : std::abs(robot.locked_positions()[static_cast<size_t>(j)]);
    current = joint.parent_link;
  }
}

}  // namespace

std::vector<double> LinkLeverArms(const CollisionScene& scene, int link) {
  const RobotModel& robot = scene.robot();
  std::vector<double> arms(static_cast<size_t>(robot.num_dofs()), 0.0);
  WalkToRoot(
      robot, link, scene.LinkBoundingRadius(link),
      [](const Joint& joint, int) {
        return std::max(std::abs(joint.limits.lower), std::abs(joint.limits.upper));
      },
      [&](int dof, bool prismatic, double reach) {
        if (dof >= 0) arms[static_cast<size_t>(dof)] = prismatic ? 1.0 : reach;
      });
  return arms;
}

void ComputeObstacleRows(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                         const DistanceResult& distances, GeometryWorkspace* workspace,
                         Eigen::Ref<Eigen::MatrixXd> rows) {
  const CollisionScene::Impl& impl = scene.impl();
  GeometryWorkspace::Impl* ws = CheckScene(impl, kinematics, workspace);
  const int dofs = impl.robot.num_dofs();
  if (distances.pairs.size() != impl.pairs.size())
    throw std::invalid_argument("distance result is not sized for the scene");
  if (rows.rows() != static_cast<Eigen::Index>(impl.pairs.size()) || rows.cols() != dofs)
    throw std::invalid_argument("obstacle rows must be num_pairs x num_dofs");
  for (size_t i = 0; i < impl.pairs.size(); ++i) {
    const PairDistance& pair = distances.pairs[i];
    if (pair.method == DistanceMethod::kCulled || !pair.normal.allFinite() ||
        pair.normal.isZero(0.0) || !pair.point_a.allFinite()) {
      rows.row(static_cast<Eigen::Index>(i)).setZero();
      continue;
    }
    LinearPointJacobian(impl.robot, kinematics, impl.pairs[i].link, pair.point_a, ws->jacobian);
    rows.row(static_cast<Eigen::Index>(i)).noalias() = pair.normal.transpose() * ws->jacobian;
  }
}

void ComputeCollisions(const CollisionScene& scene, const KinematicsWorkspace& kinematics,
                       const CollisionRequest& request, GeometryWorkspace* workspace,
                       CollisionResult* result) {
  if (result == nullptr) throw std::invalid_argument("collision result is null");
  if (result->distances.pairs.size() != static_cast<size_t>(scene.num_pairs())) {
    result->distances = DistanceResult(scene);
    result->colliding_pairs.reserve(static_cast<size_t>(scene.num_pairs()));
  }
  DistanceRequest distance_request;
  distance_request.cull_distance = request.margin;
  ComputeDistances(scene, kinematics, distance_request, workspace, &result->distances);
  result->colliding_pairs.clear();
  for (size_t i = 0; i < result->distances.pairs.size(); ++i) {
    const double d = result->distances.pairs[i].distance;
    // A NaN distance (FCL failed) cannot be proved apart: it counts as a collision.
    if (std::isnan(d) || d < request.margin) result->colliding_pairs.push_back(static_cast<int>(i));
  }
  result->colliding = !result->colliding_pairs.empty();
}

const char* MotionVerdictName(MotionVerdict verdict) {
  switch (verdict) {
    case MotionVerdict::kCollisionFree:
      return "collision_free";
    case MotionVerdict::kColliding:
      return "colliding";
    case MotionVerdict::kUnknown:
      return "unknown";
  }
  return "unknown";
}

namespace {

// Bound on the speed (per unit of the path parameter s) of every point of `link` along the
// segment q0 + s·dq (see CheckMotion in the header).
double MotionRate(const CollisionScene::Impl& impl, int link, const Eigen::VectorXd& q0,
                  const Eigen::VectorXd& q1) {
  double rate = 0.0;
  WalkToRoot(
      impl.robot, link, impl.link_radius[static_cast<size_t>(link)],
      [&](const Joint&, int dof) { return std::max(std::abs(q0(dof)), std::abs(q1(dof))); },
      [&](int dof, bool prismatic, double reach) {
        if (dof < 0) return;
        const double dq = std::abs(q1(dof) - q0(dof));
        rate += prismatic ? dq : dq * reach;
      });
  return rate;
}

struct PairMotion {
  MotionVerdict verdict = MotionVerdict::kUnknown;
  double free_until = 0.0;
  double contact_time = 1.0;
  double contact_distance = 0.0;
  std::string reason;
};

}  // namespace

void CheckMotion(const CollisionScene& scene, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                 const MotionRequest& request, GeometryWorkspace* workspace, MotionResult* result) {
  const CollisionScene::Impl& impl = scene.impl();
  if (workspace == nullptr || result == nullptr)
    throw std::invalid_argument("CheckMotion: null workspace or result");
  GeometryWorkspace::Impl* ws = CheckScene(impl, workspace->impl().kinematics, workspace);
  const int dofs = impl.robot.num_dofs();
  if (q0.size() != dofs || q1.size() != dofs)
    throw std::invalid_argument("CheckMotion: q0 and q1 must have num_dofs entries");
  if (!q0.allFinite() || !q1.allFinite())
    throw std::invalid_argument("CheckMotion: q0 and q1 must be finite");
  if (!(std::isfinite(request.clearance) && request.stop_distance > 0.0 &&
        request.max_iterations_per_pair > 0))
    throw std::invalid_argument("CheckMotion: bad request");

  *result = MotionResult{};
  KinematicsWorkspace& kinematics = ws->kinematics;
  const Eigen::VectorXd dq = q1 - q0;
  auto distance_at = [&](const LinkObstaclePair& pair, double s) {
    ws->q = q0 + s * dq;
    ComputeLinkPoses(impl.robot, ws->q, &kinematics);
    PairDistance distance;
    PairDistanceAt(impl, kinematics, ws, pair, std::numeric_limits<double>::infinity(), &distance);
    ++result->distance_evaluations;
    return distance.distance;
  };

  double free_until = 1.0;
  int hit_pair = -1;
  double hit_time = 2.0;
  double hit_distance = 0.0;
  int unknown_pair = -1;
  double unknown_time = 2.0;
  std::string unknown_reason;

  for (size_t i = 0; i < impl.pairs.size(); ++i) {
    const LinkObstaclePair& pair = impl.pairs[i];
    // Inflate the bound by a relative 1e-9 against rounding.
    const double rate = MotionRate(impl, pair.link, q0, q1) * (1.0 + 1e-9);
    PairMotion motion;
    double s = 0.0;
    int evaluations = 0;
    while (true) {
      const double d = distance_at(pair, s);
      ++evaluations;
      if (std::isnan(d)) {
        motion.verdict = MotionVerdict::kUnknown;
        motion.free_until = s;
        motion.reason = "no usable distance at s = " + Num(s);
        break;
      }
      if (d < request.clearance) {
        motion.verdict = MotionVerdict::kColliding;
        motion.free_until = s;
        motion.contact_time = s;
        motion.contact_distance = d;
        break;
      }
      const double margin = d - request.clearance;
      if (rate == 0.0 || s >= 1.0) {
        motion.verdict = MotionVerdict::kCollisionFree;
        motion.free_until = 1.0;
        break;
      }
      if (margin <= request.stop_distance || evaluations >= request.max_iterations_per_pair) {
        // Proved up to s only. Probe ahead (doubling steps) for a configuration below the
        // clearance; these probes prove nothing in between.
        motion.free_until = s;
        motion.verdict = MotionVerdict::kUnknown;
        motion.reason = evaluations >= request.max_iterations_per_pair
                            ? "conservative advancement did not finish in " +
                                  std::to_string(request.max_iterations_per_pair) +
                                  " distance evaluations"
                            : "within stop_distance of the clearance at s = " + Num(s) +
                                  " and no deeper configuration found ahead";
        double h = std::max(request.stop_distance / rate, 1e-12);
        while (true) {
          const double probe = std::min(1.0, s + h);
          const double dp = distance_at(pair, probe);
          if (dp < request.clearance) {
            motion.verdict = MotionVerdict::kColliding;
            motion.contact_time = probe;
            motion.contact_distance = dp;
            break;
          }
          if (probe >= 1.0) break;
          h *= 2.0;
        }
        break;
      }
      s = std::min(1.0, s + margin / rate);
    }
    free_until = std::min(free_until, motion.free_until);
    if (motion.verdict == MotionVerdict::kColliding && motion.contact_time < hit_time) {
      hit_time = motion.contact_time;
      hit_pair = static_cast<int>(i);
      hit_distance = motion.contact_distance;
    }
    if (motion.verdict == MotionVerdict::kUnknown && motion.free_until < unknown_time) {
      unknown_time = motion.free_until;
      unknown_pair = static_cast<int>(i);
      const Obstacle& obstacle = impl.obstacles[static_cast<size_t>(pair.obstacle)];
      unknown_reason = "link '" + impl.robot.links()[static_cast<size_t>(pair.link)].name +
                       "' vs obstacle '" + obstacle.name + "': " + motion.reason;
    }
  }

  result->free_until = free_until;
  if (hit_pair >= 0) {
    result->verdict = MotionVerdict::kColliding;
    result->pair = hit_pair;
    result->contact_time = hit_time;
    result->contact_distance = hit_distance;
    result->contact_configuration = q0 + hit_time * dq;
  } else if (unknown_pair >= 0) {
    result->verdict = MotionVerdict::kUnknown;
    result->pair = unknown_pair;
    result->reason = unknown_reason;
  } else {
    result->verdict = MotionVerdict::kCollisionFree;
    result->free_until = 1.0;
  }
}

}  // namespace ccert::model
