#include <chrono>
#include <cstdio>
#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/envelope.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/topology_operators.h>
#include <pcl_simplex/core/validation.h>

#include "point_grid.h"
#include "voxel_grid.h"

#include "parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl_simplex {

namespace {

using detail::VoxelGrid;

/** The grid never has more voxels than this (a coarser voxel is used instead): 64 M bytes of
  * flags and 256 MB of distances at the most. */
constexpr std::size_t kMaxVoxels = 64u << 20;
/** The first shell radii tried, in voxels (then 3, 5, 8, 12, ...: each about 1.5 times the last),
  * measured to the points themselves. A shell thinner than two voxels (0.75: 1.5 across) stops a
  * 6-connected flood fill when the points are much denser than the voxels, the case of a complete
  * sample (0.6 leaves holes where the random sampling thins); sparser points, and scan holes, need
  * the wider ones. From 3 voxels on, the distance to the occupied voxels' centres stands in for it
  * (its rounding, up to half a voxel diagonal, is small against the radius, and the exact search
  * grows with the cube of the radius). */
constexpr std::array<double, 4> kFirstRadii = {0.75, 1.0, 1.5, 2.0};
/** Half the diagonal of a voxel, in voxels: the farthest a point lies from its voxel's centre. */
constexpr double kHalfVoxelDiagonal = 0.8660254037844386;

/** Marching tetrahedra over the grid nodes (voxel centres) on the scalar g (inside where g > 0),
  * each cube split into the 6 tetrahedra of its Kuhn triangulation (the same diagonal on shared
  * faces, so the surface is closed); triangles oriented with their normal toward g < 0. */
TriangleMesh
marchingTetrahedra(const VoxelGrid& grid, const std::vector<float>& g)
{
  // Cube corners: bit 0 = +x, bit 1 = +y, bit 2 = +z. Tetrahedron (0, e_a, e_a + e_b, 7) for each
  // order (a, b, c) of the axes; each stored positively oriented.
  std::array<std::array<int, 4>, 6> tets{};
  {
    const int axes[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
    auto corner = [](int c) { return Vec3{double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; };
    for (int t = 0; t < 6; ++t) {
      std::array<int, 4> tet{{0, axes[t][0], axes[t][0] | axes[t][1], 7}};
      const Vec3 p0 = corner(tet[0]);
      if (dot(cross(corner(tet[1]) - p0, corner(tet[2]) - p0), corner(tet[3]) - p0) < 0.0)
        std::swap(tet[2], tet[3]);
      tets[static_cast<std::size_t>(t)] = tet;
    }
  }
  auto parity = [](const std::array<int, 4>& p) {
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        inversions += p[static_cast<std::size_t>(i)] > p[static_cast<std::size_t>(j)];
    return inversions % 2;
  };
  TriangleMesh out;
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_of_edge;
  auto edgeVertex = [&](std::size_t a, std::size_t b, const Vec3& pa, const Vec3& pb, float ga, float gb) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    auto [it, inserted] = vertex_of_edge.emplace(key, static_cast<std::uint32_t>(out.points.size()));
    if (inserted) {
      const double t = ga / (ga - gb);
      out.points.push_back(pa + t * (pb - pa));
    }
    return it->second;
  };
  std::array<std::size_t, 8> node{};
  std::array<Vec3, 8> pos{};
  std::array<float, 8> val{};
  for (int k = 0; k + 1 < grid.nz; ++k)
    for (int j = 0; j + 1 < grid.ny; ++j)
      for (int i = 0; i + 1 < grid.nx; ++i) {
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          const int ci = i + (c & 1), cj = j + ((c >> 1) & 1), ck = k + ((c >> 2) & 1);
          node[static_cast<std::size_t>(c)] = grid.index(ci, cj, ck);
          val[static_cast<std::size_t>(c)] = g[node[static_cast<std::size_t>(c)]];
          inside += val[static_cast<std::size_t>(c)] > 0.0f;
        }
        if (inside == 0 || inside == 8)
          continue;
        for (int c = 0; c < 8; ++c)
          pos[static_cast<std::size_t>(c)] = grid.centre(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        for (const auto& tet : tets) {
          std::array<int, 4> in{}, outs{};
          int ni = 0, no = 0;
          for (int q = 0; q < 4; ++q) {
            if (val[static_cast<std::size_t>(tet[static_cast<std::size_t>(q)])] > 0.0f)
              in[static_cast<std::size_t>(ni++)] = q;
            else
              outs[static_cast<std::size_t>(no++)] = q;
          }
          if (ni == 0 || ni == 4)
            continue;
          auto ev = [&](int q, int r) {
            const int a = tet[static_cast<std::size_t>(q)], b = tet[static_cast<std::size_t>(r)];
            return edgeVertex(node[static_cast<std::size_t>(a)], node[static_cast<std::size_t>(b)],
                              pos[static_cast<std::size_t>(a)], pos[static_cast<std::size_t>(b)],
                              val[static_cast<std::size_t>(a)], val[static_cast<std::size_t>(b)]);
          };
          if (ni == 1 || ni == 3) {
            // The lone vertex s and the others (b, c, d) with (s, b, c, d) an even permutation of
            // the positive tetrahedron: (sb, sc, sd) faces away from s.
            const int s = ni == 1 ? in[0] : outs[0];
            std::array<int, 4> p{{s, 0, 0, 0}};
            int m = 1;
            for (int q = 0; q < 4; ++q)
              if (q != s)
                p[static_cast<std::size_t>(m++)] = q;
            if (parity(p))
              std::swap(p[2], p[3]);
            const std::uint32_t x = ev(p[0], p[1]), y = ev(p[0], p[2]), z = ev(p[0], p[3]);
            if (ni == 1)
              out.triangles.push_back({x, y, z}); // normal away from the inside vertex
            else
              out.triangles.push_back({x, z, y}); // normal toward the outside vertex
          }
          else {
            // Inside a, b and outside c, d: the quad (ac, ad, bd, bc) faces c, d when (a, b, c, d)
            // is an even permutation.
            const std::array<int, 4> p{{in[0], in[1], outs[0], outs[1]}};
            const std::uint32_t ac = ev(p[0], p[2]), ad = ev(p[0], p[3]), bd = ev(p[1], p[3]), bc = ev(p[1], p[2]);
            if (!parity(p)) {
              out.triangles.push_back({ac, ad, bd});
              out.triangles.push_back({ac, bd, bc});
            }
            else {
              out.triangles.push_back({ac, bc, bd});
              out.triangles.push_back({ac, bd, ad});
            }
          }
        }
      }
  return out;
}

/** Keep the triangles of the components with at least min_fraction of the largest's triangles. */
void
dropSmallComponents(TriangleMesh& mesh, double min_fraction)
{
  std::vector<std::uint32_t> parent(mesh.points.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    const std::uint32_t a = find(t[0]);
    parent[find(t[1])] = a;
    parent[find(t[2])] = a;
  }
  std::unordered_map<std::uint32_t, std::size_t> size;
  for (const auto& t : mesh.triangles)
    ++size[find(t[0])];
  std::size_t largest = 0;
  for (const auto& kv : size)
    largest = std::max(largest, kv.second);
  std::vector<std::array<std::uint32_t, 3>> kept;
  for (const auto& t : mesh.triangles)
    if (static_cast<double>(size[find(t[0])]) >= min_fraction * static_cast<double>(largest))
      kept.push_back(t);
  mesh.triangles = std::move(kept);
}

} // namespace

void
EnvelopeParams::validate() const
{
  if (resolution < 16 || resolution > 1024)
    throw InvalidInputError("envelope resolution = " + std::to_string(resolution) + ", expected 16 to 1024");
  detail::requireInRange(max_closing, 0.0, 1.0, true, "envelope max closing");
  if (!(min_interior > 0.0 && min_interior < 1.0))
    throw InvalidInputError("envelope min interior = " + std::to_string(min_interior) + ", expected (0, 1)");
  detail::requireInRange(min_component, 0.0, 1.0, false, "envelope min component");
  if (vertices < 20)
    throw InvalidInputError("envelope vertices = " + std::to_string(vertices) + ", expected at least 20");
  if (threads < 0)
    throw InvalidInputError("envelope threads = " + std::to_string(threads) + ", expected >= 0");
}

std::size_t
decimate(SimplexMesh& mesh, std::size_t target, int threads)
{
  const std::size_t start = mesh.numVertices();
  const int n_threads = detail::threadCount(threads);
  std::vector<double> area;
  std::vector<std::pair<double, DartId>> candidates;
  std::vector<std::vector<std::pair<double, DartId>>> found(static_cast<std::size_t>(n_threads));
  std::vector<std::uint8_t> dirty;
  std::vector<FaceId> touched;
  const auto cheaper = [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  };
  while (mesh.numVertices() > target) {
    // The candidates of a pass, gathered and sorted in parallel (the order is total: the same for
    // any thread count). Edges whose removal the faces' degrees forbid are left out: their four
    // faces keep their degrees until one of them is dirty, and then the edge is skipped anyway.
    const long nf = static_cast<long>(mesh.faceCapacity());
    const long nv = static_cast<long>(mesh.vertexCapacity());
    area.assign(static_cast<std::size_t>(nf), 0.0);
#pragma omp parallel num_threads(n_threads)
    {
#pragma omp for schedule(static)
      for (long f = 0; f < nf; ++f)
        if (mesh.isAlive(FaceId(static_cast<std::uint32_t>(f))))
          area[static_cast<std::size_t>(f)] = faceArea(mesh, FaceId(static_cast<std::uint32_t>(f)));
#ifdef _OPENMP
      auto& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
#else
      auto& mine = found[0];
#endif
      mine.clear();
#pragma omp for schedule(static)
      for (long v = 0; v < nv; ++v) {
        if (!mesh.isAlive(VertexId(static_cast<std::uint32_t>(v))))
          continue;
        for (int i = 0; i < 3; ++i) {
          const DartId d = SimplexMesh::dart(VertexId(static_cast<std::uint32_t>(v)), i), e = mesh.twin(d);
          if (d.idx() < e.idx() && removeEdgeKeepsDegrees(mesh, d))
            mine.emplace_back(area[mesh.faceOf(d).idx()] + area[mesh.faceOf(e).idx()], d);
        }
      }
    }
    candidates.clear();
    std::vector<std::size_t> bounds{0};
    for (const auto& part : found) {
      candidates.insert(candidates.end(), part.begin(), part.end());
      bounds.push_back(candidates.size());
    }
    // Each thread sorts its part, then the parts are merged pairwise.
#pragma omp parallel for schedule(static, 1) num_threads(n_threads)
    for (long t = 0; t < static_cast<long>(found.size()); ++t)
      std::sort(candidates.begin() + static_cast<long>(bounds[t]), candidates.begin() + static_cast<long>(bounds[t + 1]), cheaper);
    for (std::size_t t = 1; t < found.size(); ++t)
      std::inplace_merge(candidates.begin(), candidates.begin() + static_cast<long>(bounds[t]),
                         candidates.begin() + static_cast<long>(bounds[t + 1]), cheaper);
    dirty.assign(mesh.faceCapacity(), 0);
    std::size_t removed = 0;
    for (const auto& cand : candidates) {
      if (mesh.numVertices() <= target)
        break;
      const DartId d = cand.second;
      if (!mesh.isLiveDart(d))
        continue;
      const DartId e = mesh.twin(d);
      const FaceId faces[4] = {mesh.faceOf(d), mesh.faceOf(e), mesh.faceOf(SimplexMesh::rotCcw(d)),
                               mesh.faceOf(SimplexMesh::rotCcw(e))};
      bool skip = false;
      for (FaceId f : faces)
        skip = skip || f.idx() >= dirty.size() || dirty[f.idx()];
      if (skip || !canRemoveEdge(mesh, d))
        continue;
      const FaceId merged = removeEdge(mesh, d);
      ++removed;
      touched.clear();
      equalizeFaceDegrees(mesh, {merged, faces[2], faces[3]}, 8, &touched);
      if (dirty.size() < mesh.faceCapacity())
        dirty.resize(mesh.faceCapacity(), 0);
      for (FaceId f : faces)
        if (mesh.isAlive(f))
          dirty[f.idx()] = 1;
      for (FaceId f : touched)
        dirty[f.idx()] = 1;
    }
    if (removed == 0)
      break;
  }
  return start - mesh.numVertices();
}

Envelope
buildEnvelope(const std::vector<Vec3>& points, double spacing, const EnvelopeParams& params)
{
  params.validate();
  Envelope env;
  const Bounds bounds = computeBounds(points);
  const double diag = bounds.diagonal();
  if (!(diag > 0.0)) {
    env.reason = "the data has zero extent";
    return env;
  }
  double h = std::max(diag / params.resolution, 1.5 * std::max(0.0, spacing));
  VoxelGrid grid;
  for (;;) {
    const int pad = static_cast<int>(std::ceil(params.max_closing * diag / h)) + 2;
    const Vec3 ext = bounds.max - bounds.min;
    grid.h = h;
    grid.nx = static_cast<int>(std::ceil(ext.x / h)) + 1 + 2 * pad;
    grid.ny = static_cast<int>(std::ceil(ext.y / h)) + 1 + 2 * pad;
    grid.nz = static_cast<int>(std::ceil(ext.z / h)) + 1 + 2 * pad;
    grid.origin = bounds.min - static_cast<double>(pad) * h * Vec3{1, 1, 1};
    if (grid.size() <= kMaxVoxels)
      break;
    h *= 1.25;
  }
  env.voxel = h;
  const double r_limit = std::max(1.0, std::ceil(params.max_closing * diag / h));
  std::vector<std::uint8_t> occupied(grid.size(), 0);
  for (const Vec3& p : points) {
    const Vec3 q = (p - grid.origin) / h;
    occupied[grid.index(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)),
                        static_cast<int>(std::lround(q.z)))] = 1;
  }
  // Distances from the voxel centres to the points themselves, not to the centres of the voxels
  // that hold them (which add up to half a voxel diagonal): a voxel is in the shell of radius r
  // when a point lies within r voxels of its centre. The transform over the occupied voxels gives
  // the band where that can hold (within r + 0.87 voxels); there the points are searched.
  const std::vector<float> to_data = detail::squaredDistanceTransform(grid, occupied, params.threads);
  const detail::PointGrid point_grid(points, h, grid.size());
  std::vector<float> to_points(grid.size(), -1.0f); // in voxels; -1: not searched yet
  double searched = 0.0;                            // radius up to which to_points is known
  const auto searchBand = [&](double r) {
    const float band = static_cast<float>((r + kHalfVoxelDiagonal) * (r + kHalfVoxelDiagonal));
    const long n = static_cast<long>(grid.size());
#pragma omp parallel for schedule(dynamic, 4096) num_threads(detail::threadCount(params.threads))
    for (long v = 0; v < n; ++v) {
      if (to_data[static_cast<std::size_t>(v)] > band || to_points[static_cast<std::size_t>(v)] >= 0.0f)
        continue;
      const std::size_t u = static_cast<std::size_t>(v);
      const int i = static_cast<int>(u % static_cast<std::size_t>(grid.nx));
      const int j = static_cast<int>((u / static_cast<std::size_t>(grid.nx)) % static_cast<std::size_t>(grid.ny));
      const int k = static_cast<int>(u / (static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny)));
      const Vec3 c = grid.centre(i, j, k);
      const std::uint32_t near = point_grid.nearest(c, r * h);
      if (near != kInvalidIndex)
        to_points[u] = static_cast<float>(norm(points[near] - c) / h);
    }
    searched = r;
  };
  std::vector<std::uint8_t> shell(grid.size()), outside;
  double previous = 0.0; // the last radius tried
  for (std::size_t step = 0;; ++step) {
    const double r = step < kFirstRadii.size() ? kFirstRadii[step] : std::max(previous + 1.0, std::round(1.5 * previous));
    if (r > r_limit)
      break;
    if (r <= kFirstRadii.back()) {
      // The voxels with no point within the last radius may have one within r: searched to one
      // voxel (where complete samples stop), then to the last exact radius at once.
      if (r > searched)
        searchBand(r <= 1.0 ? 1.0 : kFirstRadii.back());
      for (std::size_t v = 0; v < grid.size(); ++v)
        shell[v] = to_points[v] >= 0.0f && to_points[v] <= static_cast<float>(r) ? 1 : 0;
    }
    else {
      const float r2 = static_cast<float>(r * r) + 1e-3f;
      for (std::size_t v = 0; v < grid.size(); ++v)
        shell[v] = to_data[v] <= r2 ? 1 : 0;
    }
    outside = detail::floodFill(grid, shell);
    std::size_t solid = 0, interior = 0;
    for (std::size_t v = 0; v < grid.size(); ++v)
      if (!outside[v]) {
        ++solid;
        interior += !shell[v];
      }
    previous = r;
    if (solid > 0 && static_cast<double>(interior) >= params.min_interior * static_cast<double>(solid)) {
      env.closing_radius = r;
      break;
    }
  }
  if (env.closing_radius == 0.0) {
    env.reason = "the points enclose no volume up to a closing radius of " + std::to_string(static_cast<int>(r_limit)) +
                 " voxels (an open scan, a single view or a flat object)";
    return env;
  }
  // Signed distance to the boundary of the solid, eroded by radius - 1 voxels (dilated below one
  // voxel): the surface about a voxel outside the data. > 0 inside.
  std::vector<std::uint8_t> inside(grid.size());
  for (std::size_t v = 0; v < grid.size(); ++v)
    inside[v] = outside[v] ? 0 : 1;
  const std::vector<float> to_outside = detail::squaredDistanceTransform(grid, outside, params.threads);
  const std::vector<float> to_inside = detail::squaredDistanceTransform(grid, inside, params.threads);
  const float erosion = static_cast<float>(env.closing_radius - 1.0);
  std::vector<float> g(grid.size());
  for (std::size_t v = 0; v < grid.size(); ++v) {
    float s = inside[v] ? std::sqrt(to_outside[v]) - erosion : -std::sqrt(to_inside[v]) - erosion;
    if (s == 0.0f)
      s = 1e-4f; // no node on the surface: every crossing is strictly inside an edge
    g[v] = s;
  }
  TriangleMesh surface = marchingTetrahedra(grid, g);
  dropSmallComponents(surface, params.min_component);
  env.triangles = surface.triangles.size();
  if (surface.triangles.empty()) {
    env.reason = "the closed solid is thinner than its erosion";
    return env;
  }
  try {
    env.mesh = dualOfTriangles(surface);
  } catch (const InvalidInputError& e) {
    env.reason = std::string("the extracted surface is not a closed manifold: ") + e.what();
    return env;
  }
  decimate(env.mesh, static_cast<std::size_t>(params.vertices), params.threads);
  env.mesh.compact();
  const ValidationReport report = validate(env.mesh);
  if (!report.ok()) {
    env.reason = "the envelope mesh is invalid: " + report.str();
    env.mesh = SimplexMesh();
    return env;
  }
  env.genus = report.topology.genus;
  env.components = report.topology.components;
  env.ok = true;
  return env;
}

} // namespace pcl_simplex
