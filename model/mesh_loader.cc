#include "model/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "model/diagnostics.h"

namespace ccert::model {
namespace {

std::string FormatScale(const Eigen::Vector3d& s) {
  return "(" + FormatShortest(s.x()) + ", " + FormatShortest(s.y()) + ", " + FormatShortest(s.z()) +
         ")";
}

}  // namespace

LoadResult<MeshData> LoadMeshFile(const std::string& path, const Eigen::Vector3d& scale,
                                  const SourceLocation& where) {
  LoadResult<MeshData> result;
  const SourceLocation at = where.file.empty() ? SourceLocation{path, 0, 0} : where;
  const std::string quoted = Quoted(path);

  if (!(scale.array().isFinite().all() && (scale.array() > 0.0).all())) {
    result.diagnostics.Error(at, "mesh scale of " + quoted +
                                     " must be finite and > 0 in every axis, got " +
                                     FormatScale(scale));
    return result;
  }
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    result.diagnostics.Error(at, "cannot open mesh file " + quoted + ": no such file");
    return result;
  }
  if (!std::filesystem::is_regular_file(status)) {
    result.diagnostics.Error(at, "cannot open mesh file " + quoted + ": not a regular file");
    return result;
  }
  if (!std::ifstream(path).good()) {
    result.diagnostics.Error(at, "cannot open mesh file " + quoted + ": not readable");
    return result;
  }

  Assimp::Importer importer;
  // Only triangles and positions matter; dropping normals lets STL vertices join.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_DropNormals | aiProcess_PreTransformVertices);
  if (scene == nullptr) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "unknown assimp error";
    result.diagnostics.Error(at, "cannot read mesh file " + quoted + ": " + reason);
    return result;
  }

  MeshData data;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int base = static_cast<int>(data.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      data.vertices.emplace_back(scale.x() * static_cast<double>(p.x),
                                 scale.y() * static_cast<double>(p.y),
                                 scale.z() * static_cast<double>(p.z));
      if (!data.vertices.back().array().isFinite().all()) {
        result.diagnostics.Error(at, "mesh file " + quoted + " has a non-finite vertex");
        return result;
      }
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      data.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (data.triangles.empty()) {
    result.diagnostics.Error(at, "mesh file " + quoted + " has no triangles");
    return result;
  }
  result.value = std::move(data);
  return result;
}

bool LoadMesh(Shape* shape, const SourceLocation& where, Diagnostics* diagnostics) {
  shape->mesh_vertices.clear();
  shape->mesh_triangles.clear();
  if (shape->kind != ShapeKind::kMesh) {
    diagnostics->Error(where, "cannot load a mesh into a shape that is not a mesh");
    return false;
  }
  LoadResult<MeshData> loaded = LoadMeshFile(shape->mesh_path, shape->mesh_scale, where);
  diagnostics->Append(loaded.diagnostics);
  if (!loaded.ok()) return false;
  shape->mesh_vertices = std::move(loaded.value->vertices);
  shape->mesh_triangles = std::move(loaded.value->triangles);
  return true;
}

bool LoadMeshes(std::vector<CollisionElement>* elements, Diagnostics* diagnostics) {
  bool all = true;
  for (CollisionElement& element : *elements) {
    if (element.shape.kind != ShapeKind::kMesh || !element.shape.mesh_triangles.empty()) continue;
    all = LoadMesh(&element.shape, element.where, diagnostics) && all;
  }
  return all;
}

}  // namespace ccert::model
