#include <pcl_simplex/core/border_points.h>
#include <pcl_simplex/core/errors.h>

#include "parallel.h"
#include "point_rtree.h"
#include "point_statistics.h"

#include <string>

namespace pcl_simplex {

std::vector<std::uint8_t>
findBorderPoints(const std::vector<Vec3>& points, int k, double ratio, int threads)
{
  if (k < 4 || k > 64)
    throw InvalidInputError("border points: k = " + std::to_string(k) + ", expected 4 to 64");
  if (!(ratio > 0.0 && ratio < 1.0))
    throw InvalidInputError("border points: ratio = " + std::to_string(ratio) + ", expected (0, 1)");
  std::vector<std::uint8_t> border(points.size(), 0);
  if (points.size() <= static_cast<std::size_t>(k))
    return border;
  requireFinitePoints(points, "border points");
  const detail::PointRTree tree = detail::buildPointRTree(points);
  // The point itself is among its k + 1 nearest.
  detail::forEachNearest(points, tree, k + 1, threads, [&](std::size_t i, const std::vector<detail::RTreeEntry>& hits) {
    Vec3 near[64];
    int count = 0;
    for (const detail::RTreeEntry& e : hits)
      if (e.second != static_cast<std::uint32_t>(i) && count < 64)
        near[count++] = points[e.second];
    border[i] = detail::isBorderPoint(points[i], near, count, ratio) ? 1 : 0;
  });
  return border;
}

namespace detail {

bool
isBorderPoint(const Vec3& p, const Vec3* neighbors, int count, double ratio)
{
  if (count < 3)
    return false;
  Vec3 centroid{0, 0, 0};
  double mean = 0.0;
  for (int j = 0; j < count; ++j) {
    centroid += neighbors[j];
    mean += norm(neighbors[j] - p);
  }
  if (!(mean > 0.0))
    return false;
  centroid = centroid / static_cast<double>(count);
  mean /= count;
  return norm(centroid - p) > ratio * mean;
}

} // namespace detail

} // namespace pcl_simplex
