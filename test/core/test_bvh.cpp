#include <pcl_simplex/core/bvh.h>
#include <pcl_simplex/core/point_triangle.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace pcl_simplex;
using pcl_simplex::test::unitRandom;

namespace {

/** Triangle soup of n random triangles of size ~size in the unit cube. */
TriangleMesh
randomSoup(std::size_t n, double size, std::uint64_t seed)
{
  TriangleMesh mesh;
  std::uint64_t k = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const Vec3 c{unitRandom(seed, k++), unitRandom(seed, k++), unitRandom(seed, k++)};
    for (int v = 0; v < 3; ++v)
      mesh.points.push_back({c[0] + size * (unitRandom(seed, k++) - 0.5),
                             c[1] + size * (unitRandom(seed, k++) - 0.5),
                             c[2] + size * (unitRandom(seed, k++) - 0.5)});
    const std::uint32_t b = static_cast<std::uint32_t>(3 * t);
    mesh.triangles.push_back({{b, b + 1, b + 2}});
  }
  return mesh;
}

struct Brute
{
  double d2;
  std::uint32_t triangle;
};

Brute
bruteForce(const TriangleMesh& mesh, const Vec3& p)
{
  Brute best{1e300, 0};
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const double d2 = squaredDistancePointTriangle(p, mesh.points[tri[0]], mesh.points[tri[1]],
                                                   mesh.points[tri[2]]);
    if (d2 < best.d2)
      best = {d2, t};
  }
  return best;
}

void
expectMatchesBruteForce(const TriangleMesh& mesh, std::uint64_t seed, double lo, double hi, int queries)
{
  TriangleBvh bvh;
  bvh.build(mesh);
  ASSERT_EQ(bvh.size(), mesh.triangles.size());
  std::uint32_t hint = ClosestPointResult::kNoTriangle;
  for (int q = 0; q < queries; ++q) {
    const Vec3 p{lo + (hi - lo) * unitRandom(seed, 3 * q), lo + (hi - lo) * unitRandom(seed, 3 * q + 1),
                 lo + (hi - lo) * unitRandom(seed, 3 * q + 2)};
    const Brute ref = bruteForce(mesh, p);
    const ClosestPointResult r = bvh.closestPoint(p);
    ASSERT_NE(r.triangle, ClosestPointResult::kNoTriangle);
    // Same exact function evaluated on the same triangle: the minimum is bit-identical, though on
    // ties another triangle at the same distance may be returned.
    EXPECT_DOUBLE_EQ(r.squared_distance, ref.d2) << "query " << q;
    const auto& tri = mesh.triangles[r.triangle];
    EXPECT_DOUBLE_EQ(squaredDistancePointTriangle(p, mesh.points[tri[0]], mesh.points[tri[1]],
                                           mesh.points[tri[2]]),
              r.squared_distance);
    EXPECT_NEAR(squaredDistance(p, r.point), r.squared_distance, 1e-12 * (1 + ref.d2));
    // A hint (here a random, usually bad one, or the previous answer) never changes the answer.
    const ClosestPointResult with_hint = bvh.closestPoint(p, 1e300, hint);
    EXPECT_DOUBLE_EQ(with_hint.squared_distance, ref.d2);
    hint = static_cast<std::uint32_t>((q * 7919u) % mesh.triangles.size());
  }
}

} // namespace

TEST(Bvh, ClosestPointEqualsBruteForceOnRandomSoup)
{
  expectMatchesBruteForce(randomSoup(3000, 0.1, 11), 12, -0.5, 1.5, 2000);
}

TEST(Bvh, ClosestPointEqualsBruteForceOnLargeAndSmallTriangles)
{
  // Very unequal sizes stress the SAH splits and the pruning bound.
  TriangleMesh mesh = randomSoup(1000, 0.01, 21);
  const TriangleMesh big = randomSoup(30, 1.5, 22);
  const std::uint32_t offset = static_cast<std::uint32_t>(mesh.points.size());
  mesh.points.insert(mesh.points.end(), big.points.begin(), big.points.end());
  for (auto t : big.triangles)
    mesh.triangles.push_back({{t[0] + offset, t[1] + offset, t[2] + offset}});
  expectMatchesBruteForce(mesh, 23, -1.0, 2.0, 1500);
}

