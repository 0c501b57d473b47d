#include <pcl_simplex/io/organized_query_factory.h>

#include <pcl_simplex/core/errors.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pcl_simplex {
namespace io {

OrganizedGrid
organizedGridFromCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices* indices)
{
  if (!cloud.isOrganized() || cloud.width == 0 ||
      static_cast<std::size_t>(cloud.width) * cloud.height != cloud.size())
    throw InvalidInputError("organizedGridFromCloud: cloud is " + std::to_string(cloud.width) +
                            " x " + std::to_string(cloud.height) + " with " +
                            std::to_string(cloud.size()) +
                            " points, expected an organized cloud (height > 1)");
  OrganizedGrid grid;
  grid.rows = static_cast<int>(cloud.height);
  grid.cols = static_cast<int>(cloud.width);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  grid.points.assign(cloud.size(), Vec3{nan, nan, nan});
  auto copy = [&](std::size_t i) {
    const pcl::PointXYZ& p = cloud[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      grid.points[i] = {p.x, p.y, p.z};
  };
  if (indices) {
    for (const pcl::index_t i : *indices) {
      if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
        throw InvalidInputError("organizedGridFromCloud: index " + std::to_string(i) +
                                " out of range (cloud has " + std::to_string(cloud.size()) +
                                " points)");
      copy(static_cast<std::size_t>(i));
    }
  }
  else {
    for (std::size_t i = 0; i < cloud.size(); ++i)
      copy(i);
  }
  return grid;
}

std::unique_ptr<PinholeGridClosestPoint>
makePinholeClosestPoint(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                        const PinholeFactoryOptions& options,
                        PinholeFit* fit_out,
                        const pcl::Indices* indices)
{
  if (!(options.max_rms_residual > 0.0) || !(options.max_residual > 0.0 && options.max_residual <= 0.5))
    throw InvalidInputError("makePinholeClosestPoint: max_rms_residual = " +
                            std::to_string(options.max_rms_residual) + ", max_residual = " +
                            std::to_string(options.max_residual) +
                            " px, expected > 0 and in (0, 0.5]");
  if (options.max_window_radius < 0 || options.max_window_radius > ORGANIZED_MAX_WINDOW_RADIUS_LIMIT)
    throw InvalidInputError("makePinholeClosestPoint: max_window_radius = " +
                            std::to_string(options.max_window_radius) + ", expected 0.." +
                            std::to_string(ORGANIZED_MAX_WINDOW_RADIUS_LIMIT));
  PinholeFit local;
  PinholeFit& fit = fit_out ? *fit_out : local;
  fit = PinholeFit{};
  if (!cloud.isOrganized()) {
    fit.message = "cloud is not organized (height " + std::to_string(cloud.height) + ")";
    return nullptr;
  }
  OrganizedGrid grid = organizedGridFromCloud(cloud, indices);
  fit = fitPinholeIntrinsics(grid);
  if (!fit.ok)
    return nullptr;
  const double rms = std::max(fit.rms_u, fit.rms_v);
  if (rms > options.max_rms_residual || fit.max_residual > options.max_residual) {
    fit.ok = false;
    fit.message = "pinhole fit residual too large: RMS " + std::to_string(rms) + " px (limit " +
                  std::to_string(options.max_rms_residual) + "), max " +
                  std::to_string(fit.max_residual) + " px (limit " +
                  std::to_string(options.max_residual) + ")";
    return nullptr;
  }
  auto query = std::make_unique<PinholeGridClosestPoint>(std::move(grid), fit.intrinsics,
                                                         options.max_residual);
  query->setMaxWindowRadius(options.max_window_radius);
  return query;
}

std::unique_ptr<CylindricalGridClosestPoint>
makeCylindricalClosestPoint(const pcl::PointCloud<pcl::PointXYZ>& cloud, const EchoRangeImage& image)
{
  if (static_cast<int>(cloud.width) != image.cols || static_cast<int>(cloud.height) != image.rows)
    throw InvalidInputError("makeCylindricalClosestPoint: cloud is " + std::to_string(cloud.width) +
                            " x " + std::to_string(cloud.height) + ", the echo image " +
                            std::to_string(image.cols) + " x " + std::to_string(image.rows));
  const CylindricalProjection projection = echoCylindricalProjection(image);
  OrganizedGrid grid;
  if (image.rows > 1)
    grid = organizedGridFromCloud(cloud);
  else { // a single-latitude echo gives an unorganized-looking cloud
    grid.rows = image.rows;
    grid.cols = image.cols;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    grid.points.assign(cloud.size(), Vec3{nan, nan, nan});
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const pcl::PointXYZ& p = cloud[i];
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
        grid.points[i] = {p.x, p.y, p.z};
    }
  }
  return std::make_unique<CylindricalGridClosestPoint>(std::move(grid), projection);
}

} // namespace io
} // namespace pcl_simplex
