#include "support/fixtures.h"

#include <pcl_simplex/core/border_points.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/end_contours.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/triangulation.h>

#include <gtest/gtest.h>

#include <random>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

using namespace pcl_simplex;

namespace {

/** Points on the sphere of radius R at polar angles up to max_polar (a cap seen from +z). */
std::vector<Vec3>
sphereCap(double R, double max_polar, int rings, int per_ring)
{
  std::vector<Vec3> pts{{0, 0, R}};
  for (int i = 1; i <= rings; ++i) {
    const double t = max_polar * i / rings;
    for (int k = 0; k < per_ring; ++k) {
      const double a = 2.0 * kPi * k / per_ring;
      pts.push_back({R * std::sin(t) * std::cos(a), R * std::sin(t) * std::sin(a), R * std::cos(t)});
    }
  }
  return pts;
}

double
distanceToSet(const Vec3& p, const std::vector<Vec3>& pts)
{
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& q : pts)
    best = std::min(best, norm(q - p));
  return best;
}

} // namespace

TEST(MissingData, SpacingOfAGridIsItsStep)
{
  std::vector<Vec3> grid;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 30; ++j)
      grid.push_back({0.25 * i, 0.25 * j, 1.0});
  EXPECT_NEAR(medianPointSpacing(grid), 0.25, 1e-12);
  EXPECT_NEAR(medianPointSpacing(grid, 50), 0.25, 1e-12); // sampled
}

TEST(MissingData, SpacingEdgeCases)
{
  EXPECT_EQ(medianPointSpacing({}), 0.0);
  EXPECT_EQ(medianPointSpacing({{1, 2, 3}}), 0.0);
  EXPECT_EQ(medianPointSpacing({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}), 0.0); // duplicates count
  EXPECT_NEAR(medianPointSpacing({{0, 0, 0}, {0, 0, 2}}), 2.0, 1e-12);
  EXPECT_THROW(medianPointSpacing({{0, 0, 0}, {std::nan(""), 0, 0}}), InvalidInputError);
}

TEST(MissingData, FlagsExactlyTheFacesWithoutNearbyData)
{
  const double R = 2.0;
  const SimplexMesh m = geodesicSphere(8, R);
  const std::vector<Vec3> data = sphereCap(R, 2.0, 60, 120); // no data below polar angle 2 rad
  const BruteForceClosestPoint query(data);
  const double gap = 0.2;
  const std::vector<std::uint8_t> away = facesAwayFromData(m, query, gap);
  ASSERT_EQ(away.size(), m.faceCapacity());
  std::size_t flagged = 0;
  for (FaceId f : m.faces()) {
    const double d = distanceToSet(facePoint(m, f), data);
    if (away[f.idx()]) {
      ++flagged;
      EXPECT_GT(d, gap) << "face " << f.idx();
    }
    else
      EXPECT_LE(d, gap) << "face " << f.idx();
  }
  EXPECT_GT(flagged, 10u);
  EXPECT_LT(flagged, m.numFaces() / 2);
  EXPECT_THROW(facesAwayFromData(m, query, 0.0), InvalidInputError);
  EXPECT_THROW(facesAwayFromData(m, query, std::nan("")), InvalidInputError);
}

TEST(MissingData, LeavingOutFacesGivesAManifoldWithOneBoundaryLoop)
{
  const double R = 2.0;
  SimplexMesh m = geodesicSphere(8, R);
  const BruteForceClosestPoint query(sphereCap(R, 2.0, 60, 120));
  const std::vector<std::uint8_t> away_flags = facesAwayFromData(m, query, 0.2);
  const FaceProperty<std::uint8_t> away = m.addFaceProperty<std::uint8_t>("f:away", 0);
  away.vector() = away_flags;
  const TriangleMesh t = toTriangleMesh(m, TriangulationMode::FaceFan, nullptr, away);
  const TriangleMeshTopology c = checkTriangleMesh(t);
  EXPECT_GT(c.boundary_edges, 0u);
  EXPECT_EQ(c.non_manifold_edges, 0u);
  EXPECT_EQ(c.non_manifold_vertices, 0u);
  EXPECT_EQ(c.inconsistent_edges, 0u);
  EXPECT_EQ(c.unreferenced_vertices, 0u);
  // The remaining cap is a disc: V - E + F = 1.
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& tri : t.triangles)
    for (int k = 0; k < 3; ++k)
      edges.insert(std::minmax(tri[k], tri[(k + 1) % 3]));
  EXPECT_EQ(static_cast<long>(t.points.size()) - static_cast<long>(edges.size()) + static_cast<long>(t.triangles.size()), 1);
  // Without flags nothing changes; flags in Dual mode are rejected.
  EXPECT_EQ(toTriangleMesh(m).triangles.size(), 2 * m.numEdges());
  EXPECT_THROW(toTriangleMesh(m, TriangulationMode::Dual, nullptr, away), InvalidInputError);
}

