/**
 * \file geometry.h
 * \brief Derived geometry of a 2-simplex mesh: simplex angle, mean curvature, metric parameters.
 *
 * Per vertex P with neighbours (P1, P2, P3) in CCW order (see simplex-math.md and Delingette 1994):
 *  - n = (P2 - P1) x (P3 - P1) / |...|, the neighbour-plane normal (outward by the orientation);
 *  - C, r: circumcircle of P1 P2 P3; h = (P - P1) . n; foot F = P - h n; d = |F - C|;
 *  - eps: barycentric coordinates of F in P1 P2 P3 (sum 1);
 *  - phi in (-pi, pi]: phi = atan2(2 r h, r^2 - d^2 - h^2). This is the paper's definition
 *    (sin phi = (r / R) sign(h), cos phi = -(t / R) sign(h) with O = C + t n the circumsphere
 *    centre) with R eliminated, so it has no singularity: |phi| > pi/2 exactly when P is on the
 *    big cap of the circumsphere;
 *  - H = sin(phi) / r = 2 h / sqrt((2 r h)^2 + (r^2 - d^2 - h^2)^2) = sign(h) / R, signed: positive
 *    on a sphere with outward orientation;
 *  - R = sqrt((2 r h)^2 + (r^2 - d^2 - h^2)^2) / (2 |h|), the circumsphere radius;
 *  - P = sum_j eps_j P_j + L(r, d, phi) n reproduces P (see lFunction()).
 *
 * Degenerate configurations give finite values and a flag (never NaN):
 *  - kDegenerateNeighbors (collinear neighbours, zero-length edges or non-finite input): n = 0, r = 0, d = 0,
 *    eps = 1/3, h = 0, phi = 0, H = 0, R = 0;
 *  - kPlanar (P in the neighbour plane, |h| <= 1e-12 * scale): phi = 0, H = 0, and R = 0 standing for
 *    an infinite circumsphere (the paper: "phi is null when P and its neighbours are coplanar");
 *  - kFootOutside (d > r): reported; two heights then share the same phi, and lFunction() takes
 *    the one asked for (isNearRoot() tells which one a vertex is on).
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <array>
#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Flags describing degenerate vertex configurations. */
enum GeometryFlag : std::uint8_t
{
  kGeometryOk = 0,
  kDegenerateNeighbors = 1, ///< neighbours collinear or coincident: no plane
  kPlanar = 2,              ///< vertex in its neighbour plane: phi = 0, infinite circumsphere
  kFootOutside = 4,         ///< foot point outside the circumcircle (d > r)
};

/** \brief Geometry of a single vertex (immediate form, for tests and tools). */
struct VertexGeometry
{
  Vec3 normal{0, 0, 0};        ///< neighbour-plane unit normal
  Vec3 circle_center{0, 0, 0}; ///< circumcircle centre C
  double circle_radius = 0;    ///< r
  double sphere_radius = 0;    ///< R (0 when planar or degenerate: infinite / undefined)
  double height = 0;           ///< h = (P - P1) . n
  double foot_distance = 0;    ///< d = |F - C|
  double phi = 0;              ///< simplex angle in (-pi, pi]
  double mean_curvature = 0;   ///< H = sin(phi) / r (signed)
  std::array<double, 3> eps{{1.0 / 3, 1.0 / 3, 1.0 / 3}}; ///< metric parameters
  std::uint8_t flags = kGeometryOk;
};

/** \brief Geometry of the vertex p with neighbours p1, p2, p3 in CCW order. */
VertexGeometry computeVertexGeometry(const Vec3& p, const Vec3& p1, const Vec3& p2, const Vec3& p3);

/** \brief Circumcircle centre and radius of a triangle; false (and r = 0, C = centroid) if degenerate. */
bool circumcircle(const Vec3& a, const Vec3& b, const Vec3& c, Vec3& center, double& radius);

