/**
 * \file triangle_triangle.h
 * \brief Tolerant segment-triangle and triangle-triangle intersection tests (closed sets:
 * touching counts as intersecting).
 *
 * Two triangles intersect iff an edge of one meets the other (for non-coplanar triangles the
 * intersection segment ends on edges; for coplanar ones either edges cross or one triangle
 * contains the other's edges). A segment meets a triangle when
 *  - its end points lie strictly on opposite sides of the plane (beyond eps) and the crossing point
 *    is within eps of the triangle, or
 *  - an end point is within eps of the plane and within eps of the triangle, or
 *  - both end points are within eps of the plane (coplanar) and the segment comes within eps of an
 *    edge of the triangle.
 * eps is an absolute length (callers scale it with the model size).
 */
#pragma once

#include <pcl_simplex/eval/mesh.h>

namespace pcl_simplex {
namespace eval {

/** \brief True if segment (p, q) meets triangle (a, b, c) within tolerance eps. */
bool
segmentIntersectsTriangle(const Point3& p, const Point3& q, const Point3& a, const Point3& b,
                          const Point3& c, double eps);

/** \brief True if triangles (a0, a1, a2) and (b0, b1, b2) meet within tolerance eps (no shared
 * vertex is assumed; see self_intersection.h for triangles that share vertices). */
bool
trianglesIntersect(const Point3& a0, const Point3& a1, const Point3& a2, const Point3& b0,
                   const Point3& b1, const Point3& b2, double eps);

} // namespace eval
} // namespace pcl_simplex
