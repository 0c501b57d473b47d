#include <pcl_simplex/core/contour.h>
#include <pcl_simplex/core/end_contours.h>
#include <pcl_simplex/core/topology_cut.h>
#include <pcl_simplex/core/topology_operators.h>

#include <algorithm>

namespace pcl_simplex {

std::vector<std::vector<FaceId>>
faceZones(const SimplexMesh& mesh, const std::vector<std::uint8_t>& zone)
{
  std::vector<std::uint8_t> seen(mesh.faceCapacity(), 0);
  std::vector<std::vector<FaceId>> out;
  auto in = [&](FaceId f) { return f.idx() < zone.size() && zone[f.idx()] && mesh.isAlive(f) && !mesh.isBoundary(f); };
  for (FaceId f : mesh.faces()) {
    if (!in(f) || seen[f.idx()])
      continue;
    std::vector<FaceId> z{f};
    seen[f.idx()] = 1;
    for (std::size_t q = 0; q < z.size(); ++q)
      for (DartId d : mesh.faceDarts(z[q])) {
        const FaceId g = mesh.faceOf(mesh.twin(d));
        if (in(g) && !seen[g.idx()]) {
          seen[g.idx()] = 1;
          z.push_back(g);
        }
      }
    out.push_back(std::move(z));
  }
  return out;
}

namespace {

/** Merge the zone's faces by removing the edges between them; returns the zone's remaining faces. */
std::vector<FaceId>
mergeZone(SimplexMesh& mesh, std::vector<FaceId> faces)
{
  std::vector<std::uint8_t> in(mesh.faceCapacity(), 0);
  for (FaceId f : faces)
    in[f.idx()] = 1;
  for (bool removed = true; removed;) {
    removed = false;
    for (FaceId f : faces) {
      if (!mesh.isAlive(f) || !in[f.idx()])
        continue;
      for (DartId d : mesh.faceDarts(f)) {
        const FaceId g = mesh.faceOf(mesh.twin(d));
        if (g == f || !in[g.idx()] || !canRemoveEdge(mesh, d))
          continue;
        // removeEdge(d) keeps faceOf(twin(d)) = g and removes faceOf(d) = f: go on with g.
        removeEdge(mesh, d);
        removed = true;
        break;
      }
    }
    std::vector<FaceId> alive;
    for (FaceId f : faces)
      if (mesh.isAlive(f) && in[f.idx()])
        alive.push_back(f);
    faces.swap(alive);
  }
  return faces;
}

} // namespace

std::size_t
removeComponent(SimplexMesh& mesh, FaceId f)
{
  std::vector<std::uint8_t> face_seen(mesh.faceCapacity(), 0), vertex_seen(mesh.vertexCapacity(), 0);
  std::vector<FaceId> faces{f};
  std::vector<VertexId> vertices;
  face_seen[f.idx()] = 1;
  for (std::size_t q = 0; q < faces.size(); ++q)
    for (DartId d : mesh.faceDarts(faces[q])) {
      const VertexId v = SimplexMesh::vertexOf(d);
      if (!vertex_seen[v.idx()]) {
        vertex_seen[v.idx()] = 1;
        vertices.push_back(v);
      }
      const FaceId g = mesh.faceOf(mesh.twin(d));
      if (!face_seen[g.idx()]) {
        face_seen[g.idx()] = 1;
        faces.push_back(g);
      }
    }
  std::size_t surface = 0;
  for (FaceId g : faces) {
    surface += !mesh.isBoundary(g);
    mesh.removeFace(g);
  }
  for (VertexId v : vertices)
    mesh.removeVertex(v);
  return surface;
}

namespace {

/** Cut the zone off along its borders and delete the pieces made only of zone faces; false (and
  * nothing changed) when a border cannot be cut. */
bool
cutZoneOff(SimplexMesh& mesh, const std::vector<FaceId>& zone, std::size_t& holes)
{
  std::vector<std::uint8_t> in(mesh.faceCapacity(), 0);
  for (FaceId f : zone)
    if (mesh.isAlive(f) && !mesh.isBoundary(f))
      in[f.idx()] = 1;
  const std::vector<Contour> borders = contoursAroundFaces(mesh, in);
  if (borders.empty())
    return false;
  for (const Contour& c : borders)
    if (!canCut(mesh, c))
      return false;
  // Borders of one zone share no vertex, so cutting one leaves the others cuttable.
  std::size_t made = 0;
  for (const Contour& c : borders)
    made += cut(mesh, c).ok() ? 1 : 0;
  for (FaceId f : zone)
    if (mesh.isAlive(f) && !mesh.isBoundary(f))
      removeComponent(mesh, f);
  holes += made;
  return made > 0;
}

/** The zone grown by the islands it encloses that are too small to keep (fewer than min_faces
  * surface faces outside the zone, connected among themselves, with no hole): a border around
  * them could not be cut, and they hold a few stray points at most. */
void
absorbIslands(const SimplexMesh& mesh, std::vector<FaceId>& zone, std::size_t min_faces)
{
  std::vector<std::uint8_t> in(mesh.faceCapacity(), 0), seen(mesh.faceCapacity(), 0);
  for (FaceId f : zone)
    if (mesh.isAlive(f) && !mesh.isBoundary(f))
      in[f.idx()] = 1;
  for (FaceId start : mesh.faces()) {
    if (mesh.isBoundary(start) || in[start.idx()] || seen[start.idx()])
      continue;
    std::vector<FaceId> island{start};
    seen[start.idx()] = 1;
    bool touches_hole = false;
    for (std::size_t q = 0; q < island.size(); ++q) // the whole component: its true size
      for (DartId d : mesh.faceDarts(island[q])) {
        const FaceId g = mesh.faceOf(mesh.twin(d));
        if (mesh.isBoundary(g))
          touches_hole = true;
        else if (!in[g.idx()] && !seen[g.idx()]) {
          seen[g.idx()] = 1;
          island.push_back(g);
        }
      }
    if (island.size() < min_faces && !touches_hole)
      for (FaceId f : island) {
        in[f.idx()] = 1;
        zone.push_back(f);
      }
  }
}

/** The zone grown by the holes its borders touch (closed into it) and by the faces around the
  * vertices where a border has a chord (a border vertex whose third neighbour is on a border too):
  * the border then passes around them. false when nothing was added. */
bool
growOverChords(SimplexMesh& mesh, std::vector<FaceId>& zone)
{
  std::vector<std::uint8_t> in(mesh.faceCapacity(), 0);
  for (FaceId f : zone)
    if (mesh.isAlive(f) && !mesh.isBoundary(f))
      in[f.idx()] = 1;
  std::vector<std::uint8_t> on_border(mesh.vertexCapacity(), 0);
  const std::vector<Contour> borders = contoursAroundFaces(mesh, in);
  for (const Contour& c : borders)
    for (VertexId v : c.vertices)
      on_border[v.idx()] = 1;
  bool grown = false;
  // A hole the grown zone reaches joins it (a border vertex may not touch a hole).
  for (const Contour& c : borders)
    for (VertexId v : c.vertices)
      for (int k = 0; k < 3; ++k) {
        const FaceId h = mesh.vertexFace(v, k);
        if (mesh.isBoundary(h) && closeFace(mesh, h)) {
          in[h.idx()] = 1;
          zone.push_back(h);
          grown = true;
        }
      }
  for (const Contour& c : borders)
    for (std::size_t i = 0; i < c.size(); ++i) {
      const VertexId v = c.vertices[i], prev = c.vertices[(i + c.size() - 1) % c.size()],
                     next = c.vertices[(i + 1) % c.size()];
      for (int slot = 0; slot < 3; ++slot) {
        const VertexId w = mesh.neighbor(v, slot);
        if (w == prev || w == next || !on_border[w.idx()])
          continue;
        // The chord v - w: when both faces along it are outside the zone, taking one in makes the
        // chord a border edge; when both are inside, the zone is one face thin at v: taking in the
        // faces around v makes v an inner vertex.
        const DartId d = SimplexMesh::dart(v, slot);
        const FaceId a = mesh.faceOf(d), b = mesh.faceOf(mesh.twin(d));
        auto take = [&](FaceId f) {
          if (!mesh.isBoundary(f) && !in[f.idx()]) {
            in[f.idx()] = 1;
            zone.push_back(f);
            grown = true;
          }
        };
        if (!in[a.idx()] && !in[b.idx()])
          take(mesh.faceDegree(a) <= mesh.faceDegree(b) ? a : b);
        else
          for (int k = 0; k < 3; ++k)
            take(mesh.vertexFace(v, k));
      }
    }
  return grown;
}

} // namespace

ZoneOpening
openZones(SimplexMesh& mesh, const std::vector<std::uint8_t>& zone)
{
  // Each zone: its neighbouring holes are closed into it (a vertex may touch only one hole); then
  // it is cut off along its borders, grown over the chords of its borders (up to kGrowth times:
  // each growth removes the chords it finds but can make others where the zone is thin); else its
  // faces are merged by edge removals and the last one opened.
  constexpr int kGrowth = 6;
  // Islands of fewer faces inside a zone are taken into it: too small to border a cut (each side of
  // a cut needs 3 contour vertices) and holding a few stray points at most.
  constexpr std::size_t kMinIsland = 4;
  ZoneOpening report;
  const std::vector<std::vector<FaceId>> zones = faceZones(mesh, zone);
  report.zones = zones.size();
  for (std::vector<FaceId> z : zones) {
    // Faces an earlier zone removed are no longer this zone's.
    z.erase(std::remove_if(z.begin(), z.end(), [&](FaceId f) { return !mesh.isAlive(f) || mesh.isBoundary(f); }),
            z.end());
    if (z.empty())
      continue;
    const std::size_t zone_faces = z.size();
    std::vector<FaceId> holes;
    for (FaceId f : z)
      if (mesh.isAlive(f))
        for (DartId d : mesh.faceDarts(f))
          for (DartId e : {d, SimplexMesh::rotCcw(d), SimplexMesh::rotCw(d)}) {
            const FaceId h = mesh.faceOf(e);
            if (mesh.isBoundary(h) && std::find(holes.begin(), holes.end(), h) == holes.end())
              holes.push_back(h);
          }
    for (FaceId h : holes) {
      closeFace(mesh, h);
      z.push_back(h);
    }
    std::size_t made = 0;
    bool opened = false;
    if (z.size() == 1 && openFace(mesh, z[0])) {
      opened = true;
      made = 1;
    }
    absorbIslands(mesh, z, kMinIsland);
    for (int grow = 0; grow <= kGrowth && !opened; ++grow) {
      opened = cutZoneOff(mesh, z, made);
      if (!opened && !growOverChords(mesh, z))
        break;
    }
    if (!opened) {
      // Edge removals on a copy: a zone that cannot be merged into one face is left as it was.
      SimplexMesh trial = mesh;
      const std::vector<FaceId> left = mergeZone(trial, z);
      if (left.size() == 1 && openFace(trial, left[0])) {
        mesh = std::move(trial);
        opened = true;
        made = 1;
      }
    }
    if (opened) {
      report.holes += made > holes.size() ? made - holes.size() : 0; // joined holes are not new
      report.faces_removed += zone_faces;
    }
    else
      ++report.kept_closed;
  }
  return report;
}

} // namespace pcl_simplex
