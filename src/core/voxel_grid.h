// Internal to the core: a regular voxel grid over a box, its Euclidean distance transform and a
// flood fill, for the envelope of a point set (envelope.h). Not installed.
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {
namespace detail {

/** A grid of nx x ny x nz cubic voxels of size h, voxel (i, j, k) centred at origin + h (i, j, k). */
struct VoxelGrid
{
  int nx = 0, ny = 0, nz = 0;
  Vec3 origin{0, 0, 0};
  double h = 1.0;
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny * nz; }
  std::size_t index(int i, int j, int k) const
  {
    return (static_cast<std::size_t>(k) * ny + static_cast<std::size_t>(j)) * nx + static_cast<std::size_t>(i);
  }
  Vec3 centre(int i, int j, int k) const { return origin + h * Vec3{double(i), double(j), double(k)}; }
};

/** Squared Euclidean distance, in voxels^2, from every voxel to the nearest voxel with
  * feature[v] != 0 (exact, separable: Felzenszwalb and Huttenlocher 2012); a large value when
  * there is no feature voxel. */
std::vector<float> squaredDistanceTransform(const VoxelGrid& grid, const std::vector<std::uint8_t>& feature,
                                             int threads = 0);

/** The voxels reachable from voxel 0 through 6-connected voxels with blocked[v] == 0 (1 = reached). */
std::vector<std::uint8_t> floodFill(const VoxelGrid& grid, const std::vector<std::uint8_t>& blocked);

} // namespace detail
} // namespace pcl_simplex
