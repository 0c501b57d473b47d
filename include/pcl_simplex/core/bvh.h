/**
 * \file bvh.h
 * \brief Bounding-volume hierarchy over the triangles of a TriangleMesh: exact closest-point queries
 * (branch and bound on box distance) and box-overlap queries.
 */
#pragma once

#include <pcl_simplex/core/triangle_mesh.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace pcl_simplex {

/** \brief Result of TriangleBvh::closestPoint. triangle is kNoTriangle when nothing was found
 * within the bound. */
struct ClosestPointResult
{
  static constexpr std::uint32_t kNoTriangle = std::numeric_limits<std::uint32_t>::max();

  double squared_distance = std::numeric_limits<double>::infinity();
  Vec3 point{0.0, 0.0, 0.0};
  std::uint32_t triangle = kNoTriangle; ///< index into TriangleMesh::triangles
};

/** \brief Static axis-aligned BVH over mesh triangles, built with a binned surface-area heuristic.
 *
 * The tree keeps its own copy of the triangle corners (in leaf order), so the mesh may be
 * destroyed after build(). Queries are const and thread-safe and do not allocate.
 */
class TriangleBvh
{
public:
  /** \brief Build over all triangles of mesh. */
  void
  build(const TriangleMesh& mesh);

  /** \brief Build over the listed triangles only; results report the original triangle ids. */
  void
  build(const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangle_ids);

  /** \brief Number of triangles in the tree. */
  std::size_t
  size() const
  {
    return ids_.size();
  }

  /** \brief True when the tree holds no triangle. */
  bool
  empty() const
  {
    return ids_.empty();
  }

  /** \brief Exact closest point on the indexed triangles to p.
   * \param[in] p query point
   * \param[in] max_squared_distance only triangles strictly closer than this are reported
   * \param[in] hint a triangle id believed to be close (e.g. the previous query's answer); it only
   * tightens the initial bound and never changes the result. Ignored if not in the tree.
   */
  ClosestPointResult
  closestPoint(const Vec3& p,
               double max_squared_distance = std::numeric_limits<double>::infinity(),
               std::uint32_t hint = ClosestPointResult::kNoTriangle) const;

  /** \brief Append to out the ids of the triangles whose bounding box overlaps [lo, hi]
   * (closed intervals). out is not cleared. */
  void
  overlappingTriangles(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const;

  /** \brief Depth of the tree (1 for a single leaf, 0 when empty). */
  int
  depth() const;

private:
  struct Node
  {
    double lo[3];
    double hi[3];
    std::uint32_t first; ///< leaf: first triangle slot; inner: index of the left child
    std::uint32_t count; ///< leaf: number of triangles; inner: 0 (right child is first + 1)
  };

  void
  buildNodes(const TriangleMesh& mesh, std::vector<std::uint32_t> ids);

  std::vector<Node> nodes_;
  std::vector<double> corners_;        ///< 9 doubles per slot: a, b, c in leaf order
  std::vector<std::uint32_t> ids_;     ///< original triangle id per slot
  std::vector<std::uint32_t> slot_of_; ///< slot per original triangle id (or kNoTriangle)
};

} // namespace pcl_simplex
