#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/outliers.h>

#include "parallel.h"
#include "point_rtree.h"
#include "point_statistics.h"

#include <algorithm>
#include <iterator>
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
  return detail::findIsolatedPoints(points, detail::buildPointRTree(points), k, factor, threads);
}

namespace detail {

std::vector<std::uint8_t>
findIsolatedPoints(const std::vector<Vec3>& points, const PointRTree& tree, int k, double factor, int threads)
{
  std::vector<std::uint8_t> isolated(points.size(), 0);
  if (points.size() <= static_cast<std::size_t>(k))
    return isolated;
  namespace bgi = boost::geometry::index;
  const long n = static_cast<long>(points.size());
  std::vector<double> kth(points.size(), 0.0);
#pragma omp parallel num_threads(detail::threadCount(threads))
  {
    std::vector<detail::RTreeEntry> hit;
#pragma omp for schedule(dynamic, 1024)
    for (long i = 0; i < n; ++i) {
      hit.clear();
      const Vec3& p = points[static_cast<std::size_t>(i)];
      tree.query(bgi::nearest(detail::toRTreePoint(p), static_cast<unsigned>(k + 1)), std::back_inserter(hit));
      double far = 0.0; // the query returns the point itself among its k + 1 nearest
      for (const detail::RTreeEntry& e : hit)
        far = std::max(far, norm(points[e.second] - p));
      kth[static_cast<std::size_t>(i)] = far;
    }
  }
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
