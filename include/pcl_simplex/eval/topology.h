/**
 * \file topology.h
 * \brief Combinatorial topology of a triangle mesh: components, boundaries, manifoldness,
 * orientation, Euler characteristic, genus, watertightness and self-intersections.
 *
 * Conventions:
 *  - Faces with a repeated vertex index or an out-of-range index are "degenerate": counted, then
 *    ignored by everything else. Zero-area faces with distinct indices are kept (and counted).
 *  - Edges are undirected vertex pairs. An edge used by 1 face is a boundary edge, by > 2 faces
 *    non-manifold; an edge with 2 faces is inconsistently oriented if both traverse it in the same
 *    direction.
 *  - A vertex is non-manifold when its incident faces, linked through the edges at the vertex that
 *    have exactly two faces, form more than one fan (not a single disk or half-disk); this includes
 *    the end points of non-manifold edges and "bow-tie" vertices.
 *  - Components: connected components of the referenced vertices, linked by faces.
 *  - Boundary loops: closed walks of boundary edges. At a vertex the next boundary edge is found by
 *    rotating through the vertex's fan, so the count is exact on edge-manifold, consistently
 *    oriented meshes (loops touching at a pinch vertex count separately); elsewhere the walk falls
 *    back to any unused boundary edge at the vertex.
 *  - euler_characteristic = V - E + F over referenced vertices and non-degenerate faces.
 *  - genus = sum over components of (2 - chi_c - b_c) / 2 (b_c: boundary loops of the component),
 *    which is (2 C - chi) / 2 for closed meshes; -1 when undefined (non-manifold edges or vertices,
 *    or a non-orientable component).
 *  - watertight: at least one face, no boundary edge, no non-manifold edge, no inconsistently
 *    oriented edge.
 */
#pragma once

#include <pcl_simplex/eval/mesh.h>
#include <pcl_simplex/eval/self_intersection.h>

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

/** \brief Topological summary of a mesh. */
struct TopologyReport
{
  std::size_t vertices = 0;              ///< all vertices, referenced or not
  std::size_t referenced_vertices = 0;
  std::size_t unreferenced_vertices = 0;
  std::size_t faces = 0;                 ///< all triangles
  std::size_t degenerate_faces = 0;      ///< repeated or out-of-range index (ignored)
  std::size_t zero_area_faces = 0;       ///< distinct indices but zero area (kept)
  std::size_t duplicate_faces = 0;       ///< same vertex set as an earlier face
  std::size_t edges = 0;
  std::size_t components = 0;
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t non_manifold_vertices = 0;
  std::size_t inconsistent_edges = 0;
  bool orientable = true;                ///< every component can be oriented consistently
  long euler_characteristic = 0;
  long genus = -1;                       ///< -1 when undefined
  bool manifold = false;                 ///< no non-manifold edge or vertex
  bool watertight = false;
  bool self_intersections_computed = false;
  SelfIntersections self_intersections;
  double seconds = 0.0;
};

/** \brief Compute the topology report of mesh. */
TopologyReport
computeTopology(const Mesh& mesh, const TopologyOptions& options = TopologyOptions());

} // namespace eval
} // namespace pcl_simplex
