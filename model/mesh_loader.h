// Triangle meshes for collision geometry: reads STL, OBJ, DAE (any format assimp reads)
// into plain vertex and triangle lists of model/shape.h. Used by the URDF loader (before a
// RobotModel is frozen), by case-file obstacles, and by CollisionScene for meshes nobody
// loaded yet. No assimp type appears here; bad files are diagnostics, never exceptions.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/diagnostics.h"
#include "model/shape.h"

namespace ccert::model {

/// The triangles of one mesh file, vertices in [m] after scaling.
struct MeshData {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into `vertices`
};

/// Reads every triangle of `path` with assimp (aiProcess_Triangulate |
/// aiProcess_JoinIdenticalVertices | aiProcess_DropNormals | aiProcess_PreTransformVertices:
/// node transforms of DAE files are applied; dropping normals lets STL vertices join) and
/// multiplies each vertex component-wise by `scale`. Points and lines in the file are ignored.
/// Errors (missing or unreadable file, a format assimp rejects, no triangle, a non-finite
/// vertex, a scale component that is not finite and > 0) are diagnostics placed at `where`
/// when `where.file` is set (e.g. the URDF element that names the mesh), otherwise at the
/// mesh file itself (`PATH: error: ...`). Never throws for bad input.
LoadResult<MeshData> LoadMeshFile(const std::string& path,
                                  const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(),
                                  const SourceLocation& where = {});

/// Fills `shape->mesh_vertices` and `shape->mesh_triangles` from `shape->mesh_path` scaled by
/// `shape->mesh_scale` (previous contents are replaced). Precondition: shape->kind is kMesh
/// (otherwise an error diagnostic is added). Returns true when the mesh loaded; otherwise
/// leaves the shape's mesh lists empty and appends the diagnostics.
bool LoadMesh(Shape* shape, const SourceLocation& where, Diagnostics* diagnostics);

/// Loads every kMesh element of `elements` whose `mesh_triangles` is still empty, placing
/// diagnostics at the element's `where`. Returns true when every mesh element has triangles
/// afterwards. Meant for collision elements before a RobotModel is built (the model is
/// immutable afterwards) and for obstacles.
bool LoadMeshes(std::vector<CollisionElement>* elements, Diagnostics* diagnostics);

}  // namespace ccert::model
