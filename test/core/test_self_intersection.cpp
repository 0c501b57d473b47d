#include <pcl_simplex/core/bvh_intersection_finder.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/self_intersection.h>
#include <pcl_simplex/core/triangle_triangle.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace pcl_simplex;

namespace {

TriangleMesh
twoTriangles(const std::vector<Vec3>& points, std::array<std::uint32_t, 3> a,
             std::array<std::uint32_t, 3> b)
{
  TriangleMesh m;
  m.points = points;
  m.triangles = {a, b};
  return m;
}

std::size_t
pairs(const TriangleMesh& m)
{
  return countSelfIntersections(m).pairs;
}

/** O(n^2) reference count with the same pair rule. */
std::size_t
bruteForcePairs(const TriangleMesh& m, double eps)
{
  std::size_t count = 0;
  for (std::uint32_t i = 0; i < m.triangles.size(); ++i)
    for (std::uint32_t j = i + 1; j < m.triangles.size(); ++j)
      count += meshTrianglesIntersect(m, i, j, eps) ? 1 : 0;
  return count;
}

/** Two icospheres of radius 1 (separate vertex sets), the second centred at (0.7, 0.2, 0.1): they
  * cross along a circle. */
TriangleMesh
overlappingSpheres(int level)
{
  TriangleMesh m = test::icosphere(level, 1.0);
  const TriangleMesh b = test::icosphere(level, 1.0, {0.7, 0.2, 0.1});
  const std::uint32_t off = static_cast<std::uint32_t>(m.points.size());
  m.points.insert(m.points.end(), b.points.begin(), b.points.end());
  for (auto t : b.triangles)
    m.triangles.push_back({{t[0] + off, t[1] + off, t[2] + off}});
  return m;
}

} // namespace

TEST(TriangleTriangle, CrossingTouchingAndDisjoint)
{
  const Vec3 a0{0, 0, 0}, a1{2, 0, 0}, a2{0, 2, 0};
  const double eps = 1e-12;
  // Piercing: a vertical triangle through the interior.
  EXPECT_TRUE(trianglesIntersect(a0, a1, a2, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {1, 1.5, 0.5}, eps));
  // Parallel, 0.1 above: disjoint.
  EXPECT_FALSE(trianglesIntersect(a0, a1, a2, {0, 0, 0.1}, {2, 0, 0.1}, {0, 2, 0.1}, eps));
  // Vertical triangle beside the hypotenuse, not reaching it.
  EXPECT_FALSE(trianglesIntersect(a0, a1, a2, {1.6, 1.6, -1}, {1.6, 1.6, 1}, {3, 3, 0}, eps));
  // Touching at a point of the edge counts (closed sets).
  EXPECT_TRUE(trianglesIntersect(a0, a1, a2, {1, 0, 0}, {1, -1, 1}, {1, -1, -1}, eps));
  // Coplanar overlap, coplanar containment, coplanar disjoint.
  EXPECT_TRUE(trianglesIntersect(a0, a1, a2, {1, 1, 0}, {3, 1, 0}, {1, 3, 0}, eps));
  EXPECT_TRUE(trianglesIntersect(a0, a1, a2, {0.2, 0.2, 0}, {0.5, 0.2, 0}, {0.2, 0.5, 0}, eps));
  EXPECT_FALSE(trianglesIntersect(a0, a1, a2, {1.1, 1.1, 0}, {3, 1.1, 0}, {1.1, 3, 0}, eps));
  // Segment tests.
  EXPECT_TRUE(segmentIntersectsTriangle({0.5, 0.5, 1}, {0.5, 0.5, -1}, a0, a1, a2, eps));
  EXPECT_FALSE(segmentIntersectsTriangle({0.5, 0.5, 1}, {0.5, 0.5, 0.1}, a0, a1, a2, eps));
  EXPECT_FALSE(segmentIntersectsTriangle({1.5, 1.5, 1}, {1.5, 1.5, -1}, a0, a1, a2, eps));
  EXPECT_TRUE(segmentIntersectsTriangle({-1, 1, 0}, {1, 1, 0}, a0, a1, a2, eps));
  // Nearly parallel segment: one end within eps of the plane but outside the triangle, the
  // crossing point (45 % along) inside it.
  EXPECT_TRUE(
      segmentIntersectsTriangle({-0.5, 0.5, -9e-13}, {1.5, 0.5, 1.1e-12}, a0, a1, a2, eps));
}

