#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/simplex_mesh.h>

#include <atomic>
#include <sstream>

namespace pcl_simplex {

namespace {
/** Source of revisions: one counter for every mesh of the process, so two meshes never share one. */
std::atomic<std::uint64_t> g_revision{0};
} // namespace

namespace detail {
void
throwTopologyError(const char* file, int line, const std::string& message)
{
  std::ostringstream s;
  s << message << " (" << file << ":" << line << ")";
  throw TopologyError(s.str());
}
} // namespace detail

SimplexMesh
SimplexMesh::fromNeighbors(const std::vector<Vec3>& positions,
                           const std::vector<std::array<std::uint32_t, 3>>& neighbors,
                           const std::vector<std::array<std::uint32_t, 2>>& boundary_seeds)
{
  PCL_SIMPLEX_CHECK(positions.size() == neighbors.size(),
                    "fromNeighbors: " + std::to_string(positions.size()) + " positions but " +
                        std::to_string(neighbors.size()) + " neighbour triples");
  SimplexMesh m;
  const std::uint32_t n = static_cast<std::uint32_t>(positions.size());
  for (std::uint32_t v = 0; v < n; ++v)
    m.addVertex(positions[v]);
  for (std::uint32_t v = 0; v < n; ++v) {
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t w = neighbors[v][i];
      PCL_SIMPLEX_CHECK(w < n && w != v, "fromNeighbors: vertex " + std::to_string(v) +
                                             " has invalid neighbour " + std::to_string(w));
      int j = -1;
      for (int k = 0; k < 3; ++k)
        if (neighbors[w][k] == v)
          j = (j < 0) ? k : 3; // 3 marks a duplicate entry
      PCL_SIMPLEX_CHECK(j >= 0 && j < 3, "fromNeighbors: neighbour table not symmetric between " +
                                             std::to_string(v) + " and " + std::to_string(w));
      m.twin_[3 * v + i] = 3 * w + static_cast<std::uint32_t>(j);
    }
  }
  for (std::uint32_t d = 0; d < 3 * n; ++d)
    if (m.dart_face_[d] == kInvalidIndex)
      m.addFace(DartId(d), false);
  for (const auto& seed : boundary_seeds) {
    PCL_SIMPLEX_CHECK(seed[0] < n && seed[1] < 3, "fromNeighbors: invalid boundary seed");
    m.setBoundary(m.faceOf(dart(VertexId(seed[0]), static_cast<int>(seed[1]))), true);
  }
  return m;
}

void
SimplexMesh::throwPropertyExists(const std::string& name)
{
  throw InvalidInputError("a property called '" + name + "' exists already");
}

void
SimplexMesh::throwPropertyType(const std::string& name)
{
  throw InvalidInputError("the property '" + name + "' exists with another value type");
}

void
SimplexMesh::touch()
{
  revision_ = ++g_revision;
}

void
SimplexMesh::inheritProperties(const SimplexMesh& source, const std::vector<std::uint32_t>& vertex_parent,
                               const std::vector<std::uint32_t>& face_parent, bool carry_darts)
{
  PCL_SIMPLEX_CHECK(vertex_parent.size() == vertexCapacity() && face_parent.size() == faceCapacity(),
                    "inheritProperties: one parent per vertex and face slot expected");
  vertex_props_ = source.vertex_props_.cloneEmpty(vertexCapacity());
  face_props_ = source.face_props_.cloneEmpty(faceCapacity());
  dart_props_ = source.dart_props_.cloneEmpty(3 * vertexCapacity());
  for (std::size_t v = 0; v < vertex_parent.size(); ++v) {
    const std::uint32_t p = vertex_parent[v];
    if (p == kInvalidIndex || !source.isAlive(VertexId(p)))
      continue;
    vertex_props_.copyFrom(source.vertex_props_, p, v);
    if (carry_darts)
      for (std::uint32_t i = 0; i < 3; ++i)
        dart_props_.copyFrom(source.dart_props_, 3 * p + i, 3 * v + i);
  }
  for (std::size_t f = 0; f < face_parent.size(); ++f) {
    const std::uint32_t p = face_parent[f];
    if (p != kInvalidIndex && source.isAlive(FaceId(p)))
      face_props_.copyFrom(source.face_props_, p, f);
  }
}

bool
SimplexMesh::isLiveDart(DartId d) const
{
  if (!d.isValid() || d.idx() >= twin_.size() || !isAlive(vertexOf(d)))
    return false;
  const std::uint32_t t = twin_[d.idx()];
  if (t == kInvalidIndex || t >= twin_.size() || !isAlive(VertexId(t / 3)))
    return false;
  const std::uint32_t f = dart_face_[d.idx()];
  return f != kInvalidIndex && isAlive(FaceId(f));
}

