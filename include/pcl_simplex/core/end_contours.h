/**
 * \file end_contours.h
 * \brief End contours (Delingette 1994, §4.3): the mesh is opened where there is no data.
 *
 * A closed model spans the parts of the object no scan saw with a membrane that has no data to
 * follow. Zones of faces far from the data (facesAwayFromData()) are removed by real topology
 * operators, so the result has holes whose borders are contours of the mesh, which then deform to
 * the border of the data (the Deformer's contour forces, deformation.h):
 *  1. each zone is cut off along its borders (cut()) and the piece made of zone faces deleted; where
 *     a border has a chord (a vertex whose third neighbour is on a border too, where the zone or
 *     its outside is one face thin), the zone takes in the faces around the chord's ends, which
 *     moves the border around them, and the cut is tried again (6 times);
 *  2. failing that, the zone's faces are merged by edge removals (removeEdge(), which refuses
 *     where it would pinch the surface) and, if one face is left, it becomes a hole (openFace()).
 * A zone next to an existing hole (a previous zone's, or the mesh's own) is joined to it. A zone
 * whose faces can neither be merged nor cut off stays closed (reported).
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief What openZones() did. */
struct ZoneOpening
{
  std::size_t zones = 0;          ///< connected zones given
  std::size_t holes = 0;          ///< holes made (a zone joined to an existing hole makes none)
  std::size_t faces_removed = 0;  ///< surface faces the holes replace (zone faces at the start)
  std::size_t kept_closed = 0;    ///< zones left closed (see the file documentation)
};

/** \brief The connected zones (surface faces sharing edges) of the flagged faces (flags per face
  *  slot; boundary and dead faces ignored), each as a list of face ids. */
std::vector<std::vector<FaceId>> faceZones(const SimplexMesh& mesh, const std::vector<std::uint8_t>& zone);

/** \brief Open the zones (flags per face slot, 1 = zone face; boundary and dead faces ignored).
  *  Vertices and faces outside the zones keep their ids and properties. */
ZoneOpening openZones(SimplexMesh& mesh, const std::vector<std::uint8_t>& zone);

/** \brief Delete the component of f (all its vertices and faces). \return the faces removed. */
std::size_t removeComponent(SimplexMesh& mesh, FaceId f);

} // namespace pcl_simplex
