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
 * The face point minimises beta sum_k |X - P_k|^2 + sum_k ((X - P_k) . n_k)^2 over the face's
 * vertices P_k with neighbour-plane normals n_k: near the vertices and their tangent planes
 * (simplex-math.md §3.7). With beta = 1 (FacePoints::OnSurface) it lies on the smooth surface
 * through the vertices rather than at the (inner) centroid. With a small beta
 * (FacePoints::TangentPlanes) it lies where the tangent planes meet, above a convex face by about as
 * much as the face's centroid lies below (on a sphere of radius R with vertices at angle t from the
 * face's axis, R t^2 / 2 either way): the surface point's fan lies under the surface, the planes'
 * fan over it. A fitted mesh's vertices sit slightly inside convex parts (the internal forces
 * against the data's), and there the planes' fans lie closest to the surface (README, How it works).
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangle_mesh.h>

#include <cstdint>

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
  /** Where the vertices' tangent planes meet (tangentPlanesPoint()), unless that turns a fan
    * triangle: for vertices attracted to single data points, whose normals follow the surface;
    * noisy vertices' planes scatter the point instead. */
  TangentPlanes,
  /** The mean of the face's vertices. A central projection maps a mean of points into the convex hull
    * of their images, so for a mesh that is a height field over a view whose faces have convex
    * images (a sheet fitted along the view's rays, SplitPlacement::Chord), the fans keep the images
    * disjoint and cannot cross; the surface point can leave a steep face's image. */
  Centroid
};

/** \brief Point representing face f on the surface (tangent-plane quadric, see file doc). */
Vec3 facePoint(const SimplexMesh& mesh, FaceId f);
/** \brief Where the tangent planes of face f's vertices meet (the file doc's point with beta =
  * kTangentPlanesVertexWeight), or facePoint(mesh, f) where that point is more than
  * kTangentPlanesMaxShift of the face's mean radius from it or turns one of the face's fan triangles
  * by more than acos(kTangentPlanesMinCos) (at a crease or across a fold the planes meet far off). */
Vec3 tangentPlanesPoint(const SimplexMesh& mesh, FaceId f);
/** \brief The point of face f that `where` asks for: facePoint(), tangentPlanesPoint() or faceCentroid();
  * with TangentPlanes, facePoint() for the faces flagged in on_surface (may be invalid). */
Vec3 facePoint(const SimplexMesh& mesh, FaceId f, FacePoints where, FaceProperty<std::uint8_t> on_surface = {});

/** The face property (std::uint8_t) of the faces that keep facePoint() under
  * FacePoints::TangentPlanes: untangle() sets it on faces whose fans crossed others with the
  * tangent planes' points; toTriangleMesh() honours it. */
inline constexpr const char* kOnSurfaceFacesProperty = "f:face_point_on_surface";

/** The weight beta of the vertices against their tangent planes in tangentPlanesPoint(): small, so
  * the planes decide where they meet in every direction they span; the vertices' mean holds the
  * point in the directions they do not (along a cylinder's axis, across a flat face). */
inline constexpr double kTangentPlanesVertexWeight = 0.01;
/** The largest shift of tangentPlanesPoint() from facePoint(), as a share of the face's mean
  * distance from its vertices to their centroid: a smooth face's shift is second order in its
  * size (R t^2 against R t), a crease's of the order of the face. */
inline constexpr double kTangentPlanesMaxShift = 0.25;
/** The least cosine between a fan triangle's normals with tangentPlanesPoint() and with facePoint(). */
inline constexpr double kTangentPlanesMinCos = 0.9;

/** \brief Triangulate mesh.
  * \param[in] mesh the simplex mesh
  * \param[in] mode FaceFan or Dual
  * \param[out] hole_vertices (Dual mode, optional) output vertices that stand for boundary faces
  * \param[in] omit_faces (FaceFan mode, optional) a face property of mesh, nonzero = leave the face out
  *            like a hole (e.g. ReconstructionResult::omittedFaces()); an invalid handle omits nothing
  * \param[in] face_points where the face points go (both modes; boundary faces in Dual mode: centroids;
  *            TangentPlanes: facePoint() for the faces flagged in kOnSurfaceFacesProperty)
  * \throw InvalidInputError when omit_faces is given in Dual mode */
TriangleMesh toTriangleMesh(const SimplexMesh& mesh, TriangulationMode mode = TriangulationMode::FaceFan,
                            std::vector<std::uint32_t>* hole_vertices = nullptr,
                            FaceProperty<std::uint8_t> omit_faces = {}, FacePoints face_points = FacePoints::OnSurface);

/** \brief True when face f is drawn: a live surface face not flagged in omit_faces (may be invalid). */
bool isOutputFace(const SimplexMesh& mesh, FaceId f, FaceProperty<std::uint8_t> omit_faces);

/** \brief Per vertex id: 1 when the vertex belongs to at least one output face (isOutputFace()). */
std::vector<std::uint8_t> outputVertices(const SimplexMesh& mesh, FaceProperty<std::uint8_t> omit_faces);

} // namespace pcl_simplex
