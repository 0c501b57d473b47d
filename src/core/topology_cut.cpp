#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/topology_cut.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace pcl_simplex {

namespace {

/** A planned rewiring: new twins of some darts, the faces whose cycles change (with a dart of each
  * that keeps its twin, to walk the new cycle from), and the new holes (a dart on each). */
struct Rewiring
{
  std::unordered_map<std::uint32_t, std::uint32_t> twin; ///< dart -> new twin (both directions)
  std::vector<std::pair<FaceId, DartId>> faces;          ///< surviving faces and their seeds
  std::vector<DartId> new_holes;                         ///< one dart on the left of each new hole
  std::vector<FaceId> gone;                              ///< faces that disappear (the joined holes)
  std::vector<VertexId> touched;                         ///< vertices whose darts are rewired
};

DartId
newTwin(const SimplexMesh& mesh, const Rewiring& r, DartId d)
{
  const auto it = r.twin.find(d.idx());
  return it != r.twin.end() ? DartId(it->second) : mesh.twin(d);
}

DartId
newFaceNext(const SimplexMesh& mesh, const Rewiring& r, DartId d)
{
  return SimplexMesh::rotCw(newTwin(mesh, r, d));
}

void
pair(Rewiring& r, DartId a, DartId b)
{
  r.twin[a.idx()] = b.idx();
  r.twin[b.idx()] = a.idx();
}

/** Faces around the touched vertices (except those that go), each with a seed dart that keeps its
  * twin: a dart of the face's old cycle that is not rewired. */
std::string
collectFaces(const SimplexMesh& mesh, Rewiring& r)
{
  std::unordered_set<std::uint32_t> seen;
  for (FaceId g : r.gone)
    seen.insert(g.idx());
  for (VertexId v : r.touched)
    for (int i = 0; i < 3; ++i) {
      const FaceId f = mesh.vertexFace(v, i);
      if (!seen.insert(f.idx()).second)
        continue;
      DartId seed;
      for (DartId d : mesh.faceDarts(f))
        if (!r.twin.count(d.idx())) {
          seed = d;
          break;
        }
      if (!seed.isValid())
        return "face " + std::to_string(f.idx()) + " lies entirely along the contour and would vanish";
      r.faces.emplace_back(f, seed);
    }
  return "";
}

/** Walk every new cycle with the planned twins: each closes, has >= 3 distinct vertices, and no two
  * share a dart; every touched vertex keeps three distinct neighbours. */
std::string
checkRewiring(const SimplexMesh& mesh, const Rewiring& r)
{
  for (VertexId v : r.touched) {
    std::array<VertexId, 3> n;
    for (int i = 0; i < 3; ++i)
      n[static_cast<std::size_t>(i)] = SimplexMesh::vertexOf(newTwin(mesh, r, SimplexMesh::dart(v, i)));
    if (n[0] == n[1] || n[1] == n[2] || n[0] == n[2] || n[0] == v || n[1] == v || n[2] == v)
      return "vertex " + std::to_string(v.idx()) + " would have a repeated neighbour (two edges to one vertex)";
  }
  std::unordered_set<std::uint32_t> used;
  std::vector<DartId> seeds;
  for (const auto& fs : r.faces)
    seeds.push_back(fs.second);
  seeds.insert(seeds.end(), r.new_holes.begin(), r.new_holes.end());
  const std::size_t bound = 3 * mesh.vertexCapacity();
  for (DartId seed : seeds) {
    std::unordered_set<std::uint32_t> verts;
    DartId d = seed;
    std::size_t k = 0;
    do {
      if (!used.insert(d.idx()).second)
        return "two faces would share the cycle through dart " + std::to_string(d.idx());
      if (!verts.insert(SimplexMesh::vertexOf(d).idx()).second)
        return "a face would visit vertex " + std::to_string(SimplexMesh::vertexOf(d).idx()) + " twice";
      d = newFaceNext(mesh, r, d);
      if (++k > bound)
        return "a face cycle would not close";
    } while (d != seed);
    if (k < 3)
      return "a face would have " + std::to_string(k) + " vertices (at least 3 needed)";
  }
  return "";
}

void
apply(SimplexMesh& mesh, const Rewiring& r, std::vector<FaceId>* holes)
{
  for (FaceId g : r.gone)
    mesh.removeFace(g);
  for (const auto& [a, b] : r.twin)
    if (a < b)
      mesh.setTwin(DartId(a), DartId(b));
  for (DartId d : r.new_holes) {
    const FaceId h = mesh.addFace(d, true);
    if (holes)
      holes->push_back(h);
  }
  for (const auto& [f, seed] : r.faces)
    mesh.assignFace(f, seed);
}

/** The slots of contour vertex i: previous and next contour neighbours. */
std::pair<int, int>
contourSlots(const SimplexMesh& mesh, const Contour& c, std::size_t i)
{
  const std::size_t n = c.size();
  const VertexId v = c.vertices[i];
  return {mesh.slotOfNeighbor(v, c.vertices[(i + n - 1) % n]), mesh.slotOfNeighbor(v, c.vertices[(i + 1) % n])};
}

/** Plan of cut(): each side's vertices joined in contour order; holes on the far side of each chain. */
std::string
planCut(const SimplexMesh& mesh, const Contour& c, Rewiring& r, std::vector<std::size_t>& left,
        std::vector<std::size_t>& right)
{
  const std::string bad = contourProblem(mesh, c);
  if (!bad.empty())
    return bad;
  for (VertexId v : c.vertices)
    if (mesh.isBoundaryVertex(v))
      return "contour vertex " + std::to_string(v.idx()) + " touches a hole";
  for (std::size_t i = 0; i < c.size(); ++i)
    (thirdOnTheLeft(mesh, c, i) ? left : right).push_back(i);
  if (left.size() < 3 || right.size() < 3)
    return "each side needs at least 3 contour vertices (left " + std::to_string(left.size()) + ", right " +
           std::to_string(right.size()) + ")";
  for (const auto* side : {&left, &right}) {
    const std::size_t m = side->size();
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = (*side)[j], k = (*side)[(j + 1) % m];
      const int s_next = contourSlots(mesh, c, i).second, s_prev_of_k = contourSlots(mesh, c, k).first;
      pair(r, SimplexMesh::dart(c.vertices[i], s_next), SimplexMesh::dart(c.vertices[k], s_prev_of_k));
    }
  }
  r.touched = c.vertices;
  // Left vertices: the hole lies between their previous and next spokes (vertexFace(v, s_prev));
  // right vertices: between next and previous (vertexFace(v, s_next)).
  r.new_holes.push_back(SimplexMesh::dart(c.vertices[left[0]], contourSlots(mesh, c, left[0]).first));
  r.new_holes.push_back(SimplexMesh::dart(c.vertices[right[0]], contourSlots(mesh, c, right[0]).second));
  return collectFaces(mesh, r);
}

