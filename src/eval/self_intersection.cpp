#include <pcl_simplex/eval/bvh.h>
#include <pcl_simplex/eval/self_intersection.h>
#include <pcl_simplex/eval/triangle_triangle.h>

#include "parallel.h"
#include "vec_math.h"

#include <algorithm>
#include <cmath>

namespace pcl_simplex {
namespace eval {

namespace {

/** Two triangles sharing edge (u, v), opposite vertices p and q: folded onto each other? */
bool
foldedOverSharedEdge(const Point3& u, const Point3& v, const Point3& p, const Point3& q, double eps)
{
  using namespace detail;
  const Point3 e = sub(v, u);
  const double e2 = squaredNorm(e);
  if (!(e2 > 0.0))
    return false;
  const Point3 n = normalized(cross(e, sub(p, u)));
  if (squaredNorm(n) == 0.0)
    return false;
  const Point3 uq = sub(q, u);
  if (std::abs(dot(n, uq)) > eps)
    return false; // not coplanar: the planes meet in line uv only
  // In-plane components perpendicular to the edge.
  const Point3 up = sub(p, u);
  const Point3 p_perp = sub(up, scale(dot(up, e) / e2, e));
  const Point3 q_perp = sub(uq, scale(dot(uq, e) / e2, e));
  return dot(p_perp, q_perp) > 0.0;
}

} // namespace

bool
meshTrianglesIntersect(const Mesh& mesh, std::uint32_t i, std::uint32_t j, double eps)
{
  const auto& ti = mesh.triangles[i];
  const auto& tj = mesh.triangles[j];
  int shared = 0;
  int si[3], sj[3]; // positions of shared vertices in ti and tj
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (ti[a] == tj[b]) {
        si[shared] = a;
        sj[shared] = b;
        ++shared;
      }
  const auto& P = mesh.points;
  if (shared >= 3)
    return true;
  if (shared == 2) {
    const int oi = 3 - si[0] - si[1];
    const int oj = 3 - sj[0] - sj[1];
    return foldedOverSharedEdge(P[ti[si[0]]], P[ti[si[1]]], P[ti[oi]], P[tj[oj]], eps);
  }
  if (shared == 1) {
    const int i1 = (si[0] + 1) % 3, i2 = (si[0] + 2) % 3;
    const int j1 = (sj[0] + 1) % 3, j2 = (sj[0] + 2) % 3;
    return segmentIntersectsTriangle(P[ti[i1]], P[ti[i2]], P[tj[0]], P[tj[1]], P[tj[2]], eps) ||
           segmentIntersectsTriangle(P[tj[j1]], P[tj[j2]], P[ti[0]], P[ti[1]], P[ti[2]], eps);
  }
  return trianglesIntersect(P[ti[0]], P[ti[1]], P[ti[2]], P[tj[0]], P[tj[1]], P[tj[2]], eps);
}

SelfIntersections
countSelfIntersections(const Mesh& mesh, double relative_tolerance, int threads,
                       std::size_t max_examples)
{
  SelfIntersections result;
  const std::size_t n = mesh.triangles.size();
  std::vector<double> areas(n, 0.0);
  double largest = 0.0;
  const std::size_t n_points = mesh.points.size();
  BoundingBox box;
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= n_points || tri[1] >= n_points || tri[2] >= n_points || tri[0] == tri[1] ||
        tri[1] == tri[2] || tri[2] == tri[0])
      continue;
    for (int k = 0; k < 3; ++k)
      box.extend(mesh.points[tri[k]]);
    areas[t] = doubleArea(mesh, t);
    if (std::isfinite(areas[t]))
      largest = std::max(largest, areas[t]);
  }
  std::vector<std::uint32_t> valid;
  valid.reserve(n);
  for (std::size_t t = 0; t < n; ++t)
    if (areas[t] > 1e-12 * largest)
      valid.push_back(static_cast<std::uint32_t>(t));
  result.skipped_degenerate = n - valid.size();
  if (valid.size() < 2) {
    result.involved.assign(n, 0);
    return result;
  }

  TriangleBvh bvh;
  bvh.build(mesh, valid);
  const double eps = relative_tolerance * box.diagonal();

  std::vector<std::uint8_t> involved(n, 0);
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found;
  const int n_threads = detail::threadCount(threads);
  found.resize(static_cast<std::size_t>(n_threads));
  std::size_t pairs = 0;
  const std::int64_t n_valid = static_cast<std::int64_t>(valid.size());
#pragma omp parallel num_threads(n_threads) reduction(+ : pairs) if (n_valid > 2000)
  {
#ifdef _OPENMP
    const int tid = omp_get_thread_num();
#else
    const int tid = 0;
#endif
    std::vector<std::uint32_t> candidates;
    candidates.reserve(64);
    auto& local = found[static_cast<std::size_t>(tid)];
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t k = 0; k < n_valid; ++k) {
      const std::uint32_t i = valid[static_cast<std::size_t>(k)];
      const auto& t = mesh.triangles[i];
      Point3 lo = mesh.points[t[0]], hi = mesh.points[t[0]];
      for (int c = 1; c < 3; ++c)
        for (int d = 0; d < 3; ++d) {
          lo[d] = std::min(lo[d], mesh.points[t[c]][d]);
          hi[d] = std::max(hi[d], mesh.points[t[c]][d]);
        }
      for (int d = 0; d < 3; ++d) {
        lo[d] -= eps;
        hi[d] += eps;
      }
      candidates.clear();
      bvh.overlappingTriangles(lo, hi, candidates);
      for (std::uint32_t j : candidates) {
        if (j <= i)
          continue;
        if (meshTrianglesIntersect(mesh, i, j, eps)) {
          ++pairs;
          local.emplace_back(i, j);
        }
      }
    }
  }
  result.pairs = pairs;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> all;
  for (const auto& local : found)
    all.insert(all.end(), local.begin(), local.end());
  for (const auto& pr : all) {
    involved[pr.first] = 1;
    involved[pr.second] = 1;
    int shared = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        shared += mesh.triangles[pr.first][a] == mesh.triangles[pr.second][b] ? 1 : 0;
    ++result.pairs_by_shared_vertices[static_cast<std::size_t>(std::min(shared, 3))];
  }
  for (std::uint8_t f : involved)
    result.triangles += f;
  result.involved = std::move(involved);
  const std::size_t keep = std::min(max_examples, all.size());
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(keep), all.end());
  result.examples.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(keep));
  return result;
}

} // namespace eval
} // namespace pcl_simplex
