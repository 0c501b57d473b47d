#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>

#include <algorithm>
#include <map>
#include <unordered_map>

namespace pcl_simplex {

namespace {


inline std::uint64_t
edgeKey(std::uint32_t a, std::uint32_t b)
{
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

std::string
edgeName(std::uint32_t a, std::uint32_t b)
{
  return "(" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

/** Directed edge (a, b) -> dart, as a sorted array: one sort instead of a hash insertion per edge. */
class DartOfEdge
{
public:
  void reserve(std::size_t n) { entries_.reserve(n); }
  void add(std::uint64_t key, std::uint32_t dart) { entries_.emplace_back(key, dart); }
  /** Sort by key; returns a key entered twice, or kNoKey. */
  std::uint64_t sortAndFindRepeat()
  {
    std::sort(entries_.begin(), entries_.end());
    for (std::size_t i = 1; i < entries_.size(); ++i)
      if (entries_[i].first == entries_[i - 1].first)
        return entries_[i].first;
    return kNoKey;
  }
  bool contains(std::uint64_t key) const { return find(key) != nullptr; }
  /** The dart of key (after sortAndFindRepeat()), or null. */
  const std::uint32_t* find(std::uint64_t key) const
  {
    const auto it = std::lower_bound(entries_.begin(), entries_.end(), std::make_pair(key, std::uint32_t(0)));
    return it != entries_.end() && it->first == key ? &it->second : nullptr;
  }
  const std::vector<std::pair<std::uint64_t, std::uint32_t>>& entries() const { return entries_; }
  static constexpr std::uint64_t kNoKey = ~std::uint64_t(0);

private:
  std::vector<std::pair<std::uint64_t, std::uint32_t>> entries_;
};

void
requirePositive(double value, const char* what)
{
  if (!(value > 0.0) || !std::isfinite(value))
    throw InvalidInputError(std::string(what) + " = " + std::to_string(value) + ", expected a positive finite number");
}

void
requireAtLeast(int value, int minimum, const char* what)
{
  if (value < minimum)
    throw InvalidInputError(std::string(what) + " = " + std::to_string(value) + ", expected at least " +
                            std::to_string(minimum));
}

} // namespace

SimplexMesh
dualOfTriangles(const TriangleMesh& input, const DualOptions& options)
{
  const std::size_t nv = input.points.size();
  if (input.triangles.empty())
    throw InvalidInputError("dualOfTriangles: the triangle mesh has no triangles");
  for (const auto& p : input.points)
    if (!isFinite(p))
      throw InvalidInputError("dualOfTriangles: the triangle mesh has a non-finite vertex");
  std::vector<std::array<std::uint32_t, 3>> tris = input.triangles;
  std::vector<Vec3> points = input.points;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& tri = tris[t];
    for (int i = 0; i < 3; ++i)
      if (tri[i] >= nv)
        throw InvalidInputError("dualOfTriangles: triangle " + std::to_string(t) + " has vertex index " +
                                std::to_string(tri[i]) + ", expected < " + std::to_string(nv));
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InvalidInputError("dualOfTriangles: triangle " + std::to_string(t) + " repeats a vertex");
  }

  // Directed edges -> dart (3 t + i); edge i of t is (t[i], t[i+1]).
  DartOfEdge dart_of_edge;
  dart_of_edge.reserve(3 * tris.size());
  for (std::uint32_t t = 0; t < tris.size(); ++t)
    for (int i = 0; i < 3; ++i)
      dart_of_edge.add(edgeKey(tris[t][i], tris[t][(i + 1) % 3]), 3 * t + static_cast<std::uint32_t>(i));
  if (const std::uint64_t key = dart_of_edge.sortAndFindRepeat(); key != DartOfEdge::kNoKey) {
    // Same direction twice: either > 2 triangles on the edge, or two with the same orientation.
    const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
    const bool reverse_exists = dart_of_edge.contains(edgeKey(b, a));
    throw InvalidInputError("dualOfTriangles: edge " + edgeName(a, b) + " is used twice in the same direction (" +
                            (reverse_exists ? std::string("non-manifold edge: more than two triangles")
                                            : std::string("inconsistent orientation of its two triangles")) +
                            ")");
  }

  // Boundary edges: close every boundary loop with a fan around a new apex vertex (a hole).
  std::vector<std::uint32_t> hole_vertices = options.hole_vertices;
  std::vector<Vec3> fan_position; // simplex position for each fan triangle (edge midpoint)
  const std::size_t num_input_tris = tris.size();
  {
    std::unordered_map<std::uint32_t, std::uint32_t> next_on_boundary; // a -> b for boundary edge (a, b)
    std::vector<std::uint64_t> boundary;
    for (const auto& [key, dart] : dart_of_edge.entries()) {
      const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
      if (!dart_of_edge.contains(edgeKey(b, a))) {
        if (!options.allow_boundary)
          throw InvalidInputError("dualOfTriangles: the triangle mesh is open (boundary edge " + edgeName(a, b) +
                                  "); expected a closed surface");
        if (!next_on_boundary.emplace(a, b).second)
          throw InvalidInputError("dualOfTriangles: vertex " + std::to_string(a) +
                                  " starts two boundary edges (non-manifold boundary vertex)");
        boundary.push_back(key);
      }
    }
    std::sort(boundary.begin(), boundary.end()); // deterministic loop order
    std::unordered_map<std::uint32_t, std::uint8_t> done;
    for (std::uint64_t key : boundary) {
      const std::uint32_t a0 = static_cast<std::uint32_t>(key >> 32);
      if (done.count(a0))
        continue;
      std::vector<std::uint32_t> loop;
      std::uint32_t a = a0;
      do {
        done[a] = 1;
        loop.push_back(a);
        a = next_on_boundary.at(a);
      } while (a != a0 && loop.size() <= next_on_boundary.size());
      Vec3 c{0, 0, 0};
      for (std::uint32_t v : loop)
        c += points[v];
      const std::uint32_t apex = static_cast<std::uint32_t>(points.size());
      points.push_back(c / static_cast<double>(loop.size()));
      hole_vertices.push_back(apex);
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const std::uint32_t u = loop[k], w = loop[(k + 1) % loop.size()];
        const std::uint32_t t = static_cast<std::uint32_t>(tris.size());
        tris.push_back({w, u, apex});
        fan_position.push_back(0.5 * (points[u] + points[w]));
        dart_of_edge.add(edgeKey(w, u), 3 * t);
        dart_of_edge.add(edgeKey(u, apex), 3 * t + 1);
        dart_of_edge.add(edgeKey(apex, w), 3 * t + 2);
      }
    }
  }