TEST(MissingData, IsolatedVoidsStayClosed)
{
  const double R = 2.0;
  const SimplexMesh m = geodesicSphere(8, R);
  const FaceId hole = *m.faces().begin();
  const Vec3 c = facePoint(m, hole);
  std::vector<Vec3> data;
  for (const Vec3& p : sphereCap(R, kPi, 120, 240))
    if (norm(p - c) > 0.25)
      data.push_back(p);
  const BruteForceClosestPoint query(data);
  const std::vector<std::uint8_t> single = facesAwayFromData(m, query, 0.2, 1);
  EXPECT_EQ(single[hole.idx()], 1);
  EXPECT_LE(std::count(single.begin(), single.end(), 1), 2);
  const std::vector<std::uint8_t> regions = facesAwayFromData(m, query, 0.2); // min_region 3
  EXPECT_EQ(std::count(regions.begin(), regions.end(), 1), 0);
}

TEST(MissingData, SmallHolesWiderThanTheVoidDistanceOpen)
{
  const double R = 2.0;
  const SimplexMesh m = geodesicSphere(8, R);
  const FaceId hole = *m.faces().begin();
  const Vec3 c = facePoint(m, hole);
  auto dataWithout = [&](double radius) {
    std::vector<Vec3> data;
    for (const Vec3& p : sphereCap(R, kPi, 120, 240))
      if (norm(p - c) > radius)
        data.push_back(p);
    return data;
  };
  auto flagged = [](const std::vector<std::uint8_t>& f) { return std::count(f.begin(), f.end(), 1); };
  // A hole of radius 0.4 flags fewer than 3 faces: closed by the region rule alone, open when a
  // face point is farther than the void distance 0.3 from the data.
  const BruteForceClosestPoint big(dataWithout(0.4));
  ASSERT_LE(flagged(facesAwayFromData(m, big, 0.2, 1)), 2);
  EXPECT_EQ(flagged(facesAwayFromData(m, big, 0.2)), 0);
  const std::vector<std::uint8_t> open = facesAwayFromData(m, big, 0.2, 3, 0.3);
  EXPECT_EQ(open[hole.idx()], 1);
  EXPECT_EQ(open, facesAwayFromData(m, big, 0.2, 1)); // the whole small region opens
  // A void of radius 0.25 (face point within 0.3 of the data) stays closed.
  const BruteForceClosestPoint small(dataWithout(0.25));
  EXPECT_EQ(flagged(facesAwayFromData(m, small, 0.2, 3, 0.3)), 0);
  // A void distance at or below max_distance changes nothing; negative or NaN is an error.
  EXPECT_EQ(flagged(facesAwayFromData(m, big, 0.2, 3, 0.2)), 0);
  EXPECT_THROW(facesAwayFromData(m, big, 0.2, 3, -1.0), InvalidInputError);
  EXPECT_THROW(facesAwayFromData(m, big, 0.2, 3, std::nan("")), InvalidInputError);
}

TEST(EndContours, AZoneBecomesAHoleAndTheRestKeepsItsIds)
{
  SimplexMesh m = geodesicSphere(6, 1.0);
  VertexProperty<VertexId> self = m.addVertexProperty<VertexId>("v:self");
  for (VertexId v : m.vertices())
    self[v] = v;
  // A polar cap of faces as the zone.
  std::vector<std::uint8_t> zone(m.faceCapacity(), 0);
  std::size_t zone_faces = 0;
  for (FaceId f : m.faces())
    if (faceCentroid(m, f).z > 0.8) {
      zone[f.idx()] = 1;
      ++zone_faces;
    }
  ASSERT_GT(zone_faces, 5u);
  const ZoneOpening z = openZones(m, zone);
  EXPECT_VALID(m);
  EXPECT_EQ(z.zones, 1u);
  EXPECT_EQ(z.holes, 1u);
  EXPECT_EQ(z.kept_closed, 0u);
  EXPECT_EQ(m.numBoundaryFaces(), 1u);
  const auto t = validate(m).topology;
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus, 0);
  // Every surviving vertex lies off the zone's interior, keeps its id and properties, and every
  // remaining surface face lies outside the zone.
  for (VertexId v : m.vertices()) {
    EXPECT_EQ(self[v], v);
    EXPECT_LT(m.position(v).z, 0.95);
  }
  for (FaceId f : m.faces()) {
    if (!m.isBoundary(f)) {
      EXPECT_LT(faceCentroid(m, f).z, 0.85);
    }
  }
  // A zone next to that hole grows it: still one hole, now wider.
  std::vector<std::uint8_t> next(m.faceCapacity(), 0);
  for (FaceId f : m.faces())
    if (!m.isBoundary(f) && faceCentroid(m, f).z > 0.6)
      next[f.idx()] = 1;
  const ZoneOpening again = openZones(m, next);
  EXPECT_VALID(m);
  EXPECT_EQ(again.kept_closed, 0u);
  EXPECT_EQ(again.holes, 0u);
  EXPECT_EQ(m.numBoundaryFaces(), 1u);
  for (FaceId f : m.faces()) {
    if (!m.isBoundary(f)) {
      EXPECT_LT(faceCentroid(m, f).z, 0.65);
    }
  }
}

