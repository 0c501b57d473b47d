#include <pcl_simplex/eval/point_triangle.h>

#include "vec_math.h"

#include <algorithm>

namespace pcl_simplex {
namespace eval {

double
squaredDistanceSegmentSegment(const Point3& p0, const Point3& p1, const Point3& q0,
                              const Point3& q1, Point3* closest_p, Point3* closest_q)
{
  using namespace detail;
  const Point3 d1 = sub(p1, p0);
  const Point3 d2 = sub(q1, q0);
  const Point3 r = sub(p0, q0);
  const double a = dot(d1, d1);
  const double e = dot(d2, d2);
  const double f = dot(d2, r);
  double s = 0.0, t = 0.0;
  if (a <= 0.0 && e <= 0.0) {
    s = t = 0.0;
  }
  else if (a <= 0.0) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
  }
  else {
    const double c = dot(d1, r);
    if (e <= 0.0) {
      t = 0.0;
      s = std::clamp(-c / a, 0.0, 1.0);
    }
    else {
      const double b = dot(d1, d2);
      const double denom = a * e - b * b;
      // Parallel segments (denom == 0): any s works, pick 0 and let the clamping below fix t.
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      }
      else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const Point3 cp = add(p0, scale(s, d1));
  const Point3 cq = add(q0, scale(t, d2));
  if (closest_p)
    *closest_p = cp;
  if (closest_q)
    *closest_q = cq;
  return squaredDistance(cp, cq);
}

} // namespace eval
} // namespace pcl_simplex
