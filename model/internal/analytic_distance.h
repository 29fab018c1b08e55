// Closed-form signed distances between placed primitive shapes (sphere, box, capsule,
// cylinder, half-space, mesh vertices against a half-space), used by model/geometry.cc in
// place of FCL where FCL's GJK solvers can overestimate (DESIGN.md §7). Plain Eigen only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/shape.h"

namespace ccert::model::internal {

/// Signed distance between shape 1 and shape 2 with witness points and the approach
/// direction: `normal` is the unit vector such that moving shape 1 by a small displacement v
/// changes the distance by −normal·v (separated: (b − a)/|b − a|).
struct RawDistance {
  double distance = 0.0;  // [m], negative when penetrating (−penetration depth)
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // on (or deepest in) shape 1, world [m]
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // on (or deepest in) shape 2, world [m]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

/// Computes the exact signed distance of the pair when a closed form applies (both orders):
/// sphere–sphere, sphere–box, sphere–cylinder, sphere–capsule, sphere–mesh (solid by winding
/// number), capsule–capsule, capsule–box, and sphere/box/capsule/cylinder/mesh against a
/// half-space. Returns false when no closed
/// form applies, including the degenerate cases where the core segments of capsules touch
/// or cross the other shape (penetration depth then needs EPA). Exact up to rounding.
bool AnalyticDistance(const Shape& shape1, const Eigen::Isometry3d& pose1, const Shape& shape2,
                      const Eigen::Isometry3d& pose2, RawDistance* out);

/// True when AnalyticDistance handles this pair of kinds in general position.
bool HasAnalyticDistance(ShapeKind kind1, ShapeKind kind2);

/// Closest points between the segments p0 + s·u and q0 + t·v, s, t in [0, 1].
void ClosestPointsSegmentSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& u,
                                 const Eigen::Vector3d& q0, const Eigen::Vector3d& v,
                                 Eigen::Vector3d* closest_p, Eigen::Vector3d* closest_q);

/// Squared distance from the segment p0 + t·d, t in [0, 1], to the axis-aligned box
/// [−half, half] (box coordinates), and the minimising t. Exact: minimises the convex
/// piecewise-quadratic squared distance piece by piece.
double SegmentBoxSquaredDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& d,
                                 const Eigen::Vector3d& half, double* t_min);

}  // namespace ccert::model::internal
