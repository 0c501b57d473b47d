#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/surface_distance_map.h>

#include "parallel.h"

#include <algorithm>
#include <array>
#include <limits>

namespace pcl_simplex {

namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();

/** Scratch of one 1-D transform: the lower envelope of the parabolas w2 (x - q)^2 + f(q). */
struct Envelope
{
  std::vector<int> v;
  std::vector<double> z;
  std::vector<float> f;
  std::vector<std::uint32_t> feature;
  void resize(int n)
  {
    v.resize(static_cast<std::size_t>(n));
    z.resize(static_cast<std::size_t>(n) + 1);
    f.resize(static_cast<std::size_t>(n));
    feature.resize(static_cast<std::size_t>(n));
  }
};

/** Exact 1-D squared-distance transform with its arg-min (Felzenszwalb and Huttenlocher 2012) of the
  * line of n voxels at `first` with `stride` in d2 / nearest, spacing^2 = w2; in place. */
void
transformLine(float* d2, std::uint32_t* nearest, std::size_t first, std::size_t stride, int n, double w2, Envelope& e)
{
  for (int q = 0; q < n; ++q) {
    e.f[static_cast<std::size_t>(q)] = d2[first + static_cast<std::size_t>(q) * stride];
    e.feature[static_cast<std::size_t>(q)] = nearest[first + static_cast<std::size_t>(q) * stride];
  }
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = e.f[static_cast<std::size_t>(q)];
    if (fq == kFar)
      continue;
    double s = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const int r = e.v[static_cast<std::size_t>(k)];
      s = ((fq + w2 * q * q) - (e.f[static_cast<std::size_t>(r)] + w2 * r * r)) / (2.0 * w2 * (q - r));
      if (s > e.z[static_cast<std::size_t>(k)])
        break;
      --k;
    }
    ++k;
    e.v[static_cast<std::size_t>(k)] = q;
    e.z[static_cast<std::size_t>(k)] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
    e.z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0)
    return; // no seed on this line: everything stays far
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (e.z[static_cast<std::size_t>(k) + 1] < q)
      ++k;
    const int r = e.v[static_cast<std::size_t>(k)];
    d2[first + static_cast<std::size_t>(q) * stride] =
      static_cast<float>(w2 * (q - r) * (q - r) + e.f[static_cast<std::size_t>(r)]);
    nearest[first + static_cast<std::size_t>(q) * stride] = e.feature[static_cast<std::size_t>(r)];
  }
}

} // namespace

SurfaceDistanceMap::SurfaceDistanceMap(const VolumeImage& image, std::vector<Vec3> points, int threads)
: dims_(image.dims()), spacing_(image.spacing()), origin_(image.origin()), points_(std::move(points))
{
  if (image.empty())
    throw InvalidInputError("surface distance map: the volume image is empty");
  if (points_.empty())
    throw InvalidInputError("surface distance map: no surface points");
  if (points_.size() >= kInvalidIndex)
    throw InvalidInputError("surface distance map: too many surface points");
  for (const Vec3& p : points_)
    if (!isFinite(p))
      throw InvalidInputError("surface distance map: a surface point is not finite");
  const std::size_t n = image.size();
  // Seeds: the corners of the cell of every point, each keeping its nearest point.
  nearest_.assign(n, kInvalidIndex);
  std::vector<float> d2(n, kFar);
  for (std::uint32_t s = 0; s < points_.size(); ++s) {
    const VoxelCell c = image.cell(image.worldToVoxel(points_[s]));
    for (int corner = 0; corner < 8; ++corner) {
      const int i = c.i + (corner & 1), j = c.j + ((corner >> 1) & 1), k = c.k + ((corner >> 2) & 1);
      const std::size_t v = image.index(i, j, k);
      const double d = squaredDistance(image.voxelToWorld({double(i), double(j), double(k)}), points_[s]);
      if (nearest_[v] == kInvalidIndex || d < squaredDistance(image.voxelToWorld({double(i), double(j), double(k)}),
                                                              points_[nearest_[v]]))
        nearest_[v] = s;
    }
  }
  // Every voxel takes the point of its nearest seed voxel: the exact separable distance transform of
  // the seeds, one axis after the other, carrying the arg-min.
  for (std::size_t v = 0; v < n; ++v)
    if (nearest_[v] != kInvalidIndex)
      d2[v] = 0.0f;
  const std::size_t nx = static_cast<std::size_t>(dims_[0]), ny = static_cast<std::size_t>(dims_[1]);
  const std::size_t stride[3] = {1, nx, nx * ny};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const long lines = static_cast<long>(dims_[a1]) * dims_[a2];
    const double w2 = spacing_[axis] * spacing_[axis];
#pragma omp parallel num_threads(detail::threadCount(threads))
    {
      Envelope e;
      e.resize(dims_[axis]);
#pragma omp for schedule(static)
      for (long line = 0; line < lines; ++line) {
        const std::size_t p1 = static_cast<std::size_t>(line % dims_[a1]), p2 = static_cast<std::size_t>(line / dims_[a1]);
        transformLine(d2.data(), nearest_.data(), p1 * stride[a1] + p2 * stride[a2], stride[axis], dims_[axis], w2, e);
      }
    }
  }
}

bool
SurfaceDistanceMap::nearest(const Vec3& position, Vec3& point) const
{
  if (!isFinite(position))
    return false;
  std::size_t best_index = kInvalidIndex;
  double best = std::numeric_limits<double>::infinity();
  int base[3];
  for (int a = 0; a < 3; ++a) {
    const double u = std::clamp((position[a] - origin_[a]) / spacing_[a], 0.0, dims_[a] - 1.0);
    base[a] = std::min(static_cast<int>(u), dims_[a] - 2);
  }
  for (int corner = 0; corner < 8; ++corner) {
    const std::size_t v =
      static_cast<std::size_t>(base[0] + (corner & 1)) +
      static_cast<std::size_t>(dims_[0]) *
        (static_cast<std::size_t>(base[1] + ((corner >> 1) & 1)) +
         static_cast<std::size_t>(dims_[1]) * static_cast<std::size_t>(base[2] + ((corner >> 2) & 1)));
    const std::uint32_t s = nearest_[v];
    if (s == kInvalidIndex)
      continue;
    const double d = squaredDistance(position, points_[s]);
    if (d < best) {
      best = d;
      best_index = s;
    }
  }
  if (best_index == kInvalidIndex)
    return false;
  point = points_[best_index];
  return true;
}

} // namespace pcl_simplex
