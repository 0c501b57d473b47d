/**
 * \file point_grid.h
 * \brief Uniform hash grid for exact nearest-point queries over a small, changing point set
 *        (the mesh vertices, rebuilt in O(n) whenever they move).
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace pcl_simplex {

/** \brief Points bucketed in cubic cells; nearest() searches growing shells of cells. */
class PointGrid
{
public:
  /** \brief Bucket points (entries with skip[i] != 0 are left out) in cells of side cell (> 0). */
  void build(const std::vector<Vec3>& points, double cell, const std::vector<std::uint8_t>* skip = nullptr);
  /** \brief Index of the point nearest to q within max_distance, or kInvalidIndex. Exact. */
  std::uint32_t nearest(const Vec3& q, double max_distance) const;

private:
  using Key = std::uint64_t;
  Key key(long x, long y, long z) const;
  void cellOf(const Vec3& p, long& x, long& y, long& z) const;
  double cell_ = 1.0;
  Vec3 origin_{0, 0, 0};
  const std::vector<Vec3>* points_ = nullptr;
  std::unordered_map<Key, std::pair<std::uint32_t, std::uint32_t>> cells_; ///< key -> [begin, end) in order_
  std::vector<std::uint32_t> order_;
};

} // namespace pcl_simplex