int
SimplexMesh::slotOfNeighbor(VertexId v, VertexId w) const
{
  for (int i = 0; i < 3; ++i)
    if (neighbor(v, i) == w)
      return i;
  return -1;
}

bool
SimplexMesh::isBoundaryVertex(VertexId v) const
{
  for (int i = 0; i < 3; ++i)
    if (isBoundary(vertexFace(v, i)))
      return true;
  return false;
}

int
SimplexMesh::walkedFaceDegree(FaceId f) const
{
  const DartId start = faceDart(f);
  int degree = 0;
  DartId d = start;
  const std::size_t bound = twin_.size();
  do {
    ++degree;
    d = faceNext(d);
    PCL_SIMPLEX_CHECK(static_cast<std::size_t>(degree) <= bound, "faceDegree: orbit does not close");
  } while (d != start);
  return degree;
}

std::vector<DartId>
SimplexMesh::faceDarts(FaceId f) const
{
  std::vector<DartId> out;
  out.reserve(static_cast<std::size_t>(faceDegree(f)));
  const DartId start = faceDart(f);
  DartId d = start;
  do {
    out.push_back(d);
    d = faceNext(d);
    PCL_SIMPLEX_CHECK(out.size() <= twin_.size(), "faceDarts: orbit does not close");
  } while (d != start);
  return out;
}

std::vector<VertexId>
SimplexMesh::faceVertices(FaceId f) const
{
  std::vector<VertexId> out;
  out.reserve(static_cast<std::size_t>(faceDegree(f)));
  for (DartId d : faceDarts(f))
    out.push_back(vertexOf(d));
  return out;
}

VertexId
SimplexMesh::addVertex(const Vec3& p)
{
  std::uint32_t v;
  if (!free_vertices_.empty()) {
    v = free_vertices_.back();
    free_vertices_.pop_back();
    position_[v] = p;
    vertex_alive_[v] = 1;
    for (std::uint32_t i = 0; i < 3; ++i) {
      twin_[3 * v + i] = kInvalidIndex;
      dart_face_[3 * v + i] = kInvalidIndex;
      dart_props_.reset(3 * v + i);
    }
    vertex_props_.reset(v);
  }
  else {
    v = static_cast<std::uint32_t>(position_.size());
    position_.push_back(p);
    vertex_alive_.push_back(1);
    twin_.insert(twin_.end(), 3, kInvalidIndex);
    dart_face_.insert(dart_face_.end(), 3, kInvalidIndex);
    vertex_props_.resize(position_.size());
    dart_props_.resize(twin_.size());
  }
  ++num_vertices_;
  touch();
  return VertexId(v);
}

void
SimplexMesh::removeVertex(VertexId v)
{
  PCL_SIMPLEX_CHECK(isAlive(v), "removeVertex: vertex " + std::to_string(v.idx()) + " is not alive");
  vertex_alive_[v.idx()] = 0;
  for (int i = 0; i < 3; ++i) {
    twin_[3 * v.idx() + i] = kInvalidIndex;
    dart_face_[3 * v.idx() + i] = kInvalidIndex;
  }
  free_vertices_.push_back(v.idx());
  --num_vertices_;
  touch();
}

void
SimplexMesh::setTwin(DartId a, DartId b)
{
  PCL_SIMPLEX_CHECK(a != b, "setTwin: a dart cannot be its own twin");
  twin_[a.idx()] = b.idx();
  twin_[b.idx()] = a.idx();
  touch();
}

FaceId
SimplexMesh::addFace(DartId d, bool boundary)
{
  std::uint32_t f;
  if (!free_faces_.empty()) {
    f = free_faces_.back();
    free_faces_.pop_back();
    face_alive_[f] = 1;
    face_boundary_[f] = boundary ? 1 : 0;
    face_props_.reset(f);
  }
  else {
    f = static_cast<std::uint32_t>(face_dart_.size());
    face_dart_.push_back(kInvalidIndex);
    face_degree_.push_back(0);
    face_alive_.push_back(1);
    face_boundary_.push_back(boundary ? 1 : 0);
    face_props_.resize(face_dart_.size());
  }
  ++num_faces_;
  if (boundary)
    ++num_boundary_faces_;
  assignFace(FaceId(f), d);
  return FaceId(f);
}

