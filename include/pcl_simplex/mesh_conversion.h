/**
 * \file mesh_conversion.h
 * \brief Conversion between pcl_simplex::SimplexMesh and pcl::PolygonMesh.
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangulation.h>

#include <pcl/PolygonMesh.h>

namespace pcl_simplex {

/** \brief Fill a PolygonMesh (PointXYZ vertices) from a simplex mesh.
  * \param[in] mesh the simplex mesh
  * \param[in] polygons true: the simplex faces as polygons over the mesh's own vertices;
  *            false: triangles (each face a fan around a point on the surface, TriangulationMode::FaceFan)
  * \param[out] output the polygon mesh (its header is kept)
  * \param[in] omit_faces optional per-face flags of faces to leave out (ReconstructionResult::omittedFaces());
  *            vertices used by omitted faces only are dropped
  * \param[in] face_points the fans' face points (ReconstructionResult::facePoints()) */
void toPolygonMesh(const SimplexMesh& mesh, bool polygons, pcl::PolygonMesh& output,
                   FaceProperty<std::uint8_t> omit_faces = {}, FacePoints face_points = FacePoints::OnSurface);

/** \brief Triangle mesh of a PolygonMesh (polygons fanned into triangles, NaN vertices rejected).
  * \throw InvalidInputError when the cloud has no x/y/z fields, a polygon index is out of range, or a
  *        vertex used by a polygon is not finite. */
TriangleMesh toTriangleMesh(const pcl::PolygonMesh& mesh);

/** \brief The simplex mesh dual to a closed, consistently oriented, manifold PolygonMesh.
  * \throw InvalidInputError (see dualOfTriangles) */
SimplexMesh simplexMeshFromPolygonMesh(const pcl::PolygonMesh& mesh);

} // namespace pcl_simplex
