/**
 * \file bvh_intersection_finder.h
 * \brief The crossing-triangle search of untangle() over a bounding-volume hierarchy (PCL-free).
 */
#pragma once

#include <pcl_simplex/core/untangle.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief IntersectionFinder over a BVH of the triangles: countSelfIntersections()
  *  (self_intersection.h), with its exact triangle-triangle test and its rule for triangles that
  *  share vertices, run directly on the TriangleMesh. */
class BvhIntersectionFinder : public IntersectionFinder
{
public:
  /** \param[in] threads OpenMP threads, 0 = default
    * \param[in] relative_tolerance contact tolerance as a fraction of the mesh's bounding-box diagonal */
  explicit BvhIntersectionFinder(int threads = 0, double relative_tolerance = 1e-9)
    : threads_(threads), relative_tolerance_(relative_tolerance)
  {}

  std::vector<std::uint8_t> intersectingTriangles(const TriangleMesh& mesh) const override;
  /** \brief countSelfIntersectionsTouching(): a BVH over the candidates only. */
  std::vector<std::uint8_t> intersectingTriangles(const TriangleMesh& mesh,
                                                  const std::vector<std::uint8_t>& candidates) const override;

private:
  int threads_;
  double relative_tolerance_;
};

} // namespace pcl_simplex
