#include "support/fixtures.h"
#include "test_meshes.h"

#include <pcl_simplex/core/bvh_intersection_finder.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/plane_start.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/triangulation.h>

#include <algorithm>
#include <cmath>

using namespace pcl_simplex;

TEST(PlaneStart, PrincipalExtentOfARotatedRectangle)
{
  // A 4 x 1 grid rotated about z: the axes follow it, the extents are its sides.
  const double a = 0.6;
  std::vector<Vec3> pts;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 10; ++j) {
      const double x = 0.1 * i - 2.0, y = 0.1 * j - 0.5;
      pts.push_back({std::cos(a) * x - std::sin(a) * y + 3.0, std::sin(a) * x + std::cos(a) * y, 1.0});
    }
  const PrincipalExtent pe = principalExtent(pts);
  EXPECT_NEAR(pe.extent[0], 4.0, 1e-9);
  EXPECT_NEAR(pe.extent[1], 1.0, 1e-9);
  EXPECT_NEAR(pe.extent[2], 0.0, 1e-9);
  EXPECT_NEAR(std::abs(dot(pe.axis[0], Vec3{std::cos(a), std::sin(a), 0.0})), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(pe.axis[2].z), 1.0, 1e-9);
  std::vector<Vec3> line;
  for (int i = 0; i < 50; ++i)
    line.push_back({0.1 * i, 0.2 * i, -0.3 * i});
  EXPECT_THROW(planeOverPoints(line, 100), InvalidInputError);
}

TEST(PlaneStart, AFlatCloudGivesAFlatOpenPatchWithoutCrossings)
{
  // A flat 50 x 50 grid (the degenerate input of the tools): the fit starts from a plane (the data
  // encloses no volume), stays open and flat, covers the grid and does not cross itself.
  std::vector<Vec3> grid;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j)
      grid.push_back({0.02 * i, 0.02 * j, 0.0});
  ReconstructionParams p;
  p.max_vertices = 2000;
  const ReconstructionResult r = reconstructSurface(grid, p);
  EXPECT_EQ(r.start, InitialShape::Plane);
  EXPECT_VALID(r.mesh);
  EXPECT_FALSE(r.mesh.isClosed());
  EXPECT_EQ(r.untangled.final_triangles, 0u);
  double worst = 0.0;
  for (VertexId v : r.mesh.vertices())
    worst = std::max(worst, std::abs(r.mesh.position(v).z));
  EXPECT_LT(worst, 1e-6) << "off the plane";
  const TriangleMesh t = toTriangleMesh(r.mesh);
  const auto crossing = BvhIntersectionFinder().intersectingTriangles(t);
  EXPECT_EQ(std::count(crossing.begin(), crossing.end(), 1), 0);
  // Covers the grid: every grid point within a spacing of the patch's vertices or face points.
  std::size_t far = 0;
  for (const Vec3& g : grid) {
    double best = 1e300;
    for (const Vec3& q : t.points)
      best = std::min(best, squaredNorm(q - g));
    far += std::sqrt(best) > 0.03;
  }
  EXPECT_LT(far, grid.size() / 100);
}

TEST(PlaneStart, TooFewOrCollinearPointsAreRefused)
{
  std::vector<Vec3> few;
  for (int i = 0; i < 5; ++i)
    few.push_back({double(i), double(i * i), 0.5 * i});
  EXPECT_THROW(reconstructSurface(few, ReconstructionParams{}), InvalidInputError);
  std::vector<Vec3> line;
  for (int i = 0; i < 100; ++i)
    line.push_back({0.1 * i, 0.0, 0.0});
  EXPECT_THROW(reconstructSurface(line, ReconstructionParams{}), InvalidInputError);
}

namespace {

/** Depth (z) of the test scene seen by a camera at the origin looking along +z: a tilted wall
 *  z = 2 + 0.3 x, and a box in front of it for x > 0.2 (z lower by 0.5): a depth step. */
double
sceneDepth(double u, double /*v*/)
{
  // Along the ray (u, v, 1): the wall gives z = 2 + 0.3 u z, i.e. z = 2 / (1 - 0.3 u).
  const double wall = 2.0 / (1.0 - 0.3 * u);
  return u > 0.2 ? wall - 0.5 : wall;
}

} // namespace

