/**
 * \file plane_start.h
 * \brief An open initial mesh for data that encloses no volume: a plane patch over the points.
 *
 * A single view (a range camera's frame, a one-sided scan) or a flat object has no inside: a
 * sphere shrunk onto it folds its far half onto the seen side and crosses itself, and an envelope
 * cannot be built. The paper's plane primitive starts such data from an open patch instead: here
 * the plane of the points' principal axes, covering their extent in it (padded by 5 %), with
 * about the requested vertices; its border is a contour from the start.
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <vector>

namespace pcl_simplex {

/** \brief Shape of a point set from its principal axes: extents along them, sorted decreasing. */
struct PrincipalExtent
{
  Vec3 centre{0, 0, 0};
  Vec3 axis[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; ///< unit, decreasing variance
  double extent[3] = {0, 0, 0};                      ///< max - min of the points along each axis
};

/** \brief Principal axes and extents of points. \throw InvalidInputError when empty or not finite. */
PrincipalExtent principalExtent(const std::vector<Vec3>& points);

/** \brief The plane patch over points (see the file documentation), about `vertices` vertices,
  *  its normal the smallest axis oriented toward the origin (the sensor of camera-frame clouds).
  * \throw InvalidInputError when the points are collinear (no plane) */
SimplexMesh planeOverPoints(const std::vector<Vec3>& points, int vertices);

} // namespace pcl_simplex
