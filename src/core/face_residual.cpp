#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/face_residual.h>
#include <pcl_simplex/core/geometry.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace pcl_simplex {

FaceResiduals
faceResiduals(const SimplexMesh& mesh, const ClosestPointQuery& query, std::size_t k, double max_distance,
              FacePoints where, FaceProperty<std::uint8_t> on_surface, int threads, std::size_t max_faces)
{
  if (k == 0)
    throw InvalidInputError("face residuals: k = 0, expected at least 1");
  if (!(max_distance > 0.0))
    throw InvalidInputError("face residuals: max distance = " + std::to_string(max_distance) + ", expected > 0");
  std::vector<FaceId> faces;
  std::vector<Vec3> points, normals;
  faces.reserve(mesh.numFaces());
  points.reserve(mesh.numFaces());
  normals.reserve(mesh.numFaces());
  const std::size_t surface = mesh.numSurfaceFaces();
  const std::size_t stride = max_faces == 0 || surface <= max_faces ? 1 : (surface + max_faces - 1) / max_faces;
  std::size_t index = 0;
  for (FaceId f : mesh.faces()) {
    if (mesh.isBoundary(f) || index++ % stride != 0)
      continue;
    faces.push_back(f);
    points.push_back(facePoint(mesh, f, where, on_surface));
    normals.push_back(faceNormal(mesh, f));
  }
  std::vector<Vec3> targets(points.size());
  std::vector<std::uint8_t> found(points.size(), 0);
  nearestMeanBatch(query, points.data(), points.size(), k, max_distance, targets.data(), found.data(), threads);
  FaceResiduals r;
  r.by_face.assign(mesh.faceCapacity(), -1.0);
  double squares = 0.0;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (!found[i])
      continue;
    const double h = std::abs(dot(targets[i] - points[i], normals[i]));
    r.by_face[faces[i].idx()] = h;
    squares += h * h;
    ++r.measured;
  }
  if (r.measured > 0)
    r.rms = std::sqrt(squares / static_cast<double>(r.measured));
  return r;
}

} // namespace pcl_simplex
