#include <pcl_simplex/core/validation.h>

#include "union_find.h"

#include <sstream>

namespace pcl_simplex {

std::vector<std::uint32_t>
componentLabels(const SimplexMesh& mesh, std::size_t* count)
{
  const auto& twin = mesh.rawTwin(); // the validator's own view: tolerates broken twins
  detail::UnionFind sets(mesh.vertexCapacity());
  for (VertexId v : mesh.vertices())
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t d = twin[3 * v.idx() + i];
      if (d == kInvalidIndex || d / 3 >= mesh.vertexCapacity())
        continue;
      sets.unite(v.idx(), d / 3);
    }
  std::vector<std::uint32_t> label(mesh.vertexCapacity(), kInvalidIndex), of_root(mesh.vertexCapacity(), kInvalidIndex);
  std::uint32_t next = 0;
  for (VertexId v : mesh.vertices()) {
    const std::uint32_t r = sets.find(v.idx());
    if (of_root[r] == kInvalidIndex)
      of_root[r] = next++;
    label[v.idx()] = of_root[r];
  }
  if (count != nullptr)
    *count = next;
  return label;
}

TopologyStats
computeTopology(const SimplexMesh& mesh)
{
  TopologyStats t;
  t.vertices = mesh.numVertices();
  t.edges = mesh.numEdges();
  t.faces = mesh.numSurfaceFaces();
  t.boundaries = mesh.numBoundaryFaces();
  componentLabels(mesh, &t.components);
  t.euler_characteristic = static_cast<long>(t.vertices) - static_cast<long>(t.edges) + static_cast<long>(t.faces);
  // sum_c (2 - 2 g_c - b_c) = 2C - 2g - b
  t.genus = (2 * static_cast<long>(t.components) - static_cast<long>(t.boundaries) - t.euler_characteristic) / 2;
  return t;
}

std::string
ValidationReport::str() const
{
  std::ostringstream s;
  for (const auto& p : problems)
    s << p << "\n";
  return s.str();
}

