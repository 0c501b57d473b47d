/**
 * \file border_points.h
 * \brief The border of the data: points at the edge of a scanned surface.
 *
 * Where a scan ends, a point's neighbours all lie on one side of it: the centroid of its k nearest
 * neighbours is displaced from it by a large fraction of their mean distance. At a straight border
 * the neighbours fill a half disc, whose centroid is 4 / (3 pi) of its radius from the centre, 0.64
 * of the mean neighbour distance; inside a random sample the displacement is that of k random
 * points, about 1 / sqrt(k) of it (0.18 for k = 32) with a tail, and the curvature adds only about
 * r^2 / (4 R) over a neighbourhood of radius r on a surface of curvature radius R. The defaults
 * k = 32 and 0.5 keep the tail out: on a uniform random sample of a capped sphere, 98 % of the points
 * within one spacing of the rim are border points and 0.1 % of the others.
 * End contours (the borders of the holes the fit cuts where there is no data) are attracted to
 * these points.
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief findBorderPoints()'s defaults: 32 neighbours, a centroid shifted by half their mean distance. */
constexpr int kBorderNeighbors = 32;
constexpr double kBorderRatio = 0.5;

/** \brief Per point: 1 when it lies on the border of the data (see the file documentation).
  * \param[in] k neighbours, 4 to 64 \param[in] ratio centroid displacement over mean neighbour distance, (0, 1)
  * \throw InvalidInputError on a non-finite point or a parameter out of range */
std::vector<std::uint8_t> findBorderPoints(const std::vector<Vec3>& points, int k = kBorderNeighbors, double ratio = kBorderRatio,
                                           int threads = 0);

} // namespace pcl_simplex
