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
  /** \brief Over all of points. */
  PointGrid(const std::vector<Vec3>& points, double cell, std::size_t max_cubes);
  /** \brief The index (in points) of the point nearest to q within max_distance, the smallest index
    *  among equally near ones; kInvalidIndex when none lies within max_distance. */
  std::uint32_t nearest(const Vec3& q, double max_distance) const;
  /** \brief How many points other than points[self] lie within max_distance of q, counted up to
    *  cap (the count stops there). */
  std::size_t countWithin(const Vec3& q, double max_distance, std::size_t cap, std::uint32_t self) const;
  /** \brief fn(cube, begin, end) for every cube that meets the ball (q, radius) and holds points,
    *  [begin, end) its point indices; fn returns false to stop. Cubes are numbered 0 to cubes() - 1. */
  template <class Fn>
  void forEachCubeNear(const Vec3& q, double radius, Fn&& fn) const;
  std::size_t cubes() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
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

template <class Fn>
void
PointGrid::forEachCubeNear(const Vec3& q, double radius, Fn&& fn) const
{
  if (entries_.empty() || !isFinite(q) || !(radius >= 0.0))
    return;
  const double p[3] = {q.x, q.y, q.z}, o[3] = {origin_.x, origin_.y, origin_.z};
  std::int64_t a[3], b[3];
  for (int d = 0; d < 3; ++d) {
    a[d] = cubeOf(p[d] - radius, d);
    b[d] = cubeOf(p[d] + radius, d);
  }
  const double r2 = radius * radius;
  for (std::int64_t x = a[0]; x <= b[0]; ++x)
    for (std::int64_t y = a[1]; y <= b[1]; ++y)
      for (std::int64_t z = a[2]; z <= b[2]; ++z) {
        // The cube's distance to q: a cube outside the ball holds no point within it.
        const std::int64_t c[3] = {x, y, z};
        double d2 = 0.0;
        for (int d = 0; d < 3; ++d) {
          const double low = o[d] + cell_ * static_cast<double>(c[d]), high = low + cell_;
          const double gap = p[d] < low ? low - p[d] : (p[d] > high ? p[d] - high : 0.0);
          d2 += gap * gap;
        }
        const std::size_t cube = static_cast<std::size_t>((x * dims_[1] + y) * dims_[2] + z);
        if (d2 <= r2 && offsets_[cube] < offsets_[cube + 1] &&
            !fn(cube, entries_.data() + offsets_[cube], entries_.data() + offsets_[cube + 1]))
          return;
      }
}

} // namespace detail
} // namespace pcl_simplex
