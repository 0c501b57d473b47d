#include "support/fixtures.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/triangulation.h>

#include <algorithm>
#include <utility>

using namespace pcl_simplex;

namespace {

/** True when the cyclic sequences a and b are equal up to rotation. */
bool
sameCycle(const std::array<VertexId, 3>& a, const std::array<VertexId, 3>& b)
{
  for (int s = 0; s < 3; ++s)
    if (a[0] == b[s] && a[1] == b[(s + 1) % 3] && a[2] == b[(s + 2) % 3])
      return true;
  return false;
}

} // namespace

TEST(Triangulation, FaceFanOfClosedMeshIsClosedManifold)
{
  for (const SimplexMesh& m : {geodesicSphere(4, 2.0), torus(3.0, 1.0, 20, 10), dualOfTriangles(cubeTriangles())}) {
    const TriangleMesh t = toTriangleMesh(m, TriangulationMode::FaceFan);
    EXPECT_EQ(t.points.size(), m.numVertices() + m.numFaces());
    EXPECT_EQ(t.triangles.size(), 2 * m.numEdges());
    const TriangleMeshTopology c = checkTriangleMesh(t);
    EXPECT_TRUE(c.isClosedManifold()) << "boundary " << c.boundary_edges << " non-manifold " << c.non_manifold_edges
                                      << " inconsistent " << c.inconsistent_edges;
    EXPECT_GT(signedVolume(t), 0.0);
  }
  // On fine meshes the fan (with face points on the surface) and the simplex volume agree.
  for (const SimplexMesh& m : {geodesicSphere(8, 2.0), torus(3.0, 1.0, 40, 20)})
    EXPECT_NEAR(signedVolume(toTriangleMesh(m)), signedVolume(m), 0.02 * signedVolume(m));
}

TEST(Triangulation, FacePointsLieNearTheSphere)
{
  const double R = 3.0;
  const SimplexMesh m = geodesicSphere(5, R);
  double worst_point = 0.0, worst_centroid = 0.0;
  for (FaceId f : m.faces()) {
    worst_point = std::max(worst_point, std::abs(norm(facePoint(m, f)) - R));
    worst_centroid = std::max(worst_centroid, std::abs(norm(faceCentroid(m, f)) - R));
  }
  EXPECT_LT(worst_point, 0.5 * worst_centroid); // the quadric point beats the flat centroid
}

TEST(Triangulation, OpenMeshLeavesItsHolesOpen)
{
  const SimplexMesh m = cylinder(1.0, 2.0, 12, 5);
  const TriangleMesh t = toTriangleMesh(m, TriangulationMode::FaceFan);
  std::size_t hole_edges = 0;
  for (FaceId f : m.faces())
    if (m.isBoundary(f))
      hole_edges += static_cast<std::size_t>(m.faceDegree(f));
  const TriangleMeshTopology c = checkTriangleMesh(t);
  EXPECT_EQ(c.boundary_edges, hole_edges);
  EXPECT_EQ(c.non_manifold_edges, 0u);
  EXPECT_EQ(c.inconsistent_edges, 0u);
}

TEST(Triangulation, FaceFanTopologyMatchesTheSimplexMesh)
{
  // Closed meshes: one component, watertight, the genus of the simplex mesh.
  for (const auto& [m, genus] : {std::make_pair(geodesicSphere(4, 2.0), 0L), std::make_pair(torus(3.0, 1.0, 20, 10), 1L)}) {
    const TriangleMeshTopology c = checkTriangleMesh(toTriangleMesh(m, TriangulationMode::FaceFan));
    EXPECT_EQ(c.components, 1u);
    EXPECT_TRUE(c.watertight);
    EXPECT_EQ(c.euler_characteristic, 2 - 2 * genus);
    EXPECT_EQ(c.genus, genus); // defined only for manifold, orientable meshes
  }
  // An open cylinder: one boundary loop per hole, chi = 0, genus 0.
  const SimplexMesh m = cylinder(1.0, 2.0, 12, 5);
  const TriangleMeshTopology c = checkTriangleMesh(toTriangleMesh(m, TriangulationMode::FaceFan));
  EXPECT_EQ(c.boundary_loops, m.numBoundaryFaces());
  EXPECT_EQ(c.euler_characteristic, 0);
  EXPECT_EQ(c.genus, 0);
  EXPECT_FALSE(c.watertight);
  EXPECT_TRUE(c.manifold);
}

TEST(Triangulation, DualRoundTripKeepsCountsAndNeighbourCycles)
{
  for (const SimplexMesh& m : {geodesicSphere(3), torus(2.0, 0.6, 12, 8), planePatch(2.0, 2.0, 6, 5), cylinder(1.0, 3.0, 9, 4)}) {
    std::vector<std::uint32_t> holes;
    const TriangleMesh t = toTriangleMesh(m, TriangulationMode::Dual, &holes);
    EXPECT_EQ(t.triangles.size(), m.numVertices());
    EXPECT_EQ(t.points.size(), m.numFaces());
    EXPECT_EQ(holes.size(), m.numBoundaryFaces());
    DualOptions opt;
    opt.hole_vertices = holes;
    const SimplexMesh back = dualOfTriangles(t, opt);
    EXPECT_VALID(back);
    EXPECT_EQ(back.numVertices(), m.numVertices());
    EXPECT_EQ(back.numFaces(), m.numFaces());
    EXPECT_EQ(back.numBoundaryFaces(), m.numBoundaryFaces());
    // Triangle k is simplex vertex k, so the neighbour cycles must agree exactly (up to rotation).
    for (VertexId v : m.vertices())
      EXPECT_TRUE(sameCycle(m.neighbors(v), back.neighbors(v))) << "vertex " << v.idx();
    const TopologyStats a = validate(m).topology, b = validate(back).topology;
    EXPECT_EQ(a.euler_characteristic, b.euler_characteristic);
    EXPECT_EQ(a.genus, b.genus);
  }
}
