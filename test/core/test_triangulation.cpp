#include "support/fixtures.h"
#include "test_meshes.h"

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

namespace {

/** Mean signed and absolute |x| - R over points spread on every triangle of t (barycentric grid). */
std::pair<double, double>
radialError(const TriangleMesh& t, double R)
{
  double sum = 0.0, sum_abs = 0.0;
  std::size_t n = 0;
  for (const auto& tri : t.triangles)
    for (int i = 0; i <= 4; ++i)
      for (int j = 0; i + j <= 4; ++j) {
        const double a = i / 4.0, b = j / 4.0;
        const Vec3 x = (1.0 - a - b) * t.points[tri[0]] + a * t.points[tri[1]] + b * t.points[tri[2]];
        const double e = norm(x) - R;
        sum += e;
        sum_abs += std::abs(e);
        ++n;
      }
  return {sum / static_cast<double>(n), sum_abs / static_cast<double>(n)};
}

} // namespace

TEST(Triangulation, TangentPlanesPointsLieAsFarOutsideTheSphereAsTheChordsSagInside)
{
  // Vertices on the sphere: the face's centroid sags h = R - |centroid| below it, and the vertices'
  // tangent planes meet about h above it (R t^2 / 2 either way for vertices at angle t from the
  // face's axis). The fans' triangles then lie outside on the whole, those of the surface points
  // inside, by comparable amounts.
  const double R = 3.0;
  const SimplexMesh m = geodesicSphere(5, R);
  double ratio = 0.0;
  for (FaceId f : m.faces()) {
    const double h = R - norm(faceCentroid(m, f));
    ASSERT_GT(h, 0.0);
    const double out = norm(tangentPlanesPoint(m, f)) - R;
    EXPECT_GT(out, 0.5 * h) << "face " << f.idx();
    EXPECT_LT(out, 1.5 * h) << "face " << f.idx();
    ratio += out / h / static_cast<double>(m.numFaces());
  }
  EXPECT_NEAR(ratio, 1.0, 0.25);
  const auto [surface_mean, surface_abs] = radialError(toTriangleMesh(m, TriangulationMode::FaceFan), R);
  const TriangleMesh planes = toTriangleMesh(m, TriangulationMode::FaceFan, nullptr, {}, FacePoints::TangentPlanes);
  const auto [planes_mean, planes_abs] = radialError(planes, R);
  EXPECT_LT(surface_mean, 0.0);
  EXPECT_GT(planes_mean, 0.0);
  EXPECT_LT(planes_abs, 2.0 * surface_abs);
  EXPECT_GT(planes_abs, 0.5 * surface_abs);
  EXPECT_TRUE(checkTriangleMesh(planes).isClosedManifold());
}

TEST(Triangulation, TangentPlanesPointKeepsTheSurfacePointWhereThePlanesMeetFarOff)
{
  // A bumpy sphere: where a face's planes meet within a quarter of its radius of the surface point
  // without turning a fan triangle, that is the point; elsewhere the surface point is kept.
  SimplexMesh m = geodesicSphere(4, 1.0);
  const double edge = meanEdgeLength(m);
  for (VertexId v : m.vertices()) {
    Vec3& p = m.positions()[v.idx()];
    p = p + 0.3 * edge * (test::unitRandom(3, static_cast<int>(v.idx())) - 0.5) * normalized(p);
  }
  int planes = 0, kept = 0;
  for (FaceId f : m.faces()) {
    const Vec3 s = facePoint(m, f);
    const Vec3 t = tangentPlanesPoint(m, f);
    if (t == s) {
      ++kept;
      continue;
    }
    ++planes;
    const Vec3 c = faceCentroid(m, f);
    double radius = 0.0;
    for (DartId d : m.faceCycle(f))
      radius += norm(m.position(SimplexMesh::vertexOf(d)) - c) / m.faceDegree(f);
    EXPECT_LE(norm(t - s), kTangentPlanesMaxShift * radius + 1e-12) << "face " << f.idx();
    for (DartId d : m.faceCycle(f)) {
      const Vec3& a = m.position(SimplexMesh::vertexOf(d));
      const Vec3& b = m.position(SimplexMesh::vertexOf(m.faceNext(d)));
      const Vec3 ns = cross(a - s, b - s), nt = cross(a - t, b - t);
      EXPECT_GE(dot(ns, nt), kTangentPlanesMinCos * norm(ns) * norm(nt) - 1e-12) << "face " << f.idx();
    }
  }
  EXPECT_GT(planes, 0);
  EXPECT_GT(kept, 0);
}

TEST(Triangulation, FacesFlaggedOnSurfaceKeepTheSurfacePoint)
{
  SimplexMesh m = geodesicSphere(4, 2.0);
  FaceProperty<std::uint8_t> flag = m.faceProperty<std::uint8_t>(kOnSurfaceFacesProperty, 0);
  const FaceId flagged = *m.faces().begin();
  flag[flagged] = 1;
  const TriangleMesh t = toTriangleMesh(m, TriangulationMode::FaceFan, nullptr, {}, FacePoints::TangentPlanes);
  std::size_t k = m.numVertices(); // the face points follow the vertices, in face order
  for (FaceId f : m.faces()) {
    const Vec3 expected = f == flagged ? facePoint(m, f) : tangentPlanesPoint(m, f);
    EXPECT_EQ(t.points[k], expected) << "face " << f.idx();
    ++k;
  }
  // The flag means nothing to the other modes.
  EXPECT_EQ(toTriangleMesh(m).points, toTriangleMesh(geodesicSphere(4, 2.0)).points);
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
