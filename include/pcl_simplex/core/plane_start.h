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

/** \brief How sheetOverPoints() laid the sheet out. */
enum class SheetView
{
  Sensor, ///< over the directions seen from the viewpoint (a single view: every ray meets the data once)
  Plane   ///< over the principal plane (the viewpoint sees the points from the side, or from among them)
};

/** \brief An open initial mesh draped over the points, for data that encloses no volume.
  *
  * A flat patch over a single view of a scene (a table, a mug, a wall behind) crosses the scene
  * wherever its depth changes, and the fit cannot undo those folds. A range image is a height field
  * over the sensor's directions, so the sheet is laid out there: a triangle-grid patch over the
  * gnomonic image plane of the viewpoint (the points' mean direction as optical axis), each vertex
  * moved along its ray to the median depth of the points in its cell's neighbourhood. Cells without
  * points take the mean depth of their vertex neighbours (repeated until every vertex has one), so
  * the sheet spans gaps and depth steps, which the fit's end contours later open. When the
  * viewpoint does not see the points within a cone of kMaxViewAngle half-angle (it lies among
  * them, e.g. a flat cloud through the origin), the sheet is the principal-plane patch of
  * planeOverPoints() with the same median heights along its normal. The sheet faces the viewpoint.
  * \param[out] view how it was laid out (optional)
  * \throw InvalidInputError when the points are collinear (no plane) */
SimplexMesh sheetOverPoints(const std::vector<Vec3>& points, int vertices, const Vec3& viewpoint,
                            SheetView* view = nullptr);

/** \brief Share of the points hidden behind others as viewpoint sees them: the points binned by
  *  direction over the sheet's image plane (cells of about 16 points), a point counts when it lies
  *  farther than its cell's nearest point by more than three cell widths at its depth. Near 0 for a
  *  single view (only the cells across its depth steps count), near one half for a closed object
  *  seen from outside; 1 when viewpoint does not see every point within kMaxViewAngle.
  * \throw InvalidInputError when the points are empty or not finite */
double occludedShare(const std::vector<Vec3>& points, const Vec3& viewpoint);

/** \brief Share of the points hidden behind others seen along their smallest principal axis from
  *  afar (occludedShare() from a viewpoint 1000 extents away on that axis: a view along parallel
  *  rays). Near 0 for a height field over the principal plane, steep walls included (a wall's
  *  points lie within a cell width of the next); near one half for a closed object, also one with
  *  a hole where no scan saw it (its far side lies behind its near side).
  * \throw InvalidInputError when the points are empty, not finite or collinear */
double layeredShare(const std::vector<Vec3>& points);

/** \brief Data that encloses no volume is taken for a single view from its viewpoint (fitted along
  *  the rays, ReconstructionResult::along_rays) when occludedShare() is below this: an open scan of
  *  a closed object (views merged around it, a hole where none saw it) hides its far side, about
  *  half of its points, from any one viewpoint outside it; a single view hides only the points
  *  across its depth steps. */
constexpr double kSingleViewOccludedShare = 0.2;

/** \brief Widest half-angle (radians) of the cone of view directions for which sheetOverPoints()
  *  lays the sheet over the sensor's directions: 75 degrees, beyond which the gnomonic image plane
  *  stretches a cell's footprint by more than 1 / cos^2 = 15 x. */
constexpr double kMaxViewAngle = 75.0 * 3.14159265358979323846 / 180.0;

} // namespace pcl_simplex
