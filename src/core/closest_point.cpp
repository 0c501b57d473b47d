#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/errors.h>

#include "parallel.h"

#include <algorithm>
#include <string>
#include <utility>

namespace pcl_simplex {

std::size_t
ClosestPointQuery::nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const
{
  if (k == 0)
    return 0;
  if (k > 1)
    throw InvalidInputError("this closest-point query answers only the closest point (k = " + std::to_string(k) +
                            " asked)");
  return closest(query, max_distance, points[0]) ? 1 : 0;
}

void
ClosestPointQuery::nearestBatch(const Vec3* queries, std::size_t n, std::size_t k, double max_distance, Vec3* points,
                                std::uint32_t* counts, int threads) const
{
  if (k > maxNeighbors())
    throw InvalidInputError("closest-point query: k = " + std::to_string(k) + " nearest points asked, at most " +
                            std::to_string(maxNeighbors()) + " supported");
  const long count = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 256) num_threads(detail::threadCount(threads))
  for (long i = 0; i < count; ++i)
    counts[i] = static_cast<std::uint32_t>(nearest(queries[i], k, max_distance, points + static_cast<std::size_t>(i) * k));
}

void
ClosestPointQuery::closestBatch(const Vec3* queries, std::size_t n, double max_distance, Vec3* points,
                                std::uint8_t* found, int threads) const
{
  std::vector<std::uint32_t> counts(n, 0);
  nearestBatch(queries, n, 1, max_distance, points, counts.data(), threads);
  for (std::size_t i = 0; i < n; ++i)
    found[i] = counts[i] > 0 ? 1 : 0;
}

void
nearestMeanBatch(const ClosestPointQuery& query, const Vec3* positions, std::size_t n, std::size_t k,
                 double max_distance, Vec3* targets, std::uint8_t* found, int threads, NearestScratch* scratch)
{
  NearestScratch local;
  NearestScratch& s = scratch != nullptr ? *scratch : local;
  k = std::max<std::size_t>(k, 1);
  if (s.points.size() < n * k) // grow only: shrinking and regrowing would rewrite the buffer every call
    s.points.resize(n * k);
  if (s.counts.size() < n)
    s.counts.resize(n);
  query.nearestBatch(positions, n, k, max_distance, s.points.data(), s.counts.data(), threads);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = std::min<std::size_t>(s.counts[i], k);
    Vec3 sum{0, 0, 0};
    for (std::size_t j = 0; j < c; ++j)
      sum += s.points[i * k + j];
    found[i] = c > 0 ? 1 : 0;
    if (c > 0)
      targets[i] = sum / static_cast<double>(c);
  }
}

bool
BruteForceClosestPoint::closest(const Vec3& query, double max_distance, Vec3& point) const
{
  double best = max_distance * max_distance;
  bool found = false;
  for (const Vec3& p : points_) {
    const double d2 = squaredNorm(p - query);
    if (d2 <= best) {
      best = d2;
      point = p;
      found = true;
    }
  }
  return found;
}

std::size_t
BruteForceClosestPoint::nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const
{
  std::vector<std::pair<double, std::size_t>> within;
  const double r2 = max_distance * max_distance;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d2 = squaredNorm(points_[i] - query);
    if (d2 <= r2)
      within.emplace_back(d2, i);
  }
  const std::size_t m = std::min(k, within.size());
  std::partial_sort(within.begin(), within.begin() + static_cast<long>(m), within.end());
  for (std::size_t j = 0; j < m; ++j)
    points[j] = points_[within[j].second];
  return m;
}

} // namespace pcl_simplex
