// FCL side of model/geometry.cc: builds FCL collision geometries from model/shape.h shapes
// and runs FCL signed-distance queries with the guards of DESIGN.md §7 (both GJK solvers,
// minimum kept, never FCL's −1). Internal: only model/*.cc include it.
#pragma once

#include <memory>

#include <fcl/narrowphase/collision_object.h>

#include "model/internal/analytic_distance.h"
#include "model/shape.h"

namespace ccert::model::internal {

/// FCL geometry for `shape` (a BVHModel<OBBRSS> for meshes, whose triangles must be loaded).
/// Precondition: the shape passed validation. Its local AABB is computed.
std::shared_ptr<fcl::CollisionGeometryd> MakeFclGeometry(const Shape& shape);

/// Signed distance between two placed objects, o1 the robot side. Unless `proved_apart` (a
/// positive lower bound is known), collide() with contacts decides penetration first: then
/// the distance is −(deepest contact depth), a = b = its contact point, normal its normal
/// (o1 → o2). Separated: GST_LIBCCD and GST_INDEP unsigned distances, the smaller kept with
/// its witness points (re-read from local frames when FCL returns them so, NaN when they do
/// not match the distance), normal (b − a)/|b − a|. Never calls FCL's signed-distance path
/// (it can abort). If no solver answers, reports 0 (touching, the safe side).
bool FclDistance(const fcl::CollisionObjectd& o1, const fcl::CollisionObjectd& o2,
                 bool proved_apart, RawDistance* out);

}  // namespace ccert::model::internal
