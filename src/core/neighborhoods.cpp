#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/neighborhoods.h>

namespace pcl_simplex {

Neighborhoods
computeNeighborhoods(const SimplexMesh& mesh, int rings)
{
  if (rings < 0)
    throw InvalidInputError("rigidity = " + std::to_string(rings) + ", expected >= 0");
  Neighborhoods nb;
  nb.rings = rings;
  const std::size_t n = mesh.vertexCapacity();
  nb.offsets.assign(n + 1, 0);
  std::vector<std::uint32_t> mark(n, kInvalidIndex);
  std::vector<std::uint32_t> frontier, next;
  for (std::uint32_t v = 0; v < n; ++v) {
    nb.offsets[v] = static_cast<std::uint32_t>(nb.indices.size());
    if (!mesh.isAlive(VertexId(v)) || rings == 0)
      continue;
    mark[v] = v;
    frontier.assign(1, v);
    for (int dist = 1; dist <= rings && !frontier.empty(); ++dist) {
      next.clear();
      for (std::uint32_t u : frontier)
        for (int i = 0; i < 3; ++i) {
          const std::uint32_t w = mesh.neighbor(VertexId(u), i).idx();
          if (mark[w] == v)
            continue;
          mark[w] = v;
          next.push_back(w);
          nb.indices.push_back(w);
          nb.distance.push_back(static_cast<std::uint8_t>(dist));
        }
      frontier.swap(next);
    }
  }
  nb.offsets[n] = static_cast<std::uint32_t>(nb.indices.size());
  return nb;
}

} // namespace pcl_simplex