/** The slot of v whose face is hole h (-1 if none). */
int
holeSlot(const SimplexMesh& mesh, VertexId v, FaceId h)
{
  for (int i = 0; i < 3; ++i)
    if (mesh.vertexFace(v, i) == h)
      return i;
  return -1;
}

std::string
planConnect(const SimplexMesh& mesh, FaceId a, FaceId b, const ConnectMatch& match, Rewiring& r)
{
  if (a == b)
    return "a hole cannot be connected to itself";
  for (FaceId h : {a, b})
    if (!mesh.isAlive(h) || !mesh.isBoundary(h))
      return "face " + std::to_string(h.idx()) + " is not a hole";
  const std::vector<VertexId> va = mesh.faceVertices(a), vb = mesh.faceVertices(b);
  const std::vector<VertexId>& m = match.merged.vertices;
  if (m.size() != va.size() + vb.size())
    return "the interleaving has " + std::to_string(m.size()) + " vertices, the holes " +
           std::to_string(va.size() + vb.size());
  // Each cycle in its order: A forward, B backward, both cyclic.
  std::unordered_map<std::uint32_t, std::size_t> pos_a, pos_b;
  for (std::size_t i = 0; i < va.size(); ++i)
    pos_a[va[i].idx()] = i;
  for (std::size_t i = 0; i < vb.size(); ++i)
    pos_b[vb[i].idx()] = i;
  std::vector<std::size_t> seq_a, seq_b;
  for (VertexId v : m) {
    const bool in_a = pos_a.count(v.idx()) != 0, in_b = pos_b.count(v.idx()) != 0;
    if (in_a == in_b)
      return "vertex " + std::to_string(v.idx()) + " is not on exactly one of the holes";
    (in_a ? seq_a : seq_b).push_back(in_a ? pos_a[v.idx()] : pos_b[v.idx()]);
  }
  auto cyclicOrder = [](const std::vector<std::size_t>& s, std::size_t n, bool forward) {
    if (s.size() != n)
      return false;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t expect = forward ? (s[0] + i) % n : (s[0] + n - i % n) % n;
      if (s[i] != expect)
        return false;
    }
    return true;
  };
  if (!cyclicOrder(seq_a, va.size(), true) || !cyclicOrder(seq_b, vb.size(), false))
    return "the interleaving does not follow hole A forward and hole B backward";
  for (VertexId v : m)
    for (int i = 0; i < 3; ++i) {
      const FaceId f = mesh.vertexFace(v, i);
      if (mesh.isBoundary(f) && f != a && f != b)
        return "vertex " + std::to_string(v.idx()) + " touches a third hole";
    }
  // A vertices take the role of a cut's right border (hole between their next and previous
  // spokes), B vertices of its left border (between previous and next).
  const std::size_t n = m.size();
  auto slots = [&](VertexId v) {
    const bool in_a = pos_a.count(v.idx()) != 0;
    const int h = holeSlot(mesh, v, in_a ? a : b);
    return in_a ? std::make_pair((h + 1) % 3, h) : std::make_pair(h, (h + 1) % 3); // (prev, next)
  };
  for (std::size_t i = 0; i < n; ++i) {
    const VertexId v = m[i], w = m[(i + 1) % n];
    pair(r, SimplexMesh::dart(v, slots(v).second), SimplexMesh::dart(w, slots(w).first));
  }
  r.touched = m;
  r.gone = {a, b};
  return collectFaces(mesh, r);
}

