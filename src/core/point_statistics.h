// Internal to the core: the statistics of a point set (isolated points, spacing, noise ratio) over
// an R-tree the caller already built on the same points, so that a fit builds one tree for all
// three. The public functions (outliers.h, missing_data.h, noise.h) check their arguments and build
// the tree themselves. Not installed.
#pragma once

#include "point_rtree.h"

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

/** The border test of findBorderPoints() for a point p and its count nearest other points: their
  * centroid lies farther than ratio x their mean distance from p. */
bool isBorderPoint(const Vec3& p, const Vec3* neighbors, int count, double ratio);

} // namespace detail
} // namespace pcl_simplex
