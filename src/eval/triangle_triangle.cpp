#include <pcl_simplex/eval/point_triangle.h>
#include <pcl_simplex/eval/triangle_triangle.h>

#include "vec_math.h"

#include <cmath>

namespace pcl_simplex {
namespace eval {

namespace {

/** Signed distances of p and q to the plane of (a, b, c); false for a degenerate triangle. */
inline bool
planeDistances(const Point3& p, const Point3& q, const Point3& a, const Point3& b, const Point3& c,
               double& dp, double& dq)
{
  using namespace detail;
  const Point3 n = cross(sub(b, a), sub(c, a));
  const double len = norm(n);
  if (!(len > 0.0))
    return false;
  dp = dot(n, sub(p, a)) / len;
  dq = dot(n, sub(q, a)) / len;
  return true;
}

inline bool
nearTriangle(const Point3& x, const Point3& a, const Point3& b, const Point3& c, double eps2)
{
  return squaredDistancePointTriangle(x, a, b, c) <= eps2;
}

} // namespace

bool
segmentIntersectsTriangle(const Point3& p, const Point3& q, const Point3& a, const Point3& b,
                          const Point3& c, double eps)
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
  const Point3 x{{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])}};
  return nearTriangle(x, a, b, c, eps2);
}

bool
trianglesIntersect(const Point3& a0, const Point3& a1, const Point3& a2, const Point3& b0,
                   const Point3& b1, const Point3& b2, double eps)
{
  using namespace detail;
  // Quick rejection: all corners of one triangle strictly on one side of the other's plane.
  auto separated = [eps](const Point3& x0, const Point3& x1, const Point3& x2, const Point3& y0,
                         const Point3& y1, const Point3& y2) {
    const Point3 n = cross(sub(x1, x0), sub(x2, x0));
    const double len = norm(n);
    if (!(len > 0.0))
      return false;
    const double d0 = dot(n, sub(y0, x0)) / len;
    const double d1 = dot(n, sub(y1, x0)) / len;
    const double d2 = dot(n, sub(y2, x0)) / len;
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

} // namespace eval
} // namespace pcl_simplex
