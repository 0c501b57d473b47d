#include "border_query.h"

#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/reconstruction.h>

#include "parallel.h"
#include "point_grid.h"
#include "point_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

namespace pcl_simplex {
namespace detail {

namespace {

/** Cube side as a share of the first query's radius: a query tests the cubes that meet its ball,
  * which halving the side brings closer to the ball itself (about 2.4 times the ball's volume
  * instead of 4.8 for cubes as wide as the radius). */
constexpr double kCellShare = 0.5;

} // namespace

/** The points binned in cubes (at most one per point), which cubes were tested, and the border
  * points of the tested cubes that hold any. */
struct BorderPointQuery::Grid
{
  Grid(const std::vector<Vec3>& points, double cell) : cubes(points, cell, points.size()), tested(cubes.cubes(), 0)
  {
  }
  PointGrid cubes;
  std::vector<std::uint8_t> tested; ///< per cube
  std::unordered_map<std::size_t, std::vector<std::uint32_t>> border;
  std::size_t tested_points = 0;
};

BorderPointQuery::BorderPointQuery(const std::vector<Vec3>& points, const ClosestPointQuery* data, int k, double ratio,
                                   int threads)
  : points_(points), data_(data), k_(k), ratio_(ratio), threads_(threads)
{
  if (k < 4 || k > 64)
    throw InvalidInputError("border points: k = " + std::to_string(k) + ", expected 4 to 64");
  if (!(ratio > 0.0 && ratio < 1.0))
    throw InvalidInputError("border points: ratio = " + std::to_string(ratio) + ", expected (0, 1)");
  requireFinitePoints(points, "border points");
  if (!points.empty() && (data_ == nullptr || data_->size() != points.size() ||
                          data_->maxNeighbors() < static_cast<std::size_t>(k) + 1)) {
    owned_ = makeRTreeClosestPoint(points);
    data_ = owned_.get();
  }
}

BorderPointQuery::~BorderPointQuery() = default;

std::size_t
BorderPointQuery::testedPoints() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return grid_ ? grid_->tested_points : 0;
}

void
BorderPointQuery::prepare(const Vec3* queries, std::size_t n, double max_distance) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!grid_)
    grid_ = std::make_unique<Grid>(points_, kCellShare * max_distance);
  Grid& g = *grid_;
  // The untested cubes near the queries, then their points' tests (in parallel).
  std::vector<std::size_t> cubes, sizes;
  std::vector<std::uint32_t> candidates;
  for (std::size_t i = 0; i < n; ++i)
    g.cubes.forEachCubeNear(queries[i], max_distance,
                            [&](std::size_t c, const std::uint32_t* begin, const std::uint32_t* end) {
                              if (!g.tested[c]) {
                                g.tested[c] = 1;
                                cubes.push_back(c);
                                sizes.push_back(static_cast<std::size_t>(end - begin));
                                candidates.insert(candidates.end(), begin, end);
                              }
                              return true;
                            });
  if (cubes.empty())
    return;
  std::vector<std::uint8_t> flags(candidates.size(), 0);
  const long count = static_cast<long>(candidates.size());
  const std::size_t want = static_cast<std::size_t>(k_) + 1;
#pragma omp parallel num_threads(threadCount(threads_))
  {
    std::vector<Vec3> hits(want);
#pragma omp for schedule(dynamic, 256)
    for (long j = 0; j < count; ++j) {
      const Vec3& p = points_[candidates[static_cast<std::size_t>(j)]];
      // The nearest hit is the point itself.
      const std::size_t found = data_->nearest(p, want, std::numeric_limits<double>::infinity(), hits.data());
      flags[static_cast<std::size_t>(j)] =
          found > 1 && isBorderPoint(p, hits.data() + 1, static_cast<int>(found - 1), ratio_) ? 1 : 0;
    }
  }
  std::size_t j = 0;
  for (std::size_t c = 0; c < cubes.size(); ++c)
    for (std::size_t e = 0; e < sizes[c]; ++e, ++j)
      if (flags[j])
        g.border[cubes[c]].push_back(candidates[j]);
  g.tested_points += candidates.size();
}

std::size_t
BorderPointQuery::answer(const Vec3& query, std::size_t k, double max_distance, Vec3* out) const
{
  if (k == 0 || !isFinite(query) || !(max_distance >= 0.0))
    return 0;
  // The k nearest within max_distance, by insertion into a short sorted list.
  std::pair<double, std::uint32_t> best[64];
  std::size_t found = 0;
  const double r2 = max_distance * max_distance;
  grid_->cubes.forEachCubeNear(query, max_distance, [&](std::size_t c, const std::uint32_t*, const std::uint32_t*) {
    const auto cube = grid_->border.find(c);
    if (cube == grid_->border.end())
      return true;
    for (std::uint32_t i : cube->second) {
      const double d2 = squaredNorm(points_[i] - query);
      if (d2 > r2 || (found == k && d2 >= best[k - 1].first))
        continue;
      std::size_t at = found < k ? found++ : k - 1;
      while (at > 0 && (best[at - 1].first > d2 || (best[at - 1].first == d2 && best[at - 1].second > i))) {
        best[at] = best[at - 1];
        --at;
      }
      best[at] = {d2, i};
    }
    return true;
  });
  for (std::size_t j = 0; j < found; ++j)
    out[j] = points_[best[j].second];
  return found;
}

bool
BorderPointQuery::closest(const Vec3& query, double max_distance, Vec3& point) const
{
  return nearest(query, 1, max_distance, &point) == 1;
}

std::size_t
BorderPointQuery::nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const
{
  std::uint32_t count = 0;
  nearestBatch(&query, 1, k, max_distance, points, &count, 1);
  return count;
}

void
BorderPointQuery::nearestBatch(const Vec3* queries, std::size_t n, std::size_t k, double max_distance, Vec3* points,
                               std::uint32_t* counts, int threads) const
{
  if (k > maxNeighbors())
    throw InvalidInputError("border points: k = " + std::to_string(k) + " nearest points asked, at most 64");
  if (n == 0)
    return;
  std::fill(counts, counts + n, 0u);
  if (points_.empty() || k == 0 || !(max_distance >= 0.0))
    return;
  if (!std::isfinite(max_distance))
    max_distance = std::numeric_limits<double>::max(); // unbounded: every cube
  prepare(queries, n, max_distance);
  const long count = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 64) num_threads(threadCount(threads))
  for (long i = 0; i < count; ++i)
    counts[i] = static_cast<std::uint32_t>(answer(queries[i], k, max_distance, points + static_cast<std::size_t>(i) * k));
}

} // namespace detail
} // namespace pcl_simplex