TEST(Bvh, ClosestPointEqualsBruteForceOnClosedMesh)
{
  // Queries inside, on and outside a bumpy torus (many near-ties between adjacent faces).
  const TriangleMesh mesh = test::bumpyTorus(1.0, 0.3, 60, 30, 0.05, 5, 3);
  expectMatchesBruteForce(mesh, 31, -1.5, 1.5, 1500);
}

TEST(Bvh, DuplicateCentroidsAndTinyMeshes)
{
  // All triangles share the same centroid: no split separates them.
  TriangleMesh mesh;
  for (int i = 0; i < 40; ++i) {
    const double s = 0.1 + 0.05 * i;
    const std::uint32_t b = static_cast<std::uint32_t>(mesh.points.size());
    mesh.points.push_back({-s, -s, 0.01 * i});
    mesh.points.push_back({2 * s, -s, 0.01 * i});
    mesh.points.push_back({-s, 2 * s, 0.01 * i});
    mesh.triangles.push_back({{b, b + 1, b + 2}});
  }
  expectMatchesBruteForce(mesh, 41, -2.0, 2.0, 300);
  TriangleMesh one;
  one.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.triangles = {{{0, 1, 2}}};
  expectMatchesBruteForce(one, 42, -2.0, 2.0, 50);
}

TEST(Bvh, BoundAndSubsetAndEmpty)
{
  const TriangleMesh mesh = test::icosphere(2);
  TriangleBvh bvh;
  bvh.build(mesh);
  // The origin is ~0.99 from every face: nothing within 0.5.
  EXPECT_EQ(bvh.closestPoint({0, 0, 0}, 0.25).triangle, ClosestPointResult::kNoTriangle);
  EXPECT_NE(bvh.closestPoint({0, 0, 0}, 1.0).triangle, ClosestPointResult::kNoTriangle);

  // Only even triangles: results are original ids and even.
  std::vector<std::uint32_t> even;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); t += 2)
    even.push_back(t);
  TriangleBvh half;
  half.build(mesh, even);
  EXPECT_EQ(half.size(), even.size());
  for (int q = 0; q < 100; ++q) {
    const Vec3 p{2 * unitRandom(5, 3 * q) - 1, 2 * unitRandom(5, 3 * q + 1) - 1, 2 * unitRandom(5, 3 * q + 2) - 1};
    EXPECT_EQ(half.closestPoint(p).triangle % 2, 0u);
  }

  TriangleBvh empty;
  empty.build(TriangleMesh());
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.closestPoint({0, 0, 0}).triangle, ClosestPointResult::kNoTriangle);
  EXPECT_EQ(empty.depth(), 0);
  // A balanced-ish tree: depth stays logarithmic.
  EXPECT_LT(bvh.depth(), 30);
}

TEST(Bvh, OverlappingTrianglesEqualsBruteForce)
{
  const TriangleMesh mesh = randomSoup(2000, 0.08, 51);
  TriangleBvh bvh;
  bvh.build(mesh);
  std::vector<std::uint32_t> found;
  for (int q = 0; q < 200; ++q) {
    Vec3 lo, hi;
    for (int k = 0; k < 3; ++k) {
      const double c = unitRandom(52, 6 * q + k), w = 0.2 * unitRandom(52, 6 * q + 3 + k);
      lo[k] = c - w;
      hi[k] = c + w;
    }
    found.clear();
    bvh.overlappingTriangles(lo, hi, found);
    std::sort(found.begin(), found.end());
    std::vector<std::uint32_t> expected;
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      bool overlap = true;
      for (int k = 0; k < 3; ++k) {
        double tlo = 1e300, thi = -1e300;
        for (int v = 0; v < 3; ++v) {
          tlo = std::min(tlo, mesh.points[mesh.triangles[t][v]][k]);
          thi = std::max(thi, mesh.points[mesh.triangles[t][v]][k]);
        }
        overlap = overlap && tlo <= hi[k] && thi >= lo[k];
      }
      if (overlap)
        expected.push_back(t);
    }
    EXPECT_EQ(found, expected);
  }
}
