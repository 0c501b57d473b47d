#include <pcl_simplex/core/contour.h>
#include <pcl_simplex/core/end_contours.h>
#include <pcl_simplex/core/topology_cut.h>
#include <pcl_simplex/core/topology_operators.h>

#include <algorithm>

namespace pcl_simplex {

namespace {

/** The connected zones (faces sharing edges), as lists of face ids. */
std::vector<std::vector<FaceId>>
zonesOf(const SimplexMesh& mesh, const std::vector<std::uint8_t>& zone)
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

ZoneOpening
openZones(SimplexMesh& mesh, const std::vector<std::uint8_t>& zone)
{
  ZoneOpening report;
  const std::vector<std::vector<FaceId>> zones = zonesOf(mesh, zone);
  report.zones = zones.size();
  for (const std::vector<FaceId>& z : zones) {
    bool touches_hole = false;
    for (FaceId f : z)
      for (VertexId v : mesh.faceVertices(f))
        touches_hole = touches_hole || mesh.isBoundaryVertex(v);
    if (touches_hole) {
      ++report.kept_closed;
      continue;
    }
    const std::vector<FaceId> left = mergeZone(mesh, z);
    if (left.size() == 1 && openFace(mesh, left[0])) {
      ++report.holes;
      report.faces_removed += z.size();
      continue;
    }
    // Cut along every border of what is left of the zone, then delete the pieces made of it.
    std::vector<std::uint8_t> in(mesh.faceCapacity(), 0);
    for (FaceId f : left)
      in[f.idx()] = 1;
    std::size_t cuts = 0;
    for (const Contour& c : contoursAroundFaces(mesh, in))
      cuts += cut(mesh, c).ok() ? 1 : 0;
    std::size_t removed = 0;
    for (FaceId f : left) {
      if (!mesh.isAlive(f) || mesh.isBoundary(f))
        continue;
      // The piece of f: delete it when every surface face of it is a zone face.
      bool only_zone = true;
      std::vector<std::uint8_t> seen(mesh.faceCapacity(), 0);
      std::vector<FaceId> piece{f};
      seen[f.idx()] = 1;
      for (std::size_t q = 0; q < piece.size() && only_zone; ++q)
        for (DartId d : mesh.faceDarts(piece[q])) {
          const FaceId g = mesh.faceOf(mesh.twin(d));
          if (seen[g.idx()])
            continue;
          seen[g.idx()] = 1;
          if (!mesh.isBoundary(g) && !in[g.idx()])
            only_zone = false;
          piece.push_back(g);
        }
      if (only_zone)
        removed += removeComponent(mesh, f) > 0 ? 1 : 0;
    }
    if (cuts > 0 && removed > 0) {
      report.holes += cuts;
      report.faces_removed += z.size();
    }
    else
      ++report.kept_closed;
  }
  return report;
}

} // namespace pcl_simplex
