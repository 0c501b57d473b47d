#include "border_query.h"

#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/reconstruction.h>

#include "parallel.h"
#include "point_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace pcl_simplex {
namespace detail {

namespace {

/** Cubes per axis of the grid: 21 bits of a 64-bit key each. */
constexpr std::int64_t kMaxCells = (std::int64_t(1) << 21) - 1;
/** Cube side as a share of the first query's radius: a query tests the cubes that meet its ball,
  * which halving the side brings closer to the ball itself (about 2.4 times the ball's volume
  * instead of 4.8 for cubes as wide as the radius). */
constexpr double kCellShare = 0.5;

} // namespace

/** The points binned by cube: the occupied cubes' sorted keys, each cube's points and, once
  * tested, its border points. */
struct BorderPointQuery::Grid
{
  Vec3 origin;
  double cell = 0.0;
  std::int64_t dims[3] = {1, 1, 1};
  std::vector<std::uint64_t> keys;    ///< occupied cubes, ascending
  std::vector<std::uint32_t> offsets; ///< cube c holds order[offsets[c] .. offsets[c + 1])
  std::vector<std::uint32_t> order;   ///< point indices by cube
  std::vector<std::uint8_t> tested;   ///< per cube
  std::vector<std::vector<std::uint32_t>> border; ///< per tested cube: its border points
  std::size_t tested_points = 0;

  std::int64_t coordinate(double x, double o) const
  {
    const double t = std::floor((x - o) / cell); // clamped before the conversion: x may be far out
    return static_cast<std::int64_t>(std::clamp(t, 0.0, static_cast<double>(kMaxCells - 1)));
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z)
  {
    return (static_cast<std::uint64_t>(x) << 42) | (static_cast<std::uint64_t>(y) << 21) | static_cast<std::uint64_t>(z);
  }
  /** Index of the occupied cube with this key, or -1. */
  long find(std::uint64_t k) const
  {
    const auto it = std::lower_bound(keys.begin(), keys.end(), k);
    return it != keys.end() && *it == k ? static_cast<long>(it - keys.begin()) : -1;
  }
  /** fn(cube) for every occupied cube that meets the ball (q, r). */
  template <typename Fn>
  void forEachCubeNear(const Vec3& q, double r, Fn&& fn) const
  {
    const double lo[3] = {q.x - r, q.y - r, q.z - r}, hi[3] = {q.x + r, q.y + r, q.z + r};
    const double o[3] = {origin.x, origin.y, origin.z}, p[3] = {q.x, q.y, q.z};
    std::int64_t a[3], b[3];
    double span = 1.0;
    for (int d = 0; d < 3; ++d) {
      if (hi[d] < o[d] || lo[d] > o[d] + cell * static_cast<double>(dims[d]))
        return;
      a[d] = coordinate(lo[d], o[d]);
      b[d] = std::min(coordinate(hi[d], o[d]), dims[d] - 1);
      span *= static_cast<double>(b[d] - a[d] + 1);
    }
    const double r2 = r * r;
    const auto meets = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::int64_t c[3] = {x, y, z};
      double d2 = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double low = o[d] + cell * static_cast<double>(c[d]), high = low + cell;
        const double gap = p[d] < low ? low - p[d] : (p[d] > high ? p[d] - high : 0.0);
        d2 += gap * gap;
      }
      return d2 <= r2;
    };
    if (span > static_cast<double>(keys.size())) { // a ball wider than the data: every cube
      for (std::size_t c = 0; c < keys.size(); ++c) {
        const std::uint64_t k = keys[c];
        if (meets(static_cast<std::int64_t>(k >> 42), static_cast<std::int64_t>((k >> 21) & kMaxCells),
                  static_cast<std::int64_t>(k & kMaxCells)))
          fn(static_cast<long>(c));
      }
      return;
    }
    for (std::int64_t x = a[0]; x <= b[0]; ++x)
      for (std::int64_t y = a[1]; y <= b[1]; ++y)
        for (std::int64_t z = a[2]; z <= b[2]; ++z)
          if (meets(x, y, z)) {
            const long c = find(key(x, y, z));
            if (c >= 0)
              fn(c);
          }
  }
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
  if (!grid_) {
    auto g = std::make_unique<Grid>();
    const Bounds b = computeBounds(points_);
    g->origin = b.min;
    const Vec3 extent = b.max - b.min;
    const double widest = std::max({extent.x, extent.y, extent.z});
    g->cell = std::max(kCellShare * max_distance, widest / static_cast<double>(kMaxCells - 1));
    if (!(g->cell > 0.0)) // all points coincide
      g->cell = 1.0;
    g->dims[0] = g->coordinate(b.max.x, b.min.x) + 1;
    g->dims[1] = g->coordinate(b.max.y, b.min.y) + 1;
    g->dims[2] = g->coordinate(b.max.z, b.min.z) + 1;
    const std::size_t m = points_.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(m);
    for (std::size_t i = 0; i < m; ++i) {
      const Vec3& p = points_[i];
      keyed[i] = {Grid::key(g->coordinate(p.x, b.min.x), g->coordinate(p.y, b.min.y), g->coordinate(p.z, b.min.z)),
                  static_cast<std::uint32_t>(i)};
    }
    std::sort(keyed.begin(), keyed.end());
    g->order.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      g->order[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first) {
        g->keys.push_back(keyed[i].first);
        g->offsets.push_back(static_cast<std::uint32_t>(i));
      }
    }
    g->offsets.push_back(static_cast<std::uint32_t>(m));
    g->tested.assign(g->keys.size(), 0);
    g->border.resize(g->keys.size());
    grid_ = std::move(g);
  }
  Grid& g = *grid_;
  // The untested cubes near the queries, then their points' tests (in parallel).
  std::vector<long> cubes;
  for (std::size_t i = 0; i < n; ++i)
    if (isFinite(queries[i]))
      g.forEachCubeNear(queries[i], max_distance, [&](long c) {
        if (!g.tested[static_cast<std::size_t>(c)]) {
          g.tested[static_cast<std::size_t>(c)] = 1;
          cubes.push_back(c);
        }
      });
  if (cubes.empty())
    return;
  std::vector<std::uint32_t> candidates;
  for (long c : cubes)
    for (std::uint32_t j = g.offsets[static_cast<std::size_t>(c)]; j < g.offsets[static_cast<std::size_t>(c) + 1]; ++j)
      candidates.push_back(g.order[j]);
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
  for (long c : cubes) {
    const std::size_t size = g.offsets[static_cast<std::size_t>(c) + 1] - g.offsets[static_cast<std::size_t>(c)];
    for (std::size_t e = 0; e < size; ++e, ++j)
      if (flags[j])
        g.border[static_cast<std::size_t>(c)].push_back(candidates[j]);
  }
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
  grid_->forEachCubeNear(query, max_distance, [&](long c) {
    for (std::uint32_t i : grid_->border[static_cast<std::size_t>(c)]) {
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