/** \brief Height of a vertex above its neighbour plane given (r, d, phi): the L function.
  *
  * The heights h with simplex angle phi over a circle of radius r, foot at distance d from its
  * centre, are the roots of h^2 sin phi + 2 r h cos phi - q sin phi = 0, q = r^2 - d^2. With
  * s = sqrt(max(0, r^2 cos^2 phi + q sin^2 phi)), in forms free of cancellation:
  * \code
  *   far root   L+ = q sin phi / (s + r cos phi)   (cos phi >= 0)   =  (s - r cos phi) / sin phi   (cos phi < 0)
  *   near root  L- = q sin phi / (r cos phi - s)   (d > r and cos phi < 0 only)
  * \endcode
  * For d < r only L+ has the sign of sin phi (the two roots have product -q < 0), so it is the
  * height of every configuration; with d = 0, L = r tan(phi / 2). For d > r a vertex always has
  * cos phi < 0 (its foot is outside the circle), both roots have the sign of sin phi and their
  * product is d^2 - r^2: the vertex is on the near root when h^2 < d^2 - r^2 (isNearRoot()), and
  * near_root selects that root for every angle of the same cap (cos phi < 0); on the small cap
  * (cos phi >= 0) the root through 0 at phi = 0 is taken. A negative radicand (no height has this
  * angle over this foot) gives the double root. |L| is capped at 1e6 r near phi = pi (a vertex at the antipode).
  * Finite for any finite input; 0 when r == 0. */
double lFunction(double r, double d, double phi, bool near_root = false);

/** \brief True when height h over the circle (r, d) is the near root of lFunction() (d > r and
  *  h^2 < d^2 - r^2); the root to evaluate the reference height of that vertex on. */
inline bool
isNearRoot(double r, double d, double h)
{
  return d > r && h * h < d * d - r * r;
}

/** \brief Rebuild a vertex from its neighbours and its shape code (eps, phi): sum eps_j P_j + L n. */
Vec3 reconstructVertex(const Vec3& p1, const Vec3& p2, const Vec3& p3, const std::array<double, 3>& eps, double phi);

/** \brief Bulk per-vertex geometry in flat arrays (struct of arrays), indexed by vertex slot. */
struct SimplexGeometry
{
  std::vector<Vec3> normal;
  std::vector<Vec3> circle_center;
  std::vector<double> circle_radius;
  std::vector<double> sphere_radius;
  std::vector<double> height;
  std::vector<double> foot_distance;
  std::vector<double> phi;
  std::vector<double> mean_curvature;
  std::vector<std::array<double, 3>> eps;
  std::vector<std::uint8_t> flags;
  /** \brief Resize every array to n slots (no reallocation when the size does not change). */
  void resize(std::size_t n);
  /** \brief The geometry of one slot as a VertexGeometry. */
  VertexGeometry at(std::size_t v) const;
};

/** \brief Compute the geometry of every live vertex (parallel over vertices, OpenMP, `threads`
  *  threads, 0 = OpenMP's default). Derived data: recompute after any change of the mesh. */
void computeGeometry(const SimplexMesh& mesh, SimplexGeometry& geometry, int threads = 0);

/** \brief Geometry of vertex v of mesh (immediate). */
VertexGeometry vertexGeometry(const SimplexMesh& mesh, VertexId v);

/** \brief Area of face f: fan of triangles around the face centroid (faces are not planar). */
double faceArea(const SimplexMesh& mesh, FaceId f);

/** \brief Centroid of the vertices of f. */
Vec3 faceCentroid(const SimplexMesh& mesh, FaceId f);

/** \brief Unit normal of face f: the direction of the sum of cross(x_k - c, x_k+1 - c) over its
  * cycle, c = faceCentroid() (0 for a degenerate face). */
Vec3 faceNormal(const SimplexMesh& mesh, FaceId f);

/** \brief Mean edge length of the live mesh (0 when it has no vertex). */
double meanEdgeLength(const SimplexMesh& mesh);

/** \brief Total Gaussian curvature of face f: the signed area of the spherical polygon of its
  * vertices' normals (Van Oosterom-Strackee fan from their normalised mean). Positive on convex
  * (elliptic) regions, negative on saddles; sums to 4 pi over a closed genus-0 mesh. */
double faceGaussCurvature(const SimplexMesh& mesh, const SimplexGeometry& geometry, FaceId f);

/** \brief Signed volume enclosed by the surface faces (fan around face centroids, divergence
  * theorem); positive when the orientation is outward. Only meaningful for closed meshes. */
double signedVolume(const SimplexMesh& mesh);

} // namespace pcl_simplex
