#include <pcl_simplex/core/bvh_intersection_finder.h>
#include <pcl_simplex/core/self_intersection.h>

#include <utility>

namespace pcl_simplex {

std::vector<std::uint8_t>
BvhIntersectionFinder::intersectingTriangles(const TriangleMesh& mesh) const
{
  SelfIntersections s = countSelfIntersections(mesh, relative_tolerance_, threads_, 0);
  s.involved.resize(mesh.triangles.size(), 0);
  return std::move(s.involved);
}

std::vector<std::uint8_t>
BvhIntersectionFinder::intersectingTriangles(const TriangleMesh& mesh, const std::vector<std::uint8_t>& candidates) const
{
  SelfIntersections s = countSelfIntersectionsTouching(mesh, candidates, relative_tolerance_, threads_, 0);
  s.involved.resize(mesh.triangles.size(), 0);
  return std::move(s.involved);
}

} // namespace pcl_simplex
