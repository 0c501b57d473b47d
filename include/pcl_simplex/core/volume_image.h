/**
 * \file volume_image.h
 * \brief A scalar volume image on an axis-aligned regular grid (CT, MR), PCL- and VTK-free.
 *
 * Voxel (i, j, k) holds values()[i + nx (j + ny k)] (x fastest, row-major) and sits at the world
 * position origin + (i sx, j sy, k sz). Values are floats: 8- and 16-bit integer images convert
 * exactly. Between voxel centres the image is the trilinear interpolant of the samples; it is
 * defined inside the box of the voxel centres, [0, n - 1] on each axis in voxel coordinates.
 */
#pragma once

#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/types.h>

#include <array>
#include <cstddef>
#include <vector>

namespace pcl_simplex {

/** \brief The grid cell holding continuous voxel coordinates: its lowest corner and the fractions within it. */
struct VoxelCell
{
  int i = 0, j = 0, k = 0;
  double fx = 0.0, fy = 0.0, fz = 0.0;
  /** \brief Trilinear weight of corner (i + di, j + dj, k + dk), di, dj, dk in {0, 1}. */
  double weight(int di, int dj, int dk) const
  {
    return (di ? fx : 1.0 - fx) * (dj ? fy : 1.0 - fy) * (dk ? fz : 1.0 - fz);
  }
};

/** \brief Scalar volume image: dimensions, spacing, origin and one float per voxel. */
class VolumeImage
{
public:
  VolumeImage() = default;
  /** \param[in] dims voxels along x, y, z, each >= 2
    * \param[in] spacing voxel size along x, y, z (world units), finite and > 0
    * \param[in] origin world position of voxel (0, 0, 0), finite
    * \param[in] values dims[0] dims[1] dims[2] finite values, x fastest
    * \throw InvalidInputError naming the first argument that is out of range */
  VolumeImage(const std::array<int, 3>& dims, const Vec3& spacing, const Vec3& origin, std::vector<float> values);

  const std::array<int, 3>& dims() const { return dims_; }
  const Vec3& spacing() const { return spacing_; }
  const Vec3& origin() const { return origin_; }
  const std::vector<float>& values() const { return values_; }
  /** \brief Number of voxels (0 for a default-constructed image). */
  std::size_t size() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  /** \brief The smallest of the three spacings (the unit of "a voxel" in the image force). */
  double minSpacing() const;
  /** \brief World box of the voxel centres, where the image is defined. */
  Bounds bounds() const;

  /** \brief Flat index of voxel (i, j, k) (no range check). */
  std::size_t index(int i, int j, int k) const
  {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims_[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims_[1]) * k);
  }
  /** \brief Value of voxel (i, j, k) (no range check). */
  float value(int i, int j, int k) const { return values_[index(i, j, k)]; }

  /** \brief Continuous voxel coordinates of a world position: (p - origin) / spacing per axis. */
  Vec3 worldToVoxel(const Vec3& p) const
  {
    return {(p.x - origin_.x) / spacing_.x, (p.y - origin_.y) / spacing_.y, (p.z - origin_.z) / spacing_.z};
  }
  /** \brief World position of continuous voxel coordinates: origin + u spacing per axis. */
  Vec3 voxelToWorld(const Vec3& u) const
  {
    return {origin_.x + u.x * spacing_.x, origin_.y + u.y * spacing_.y, origin_.z + u.z * spacing_.z};
  }
  /** \brief True when continuous voxel coordinates u lie in [0, n - 1] on every axis. */
  bool insideVoxel(const Vec3& u) const
  {
    return u.x >= 0.0 && u.y >= 0.0 && u.z >= 0.0 && u.x <= dims_[0] - 1.0 && u.y <= dims_[1] - 1.0 &&
           u.z <= dims_[2] - 1.0;
  }

