/**
 * \file builders.h
 * \brief Construction of simplex meshes: dual of a triangulation and the paper's four primitives.
 *
 * The dual of a triangle mesh has one simplex vertex per triangle and one simplex face per
 * triangle-mesh vertex (F_simplex = V_tri, V_simplex = F_tri). Neighbour k of the simplex vertex of
 * triangle (a, b, c) is the triangle across edge k, i.e. across (a,b), (b,c), (c,a): with
 * counter-clockwise triangles this is the counter-clockwise neighbour order, so orientation is
 * inherited, never guessed from normals. Face (slot k of triangle t) = triangle vertex t[(k+1)%3].
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangle_mesh.h>

#include <functional>

namespace pcl_simplex {

/** \brief Options of dualOfTriangles(). */
struct DualOptions
{
  /** \brief Accept open triangle meshes: every boundary loop becomes a boundary face (a hole). */
  bool allow_boundary = false;
  /** \brief Triangle-mesh vertices whose dual faces are holes (flagged boundary). */
  std::vector<std::uint32_t> hole_vertices;
  /** \brief Optional map applied to each new simplex vertex position (e.g. a projection onto the
    *  smooth surface the triangulation approximates). Default: triangle centroid. */
  std::function<Vec3(const Vec3&)> project;
};

/** \brief The simplex mesh dual to a consistently oriented, manifold triangle mesh.
  * \throw InvalidInputError naming the first offending element when the mesh has out-of-range or
  *        repeated indices, non-manifold edges or vertices, inconsistently oriented edges, or (unless
  *        allow_boundary) boundary edges. */
SimplexMesh dualOfTriangles(const TriangleMesh& triangles, const DualOptions& options = {});

/** \brief Unit icosahedron, outward-oriented. */
TriangleMesh icosahedronTriangles();
/** \brief Cube [-1,1]^3 split into 12 outward triangles. */
TriangleMesh cubeTriangles();
/** \brief Icosahedron with every face split into n^2 triangles, vertices on the unit sphere (20 n^2 triangles). */
TriangleMesh geodesicTriangles(int n);
/** \brief Torus with centre-line radius R and tube radius a, nu x nv quads split into triangles. */
TriangleMesh torusTriangles(double R, double a, int nu, int nv);

/** \brief Geodesic simplex sphere of 20 n^2 vertices lying on the sphere (n = 6: 720, n = 10: 2000).
  * \throw InvalidInputError when n < 1 or radius is not positive and finite. */
SimplexMesh geodesicSphere(int n, double radius = 1.0, const Vec3& center = {0.0, 0.0, 0.0});

/** \brief Open cylinder (tube) of the given radius and height along z, centred at the origin, with
  * two boundary faces at its ends; vertices lie on the cylinder. around >= 3, rings >= 1. */
SimplexMesh cylinder(double radius, double height, int around, int rings);

/** \brief Closed torus (genus 1) around the z axis; vertices lie on the torus. nu, nv >= 3. */
SimplexMesh torus(double R, double a, int nu, int nv);

/** \brief Open planar patch in z = 0, about width x height, from an nx x ny triangle grid, with one
  * boundary face; all vertices coplanar. nx, ny >= 1. */
SimplexMesh planePatch(double width, double height, int nx, int ny);

/** \brief Add the components of other to target (models from parts keep their meshes in one).
  * Other's vertices and faces get new ids in target and take target's property defaults.
  * \return the new id of each vertex slot of other (kInvalidIndex for dead slots). */
std::vector<std::uint32_t> appendMesh(SimplexMesh& target, const SimplexMesh& other);

} // namespace pcl_simplex
