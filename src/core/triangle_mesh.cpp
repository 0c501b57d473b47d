#include <pcl_simplex/core/triangle_mesh.h>

#include "union_find.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace pcl_simplex {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

using detail::UnionFind;

/** Half-edge view of the non-degenerate faces: half-edge h = 3 f + k runs from corner k of face f
  * to corner k + 1. */
struct HalfEdges
{
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::uint32_t> edge_of;    // per half-edge
  std::vector<std::uint32_t> edge_begin; // per edge, into sorted (size E + 1)
  std::vector<std::uint32_t> sorted;     // half-edges grouped by edge
  std::vector<std::uint32_t> twin;       // per half-edge, for edges with exactly 2 faces

  std::uint32_t from(std::uint32_t h) const { return faces[h / 3][h % 3]; }
  std::uint32_t to(std::uint32_t h) const { return faces[h / 3][(h % 3 + 1) % 3]; }
  static std::uint32_t next(std::uint32_t h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
  std::size_t edgeCount() const { return edge_begin.empty() ? 0 : edge_begin.size() - 1; }
  std::uint32_t facesOnEdge(std::uint32_t e) const { return edge_begin[e + 1] - edge_begin[e]; }

  void build()
  {
    const std::uint32_t n_half = static_cast<std::uint32_t>(3 * faces.size());
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(n_half);
    for (std::uint32_t h = 0; h < n_half; ++h) {
      const std::uint64_t a = from(h), b = to(h);
      keys[h] = {(std::min(a, b) << 32) | std::max(a, b), h};
    }
    std::sort(keys.begin(), keys.end());
    edge_of.assign(n_half, kNone);
    twin.assign(n_half, kNone);
    sorted.resize(n_half);
    edge_begin.clear();
    for (std::uint32_t i = 0; i < n_half; ++i) {
      if (i == 0 || keys[i].first != keys[i - 1].first)
        edge_begin.push_back(i);
      sorted[i] = keys[i].second;
      edge_of[keys[i].second] = static_cast<std::uint32_t>(edge_begin.size() - 1);
    }
    edge_begin.push_back(n_half);
    for (std::uint32_t e = 0; e + 1 < edge_begin.size(); ++e)
      if (facesOnEdge(e) == 2) {
        const std::uint32_t h1 = sorted[edge_begin[e]], h2 = sorted[edge_begin[e] + 1];
        twin[h1] = h2;
        twin[h2] = h1;
      }
  }

  /** Next boundary half-edge leaving to(h) in the fan of to(h), for a boundary half-edge h;
    * kNone when the fan has a non-manifold or inconsistently oriented edge. */
  std::uint32_t rotateToNextBoundary(std::uint32_t h) const
  {
    std::uint32_t cand = next(h);
    for (std::size_t iter = 0; iter <= faces.size(); ++iter) {
      const std::uint32_t count = facesOnEdge(edge_of[cand]);
      if (count == 1)
        return cand;
      if (count != 2)
        return kNone;
      const std::uint32_t t = twin[cand];
      if (from(t) != to(cand))
        return kNone;
      cand = next(t);
    }
    return kNone;
  }
};

} // namespace

std::vector<std::uint8_t>
boundaryVertices(const TriangleMesh& mesh)
{
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    if (isDegenerateTriangle(t, mesh.points.size()))
      continue;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
      edges.push_back((static_cast<std::uint64_t>(a) << 32) | b);
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<std::uint8_t> on_boundary(mesh.points.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i])
      ++j;
    if (j - i == 1) {
      on_boundary[edges[i] >> 32] = 1;
      on_boundary[edges[i] & 0xffffffffu] = 1;
    }
    i = j;
  }
  return on_boundary;
}

