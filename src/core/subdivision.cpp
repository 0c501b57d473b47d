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
  return dualOfTriangles(fine);
}

} // namespace pcl_simplex
