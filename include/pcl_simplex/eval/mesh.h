/**
 * \file mesh.h
 * \brief Plain triangle mesh and point list used by the evaluation library (no PCL, no Eigen).
 */
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_simplex {
namespace eval {

/** \brief A 3-D point (x, y, z). */
using Point3 = std::array<double, 3>;

/** \brief Indexed triangle soup: vertex positions and triangles as vertex-index triples. */
struct Mesh
{
  std::vector<Point3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/** \brief Axis-aligned bounding box; empty when min > max. */
struct BoundingBox
{
  Point3 min{{1.0, 1.0, 1.0}};
  Point3 max{{-1.0, -1.0, -1.0}};

  /** \brief True when no point was added. */
  bool
  empty() const
  {
    return min[0] > max[0];
  }

  /** \brief Length of the diagonal, 0 for an empty box. */
  double
  diagonal() const;

  /** \brief Grow the box to contain p. */
  void
  extend(const Point3& p);
};

/** \brief Bounding box of a point list. */
BoundingBox
boundingBox(const std::vector<Point3>& points);

/** \brief Bounding box of the vertices referenced by at least one triangle (unreferenced vertices
 * do not count). */
BoundingBox
boundingBox(const Mesh& mesh);

/** \brief Check that every triangle index is < points.size() and every coordinate is finite. */
bool
isValidMesh(const Mesh& mesh);

/** \brief Merge vertices with bit-identical coordinates and remap the triangles.
 *
 * Unreferenced vertices are kept (merged among themselves too). Triangles are not removed.
 * \return the number of vertices removed. */
std::size_t
weldDuplicateVertices(Mesh& mesh);

/** \brief Twice the area of triangle t (|(b - a) x (c - a)|). */
double
doubleArea(const Mesh& mesh, std::size_t t);

/** \brief Unit normal of triangle t by the right-hand rule, or (0, 0, 0) for a zero-area triangle. */
Point3
faceNormal(const Mesh& mesh, std::size_t t);

/** \brief Sum of the triangle areas. */
double
surfaceArea(const Mesh& mesh);

} // namespace eval
} // namespace pcl_simplex
