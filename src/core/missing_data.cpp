#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/triangulation.h>

#include "point_rtree.h"
#include "point_statistics.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

namespace pcl_simplex {

double
medianPointSpacing(const std::vector<Vec3>& points, std::size_t max_samples)
{
  if (points.size() < 2)
    return 0.0;
  requireFinitePoints(points, "medianPointSpacing");
  return detail::medianPointSpacing(points, *makeRTreeClosestPoint(points), max_samples);
}

std::vector<std::uint32_t>
detail::sampleIndices(std::size_t n, std::size_t max_samples)
{
  const std::size_t stride = std::max<std::size_t>(1, n / std::max<std::size_t>(1, max_samples));
  std::vector<std::uint32_t> samples;
  for (std::size_t i = 0; i < n; i += stride)
    samples.push_back(static_cast<std::uint32_t>(i));
  return samples;
}

double
detail::medianPointSpacing(const std::vector<Vec3>& points, const ClosestPointQuery& index, std::size_t max_samples,
                           int threads)
{
  if (points.size() < 2)
    return 0.0;
  std::vector<double> nearest;
  // The nearest other point: the second nearest of the index (the first is the point itself, or a
  // copy of it: duplicates count, at distance 0).
  forEachNearestPoint(points, sampleIndices(points.size(), max_samples), index, 2, threads,
                      [&](std::size_t i, const Vec3* hits, std::size_t found) {
                        if (found == 2)
                          nearest.push_back(norm(hits[1] - points[i]));
                      });
  if (nearest.empty())
    return 0.0;
  auto mid = nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2);
  std::nth_element(nearest.begin(), mid, nearest.end());
  return *mid;
}

std::vector<std::uint8_t>
facesAwayFromData(const SimplexMesh& mesh, const ClosestPointQuery& data, double max_distance,
                  std::size_t min_region, double void_distance, FacePoints face_points)
{
  if (!std::isfinite(max_distance) || !(max_distance > 0.0))
    throw InvalidInputError("facesAwayFromData: max distance = " + std::to_string(max_distance) +
                            ", expected a positive finite distance");
  if (std::isnan(void_distance) || void_distance < 0.0)
    throw InvalidInputError("facesAwayFromData: void distance = " + std::to_string(void_distance) +
                            ", expected 0 (off) or a distance");
  std::vector<std::uint8_t> away(mesh.faceCapacity(), 0);
  std::vector<FaceId> faces;
  std::vector<Vec3> points;
  std::vector<double> reach; // per face: max(max_distance, twice its sagitta)
  double largest = max_distance;
  for (FaceId f : mesh.faces())
    if (!mesh.isBoundary(f)) {
      faces.push_back(f);
      const Vec3 c = facePoint(mesh, f, face_points);
      points.push_back(c);
      // The face point of a face lying on curved data is off it by the face's sagitta,
      // radius^2 |H| / 2 over a sphere of curvature H; twice that is still on the data.
      double radius = 0.0, curvature = 0.0;
      for (VertexId v : mesh.faceVertices(f)) {
        radius += norm(mesh.position(v) - c);
        curvature += std::abs(vertexGeometry(mesh, v).mean_curvature);
      }
      radius /= mesh.faceDegree(f);
      curvature /= mesh.faceDegree(f);
      reach.push_back(std::max(max_distance, radius * radius * curvature));
      largest = std::max(largest, reach.back());
    }
  std::vector<Vec3> closest(points.size());
  std::vector<std::uint8_t> found(points.size(), 0);
  data.closestBatch(points.data(), points.size(), (void_distance > max_distance ? void_distance / max_distance : 1.0) * largest,
                    closest.data(), found.data());
  std::vector<double> dist(points.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    if (found[k])
      dist[k] = norm(closest[k] - points[k]);
    away[faces[k].idx()] = dist[k] <= reach[k] ? 0 : 1;
  }
  if (min_region <= 1)
    return away;
  // Faces of a small region that are farther than void_distance from the data: no sampling void.
  std::vector<std::uint8_t> deep(mesh.faceCapacity(), 0);
  if (void_distance > max_distance && std::isfinite(void_distance))
    for (std::size_t k = 0; k < faces.size(); ++k)
      deep[faces[k].idx()] = dist[k] > reach[k] * (void_distance / max_distance) ? 1 : 0;
  // Unflag the connected regions (across edges) of fewer than min_region faces.
  std::vector<std::uint8_t> seen(mesh.faceCapacity(), 0);
  std::vector<FaceId> region, stack;
  for (FaceId seed : faces) {
    if (!away[seed.idx()] || seen[seed.idx()])
      continue;
    region.clear();
    bool has_deep = false;
    stack.assign(1, seed);
    seen[seed.idx()] = 1;
    while (!stack.empty()) {
      const FaceId f = stack.back();
      stack.pop_back();
      region.push_back(f);
      has_deep = has_deep || deep[f.idx()];
      const DartId start = mesh.faceDart(f);
      DartId d = start;
      do {
        const FaceId g = mesh.faceOf(mesh.twin(d));
        if (away[g.idx()] && !seen[g.idx()]) {
          seen[g.idx()] = 1;
          stack.push_back(g);
        }
        d = mesh.faceNext(d);
      } while (d != start);
    }
    if (region.size() < min_region && !has_deep)
      for (FaceId f : region)
        away[f.idx()] = 0;
  }
  return away;
}

} // namespace pcl_simplex
