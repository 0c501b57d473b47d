// The dense vertex grid of the data-to-mesh assignment (src/core/point_grid.h) against a brute-force
// nearest search.
#include "core/point_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace pcl_simplex;

namespace {

std::uint32_t
bruteNearest(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& indices, const Vec3& q, double r)
{
  std::uint32_t best = kInvalidIndex;
  double d2best = r * r;
  for (std::uint32_t i : indices) {
    const double d2 = squaredNorm(pts[i] - q);
    if (d2 < d2best || (d2 == d2best && i < best)) {
      d2best = d2;
      best = i;
    }
  }
  return best;
}

} // namespace

TEST(PointGrid, FindsTheNearestPointWithinTheRadiusForAnyCubeSize)
{
  // Points on a unit sphere (a mesh's vertices lie on a surface) plus duplicates (ties), a subset
  // indexed; queries on, inside, outside the sphere and far outside the grid.
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 3000; ++i)
    pts.push_back(normalized(Vec3{g(rng), g(rng), g(rng)}));
  for (int i = 0; i < 50; ++i)
    pts.push_back(pts[static_cast<std::size_t>(i) * 7]);
  std::vector<std::uint32_t> indices;
  for (std::uint32_t i = 0; i < pts.size(); ++i)
    if (i % 5 != 3) // some slots are not in the grid (dead vertices)
      indices.push_back(i);
  std::vector<Vec3> queries;
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  for (int i = 0; i < 400; ++i)
    queries.push_back(Vec3{u(rng), u(rng), u(rng)});
  for (int i = 0; i < 100; ++i)
    queries.push_back(pts[static_cast<std::size_t>(i) * 7] * 1.001); // near a duplicated point
  queries.push_back(Vec3{40, 0, 0});
  const double spacing = std::sqrt(4.0 * M_PI / 3000.0);
  for (double cell : {0.01 * spacing, spacing, 3.0 * spacing, 10.0}) {
    const detail::PointGrid grid(pts, indices, cell, 16 * indices.size());
    for (double r : {0.5 * spacing, 2.0 * spacing, 0.3, 100.0})
      for (std::size_t i = 0; i < queries.size(); ++i)
        ASSERT_EQ(grid.nearest(queries[i], r), bruteNearest(pts, indices, queries[i], r))
            << "cell " << cell << ", radius " << r << ", query " << i;
  }
  const detail::PointGrid empty(pts, {}, spacing, 100);
  EXPECT_EQ(empty.nearest(Vec3{0, 0, 0}, 10.0), kInvalidIndex);
}

TEST(PointGrid, CountsThePointsWithinTheRadiusUpToTheCap)
{
  // Points on a sphere with duplicates; every point counts its neighbours (itself left out) for
  // cubes narrower and wider than the radius, against a brute-force count.
  std::mt19937 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i)
    pts.push_back(normalized(Vec3{g(rng), g(rng), g(rng)}));
  for (int i = 0; i < 30; ++i)
    pts.push_back(pts[static_cast<std::size_t>(i) * 11]);
  std::vector<std::uint32_t> all(pts.size());
  for (std::uint32_t i = 0; i < all.size(); ++i)
    all[i] = i;
  for (double cell : {0.02, 0.1, 0.5}) {
    const detail::PointGrid grid(pts, all, cell, 16 * pts.size());
    for (double r : {0.0, 0.05, 0.12}) {
      for (std::size_t cap : {std::size_t(1), std::size_t(8), std::size_t(100000)}) {
        for (std::uint32_t i = 0; i < pts.size(); i += 7) {
          std::size_t expected = 0;
          for (std::uint32_t j = 0; j < pts.size(); ++j)
            expected += j != i && squaredNorm(pts[j] - pts[i]) <= r * r;
          ASSERT_EQ(grid.countWithin(pts[i], r, cap, i), std::min(expected, cap))
              << "cell " << cell << ", radius " << r << ", cap " << cap << ", point " << i;
        }
      }
    }
  }
}
