#include "support/fixtures.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>

using namespace pcl_simplex;

TEST(Builders, GeodesicSphereCounts)
{
  for (int n : {1, 2, 3, 6, 10}) {
    const double R = 2.5;
    const Vec3 c{1, -2, 3};
    const SimplexMesh m = geodesicSphere(n, R, c);
    EXPECT_VALID(m);
    EXPECT_EQ(m.numVertices(), static_cast<std::size_t>(20 * n * n)) << "n = " << n;
    EXPECT_EQ(m.numFaces(), static_cast<std::size_t>(10 * n * n + 2)) << "n = " << n;
    int pentagons = 0, hexagons = 0;
    for (FaceId f : m.faces()) {
      const int k = m.faceDegree(f);
      pentagons += k == 5;
      hexagons += k == 6;
    }
    EXPECT_EQ(pentagons, 12);
    EXPECT_EQ(hexagons, 10 * n * n + 2 - 12);
    for (VertexId v : m.vertices())
      EXPECT_NEAR(norm(m.position(v) - c), R, 1e-12 * R);
    EXPECT_GT(signedVolume(m), 0.0);
  }
  EXPECT_EQ(geodesicSphere(6).numVertices(), 720u);
  EXPECT_EQ(geodesicSphere(10).numVertices(), 2000u);
}

TEST(Builders, DualOfPolyhedra)
{
  struct Case
  {
    const char* name;
    TriangleMesh tri;
  };
  for (const Case& c : {Case{"cube", cubeTriangles()}, Case{"icosahedron", icosahedronTriangles()},
                        Case{"torus", torusTriangles(2.0, 0.8, 10, 6)}}) {
    const SimplexMesh m = dualOfTriangles(c.tri);
    EXPECT_VALID(m);
    EXPECT_EQ(m.numVertices(), c.tri.triangles.size()) << c.name;
    EXPECT_EQ(m.numFaces(), c.tri.points.size()) << c.name;
    EXPECT_GT(signedVolume(m), 0.0) << c.name << ": orientation must be outward";
    for (VertexId v : m.vertices()) {
      // Outward: the neighbour-plane normal agrees with the dual triangle's own normal.
      const auto& t = c.tri.triangles[v.idx()];
      const Vec3 tn = cross(c.tri.points[t[1]] - c.tri.points[t[0]], c.tri.points[t[2]] - c.tri.points[t[0]]);
      EXPECT_GT(dot(vertexGeometry(m, v).normal, tn), 0.0) << c.name << " vertex " << v.idx();
    }
  }
  EXPECT_EQ(validate(dualOfTriangles(torusTriangles(2.0, 0.8, 10, 6))).topology.genus, 1);
}

TEST(Builders, RejectsInvalidTriangleMeshes)
{
  TriangleMesh open = cubeTriangles();
  open.triangles.pop_back();
  EXPECT_THROW(dualOfTriangles(open), InvalidInputError);

  TriangleMesh flipped = cubeTriangles();
  std::swap(flipped.triangles[3][0], flipped.triangles[3][1]);
  try {
    dualOfTriangles(flipped);
    ADD_FAILURE() << "inconsistent orientation accepted";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("orientation"), std::string::npos) << e.what();
  }

  // Non-manifold edge: a cube plus a fin of two triangles on edge (0, 1).
  TriangleMesh fin = cubeTriangles();
  fin.points.push_back({0, -3, -3});
  fin.triangles.push_back({0, 1, 8});
  fin.triangles.push_back({1, 0, 8});
  EXPECT_THROW(dualOfTriangles(fin), InvalidInputError);

  // Non-manifold vertex: two tetrahedra sharing only vertex 0.
  TriangleMesh bow;
  bow.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  bow.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}};
  try {
    dualOfTriangles(bow);
    ADD_FAILURE() << "non-manifold vertex accepted";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("non-manifold"), std::string::npos) << e.what();
  }

  TriangleMesh bad_index = cubeTriangles();
  bad_index.triangles[0][1] = 99;
  EXPECT_THROW(dualOfTriangles(bad_index), InvalidInputError);
  TriangleMesh repeated = cubeTriangles();
  repeated.triangles[0][1] = repeated.triangles[0][0];
  EXPECT_THROW(dualOfTriangles(repeated), InvalidInputError);
  EXPECT_THROW(dualOfTriangles(TriangleMesh{}), InvalidInputError);
  TriangleMesh nan_point = cubeTriangles();
  nan_point.points[2].x = std::nan("");
  EXPECT_THROW(dualOfTriangles(nan_point), InvalidInputError);
}

TEST(Builders, OpenTriangleMeshBecomesBoundaryFace)
{
  TriangleMesh open = cubeTriangles();
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2); // remove the z = -1 side
  DualOptions opt;
  opt.allow_boundary = true;
  const SimplexMesh m = dualOfTriangles(open, opt);
  EXPECT_VALID(m);
  EXPECT_EQ(m.numBoundaryFaces(), 1u);
  const TopologyStats t = validate(m).topology;
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.euler_characteristic, 1); // a disc
}

TEST(Builders, Primitives)
{
  const SimplexMesh cyl = cylinder(1.5, 4.0, 16, 6);
  EXPECT_VALID(cyl);
  EXPECT_EQ(cyl.numBoundaryFaces(), 2u);
  for (VertexId v : cyl.vertices())
    EXPECT_NEAR(std::hypot(cyl.position(v).x, cyl.position(v).y), 1.5, 1e-12);

  const double R = 3.0, a = 1.0;
  const SimplexMesh tor = torus(R, a, 24, 12);
  EXPECT_VALID(tor);
  EXPECT_EQ(tor.numVertices(), 2u * 24 * 12);
  EXPECT_GT(signedVolume(tor), 0.0);
  for (VertexId v : tor.vertices()) {
    const Vec3 p = tor.position(v);
    EXPECT_NEAR(std::hypot(std::hypot(p.x, p.y) - R, p.z), a, 1e-12);
  }

  const SimplexMesh plane = planePatch(2.0, 1.0, 8, 5);
  EXPECT_VALID(plane);
  EXPECT_EQ(plane.numBoundaryFaces(), 1u);
  for (VertexId v : plane.vertices())
    EXPECT_EQ(plane.position(v).z, 0.0);

  EXPECT_THROW(geodesicSphere(0), InvalidInputError);
  EXPECT_THROW(geodesicSphere(3, -1.0), InvalidInputError);
  EXPECT_THROW(geodesicSphere(3, std::nan("")), InvalidInputError);
  EXPECT_THROW(torus(1.0, 2.0, 8, 8), InvalidInputError);
  EXPECT_THROW(cylinder(1.0, 1.0, 2, 1), InvalidInputError);
  EXPECT_THROW(planePatch(1.0, 0.0, 3, 3), InvalidInputError);
}
