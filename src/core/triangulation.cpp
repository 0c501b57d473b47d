#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/triangulation.h>

#include <cmath>
#include <string>

namespace pcl_simplex {

namespace {

/** Solve the symmetric 3x3 system A x = b by Cramer's rule; false if singular. */
bool
solve3(const double A[3][3], const Vec3& b, Vec3& x)
{
  const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                     A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
    return false;
  const double bb[3] = {b.x, b.y, b.z};
  double out[3];
  for (int c = 0; c < 3; ++c) {
    double M[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        M[i][j] = (j == c) ? bb[i] : A[i][j];
    out[c] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
              M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
             det;
  }
  x = {out[0], out[1], out[2]};
  return isFinite(x);
}

} // namespace

namespace {

/** The sums of the face point's normal equations over a face's vertices (see the file doc). */
struct FaceQuadric
{
  double planes[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}; ///< sum_k n_k n_k^T
  Vec3 plane_rhs{0, 0, 0};                                 ///< sum_k (n_k . P_k) n_k
  Vec3 sum{0, 0, 0};                                       ///< sum_k P_k
  /** The system for beta = 1, summed per vertex as such (its rounding is the output's since the
    * first release, and the fit's choices downstream depend on it). */
  double unit[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  Vec3 unit_rhs{0, 0, 0};
  int count = 0;

  FaceQuadric(const SimplexMesh& mesh, FaceId f)
  {
    const DartId start = mesh.faceDart(f);
    DartId d = start;
    do {
      const VertexId v = SimplexMesh::vertexOf(d);
      const Vec3& p = mesh.position(v);
      const Vec3 n = vertexGeometry(mesh, v).normal; // zero when degenerate: only the point term remains
      const double nn[3] = {n.x, n.y, n.z};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          planes[i][j] += nn[i] * nn[j];
          unit[i][j] += (i == j ? 1.0 : 0.0) + nn[i] * nn[j];
        }
      plane_rhs += dot(n, p) * n;
      unit_rhs += p + dot(n, p) * n;
      sum += p;
      ++count;
      d = mesh.faceNext(d);
    } while (d != start);
  }

  Vec3 centroid() const { return sum / static_cast<double>(count); }

  /** The minimiser for beta = 1, or the centroid when the system is singular. */
  Vec3 solveUnit() const
  {
    Vec3 x;
    return solve3(unit, unit_rhs, x) ? x : centroid();
  }

