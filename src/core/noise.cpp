#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/noise.h>
#include <pcl_simplex/core/reconstruction.h>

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
  return detail::estimateNoiseRatio(points, *makeRTreeClosestPoint(points), k, max_samples, threads);
}

double
detail::estimateNoiseRatio(const std::vector<Vec3>& points, const ClosestPointQuery& index, int k,
                           std::size_t max_samples, int threads)
{
  if (points.size() <= static_cast<std::size_t>(k))
    return 0.0;
  std::vector<double> spacing, residual;
  // The point itself (the nearest hit) and its k nearest others.
  forEachNearestPoint(
      points, sampleIndices(points.size(), max_samples), index, k + 1, threads,
      [&](std::size_t i, const Vec3* hits, std::size_t found) {
        if (found < 4)
          return;
        Vec3 mean{0, 0, 0};
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t j = 1; j < found; ++j) {
          mean += hits[j];
          nearest = std::min(nearest, norm(hits[j] - points[i]));
        }
        const double count = static_cast<double>(found - 1);
        mean = mean / count;
        double c00 = 0, c01 = 0, c02 = 0, c11 = 0, c12 = 0, c22 = 0;
        for (std::size_t j = 1; j < found; ++j) {
          const Vec3 d = hits[j] - mean;
          c00 += d.x * d.x;
          c01 += d.x * d.y;
          c02 += d.x * d.z;
          c11 += d.y * d.y;
          c12 += d.y * d.z;
          c22 += d.z * d.z;
        }
        const double inv = 1.0 / count;
        const double lambda =
            smallestSymmetricEigenvalue(c00 * inv, c01 * inv, c02 * inv, c11 * inv, c12 * inv, c22 * inv);
        spacing.push_back(nearest);
        residual.push_back(std::sqrt(std::max(0.0, lambda)));
      });
  if (spacing.empty())
    return 0.0;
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
  if (!std::isfinite(ratio) || ratio < 0.0)
    return 4;
  if (ratio <= 0.15)
    return 1;
  if (ratio < 0.2)
    return static_cast<int>(std::lround(1.0 + 3.0 * (ratio - 0.15) / 0.05));
  if (ratio <= 0.25)
    return 4;
  return static_cast<int>(std::lround(std::min(32.0, 4.0 + 40.0 * (ratio - 0.25))));
}

} // namespace pcl_simplex
