/**
 * \file intersection_finder.h
 * \brief The crossing-triangle search the adapter gives to the core's untangle().
 */
#pragma once

#include <pcl_simplex/core/bvh_intersection_finder.h>

#include <memory>

namespace pcl_simplex {

/** \brief The core's BvhIntersectionFinder (core/bvh_intersection_finder.h) behind the
  *  IntersectionFinder interface.
  * \param[in] threads OpenMP threads, 0 = default */
inline std::unique_ptr<IntersectionFinder>
makeIntersectionFinder(int threads = 0)
{
  return std::make_unique<BvhIntersectionFinder>(threads);
}

} // namespace pcl_simplex
