#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/subdivision.h>
#include <pcl_simplex/core/triangulation.h>

#include <unordered_map>

namespace pcl_simplex {

SimplexMesh
subdivide(const SimplexMesh& mesh)
{
  if (!mesh.isClosed())
    throw InvalidInputError("subdivide: the mesh has " + std::to_string(mesh.numBoundaryFaces()) +
                            " boundary faces; only closed meshes can be subdivided");
  const TriangleMesh coarse = toTriangleMesh(mesh, TriangulationMode::Dual);
  TriangleMesh fine;
  fine.points = coarse.points;
  fine.triangles.reserve(4 * coarse.triangles.size());
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  midpoint.reserve(3 * coarse.triangles.size());
  auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    auto [it, inserted] = midpoint.emplace(key, static_cast<std::uint32_t>(fine.points.size()));
    if (inserted)
      fine.points.push_back(0.5 * (coarse.points[a] + coarse.points[b]));
    return it->second;
  };
  for (const auto& t : coarse.triangles) {
    const std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    fine.triangles.push_back({t[0], ab, ca});
    fine.triangles.push_back({ab, t[1], bc});
    fine.triangles.push_back({ca, bc, t[2]});
    fine.triangles.push_back({ab, bc, ca});
  }
  SimplexMesh out = dualOfTriangles(fine);
  // Properties: fine vertex 4 t + k is a child of the t-th live vertex (the t-th dual triangle);
  // fine face k < F is the k-th live face (the k-th dual corner); the faces of the old edges
  // (one per midpoint) take the defaults.
  std::vector<std::uint32_t> live_vertices, live_faces;
  for (VertexId v : mesh.vertices())
    live_vertices.push_back(v.idx());
  for (FaceId f : mesh.faces())
    live_faces.push_back(f.idx());
  std::vector<std::uint32_t> vertex_parent(out.vertexCapacity(), kInvalidIndex);
  for (std::size_t v = 0; v < vertex_parent.size(); ++v)
    vertex_parent[v] = live_vertices[v / 4];
  std::vector<std::uint32_t> face_parent(out.faceCapacity(), kInvalidIndex);
  for (std::size_t f = 0; f < face_parent.size() && f < live_faces.size(); ++f)
    face_parent[f] = live_faces[f];
  out.inheritProperties(mesh, vertex_parent, face_parent);
  return out;
}

} // namespace pcl_simplex
