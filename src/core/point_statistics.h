// Internal to the core: the statistics of a point set (isolated points, spacing, noise ratio) over
// an R-tree the caller already built on the same points, so that a fit builds one tree for all
// three. The public functions (outliers.h, missing_data.h, noise.h) check their arguments and build
// the tree themselves. Not installed.
#pragma once

#include "point_rtree.h"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_simplex {
namespace detail {

/** findIsolatedPoints() with tree = buildPointRTree(points); points finite, k and factor checked. */
std::vector<std::uint8_t> findIsolatedPoints(const std::vector<Vec3>& points, const PointRTree& tree, int k,
                                             double factor, int threads);

/** medianPointSpacing() with tree = buildPointRTree(points); points finite. */
double medianPointSpacing(const std::vector<Vec3>& points, const PointRTree& tree, std::size_t max_samples);

/** estimateNoiseRatio() with tree = buildPointRTree(points); points finite, k and max_samples checked. */
double estimateNoiseRatio(const std::vector<Vec3>& points, const PointRTree& tree, int k, std::size_t max_samples,
                          int threads);

/** findBorderPoints() that gives up once *stop is set (then its answer is incomplete): a fit starts
  * it on another core before it knows whether any hole will need the border. */
std::vector<std::uint8_t> findBorderPoints(const std::vector<Vec3>& points, int k, double ratio, int threads,
                                           const std::atomic<bool>* stop);

} // namespace detail
} // namespace pcl_simplex
