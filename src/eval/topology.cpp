#include <pcl_simplex/eval/topology.h>

#include <chrono>

namespace pcl_simplex {
namespace eval {

TopologyReport
computeTopology(const TriangleMesh& mesh, const TopologyOptions& options)
{
  const auto start = std::chrono::steady_clock::now();
  TopologyReport r;
  static_cast<TriangleMeshTopology&>(r) = checkTriangleMesh(mesh);
  r.zero_area_faces = r.faces - r.degenerate_faces - nonDegenerateTriangles(mesh).size();
  if (options.self_intersections) {
    r.self_intersections = countSelfIntersections(mesh, options.self_intersection_tolerance,
                                                  options.threads);
    r.self_intersections_computed = true;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

} // namespace eval
} // namespace pcl_simplex
