/**
 * \file bounds.h
 * \brief Axis-aligned bounding boxes of point sets (PCL-free).
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <limits>
#include <vector>

namespace pcl_simplex {

/** \brief Axis-aligned bounds; a default-constructed box is empty (min = +inf, max = -inf). */
struct Bounds
{
  Vec3 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity()};

  /** \brief True when no point was added. */
  bool empty() const { return min.x > max.x; }
  /** \brief Length of the diagonal, 0 for an empty box. */
  double diagonal() const { return empty() ? 0.0 : norm(max - min); }
  /** \brief Centre of the box (meaningless for an empty box). */
  Vec3 center() const { return 0.5 * (min + max); }
  /** \brief Grow the box to contain p (a NaN coordinate leaves that axis unchanged). */
  void extend(const Vec3& p)
  {
    min = cwiseMin(min, p);
    max = cwiseMax(max, p);
  }
};

/** \brief Bounds of points; empty when there is none. */
Bounds boundingBox(const std::vector<Vec3>& points);

/** \brief Bounds of points. \throw InvalidInputError when empty or not finite. */
Bounds computeBounds(const std::vector<Vec3>& points);

} // namespace pcl_simplex
