#include <pcl_simplex/core/neighbor_cache.h>

#include "parallel.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <limits>
#include <utility>

namespace pcl_simplex {

namespace {

/** The most candidates a vertex keeps (ClosestPointQuery::maxNeighbors() of the FLANN index). */
constexpr std::size_t kMaxCandidates = 64;

/** A bound on the error of a distance the index computed in single precision, from a query rounded
  * to floats: a few units in the last place of the coordinates and of the distance. */
double
floatDistanceError(const Vec3& anchor, double distance)
{
  const double coordinate = std::max({std::abs(anchor.x), std::abs(anchor.y), std::abs(anchor.z)});
  return 4.0 * FLT_EPSILON * (coordinate + distance);
}

} // namespace

void
NeighborCache::prepare(const ClosestPointQuery* index, std::size_t vertices, std::size_t candidates)
{
  if (index != index_ || std::min(candidates, kMaxCandidates) != candidates_) {
    index_ = index;
    reset(vertices, candidates);
    return;
  }
  if (vertices > rho_.size()) {
    points_.resize(vertices * candidates_, Vec3{0, 0, 0});
    anchor_.resize(vertices, Vec3{0, 0, 0});
    rho_.resize(vertices, -1.0);
    count_.resize(vertices, 0);
  }
}

void
NeighborCache::reset(std::size_t vertices, std::size_t candidates)
{
  candidates_ = std::min(candidates, kMaxCandidates);
  points_.assign(vertices * candidates_, Vec3{0, 0, 0});
  anchor_.assign(vertices, Vec3{0, 0, 0});
  rho_.assign(vertices, -1.0);
  count_.assign(vertices, 0);
}

void
NeighborCache::store(std::size_t v, const Vec3& anchor, const Vec3* points, std::size_t count, bool complete)
{
  if (v >= rho_.size())
    return;
  count = std::min(count, candidates_);
  std::copy(points, points + count, points_.data() + v * candidates_);
  anchor_[v] = anchor;
  count_[v] = static_cast<std::uint8_t>(count);
  if (!isFinite(anchor))
    rho_[v] = -1.0;
  else if (complete)
    rho_[v] = std::numeric_limits<double>::infinity();
  else if (count == 0)
    rho_[v] = -1.0;
  else {
    const double last = norm(points[count - 1] - anchor);
    rho_[v] = last - floatDistanceError(anchor, last);
  }
}

bool
NeighborCache::answer(std::size_t v, const Vec3& q, std::size_t k, double max_distance, Vec3& mean, bool& found) const
{
  if (v >= rho_.size() || !(rho_[v] >= 0.0) || k == 0 || !isFinite(q))
    return false;
  const std::size_t count = count_[v];
  const Vec3* pts = points_.data() + v * candidates_;
  std::array<std::pair<double, std::uint8_t>, kMaxCandidates> by_distance;
  for (std::size_t j = 0; j < count; ++j)
    by_distance[j] = {squaredNorm(pts[j] - q), static_cast<std::uint8_t>(j)};
  const std::size_t kk = std::min(k, count);
  std::partial_sort(by_distance.begin(), by_distance.begin() + kk, by_distance.begin() + count);
  if (std::isfinite(rho_[v]) && (kk < k || std::sqrt(by_distance[kk - 1].first) + norm(q - anchor_[v]) > rho_[v]))
    return false;
  const double r2 = max_distance * max_distance;
  Vec3 sum{0, 0, 0};
  std::size_t c = 0;
  for (std::size_t j = 0; j < kk; ++j) {
    if (by_distance[j].first > r2)
      continue;
    sum += pts[by_distance[j].second];
    ++c;
  }
  found = c > 0;
  if (found)
    mean = sum / static_cast<double>(c);
  return true;
}

std::size_t
cacheCandidates(const ClosestPointQuery& index, std::size_t k)
{
  if (k < kMinCachedNeighbors)
    return 0;
  const std::size_t c = std::min({index.maxNeighbors(), kMaxCandidates, kCandidatesPerNeighbor * k});
  return c > k ? c : 0;
}

void
nearestMeanCached(const ClosestPointQuery& index, NeighborCache& cache, std::size_t k, const Vec3* positions,
                  std::size_t capacity, const std::vector<std::uint32_t>& vertices, double max_distance,
                  Vec3* targets, std::uint8_t* found, int threads, CachedQueryScratch& scratch)
{
  k = std::max<std::size_t>(k, 1);
  const std::size_t candidates = cacheCandidates(index, k);
  // The listed vertices the cache cannot answer, and their positions.
  std::vector<std::uint32_t>& missed = scratch.missed;
  missed.clear();
  if (candidates == 0)
    missed = vertices;
  else {
    cache.prepare(&index, capacity, candidates);
    const long listed = static_cast<long>(vertices.size());
    scratch.answered.resize(vertices.size());
    std::uint8_t* answered = scratch.answered.data();
#pragma omp parallel for schedule(static) num_threads(detail::threadCount(threads))
    for (long j = 0; j < listed; ++j) {
      const std::uint32_t v = vertices[j];
      bool hit = false;
      answered[j] = cache.answer(v, positions[v], k, max_distance, targets[v], hit) ? 1 : 0;
      if (answered[j])
        found[v] = hit ? 1 : 0;
    }
    for (std::size_t j = 0; j < vertices.size(); ++j)
      if (!answered[j])
        missed.push_back(vertices[j]);
  }
  const std::size_t m = missed.size();
  if (m == 0)
    return;
  if (scratch.positions.size() < m)
    scratch.positions.resize(m);
  for (std::size_t j = 0; j < m; ++j)
    scratch.positions[j] = positions[missed[j]];
  if (candidates == 0) {
    // No cache: nearestMeanBatch() itself, its targets scattered to the slots.
    if (scratch.points.size() < m)
      scratch.points.resize(m);
    scratch.answered.resize(m);
    nearestMeanBatch(index, scratch.positions.data(), m, k, max_distance, scratch.points.data(), scratch.answered.data(),
                     threads, &scratch.nearest);
    for (std::size_t j = 0; j < m; ++j) {
      found[missed[j]] = scratch.answered[j];
      if (scratch.answered[j])
        targets[missed[j]] = scratch.points[j];
    }
    return;
  }
  // The index's nearest points at any distance (the cache's test needs the farthest), which refill
  // the cache; the target is the first k of them within max_distance, as nearestMeanBatch() takes.
  if (scratch.points.size() < m * candidates)
    scratch.points.resize(m * candidates);
  if (scratch.counts.size() < m)
    scratch.counts.resize(m);
  index.nearestBatch(scratch.positions.data(), m, candidates, std::numeric_limits<double>::infinity(),
                     scratch.points.data(), scratch.counts.data(), threads);
  const double r2 = max_distance * max_distance;
  const long queried = static_cast<long>(m);
#pragma omp parallel for schedule(static) num_threads(detail::threadCount(threads))
  for (long j = 0; j < queried; ++j) {
    const std::uint32_t v = missed[j];
    const Vec3& q = scratch.positions[j];
    const Vec3* points = scratch.points.data() + static_cast<std::size_t>(j) * candidates;
    const std::size_t n = std::min<std::size_t>(scratch.counts[j], candidates);
    cache.store(v, q, points, n, n < candidates || n >= index.size());
    Vec3 sum{0, 0, 0};
    std::size_t c = 0;
    for (std::size_t i = 0; i < std::min(n, k); ++i)
      if (squaredNorm(points[i] - q) <= r2) {
        sum += points[i];
        ++c;
      }
    found[v] = c > 0 ? 1 : 0;
    if (c > 0)
      targets[v] = sum / static_cast<double>(c);
  }
}

} // namespace pcl_simplex
