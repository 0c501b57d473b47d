/**
 * \file contour.h
 * \brief Contours on a 2-simplex mesh (Delingette 1994, §2): closed chains of neighbouring vertices.
 *
 * A contour is a cyclic sequence of distinct vertices v_0 ... v_{n-1} in which consecutive ones
 * (v_{n-1} and v_0 too) are neighbours. Each contour vertex then has two neighbours on the contour
 * and a third one, off it, on the left or on the right of the contour's direction (seen from
 * outside): the contour separates the faces around it into a left and a right side. The border of a
 * set of faces, and the cycle of a boundary face (a hole), are contours.
 *
 * \code
 *          t1        t3            t_i: third neighbours; t1, t3 on the left of v0 -> v1 -> ...,
 *          |         |             t0, t2 on the right
 *   ... -- v0 -- v1 -- v2 -- v3 -- ...
 *               |         |
 *               t0 ...    t2
 * \endcode
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_simplex {

/** \brief A closed chain of neighbouring vertices. */
struct Contour
{
  std::vector<VertexId> vertices;
  std::size_t size() const { return vertices.size(); }
};

/** \brief Why vertices do not form a contour ("" when they do): at least 3 distinct live vertices,
  *  consecutive ones neighbours (cyclically), no vertex's third neighbour on the contour (no chord). */
std::string contourProblem(const SimplexMesh& mesh, const Contour& contour);

/** \brief True when contour's vertex i has its third (off-contour) neighbour on the left of the
  *  direction v_{i-1} -> v_i -> v_{i+1}. Requires contourProblem() to be empty. */
bool thirdOnTheLeft(const SimplexMesh& mesh, const Contour& contour, std::size_t i);

/** \brief The cycle of boundary face f as a contour, in faceNext() order (the hole on the right of
  *  its direction... on the left of every dart: its third neighbours are on the right). */
Contour boundaryContour(const SimplexMesh& mesh, FaceId f);

/** \brief The borders of a set of surface faces (flag per face slot): each cycle of edges with one
  *  side in the set and the other outside, as a contour directed with the set on its left. */
std::vector<Contour> contoursAroundFaces(const SimplexMesh& mesh, const std::vector<std::uint8_t>& in_set);

} // namespace pcl_simplex
