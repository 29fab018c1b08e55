// Geometric primitives for robot collision elements and obstacles, as plain data.
// Used by the robot model (collision elements of links) and by the geometry queries
// (model/geometry.h). No collision library type appears here.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/diagnostics.h"

namespace ccert::model {

enum class ShapeKind {
  kBox,        // full extents `size` [m], centred on its frame
  kSphere,     // `radius` [m]
  kCylinder,   // `radius`, `length` [m], axis along the frame's z, centred
  kCapsule,    // `radius`, `length` [m] of the segment between the two sphere centres, along z
  kHalfSpace,  // solid where normal·x <= offset (in the shape's frame); normal is unit
  kMesh,       // triangle mesh from `mesh_path`, scaled by `mesh_scale`
};

/// Returns "box", "sphere", "cylinder", "capsule", "half_space" or "mesh".
const char* ShapeKindName(ShapeKind kind);

struct Shape {
  ShapeKind kind = ShapeKind::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();        // kBox [m]
  double radius = 0.0;                                   // kSphere, kCylinder, kCapsule [m]
  double length = 0.0;                                   // kCylinder, kCapsule [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     // kHalfSpace, unit
  double offset = 0.0;                                   // kHalfSpace [m]
  std::string mesh_path;                                 // kMesh, absolute or as given
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  // kMesh
  // kMesh, filled by the mesh loader: vertices [m] (already scaled) and triangles.
  std::vector<Eigen::Vector3d> mesh_vertices;
  std::vector<Eigen::Vector3i> mesh_triangles;
};

/// A shape placed in a frame: `origin` maps shape coordinates to the owning frame
/// (a link frame for robot collision elements, the world for obstacles).
struct CollisionElement {
  std::string name;
  Shape shape;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  SourceLocation where;
};

}  // namespace ccert::model
