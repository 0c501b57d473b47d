// Internal to the core: a dense grid of cubes over a point set, for the exact nearest point within
// a radius when the points are spread evenly at a known spacing (a mesh's vertices). Not installed.
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {
namespace detail {

/** \brief points[indices[k]] binned in cubes of one side (a flat array of cubes, each cube's points
  *  contiguous). nearest() searches shells of cubes around the query until no unseen point can be
  *  nearer: on an even point set with cubes about as wide as the spacing that is one to three
  *  shells, a few dozen distances, where a tree walks its levels from the root for every query. */
class PointGrid
{
public:
  /** \param[in] cell the cubes' side (> 0), widened until the grid has at most max_cubes cubes.
    * The points must outlive the grid; they are not copied. */
  PointGrid(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& indices, double cell,
            std::size_t max_cubes);
  /** \brief The index (in points) of the point nearest to q within max_distance, the smallest index
    *  among equally near ones; kInvalidIndex when none lies within max_distance. */
  std::uint32_t nearest(const Vec3& q, double max_distance) const;
  /** \brief How many points other than points[self] lie within max_distance of q, counted up to
    *  cap (the count stops there). */
  std::size_t countWithin(const Vec3& q, double max_distance, std::size_t cap, std::uint32_t self) const;
  double cell() const { return cell_; }

private:
  std::int64_t cubeOf(double x, int axis) const;
  const std::vector<Vec3>& points_;
  Vec3 origin_{0, 0, 0};
  double cell_ = 1.0;
  std::int64_t dims_[3] = {0, 0, 0};
  std::vector<std::uint32_t> offsets_; ///< cube c holds entries_[offsets_[c] .. offsets_[c + 1])
  std::vector<std::uint32_t> entries_; ///< point indices by cube
};

} // namespace detail
} // namespace pcl_simplex