  const std::uint64_t repeated_fan_edge = dart_of_edge.sortAndFindRepeat();
  PCL_SIMPLEX_CHECK(repeated_fan_edge == DartOfEdge::kNoKey, "dualOfTriangles: a hole's fan repeats an edge");

  // Simplex vertices and twins.
  SimplexMesh mesh;
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    Vec3 p = t < num_input_tris ? (points[tris[t][0]] + points[tris[t][1]] + points[tris[t][2]]) / 3.0
                                : fan_position[t - num_input_tris];
    if (options.project)
      p = options.project(p);
    mesh.addVertex(p);
  }
  for (std::uint32_t t = 0; t < tris.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = tris[t][i], b = tris[t][(i + 1) % 3];
      const std::uint32_t* twin = dart_of_edge.find(edgeKey(b, a));
      PCL_SIMPLEX_CHECK(twin != nullptr, "dualOfTriangles: an edge without its reverse after closing the holes");
      mesh.setTwin(DartId(3 * t + static_cast<std::uint32_t>(i)), DartId(*twin));
    }

  // Faces, one per referenced triangle-mesh vertex, in vertex order. The orbit of the dart whose
  // left face is vertex v must contain every dart of v's triangles, else v is non-manifold.
  const std::size_t np = points.size();
  std::vector<std::uint32_t> some_dart(np, kInvalidIndex);
  std::vector<std::uint32_t> dart_count(np, 0);
  for (std::uint32_t t = 0; t < tris.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t v = tris[t][(i + 1) % 3];
      if (some_dart[v] == kInvalidIndex)
        some_dart[v] = 3 * t + static_cast<std::uint32_t>(i);
      ++dart_count[v];
    }
  std::vector<std::uint8_t> is_hole(np, 0);
  for (std::uint32_t h : hole_vertices) {
    if (h >= np)
      throw InvalidInputError("dualOfTriangles: hole vertex " + std::to_string(h) + " out of range");
    is_hole[h] = 1;
  }
  for (std::uint32_t v = 0; v < np; ++v) {
    if (some_dart[v] == kInvalidIndex)
      continue; // unreferenced vertex: no dual face
    const FaceId f = mesh.addFace(DartId(some_dart[v]), is_hole[v] != 0);
    if (static_cast<std::uint32_t>(mesh.faceDegree(f)) != dart_count[v])
      throw InvalidInputError("dualOfTriangles: vertex " + std::to_string(v) +
                              " is non-manifold (its triangles form more than one fan)");
  }
  return mesh;
}

