// The lazily tested border index of the end contours (src/core/border_query.h) against
// findBorderPoints() over every point and a brute-force search.
#include <pcl_simplex/core/border_points.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/reconstruction.h>

#include "core/border_query.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

using namespace pcl_simplex;

namespace {

/** A unit sphere sampled below z = 0.5: the border is the rim. */
std::vector<Vec3>
cappedSphere(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  while (pts.size() < n) {
    const Vec3 p = normalized(Vec3{g(rng), g(rng), g(rng)});
    if (p.z < 0.5)
      pts.push_back(p);
  }
  return pts;
}

/** The k nearest flagged points within r, by brute force (ties by index, as the index breaks them). */
std::vector<Vec3>
bruteForce(const std::vector<Vec3>& pts, const std::vector<std::uint8_t>& flags, const Vec3& q, double r, std::size_t k)
{
  std::vector<std::pair<double, std::size_t>> within;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (flags[i] && squaredNorm(pts[i] - q) <= r * r)
      within.emplace_back(squaredNorm(pts[i] - q), i);
  std::sort(within.begin(), within.end());
  std::vector<Vec3> out;
  for (std::size_t j = 0; j < std::min(k, within.size()); ++j)
    out.push_back(pts[within[j].second]);
  return out;
}

} // namespace

TEST(BorderPointQuery, AnswersAsAnIndexOverEveryBorderPointWhileTestingOnlyNearTheQueries)
{
  const std::vector<Vec3> pts = cappedSphere(20000, 5);
  const std::vector<std::uint8_t> flags = findBorderPoints(pts);
  const std::unique_ptr<ClosestPointQuery> data = makeRTreeClosestPoint(pts);
  const detail::BorderPointQuery border(pts, data.get(), kBorderNeighbors, kBorderRatio, 2);
  const double r = 5.0 * medianPointSpacing(pts);
  // Queries within 0.7 r of the rim (where the end contours are) and two far from it.
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI), jitter(-0.4 * r, 0.4 * r);
  std::vector<Vec3> queries;
  for (int i = 0; i < 300; ++i) {
    const double a = angle(rng);
    queries.push_back(Vec3{std::sqrt(0.75) * std::cos(a) + jitter(rng), std::sqrt(0.75) * std::sin(a) + jitter(rng),
                           0.5 + jitter(rng)});
  }
  queries.push_back(Vec3{0, 0, -1});  // on the data, far from the rim: no border point within r
  queries.push_back(Vec3{5, 5, 5});   // outside the data's box
  for (std::size_t k : {std::size_t(1), std::size_t(4)}) {
    std::vector<Vec3> found(queries.size() * k);
    std::vector<std::uint32_t> counts(queries.size());
    border.nearestBatch(queries.data(), queries.size(), k, r, found.data(), counts.data(), 2);
    std::size_t answered = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const std::vector<Vec3> expected = bruteForce(pts, flags, queries[i], r, k);
      ASSERT_EQ(counts[i], expected.size()) << "query " << i;
      for (std::size_t j = 0; j < expected.size(); ++j)
        EXPECT_EQ(norm(found[i * k + j] - expected[j]), 0.0) << "query " << i << ", neighbour " << j;
      answered += counts[i] > 0;
    }
    EXPECT_GE(answered, 285u) << "the queries near the rim (300) find border points";
  }
  // The points tested lie in a band around the rim: a small share of the sphere.
  EXPECT_GT(border.testedPoints(), 0u);
  EXPECT_LT(border.testedPoints(), pts.size() / 4);
  // One query at a time (the single-query path) agrees.
  Vec3 p;
  const std::vector<Vec3> expected = bruteForce(pts, flags, queries[0], r, 1);
  ASSERT_EQ(border.closest(queries[0], r, p), !expected.empty());
  if (!expected.empty()) {
    EXPECT_EQ(norm(p - expected[0]), 0.0);
  }
}

TEST(BorderPointQuery, TestsWithItsOwnIndexWhenTheDataIndexCannotGiveTheNeighbours)
{
  // An index that answers only the closest point cannot serve the 32-neighbour test.
  const std::vector<Vec3> pts = cappedSphere(4000, 7);
  const std::vector<std::uint8_t> flags = findBorderPoints(pts);
  BruteForceClosestPoint closest_only(std::vector<Vec3>(pts.begin(), pts.begin() + 10));
  const detail::BorderPointQuery border(pts, &closest_only, kBorderNeighbors, kBorderRatio, 1);
  const Vec3 q{std::sqrt(0.75), 0.0, 0.5};
  const double r = 0.2;
  Vec3 found[3];
  const std::vector<Vec3> expected = bruteForce(pts, flags, q, r, 3);
  ASSERT_EQ(border.nearest(q, 3, r, found), expected.size());
  for (std::size_t j = 0; j < expected.size(); ++j)
    EXPECT_EQ(norm(found[j] - expected[j]), 0.0);
  EXPECT_THROW(detail::BorderPointQuery(pts, nullptr, 2, kBorderRatio, 1), InvalidInputError);
  EXPECT_THROW(border.nearest(q, 65, r, found), InvalidInputError);
}
