#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/outliers.h>
#include <pcl_simplex/core/reconstruction.h>

#include "parallel.h"
#include "point_grid.h"
#include "point_statistics.h"

#include <algorithm>
#include <string>

namespace pcl_simplex {

namespace {

/** Points whose k-th neighbour distance gives the isolated-point test's median, at most (the median
  * of a hundred thousand is within a fraction of a percent of the whole cloud's). */
constexpr std::size_t kIsolatedSamples = 100000;

} // namespace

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
  // The limit: factor x the median distance to the k-th nearest other point, over every point up
  // to kIsolatedSamples of them, else over that many spread evenly through the cloud (the point
  // itself is among its k + 1 nearest).
  std::vector<double> kth;
  forEachNearestPoint(points, sampleIndices(points.size(), kIsolatedSamples), index, k + 1, threads,
                      [&](std::size_t i, const Vec3* hits, std::size_t found) {
                        double far = 0.0;
                        for (std::size_t j = 0; j < found; ++j)
                          far = std::max(far, norm(hits[j] - points[i]));
                        kth.push_back(far);
                      });
  auto mid = kth.begin() + static_cast<std::ptrdiff_t>(kth.size() / 2);
  std::nth_element(kth.begin(), mid, kth.end());
  const double limit = factor * *mid;
  // A point is isolated when fewer than k others lie within the limit: counted in a grid of cubes
  // as wide as the limit, where a point on the surface finds its k in its own cube or the next.
  const PointGrid grid(points, limit, points.size());
  const long n = static_cast<long>(points.size());
#pragma omp parallel for schedule(dynamic, 4096) num_threads(threadCount(threads))
  for (long i = 0; i < n; ++i)
    isolated[static_cast<std::size_t>(i)] =
        grid.countWithin(points[static_cast<std::size_t>(i)], limit, static_cast<std::size_t>(k), static_cast<std::uint32_t>(i)) <
            static_cast<std::size_t>(k)
          ? 1
          : 0;
  return isolated;
}

} // namespace detail

} // namespace pcl_simplex