TriangleMesh
icosahedronTriangles()
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : m.points)
    p = normalized(p);
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return m;
}

TriangleMesh
cubeTriangles()
{
  TriangleMesh m;
  m.points = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

TriangleMesh
geodesicTriangles(int n)
{
  requireAtLeast(n, 1, "geodesic frequency n");
  const TriangleMesh ico = icosahedronTriangles();
  TriangleMesh m;
  // A grid point of face (A, B, C) with integer weights (i, j, k), i + j + k = n, is identified
  // exactly by its sorted (icosahedron vertex, weight > 0) pairs, so shared edge points merge.
  std::map<std::array<std::uint32_t, 6>, std::uint32_t> index_of;
  auto pointIndex = [&](const std::array<std::uint32_t, 3>& f, int i, int j, int k) {
    std::array<std::pair<std::uint32_t, std::uint32_t>, 3> w = {
        {{f[0], static_cast<std::uint32_t>(i)}, {f[1], static_cast<std::uint32_t>(j)}, {f[2], static_cast<std::uint32_t>(k)}}};
    std::sort(w.begin(), w.end());
    std::array<std::uint32_t, 6> key{};
    int q = 0;
    for (const auto& [vid, weight] : w)
      if (weight > 0) {
        key[q++] = vid + 1;
        key[q++] = weight;
      }
    auto [it, inserted] = index_of.emplace(key, static_cast<std::uint32_t>(m.points.size()));
    if (inserted) {
      const Vec3 p = (i * ico.points[f[0]] + j * ico.points[f[1]] + k * ico.points[f[2]]) / static_cast<double>(n);
      m.points.push_back(normalized(p));
    }
    return it->second;
  };
  for (const auto& f : ico.triangles) {
    // Row r (weight of A = n - r), position c along the row (weight of C = c).
    for (int r = 0; r < n; ++r)
      for (int c = 0; c <= r; ++c) {
        // Upward triangle.
        const std::uint32_t a = pointIndex(f, n - r, r - c, c);
        const std::uint32_t b = pointIndex(f, n - r - 1, r + 1 - c, c);
        const std::uint32_t d = pointIndex(f, n - r - 1, r - c, c + 1);
        m.triangles.push_back({a, b, d});
        if (c < r) {
          // Downward triangle between a, d and the next point of row r.
          const std::uint32_t e = pointIndex(f, n - r, r - c - 1, c + 1);
          m.triangles.push_back({a, d, e});
        }
      }
  }
  return m;
}

TriangleMesh
torusTriangles(double R, double a, int nu, int nv)
{
  requirePositive(R, "torus radius R");
  requirePositive(a, "torus tube radius a");
  requireAtLeast(nu, 3, "torus nu");
  requireAtLeast(nv, 3, "torus nv");
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      m.points.push_back({(R + a * std::cos(v)) * std::cos(u), (R + a * std::cos(v)) * std::sin(u), a * std::sin(v)});
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // u grows counter-clockwise around z, v around the tube; (du x dv) points outward.
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

SimplexMesh
geodesicSphere(int n, double radius, const Vec3& center)
{
  requireAtLeast(n, 1, "geodesic frequency n");
  requirePositive(radius, "sphere radius");
  if (!isFinite(center))
    throw InvalidInputError("sphere centre is not finite");
  DualOptions opt;
  opt.project = [radius, center](const Vec3& p) { return center + radius * normalized(p); };
  return dualOfTriangles(geodesicTriangles(n), opt);
}

SimplexMesh
cylinder(double radius, double height, int around, int rings)
{
  requirePositive(radius, "cylinder radius");
  requirePositive(height, "cylinder height");
  requireAtLeast(around, 3, "cylinder around");
  requireAtLeast(rings, 1, "cylinder rings");
  TriangleMesh m;
  for (int r = 0; r <= rings; ++r)
    for (int i = 0; i < around; ++i) {
      // Staggered rings give near-equilateral triangles, hence near-hexagonal simplex faces.
      const double u = 2 * kPi * (i + 0.5 * (r % 2)) / around;
      m.points.push_back({radius * std::cos(u), radius * std::sin(u), -0.5 * height + height * r / rings});
    }
  auto id = [&](int r, int i) { return static_cast<std::uint32_t>(r * around + (i + around) % around); };
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < around; ++i) {
      if (r % 2 == 0) {
        m.triangles.push_back({id(r, i), id(r, i + 1), id(r + 1, i)});
        m.triangles.push_back({id(r, i + 1), id(r + 1, i + 1), id(r + 1, i)});
      }
      else {
        m.triangles.push_back({id(r, i), id(r, i + 1), id(r + 1, i + 1)});
        m.triangles.push_back({id(r, i), id(r + 1, i + 1), id(r + 1, i)});
      }
    }
  DualOptions opt;
  opt.allow_boundary = true;
  opt.project = [radius](const Vec3& p) {
    const double rho = std::hypot(p.x, p.y);
    return Vec3{radius * p.x / rho, radius * p.y / rho, p.z};
  };
  return dualOfTriangles(m, opt);
}

SimplexMesh
torus(double R, double a, int nu, int nv)
{
  requirePositive(R, "torus radius R");
  requirePositive(a, "torus tube radius a");
  if (!(a < R))
    throw InvalidInputError("torus tube radius a = " + std::to_string(a) + ", expected < R = " + std::to_string(R));
  DualOptions opt;
  opt.project = [R, a](const Vec3& p) {
    // Closest point on the torus: nearest point of the centre circle, then out by a.
    const double rho = std::hypot(p.x, p.y);
    const Vec3 c{R * p.x / rho, R * p.y / rho, 0.0};
    return c + a * normalized(p - c);
  };
  return dualOfTriangles(torusTriangles(R, a, nu, nv), opt);
}

SimplexMesh
planePatch(double width, double height, int nx, int ny)
{
  requirePositive(width, "plane width");
  requirePositive(height, "plane height");
  requireAtLeast(nx, 1, "plane nx");
  requireAtLeast(ny, 1, "plane ny");
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double shift = (j % 2) ? 0.5 : 0.0; // triangular lattice rows
      m.points.push_back({width * ((i + shift) / (nx + 0.5) - 0.5), height * (static_cast<double>(j) / ny - 0.5), 0.0});
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
      else {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  DualOptions opt;
  opt.allow_boundary = true;
  return dualOfTriangles(m, opt);
}

std::vector<std::uint32_t>
appendMesh(SimplexMesh& target, const SimplexMesh& other)
{
  std::vector<std::uint32_t> map(other.vertexCapacity(), kInvalidIndex);
  for (VertexId v : other.vertices())
    map[v.idx()] = target.addVertex(other.position(v)).idx();
  auto mapped = [&](DartId d) {
    return SimplexMesh::dart(VertexId(map[SimplexMesh::vertexOf(d).idx()]), SimplexMesh::slotOf(d));
  };
  for (VertexId v : other.vertices())
    for (int i = 0; i < 3; ++i) {
      const DartId d = SimplexMesh::dart(v, i), e = other.twin(d);
      if (d.idx() < e.idx())
        target.setTwin(mapped(d), mapped(e));
    }
  for (FaceId f : other.faces())
    target.addFace(mapped(other.faceDart(f)), other.isBoundary(f));
  return map;
}

} // namespace pcl_simplex
