/**
 * \file missing_data.h
 * \brief Where the data is missing: the point spacing and the faces with no data nearby.
 *
 * A closed model spans the parts of the object no scan saw (the underside of a scanned statue,
 * the holes between views) with a membrane that has no data to follow. Delingette (1994, §6)
 * ends the mesh there with end contours; pcl_simplex leaves such faces out of the output: a face
 * is "away from the data" when no data point lies within a given distance of its face point
 * (facePoint(), the point that represents the face on the surface).
 *
 * Leaving out whole faces of a trivalent mesh never pinches a vertex: two faces around a vertex
 * always share an edge, so the remaining surface is a manifold with boundary.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangulation.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief medianPointSpacing()'s default: the nearest neighbours of 4,000 sampled points. */
constexpr std::size_t kSpacingSamples = 4000;

/** \brief Median distance from a data point to its nearest other data point, over a deterministic
  *  sample of at most max_samples points (every k-th point).
  * \return 0 when fewer than 2 points are given or all sampled points coincide with others
  * \throw InvalidInputError when a point is not finite */
double medianPointSpacing(const std::vector<Vec3>& points, std::size_t max_samples = kSpacingSamples);

/** \brief Flags (indexed by face id, size faceCapacity()) of the live surface faces whose face
  *  point has no data point within max(max_distance, twice the face's sagitta), in connected
  *  regions (faces sharing edges) of at least min_region faces, or in smaller regions that hold a
  *  face with no data within void_distance / max_distance times that reach. Boundary and dead faces
  *  are never flagged. The sagitta r^2 |H| / 2 (r the mean distance from the face point to the
  *  face's vertices, H their mean curvature) counts because the face point of a coarse face lying
  *  on curved data is off it by that much; a flat membrane spanning a gap has none.
  *
  *  The region size separates missing data from sampling voids: even an unstructured (Poisson)
  *  sample leaves a few isolated empty spots larger than 3 x its median spacing, one face wide,
  *  while an unseen part of the object spans many faces. A hole in the data smaller than
  *  min_region faces is still missing data when it is much wider than any sampling void: in a
  *  Poisson sample of median spacing s, the chance that a given spot has no point within k s is
  *  2^(-k^2) (k = 3: 1/512, k = 5: 3e-8).
  * \param[in] void_distance 0 (off) or a distance above max_distance (typically 5 median spacings)
  * \param[in] face_points the point that stands for each face: the output's (toTriangleMesh())
  * \throw InvalidInputError when max_distance is not positive and finite, or void_distance is
  *  negative or NaN */
std::vector<std::uint8_t> facesAwayFromData(const SimplexMesh& mesh, const ClosestPointQuery& data,
                                            double max_distance, std::size_t min_region = 3,
                                            double void_distance = 0.0,
                                            FacePoints face_points = FacePoints::OnSurface);

} // namespace pcl_simplex
