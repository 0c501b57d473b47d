/**
 * \file types.h
 * \brief Basic value types of the PCL-free core: Vec3 and typed index handles.
 *
 * Glossary (used throughout the core, after Delingette 1994):
 *  - phi:  simplex angle of a vertex, in (-pi, pi]
 *  - eps:  metric parameters (barycentric coordinates of the foot point, sum 1)
 *  - H:    signed discrete mean curvature, sin(phi) / r
 *  - dart: directed edge v -> neighbor(v, i), numbered 3 * v + i
 */
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace pcl_simplex {

/** \brief Index value marking "no element". */
constexpr std::uint32_t kInvalidIndex = std::numeric_limits<std::uint32_t>::max();

/** \brief pi, without relying on M_PI. */
constexpr double kPi = 3.14159265358979323846;

/** \brief A plain 3-vector of doubles (POD, no Eigen in the core headers). */
struct Vec3
{
  double x, y, z;
  /** \brief Coordinate k (0: x, 1: y, 2: z), for loops over the axes. */
  constexpr double& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
  constexpr const double& operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }
};

inline constexpr Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline constexpr Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
inline constexpr Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline constexpr Vec3 operator*(const Vec3& a, double s) { return {s * a.x, s * a.y, s * a.z}; }
inline constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }
inline Vec3& operator+=(Vec3& a, const Vec3& b) { a.x += b.x; a.y += b.y; a.z += b.z; return a; }
inline Vec3& operator-=(Vec3& a, const Vec3& b) { a.x -= b.x; a.y -= b.y; a.z -= b.z; return a; }
inline Vec3& operator*=(Vec3& a, double s) { a.x *= s; a.y *= s; a.z *= s; return a; }
inline constexpr bool operator==(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
inline constexpr bool operator!=(const Vec3& a, const Vec3& b) { return !(a == b); }

inline constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline constexpr Vec3 cross(const Vec3& a, const Vec3& b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline constexpr double squaredNorm(const Vec3& a) { return dot(a, a); }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline constexpr double squaredDistance(const Vec3& a, const Vec3& b) { return squaredNorm(a - b); }
/** \brief Component-wise minimum and maximum (std::min / std::max on each coordinate). */
inline constexpr Vec3 cwiseMin(const Vec3& a, const Vec3& b)
{
  return {b.x < a.x ? b.x : a.x, b.y < a.y ? b.y : a.y, b.z < a.z ? b.z : a.z};
}
inline constexpr Vec3 cwiseMax(const Vec3& a, const Vec3& b)
{
  return {a.x < b.x ? b.x : a.x, a.y < b.y ? b.y : a.y, a.z < b.z ? b.z : a.z};
}
inline bool isFinite(const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
/** \brief a / |a|, or the zero vector when |a| == 0. */
inline Vec3 normalized(const Vec3& a)
{
  const double n = norm(a);
  return n > 0.0 ? a / n : Vec3{0.0, 0.0, 0.0};
}

/** \brief A typed index handle: a plain uint32 without a mesh pointer. */
template <class Tag>
class Id
{
public:
  constexpr Id() = default;
  constexpr explicit Id(std::uint32_t i) : i_(i) {}
  /** \brief The raw index into the mesh's flat arrays. */
  constexpr std::uint32_t idx() const { return i_; }
  constexpr bool isValid() const { return i_ != kInvalidIndex; }
  friend constexpr bool operator==(Id a, Id b) { return a.i_ == b.i_; }
  friend constexpr bool operator!=(Id a, Id b) { return a.i_ != b.i_; }
  friend constexpr bool operator<(Id a, Id b) { return a.i_ < b.i_; }

private:
  std::uint32_t i_ = kInvalidIndex;
};

using VertexId = Id<struct VertexTag>;
using DartId = Id<struct DartTag>;
using FaceId = Id<struct FaceTag>;

} // namespace pcl_simplex
