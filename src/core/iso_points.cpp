#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/iso_points.h>

#include "parallel.h"

#include <cmath>

namespace pcl_simplex {

std::vector<Vec3>
isoSurfacePoints(const VolumeImage& image, double iso, std::size_t stride, int threads)
{
  if (image.empty())
    throw InvalidInputError("iso-surface points: the volume image is empty");
  if (!std::isfinite(iso))
    throw InvalidInputError("iso-surface points: the iso-value is not finite");
  if (stride < 1)
    throw InvalidInputError("iso-surface points: stride 0, expected >= 1");
  const auto& d = image.dims();
  const float* v = image.values().data();
  // One list per slice (k), concatenated in order: the same points for any thread count.
  std::vector<std::vector<Vec3>> slices(static_cast<std::size_t>(d[2]));
#pragma omp parallel for schedule(dynamic, 1) num_threads(detail::threadCount(threads))
  for (int k = 0; k < d[2]; ++k) {
    std::vector<Vec3>& out = slices[static_cast<std::size_t>(k)];
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const double a = v[image.index(i, j, k)];
        const int at[3] = {i, j, k};
        bool below_neighbor = false;
        for (int axis = 0; axis < 3; ++axis) {
          int lo[3] = {i, j, k};
          if (at[axis] > 0) { // the edge to the lower neighbour: the node's own equality test
            --lo[axis];
            below_neighbor = below_neighbor || v[image.index(lo[0], lo[1], lo[2])] < iso;
          }
          if (at[axis] + 1 >= d[axis])
            continue;
          int hi[3] = {i, j, k};
          ++hi[axis];
          const double b = v[image.index(hi[0], hi[1], hi[2])];
          below_neighbor = below_neighbor || b < iso;
          if ((a < iso && b > iso) || (a > iso && b < iso)) {
            Vec3 u{static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)};
            u[axis] += (iso - a) / (b - a);
            out.push_back(image.voxelToWorld(u));
          }
        }
        if (a == iso && below_neighbor)
          out.push_back(image.voxelToWorld({static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)}));
      }
  }
  std::vector<Vec3> points;
  std::size_t total = 0;
  for (const auto& s : slices)
    total += s.size();
  points.reserve(total / stride + 1);
  std::size_t n = 0;
  for (const auto& s : slices)
    for (const Vec3& p : s)
      if (n++ % stride == 0)
        points.push_back(p);
  return points;
}

} // namespace pcl_simplex
