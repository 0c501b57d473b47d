#include "voxel_grid.h"

#include "parallel.h"

#include <algorithm>
#include <limits>

namespace pcl_simplex {
namespace detail {

namespace {

constexpr float kFar = 1e20f;

/** 1-D squared distance transform of f (length n) into d: the lower envelope of the parabolas
  * (x - p)^2 + f[p] (Felzenszwalb and Huttenlocher). v and z are scratch. */
void
transform1d(const float* f, int n, float* d, std::vector<int>& v, std::vector<double>& z)
{
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  auto meet = [&](int q, int p) { // where the parabolas of q and p intersect
    return ((double(f[q]) + double(q) * q) - (double(f[p]) + double(p) * p)) / (2.0 * (q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[static_cast<std::size_t>(k)]);
    while (s <= z[static_cast<std::size_t>(k)]) {
      --k;
      s = meet(q, v[static_cast<std::size_t>(k)]);
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(k) + 1] < q)
      ++k;
    const int p = v[static_cast<std::size_t>(k)];
    d[q] = static_cast<float>(double(q - p) * (q - p) + f[p]);
  }
}

} // namespace

std::vector<float>
squaredDistanceTransform(const VoxelGrid& g, const std::vector<std::uint8_t>& feature, int threads)
{
  std::vector<float> d(g.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = feature[i] ? 0.0f : kFar;
  const int dims[3] = {g.nx, g.ny, g.nz};
  const std::size_t strides[3] = {1, static_cast<std::size_t>(g.nx), static_cast<std::size_t>(g.nx) * g.ny};
  for (int axis = 0; axis < 3; ++axis) {
    const int n = dims[axis];
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const long lines = static_cast<long>(dims[a]) * dims[b];
#pragma omp parallel num_threads(detail::threadCount(threads))
    {
      std::vector<float> f(static_cast<std::size_t>(n)), out(static_cast<std::size_t>(n));
      std::vector<double> z;
      std::vector<int> v;
#pragma omp for schedule(static)
      for (long line = 0; line < lines; ++line) {
        const std::size_t ia = static_cast<std::size_t>(line % dims[a]), ib = static_cast<std::size_t>(line / dims[a]);
        const std::size_t base = ia * strides[a] + ib * strides[b];
        for (int q = 0; q < n; ++q)
          f[static_cast<std::size_t>(q)] = d[base + static_cast<std::size_t>(q) * strides[axis]];
        transform1d(f.data(), n, out.data(), v, z);
        for (int q = 0; q < n; ++q)
          d[base + static_cast<std::size_t>(q) * strides[axis]] = std::min(out[static_cast<std::size_t>(q)], kFar);
      }
    }
  }
  return d;
}

std::vector<std::uint8_t>
floodFill(const VoxelGrid& g, const std::vector<std::uint8_t>& blocked)
{
  std::vector<std::uint8_t> reached(g.size(), 0);
  if (g.size() == 0 || blocked[0])
    return reached;
  std::vector<std::size_t> stack{0};
  reached[0] = 1;
  const std::size_t sx = 1, sy = static_cast<std::size_t>(g.nx), sz = static_cast<std::size_t>(g.nx) * g.ny;
  while (!stack.empty()) {
    const std::size_t v = stack.back();
    stack.pop_back();
    const int i = static_cast<int>(v % sy), j = static_cast<int>((v / sy) % static_cast<std::size_t>(g.ny)),
              k = static_cast<int>(v / sz);
    auto push = [&](std::size_t w) {
      if (!reached[w] && !blocked[w]) {
        reached[w] = 1;
        stack.push_back(w);
      }
    };
    if (i > 0)
      push(v - sx);
    if (i + 1 < g.nx)
      push(v + sx);
    if (j > 0)
      push(v - sy);
    if (j + 1 < g.ny)
      push(v + sy);
    if (k > 0)
      push(v - sz);
    if (k + 1 < g.nz)
      push(v + sz);
  }
  return reached;
}

} // namespace detail
} // namespace pcl_simplex
