#include <pcl_simplex/core/point_triangle.h>
#include <pcl_simplex/core/triangle_triangle.h>

#include <cmath>

namespace pcl_simplex {

namespace {

/** Signed distances of p and q to the plane of (a, b, c); false for a degenerate triangle. */
inline bool
planeDistances(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
               double& dp, double& dq)
{
  const Vec3 n = cross(b - a, c - a);
  const double len = norm(n);
  if (!(len > 0.0))
    return false;
  dp = dot(n, p - a) / len;
  dq = dot(n, q - a) / len;
  return true;
}

inline bool
nearTriangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c, double eps2)
{
  return squaredDistancePointTriangle(x, a, b, c) <= eps2;
}

} // namespace

bool
segmentIntersectsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                          const Vec3& c, double eps)
{
  const double eps2 = eps * eps;
  double dp = 0.0, dq = 0.0;
  if (!planeDistances(p, q, a, b, c, dp, dq)) {
    // Degenerate triangle: it is a segment (or point); test against its three edges.
    return squaredDistanceSegmentSegment(p, q, a, b) <= eps2 ||
           squaredDistanceSegmentSegment(p, q, b, c) <= eps2 ||
           squaredDistanceSegmentSegment(p, q, c, a) <= eps2;
  }
  const bool p_on = std::abs(dp) <= eps;
  const bool q_on = std::abs(dq) <= eps;
  if (p_on && q_on) {
    // Coplanar: an end point inside, or the segment touching an edge.
    return nearTriangle(p, a, b, c, eps2) || nearTriangle(q, a, b, c, eps2) ||
           squaredDistanceSegmentSegment(p, q, a, b) <= eps2 ||
           squaredDistanceSegmentSegment(p, q, b, c) <= eps2 ||
           squaredDistanceSegmentSegment(p, q, c, a) <= eps2;
  }
  if (p_on && nearTriangle(p, a, b, c, eps2))
    return true;
  if (q_on && nearTriangle(q, a, b, c, eps2))
    return true;
  if (!((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)))
    return false;
  const double t = dp / (dp - dq);
  const Vec3 x = p + t * (q - p);
  return nearTriangle(x, a, b, c, eps2);
}

bool
trianglesIntersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                   const Vec3& b1, const Vec3& b2, double eps)
{
  // Quick rejection: all corners of one triangle strictly on one side of the other's plane.
  auto separated = [eps](const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& y0,
                         const Vec3& y1, const Vec3& y2) {
    const Vec3 n = cross(x1 - x0, x2 - x0);
    const double len = norm(n);
    if (!(len > 0.0))
      return false;
    const double d0 = dot(n, y0 - x0) / len;
    const double d1 = dot(n, y1 - x0) / len;
    const double d2 = dot(n, y2 - x0) / len;
    return (d0 > eps && d1 > eps && d2 > eps) || (d0 < -eps && d1 < -eps && d2 < -eps);
  };
  if (separated(a0, a1, a2, b0, b1, b2) || separated(b0, b1, b2, a0, a1, a2))
    return false;
  return segmentIntersectsTriangle(a0, a1, b0, b1, b2, eps) ||
         segmentIntersectsTriangle(a1, a2, b0, b1, b2, eps) ||
         segmentIntersectsTriangle(a2, a0, b0, b1, b2, eps) ||
         segmentIntersectsTriangle(b0, b1, a0, a1, a2, eps) ||
         segmentIntersectsTriangle(b1, b2, a0, a1, a2, eps) ||
         segmentIntersectsTriangle(b2, b0, a0, a1, a2, eps);
}

} // namespace pcl_simplex