TriangleMeshTopology
checkTriangleMesh(const TriangleMesh& mesh)
{
  TriangleMeshTopology r;
  const std::size_t n_points = mesh.points.size();
  r.vertices = n_points;
  r.faces = mesh.triangles.size();

  HalfEdges he;
  he.faces.reserve(mesh.triangles.size());
  for (const auto& f : mesh.triangles) {
    if (isDegenerateTriangle(f, n_points)) {
      ++r.degenerate_faces;
      continue;
    }
    he.faces.push_back(f);
  }
  const std::size_t n_faces = he.faces.size();

  {
    std::vector<std::array<std::uint32_t, 3>> keys(he.faces);
    for (auto& k : keys)
      std::sort(k.begin(), k.end());
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i)
      r.duplicate_faces += keys[i] == keys[i - 1] ? 1 : 0;
  }

  he.build();
  const std::size_t n_edges = he.edgeCount();
  r.edges = n_edges;

  // Vertices and connected components.
  std::vector<std::uint8_t> referenced(n_points, 0);
  UnionFind vertex_sets(n_points);
  for (const auto& f : he.faces) {
    referenced[f[0]] = referenced[f[1]] = referenced[f[2]] = 1;
    vertex_sets.unite(f[0], f[1]);
    vertex_sets.unite(f[1], f[2]);
  }
  std::vector<std::uint32_t> component_of_root(n_points, kNone);
  std::vector<std::uint32_t> component(n_points, kNone);
  for (std::uint32_t v = 0; v < n_points; ++v) {
    if (!referenced[v])
      continue;
    ++r.referenced_vertices;
    const std::uint32_t root = vertex_sets.find(v);
    if (component_of_root[root] == kNone)
      component_of_root[root] = static_cast<std::uint32_t>(r.components++);
    component[v] = component_of_root[root];
  }
  r.unreferenced_vertices = n_points - r.referenced_vertices;
  const std::size_t n_comp = r.components;

  // Edge classes.
  for (std::uint32_t e = 0; e < n_edges; ++e) {
    const std::uint32_t count = he.facesOnEdge(e);
    if (count == 1)
      ++r.boundary_edges;
    else if (count > 2)
      ++r.non_manifold_edges;
    else {
      const std::uint32_t h1 = he.sorted[he.edge_begin[e]], h2 = he.sorted[he.edge_begin[e] + 1];
      if (he.from(h1) == he.from(h2))
        ++r.inconsistent_edges;
    }
  }

  // Fans: union the corners of a vertex across its edges that have exactly two faces.
  {
    UnionFind corners(3 * n_faces);
    for (std::uint32_t e = 0; e < n_edges; ++e) {
      if (he.facesOnEdge(e) != 2)
        continue;
      const std::uint32_t h1 = he.sorted[he.edge_begin[e]], h2 = he.sorted[he.edge_begin[e] + 1];
      const std::uint32_t x = he.from(h1);
      // Corner ids equal half-edge ids: corner h is vertex from(h).
      const std::uint32_t x1 = h1, y1 = HalfEdges::next(h1);
      const bool same = he.from(h2) == x;
      const std::uint32_t x2 = same ? h2 : HalfEdges::next(h2);
      const std::uint32_t y2 = same ? HalfEdges::next(h2) : h2;
      corners.unite(x1, x2);
      corners.unite(y1, y2);
    }
    std::vector<std::uint32_t> fans(n_points, 0);
    for (std::uint32_t c = 0; c < 3 * n_faces; ++c)
      if (corners.find(c) == c)
        ++fans[he.from(c)];
    for (std::uint32_t v = 0; v < n_points; ++v)
      r.non_manifold_vertices += fans[v] > 1 ? 1 : 0;
  }
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;

  // Orientability: propagate a flip bit across edges with two faces.
  {
    std::vector<std::uint8_t> non_orientable_component(n_comp, 0);
    std::vector<std::int8_t> flip(n_faces, -1);
    std::vector<std::uint32_t> queue;
    for (std::uint32_t seed = 0; seed < n_faces; ++seed) {
      if (flip[seed] >= 0)
        continue;
      flip[seed] = 0;
      queue.assign(1, seed);
      while (!queue.empty()) {
        const std::uint32_t f = queue.back();
        queue.pop_back();
        for (std::uint32_t k = 0; k < 3; ++k) {
          const std::uint32_t h = 3 * f + k;
          const std::uint32_t t = he.twin[h];
          if (t == kNone)
            continue;
          const std::uint32_t g = t / 3;
          const std::int8_t expected = static_cast<std::int8_t>(flip[f] ^ (he.from(h) == he.from(t) ? 1 : 0));
          if (flip[g] < 0) {
            flip[g] = expected;
            queue.push_back(g);
          }
          else if (flip[g] != expected) {
            non_orientable_component[component[he.faces[f][0]]] = 1;
          }
        }
      }
    }
    for (std::uint8_t bad : non_orientable_component)
      if (bad)
        r.orientable = false;
  }

  // Boundary loops.
  std::vector<long> loops_of_component(n_comp, 0);
  {
    const std::uint32_t n_half = static_cast<std::uint32_t>(3 * n_faces);
    std::vector<std::uint32_t> boundary_begin(n_points + 1, 0);
    auto is_boundary = [&](std::uint32_t h) { return he.facesOnEdge(he.edge_of[h]) == 1; };
    for (std::uint32_t h = 0; h < n_half; ++h)
      if (is_boundary(h)) {
        ++boundary_begin[he.from(h) + 1];
        ++boundary_begin[he.to(h) + 1];
      }
    for (std::size_t v = 0; v < n_points; ++v)
      boundary_begin[v + 1] += boundary_begin[v];
    std::vector<std::uint32_t> incident(boundary_begin.back());
    {
      std::vector<std::uint32_t> fill(boundary_begin.begin(), boundary_begin.end() - 1);
      for (std::uint32_t h = 0; h < n_half; ++h)
        if (is_boundary(h)) {
          incident[fill[he.from(h)]++] = h;
          incident[fill[he.to(h)]++] = h;
        }
    }
    std::vector<std::uint8_t> visited(n_half, 0);
    for (std::uint32_t h0 = 0; h0 < n_half; ++h0) {
      if (!is_boundary(h0) || visited[h0])
        continue;
      ++r.boundary_loops;
      ++loops_of_component[component[he.from(h0)]];
      visited[h0] = 1;
      const std::uint32_t start_vertex = he.from(h0);
      std::uint32_t current = h0;
      std::uint32_t at = he.to(h0);
      bool directed = true;
      while (at != start_vertex) {
        std::uint32_t next = kNone;
        std::uint32_t next_at = kNone;
        if (directed) {
          const std::uint32_t cand = he.rotateToNextBoundary(current);
          if (cand != kNone && !visited[cand]) {
            next = cand;
            next_at = he.to(cand);
          }
        }
        if (next == kNone) {
          for (std::uint32_t i = boundary_begin[at]; i < boundary_begin[at + 1]; ++i)
            if (!visited[incident[i]]) {
              next = incident[i];
              break;
            }
          if (next == kNone)
            break; // open chain
          directed = he.from(next) == at;
          next_at = directed ? he.to(next) : he.from(next);
        }
        visited[next] = 1;
        current = next;
        at = next_at;
      }
    }
  }

  // Euler characteristic and genus.
  r.euler_characteristic =
      static_cast<long>(r.referenced_vertices) - static_cast<long>(n_edges) + static_cast<long>(n_faces);
  if (r.manifold && r.orientable && n_faces > 0) {
    std::vector<long> chi(n_comp, 0);
    for (std::uint32_t v = 0; v < n_points; ++v)
      if (referenced[v])
        ++chi[component[v]];
    for (std::uint32_t e = 0; e < n_edges; ++e)
      --chi[component[he.from(he.sorted[he.edge_begin[e]])]];
    for (const auto& f : he.faces)
      ++chi[component[f[0]]];
    long genus = 0;
    bool ok = true;
    for (std::size_t c = 0; c < n_comp; ++c) {
      const long twice = 2 - chi[c] - loops_of_component[c];
      if (twice < 0 || twice % 2 != 0)
        ok = false;
      genus += twice / 2;
    }
    r.genus = ok ? genus : -1;
  }
  r.watertight = n_faces > 0 && r.boundary_edges == 0 && r.non_manifold_edges == 0 && r.inconsistent_edges == 0;
  return r;
}

