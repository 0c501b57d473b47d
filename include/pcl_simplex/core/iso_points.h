/**
 * \file iso_points.h
 * \brief Sample points of an iso-surface of a volume image: where the iso-value crosses the voxel
 *  edges, linearly interpolated (the vertices marching cubes and flying edges put there).
 *
 * The fit of a volume (volume_reconstruction.h) uses them as its `points`: for the bounds, the
 * point spacing, the vertex budget, the data-to-mesh pull and the opening where the surface leaves
 * the image, while the image force itself searches the image along the normals (image_force.h).
 */
#pragma once

#include <pcl_simplex/core/types.h>
#include <pcl_simplex/core/volume_image.h>

#include <cstddef>
#include <vector>

namespace pcl_simplex {

/** \brief The crossings of iso on the edges between 6-neighbour voxels, in world coordinates.
  *
  * An edge crosses when one end is below iso and the other above it; a voxel whose value equals iso
  * with a neighbour below it is one point itself (once, not per edge). Points come in voxel order
  * (z slowest), whatever the thread count.
  * \param[in] stride keep every stride-th crossing (>= 1; 1 keeps all)
  * \param[in] threads OpenMP threads, 0 = OpenMP's default
  * \throw InvalidInputError for an empty image, a non-finite iso or stride < 1 */
std::vector<Vec3> isoSurfacePoints(const VolumeImage& image, double iso, std::size_t stride = 1, int threads = 0);

} // namespace pcl_simplex
