#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/noise.h>
#include <pcl_simplex/core/reconstruction.h>

#include "parallel.h"
#include "point_rtree.h"
#include "point_statistics.h"

#include <Eigen/Dense>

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

NoiseEstimate
estimateNoise(const std::vector<Vec3>& points, int k, std::size_t max_samples, int threads)
{
  if (k < 3 || k > 64)
    throw InvalidInputError("noise estimate: k = " + std::to_string(k) + ", expected 3 to 64");
  if (max_samples == 0)
    throw InvalidInputError("noise estimate: max samples = 0, expected at least 1");
  if (points.size() <= static_cast<std::size_t>(k))
    return {};
  requireFinitePoints(points, "noise estimate");
  return detail::estimateNoise(points, *makeRTreeClosestPoint(points), k, max_samples, threads);
}

double
estimateNoiseRatio(const std::vector<Vec3>& points, int k, std::size_t max_samples, int threads)
{
  return estimateNoise(points, k, max_samples, threads).ratio;
}

namespace {

/** RMS height of points[0..n) over their least-squares quadric z = a u^2 + b uv + c v^2 + d u + e v + f
  * in the frame of their principal axes (u, v along the two largest, z along the smallest), with
  * n - 6 degrees of freedom; -1 when n < kMinQuadricPoints or the points span no plane. */
double
quadricResidual(const Vec3* points, std::size_t n)
{
  constexpr std::size_t kMinQuadricPoints = 10; // 6 unknowns and at least 4 degrees of freedom
  if (n < kMinQuadricPoints)
    return -1.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < n; ++j)
    mean += Eigen::Vector3d(points[j].x, points[j].y, points[j].z);
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d d = Eigen::Vector3d(points[j].x, points[j].y, points[j].z) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  const double extent = std::sqrt(std::max(0.0, pca.eigenvalues()(2) / static_cast<double>(n)));
  if (!(extent > 0.0) || !(pca.eigenvalues()(1) > 0.0))
    return -1.0;
  // u, v scaled by the spread for a well-conditioned system; z keeps its units.
  Eigen::MatrixXd a(n, 6);
  Eigen::VectorXd z(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d d = Eigen::Vector3d(points[j].x, points[j].y, points[j].z) - mean;
    const double u = d.dot(pca.eigenvectors().col(2)) / extent, v = d.dot(pca.eigenvectors().col(1)) / extent;
    a.row(static_cast<Eigen::Index>(j)) << u * u, u * v, v * v, u, v, 1.0;
    z(static_cast<Eigen::Index>(j)) = d.dot(pca.eigenvectors().col(0));
  }
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(z);
  const double squares = (a * coef - z).squaredNorm();
  return std::sqrt(squares / static_cast<double>(n - 6));
}

double
median(std::vector<double>& v)
{
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

} // namespace

NoiseEstimate
detail::estimateNoise(const std::vector<Vec3>& points, const ClosestPointQuery& index, int k, std::size_t max_samples,
                      int threads)
{
  if (points.size() <= static_cast<std::size_t>(k))
    return {};
  std::vector<double> spacing, residual, height;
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
        const double h = quadricResidual(hits, found);
        if (h >= 0.0)
          height.push_back(h);
      });
  NoiseEstimate e;
  if (spacing.empty())
    return e;
  e.sigma = height.empty() ? 0.0 : median(height);
  const double s = median(spacing);
  if (s > 0.0)
    e.ratio = median(residual) / s;
  return e;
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
