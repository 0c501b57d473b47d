/**
 * \file end_contours.h
 * \brief End contours (Delingette 1994, §4.3): the mesh is opened where there is no data.
 *
 * A closed model spans the parts of the object no scan saw with a membrane that has no data to
 * follow. Zones of faces far from the data (facesAwayFromData()) are removed by real topology
 * operators, so the result has holes whose borders are contours of the mesh, which then deform to
 * the border of the data (the Deformer's contour forces, deformation.h):
 *  1. inside each connected zone, edges between two zone faces are removed (removeEdge()), which
 *     merges the zone's faces and removes its interior vertices; a zone merged into one face
 *     becomes a hole (openFace());
 *  2. a zone that cannot be merged into one face (removeEdge() refuses where it would pinch the
 *     surface) is cut along its borders (cut()), and the pieces made only of zone faces are deleted.
 * A zone that touches an existing hole, or whose cut is refused, stays closed (reported).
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
  std::size_t holes = 0;          ///< holes made
  std::size_t faces_removed = 0;  ///< surface faces the holes replace (zone faces at the start)
  std::size_t kept_closed = 0;    ///< zones left closed (see the file documentation)
};

/** \brief Open the zones (flags per face slot, 1 = zone face; boundary and dead faces ignored).
  *  Vertices and faces outside the zones keep their ids and properties. */
ZoneOpening openZones(SimplexMesh& mesh, const std::vector<std::uint8_t>& zone);

/** \brief Delete the component of f (all its vertices and faces). \return the faces removed. */
std::size_t removeComponent(SimplexMesh& mesh, FaceId f);

} // namespace pcl_simplex
