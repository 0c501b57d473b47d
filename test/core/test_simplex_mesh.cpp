#include "support/fixtures.h"

#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>

using namespace pcl_simplex;

TEST(SimplexMesh, TetrahedronCountsAndFaceOrder)
{
  const SimplexMesh m = test::tetrahedron();
  EXPECT_VALID(m);
  EXPECT_EQ(m.numVertices(), 4u);
  EXPECT_EQ(m.numEdges(), 6u);
  EXPECT_EQ(m.numFaces(), 4u);
  for (FaceId f : m.faces())
    EXPECT_EQ(m.faceDegree(f), 3);
  // faceNext(A->B) = B->C: the face on the left of A->B is ABC, traced CCW from outside.
  const VertexId A(0), B(1), C(2);
  const DartId ab = SimplexMesh::dart(A, 0);
  ASSERT_EQ(m.headOf(ab), B);
  const DartId next = m.faceNext(ab);
  EXPECT_EQ(SimplexMesh::vertexOf(next), B);
  EXPECT_EQ(m.headOf(next), C);
  EXPECT_EQ(m.facePrev(next), ab);
  // The neighbour-plane normal at every vertex points away from the centroid.
  for (VertexId v : m.vertices()) {
    const VertexGeometry g = vertexGeometry(m, v);
    EXPECT_GT(dot(g.normal, m.position(v)), 0.0) << "vertex " << v.idx();
  }
  EXPECT_GT(signedVolume(m), 0.0);
}

TEST(SimplexMesh, DartAlgebra)
{
  const SimplexMesh m = test::tetrahedron();
  for (VertexId v : m.vertices())
    for (int i = 0; i < 3; ++i) {
      const DartId d = SimplexMesh::dart(v, i);
      EXPECT_EQ(SimplexMesh::vertexOf(d), v);
      EXPECT_EQ(SimplexMesh::slotOf(d), i);
      EXPECT_EQ(SimplexMesh::rotCw(SimplexMesh::rotCcw(d)), d);
      EXPECT_EQ(m.twin(m.twin(d)), d);
      EXPECT_EQ(m.faceOf(d), m.vertexFace(v, i));
      EXPECT_EQ(m.neighbor(v, i), m.headOf(d));
      EXPECT_EQ(m.slotOfNeighbor(v, m.neighbor(v, i)), i);
    }
}

TEST(SimplexMesh, FromNeighborsRejectsAsymmetricTables)
{
  const std::vector<Vec3> p(4, Vec3{0, 0, 0});
  // 0 lists 1 but 1 does not list 0.
  EXPECT_THROW(SimplexMesh::fromNeighbors(p, {{{1, 2, 3}}, {{2, 3, 3}}, {{0, 1, 3}}, {{0, 2, 1}}}), TopologyError);
  // Loop.
  EXPECT_THROW(SimplexMesh::fromNeighbors(p, {{{0, 2, 3}}, {{0, 3, 2}}, {{0, 1, 3}}, {{0, 2, 1}}}), TopologyError);
  // Out of range.
  EXPECT_THROW(SimplexMesh::fromNeighbors(p, {{{1, 2, 9}}, {{0, 3, 2}}, {{0, 1, 3}}, {{0, 2, 1}}}), TopologyError);
}

TEST(SimplexMesh, TombstonesAreSkippedAndCompactRenumbers)
{
  SimplexMesh m = test::tetrahedron();
  const VertexId extra = m.addVertex({5, 5, 5});
  EXPECT_EQ(m.numVertices(), 5u);
  m.removeVertex(extra);
  EXPECT_EQ(m.numVertices(), 4u);
  std::size_t count = 0;
  for (VertexId v : m.vertices()) {
    EXPECT_NE(v, extra);
    ++count;
  }
  EXPECT_EQ(count, 4u);
  EXPECT_EQ(m.vertexCapacity(), 5u);
  const IndexMaps maps = m.compact();
  EXPECT_EQ(m.vertexCapacity(), 4u);
  EXPECT_EQ(maps.vertex[extra.idx()], kInvalidIndex);
  EXPECT_VALID(m);
  // A removed slot is reused by the next addition.
  const VertexId a = m.addVertex({1, 1, 1});
  m.removeVertex(a);
  const VertexId b = m.addVertex({2, 2, 2});
  EXPECT_EQ(a, b);
  EXPECT_THROW(m.removeVertex(VertexId(1000)), TopologyError);
}
