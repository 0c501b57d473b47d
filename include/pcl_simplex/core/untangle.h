/**
 * \file untangle.h
 * \brief Removing self-intersections after a fit.
 *
 * Where a closed mesh is pulled into a gap narrower than its faces (between parts that nearly touch),
 * opposite sheets can meet and cross; the result is a small crumpled patch of a few faces.
 * untangle() finds the crossing triangles of the output triangulation (TriangulationMode::FaceFan),
 * releases the simplex vertices of their faces and a few rings around them, and flattens that
 * patch by umbrella smoothing (each released vertex moves halfway to the centroid of its three
 * neighbours, Jacobi iterations) while every other vertex stays where the fit put it. It repeats
 * with one more ring per pass until no triangle crosses another or the passes run out.
 * With FacePoints::TangentPlanes it first gives the faces of crossing triangles the point on the
 * smooth surface instead (kOnSurfaceFacesProperty), a few rounds while that removes crossings: at
 * a crease the tangent planes' points of neighbouring faces can cross with no vertex out of place.
 * Connectivity never changes.
 *
 * The search for crossing triangles sits behind IntersectionFinder; the core's BVH-based one is
 * BvhIntersectionFinder (bvh_intersection_finder.h), which reconstructSurface() uses by default.
 */
#pragma once

#include <optional>

#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangle_mesh.h>
#include <pcl_simplex/core/triangulation.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Finds the triangles of a mesh that cross other triangles of it. */
class IntersectionFinder
{
public:
  virtual ~IntersectionFinder() = default;
  /** \brief Per triangle of mesh: 1 when it intersects another triangle (triangles meeting only along
    *  a shared edge or at a shared vertex do not count). */
  virtual std::vector<std::uint8_t> intersectingTriangles(const TriangleMesh& mesh) const = 0;
  /** \brief The same flags when every crossing pair of mesh has a triangle among candidates (one
    *  flag per triangle): after a search whose crossings were all among triangles that have moved
    *  since. A finder may then test only pairs that touch a candidate; this default searches all. */
  virtual std::vector<std::uint8_t> intersectingTriangles(const TriangleMesh& mesh,
                                                          const std::vector<std::uint8_t>& candidates) const
  {
    (void)candidates;
    return intersectingTriangles(mesh);
  }
};

/** \brief Parameters of untangle(). */
struct UntangleParams
{
  int passes = 24;      ///< largest number of detect-and-smooth passes, [0, 100]
  int iterations = 30;  ///< smoothing iterations per pass, [1, 100000]
  int rings = 2;        ///< rings around the crossing faces released in the first pass (+1 per pass), [0, 32]
  /** For a sheet fitted along a view's rays (DeformationParams::along_rays): the smoothing moves
    * vertices along the rays from this point only, and the crossings are those of the triangles
    * with FacePoints::Centroid, which the output then uses. */
  std::optional<Vec3> ray_origin;
  /** The face points of the triangles whose crossings are removed (the output's,
    * ReconstructionResult::facePoints()); FacePoints::Centroid whenever ray_origin is set. */
  FacePoints face_points = FacePoints::OnSurface;
};

/** \brief What untangle() did. */
struct UntangleReport
{
  std::size_t initial_triangles = 0; ///< crossing triangles before the first pass
  std::size_t final_triangles = 0;   ///< crossing triangles after the last pass
  std::size_t on_surface_faces = 0;  ///< faces given the surface point (FacePoints::TangentPlanes)
  int passes = 0;                    ///< relaxation passes run
};

/** \brief Per live surface face: 1 when one of its FaceFan triangles is flagged. */
std::vector<std::uint8_t> facesOfTriangles(const SimplexMesh& mesh, const std::vector<std::uint8_t>& triangles);

/** \brief Smooth the mesh around its self-intersections (see the file documentation).
  * \param[in,out] mesh the fitted mesh (positions of released vertices change)
  * \param[in] finder the crossing-triangle search
  * \throw InvalidInputError on parameters out of range */
UntangleReport untangle(SimplexMesh& mesh, const IntersectionFinder& finder, const UntangleParams& params = {});

} // namespace pcl_simplex
