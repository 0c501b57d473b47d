/**
 * \file outliers.h
 * \brief Isolated points: scattered outliers that would drag the mesh off the surface.
 *
 * A point sampled on a surface has its k nearest neighbours within a few spacings; an outlier
 * scattered through the volume around the object (a spurious return, a reflection) has them far
 * away. A point is isolated when the distance to its k-th nearest neighbour exceeds factor x the
 * median of that distance over all points (over 100,000 of them spread through larger clouds):
 * fewer than k other points lie within that limit, which a grid of cubes as wide counts. On surface samples this flags almost nothing (the
 * k-th neighbour distance varies by a factor of ~2 across a scan); uniform outliers in a box
 * around the data sit at tens of spacings from each other and are flagged up to about 10 % of
 * the points (beyond, their own density approaches the surface's).
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Throws InvalidInputError unless k is in [1, 64] and factor in (1, 1e6] (findIsolatedPoints()). */
void checkIsolatedPointParameters(int k, double factor);

/** \brief Flags (1 = isolated) of points whose k-th nearest neighbour lies farther than factor x
  *  the median k-th-neighbour distance.
  * \param[in] points the data (finite)
  * \param[in] k neighbours, 1 to 64
  * \param[in] factor > 1
  * \return all zeros when there are at most k points
  * \throw InvalidInputError on a non-finite point or a parameter out of range */
std::vector<std::uint8_t> findIsolatedPoints(const std::vector<Vec3>& points, int k = 8, double factor = 3.0,
                                             int threads = 0);

} // namespace pcl_simplex
