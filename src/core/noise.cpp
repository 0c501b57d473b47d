#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/noise.h>

#include "parallel.h"
#include "point_rtree.h"
#include "point_statistics.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

namespace pcl_simplex {

double
smallestSymmetricEigenvalue(double a00, double a01, double a02, double a11, double a12, double a22)
{
  const double p1 = a01 * a01 + a02 * a02 + a12 * a12;
  if (p1 == 0.0)
    return std::min({a00, a11, a22});
  const double q = (a00 + a11 + a22) / 3.0;
  const double b00 = a00 - q, b11 = a11 - q, b22 = a22 - q;
  const double p = std::sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * p1) / 6.0);
  if (!(p > 0.0))
    return q;
  // det((A - q I) / p) / 2, in [-1, 1] up to rounding.
  const double det = b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02) + a02 * (a01 * a12 - b11 * a02);
  const double r = std::clamp(det / (2.0 * p * p * p), -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  return q + 2.0 * p * std::cos(phi + 2.0 * kPi / 3.0);
}

double
estimateNoiseRatio(const std::vector<Vec3>& points, int k, std::size_t max_samples, int threads)
{
  if (k < 3 || k > 64)
    throw InvalidInputError("noise ratio: k = " + std::to_string(k) + ", expected 3 to 64");
  if (max_samples == 0)
    throw InvalidInputError("noise ratio: max samples = 0, expected at least 1");
  if (points.size() <= static_cast<std::size_t>(k))
    return 0.0;
  requireFinitePoints(points, "noise ratio");
  return detail::estimateNoiseRatio(points, detail::buildPointRTree(points), k, max_samples, threads);
}

double
detail::estimateNoiseRatio(const std::vector<Vec3>& points, const PointRTree& tree, int k, std::size_t max_samples,
                           int threads)
{
  if (points.size() <= static_cast<std::size_t>(k))
    return 0.0;
  namespace bgi = boost::geometry::index;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / max_samples);
  std::vector<std::size_t> samples;
  for (std::size_t i = 0; i < points.size(); i += stride)
    samples.push_back(i);
  const long n = static_cast<long>(samples.size());
  std::vector<double> spacing(samples.size(), 0.0), residual(samples.size(), 0.0);
#pragma omp parallel num_threads(detail::threadCount(threads))
  {
    std::vector<detail::RTreeEntry> hit;
#pragma omp for schedule(dynamic, 64)
    for (long s = 0; s < n; ++s) {
      const std::size_t i = samples[static_cast<std::size_t>(s)];
      hit.clear();
      // The point itself and its k nearest others.
      tree.query(bgi::nearest(detail::toRTreePoint(points[i]), static_cast<unsigned>(k + 1)), std::back_inserter(hit));
      Vec3 mean{0, 0, 0};
      double nearest = std::numeric_limits<double>::infinity();
      int count = 0;
      for (const auto& e : hit) {
        if (e.second == i)
          continue;
        mean += points[e.second];
        nearest = std::min(nearest, norm(points[e.second] - points[i]));
        ++count;
      }
      if (count < 3)
        continue;
      mean = mean / static_cast<double>(count);
      double c00 = 0, c01 = 0, c02 = 0, c11 = 0, c12 = 0, c22 = 0;
      for (const auto& e : hit) {
        if (e.second == i)
          continue;
        const Vec3 d = points[e.second] - mean;
        c00 += d.x * d.x;
        c01 += d.x * d.y;
        c02 += d.x * d.z;
        c11 += d.y * d.y;
        c12 += d.y * d.z;
        c22 += d.z * d.z;
      }
      const double inv = 1.0 / static_cast<double>(count);
      const double lambda = smallestSymmetricEigenvalue(c00 * inv, c01 * inv, c02 * inv, c11 * inv, c12 * inv, c22 * inv);
      spacing[static_cast<std::size_t>(s)] = nearest;
      residual[static_cast<std::size_t>(s)] = std::sqrt(std::max(0.0, lambda));
    }
  }
  auto median = [](std::vector<double>& v) {
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  const double s = median(spacing);
  if (!(s > 0.0))
    return 0.0;
  return median(residual) / s;
}

int
neighborsForNoise(double ratio)
{
  if (!std::isfinite(ratio) || ratio <= 0.25)
    return 4;
  return static_cast<int>(std::lround(std::min(32.0, 4.0 + 40.0 * (ratio - 0.25))));
}

} // namespace pcl_simplex
