/**
 * \file vec_math.h
 * \brief Private inline 3-vector helpers on std::array<double, 3> for the evaluation sources.
 */
#pragma once

#include <pcl_simplex/eval/mesh.h>

#include <cmath>

namespace pcl_simplex {
namespace eval {
namespace detail {

inline Point3
sub(const Point3& a, const Point3& b)
{
  return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
}

inline Point3
add(const Point3& a, const Point3& b)
{
  return {{a[0] + b[0], a[1] + b[1], a[2] + b[2]}};
}

inline Point3
scale(double s, const Point3& a)
{
  return {{s * a[0], s * a[1], s * a[2]}};
}

inline double
dot(const Point3& a, const Point3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline Point3
cross(const Point3& a, const Point3& b)
{
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

inline double
squaredNorm(const Point3& a)
{
  return dot(a, a);
}

inline double
norm(const Point3& a)
{
  return std::sqrt(dot(a, a));
}

inline double
squaredDistance(const Point3& a, const Point3& b)
{
  return squaredNorm(sub(a, b));
}

inline Point3
normalized(const Point3& a)
{
  const double n = norm(a);
  return n > 0.0 ? scale(1.0 / n, a) : Point3{{0.0, 0.0, 0.0}};
}

} // namespace detail
} // namespace eval
} // namespace pcl_simplex