TEST(SelfIntersection, CrossingTrianglesIntersect)
{
  const TriangleMesh m = twoTriangles({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {1, 1.5, 0.5}},
                                      {{0, 1, 2}}, {{3, 4, 5}});
  const SelfIntersections s = countSelfIntersections(m);
  EXPECT_EQ(s.pairs, 1u);
  EXPECT_EQ(s.triangles, 2u);
  ASSERT_EQ(s.examples.size(), 1u);
  EXPECT_EQ(s.examples[0], (std::pair<std::uint32_t, std::uint32_t>(0, 1)));
}

TEST(SelfIntersection, DisjointTrianglesDoNot)
{
  EXPECT_EQ(pairs(twoTriangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0.5}, {1, 0, 0.5}, {0, 1, 0.5}},
                               {{0, 1, 2}}, {{3, 4, 5}})),
            0u);
}

TEST(SelfIntersection, EdgeSharingFanIsNotAnIntersection)
{
  // Shared edge (0, 1); opposite vertices on both sides (flat), bent (dihedral 90 degrees).
  const std::vector<Vec3> p = {{0, 0, 0},   {1, 0, 0},     {0.5, 1, 0},   {0.5, -1, 0},
                               {0.5, 0, 1}, {0.3, 0.5, 0}, {0.5, 1, 1e-3}};
  EXPECT_EQ(pairs(twoTriangles(p, {{0, 1, 2}}, {{1, 0, 3}})), 0u); // flat
  EXPECT_EQ(pairs(twoTriangles(p, {{0, 1, 2}}, {{1, 0, 4}})), 0u); // bent
  // A thin fin: the second face folded back to 1e-3 above the first, not touching it.
  EXPECT_EQ(pairs(twoTriangles(p, {{0, 1, 2}}, {{1, 0, 6}})), 0u);
  // Folded flat onto the first face: they overlap in area.
  EXPECT_EQ(pairs(twoTriangles(p, {{0, 1, 2}}, {{1, 0, 5}})), 1u);
}

TEST(SelfIntersection, VertexSharingTriangles)
{
  const std::vector<Vec3> p = {{0, 0, 0},   {2, 0, 0},     {0, 2, 0},    {-1, -1, 0},
                               {-1, -2, 0}, {1, 0.5, -1}, {1, 0.5, 1}};
  // Fan neighbours apart from each other: only vertex 0 in common.
  EXPECT_EQ(pairs(twoTriangles(p, {{0, 1, 2}}, {{0, 3, 4}})), 0u);
  // The second triangle's opposite edge (5, 6) pierces the first triangle.
  EXPECT_EQ(pairs(twoTriangles(p, {{0, 1, 2}}, {{0, 5, 6}})), 1u);
}

TEST(SelfIntersection, ClosedMeshesAreClean)
{
  EXPECT_EQ(pairs(test::icosphere(4)), 0u);
  EXPECT_EQ(pairs(test::torus(1.0, 0.3, 60, 24)), 0u);
  EXPECT_EQ(pairs(test::cube(8)), 0u);
}

TEST(SelfIntersection, OverlappingSpheresMatchBruteForce)
{
  // Two spheres (separate vertex sets) overlapping: the BVH count equals the O(n^2) count.
  const TriangleMesh m = overlappingSpheres(2);
  const double eps = 1e-9 * boundingBox(m).diagonal();
  const std::size_t expected = bruteForcePairs(m, eps);
  EXPECT_GT(expected, 20u); // the intersection curve is a circle crossing many faces
  EXPECT_EQ(countSelfIntersections(m, 1e-9, 1).pairs, expected);
  EXPECT_EQ(countSelfIntersections(m, 1e-9, 2).pairs, expected);
}

TEST(SelfIntersection, PushedVertexCrossesTheOtherSide)
{
  // Push one vertex of a sphere through the centre to the far side: its fan crosses faces there.
  TriangleMesh m = test::icosphere(3);
  m.points[0] = {-1.2 * m.points[0][0], -1.2 * m.points[0][1], -1.2 * m.points[0][2]};
  const double eps = 1e-9 * boundingBox(m).diagonal();
  const std::size_t found = pairs(m);
  EXPECT_GT(found, 0u);
  EXPECT_EQ(found, bruteForcePairs(m, eps));
}

