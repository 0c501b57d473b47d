#include <pcl_simplex/core/point_triangle.h>

#include <algorithm>

namespace pcl_simplex {

double
squaredDistanceSegmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1,
                              Vec3* closest_p, Vec3* closest_q)
{
  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 r = p0 - q0;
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
  const Vec3 cp = p0 + s * d1;
  const Vec3 cq = q0 + t * d2;
  if (closest_p)
    *closest_p = cp;
  if (closest_q)
    *closest_q = cq;
  return squaredDistance(cp, cq);
}

} // namespace pcl_simplex
