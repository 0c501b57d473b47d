#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/volume_image.h>

#include "parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pcl_simplex {

namespace {

std::string
vecText(const Vec3& v)
{
  return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

} // namespace

VolumeImage::VolumeImage(const std::array<int, 3>& dims, const Vec3& spacing, const Vec3& origin,
                         std::vector<float> values)
{
  const char* axis[3] = {"x", "y", "z"};
  std::size_t count = 1;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] < 2)
      throw InvalidInputError(std::string("volume image: ") + std::to_string(dims[a]) + " voxels along " + axis[a] +
                              ", expected at least 2");
    if (!(std::isfinite(spacing[a]) && spacing[a] > 0.0))
      throw InvalidInputError("volume image: spacing " + vecText(spacing) + ", expected finite values > 0");
    if (!std::isfinite(origin[a]))
      throw InvalidInputError("volume image: origin " + vecText(origin) + " is not finite");
    if (count > std::numeric_limits<std::size_t>::max() / static_cast<std::size_t>(dims[a]))
      throw InvalidInputError("volume image: too many voxels");
    count *= static_cast<std::size_t>(dims[a]);
  }
  if (values.size() != count)
    throw InvalidInputError("volume image: " + std::to_string(values.size()) + " values for " +
                            std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                            std::to_string(dims[2]) + " = " + std::to_string(count) + " voxels");
  const auto bad = std::find_if(values.begin(), values.end(), [](float v) { return !std::isfinite(v); });
  if (bad != values.end()) {
    const std::size_t at = static_cast<std::size_t>(bad - values.begin());
    const std::size_t nx = static_cast<std::size_t>(dims[0]), ny = static_cast<std::size_t>(dims[1]);
    throw InvalidInputError("volume image: the value of voxel (" + std::to_string(at % nx) + ", " +
                            std::to_string((at / nx) % ny) + ", " + std::to_string(at / (nx * ny)) +
                            ") is not finite");
  }
  dims_ = dims;
  spacing_ = spacing;
  origin_ = origin;
  values_ = std::move(values);
}

double
VolumeImage::minSpacing() const
{
  return std::min({spacing_.x, spacing_.y, spacing_.z});
}

Bounds
VolumeImage::bounds() const
{
  Bounds b;
  if (empty())
    return b;
  b.extend(origin_);
  b.extend(voxelToWorld({dims_[0] - 1.0, dims_[1] - 1.0, dims_[2] - 1.0}));
  return b;
}

Vec3
VolumeImage::gradient(const Vec3& world) const
{
  if (empty())
    throw InvalidInputError("volume image: gradient of an empty image");
  const VoxelCell c = cell(worldToVoxel(world));
  Vec3 g{0.0, 0.0, 0.0};
  for (int corner = 0; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const double w = c.weight(di, dj, dk);
    if (w == 0.0)
      continue;
    for (int a = 0; a < 3; ++a)
      g[a] += w * difference(values_.data(), a, c.i + di, c.j + dj, c.k + dk);
  }
  return g;
}

std::vector<float>
VolumeImage::gradientMagnitude(int threads) const
{
  std::vector<float> out(values_.size());
  const int nz = dims_[2];
#pragma omp parallel for schedule(static) num_threads(detail::threadCount(threads))
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < dims_[1]; ++j)
      for (int i = 0; i < dims_[0]; ++i) {
        const double gx = difference(values_.data(), 0, i, j, k);
        const double gy = difference(values_.data(), 1, i, j, k);
        const double gz = difference(values_.data(), 2, i, j, k);
        out[index(i, j, k)] = static_cast<float>(std::sqrt(gx * gx + gy * gy + gz * gz));
      }
  return out;
}

} // namespace pcl_simplex
