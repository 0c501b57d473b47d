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

#include <pcl_simplex/core/types.h>

namespace pcl_simplex {

/** \brief True if segment (p, q) meets triangle (a, b, c) within tolerance eps. */
bool
segmentIntersectsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                          double eps);

/** \brief True if triangles (a0, a1, a2) and (b0, b1, b2) meet within tolerance eps (no shared
 * vertex is assumed; see self_intersection.h for triangles that share vertices). */
bool
trianglesIntersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                   const Vec3& b2, double eps);

} // namespace pcl_simplex
