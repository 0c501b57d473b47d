#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/bvh.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/self_intersection.h>
#include <pcl_simplex/core/triangle_triangle.h>

#include "parallel.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace pcl_simplex {

namespace {

/** Two triangles sharing edge (u, v), opposite vertices p and q: folded onto each other? */
bool
foldedOverSharedEdge(const Vec3& u, const Vec3& v, const Vec3& p, const Vec3& q, double eps)
{
  const Vec3 e = v - u;
  const double e2 = squaredNorm(e);
  if (!(e2 > 0.0))
    return false;
  const Vec3 n = normalized(cross(e, p - u));
  if (squaredNorm(n) == 0.0)
    return false;
  const Vec3 uq = q - u;
  if (std::abs(dot(n, uq)) > eps)
    return false; // not coplanar: the planes meet in line uv only
  // In-plane components perpendicular to the edge.
  const Vec3 up = p - u;
  const Vec3 p_perp = up - (dot(up, e) / e2) * e;
  const Vec3 q_perp = uq - (dot(uq, e) / e2) * e;
  return dot(p_perp, q_perp) > 0.0;
}

} // namespace

bool
meshTrianglesIntersect(const TriangleMesh& mesh, std::uint32_t i, std::uint32_t j, double eps)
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

namespace {

/** Fewest indexed triangles per thread for which the search builds one BVH per thread. */
constexpr std::size_t kTrianglesPerBuildThread = 4096;

/** The pairs (i, j) of valid triangles that intersect, i from queries and j from the BVH over
  * indexed; a pair found from both sides (both in queries and indexed) is kept once (i < j). */
SelfIntersections
collectPairs(const TriangleMesh& mesh, const std::vector<std::uint32_t>& queries,
             const std::vector<std::uint32_t>& indexed, const std::vector<std::uint8_t>& is_query,
             const std::vector<std::uint8_t>& is_indexed, double eps, int threads, std::size_t max_examples)
{
  SelfIntersections result;
  const std::size_t n = mesh.triangles.size();
  std::vector<std::uint8_t> involved(n, 0);
  if (queries.empty() || indexed.empty()) {
    result.involved = std::move(involved);
    return result;
  }
  const int n_threads = detail::threadCount(threads);
  // One BVH per thread over a slab of the indexed triangles (cut along the longest axis of their
  // box), built at the same time: the build is the serial part of a search.
  const std::size_t parts = indexed.size() >= kTrianglesPerBuildThread * 2 && n_threads > 1
                              ? std::min<std::size_t>(static_cast<std::size_t>(n_threads), indexed.size() / kTrianglesPerBuildThread)
                              : 1;
  std::vector<std::uint32_t> order = indexed;
  if (parts > 1) {
    Bounds box;
    for (std::uint32_t t : order)
      box.extend(mesh.points[mesh.triangles[t][0]]);
    const Vec3 ext = box.max - box.min;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    const auto key = [&](std::uint32_t t) {
      const Vec3& p = mesh.points[mesh.triangles[t][0]];
      return axis == 0 ? p.x : (axis == 1 ? p.y : p.z);
    };
    for (std::size_t k = 1; k < parts; ++k)
      std::nth_element(order.begin() + static_cast<long>((k - 1) * order.size() / parts),
                       order.begin() + static_cast<long>(k * order.size() / parts), order.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  }
  std::vector<TriangleBvh> forest(parts);
#pragma omp parallel for schedule(static, 1) num_threads(static_cast<int>(parts))
  for (long k = 0; k < static_cast<long>(parts); ++k) {
    const std::vector<std::uint32_t> slab(order.begin() + static_cast<long>(static_cast<std::size_t>(k) * order.size() / parts),
                                          order.begin() + static_cast<long>(static_cast<std::size_t>(k + 1) * order.size() / parts));
    forest[static_cast<std::size_t>(k)].build(mesh, slab);
  }
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found;
  found.resize(static_cast<std::size_t>(n_threads));
  std::size_t pairs = 0;
  const std::int64_t n_queries = static_cast<std::int64_t>(queries.size());
#pragma omp parallel num_threads(n_threads) reduction(+ : pairs) if (n_queries > 2000)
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
    for (std::int64_t k = 0; k < n_queries; ++k) {
      const std::uint32_t i = queries[static_cast<std::size_t>(k)];
      const auto& t = mesh.triangles[i];
      const Vec3& a = mesh.points[t[0]];
      const Vec3& b = mesh.points[t[1]];
      const Vec3& c = mesh.points[t[2]];
      const Vec3 margin{eps, eps, eps};
      const Vec3 lo = cwiseMin(cwiseMin(a, b), c) - margin;
      const Vec3 hi = cwiseMax(cwiseMax(a, b), c) + margin;
      candidates.clear();
      for (const TriangleBvh& bvh : forest)
        bvh.overlappingTriangles(lo, hi, candidates);
      for (std::uint32_t j : candidates) {
        if (j == i || (j < i && is_query[j] && is_indexed[i]))
          continue; // the pair is (or was) tested from j's side
        if (meshTrianglesIntersect(mesh, i, j, eps)) {
          ++pairs;
          local.emplace_back(std::min(i, j), std::max(i, j));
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

/** eps of the rule: relative_tolerance x the diagonal of the non-degenerate triangles' box. */
double
contactTolerance(const TriangleMesh& mesh, double relative_tolerance)
{
  Bounds box;
  const std::size_t n_points = mesh.points.size();
  for (const auto& tri : mesh.triangles)
    if (!isDegenerateTriangle(tri, n_points))
      for (int k = 0; k < 3; ++k)
        box.extend(mesh.points[tri[k]]);
  return relative_tolerance * box.diagonal();
}

} // namespace

SelfIntersections
countSelfIntersections(const TriangleMesh& mesh, double relative_tolerance, int threads,
                       std::size_t max_examples)
{
  const std::size_t n = mesh.triangles.size();
  const std::vector<std::uint32_t> valid = nonDegenerateTriangles(mesh);
  if (valid.size() < 2) {
    SelfIntersections result;
    result.skipped_degenerate = n - valid.size();
    result.involved.assign(n, 0);
    return result;
  }
  std::vector<std::uint8_t> all(n, 1);
  SelfIntersections result = collectPairs(mesh, valid, valid, all, all, contactTolerance(mesh, relative_tolerance),
                                          threads, max_examples);
  result.skipped_degenerate = n - valid.size();
  return result;
}

SelfIntersections
countSelfIntersectionsTouching(const TriangleMesh& mesh, const std::vector<std::uint8_t>& candidates,
                               double relative_tolerance, int threads, std::size_t max_examples)
{
  const std::size_t n = mesh.triangles.size();
  if (candidates.size() != n)
    throw InvalidInputError("countSelfIntersectionsTouching: " + std::to_string(candidates.size()) +
                            " candidate flags for " + std::to_string(n) + " triangles");
  const std::vector<std::uint32_t> valid = nonDegenerateTriangles(mesh);
  std::vector<std::uint32_t> indexed;
  for (std::uint32_t t : valid)
    if (candidates[t])
      indexed.push_back(t);
  std::vector<std::uint8_t> all(n, 1);
  // Every valid triangle is queried against the BVH of the candidates: a pair of two
  // non-candidates is never tested.
  SelfIntersections result = collectPairs(mesh, valid, indexed, all, candidates,
                                          contactTolerance(mesh, relative_tolerance), threads, max_examples);
  result.skipped_degenerate = n - valid.size();
  return result;
}

} // namespace pcl_simplex
