#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/outliers.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace pcl_simplex;

TEST(Outliers, FlagsExactlyThePointsScatteredAroundASurface)
{
  // A 60 x 60 grid of step 0.01 (a 0.6 x 0.6 patch) plus 30 points scattered in the box around it.
  std::vector<Vec3> pts;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j)
      pts.push_back({0.01 * i, 0.01 * j, 0.0});
  const std::size_t surface = pts.size();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.7), h(0.1, 0.4);
  for (int k = 0; k < 30; ++k)
    pts.push_back({u(rng), u(rng), (k % 2 ? 1.0 : -1.0) * h(rng)}); // at least 10 steps off the plane
  const std::vector<std::uint8_t> isolated = findIsolatedPoints(pts);
  ASSERT_EQ(isolated.size(), pts.size());
  EXPECT_EQ(std::count(isolated.begin(), isolated.begin() + static_cast<long>(surface), 1), 0);
  EXPECT_EQ(std::count(isolated.begin() + static_cast<long>(surface), isolated.end(), 1), 30);
}

TEST(Outliers, CleanSamplesAndEdgeCases)
{
  std::vector<Vec3> sphere;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    Vec3 p{g(rng), g(rng), g(rng)};
    sphere.push_back(p / norm(p));
  }
  const std::vector<std::uint8_t> isolated = findIsolatedPoints(sphere);
  EXPECT_EQ(std::count(isolated.begin(), isolated.end(), 1), 0); // random, but on the surface
  EXPECT_EQ(findIsolatedPoints({{0, 0, 0}, {5, 5, 5}}).size(), 2u); // too few points: none flagged
  EXPECT_EQ(findIsolatedPoints({{0, 0, 0}, {5, 5, 5}})[1], 0);
  EXPECT_THROW(findIsolatedPoints(sphere, 0), InvalidInputError);
  EXPECT_THROW(findIsolatedPoints(sphere, 8, 1.0), InvalidInputError);
  EXPECT_THROW(findIsolatedPoints(sphere, 8, std::nan("")), InvalidInputError);
  sphere[7].y = std::nan("");
  EXPECT_THROW(findIsolatedPoints(sphere), InvalidInputError);
}