void
SimplexMesh::removeFace(FaceId f)
{
  PCL_SIMPLEX_CHECK(isAlive(f), "removeFace: face " + std::to_string(f.idx()) + " is not alive");
  if (face_boundary_[f.idx()])
    --num_boundary_faces_;
  face_alive_[f.idx()] = 0;
  face_boundary_[f.idx()] = 0;
  face_dart_[f.idx()] = kInvalidIndex;
  face_degree_[f.idx()] = 0;
  free_faces_.push_back(f.idx());
  --num_faces_;
  touch();
}

void
SimplexMesh::assignFace(FaceId f, DartId start)
{
  face_dart_[f.idx()] = start.idx();
  DartId d = start;
  std::size_t steps = 0;
  do {
    PCL_SIMPLEX_CHECK(twin_[d.idx()] != kInvalidIndex, "assignFace: dart " + std::to_string(d.idx()) + " has no twin");
    dart_face_[d.idx()] = f.idx();
    d = faceNext(d);
    PCL_SIMPLEX_CHECK(++steps <= twin_.size(), "assignFace: orbit does not close");
  } while (d != start);
  face_degree_[f.idx()] = static_cast<std::uint32_t>(steps);
  touch();
}

void
SimplexMesh::setBoundary(FaceId f, bool boundary)
{
  PCL_SIMPLEX_CHECK(isAlive(f), "setBoundary: face " + std::to_string(f.idx()) + " is not alive");
  const bool was = face_boundary_[f.idx()] != 0;
  if (was == boundary)
    return;
  face_boundary_[f.idx()] = boundary ? 1 : 0;
  if (boundary)
    ++num_boundary_faces_;
  else
    --num_boundary_faces_;
  touch();
}

IndexMaps
SimplexMesh::compact()
{
  IndexMaps maps;
  maps.vertex.assign(position_.size(), kInvalidIndex);
  maps.face.assign(face_dart_.size(), kInvalidIndex);
  std::uint32_t nv = 0, nf = 0;
  for (std::size_t v = 0; v < position_.size(); ++v)
    if (vertex_alive_[v])
      maps.vertex[v] = nv++;
  for (std::size_t f = 0; f < face_dart_.size(); ++f)
    if (face_alive_[f])
      maps.face[f] = nf++;
  auto remapDart = [&](std::uint32_t d) {
    return d == kInvalidIndex ? kInvalidIndex : 3 * maps.vertex[d / 3] + d % 3;
  };
  std::vector<Vec3> position(nv);
  std::vector<std::uint32_t> twin(3 * nv), dart_face(3 * nv);
  for (std::size_t v = 0; v < position_.size(); ++v) {
    if (!vertex_alive_[v])
      continue;
    const std::uint32_t nvid = maps.vertex[v];
    position[nvid] = position_[v];
    for (int i = 0; i < 3; ++i) {
      twin[3 * nvid + i] = remapDart(twin_[3 * v + i]);
      const std::uint32_t f = dart_face_[3 * v + i];
      dart_face[3 * nvid + i] = f == kInvalidIndex ? kInvalidIndex : maps.face[f];
    }
  }
  std::vector<std::uint32_t> face_dart(nf), face_degree(nf);
  std::vector<std::uint8_t> face_boundary(nf);
  for (std::size_t f = 0; f < face_dart_.size(); ++f) {
    if (!face_alive_[f])
      continue;
    face_dart[maps.face[f]] = remapDart(face_dart_[f]);
    face_degree[maps.face[f]] = face_degree_[f];
    face_boundary[maps.face[f]] = face_boundary_[f];
  }
  position_ = std::move(position);
  twin_ = std::move(twin);
  dart_face_ = std::move(dart_face);
  face_dart_ = std::move(face_dart);
  face_degree_ = std::move(face_degree);
  face_boundary_ = std::move(face_boundary);
  vertex_alive_.assign(nv, 1);
  face_alive_.assign(nf, 1);
  free_vertices_.clear();
  free_faces_.clear();
  vertex_props_.remap(maps.vertex, nv);
  face_props_.remap(maps.face, nf);
  std::vector<std::uint32_t> dart_map(3 * maps.vertex.size(), kInvalidIndex);
  for (std::size_t v = 0; v < maps.vertex.size(); ++v)
    if (maps.vertex[v] != kInvalidIndex)
      for (std::uint32_t i = 0; i < 3; ++i)
        dart_map[3 * v + i] = 3 * maps.vertex[v] + i;
  dart_props_.remap(dart_map, 3 * static_cast<std::size_t>(nv));
  touch();
  return maps;
}

} // namespace pcl_simplex
