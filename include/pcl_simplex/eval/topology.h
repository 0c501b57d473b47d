/**
 * \file topology.h
 * \brief Topology report of a triangle mesh: the core's combinatorial topology
 * (checkTriangleMesh() in core/triangle_mesh.h: components, boundaries, manifoldness,
 * orientation, Euler characteristic, genus, watertightness) plus zero-area faces and
 * self-intersections (core/self_intersection.h).
 *
 * Zero-area faces (distinct in-range indices, but twice-area not above 1e-12 x the largest
 * twice-area of the mesh, see nonDegenerateTriangles()) are counted and kept in the topology.
 */
#pragma once

#include <pcl_simplex/core/self_intersection.h>
#include <pcl_simplex/core/triangle_mesh.h>

#include <cstdint>

namespace pcl_simplex {
namespace eval {

/** \brief What computeTopology() does. */
struct TopologyOptions
{
  bool self_intersections = true;              ///< count self-intersecting pairs (BVH)
  double self_intersection_tolerance = 1e-9;   ///< fraction of the bounding-box diagonal
  int threads = 0;                             ///< OpenMP threads, 0 = OpenMP default
};

/** \brief Topological summary of a mesh: the fields of TriangleMeshTopology and these. */
struct TopologyReport : TriangleMeshTopology
{
  std::size_t zero_area_faces = 0; ///< distinct indices but zero area (kept)
  bool self_intersections_computed = false;
  SelfIntersections self_intersections;
  double seconds = 0.0;
};

/** \brief Compute the topology report of mesh. */
TopologyReport
computeTopology(const TriangleMesh& mesh, const TopologyOptions& options = TopologyOptions());

} // namespace eval
} // namespace pcl_simplex