  /** The minimiser for vertex weight beta, or the centroid when the system is singular. */
  Vec3 solve(double beta) const
  {
    double A[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        A[i][j] = planes[i][j] + (i == j ? beta * count : 0.0);
    Vec3 x;
    return solve3(A, beta * sum + plane_rhs, x) ? x : centroid();
  }
};

} // namespace

Vec3
facePoint(const SimplexMesh& mesh, FaceId f, FacePoints where, FaceProperty<std::uint8_t> on_surface)
{
  switch (where) {
  case FacePoints::Centroid:
    return faceCentroid(mesh, f);
  case FacePoints::TangentPlanes:
    if (!(on_surface && on_surface[f] != 0))
      return tangentPlanesPoint(mesh, f);
    break;
  case FacePoints::OnSurface:
    break;
  }
  return facePoint(mesh, f);
}

Vec3
facePoint(const SimplexMesh& mesh, FaceId f)
{
  return FaceQuadric(mesh, f).solveUnit();
}

Vec3
tangentPlanesPoint(const SimplexMesh& mesh, FaceId f)
{
  const FaceQuadric q(mesh, f);
  const Vec3 on_surface = q.solveUnit();
  const Vec3 planes = q.solve(kTangentPlanesVertexWeight);
  const Vec3 c = q.centroid();
  double radius = 0.0;
  const DartId start = mesh.faceDart(f);
  DartId d = start;
  do {
    radius += norm(mesh.position(SimplexMesh::vertexOf(d)) - c);
    d = mesh.faceNext(d);
  } while (d != start);
  radius /= static_cast<double>(q.count);
  if (!(norm(planes - on_surface) <= kTangentPlanesMaxShift * radius))
    return on_surface;
  d = start;
  do {
    const Vec3& a = mesh.position(SimplexMesh::vertexOf(d));
    const Vec3& b = mesh.position(SimplexMesh::vertexOf(mesh.faceNext(d)));
    const Vec3 n_surface = cross(a - on_surface, b - on_surface);
    const Vec3 n_planes = cross(a - planes, b - planes);
    if (!(dot(n_surface, n_planes) >= kTangentPlanesMinCos * norm(n_surface) * norm(n_planes)))
      return on_surface;
    d = mesh.faceNext(d);
  } while (d != start);
  return planes;
}

bool
isOutputFace(const SimplexMesh& mesh, FaceId f, FaceProperty<std::uint8_t> omit_faces)
{
  return mesh.isAlive(f) && !mesh.isBoundary(f) && !(omit_faces && omit_faces[f] != 0);
}

std::vector<std::uint8_t>
outputVertices(const SimplexMesh& mesh, FaceProperty<std::uint8_t> omit_faces)
{
  std::vector<std::uint8_t> used(mesh.vertexCapacity(), 0);
  for (VertexId v : mesh.vertices())
    for (int i = 0; i < 3 && !used[v.idx()]; ++i)
      used[v.idx()] = isOutputFace(mesh, mesh.vertexFace(v, i), omit_faces) ? 1 : 0;
  return used;
}

TriangleMesh
toTriangleMesh(const SimplexMesh& mesh, TriangulationMode mode, std::vector<std::uint32_t>* hole_vertices,
               FaceProperty<std::uint8_t> omit_faces, FacePoints face_points)
{
  TriangleMesh out;
  if (hole_vertices)
    hole_vertices->clear();
  const FaceProperty<std::uint8_t> on_surface = face_points == FacePoints::TangentPlanes
                                                    ? mesh.getFaceProperty<std::uint8_t>(kOnSurfaceFacesProperty)
                                                    : FaceProperty<std::uint8_t>();
  if (mode == TriangulationMode::FaceFan) {
    const std::vector<std::uint8_t> used = outputVertices(mesh, omit_faces);
    std::vector<std::uint32_t> index(mesh.vertexCapacity(), kInvalidIndex);
    for (VertexId v : mesh.vertices()) {
      if (!used[v.idx()])
        continue;
      index[v.idx()] = static_cast<std::uint32_t>(out.points.size());
      out.points.push_back(mesh.position(v));
    }
    for (FaceId f : mesh.faces()) {
      if (!isOutputFace(mesh, f, omit_faces))
        continue;
      const std::uint32_t c = static_cast<std::uint32_t>(out.points.size());
      out.points.push_back(facePoint(mesh, f, face_points, on_surface));
      const DartId start = mesh.faceDart(f);
      DartId d = start;
      do {
        const DartId e = mesh.faceNext(d);
        out.triangles.push_back({index[SimplexMesh::vertexOf(d).idx()], index[SimplexMesh::vertexOf(e).idx()], c});
        d = e;
      } while (d != start);
    }
    return out;
  }
  // Dual: a point per face, a triangle per vertex with its three faces in CCW order.
  if (omit_faces)
    throw InvalidInputError("toTriangleMesh: omitted faces are supported in FaceFan mode only");
  std::vector<std::uint32_t> index(mesh.faceCapacity(), kInvalidIndex);
  for (FaceId f : mesh.faces()) {
    index[f.idx()] = static_cast<std::uint32_t>(out.points.size());
    if (mesh.isBoundary(f)) {
      if (hole_vertices)
        hole_vertices->push_back(index[f.idx()]);
      out.points.push_back(faceCentroid(mesh, f));
    }
    else
      out.points.push_back(facePoint(mesh, f, face_points, on_surface));
  }
  for (VertexId v : mesh.vertices())
    out.triangles.push_back({index[mesh.vertexFace(v, 0).idx()], index[mesh.vertexFace(v, 1).idx()],
                             index[mesh.vertexFace(v, 2).idx()]});
  return out;
}

} // namespace pcl_simplex