TEST(EndContours, BorderPointsAreWhereTheScanEnds)
{
  // A unit sphere sampled below z = 0.5: the points with z close to 0.5 are the border.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  while (pts.size() < 20000) {
    const Vec3 p = normalized(Vec3{g(rng), g(rng), g(rng)});
    if (p.z < 0.5)
      pts.push_back(p);
  }
  const std::vector<std::uint8_t> border = findBorderPoints(pts);
  std::size_t near_rim = 0, rim_flagged = 0, flagged_far = 0;
  const double spacing = medianPointSpacing(pts);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool rim = pts[i].z > 0.5 - 1.0 * spacing;
    near_rim += rim;
    rim_flagged += rim && border[i];
    flagged_far += border[i] && pts[i].z < 0.5 - 4.0 * spacing;
  }
  EXPECT_GT(rim_flagged, 9 * near_rim / 10) << "points within a spacing of the rim are border points";
  EXPECT_LT(flagged_far, pts.size() / 200) << "points far from the rim are not (at most 0.5 %)";
  EXPECT_THROW(findBorderPoints(pts, 2), InvalidInputError);
}

TEST(EndContours, TheHoleOfAFitFollowsTheBorderOfTheData)
{
  // The fit of a sphere sampled below z = 0.5 opens the cap and fits its contour to the rim:
  // every contour vertex ends near the circle z = 0.5, radius sqrt(0.75).
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  while (pts.size() < 12000) {
    const Vec3 p = normalized(Vec3{g(rng), g(rng), g(rng)});
    if (p.z < 0.5)
      pts.push_back(p);
  }
  ReconstructionParams params;
  params.approach.start = InitialShape::Sphere; // a closed model, opened where there is no data
  params.max_vertices = 3000;
  params.dynamics.iterations = 120;
  // The mean distance of the hole's contour vertices to the rim, and the mesh's mean edge length.
  auto contourToRim = [&](const ReconstructionResult& r, double& edge) {
    edge = meanEdgeLength(r.mesh);
    double mean = 0.0;
    std::size_t n = 0;
    for (VertexId v : r.mesh.vertices())
      if (r.mesh.isBoundaryVertex(v)) {
        const Vec3 p = r.mesh.position(v);
        mean += std::hypot(std::hypot(p.x, p.y) - std::sqrt(0.75), p.z - 0.5);
        ++n;
      }
    EXPECT_GT(n, 10u);
    return n > 0 ? mean / static_cast<double>(n) : 1e9;
  };
  const ReconstructionResult r = reconstructSurface(pts, params);
  EXPECT_VALID(r.mesh);
  ASSERT_EQ(r.mesh.numBoundaryFaces(), 1u);
  params.cleanup.contour_iterations = 0;
  const ReconstructionResult unfitted = reconstructSurface(pts, params);
  ASSERT_EQ(unfitted.mesh.numBoundaryFaces(), 1u);
  double edge = 0.0, edge0 = 0.0;
  const double fitted = contourToRim(r, edge), left = contourToRim(unfitted, edge0);
  // The contour lies on the rim up to the mesh's resolution, fitted or not (measured: the 40
  // iterations of contour fitting leave it about as far as the border of the removed faces was,
  // 0.57 against 0.38 edge lengths: at this resolution the cut border is already on the rim).
  EXPECT_LT(fitted, 0.6 * edge) << "edge " << edge;
  EXPECT_LT(left, 0.6 * edge0) << "edge " << edge0;
}
