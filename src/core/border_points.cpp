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
  // The point itself is among its k + 1 nearest.
  forEachNearest(
      points, tree, k + 1, threads,
      [&](std::size_t i, const std::vector<RTreeEntry>& hits) {
        const Vec3& p = points[i];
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
          return;
        centroid = centroid / static_cast<double>(count);
        mean /= count;
        border[i] = norm(centroid - p) > ratio * mean ? 1 : 0;
      },
      stop);
  return border;
}

} // namespace detail

} // namespace pcl_simplex
