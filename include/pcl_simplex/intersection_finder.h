/**
 * \file intersection_finder.h
 * \brief The crossing-triangle search the adapter gives to the core's untangle().
 */
#pragma once

#include <pcl_simplex/core/untangle.h>

#include <memory>

namespace pcl_simplex {

/** \brief IntersectionFinder over a bounding-volume hierarchy of the triangles (the evaluation
  *  library's exact triangle-triangle test, eval::countSelfIntersections).
  * \param[in] threads OpenMP threads, 0 = default */
std::unique_ptr<IntersectionFinder> makeIntersectionFinder(int threads = 0);

} // namespace pcl_simplex
