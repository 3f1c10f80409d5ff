#include "corner_table.h"

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace dynapack {
namespace {

using testing::TestMesh;

TEST(CornerTable, EveryTestMeshBecomesAClosedManifold) {
  for (const TestMesh& m : testing::AllTestMeshes()) {
    Result<ManifoldMesh> built = BuildManifold(m.mesh);
    ASSERT_TRUE(built.ok()) << m.name << ": " << built.status().message();
    EXPECT_TRUE(built.value().table.IsClosedManifold()) << m.name;
  }
}

TEST(CornerTable, ClosedMeshNeedsNoDummiesOrCopies) {
  for (const TestMesh& m : {testing::Tetrahedron(), testing::Torus(7, 5), testing::SphereLike(3),
                            testing::DoubleTorusLike(5)}) {
    Result<ManifoldMesh> built = BuildManifold(m.mesh);
    ASSERT_TRUE(built.ok());
    EXPECT_EQ(built.value().num_border_loops, 0u) << m.name;
    EXPECT_EQ(built.value().num_split_copies, 0u) << m.name;
    EXPECT_EQ(built.value().table.num_vertices(), m.mesh.num_vertices) << m.name;
    EXPECT_EQ(built.value().table.num_faces(), m.mesh.num_triangles()) << m.name;
  }
}

TEST(CornerTable, GridHasOneBorderLoopClosedByOneDummy) {
  const TestMesh grid = testing::Grid(4, 3);
  Result<ManifoldMesh> built = BuildManifold(grid.mesh);
  ASSERT_TRUE(built.ok());
  const ManifoldMesh& m = built.value();
  EXPECT_EQ(m.num_border_loops, 1u);
  EXPECT_EQ(m.table.num_vertices(), grid.mesh.num_vertices + 1);
  // One dummy face per border edge: 2 * (4 + 3).
  EXPECT_EQ(m.table.num_faces() - m.num_real_faces, 14u);
  EXPECT_FALSE(m.input_vertex.back().valid());
}

TEST(CornerTable, NonManifoldVerticesAreSplitAndMapBack) {
  const TestMesh m = testing::NonManifold();
  Result<ManifoldMesh> built = BuildManifold(m.mesh);
  ASSERT_TRUE(built.ok());
  EXPECT_GT(built.value().num_split_copies, 0u);
  // Every table corner of a real face keeps the input vertex of its triangle.
  const ManifoldMesh& mm = built.value();
  for (uint32_t f = 0; f < mm.num_real_faces; ++f)
    for (int k = 0; k < 3; ++k) {
      const VertexIndex v = mm.table.Vertex(CornerIndex(3 * f + k));
      ASSERT_TRUE(mm.input_vertex[v.value].valid());
      EXPECT_EQ(mm.input_vertex[v.value].value, m.mesh.triangles[3 * mm.input_face[f].value + k]);
    }
}

TEST(CornerTable, DegenerateTrianglesAreSetAside) {
  const TestMesh m = testing::WithDegenerateAndUnused();
  Result<ManifoldMesh> built = BuildManifold(m.mesh);
  ASSERT_TRUE(built.ok());
  EXPECT_EQ(built.value().degenerate_faces.size(), 2u);
  EXPECT_EQ(built.value().num_real_faces, m.mesh.num_triangles() - 2);
}

TEST(CornerTable, IndexOutOfRangeIsAnError) {
  Mesh mesh{3, {0, 1, 5}};
  Result<ManifoldMesh> built = BuildManifold(mesh);
  ASSERT_FALSE(built.ok());
  EXPECT_NE(built.status().message().find("triangle 0 uses vertex 5"), std::string::npos);
}

}  // namespace
}  // namespace dynapack