ValidationReport
validate(const SimplexMesh& mesh, std::size_t max_problems)
{
  ValidationReport report;
  auto problem = [&](const std::string& text) {
    if (report.problems.size() < max_problems)
      report.problems.push_back(text);
  };
  const auto& twin = mesh.rawTwin();
  const auto& dart_face = mesh.rawDartFace();
  const auto& face_dart = mesh.rawFaceDart();
  const std::size_t num_darts = twin.size();
  if (mesh.numVertices() % 2 != 0)
    problem("odd vertex count " + std::to_string(mesh.numVertices()) + ": 3V/2 edges is not an integer");

  // 1-2. Twin involution, symmetry, loops, distinct neighbours.
  bool darts_ok = true;
  for (VertexId v : mesh.vertices()) {
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t d = 3 * v.idx() + i;
      const std::uint32_t t = twin[d];
      const std::string name = "dart " + std::to_string(d) + " (vertex " + std::to_string(v.idx()) + ", slot " + std::to_string(i) + ")";
      if (t == kInvalidIndex || t >= num_darts) {
        problem(name + ": twin is unset or out of range");
        darts_ok = false;
        continue;
      }
      if (!mesh.isAlive(VertexId(t / 3))) {
        problem(name + ": twin belongs to dead vertex " + std::to_string(t / 3));
        darts_ok = false;
        continue;
      }
      if (t == d)
        problem(name + ": twin is a fixed point");
      if (twin[t] != d) {
        problem(name + ": neighbour symmetry broken, twin(twin) = " + std::to_string(twin[t]));
        darts_ok = false;
      }
      if (t / 3 == v.idx())
        problem(name + ": loop (vertex is its own neighbour)");
    }
    if (!darts_ok)
      continue;
    const std::uint32_t a = twin[3 * v.idx()] / 3, b = twin[3 * v.idx() + 1] / 3, c = twin[3 * v.idx() + 2] / 3;
    if (a == b || b == c || a == c)
      problem("vertex " + std::to_string(v.idx()) + ": neighbours (" + std::to_string(a) + ", " + std::to_string(b) + ", " +
              std::to_string(c) + ") are not 3 distinct vertices");
  }
  if (!darts_ok) {
    report.topology = computeTopology(mesh);
    return report; // face walks are meaningless on a broken twin relation
  }

  // 3. Face orbits agree with the caches; degree >= 3; a face visits a vertex once.
  std::vector<std::uint8_t> seen(num_darts, 0);
  std::vector<std::uint32_t> visit_mark(mesh.vertexCapacity(), kInvalidIndex);
  for (FaceId f : mesh.faces()) {
    const std::uint32_t start = face_dart[f.idx()];
    const std::string name = "face " + std::to_string(f.idx());
    if (start == kInvalidIndex || start >= num_darts || !mesh.isAlive(VertexId(start / 3))) {
      problem(name + ": face dart unset or dead");
      continue;
    }
    DartId d(start);
    std::size_t degree = 0;
    bool closed = false;
    while (degree <= num_darts) {
      if (dart_face[d.idx()] != f.idx())
        problem(name + ": dart " + std::to_string(d.idx()) + " of its cycle is assigned to face " +
                std::to_string(dart_face[d.idx()]) + " (face cycle inconsistent with neighbour order)");
      if (seen[d.idx()])
        problem(name + ": dart " + std::to_string(d.idx()) + " lies in more than one face cycle");
      seen[d.idx()] = 1;
      const std::uint32_t v = d.idx() / 3;
      if (visit_mark[v] == f.idx())
        problem(name + ": visits vertex " + std::to_string(v) + " more than once");
      visit_mark[v] = f.idx();
      ++degree;
      d = mesh.faceNext(d);
      if (d.idx() == start) {
        closed = true;
        break;
      }
    }
    if (!closed) {
      problem(name + ": cycle does not close");
      continue;
    }
    if (degree < 3)
      problem(name + ": degree " + std::to_string(degree) + " < 3");
    if (static_cast<std::size_t>(mesh.faceDegree(f)) != degree)
      problem(name + ": stored degree " + std::to_string(mesh.faceDegree(f)) + ", its cycle has " +
              std::to_string(degree) + " darts");
  }
  for (VertexId v : mesh.vertices())
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t d = 3 * v.idx() + i;
      if (!seen[d])
        problem("dart " + std::to_string(d) + " (vertex " + std::to_string(v.idx()) + ") lies in no face cycle (face id " +
                std::to_string(dart_face[d]) + ")");
      if (dart_face[d] == kInvalidIndex || !mesh.isAlive(FaceId(dart_face[d])))
        problem("dart " + std::to_string(d) + ": assigned to dead or unset face");
    }

  // 4. A vertex touches at most one boundary face; the two sides of an edge are different faces.
  for (VertexId v : mesh.vertices()) {
    int nb = 0;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t f = dart_face[3 * v.idx() + i];
      if (f != kInvalidIndex && mesh.isAlive(FaceId(f)) && mesh.isBoundary(FaceId(f)))
        ++nb;
    }
    if (nb > 1)
      problem("vertex " + std::to_string(v.idx()) + ": touches " + std::to_string(nb) + " boundary faces (at most 1 allowed)");
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t d = 3 * v.idx() + i;
      if (dart_face[d] == dart_face[twin[d]] && d < twin[d])
        problem("edge " + std::to_string(v.idx()) + "-" + std::to_string(twin[d] / 3) + ": face " +
                std::to_string(dart_face[d]) + " lies on both of its sides");
    }
  }

  // 5. Euler characteristic.
  report.topology = computeTopology(mesh);
  const TopologyStats& t = report.topology;
  const long twice_genus = 2 * static_cast<long>(t.components) - static_cast<long>(t.boundaries) - t.euler_characteristic;
  if (twice_genus < 0 || twice_genus % 2 != 0)
    problem("Euler characteristic V - E + F = " + std::to_string(t.euler_characteristic) + " with C = " +
            std::to_string(t.components) + ", b = " + std::to_string(t.boundaries) +
            " gives no integer genus >= 0 (2g = " + std::to_string(twice_genus) + ")");

  // 6. Properties follow the elements.
  auto sizes = [&](const PropertyContainer& c, std::size_t expected, const char* kind) {
    if (c.size() != expected)
      problem(std::string(kind) + " properties have " + std::to_string(c.size()) + " slots, expected " +
              std::to_string(expected));
  };
  sizes(mesh.vertexProperties(), mesh.vertexCapacity(), "vertex");
  sizes(mesh.faceProperties(), mesh.faceCapacity(), "face");
  sizes(mesh.dartProperties(), 3 * mesh.vertexCapacity(), "dart");
  return report;
}

} // namespace pcl_simplex
