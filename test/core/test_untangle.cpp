#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/triangulation.h>
#include <pcl_simplex/core/validation.h>
#include <pcl_simplex/core/bvh_intersection_finder.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pcl_simplex;

namespace {

std::size_t
crossingTriangles(const SimplexMesh& m, const IntersectionFinder& finder)
{
  const std::vector<std::uint8_t> flags = finder.intersectingTriangles(toTriangleMesh(m));
  return static_cast<std::size_t>(std::count(flags.begin(), flags.end(), 1));
}

} // namespace

TEST(Untangle, AFittedSphereHasNoCrossingsAndIsLeftAlone)
{
  const SimplexMesh sphere = geodesicSphere(6, 1.0);
  const BvhIntersectionFinder bvh;
  const IntersectionFinder* finder = &bvh;
  EXPECT_EQ(crossingTriangles(sphere, *finder), 0u);
  SimplexMesh m = sphere;
  const UntangleReport r = untangle(m, *finder);
  EXPECT_EQ(r.initial_triangles, 0u);
  EXPECT_EQ(r.passes, 0);
  EXPECT_EQ(m.positions(), sphere.positions());
}

TEST(Untangle, SmoothsAPatchPushedThroughTheOtherSideBack)
{
  // Push the cap around the north pole straight down through the sphere: it crosses the
  // southern hemisphere (a fold through the opposite sheet, as in a gap the fit was pulled into).
  SimplexMesh m = geodesicSphere(8, 1.0);
  const BvhIntersectionFinder bvh;
  const IntersectionFinder* finder = &bvh;
  for (VertexId v : m.vertices()) {
    Vec3& p = m.positions()[v.idx()];
    if (p.z > 0.9)
      p.z -= 1.95; // a small dent whose bottom pokes out below the south pole
  }
  const std::size_t before = crossingTriangles(m, *finder);
  ASSERT_GT(before, 0u);
  const std::vector<Vec3> start = m.positions();
  const std::size_t vertices = m.numVertices(), faces = m.numFaces();
  UntangleParams params;
  params.passes = 20;
  const UntangleReport r = untangle(m, *finder, params);
  EXPECT_EQ(r.initial_triangles, before);
  EXPECT_EQ(r.final_triangles, 0u);
  EXPECT_EQ(crossingTriangles(m, *finder), 0u);
  EXPECT_GE(r.passes, 1);
  // Connectivity untouched, positions finite, and the far side of the sphere did not move.
  EXPECT_TRUE(validate(m).ok());
  EXPECT_EQ(m.numVertices(), vertices);
  EXPECT_EQ(m.numFaces(), faces);
  for (VertexId v : m.vertices()) {
    const Vec3& p = m.positions()[v.idx()];
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    if (start[v.idx()].z > -0.3 && start[v.idx()].z < 0.3) {
      EXPECT_EQ(p, start[v.idx()]) << "vertex " << v.idx() << " on the equator moved";
    }
  }
}

TEST(Untangle, WithTangentPlanesPointsFlagsOnlyCrossingFacesThenSmooths)
{
  // The same dent with the tangent planes' face points: the faces of crossing triangles get the
  // surface point first (flagged for the output), then the smoothing removes what crosses still.
  SimplexMesh m = geodesicSphere(8, 1.0);
  const BvhIntersectionFinder bvh;
  for (VertexId v : m.vertices()) {
    Vec3& p = m.positions()[v.idx()];
    if (p.z > 0.9)
      p.z -= 1.95;
  }
  const std::vector<Vec3> start = m.positions();
  const auto crossing = [&](const SimplexMesh& mesh) {
    const std::vector<std::uint8_t> flags =
        bvh.intersectingTriangles(toTriangleMesh(mesh, TriangulationMode::FaceFan, nullptr, {}, FacePoints::TangentPlanes));
    return static_cast<std::size_t>(std::count(flags.begin(), flags.end(), 1));
  };
  const std::size_t before = crossing(m);
  ASSERT_GT(before, 0u);
  UntangleParams params;
  params.passes = 20;
  params.face_points = FacePoints::TangentPlanes;
  const UntangleReport r = untangle(m, bvh, params);
  EXPECT_EQ(r.initial_triangles, before);
  EXPECT_EQ(r.final_triangles, 0u);
  EXPECT_EQ(crossing(m), 0u); // the output triangulation honours the flags
  EXPECT_TRUE(validate(m).ok());
  const FaceProperty<std::uint8_t> flag = m.getFaceProperty<std::uint8_t>(kOnSurfaceFacesProperty);
  ASSERT_TRUE(flag);
  std::size_t flagged = 0;
  for (FaceId f : m.faces()) {
    if (flag[f] == 0)
      continue;
    ++flagged;
    // Only faces of the dent (pushed down to z < -0.95) or of the south cap it pokes through cross.
    bool low = false;
    for (DartId d : m.faceCycle(f))
      low = low || start[SimplexMesh::vertexOf(d).idx()].z < -0.7;
    EXPECT_TRUE(low) << "face " << f.idx();
  }
  EXPECT_EQ(flagged, r.on_surface_faces);
  EXPECT_GT(flagged, 0u);
}

namespace {

/** Searches the whole mesh every time (the interface's default for the candidate search). */
class FullSearch : public IntersectionFinder
{
public:
  std::vector<std::uint8_t> intersectingTriangles(const TriangleMesh& mesh) const override
  {
    ++calls;
    return BvhIntersectionFinder(1).intersectingTriangles(mesh);
  }
  mutable int calls = 0;
};

} // namespace

TEST(Untangle, SearchingOnlyAroundThePatchFindsWhatAFullSearchFinds)
{
  // After each pass the BVH finder tests only pairs touching the faces around the smoothed patch;
  // a finder that searches everything must see the same crossings, so both runs end identical.
  SimplexMesh a = geodesicSphere(8, 1.0);
  for (VertexId v : a.vertices()) {
    Vec3& p = a.positions()[v.idx()];
    if (p.z > 0.9)
      p.z -= 1.95;
    if (p.x > 0.93)
      p.x -= 1.9; // a second fold elsewhere
  }
  SimplexMesh b = a;
  UntangleParams params;
  params.passes = 20;
  params.iterations = 2; // slow smoothing: several passes, each with crossings left
  const FullSearch full;
  const UntangleReport ra = untangle(a, full, params);
  const UntangleReport rb = untangle(b, BvhIntersectionFinder(2), params);
  ASSERT_GE(ra.passes, 3);
  EXPECT_EQ(full.calls, ra.passes + 1);
  EXPECT_EQ(ra.passes, rb.passes);
  EXPECT_EQ(ra.initial_triangles, rb.initial_triangles);
  EXPECT_EQ(ra.final_triangles, rb.final_triangles);
  EXPECT_EQ(a.positions(), b.positions());
}

TEST(Untangle, RejectsParametersOutOfRange)
{
  SimplexMesh m = geodesicSphere(3, 1.0);
  const BvhIntersectionFinder bvh;
  const IntersectionFinder* finder = &bvh;
  UntangleParams bad;
  bad.passes = -1;
  EXPECT_THROW(untangle(m, *finder, bad), InvalidInputError);
  bad = UntangleParams{};
  bad.iterations = 0;
  EXPECT_THROW(untangle(m, *finder, bad), InvalidInputError);
  const std::vector<std::uint8_t> wrong(5, 0);
  EXPECT_THROW(facesOfTriangles(m, wrong), InvalidInputError);
}
