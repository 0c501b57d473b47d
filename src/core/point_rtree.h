// Internal to the core: a bulk-loaded Boost.Geometry R-tree over 3-D points with their indices,
// shared by the vertex assignment of the data-to-mesh pull, the point statistics and the border
// points, and forEachNearest(), their per-point k-nearest loop. Not installed.
#pragma once

#include <pcl_simplex/core/types.h>

#include "parallel.h"

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <atomic>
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

/** For every point i of points, on threads (0 = OpenMP's default): fn(i, hits) with hits its
  * `count` nearest entries of tree (i itself among them when tree indexes points). Once *stop is
  * set (when given), the points left are skipped. */
template <class Fn>
void
forEachNearest(const std::vector<Vec3>& points, const PointRTree& tree, int count, int threads, Fn&& fn,
               const std::atomic<bool>* stop = nullptr)
{
  namespace bgi = boost::geometry::index;
  const long n = static_cast<long>(points.size());
#pragma omp parallel num_threads(threadCount(threads))
  {
    std::vector<RTreeEntry> hits;
#pragma omp for schedule(dynamic, 1024)
    for (long i = 0; i < n; ++i) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed))
        continue;
      hits.clear();
      tree.query(bgi::nearest(toRTreePoint(points[static_cast<std::size_t>(i)]), static_cast<unsigned>(count)),
                 std::back_inserter(hits));
      fn(static_cast<std::size_t>(i), hits);
    }
  }
}

} // namespace detail
} // namespace pcl_simplex