double
cycleLength(const SimplexMesh& mesh, const std::vector<VertexId>& c, std::vector<double>& param)
{
  param.assign(c.size(), 0.0);
  double total = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    param[i] = total;
    total += norm(mesh.position(c[(i + 1) % c.size()]) - mesh.position(c[i]));
  }
  if (total > 0.0)
    for (double& t : param)
      t /= total;
  return total;
}

} // namespace

std::string
cutProblem(const SimplexMesh& mesh, const Contour& contour)
{
  Rewiring r;
  std::vector<std::size_t> left, right;
  std::string bad = planCut(mesh, contour, r, left, right);
  return bad.empty() ? checkRewiring(mesh, r) : bad;
}

bool
canCut(const SimplexMesh& mesh, const Contour& contour)
{
  return cutProblem(mesh, contour).empty();
}

CutResult
cut(SimplexMesh& mesh, const Contour& contour)
{
  CutResult result;
  Rewiring r;
  std::vector<std::size_t> left, right;
  if (!planCut(mesh, contour, r, left, right).empty() || !checkRewiring(mesh, r).empty())
    return result;
  std::vector<FaceId> holes;
  apply(mesh, r, &holes);
  result.left_hole = holes[0];
  result.right_hole = holes[1];
  result.left = boundaryContour(mesh, holes[0]);
  result.right = boundaryContour(mesh, holes[1]);
  return result;
}