  /** \brief The cell of continuous voxel coordinates u, clamped into [0, n - 1] (the last cell holds n - 1). */
  VoxelCell cell(const Vec3& u) const;
  /** \brief Derivative of a per-voxel field (laid out like values()) along axis a at voxel (i, j, k),
    *  per world unit: the fourth-order central difference where two voxels lie on both sides, else
    *  the second-order one, one-sided on the border. The fourth-order stencil also cancels the
    *  O(h^2 / r) shift that curvature r gives a second-order one across a blurred surface. */
  double difference(const float* field, int a, int i, int j, int k) const;
  /** \brief Trilinear interpolation of a per-voxel field laid out like values() (e.g. values().data())
    *  at continuous voxel coordinates u, which are clamped into [0, n - 1]. */
  double interpolate(const float* field, const Vec3& u) const;
  /** \brief The image at a world position (trilinear; positions outside the box are clamped onto it). */
  double sample(const Vec3& world) const { return interpolate(values_.data(), worldToVoxel(world)); }
  /** \brief Gradient (value per world unit) at a world position: difference() at the voxels,
    *  interpolated trilinearly; clamped onto the box like sample(). */
  Vec3 gradient(const Vec3& world) const;
  /** \brief |gradient| at every voxel (difference() along the three axes), laid out like values(). */
  std::vector<float> gradientMagnitude(int threads = 0) const;

private:
  std::array<int, 3> dims_{{0, 0, 0}};
  Vec3 spacing_{1.0, 1.0, 1.0};
  Vec3 origin_{0.0, 0.0, 0.0};
  std::vector<float> values_;
};

inline VoxelCell
VolumeImage::cell(const Vec3& u) const
{
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double hi = dims_[a] - 1.0;
    const double c = u[a] < 0.0 ? 0.0 : (u[a] > hi ? hi : u[a]); // NaN stays NaN: clamped below
    int i = c >= 0.0 ? static_cast<int>(c) : 0;
    if (i > dims_[a] - 2)
      i = dims_[a] - 2;
    i0[a] = i;
    f[a] = c - i;
  }
  return {i0[0], i0[1], i0[2], f[0], f[1], f[2]};
}

inline double
VolumeImage::difference(const float* field, int a, int i, int j, int k) const
{
  const int at[3] = {i, j, k};
  const std::size_t stride = a == 0 ? 1
                             : a == 1 ? static_cast<std::size_t>(dims_[0])
                                      : static_cast<std::size_t>(dims_[0]) * static_cast<std::size_t>(dims_[1]);
  const float* p = field + index(i, j, k);
  const int below = at[a], above = dims_[a] - 1 - at[a];
  if (below >= 2 && above >= 2) // fourth order: (-f(+2) + 8 f(+1) - 8 f(-1) + f(-2)) / 12 h
    return (8.0 * (static_cast<double>(p[stride]) - p[-static_cast<std::ptrdiff_t>(stride)]) -
            (static_cast<double>(p[2 * stride]) - p[-2 * static_cast<std::ptrdiff_t>(stride)])) /
           (12.0 * spacing_[a]);
  const std::ptrdiff_t lo = below > 0 ? -static_cast<std::ptrdiff_t>(stride) : 0;
  const std::ptrdiff_t hi = above > 0 ? static_cast<std::ptrdiff_t>(stride) : 0;
  return (static_cast<double>(p[hi]) - p[lo]) / (((below > 0) + (above > 0)) * spacing_[a]);
}

inline double
VolumeImage::interpolate(const float* field, const Vec3& u) const
{
  const VoxelCell c = cell(u);
  const std::size_t sx = 1, sy = static_cast<std::size_t>(dims_[0]),
                    sz = static_cast<std::size_t>(dims_[0]) * static_cast<std::size_t>(dims_[1]);
  const float* p = field + index(c.i, c.j, c.k);
  const double v000 = p[0], v100 = p[sx], v010 = p[sy], v110 = p[sy + sx];
  const double v001 = p[sz], v101 = p[sz + sx], v011 = p[sz + sy], v111 = p[sz + sy + sx];
  const double c00 = v000 + c.fx * (v100 - v000);
  const double c10 = v010 + c.fx * (v110 - v010);
  const double c01 = v001 + c.fx * (v101 - v001);
  const double c11 = v011 + c.fx * (v111 - v011);
  const double c0 = c00 + c.fy * (c10 - c00);
  const double c1 = c01 + c.fy * (c11 - c01);
  return c0 + c.fz * (c1 - c0);
}

} // namespace pcl_simplex