double
signedVolume(const TriangleMesh& mesh)
{
  double v = 0.0;
  for (const auto& t : mesh.triangles)
    v += dot(mesh.points[t[0]], cross(mesh.points[t[1]], mesh.points[t[2]]));
  return v / 6.0;
}

double
doubleArea(const TriangleMesh& mesh, std::size_t t)
{
  const auto& tri = mesh.triangles[t];
  const Vec3& a = mesh.points[tri[0]];
  return norm(cross(mesh.points[tri[1]] - a, mesh.points[tri[2]] - a));
}

Vec3
faceNormal(const TriangleMesh& mesh, std::size_t t)
{
  const auto& tri = mesh.triangles[t];
  const Vec3& a = mesh.points[tri[0]];
  return normalized(cross(mesh.points[tri[1]] - a, mesh.points[tri[2]] - a));
}

double
surfaceArea(const TriangleMesh& mesh)
{
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    sum += doubleArea(mesh, t);
  return 0.5 * sum;
}

std::vector<std::uint32_t>
nonDegenerateTriangles(const TriangleMesh& mesh)
{
  const std::size_t n = mesh.triangles.size();
  const std::size_t n_points = mesh.points.size();
  std::vector<double> areas(n, 0.0);
  double largest = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    if (isDegenerateTriangle(mesh.triangles[t], n_points))
      continue;
    areas[t] = doubleArea(mesh, t);
    if (std::isfinite(areas[t]))
      largest = std::max(largest, areas[t]);
  }
  std::vector<std::uint32_t> ids;
  ids.reserve(n);
  const double threshold = 1e-12 * largest;
  for (std::size_t t = 0; t < n; ++t)
    if (areas[t] > threshold)
      ids.push_back(static_cast<std::uint32_t>(t));
  return ids;
}

