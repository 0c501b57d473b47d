/**
 * \file image_cut.h
 * \brief Where the image border cuts the imaged object: the faces of a closed model that span the cut.
 *
 * A CT or MR volume often ends inside the body (the CT head of the shared data is cut at both ends
 * of its 93 slices): the iso-surface ends at the border, and a closed model grown from an enclosing
 * sphere spans each cut with a membrane through the object's cross-section, on the object's side of
 * the iso-value. Such a face either lies on the border plane facing out of the image, or runs through
 * the object away from its surface; a face of the fitted surface does neither, nor does one spanning
 * a concavity outside the object. A model without them is closed except at the cuts, once the small
 * pieces of membrane left between openings are removed too (omitFragments()).
 */
#pragma once

#include <pcl_simplex/core/image_force.h>
#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/surface_distance_map.h>
#include <pcl_simplex/core/volume_image.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Flags (indexed by face id, size faceCapacity()) of the live surface faces whose face point is
  *  on the object's side of iso (the image sampled at the point clamped into the box: at or above iso,
  *  at or below it for Polarity::DarkerInside) and either
  *   - within `distance` of a face of the image's box (or beyond it), with the face's normal within
  *     45 degrees of that box face's outward normal, or
  *   - farther than `distance` from the surface (the nearest point of `surface`, the map of its iso points),
  *  in connected regions (faces sharing edges) of at least min_region faces: a cut through an object
  *  spans many faces, a few flagged faces on their own are a fold of the surface near the border.
  * \throw InvalidInputError for an empty image, a non-finite iso or a negative distance */
std::vector<std::uint8_t> facesAcrossImageCuts(const SimplexMesh& mesh, const VolumeImage& image, double iso,
                                               Polarity polarity, const SurfaceDistanceMap& surface, double distance,
                                               std::size_t min_region = 8);

/** \brief Flags, in omitted (indexed by face id, size faceCapacity()), the faces of every connected
  *  piece of unflagged surface faces (faces sharing an edge) with fewer than min_fraction of all of
  *  them: the fragments of membrane that openings cut off. \return the faces flagged here
  * \throw InvalidInputError for a size mismatch or min_fraction outside [0, 1] */
std::size_t omitFragments(const SimplexMesh& mesh, std::vector<std::uint8_t>& omitted, double min_fraction);

} // namespace pcl_simplex
