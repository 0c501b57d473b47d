#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/point_grid.h>

#include <algorithm>
#include <cmath>

namespace pcl_simplex {

PointGrid::Key
PointGrid::key(long x, long y, long z) const
{
  // 21 bits per axis (offset to non-negative); cells beyond +-1e6 wrap, which only costs speed.
  const auto u = [](long v) { return static_cast<std::uint64_t>(v + (1L << 20)) & ((1ULL << 21) - 1); };
  return (u(x) << 42) | (u(y) << 21) | u(z);
}

void
PointGrid::cellOf(const Vec3& p, long& x, long& y, long& z) const
{
  x = static_cast<long>(std::floor((p.x - origin_.x) / cell_));
  y = static_cast<long>(std::floor((p.y - origin_.y) / cell_));
  z = static_cast<long>(std::floor((p.z - origin_.z) / cell_));
}

void
PointGrid::build(const std::vector<Vec3>& points, double cell, const std::vector<std::uint8_t>* skip)
{
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw InvalidInputError("grid cell size = " + std::to_string(cell) + ", expected a positive finite number");
  cell_ = cell;
  points_ = &points;
  cells_.clear();
  order_.clear();
  bool first = true;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (skip && (*skip)[i])
      continue;
    if (first) {
      origin_ = points[i];
      first = false;
    }
  }
  std::vector<std::pair<Key, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (skip && (*skip)[i])
      continue;
    long x, y, z;
    cellOf(points[i], x, y, z);
    keyed.emplace_back(key(x, y, z), static_cast<std::uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  order_.resize(keyed.size());
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    order_[k] = keyed[k].second;
    auto [it, inserted] = cells_.emplace(keyed[k].first, std::make_pair(static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1)));
    if (!inserted)
      it->second.second = static_cast<std::uint32_t>(k + 1);
  }
}

std::uint32_t
PointGrid::nearest(const Vec3& q, double max_distance) const
{
  if (!points_ || order_.empty())
    return kInvalidIndex;
  long cx, cy, cz;
  cellOf(q, cx, cy, cz);
  double best = max_distance * max_distance;
  std::uint32_t best_index = kInvalidIndex;
  const long max_shell = static_cast<long>(std::ceil(max_distance / cell_)) + 1;
  for (long s = 0; s <= max_shell; ++s) {
    // Every point outside shell s is farther than (s) * cell from q's cell boundary.
    if (s > 0) {
      const double reach = (s - 1) * cell_;
      if (best_index != kInvalidIndex && reach * reach >= best)
        break;
      if (reach > max_distance)
        break;
    }
    for (long dx = -s; dx <= s; ++dx)
      for (long dy = -s; dy <= s; ++dy)
        for (long dz = -s; dz <= s; ++dz) {
          if (std::max({std::labs(dx), std::labs(dy), std::labs(dz)}) != s)
            continue; // shell only
          const auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end())
            continue;
          for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
            const std::uint32_t i = order_[k];
            const double d2 = squaredNorm((*points_)[i] - q);
            if (d2 <= best) {
              best = d2;
              best_index = i;
            }
          }
        }
  }
  return best_index;
}

} // namespace pcl_simplex
