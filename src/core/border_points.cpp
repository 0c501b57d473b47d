#include <pcl_simplex/core/border_points.h>
#include <pcl_simplex/core/errors.h>

#include "parallel.h"
#include "point_rtree.h"
#include "point_statistics.h"

#include <atomic>
#include <string>

namespace pcl_simplex {

std::vector<std::uint8_t>
findBorderPoints(const std::vector<Vec3>& points, int k, double ratio, int threads)
{
  return detail::findBorderPoints(points, k, ratio, threads, nullptr);
}

namespace detail {

std::vector<std::uint8_t>
findBorderPoints(const std::vector<Vec3>& points, int k, double ratio, int threads, const std::atomic<bool>* stop)
{
  if (k < 4 || k > 64)
    throw InvalidInputError("border points: k = " + std::to_string(k) + ", expected 4 to 64");
  if (!(ratio > 0.0 && ratio < 1.0))
    throw InvalidInputError("border points: ratio = " + std::to_string(ratio) + ", expected (0, 1)");
  std::vector<std::uint8_t> border(points.size(), 0);
  if (points.size() <= static_cast<std::size_t>(k))
    return border;
  requireFinitePoints(points, "border points");
  const PointRTree tree = buildPointRTree(points);
  namespace bgi = boost::geometry::index;
  const long n = static_cast<long>(points.size());
#pragma omp parallel num_threads(threadCount(threads))
  {
    std::vector<RTreeEntry> hits;
#pragma omp for schedule(dynamic, 1024)
    for (long i = 0; i < n; ++i) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed))
        continue; // the caller no longer needs the answer
      const Vec3& p = points[static_cast<std::size_t>(i)];
      hits.clear();
      // The point itself is among its k + 1 nearest.
      tree.query(bgi::nearest(toRTreePoint(p), static_cast<unsigned>(k + 1)), std::back_inserter(hits));
      Vec3 centroid{0, 0, 0};
      double mean = 0.0;
      int count = 0;
      for (const RTreeEntry& e : hits) {
        if (e.second == static_cast<std::uint32_t>(i))
          continue;
        centroid += points[e.second];
        mean += norm(points[e.second] - p);
        ++count;
      }
      if (count < 3 || !(mean > 0.0))
        continue;
      centroid = centroid / static_cast<double>(count);
      mean /= count;
      border[static_cast<std::size_t>(i)] = norm(centroid - p) > ratio * mean ? 1 : 0;
    }
  }
  return border;
}

} // namespace detail

} // namespace pcl_simplex
