#include <pcl_simplex/core/point_triangle.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace pcl_simplex;
using pcl_simplex::test::unitRandom;

namespace {

Vec3
randomPoint(std::uint64_t seed, std::uint64_t i, double lo = -1.0, double hi = 1.0)
{
  return {lo + (hi - lo) * unitRandom(seed, 3 * i), lo + (hi - lo) * unitRandom(seed, 3 * i + 1),
          lo + (hi - lo) * unitRandom(seed, 3 * i + 2)};
}

/** Independent reference: project on the plane and keep the projection if its barycentric
 * coordinates are all >= 0, otherwise take the best of the three closest points on the edges. */
double
referenceSquaredDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  const Vec3 n = cross(b - a, c - a);
  const double n2 = dot(n, n);
  const Vec3 q = (-dot(p - a, n) / n2) * n + p;
  const double wa = dot(cross(b - q, c - q), n) / n2;
  const double wb = dot(cross(c - q, a - q), n) / n2;
  const double wc = dot(cross(a - q, b - q), n) / n2;
  if (wa >= 0.0 && wb >= 0.0 && wc >= 0.0)
    return squaredDistance(p, q);
  double best = squaredDistance(p, closestPointOnSegment(p, a, b));
  best = std::min(best, squaredDistance(p, closestPointOnSegment(p, b, c)));
  best = std::min(best, squaredDistance(p, closestPointOnSegment(p, c, a)));
  return best;
}

} // namespace

TEST(PointTriangle, MatchesReferenceOnRandomPointsAndTriangles)
{
  int regions[7] = {};
  for (std::uint64_t k = 0; k < 20000; ++k) {
    const Vec3 a = randomPoint(1, 4 * k), b = randomPoint(1, 4 * k + 1), c = randomPoint(1, 4 * k + 2);
    const Vec3 p = randomPoint(1, 4 * k + 3, -2.0, 2.0);
    TriangleRegion region;
    const Vec3 q = closestPointOnTriangle(p, a, b, c, &region);
    ++regions[static_cast<int>(region)];
    const double d2 = squaredDistance(p, q);
    const double ref = referenceSquaredDistance(p, a, b, c);
    // Two exact algorithms in double precision: agree to rounding (scale of the coordinates ~4).
    EXPECT_NEAR(d2, ref, 1e-12 * (1.0 + ref)) << "case " << k;
    // The returned point lies on the triangle.
    EXPECT_LT(referenceSquaredDistance(q, a, b, c), 1e-20);
  }
  // Random points with a point box twice the triangle box visit every region.
  for (int r = 0; r < 7; ++r)
    EXPECT_GT(regions[r], 100) << "region " << r;
}

TEST(PointTriangle, NeverAboveDenseSamplingAndCloseToItsMinimum)
{
  // Brute force over a barycentric grid of spacing 1/200: the true minimum is <= every grid value
  // and >= (grid minimum - grid cell diameter).
  for (std::uint64_t k = 0; k < 50; ++k) {
    const Vec3 a = randomPoint(2, 4 * k), b = randomPoint(2, 4 * k + 1), c = randomPoint(2, 4 * k + 2);
    const Vec3 p = randomPoint(2, 4 * k + 3, -2.0, 2.0);
    const double d = std::sqrt(squaredDistancePointTriangle(p, a, b, c));
    const int n = 200;
    double grid_min = 1e300;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n, w = 1.0 - u - v;
        const Vec3 x{w * a[0] + u * b[0] + v * c[0], w * a[1] + u * b[1] + v * c[1],
                     w * a[2] + u * b[2] + v * c[2]};
        grid_min = std::min(grid_min, std::sqrt(squaredDistance(p, x)));
      }
    const double cell = std::sqrt(std::max(
                            {squaredDistance(a, b), squaredDistance(b, c), squaredDistance(c, a)})) /
                        n;
    EXPECT_LE(d, grid_min + 1e-12);
    EXPECT_GE(d, grid_min - cell);
  }
}

