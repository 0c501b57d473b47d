#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/outliers.h>
#include <pcl_simplex/core/reconstruction.h>

#include "parallel.h"
#include "point_rtree.h"
#include "point_statistics.h"

#include <algorithm>
#include <string>

namespace pcl_simplex {

void
checkIsolatedPointParameters(int k, double factor)
{
  if (k < 1 || k > 64)
    throw InvalidInputError("isolated points: k = " + std::to_string(k) + ", expected 1 to 64");
  detail::requireInRange(factor, 1.0, 1e6, true, "isolated-point factor");
}

std::vector<std::uint8_t>
findIsolatedPoints(const std::vector<Vec3>& points, int k, double factor, int threads)
{
  checkIsolatedPointParameters(k, factor);
  if (points.size() <= static_cast<std::size_t>(k))
    return std::vector<std::uint8_t>(points.size(), 0);
  requireFinitePoints(points, "isolated points");
  return detail::findIsolatedPoints(points, *makeRTreeClosestPoint(points), k, factor, threads);
}

namespace detail {

std::vector<std::uint8_t>
findIsolatedPoints(const std::vector<Vec3>& points, const ClosestPointQuery& index, int k, double factor, int threads)
{
  std::vector<std::uint8_t> isolated(points.size(), 0);
  if (points.size() <= static_cast<std::size_t>(k))
    return isolated;
  std::vector<double> kth(points.size(), 0.0);
  // The point itself is among its k + 1 nearest. In a spatial order: consecutive queries walk the
  // same part of the index (on millions of points a random order waits for memory).
  forEachNearestPoint(points, spatialOrder(points), index, k + 1, threads,
                      [&](std::size_t i, const Vec3* hits, std::size_t found) {
                        double far = 0.0;
                        for (std::size_t j = 0; j < found; ++j)
                          far = std::max(far, norm(hits[j] - points[i]));
                        kth[i] = far;
                      });
  std::vector<double> sorted = kth;
  auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double limit = factor * *mid;
  for (std::size_t i = 0; i < points.size(); ++i)
    isolated[i] = kth[i] > limit ? 1 : 0;
  return isolated;
}

} // namespace detail

} // namespace pcl_simplex