ConnectMatch
matchHoles(const SimplexMesh& mesh, FaceId a, FaceId b)
{
  const std::vector<VertexId> va = mesh.faceVertices(a);
  std::vector<VertexId> vb = mesh.faceVertices(b);
  std::reverse(vb.begin(), vb.end());
  std::vector<double> ta, tb;
  cycleLength(mesh, va, ta);
  cycleLength(mesh, vb, tb);
  // Rotation of B (a start vertex) that brings B's points at parameter t nearest to A's.
  auto at = [&](const std::vector<VertexId>& c, const std::vector<double>& t, double s) {
    const std::size_t n = c.size();
    std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin()) - 1;
    i = std::min(i, n - 1);
    const double t0 = t[i], t1 = i + 1 < n ? t[i + 1] : 1.0;
    const double u = t1 > t0 ? (s - t0) / (t1 - t0) : 0.0;
    return (1.0 - u) * mesh.position(c[i]) + u * mesh.position(c[(i + 1) % n]);
  };
  std::size_t best_shift = 0;
  double best = std::numeric_limits<double>::infinity();
  constexpr int kSamples = 32;
  for (std::size_t shift = 0; shift < vb.size(); ++shift) {
    double cost = 0.0;
    for (int k = 0; k < kSamples; ++k) {
      const double s = (k + 0.5) / kSamples;
      const double sb = std::fmod(s + tb[shift], 1.0);
      cost += squaredNorm(at(va, ta, s) - at(vb, tb, sb));
    }
    if (cost < best) {
      best = cost;
      best_shift = shift;
    }
  }
  std::rotate(vb.begin(), vb.begin() + static_cast<long>(best_shift), vb.end());
  cycleLength(mesh, vb, tb);
  // Merge both by parameter (A first on ties), starting with A's first vertex.
  ConnectMatch match;
  std::size_t i = 0, j = 0;
  while (i < va.size() || j < vb.size()) {
    if (j >= vb.size() || (i < va.size() && ta[i] <= tb[j]))
      match.merged.vertices.push_back(va[i++]);
    else
      match.merged.vertices.push_back(vb[j++]);
  }
  return match;
}

std::string
connectProblem(const SimplexMesh& mesh, FaceId a, FaceId b, const ConnectMatch& match)
{
  Rewiring r;
  const std::string bad = planConnect(mesh, a, b, match, r);
  return bad.empty() ? checkRewiring(mesh, r) : bad;
}

bool
canConnect(const SimplexMesh& mesh, FaceId a, FaceId b, const ConnectMatch& match)
{
  return connectProblem(mesh, a, b, match).empty();
}

Contour
connect(SimplexMesh& mesh, FaceId a, FaceId b, const ConnectMatch& match)
{
  Rewiring r;
  if (!planConnect(mesh, a, b, match, r).empty() || !checkRewiring(mesh, r).empty())
    return {};
  apply(mesh, r, nullptr);
  return match.merged;
}

Contour
connect(SimplexMesh& mesh, FaceId a, FaceId b)
{
  if (a == b || !mesh.isAlive(a) || !mesh.isAlive(b) || !mesh.isBoundary(a) || !mesh.isBoundary(b))
    return {};
  return connect(mesh, a, b, matchHoles(mesh, a, b));
}

bool
canOpenFace(const SimplexMesh& mesh, FaceId f)
{
  if (!mesh.isAlive(f) || mesh.isBoundary(f))
    return false;
  for (VertexId v : mesh.faceVertices(f))
    if (mesh.isBoundaryVertex(v))
      return false;
  return true;
}

bool
openFace(SimplexMesh& mesh, FaceId f)
{
  if (!canOpenFace(mesh, f))
    return false;
  mesh.setBoundary(f, true);
  return true;
}

bool
canCloseFace(const SimplexMesh& mesh, FaceId h)
{
  return mesh.isAlive(h) && mesh.isBoundary(h);
}

bool
closeFace(SimplexMesh& mesh, FaceId h)
{
  if (!canCloseFace(mesh, h))
    return false;
  mesh.setBoundary(h, false);
  return true;
}

} // namespace pcl_simplex
