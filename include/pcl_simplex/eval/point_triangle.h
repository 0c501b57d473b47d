/**
 * \file point_triangle.h
 * \brief Exact closest point on a triangle and point-to-triangle distance.
 *
 * Region-based method of Ericson, "Real-Time Collision Detection" (2005), §5.1.5: the query is
 * classified against the Voronoi regions of the three vertices, three edges and the face, and
 * projected onto the feature of its region. Degenerate (zero-area) triangles fall into the vertex
 * or edge regions and give the closest point on the degenerate segment or point.
 */
#pragma once

#include <pcl_simplex/eval/mesh.h>

namespace pcl_simplex {
namespace eval {

/** \brief Which feature of the triangle the closest point lies on. */
enum class TriangleRegion : std::uint8_t
{
  VertexA,
  VertexB,
  VertexC,
  EdgeAB,
  EdgeBC,
  EdgeCA,
  Face
};

/** \brief Squared distance between two points. */
inline double
squaredDistance3(const Point3& p, const Point3& q)
{
  const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
  return dx * dx + dy * dy + dz * dz;
}

/** \brief Closest point to p on segment (a, b); a point for a == b. */
inline Point3
closestPointOnSegment(const Point3& p, const Point3& a, const Point3& b)
{
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = 0.0;
  if (len2 > 0.0) {
    t = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1] + (p[2] - a[2]) * ab[2]) / len2;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  }
  return {{a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]}};
}

/** \brief Closest point to p on triangle (a, b, c).
 * \param[out] region optional feature on which the closest point lies
 * \return the closest point */
inline Point3
closestPointOnTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c,
                       TriangleRegion* region = nullptr)
{
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double d1 = ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2];
  const double d2 = ac[0] * ap[0] + ac[1] * ap[1] + ac[2] * ap[2];
  auto set = [region](TriangleRegion r) {
    if (region)
      *region = r;
  };
  if (d1 <= 0.0 && d2 <= 0.0) {
    set(TriangleRegion::VertexA);
    return a;
  }
  const double bp[3] = {p[0] - b[0], p[1] - b[1], p[2] - b[2]};
  const double d3 = ab[0] * bp[0] + ab[1] * bp[1] + ab[2] * bp[2];
  const double d4 = ac[0] * bp[0] + ac[1] * bp[1] + ac[2] * bp[2];
  if (d3 >= 0.0 && d4 <= d3) {
    set(TriangleRegion::VertexB);
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    set(TriangleRegion::EdgeAB);
    return {{a[0] + v * ab[0], a[1] + v * ab[1], a[2] + v * ab[2]}};
  }
  const double cp[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  const double d5 = ab[0] * cp[0] + ab[1] * cp[1] + ab[2] * cp[2];
  const double d6 = ac[0] * cp[0] + ac[1] * cp[1] + ac[2] * cp[2];
  if (d6 >= 0.0 && d5 <= d6) {
    set(TriangleRegion::VertexC);
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    set(TriangleRegion::EdgeCA);
    return {{a[0] + w * ac[0], a[1] + w * ac[1], a[2] + w * ac[2]}};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    set(TriangleRegion::EdgeBC);
    return {{b[0] + w * (c[0] - b[0]), b[1] + w * (c[1] - b[1]), b[2] + w * (c[2] - b[2])}};
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Only reachable for a degenerate (collinear) triangle: closest point on its three edges.
    set(TriangleRegion::EdgeAB);
    Point3 best = closestPointOnSegment(p, a, b);
    double best_d2 = squaredDistance3(p, best);
    const Point3 on_bc = closestPointOnSegment(p, b, c);
    const Point3 on_ca = closestPointOnSegment(p, c, a);
    if (squaredDistance3(p, on_bc) < best_d2) {
      best = on_bc;
      best_d2 = squaredDistance3(p, on_bc);
      set(TriangleRegion::EdgeBC);
    }
    if (squaredDistance3(p, on_ca) < best_d2) {
      best = on_ca;
      set(TriangleRegion::EdgeCA);
    }
    return best;
  }
  const double denom = 1.0 / sum;
  const double v = vb * denom;
  const double w = vc * denom;
  set(TriangleRegion::Face);
  return {{a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w,
           a[2] + ab[2] * v + ac[2] * w}};
}

/** \brief Squared Euclidean distance from p to triangle (a, b, c). */
inline double
squaredDistancePointTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c)
{
  return squaredDistance3(p, closestPointOnTriangle(p, a, b, c));
}

/** \brief Closest points between segments (p0, p1) and (q0, q1) (Ericson §5.1.9).
 * \return the squared distance between them */
double
squaredDistanceSegmentSegment(const Point3& p0, const Point3& p1, const Point3& q0,
                              const Point3& q1, Point3* closest_p = nullptr,
                              Point3* closest_q = nullptr);

} // namespace eval
} // namespace pcl_simplex
