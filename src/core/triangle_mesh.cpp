#include <pcl_simplex/core/triangle_mesh.h>

#include <algorithm>
#include <unordered_map>

namespace pcl_simplex {

namespace {
inline std::uint64_t
edgeKey(std::uint32_t a, std::uint32_t b)
{
  return (static_cast<std::uint64_t>(a) << 32) | b;
}
} // namespace

TriangleMeshCheck
checkTriangleMesh(const TriangleMesh& mesh)
{
  TriangleMeshCheck c;
  const std::size_t n = mesh.points.size();
  std::unordered_map<std::uint64_t, int> directed, undirected;
  directed.reserve(3 * mesh.triangles.size());
  undirected.reserve(3 * mesh.triangles.size());
  std::vector<std::uint8_t> used(n, 0);
  for (const auto& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++c.degenerate_triangles;
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i], b = t[(i + 1) % 3];
      used[a] = 1;
      ++directed[edgeKey(a, b)];
      ++undirected[edgeKey(std::min(a, b), std::max(a, b))];
    }
  }
  for (const auto& [key, count] : undirected) {
    if (count == 1)
      ++c.boundary_edges;
    else if (count > 2)
      ++c.non_manifold_edges;
    else {
      const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
      if (directed[edgeKey(a, b)] != 1)
        ++c.inconsistent_edges;
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!used[v])
      ++c.unreferenced_vertices;
  // Vertex manifoldness: the triangles around v, linked through shared edges at v, form one fan.
  std::vector<std::vector<std::uint32_t>> around(n);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= n || tri[1] >= n || tri[2] >= n)
      continue;
    for (int i = 0; i < 3; ++i)
      around[tri[i]].push_back(t);
  }
  for (std::size_t v = 0; v < n; ++v) {
    const auto& ts = around[v];
    if (ts.size() < 2)
      continue;
    // union-find over the triangles of v: join two triangles sharing an edge incident to v.
    std::vector<std::size_t> parent(ts.size());
    for (std::size_t i = 0; i < ts.size(); ++i)
      parent[i] = i;
    auto root = [&](std::size_t x) {
      while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
      return x;
    };
    std::unordered_map<std::uint32_t, std::size_t> first_by_other;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const auto& tri = mesh.triangles[ts[i]];
      for (int k = 0; k < 3; ++k) {
        if (tri[k] == v)
          continue;
        auto [it, inserted] = first_by_other.emplace(tri[k], i);
        if (!inserted)
          parent[root(i)] = root(it->second);
      }
    }
    std::size_t fans = 0;
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (root(i) == i)
        ++fans;
    if (fans > 1)
      ++c.non_manifold_vertices;
  }
  return c;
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
surfaceArea(const TriangleMesh& mesh)
{
  double a = 0.0;
  for (const auto& t : mesh.triangles)
    a += 0.5 * norm(cross(mesh.points[t[1]] - mesh.points[t[0]], mesh.points[t[2]] - mesh.points[t[0]]));
  return a;
}

} // namespace pcl_simplex
