#include <pcl_simplex/eval/sampling.h>

#include "../core/parallel.h"

#include <algorithm>
#include <cmath>

namespace pcl_simplex {
namespace eval {

namespace {

/** SplitMix64 finaliser: a good 64-bit mix of a counter. */
inline std::uint64_t
splitMix64(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/** Uniform double in [0, 1) from the top 53 bits. */
inline double
unitDouble(std::uint64_t bits)
{
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

} // namespace

SurfaceSamples
sampleSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed, int threads)
{
  SurfaceSamples samples;
  if (!isValidMesh(mesh))
    return samples;
  const std::size_t n_tri = mesh.triangles.size();
  std::vector<double> cdf(n_tri);
  double total = 0.0;
  for (std::size_t t = 0; t < n_tri; ++t) {
    total += doubleArea(mesh, t);
    cdf[t] = total;
  }
  if (count == 0 || !(total > 0.0) || !std::isfinite(total))
    return samples;

  std::vector<Vec3> points(count);
  std::vector<std::uint32_t> tris(count);
  const std::uint64_t stream = splitMix64(seed ^ 0x5EEDC0FFEEull);
  const std::int64_t n = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(static) num_threads(detail::threadCount(threads)) if (n > 20000)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::uint64_t key = stream + 3ull * static_cast<std::uint64_t>(i);
    const double u0 = unitDouble(splitMix64(key));
    const double u1 = unitDouble(splitMix64(key + 1));
    const double u2 = unitDouble(splitMix64(key + 2));
    // First triangle whose cumulative area exceeds u0 * total (never a zero-area triangle, since
    // its cumulative value equals its predecessor's).
    const double target = u0 * total;
    std::size_t t = static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), target) -
                                             cdf.begin());
    t = std::min(t, n_tri - 1);
    while (t > 0 && cdf[t] == cdf[t - 1]) // only for target rounding onto the last value
      --t;
    const auto& tri = mesh.triangles[t];
    const Vec3& a = mesh.points[tri[0]];
    const Vec3& b = mesh.points[tri[1]];
    const Vec3& c = mesh.points[tri[2]];
    const double r = std::sqrt(u1);
    const double wa = 1.0 - r;
    const double wb = r * (1.0 - u2);
    const double wc = r * u2;
    points[i] = wa * a + wb * b + wc * c;
    tris[i] = static_cast<std::uint32_t>(t);
  }

  // Stable counting sort by triangle id.
  std::vector<std::size_t> start(n_tri + 1, 0);
  for (std::uint32_t t : tris)
    ++start[t + 1];
  for (std::size_t t = 0; t < n_tri; ++t)
    start[t + 1] += start[t];
  samples.points.resize(count);
  samples.triangles.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t dst = start[tris[i]]++;
    samples.points[dst] = points[i];
    samples.triangles[dst] = tris[i];
  }
  return samples;
}

} // namespace eval
} // namespace pcl_simplex
