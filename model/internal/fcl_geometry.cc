#include "model/internal/fcl_geometry.h"

#include <cmath>
#include <limits>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

namespace ccert::model::internal {
namespace {

// GJK stopping threshold [m]. FCL's default 1e-6 leaves errors of that order; a tighter one
// costs a few iterations more (see bench/model_benchmark.cc).
constexpr double kGjkTolerance = 1e-10;

// Unsigned distance of separated objects. enable_signed_distance is off on purpose: FCL 0.7's
// signed path re-runs collide() and asserts (aborts, Debian keeps asserts) when that finds
// no contact with positive depth; penetration is handled by FclDistance with collide().
bool RunDistance(const fcl::CollisionObjectd& o1, const fcl::CollisionObjectd& o2,
                 fcl::GJKSolverType solver, RawDistance* out) {
  fcl::DistanceRequestd request(/*enable_nearest_points=*/true, /*enable_signed_distance=*/false,
                                /*rel_err=*/0.0, /*abs_err=*/0.0, kGjkTolerance, solver);
  fcl::DistanceResultd result;
  fcl::distance(&o1, &o2, request, result);
  if (!std::isfinite(result.min_distance) || result.min_distance < 0.0 ||
      result.min_distance == std::numeric_limits<double>::max())
    return false;
  out->distance = result.min_distance;
  out->a = result.nearest_points[0];
  out->b = result.nearest_points[1];
  return out->a.allFinite() && out->b.allFinite();
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> MakeFclGeometry(const Shape& shape) {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  switch (shape.kind) {
    case ShapeKind::kBox:
      geometry = std::make_shared<fcl::Boxd>(shape.size);
      break;
    case ShapeKind::kSphere:
      geometry = std::make_shared<fcl::Sphered>(shape.radius);
      break;
    case ShapeKind::kCylinder:
      geometry = std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
      break;
    case ShapeKind::kCapsule:
      geometry = std::make_shared<fcl::Capsuled>(shape.radius, shape.length);
      break;
    case ShapeKind::kHalfSpace:
      geometry = std::make_shared<fcl::Halfspaced>(shape.normal, shape.offset);
      break;
    case ShapeKind::kMesh: {
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> points(shape.mesh_vertices.begin(), shape.mesh_vertices.end());
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(shape.mesh_triangles.size());
      for (const Eigen::Vector3i& t : shape.mesh_triangles) {
        triangles.emplace_back(static_cast<size_t>(t(0)), static_cast<size_t>(t(1)),
                               static_cast<size_t>(t(2)));
      }
      model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
      model->addSubModel(points, triangles);
      model->endModel();
      geometry = model;
      break;
    }
  }
  geometry->computeLocalAABB();
  return geometry;
}

bool FclDistance(const fcl::CollisionObjectd& o1, const fcl::CollisionObjectd& o2,
                 bool proved_apart, RawDistance* out) {
  // Penetration first: depth and normal of the deepest contact (o1 → o2).
  fcl::CollisionRequestd collision(/*num_max_contacts=*/16, /*enable_contact=*/true);
  collision.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd contacts;
  if (!proved_apart) fcl::collide(&o1, &o2, collision, contacts);
  if (!proved_apart && contacts.isCollision()) {
    double depth = 0.0;
    int deepest = -1;
    for (size_t i = 0; i < contacts.numContacts(); ++i) {
      const fcl::Contactd& contact = contacts.getContact(i);
      if (deepest < 0 || contact.penetration_depth > depth) {
        depth = contact.penetration_depth;
        deepest = static_cast<int>(i);
      }
    }
    if (deepest < 0) {
      // Colliding without a contact: the sign is known, the depth is not. Report touching.
      out->distance = 0.0;
      out->a = out->b = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      out->normal.setZero();
      return true;
    }
    const fcl::Contactd& contact = contacts.getContact(static_cast<size_t>(deepest));
    out->distance = -std::max(0.0, depth);
    out->a = out->b = contact.pos;  // FCL gives one contact point, not two surface points
    out->normal = contact.normal.allFinite() && contact.normal.norm() > 0.0
                      ? Eigen::Vector3d(contact.normal.normalized())
                      : Eigen::Vector3d::Zero();
    return true;
  }

  RawDistance ccd, indep;
  const bool ok_ccd = RunDistance(o1, o2, fcl::GST_LIBCCD, &ccd);
  const bool ok_indep = RunDistance(o1, o2, fcl::GST_INDEP, &indep);
  if (!ok_ccd && !ok_indep) {
    // Apart by collide(), but no solver gives a distance: report touching (the safe side).
    out->distance = 0.0;
    out->a = out->b = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    out->normal.setZero();
    return true;
  }
  *out = !ok_indep || (ok_ccd && ccd.distance <= indep.distance) ? ccd : indep;
  // FCL 0.7 returns the nearest points of some mesh–shape pairs each in its own object's
  // local frame. Accept the points only when |b − a| matches the distance, trying that
  // reading second; otherwise the points (and the normal) are unknown.
  const double tolerance = 1e-6 + 1e-6 * out->distance;
  auto consistent = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::abs((b - a).norm() - out->distance) <= tolerance;
  };
  if (!consistent(out->a, out->b)) {
    const Eigen::Vector3d a = o1.getTransform() * out->a;
    const Eigen::Vector3d b = o2.getTransform() * out->b;
    if (!consistent(a, b)) {
      out->a = out->b = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      out->normal.setZero();
      return true;
    }
    out->a = a;
    out->b = b;
  }
  const Eigen::Vector3d ab = out->b - out->a;
  const double gap = ab.norm();
  out->normal = gap > 0.0 ? Eigen::Vector3d(ab / gap) : Eigen::Vector3d::Zero();
  return true;
}

}  // namespace ccert::model::internal
