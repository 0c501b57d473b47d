/**
 * \file bounds.h
 * \brief Axis-aligned bounds of points.
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <vector>

namespace pcl_simplex {

/** \brief Axis-aligned bounds of a point set. */
struct Bounds
{
  Vec3 min{0, 0, 0}, max{0, 0, 0};
  double diagonal() const { return norm(max - min); }
  Vec3 center() const { return 0.5 * (min + max); }
};

/** \brief Bounds of points. \throw InvalidInputError when empty or not finite. */
Bounds computeBounds(const std::vector<Vec3>& points);

} // namespace pcl_simplex
