/**
 * \file triangulation.h
 * \brief Conversion of a simplex mesh to a triangle mesh.
 *
 * Two modes:
 *  - FaceFan: the mesh's own vertices plus one point per surface face, each face a fan of triangles
 *    around its point. Output vertex k < V is the k-th live simplex vertex (in index order).
 *    Boundary faces are left open. A closed simplex mesh gives a closed, consistently oriented,
 *    edge-manifold triangle mesh. Faces can also be omitted on request (facesAwayFromData());
 *    the vertices of omitted faces only are dropped, the others keep their order.
 *  - Dual: one triangle per simplex vertex, with corners at the face points of its three faces;
 *    output vertex k is the k-th live face (boundary faces included, listed in hole_vertices), so
 *    dualOfTriangles(toTriangleMesh(m, Dual), {.hole_vertices}) rebuilds m's connectivity.
 *
 * The face point minimises sum_k |X - P_k|^2 + sum_k ((X - P_k) . n_k)^2 over the face's vertices
 * P_k with neighbour-plane normals n_k: near the vertices and their tangent planes, hence on the
 * smooth surface rather than at the (inner) centroid (simplex-math.md §3.7).
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangle_mesh.h>

namespace pcl_simplex {

/** \brief Triangulation mode of toTriangleMesh(). */
enum class TriangulationMode
{
  FaceFan, ///< mesh vertices + a point per face, each face a fan of triangles
  Dual     ///< one triangle per simplex vertex (the dual triangulation)
};

/** \brief Where toTriangleMesh() puts the point of each face. */
enum class FacePoints
{
  OnSurface, ///< facePoint(): near the smooth surface through the face's vertices
  /** The mean of the face's vertices. A central projection maps a mean of points into the convex hull
    * of their images, so for a mesh that is a height field over a view whose faces have convex
    * images (a sheet fitted along the view's rays, SplitPlacement::Chord), the fans keep the images
    * disjoint and cannot cross; the surface point can leave a steep face's image. */
  Centroid
};

/** \brief Point representing face f on the surface (tangent-plane quadric, see file doc). */
Vec3 facePoint(const SimplexMesh& mesh, FaceId f);
/** \brief The point of face f that `where` asks for: facePoint() or faceCentroid(). */
Vec3 facePoint(const SimplexMesh& mesh, FaceId f, FacePoints where);

/** \brief Triangulate mesh.
  * \param[in] mesh the simplex mesh
  * \param[in] mode FaceFan or Dual
  * \param[out] hole_vertices (Dual mode, optional) output vertices that stand for boundary faces
  * \param[in] omit_faces (FaceFan mode, optional) a face property of mesh, nonzero = leave the face out
  *            like a hole (e.g. ReconstructionResult::omittedFaces()); an invalid handle omits nothing
  * \param[in] face_points where the face points go (both modes; boundary faces in Dual mode: centroids)
  * \throw InvalidInputError when omit_faces is given in Dual mode */
TriangleMesh toTriangleMesh(const SimplexMesh& mesh, TriangulationMode mode = TriangulationMode::FaceFan,
                            std::vector<std::uint32_t>* hole_vertices = nullptr,
                            FaceProperty<std::uint8_t> omit_faces = {}, FacePoints face_points = FacePoints::OnSurface);

/** \brief True when face f is drawn: a live surface face not flagged in omit_faces (may be invalid). */
bool isOutputFace(const SimplexMesh& mesh, FaceId f, FaceProperty<std::uint8_t> omit_faces);

/** \brief Per vertex id: 1 when the vertex belongs to at least one output face (isOutputFace()). */
std::vector<std::uint8_t> outputVertices(const SimplexMesh& mesh, FaceProperty<std::uint8_t> omit_faces);

} // namespace pcl_simplex
