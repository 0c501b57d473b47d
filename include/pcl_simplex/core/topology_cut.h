/**
 * \file topology_cut.h
 * \brief The non-Eulerian operators of 2-simplex meshes (Delingette 1994, §2): cut along a contour
 *        (T3), connect two holes (T4), and opening / closing a face.
 *
 * Counting (simplex_mesh.h): V - E + F = 2 C - 2 g - b, F surface faces, b holes (boundary faces),
 * C components. None of the operators below adds or removes a vertex or an edge; they change which
 * darts are twins, so every vertex keeps its slot and its properties (and each surface face its id
 * and properties): only the two holes are new (cut) or gone (connect).
 *
 * ## Cut along a contour (T3)
 * Each contour vertex keeps its third neighbour and is joined to the previous and the next contour
 * vertex on the same side (left vertices to left vertices, right to right): the contour is cut open
 * into a left border and a right border, each closed by a new hole.
 * \code
 *        l0      l1                         l0 ----- l1          left border: the vertices
 *        |       |                          |  hole  |           whose third neighbour is on
 *   ... v0 - v1 - v2 - v3 ...     =>       v0 ------ v2          the left, joined in order
 *             |       |
 *             r1      r3                         v1 ------ v3    right border: the others
 *                                                |  hole  |
 *                                                r1       r3
 * \endcode
 * \pre canCut(): contourProblem() is empty, no contour vertex touches a hole, at least 3 contour
 *      vertices on each side, and every face along the contour keeps at least 3 distinct vertices
 *      (a face made only of contour vertices of the other side would vanish).
 * \post V, E, F unchanged; b + 2. A dividing contour (the sides end up in different components)
 *       gives C + 1 with the genus unchanged; a non-dividing one gives the same C and g - 1.
 *       The two new holes are boundary faces whose cycles are the two borders.
 * Inverse: connect(right_hole, left_hole, {contour}) restores every twin and face cycle (the
 *       right hole's cycle runs along the contour, the left one against it).
 *
 * ## Connect two holes (T4)
 * Two boundary faces A and B (of one component or of two) are joined into a tube: their cycles,
 * A followed forward and B backward, are merged into one contour, interleaved, and each vertex is
 * joined to its predecessor and successor on it; A and B disappear.
 * \code
 *     a0 -- a1 -- a2            a0 -- a1 --- a2         the merged contour (one interleaving):
 *     |    hole A   |    +       \   /   \   / ...      a0, b2, a1, b1, a2, b0 ...
 *                                 b2 -- b1 -- b0
 *     b0 -- b1 -- b2
 *     |    hole B   |
 * \endcode
 * \pre canConnect(): A != B are boundary faces of degree >= 3 and every vertex of them touches only
 *      that hole; the interleaving holds every vertex of both once, each cycle in its order.
 * \post V, E, F unchanged; b - 2. Of one component: g + 1 (a handle); of two: C - 1 (one mesh).
 * Inverse: cut() along the merged contour (returned) gives back two holes with the same cycles.
 *
 * ## Open / close a face
 * openFace(f) makes the surface face f a hole (F - 1, b + 1, genus and C unchanged); closeFace(h)
 * makes a hole a surface face again. canOpenFace(): f is a live surface face and none of its vertices
 * touches a hole already (a vertex touches at most one hole). Each is the other's inverse.
 */
#pragma once

#include <pcl_simplex/core/contour.h>
#include <pcl_simplex/core/simplex_mesh.h>

#include <string>
#include <vector>

namespace pcl_simplex {

/** \brief What cut() made. */
struct CutResult
{
  FaceId left_hole;   ///< the hole closing the left border (invalid when the cut was refused)
  FaceId right_hole;  ///< the hole closing the right border
  Contour left, right; ///< the two borders, as the holes' cycles (third neighbours outside the holes)
  bool ok() const { return left_hole.isValid(); }
};

/** \brief Why cut(mesh, contour) would be refused ("" when it is possible). O(contour + its faces). */
std::string cutProblem(const SimplexMesh& mesh, const Contour& contour);
/** \brief cutProblem() is empty. */
bool canCut(const SimplexMesh& mesh, const Contour& contour);
/** \brief Cut the mesh along contour (T3, see the file documentation). Changes nothing and returns a
  *  result with invalid holes when canCut() is false. */
CutResult cut(SimplexMesh& mesh, const Contour& contour);

/** \brief How connect() interleaves the two cycles: the merged contour, as a sequence of the
  *  vertices of both holes (each once, each hole's cycle in order: A forward, B backward). */
struct ConnectMatch
{
  Contour merged;
};

/** \brief The interleaving that follows the geometry: B's reversed cycle is rotated to the offset
  *  that brings its vertices nearest to A's at equal arc-length parameter, and both are merged by
  *  parameter. Requires boundary faces a, b. */
ConnectMatch matchHoles(const SimplexMesh& mesh, FaceId a, FaceId b);

/** \brief Why connect() would be refused ("" when it is possible). */
std::string connectProblem(const SimplexMesh& mesh, FaceId a, FaceId b, const ConnectMatch& match);
bool canConnect(const SimplexMesh& mesh, FaceId a, FaceId b, const ConnectMatch& match);
/** \brief Connect holes a and b (T4) along match.merged; returns that contour (empty when refused,
  *  nothing changed). */
Contour connect(SimplexMesh& mesh, FaceId a, FaceId b, const ConnectMatch& match);
/** \brief connect() with matchHoles(). */
Contour connect(SimplexMesh& mesh, FaceId a, FaceId b);

bool canOpenFace(const SimplexMesh& mesh, FaceId f);
/** \brief Make surface face f a hole; false (nothing changed) when canOpenFace() is false. */
bool openFace(SimplexMesh& mesh, FaceId f);
bool canCloseFace(const SimplexMesh& mesh, FaceId h);
/** \brief Make hole h a surface face; false when h is not a live boundary face. */
bool closeFace(SimplexMesh& mesh, FaceId h);

} // namespace pcl_simplex
