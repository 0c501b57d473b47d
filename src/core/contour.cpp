#include <pcl_simplex/core/contour.h>

#include <algorithm>
#include <unordered_set>

namespace pcl_simplex {

std::string
contourProblem(const SimplexMesh& mesh, const Contour& c)
{
  const std::size_t n = c.size();
  if (n < 3)
    return "a contour needs at least 3 vertices, got " + std::to_string(n);
  std::unordered_set<std::uint32_t> seen;
  for (VertexId v : c.vertices) {
    if (!mesh.isAlive(v))
      return "vertex " + std::to_string(v.idx()) + " is not alive";
    if (!seen.insert(v.idx()).second)
      return "vertex " + std::to_string(v.idx()) + " appears twice";
  }
  for (std::size_t i = 0; i < n; ++i) {
    const VertexId v = c.vertices[i], w = c.vertices[(i + 1) % n];
    if (mesh.slotOfNeighbor(v, w) < 0)
      return "vertices " + std::to_string(v.idx()) + " and " + std::to_string(w.idx()) + " are not neighbours";
  }
  for (std::size_t i = 0; i < n; ++i) {
    const VertexId v = c.vertices[i];
    const VertexId prev = c.vertices[(i + n - 1) % n], next = c.vertices[(i + 1) % n];
    for (VertexId w : mesh.neighbors(v))
      if (w != prev && w != next && seen.count(w.idx()))
        return "vertex " + std::to_string(v.idx()) + " has a third neighbour " + std::to_string(w.idx()) +
               " on the contour (a chord)";
  }
  return "";
}

bool
thirdOnTheLeft(const SimplexMesh& mesh, const Contour& c, std::size_t i)
{
  const std::size_t n = c.size();
  const VertexId v = c.vertices[i];
  const int s_next = mesh.slotOfNeighbor(v, c.vertices[(i + 1) % n]);
  const int s_prev = mesh.slotOfNeighbor(v, c.vertices[(i + n - 1) % n]);
  const int s_third = 3 - s_next - s_prev;
  return s_third == (s_next + 1) % 3;
}

Contour
boundaryContour(const SimplexMesh& mesh, FaceId f)
{
  Contour c;
  for (VertexId v : mesh.faceVertices(f))
    c.vertices.push_back(v);
  return c;
}

std::vector<Contour>
contoursAroundFaces(const SimplexMesh& mesh, const std::vector<std::uint8_t>& in_set)
{
  auto inside = [&](FaceId f) { return f.idx() < in_set.size() && in_set[f.idx()] != 0; };
  auto border = [&](DartId d) { return inside(mesh.faceOf(d)) && !inside(mesh.faceOf(mesh.twin(d))); };
  std::vector<Contour> out;
  std::vector<std::uint8_t> used(3 * mesh.vertexCapacity(), 0);
  for (VertexId v : mesh.vertices())
    for (int i = 0; i < 3; ++i) {
      const DartId start = SimplexMesh::dart(v, i);
      if (used[start.idx()] || !border(start))
        continue;
      Contour c;
      DartId d = start;
      do {
        used[d.idx()] = 1;
        c.vertices.push_back(SimplexMesh::vertexOf(d));
        // The border continues from the head of d along its only other border dart.
        const VertexId w = mesh.headOf(d);
        DartId next;
        for (int k = 0; k < 3; ++k) {
          const DartId e = SimplexMesh::dart(w, k);
          if (e != mesh.twin(d) && border(e))
            next = e;
        }
        if (!next.isValid())
          break; // cannot happen on a valid mesh: a border vertex has two border edges
        d = next;
      } while (d != start && c.vertices.size() <= 3 * mesh.vertexCapacity());
      out.push_back(std::move(c));
    }
  return out;
}

} // namespace pcl_simplex
