/**
 * \file surface_distance_map.h
 * \brief The nearest surface point of every voxel of a volume image (a vector distance transform of
 *  surface sample points, e.g. the iso-surface points of iso_points.h): the closest point of any
 *  position in O(1), the long-range complement of the normal-line search (image_force.h).
 *
 * The voxels at the corners of each point's cell keep their nearest point (seeds); every other voxel
 * takes the point of its nearest seed voxel, found by the exact separable Euclidean distance
 * transform of the seeds (Felzenszwalb and Huttenlocher 2012), one pass per axis, O(voxels). A
 * query looks up the eight voxels around the position and keeps the nearest of their points: within a
 * voxel diagonal of the nearest point's distance (on a torus: 0.06 mm farther on average, for voxels
 * of 1.3 mm diagonal).
 */
#pragma once

#include <pcl_simplex/core/types.h>
#include <pcl_simplex/core/volume_image.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Nearest surface point per voxel of an image's grid. */
class SurfaceDistanceMap
{
public:
  /** \param[in] image the grid (only its geometry is used; it need not outlive the map)
    * \param[in] points surface points (world coordinates, finite), copied
    * \param[in] threads OpenMP threads, 0 = OpenMP's default
    * \throw InvalidInputError for an empty image, no points or a non-finite point */
  SurfaceDistanceMap(const VolumeImage& image, std::vector<Vec3> points, int threads = 0);
  /** \brief A surface point nearest to position (clamped onto the grid's box first); false when
    *  position is not finite. */
  bool nearest(const Vec3& position, Vec3& point) const;
  const std::vector<Vec3>& points() const { return points_; }

private:
  std::array<int, 3> dims_;
  Vec3 spacing_, origin_;
  std::vector<Vec3> points_;
  std::vector<std::uint32_t> nearest_; ///< per voxel, index into points_
};

} // namespace pcl_simplex