Bounds
boundingBox(const TriangleMesh& mesh)
{
  Bounds box;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      box.extend(mesh.points[t[k]]);
  return box;
}

bool
isValidMesh(const TriangleMesh& mesh)
{
  for (const Vec3& p : mesh.points)
    if (!isFinite(p))
      return false;
  const std::size_t n = mesh.points.size();
  for (const auto& t : mesh.triangles)
    if (t[0] >= n || t[1] >= n || t[2] >= n)
      return false;
  return true;
}

std::size_t
weldDuplicateVertices(TriangleMesh& mesh)
{
  const std::size_t n = mesh.points.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Lexicographic order on the coordinates; ties broken by index so the result is deterministic.
  auto lexicographic_less = [](const Vec3& u, const Vec3& w) {
    for (int k = 0; k < 3; ++k) {
      if (u[k] < w[k])
        return true;
      if (w[k] < u[k])
        return false;
    }
    return false;
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Vec3& pa = mesh.points[a];
    const Vec3& pb = mesh.points[b];
    if (pa != pb)
      return lexicographic_less(pa, pb);
    return a < b;
  });
  std::vector<std::uint32_t> representative(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = order[i];
    if (i > 0 && mesh.points[order[i - 1]] == mesh.points[v])
      representative[v] = representative[order[i - 1]];
    else
      representative[v] = v;
  }
  // Keep the first occurrence of each position, in the original order.
  std::vector<std::uint32_t> new_index(n, 0);
  std::vector<Vec3> points;
  points.reserve(n);
  for (std::size_t v = 0; v < n; ++v)
    if (representative[v] == v) {
      new_index[v] = static_cast<std::uint32_t>(points.size());
      points.push_back(mesh.points[v]);
    }
  for (auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      t[k] = new_index[representative[t[k]]];
  const std::size_t removed = n - points.size();
  mesh.points.swap(points);
  return removed;
}

} // namespace pcl_simplex
