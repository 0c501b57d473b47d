/**
 * \file triangle_mesh.h
 * \brief A minimal indexed triangle mesh and its structural checks (for dual conversions).
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl_simplex {

/** \brief Indexed triangle mesh; triangles are counter-clockwise seen from outside. */
struct TriangleMesh
{
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/** \brief Edge-level structure of a triangle mesh. */
struct TriangleMeshCheck
{
  std::size_t boundary_edges = 0;      ///< undirected edges used by exactly one triangle
  std::size_t non_manifold_edges = 0;  ///< undirected edges used by more than two triangles
  std::size_t inconsistent_edges = 0;  ///< edges used twice in the same direction
  std::size_t degenerate_triangles = 0;///< triangles with a repeated or out-of-range index
  std::size_t non_manifold_vertices = 0;///< vertices whose triangles form more than one fan
  std::size_t unreferenced_vertices = 0;
  /** \brief Closed, edge- and vertex-manifold, consistently oriented, no degenerate triangles. */
  bool isClosedManifold() const
  {
    return boundary_edges == 0 && non_manifold_edges == 0 && inconsistent_edges == 0 && degenerate_triangles == 0 &&
           non_manifold_vertices == 0;
  }
};

/** \brief Count boundary, non-manifold and inconsistently oriented edges, and non-manifold vertices. */
TriangleMeshCheck checkTriangleMesh(const TriangleMesh& mesh);

/** \brief Signed volume by the divergence theorem (positive for outward-oriented closed meshes). */
double signedVolume(const TriangleMesh& mesh);

/** \brief Total area. */
double surfaceArea(const TriangleMesh& mesh);

} // namespace pcl_simplex
