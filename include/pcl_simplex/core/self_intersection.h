/**
 * \file self_intersection.h
 * \brief Count pairs of self-intersecting triangles of a mesh through a BVH (no O(n^2) scan).
 *
 * Rule for pairs that share vertices (by index; weld duplicate positions first, weldDuplicateVertices() in triangle_mesh.h):
 *  - 3 shared vertices (duplicate face): intersecting (the faces coincide).
 *  - 2 shared vertices u, v (an edge): intersecting only when the two triangles are folded onto
 *    each other, i.e. the opposite vertex of one lies within eps of the other's plane on the same
 *    side of line uv as the other's opposite vertex (they then overlap in area). Otherwise two
 *    triangles can only meet along uv, which is allowed.
 *  - 1 shared vertex v: intersecting iff the edge opposite v in one triangle meets the other
 *    triangle (the intersection of the two convex sets is then more than {v}; this is exact, since
 *    a common point x != v implies that the shorter of the two rays v->x leaves its triangle
 *    through the opposite edge inside the other triangle).
 *  - no shared vertex: trianglesIntersect() (touching counts).
 * Triangles with a repeated vertex index or twice-area <= 1e-12 x the largest are skipped.
 * eps = relative_tolerance x bounding-box diagonal of the mesh.
 */
#pragma once

#include <pcl_simplex/core/triangle_mesh.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace pcl_simplex {

/** \brief Outcome of countSelfIntersections(). */
struct SelfIntersections
{
  std::size_t pairs = 0;     ///< intersecting triangle pairs, each counted once
  /** \brief pairs split by the number of vertex indices the two triangles share (0: disjoint
   * index sets, as counted by tools that skip adjacent pairs; 3: duplicate faces). */
  std::array<std::size_t, 4> pairs_by_shared_vertices{{0, 0, 0, 0}};
  std::size_t triangles = 0; ///< triangles involved in at least one pair
  std::size_t skipped_degenerate = 0; ///< triangles left out (repeated index or zero area)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> examples; ///< the first pairs (i < j)
  std::vector<std::uint8_t> involved; ///< per triangle: 1 when it belongs to an intersecting pair
};

/** \brief True if triangles i and j of mesh intersect by the rule above (absolute eps). */
bool
meshTrianglesIntersect(const TriangleMesh& mesh, std::uint32_t i, std::uint32_t j, double eps);

/** \brief Count self-intersecting triangle pairs.
 * \param[in] relative_tolerance eps as a fraction of the mesh bounding-box diagonal
 * \param[in] max_examples how many pairs to list in SelfIntersections::examples (lowest i first)
 * \param[in] threads OpenMP threads, 0 = OpenMP default */
SelfIntersections
countSelfIntersections(const TriangleMesh& mesh, double relative_tolerance = 1e-9, int threads = 0,
                       std::size_t max_examples = 10);

/** \brief The pairs of countSelfIntersections() with at least one triangle flagged in candidates:
 * for a mesh in which only the candidates moved since a search that found pairs only among them,
 * this is every pair. Costs a BVH over the candidates and one query per triangle.
 * \param[in] candidates one flag per triangle of mesh
 * \throw InvalidInputError when candidates has the wrong size */
SelfIntersections
countSelfIntersectionsTouching(const TriangleMesh& mesh, const std::vector<std::uint8_t>& candidates,
                               double relative_tolerance = 1e-9, int threads = 0, std::size_t max_examples = 10);

} // namespace pcl_simplex
