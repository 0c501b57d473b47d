/**
 * \file triangle_mesh.h
 * \brief A minimal indexed triangle mesh (the output of the dual conversions and the input of the
 * evaluation library), its combinatorial topology and its basic measures.
 *
 * Topology conventions (checkTriangleMesh()):
 *  - Faces with a repeated vertex index or an out-of-range index are "degenerate": counted, then
 *    ignored by everything else.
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

#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/types.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Indexed triangle mesh; triangles are counter-clockwise seen from outside. */
struct TriangleMesh
{
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/** \brief True when triangle t has an out-of-range or a repeated vertex index. */
inline bool isDegenerateTriangle(const std::array<std::uint32_t, 3>& t, std::size_t num_points)
{
  return t[0] >= num_points || t[1] >= num_points || t[2] >= num_points || t[0] == t[1] || t[1] == t[2] || t[2] == t[0];
}

/** \brief Combinatorial topology of a triangle mesh (see the file documentation). */
struct TriangleMeshTopology
{
  std::size_t vertices = 0;              ///< all vertices, referenced or not
  std::size_t referenced_vertices = 0;
  std::size_t unreferenced_vertices = 0; ///< vertices used by no non-degenerate face
  std::size_t faces = 0;                 ///< all triangles
  std::size_t degenerate_faces = 0;      ///< repeated or out-of-range index (ignored)
  std::size_t duplicate_faces = 0;       ///< same vertex set as an earlier face
  std::size_t edges = 0;
  std::size_t components = 0;
  std::size_t boundary_edges = 0;        ///< undirected edges used by exactly one face
  std::size_t boundary_loops = 0;
  std::size_t non_manifold_edges = 0;    ///< undirected edges used by more than two faces
  std::size_t non_manifold_vertices = 0; ///< vertices whose faces form more than one fan
  std::size_t inconsistent_edges = 0;    ///< edges used twice in the same direction
  bool orientable = true;                ///< every component can be oriented consistently
  long euler_characteristic = 0;
  long genus = -1;                       ///< -1 when undefined
  bool manifold = false;                 ///< no non-manifold edge or vertex
  bool watertight = false;
  /** \brief Closed, edge- and vertex-manifold, consistently oriented, no degenerate triangles. */
  bool isClosedManifold() const
  {
    return boundary_edges == 0 && non_manifold_edges == 0 && inconsistent_edges == 0 && degenerate_faces == 0 &&
           non_manifold_vertices == 0;
  }
};

/** \brief Per vertex of mesh: 1 when it lies on a boundary edge (an undirected edge of exactly one
  * non-degenerate triangle). */
std::vector<std::uint8_t> boundaryVertices(const TriangleMesh& mesh);

/** \brief Topology of mesh: components, boundary edges and loops, non-manifold and inconsistently
  *  oriented edges, non-manifold vertices, orientability, Euler characteristic and genus. */
TriangleMeshTopology checkTriangleMesh(const TriangleMesh& mesh);

/** \brief Signed volume by the divergence theorem (positive for outward-oriented closed meshes). */
double signedVolume(const TriangleMesh& mesh);

/** \brief Twice the area of triangle t (|(b - a) x (c - a)|). */
double doubleArea(const TriangleMesh& mesh, std::size_t t);

/** \brief Unit normal of triangle t by the right-hand rule, or (0, 0, 0) for a zero-area triangle. */
Vec3 faceNormal(const TriangleMesh& mesh, std::size_t t);

/** \brief Total area. */
double surfaceArea(const TriangleMesh& mesh);

/** \brief Ids of the triangles with a usable normal: not degenerate (isDegenerateTriangle()) and
  *  twice-area > 1e-12 x the largest twice-area of the mesh, in increasing order. */
std::vector<std::uint32_t> nonDegenerateTriangles(const TriangleMesh& mesh);

/** \brief Bounds of the vertices referenced by at least one triangle (unreferenced vertices do
  *  not count). */
Bounds boundingBox(const TriangleMesh& mesh);

/** \brief Check that every triangle index is < points.size() and every coordinate is finite. */
bool isValidMesh(const TriangleMesh& mesh);

/** \brief Merge vertices with identical coordinates and remap the triangles.
  *
  * Unreferenced vertices are kept (merged among themselves too). Triangles are not removed.
  * \return the number of vertices removed. */
std::size_t weldDuplicateVertices(TriangleMesh& mesh);

} // namespace pcl_simplex
