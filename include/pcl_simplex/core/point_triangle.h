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

#include <pcl_simplex/core/types.h>

#include <cstdint>

namespace pcl_simplex {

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

/** \brief Closest point to p on segment (a, b); a point for a == b. */
inline Vec3
closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b)
{
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = 0.0;
  if (len2 > 0.0) {
    t = dot(p - a, ab) / len2;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  }
  return a + t * ab;
}

/** \brief Closest point to p on triangle (a, b, c).
 * \param[out] region optional feature on which the closest point lies
 * \return the closest point */
inline Vec3
closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                       TriangleRegion* region = nullptr)
{
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  auto set = [region](TriangleRegion r) {
    if (region)
      *region = r;
  };
  if (d1 <= 0.0 && d2 <= 0.0) {
    set(TriangleRegion::VertexA);
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) {
    set(TriangleRegion::VertexB);
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    set(TriangleRegion::EdgeAB);
    return a + v * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) {
    set(TriangleRegion::VertexC);
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    set(TriangleRegion::EdgeCA);
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    set(TriangleRegion::EdgeBC);
    return b + w * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Only reachable for a degenerate (collinear) triangle: closest point on its three edges.
    set(TriangleRegion::EdgeAB);
    Vec3 best = closestPointOnSegment(p, a, b);
    double best_d2 = squaredDistance(p, best);
    const Vec3 on_bc = closestPointOnSegment(p, b, c);
    const Vec3 on_ca = closestPointOnSegment(p, c, a);
    if (squaredDistance(p, on_bc) < best_d2) {
      best = on_bc;
      best_d2 = squaredDistance(p, on_bc);
      set(TriangleRegion::EdgeBC);
    }
    if (squaredDistance(p, on_ca) < best_d2) {
      best = on_ca;
      set(TriangleRegion::EdgeCA);
    }
    return best;
  }
  const double denom = 1.0 / sum;
  const double v = vb * denom;
  const double w = vc * denom;
  set(TriangleRegion::Face);
  return a + ab * v + ac * w;
}

/** \brief Squared Euclidean distance from p to triangle (a, b, c). */
inline double
squaredDistancePointTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  return squaredDistance(p, closestPointOnTriangle(p, a, b, c));
}

/** \brief Closest points between segments (p0, p1) and (q0, q1) (Ericson §5.1.9).
 * \return the squared distance between them */
double
squaredDistanceSegmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1,
                              Vec3* closest_p = nullptr, Vec3* closest_q = nullptr);

} // namespace pcl_simplex
