// Mesh loading through assimp: vertices join, scaling applies, bad files are diagnostics.
#include "model/mesh_loader.h"

#include <string>

#include <gtest/gtest.h>

namespace ccert::model {
namespace {

std::string DataPath(const std::string& name) {
  return std::string(CCERT_SOURCE_DIR) + "/tests/model/data/" + name;
}

TEST(LoadMeshFile, JoinsTheVerticesOfAnAsciiStlBox) {
  const LoadResult<MeshData> mesh = LoadMeshFile(DataPath("unit_box.stl"));
  ASSERT_TRUE(mesh.ok()) << mesh.diagnostics.Format();
  EXPECT_EQ(mesh.value->vertices.size(), 8u);
  EXPECT_EQ(mesh.value->triangles.size(), 12u);
  for (const Eigen::Vector3d& v : mesh.value->vertices) {
    EXPECT_EQ(v.cwiseAbs(), Eigen::Vector3d::Constant(0.5)) << v.transpose();
  }
}

TEST(LoadMeshFile, ScalesEveryVertexComponentWise) {
  const LoadResult<MeshData> mesh =
      LoadMeshFile(DataPath("unit_box.stl"), Eigen::Vector3d(2.0, 0.5, 0.1));
  ASSERT_TRUE(mesh.ok()) << mesh.diagnostics.Format();
  for (const Eigen::Vector3d& v : mesh.value->vertices) {
    EXPECT_DOUBLE_EQ(std::abs(v.x()), 1.0);
    EXPECT_DOUBLE_EQ(std::abs(v.y()), 0.25);
    EXPECT_DOUBLE_EQ(std::abs(v.z()), 0.05);
  }
}

TEST(LoadMeshFile, ReadsAnObjTetrahedron) {
  const LoadResult<MeshData> mesh = LoadMeshFile(DataPath("tetrahedron.obj"));
  ASSERT_TRUE(mesh.ok()) << mesh.diagnostics.Format();
  EXPECT_EQ(mesh.value->vertices.size(), 4u);
  EXPECT_EQ(mesh.value->triangles.size(), 4u);
}

TEST(LoadMeshFile, ReportsAMissingFileAtTheFile) {
  const std::string path = DataPath("does_not_exist.stl");
  const LoadResult<MeshData> mesh = LoadMeshFile(path);
  EXPECT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.diagnostics.Format(),
            path + ": error: cannot open mesh file '" + path + "': no such file\n");
}

TEST(LoadMeshFile, ReportsADirectory) {
  const std::string path = DataPath("");
  const LoadResult<MeshData> mesh = LoadMeshFile(path);
  EXPECT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.diagnostics.Format(),
            path + ": error: cannot open mesh file '" + path + "': not a regular file\n");
}

TEST(LoadMeshFile, ReportsAFileWithoutTriangles) {
  const std::string path = DataPath("no_faces.obj");
  const LoadResult<MeshData> mesh = LoadMeshFile(path);
  EXPECT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.diagnostics.Format(),
            path + ": error: mesh file '" + path + "' has no triangles\n");
}

TEST(LoadMeshFile, ReportsAFileAssimpCannotRead) {
  const std::string path = DataPath("truncated.stl");
  const LoadResult<MeshData> mesh = LoadMeshFile(path);
  EXPECT_FALSE(mesh.ok());
  // The reason is assimp 5.2's own text.
  EXPECT_EQ(mesh.diagnostics.Format(), path + ": error: cannot read mesh file '" + path +
                                           "': Failed to determine STL storage representation "
                                           "for " +
                                           path + ".\n");
}

TEST(LoadMeshFile, ReportsANonPositiveScale) {
  const std::string path = DataPath("unit_box.stl");
  const LoadResult<MeshData> mesh = LoadMeshFile(path, Eigen::Vector3d(1.0, 0.0, -2.0));
  EXPECT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.diagnostics.Format(), path + ": error: mesh scale of '" + path +
                                           "' must be finite and > 0 in every axis, got (1, 0, "
                                           "-2)\n");
}

TEST(LoadMeshes, FillsMeshElementsAndCitesTheElementForBadOnes) {
  std::vector<CollisionElement> elements(3);
  elements[0].shape.kind = ShapeKind::kMesh;
  elements[0].shape.mesh_path = DataPath("unit_box.stl");
  elements[0].shape.mesh_scale = Eigen::Vector3d::Constant(0.2);
  elements[1].shape.kind = ShapeKind::kSphere;
  elements[1].shape.radius = 0.1;
  elements[2].shape.kind = ShapeKind::kMesh;
  elements[2].shape.mesh_path = "missing.stl";
  elements[2].where = {"robot.urdf", 12, 7};
  Diagnostics diagnostics;
  EXPECT_FALSE(LoadMeshes(&elements, &diagnostics));
  EXPECT_EQ(elements[0].shape.mesh_vertices.size(), 8u);
  EXPECT_DOUBLE_EQ(elements[0].shape.mesh_vertices[0].cwiseAbs().maxCoeff(), 0.1);
  EXPECT_TRUE(elements[1].shape.mesh_vertices.empty());
  EXPECT_TRUE(elements[2].shape.mesh_triangles.empty());
  EXPECT_EQ(diagnostics.Format(),
            "robot.urdf:12:7: error: cannot open mesh file 'missing.stl': no such file\n");
}

}  // namespace
}  // namespace ccert::model