TEST(SelfIntersection, BvhIntersectionFinderFlagsTheTrianglesOfIntersectingPairs)
{
  // The search untangle() is given flags exactly the triangles of countSelfIntersections()'s pairs.
  TriangleMesh m = test::icosphere(3);
  m.points[0] = {-1.2 * m.points[0][0], -1.2 * m.points[0][1], -1.2 * m.points[0][2]};
  const SelfIntersections s = countSelfIntersections(m);
  ASSERT_GT(s.triangles, 0u);
  const std::vector<std::uint8_t> flagged = BvhIntersectionFinder(2).intersectingTriangles(m);
  EXPECT_EQ(flagged, s.involved);
  EXPECT_EQ(static_cast<std::size_t>(std::count(flagged.begin(), flagged.end(), 1)), s.triangles);
  // A clean sphere: one entry per triangle, none set.
  const TriangleMesh clean = test::icosphere(3);
  const std::vector<std::uint8_t> none = BvhIntersectionFinder().intersectingTriangles(clean);
  EXPECT_EQ(none.size(), clean.triangles.size());
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}

TEST(SelfIntersection, TouchingCandidatesCountsExactlyThePairsWithACandidate)
{
  // Two overlapping spheres: with the triangles of the first sphere's upper half as candidates,
  // the count equals the O(n^2) count of intersecting pairs with at least one candidate, each once.
  const TriangleMesh m = overlappingSpheres(2);
  const std::uint32_t first = static_cast<std::uint32_t>(test::icosphere(2, 1.0).triangles.size());
  std::vector<std::uint8_t> candidates(m.triangles.size(), 0);
  for (std::uint32_t t = 0; t < first; ++t)
    candidates[t] = m.points[m.triangles[t][0]][2] > 0.0 ? 1 : 0;
  const double eps = 1e-9 * boundingBox(m).diagonal();
  std::size_t expected = 0, all = 0;
  std::vector<std::uint8_t> expected_involved(m.triangles.size(), 0);
  for (std::uint32_t i = 0; i < m.triangles.size(); ++i)
    for (std::uint32_t j = i + 1; j < m.triangles.size(); ++j)
      if (meshTrianglesIntersect(m, i, j, eps)) {
        ++all;
        if (candidates[i] || candidates[j]) {
          ++expected;
          expected_involved[i] = expected_involved[j] = 1;
        }
      }
  ASSERT_GT(expected, 5u);
  ASSERT_LT(expected, all); // some pairs have no candidate and must not be found
  for (int threads : {1, 2}) {
    const SelfIntersections s = countSelfIntersectionsTouching(m, candidates, 1e-9, threads);
    EXPECT_EQ(s.pairs, expected);
    EXPECT_EQ(s.involved, expected_involved);
  }
  // Every triangle a candidate: the full search.
  const std::vector<std::uint8_t> every(m.triangles.size(), 1);
  EXPECT_EQ(countSelfIntersectionsTouching(m, every).pairs, all);
  EXPECT_EQ(BvhIntersectionFinder(2).intersectingTriangles(m, every), countSelfIntersections(m).involved);
  EXPECT_THROW(countSelfIntersectionsTouching(m, std::vector<std::uint8_t>(3, 1)), InvalidInputError);
}

TEST(SelfIntersection, OneBvhPerThreadFindsTheSamePairsAsOne)
{
  // Above 2 x 4096 triangles a two-thread search builds a BVH per thread over slabs of the mesh;
  // the pairs must be those of the one-thread search over one BVH.
  const TriangleMesh m = overlappingSpheres(4);
  ASSERT_GT(m.triangles.size(), 2u * 4096u);
  const SelfIntersections one = countSelfIntersections(m, 1e-9, 1, 1000000);
  const SelfIntersections two = countSelfIntersections(m, 1e-9, 2, 1000000);
  EXPECT_GT(one.pairs, 100u);
  EXPECT_EQ(two.pairs, one.pairs);
  EXPECT_EQ(two.involved, one.involved);
  EXPECT_EQ(two.examples, one.examples);
  std::vector<std::uint8_t> half(m.triangles.size(), 0);
  for (std::size_t t = 0; t < half.size(); t += 2)
    half[t] = 1;
  EXPECT_EQ(countSelfIntersectionsTouching(m, half, 1e-9, 2).involved,
            countSelfIntersectionsTouching(m, half, 1e-9, 1).involved);
}
