#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/triangulation.h>
#include <pcl_simplex/core/untangle.h>

#include <algorithm>
#include <string>

namespace pcl_simplex {

std::vector<std::uint8_t>
facesOfTriangles(const SimplexMesh& mesh, const std::vector<std::uint8_t>& triangles)
{
  // FaceFan lists, for every live surface face in id order, one triangle per face edge.
  std::vector<std::uint8_t> faces(mesh.faceCapacity(), 0);
  std::size_t t = 0;
  for (FaceId f : mesh.faces()) {
    if (mesh.isBoundary(f))
      continue;
    const std::size_t degree = static_cast<std::size_t>(mesh.faceDegree(f));
    for (std::size_t k = 0; k < degree && t + k < triangles.size(); ++k)
      if (triangles[t + k])
        faces[f.idx()] = 1;
    t += degree;
  }
  if (t != triangles.size())
    throw InvalidInputError("facesOfTriangles: " + std::to_string(triangles.size()) + " triangle flags, expected " +
                            std::to_string(t) + " (the FaceFan triangulation of the mesh)");
  return faces;
}

namespace {

/** Rounds of giving crossing faces the surface point before the smoothing (FacePoints::TangentPlanes):
  * the faces next to a flagged one can cross in turn, rarely more than twice. */
constexpr int kOnSurfaceRounds = 3;

std::size_t
countFlags(const std::vector<std::uint8_t>& flags)
{
  return static_cast<std::size_t>(std::count(flags.begin(), flags.end(), 1));
}

/** The inverse of facesOfTriangles(): per FaceFan triangle, the flag of its face (by face slot). */
std::vector<std::uint8_t>
trianglesOfFaces(const SimplexMesh& mesh, const std::vector<std::uint8_t>& faces)
{
  std::vector<std::uint8_t> triangles;
  for (FaceId f : mesh.faces())
    if (!mesh.isBoundary(f))
      triangles.insert(triangles.end(), static_cast<std::size_t>(mesh.faceDegree(f)), faces[f.idx()] ? 1 : 0);
  return triangles;
}

/** Per FaceFan triangle: 1 when its face has a vertex in patch or next to it. */
std::vector<std::uint8_t>
trianglesNear(const SimplexMesh& mesh, const std::vector<VertexId>& patch)
{
  std::vector<std::uint8_t> near(mesh.vertexCapacity(), 0);
  for (VertexId v : patch) {
    near[v.idx()] = 1;
    for (int i = 0; i < 3; ++i)
      near[mesh.neighbor(v, i).idx()] = 1;
  }
  std::vector<std::uint8_t> moved(mesh.faceCapacity(), 0);
  for (FaceId f : mesh.faces())
    for (DartId d : mesh.faceCycle(f))
      moved[f.idx()] = moved[f.idx()] || near[SimplexMesh::vertexOf(d).idx()];
  return trianglesOfFaces(mesh, moved);
}

} // namespace

UntangleReport
untangle(SimplexMesh& mesh, const IntersectionFinder& finder, const UntangleParams& params)
{
  if (params.passes < 0 || params.passes > 100)
    throw InvalidInputError("untangle passes = " + std::to_string(params.passes) + ", expected 0 to 100");
  if (params.iterations < 1 || params.iterations > 100000)
    throw InvalidInputError("untangle iterations = " + std::to_string(params.iterations) + ", expected 1 to 100000");
  if (params.rings < 0 || params.rings > 32)
    throw InvalidInputError("untangle rings = " + std::to_string(params.rings) + ", expected 0 to 32");
  UntangleReport report;
  const FacePoints face_points = params.ray_origin ? FacePoints::Centroid : params.face_points;
  const auto triangles = [&]() { return toTriangleMesh(mesh, TriangulationMode::FaceFan, nullptr, {}, face_points); };
  std::vector<std::uint8_t> crossing = finder.intersectingTriangles(triangles());
  report.initial_triangles = report.final_triangles = countFlags(crossing);
  if (report.initial_triangles == 0 || params.passes == 0)
    return report;
  if (face_points == FacePoints::TangentPlanes) {
    FaceProperty<std::uint8_t> on_surface = mesh.faceProperty<std::uint8_t>(kOnSurfaceFacesProperty, 0);
    for (int round = 0; round < kOnSurfaceRounds && report.final_triangles > 0; ++round) {
      const std::vector<std::uint8_t> faces = facesOfTriangles(mesh, crossing);
      std::size_t newly = 0;
      for (FaceId f : mesh.faces())
        if (faces[f.idx()] && on_surface[f] == 0) {
          on_surface[f] = 1;
          ++newly;
        }
      if (newly == 0)
        break;
      report.on_surface_faces += newly;
      // Every crossing left or new has a triangle of a face that crossed: only the flagged ones moved.
      crossing = finder.intersectingTriangles(triangles(), trianglesOfFaces(mesh, faces));
      report.final_triangles = countFlags(crossing);
    }
  }
  std::vector<std::uint8_t> released(mesh.vertexCapacity(), 0);
  std::vector<VertexId> patch, frontier, next;
  std::vector<Vec3> smoothed;
  for (int pass = 0; pass < params.passes && report.final_triangles > 0; ++pass) {
    // Release the vertices of the crossing faces and (rings + pass) rings around them.
    const std::vector<std::uint8_t> faces = facesOfTriangles(mesh, crossing);
    std::fill(released.begin(), released.end(), 0);
    frontier.clear();
    for (FaceId f : mesh.faces())
      if (faces[f.idx()])
        for (DartId d : mesh.faceCycle(f))
          if (const VertexId v = SimplexMesh::vertexOf(d); !released[v.idx()]) {
            released[v.idx()] = 1;
            frontier.push_back(v);
          }
    patch = frontier;
    for (int ring = 0; ring < params.rings + pass; ++ring) {
      next.clear();
      for (VertexId v : frontier)
        for (int i = 0; i < 3; ++i) {
          const VertexId w = mesh.neighbor(v, i);
          if (!released[w.idx()]) {
            released[w.idx()] = 1;
            next.push_back(w);
          }
        }
      patch.insert(patch.end(), next.begin(), next.end());
      frontier.swap(next);
    }
    // Umbrella smoothing of the released patch (Jacobi, lambda 1/2): a crumpled fold flattens
    // within a few iterations, the rest of the mesh stays where the fit put it.
    auto& pos = mesh.positions();
    smoothed.resize(patch.size());
    for (int it = 0; it < params.iterations; ++it) {
      for (std::size_t k = 0; k < patch.size(); ++k) {
        const VertexId v = patch[k];
        const Vec3 c = (pos[mesh.neighbor(v, 0).idx()] + pos[mesh.neighbor(v, 1).idx()] + pos[mesh.neighbor(v, 2).idx()]) / 3.0;
        smoothed[k] = 0.5 * (pos[v.idx()] + c);
        if (params.ray_origin) {
          const Vec3 ray = normalized(pos[v.idx()] - *params.ray_origin);
          smoothed[k] = pos[v.idx()] + dot(smoothed[k] - pos[v.idx()], ray) * ray;
        }
      }
      for (std::size_t k = 0; k < patch.size(); ++k)
        pos[patch[k].idx()] = smoothed[k];
    }
    ++report.passes;
    // Only triangles of faces around the patch moved (a face's point depends on its vertices'
    // normals, so on their neighbours too); crossings of the others were all in the patch.
    crossing = finder.intersectingTriangles(triangles(), trianglesNear(mesh, patch));
    report.final_triangles = countFlags(crossing);
  }
  return report;
}

} // namespace pcl_simplex
