#include "point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace pcl_simplex {
namespace detail {

PointGrid::PointGrid(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& indices, double cell,
                     std::size_t max_cubes)
  : points_(points)
{
  if (indices.empty())
    return;
  Vec3 lo = points[indices[0]], hi = lo;
  for (std::uint32_t i : indices) {
    const Vec3& p = points[i];
    lo = Vec3{std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = Vec3{std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  origin_ = lo;
  const double extent[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  const double widest = std::max({extent[0], extent[1], extent[2]});
  cell_ = cell > 0.0 && std::isfinite(cell) ? cell : (widest > 0.0 ? widest : 1.0);
  cell_ = std::max(cell_, widest / 1e6); // at most a million cubes along an axis
  max_cubes = std::max<std::size_t>(max_cubes, 1);
  for (;;) {
    double cubes = 1.0;
    for (int a = 0; a < 3; ++a) {
      dims_[a] = static_cast<std::int64_t>(std::floor(extent[a] / cell_)) + 1;
      cubes *= static_cast<double>(dims_[a]);
    }
    if (cubes <= static_cast<double>(max_cubes))
      break;
    cell_ *= std::max(1.01, std::cbrt(cubes / static_cast<double>(max_cubes)));
  }
  const std::size_t total = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  std::vector<std::uint32_t> cube_of(indices.size());
  offsets_.assign(total + 1, 0);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Vec3& p = points[indices[k]];
    const std::int64_t c = (cubeOf(p.x, 0) * dims_[1] + cubeOf(p.y, 1)) * dims_[2] + cubeOf(p.z, 2);
    cube_of[k] = static_cast<std::uint32_t>(c);
    ++offsets_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < total; ++c)
    offsets_[c + 1] += offsets_[c];
  entries_.resize(indices.size());
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t k = 0; k < indices.size(); ++k)
    entries_[fill[cube_of[k]]++] = indices[k];
}

namespace {

std::vector<std::uint32_t>
allIndices(std::size_t n)
{
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  return all;
}

} // namespace

PointGrid::PointGrid(const std::vector<Vec3>& points, double cell, std::size_t max_cubes)
  : PointGrid(points, allIndices(points.size()), cell, max_cubes)
{
}

std::int64_t
PointGrid::cubeOf(double x, int axis) const
{
  const double o = axis == 0 ? origin_.x : (axis == 1 ? origin_.y : origin_.z);
  const double t = std::floor((x - o) / cell_); // clamped before the conversion: x may lie far out
  return static_cast<std::int64_t>(std::clamp(t, 0.0, static_cast<double>(dims_[axis] - 1)));
}

std::uint32_t
PointGrid::nearest(const Vec3& q, double max_distance) const
{
  if (entries_.empty() || !isFinite(q) || !(max_distance >= 0.0))
    return kInvalidIndex;
  const double p[3] = {q.x, q.y, q.z}, o[3] = {origin_.x, origin_.y, origin_.z};
  const std::int64_t c[3] = {cubeOf(q.x, 0), cubeOf(q.y, 1), cubeOf(q.z, 2)};
  double best = max_distance * max_distance;
  std::uint32_t found = kInvalidIndex;
  for (std::int64_t r = 0;; ++r) {
    std::int64_t a[3], b[3];
    for (int d = 0; d < 3; ++d) {
      a[d] = std::max<std::int64_t>(0, c[d] - r);
      b[d] = std::min<std::int64_t>(dims_[d] - 1, c[d] + r);
    }
    // The shell at Chebyshev distance r from the query's cube (r = 0: the cube itself).
    const auto visit = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::size_t cube = static_cast<std::size_t>((x * dims_[1] + y) * dims_[2] + z);
      for (std::uint32_t e = offsets_[cube]; e < offsets_[cube + 1]; ++e) {
        const std::uint32_t i = entries_[e];
        const double d2 = squaredNorm(points_[i] - q);
        if (d2 < best || (d2 == best && i < found)) {
          best = d2;
          found = i;
        }
      }
    };
    for (std::int64_t x = a[0]; x <= b[0]; ++x)
      for (std::int64_t y = a[1]; y <= b[1]; ++y) {
        if (r > 0 && std::abs(x - c[0]) < r && std::abs(y - c[1]) < r) { // inside: the two caps only
          if (c[2] - r >= 0)
            visit(x, y, c[2] - r);
          if (c[2] + r <= dims_[2] - 1)
            visit(x, y, c[2] + r);
        }
        else
          for (std::int64_t z = a[2]; z <= b[2]; ++z)
            visit(x, y, z);
      }
    // An unseen point lies beyond a face of the searched box that is not the grid's side.
    double bound = std::numeric_limits<double>::infinity();
    for (int d = 0; d < 3; ++d) {
      if (a[d] > 0)
        bound = std::min(bound, p[d] - (o[d] + cell_ * static_cast<double>(a[d])));
      if (b[d] < dims_[d] - 1)
        bound = std::min(bound, o[d] + cell_ * static_cast<double>(b[d] + 1) - p[d]);
    }
    if (bound == std::numeric_limits<double>::infinity() || bound > max_distance ||
        (found != kInvalidIndex && bound >= 0.0 && bound * bound > best))
      return found;
  }
}

std::size_t
PointGrid::countWithin(const Vec3& q, double max_distance, std::size_t cap, std::uint32_t self) const
{
  if (entries_.empty() || !isFinite(q) || !(max_distance >= 0.0) || cap == 0)
    return 0;
  const double r2 = max_distance * max_distance;
  std::size_t count = 0;
  const auto visit = [&](std::size_t, const std::uint32_t* begin, const std::uint32_t* end) {
    for (const std::uint32_t* e = begin; e != end && count < cap; ++e)
      if (*e != self && squaredNorm(points_[*e] - q) <= r2)
        ++count;
    return count < cap;
  };
  // The query's own cube first: in dense data it holds the whole count.
  const std::size_t own = static_cast<std::size_t>((cubeOf(q.x, 0) * dims_[1] + cubeOf(q.y, 1)) * dims_[2] + cubeOf(q.z, 2));
  if (!visit(own, entries_.data() + offsets_[own], entries_.data() + offsets_[own + 1]))
    return count;
  forEachCubeNear(q, max_distance, [&](std::size_t cube, const std::uint32_t* begin, const std::uint32_t* end) {
    return cube == own || visit(cube, begin, end);
  });
  return count;
}

} // namespace detail
} // namespace pcl_simplex