TEST(PlaneStart, ASingleViewGetsASheetOverTheSensorsDirections)
{
  // A 120 x 120 range image of the scene; the sheet lies on it along the rays, faces the camera
  // and does not cross itself, although the scene has a depth step.
  std::vector<Vec3> pts;
  for (int i = 0; i < 120; ++i)
    for (int j = 0; j < 120; ++j) {
      const double u = -0.5 + i / 119.0, v = -0.4 + 0.8 * j / 119.0;
      const double z = sceneDepth(u, v);
      pts.push_back({u * z, v * z, z});
    }
  SheetView view = SheetView::Plane;
  const SimplexMesh sheet = sheetOverPoints(pts, 1500, {0, 0, 0}, &view);
  EXPECT_EQ(view, SheetView::Sensor);
  EXPECT_TRUE(validate(sheet).ok());
  EXPECT_NEAR(static_cast<double>(sheet.numVertices()), 1500.0, 150.0);
  const double cell = 1.0 / std::sqrt(sheet.numVertices() / 2.0); // about one grid cell in u
  std::size_t inner = 0, facing = 0;
  for (VertexId w : sheet.vertices()) {
    const Vec3 p = sheet.position(w);
    ASSERT_GT(p.z, 0.0);
    const double u = p.x / p.z, v = p.y / p.z;
    // Away from the step (two cells) and the image border, the vertex is on the scene along its ray.
    if (std::abs(u - 0.2) > 2 * cell && u > -0.5 + 2 * cell && u < 0.5 - 2 * cell && std::abs(v) < 0.4 - 2 * cell) {
      ++inner;
      EXPECT_NEAR(p.z, sceneDepth(u, v), 1e-2) << "u " << u << " v " << v;
    }
    if (!sheet.isBoundaryVertex(w) && dot(vertexGeometry(sheet, w).normal, Vec3{0, 0, 0} - p) > 0.0)
      ++facing;
  }
  EXPECT_GT(inner, sheet.numVertices() / 2);
  EXPECT_GT(facing, 9 * sheet.numVertices() / 10); // outward = toward the camera
  const std::vector<std::uint8_t> crossing =
    BvhIntersectionFinder(1).intersectingTriangles(toTriangleMesh(sheet, TriangulationMode::FaceFan));
  EXPECT_EQ(std::count(crossing.begin(), crossing.end(), std::uint8_t(1)), 0);

  // The same points seen from among them (the viewpoint at their centre): no cone of directions
  // holds them, so the sheet is the principal-plane patch, facing that viewpoint.
  const PrincipalExtent pe = principalExtent(pts);
  sheetOverPoints(pts, 500, pe.centre, &view);
  EXPECT_EQ(view, SheetView::Plane);
}

namespace {

/** Of n points on the unit sphere (test::fibonacciSphere()), those with z below zmax: a closed
  * object with a hole no scan saw. */
std::vector<Vec3>
openSpherePoints(int n, double zmax)
{
  std::vector<Vec3> pts;
  for (const Vec3& p : test::fibonacciSphere(n))
    if (p.z < zmax)
      pts.push_back(p);
  return pts;
}

} // namespace

TEST(PlaneStart, LayeredShareTellsAHeightFieldFromAnOpenClosedObject)
{
  // A height field with a steep wall: two terraces 0.5 apart joined by a vertical wall, sampled as
  // densely as the terraces. No point lies behind another along the normal but the wall's, each
  // within a sample of the next: near 0.
  std::vector<Vec3> terraces;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j)
      terraces.push_back({0.05 * i, 0.05 * j, i < 30 ? 0.0 : 0.5});
  for (int k = 1; k < 10; ++k)
    for (int j = 0; j < 60; ++j)
      terraces.push_back({0.05 * 29.5, 0.05 * j, 0.05 * k});
  EXPECT_LT(layeredShare(terraces), 0.05);
  // A sphere without its top third: its far side lies behind its near side along any axis, about
  // half of the points (the hole leaves the lower cap unhidden, so a bit less).
  const double share = layeredShare(openSpherePoints(20000, 1.0 / 3.0));
  EXPECT_GT(share, 0.3);
  EXPECT_LT(share, 0.55);
  std::vector<Vec3> line;
  for (int i = 0; i < 50; ++i)
    line.push_back({0.1 * i, 0.2 * i, -0.3 * i});
  EXPECT_THROW(layeredShare(line), InvalidInputError);
}

TEST(PlaneStart, AnOpenScanOfAClosedObjectStartsFromASphere)
{
  // The unit sphere without its top third, seen from its centre (no single view): the envelope
  // cannot close a hole that wide, the points are no height field, so the fit starts from a sphere,
  // not a plane patch, and lands on the sphere, open where the data is missing.
  const std::vector<Vec3> pts = openSpherePoints(12000, 1.0 / 3.0);
  ReconstructionParams p;
  p.max_vertices = 3000;
  const ReconstructionResult r = reconstructSurface(pts, p);
  ASSERT_NE(r.start, InitialShape::Envelope) << "the envelope closed the hole: the case tests nothing";
  EXPECT_EQ(r.start, InitialShape::Sphere);
  EXPECT_VALID(r.mesh);
  EXPECT_FALSE(r.mesh.isClosed());
  double mean = 0.0;
  for (VertexId v : r.mesh.vertices())
    mean += std::abs(norm(r.mesh.position(v)) - 1.0);
  EXPECT_LT(mean / r.mesh.numVertices(), 0.01);
}
