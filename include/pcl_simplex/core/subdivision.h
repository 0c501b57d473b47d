/**
 * \file subdivision.h
 * \brief Uniform refinement of a closed simplex mesh (4x the vertices), for coarse-to-fine fitting.
 *
 * The mesh is taken to its dual triangulation (corners at the face points, on the surface), every
 * triangle is split 1-to-4 at its edge midpoints, and the result is taken back to its dual. Each
 * old vertex becomes 4 vertices (the old vertex's triangle's 4 children) and each old edge adds a
 * face, so V' = 4 V, F' = F + E, and orientation and genus are preserved.
 *
 * Properties (property.h) are carried: each of the 4 children of a vertex takes its vertex
 * properties, each old face keeps its face properties, the new faces (one per old edge) and all
 * darts take the defaults.
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

namespace pcl_simplex {

/** \brief 1-to-4 refinement through the dual triangulation.
  * \throw InvalidInputError when the mesh has boundary faces (holes are not subdivided). */
SimplexMesh subdivide(const SimplexMesh& mesh);

} // namespace pcl_simplex
