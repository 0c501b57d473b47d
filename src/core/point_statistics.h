// Internal to the core: the statistics of a point set (isolated points, spacing, noise ratio) over
// a k-nearest index the caller already built on the same points (a fit's own data index), so that
// a fit builds one index for all three and its deformation. The public functions (outliers.h,
// missing_data.h, noise.h) check their arguments and build an R-tree themselves. Not installed.
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/noise.h>

#include <algorithm>
#include <limits>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_simplex {
namespace detail {

/** For i in order (indices of points): fn(i, hits, found), hits the found (at most count) points of
  * index nearest to points[i], nearest first (points[i] itself or a copy of it first when index
  * holds points). The queries go to index in batches (its own threads); fn runs on the caller's
  * thread, in the given order. */
template <class Fn>
void
forEachNearestPoint(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& order,
                    const ClosestPointQuery& index, int count, int threads, Fn&& fn)
{
  constexpr std::size_t kBatch = 8192; // queries per batch: their answers take count x 192 KiB
  const std::size_t k = static_cast<std::size_t>(count);
  std::vector<Vec3> queries, hits(kBatch * k);
  std::vector<std::uint32_t> counts(kBatch);
  for (std::size_t b = 0; b < order.size(); b += kBatch) {
    const std::size_t e = std::min(order.size(), b + kBatch);
    queries.clear();
    for (std::size_t j = b; j < e; ++j)
      queries.push_back(points[order[j]]);
    index.nearestBatch(queries.data(), e - b, k, std::numeric_limits<double>::infinity(), hits.data(), counts.data(),
                       threads);
    for (std::size_t j = b; j < e; ++j)
      fn(static_cast<std::size_t>(order[j]), hits.data() + (j - b) * k, static_cast<std::size_t>(counts[j - b]));
  }
}

/** Every stride-th index of n points, for at most max_samples (at least one). */
std::vector<std::uint32_t> sampleIndices(std::size_t n, std::size_t max_samples);

/** findIsolatedPoints() over index (k + 1 nearest of the points); points finite, k and factor checked. */
std::vector<std::uint8_t> findIsolatedPoints(const std::vector<Vec3>& points, const ClosestPointQuery& index, int k,
                                             double factor, int threads);

/** medianPointSpacing() over index (2 nearest of the points); points finite. */
double medianPointSpacing(const std::vector<Vec3>& points, const ClosestPointQuery& index, std::size_t max_samples,
                          int threads = 1);

/** estimateNoise() over index (k + 1 nearest of the points); points finite, k and max_samples checked. */
NoiseEstimate estimateNoise(const std::vector<Vec3>& points, const ClosestPointQuery& index, int k,
                            std::size_t max_samples, int threads);

/** The border test of findBorderPoints() for a point p and its count nearest other points: their
  * centroid lies farther than ratio x their mean distance from p. */
bool isBorderPoint(const Vec3& p, const Vec3* neighbors, int count, double ratio);

} // namespace detail
} // namespace pcl_simplex
