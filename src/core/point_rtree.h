// Internal to the core: a bulk-loaded Boost.Geometry R-tree over 3-D points with their indices,
// shared by the vertex assignment of the data-to-mesh pull, the point statistics and the border
// points, and forEachNearest(), their per-point k-nearest loop. Not installed.
#pragma once

#include <pcl_simplex/core/types.h>

#include "parallel.h"

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <utility>
#include <vector>

namespace pcl_simplex {
namespace detail {

using RTreePoint = boost::geometry::model::point<double, 3, boost::geometry::cs::cartesian>;
using RTreeEntry = std::pair<RTreePoint, std::uint32_t>; ///< point and its index
using PointRTree = boost::geometry::index::rtree<RTreeEntry, boost::geometry::index::quadratic<16>>;

inline RTreePoint
toRTreePoint(const Vec3& p)
{
  return RTreePoint(p.x, p.y, p.z);
}

/** R-tree over points[indices[k]] (entry index = indices[k]); all points when indices is null. */
inline PointRTree
buildPointRTree(const std::vector<Vec3>& points, const std::vector<std::uint32_t>* indices = nullptr)
{
  std::vector<RTreeEntry> entries;
  if (indices) {
    entries.reserve(indices->size());
    for (std::uint32_t i : *indices)
      entries.emplace_back(toRTreePoint(points[i]), i);
  }
  else {
    entries.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      entries.emplace_back(toRTreePoint(points[i]), static_cast<std::uint32_t>(i));
  }
  return PointRTree(entries.begin(), entries.end());
}

/** The indices of points sorted along a Z-order (Morton) curve over their bounding box, 21 bits
  * per axis: consecutive indices are near in space. */
inline std::vector<std::uint32_t>
spatialOrder(const std::vector<Vec3>& points)
{
  Vec3 lo = points.empty() ? Vec3{0, 0, 0} : points[0], hi = lo;
  for (const Vec3& p : points) {
    lo = Vec3{std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = Vec3{std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double scale = extent > 0.0 ? 2097151.0 / extent : 0.0;
  const auto spread = [](std::uint64_t x) { // 21 bits, two zeros between each
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 q = (points[i] - lo) * scale;
    keyed[i] = {spread(static_cast<std::uint64_t>(q.x)) | spread(static_cast<std::uint64_t>(q.y)) << 1 |
                    spread(static_cast<std::uint64_t>(q.z)) << 2,
                static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(points.size());
  for (std::size_t i = 0; i < keyed.size(); ++i)
    order[i] = keyed[i].second;
  return order;
}

/** For every point i of points, on threads (0 = OpenMP's default): fn(i, hits) with hits its
  * `count` nearest entries of tree (i itself among them when tree indexes points). The points are
  * visited in a spatial order (consecutive queries walk the same part of the tree: on millions of
  * points, a random order spends most of a query waiting for memory); each call of fn is
  * independent of the order. */
template <class Fn>
void
forEachNearest(const std::vector<Vec3>& points, const PointRTree& tree, int count, int threads, Fn&& fn)
{
  namespace bgi = boost::geometry::index;
  const std::vector<std::uint32_t> order = spatialOrder(points);
  const long n = static_cast<long>(points.size());
#pragma omp parallel num_threads(threadCount(threads))
  {
    std::vector<RTreeEntry> hits;
#pragma omp for schedule(dynamic, 1024)
    for (long k = 0; k < n; ++k) {
      const std::size_t i = order[static_cast<std::size_t>(k)];
      hits.clear();
      tree.query(bgi::nearest(toRTreePoint(points[i]), static_cast<unsigned>(count)), std::back_inserter(hits));
      fn(i, hits);
    }
  }
}

} // namespace detail
} // namespace pcl_simplex