TEST(PointTriangle, VertexEdgeAndFaceRegions)
{
  const Vec3 a{0, 0, 0}, b{2, 0, 0}, c{0, 2, 0};
  TriangleRegion region;
  // Beyond vertex a (outside both edges at a), raised above the plane.
  Vec3 q = closestPointOnTriangle({-1, -1, 3}, a, b, c, &region);
  EXPECT_EQ(region, TriangleRegion::VertexA);
  EXPECT_EQ(q, a);
  EXPECT_DOUBLE_EQ(squaredDistancePointTriangle({-1, -1, 3}, a, b, c), 11.0);
  q = closestPointOnTriangle({3, -0.5, -1}, a, b, c, &region);
  EXPECT_EQ(region, TriangleRegion::VertexB);
  q = closestPointOnTriangle({-0.1, 5, 0}, a, b, c, &region);
  EXPECT_EQ(region, TriangleRegion::VertexC);
  // Outside edge ab (y < 0) between its end points: foot on the edge.
  q = closestPointOnTriangle({1.5, -2, 1}, a, b, c, &region);
  EXPECT_EQ(region, TriangleRegion::EdgeAB);
  EXPECT_NEAR(q[0], 1.5, 1e-15);
  EXPECT_NEAR(q[1], 0.0, 1e-15);
  EXPECT_NEAR(squaredDistancePointTriangle({1.5, -2, 1}, a, b, c), 5.0, 1e-14);
  q = closestPointOnTriangle({-3, 1, 0}, a, b, c, &region);
  EXPECT_EQ(region, TriangleRegion::EdgeCA);
  EXPECT_NEAR(q[1], 1.0, 1e-15);
  // Outside the hypotenuse x + y = 2: foot (1.5, 0.5) from (2.5, 1.5), distance sqrt(2).
  q = closestPointOnTriangle({2.5, 1.5, 0}, a, b, c, &region);
  EXPECT_EQ(region, TriangleRegion::EdgeBC);
  EXPECT_NEAR(q[0], 1.5, 1e-15);
  EXPECT_NEAR(q[1], 0.5, 1e-15);
  // Above the interior: foot is the vertical projection.
  q = closestPointOnTriangle({0.5, 0.5, -4}, a, b, c, &region);
  EXPECT_EQ(region, TriangleRegion::Face);
  EXPECT_EQ(q, (Vec3{0.5, 0.5, 0}));
  EXPECT_DOUBLE_EQ(squaredDistancePointTriangle({0.5, 0.5, -4}, a, b, c), 16.0);
}

TEST(PointTriangle, DegenerateTrianglesActAsSegments)
{
  // Collinear corners: the triangle is the segment [(0,0,0), (3,0,0)].
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{3, 0, 0};
  EXPECT_NEAR(squaredDistancePointTriangle({2, 1, 0}, a, b, c), 1.0, 1e-15);
  EXPECT_NEAR(squaredDistancePointTriangle({4, 0, 2}, a, b, c), 5.0, 1e-15);
  // A point triangle.
  EXPECT_DOUBLE_EQ(squaredDistancePointTriangle({1, 2, 2}, a, a, a), 9.0);
}

TEST(SegmentSegment, MatchesDenseSearch)
{
  for (std::uint64_t k = 0; k < 200; ++k) {
    const Vec3 p0 = randomPoint(3, 4 * k), p1 = randomPoint(3, 4 * k + 1), q0 = randomPoint(3, 4 * k + 2),
               q1 = randomPoint(3, 4 * k + 3);
    Vec3 cp, cq;
    const double d = std::sqrt(squaredDistanceSegmentSegment(p0, p1, q0, q1, &cp, &cq));
    EXPECT_NEAR(d, std::sqrt(squaredDistance(cp, cq)), 1e-14);
    // For each s the exact closest point on the other segment is known (point-segment), so the
    // 1-D search over s with spacing h is within h * |p1 - p0| of the true minimum.
    const int n = 2000;
    double best = 1e300;
    for (int i = 0; i <= n; ++i) {
      const double s = double(i) / n;
      const Vec3 x{p0[0] + s * (p1[0] - p0[0]), p0[1] + s * (p1[1] - p0[1]), p0[2] + s * (p1[2] - p0[2])};
      best = std::min(best, std::sqrt(squaredDistance(x, closestPointOnSegment(x, q0, q1))));
    }
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GE(d, best - std::sqrt(squaredDistance(p0, p1)) / n);
  }
  // Parallel and degenerate cases.
  EXPECT_NEAR(squaredDistanceSegmentSegment({0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {2, 1, 0}),
              1.0, 1e-15);
  EXPECT_NEAR(squaredDistanceSegmentSegment({0, 0, 0}, {0, 0, 0}, {3, 4, 0}, {3, 4, 0}),
              25.0, 1e-15);
}
