/**
 * \file topology_operators.h
 * \brief Eulerian topology operators of 2-simplex meshes (Delingette 1994, §2.2): edge insertion
 *        (face split), edge removal (face merge) and edge exchange (dual of a triangle edge flip).
 *
 * All operators
 *  - keep every invariant checked by validate(): the twin involution, the CCW neighbour order
 *    (set *by construction*, never repaired from normals), the face caches, degree >= 3, a face
 *    visits a vertex once, a vertex touches at most one boundary face, and V - E + F;
 *  - come with a canX() predicate; X() returns an invalid handle and changes nothing when canX()
 *    is false (the predicates also return false for out-of-range or dead darts);
 *  - never move existing vertices (the caller, e.g. adaptation.h, decides geometry);
 *  - tombstone removed elements with removeVertex() / removeFace(); new elements may reuse dead
 *    slots (free lists), so vertexCapacity() does not necessarily grow.
 *
 * Notation used in the pictures: faces are seen from outside, CCW; `f` is on the left of every
 * dart named after it. For a dart d = p -> q, `rotCcw(d)` and `rotCw(d)` are the other two spokes
 * of p, and `twin(d)` = q -> p.
 *
 * In triangle-mesh (dual) terms: insertEdge is a vertex split, removeEdge an edge collapse and
 * exchangeEdge an edge flip.
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

namespace pcl_simplex {

// ---------------------------------------------------------------------------------------------
// Edge insertion (face split), T_1^2 / Gilles' TO2
// ---------------------------------------------------------------------------------------------

/** \brief True when insertEdge(mesh, a, b, ...) is possible.
  *
  * Conditions: a and b are valid darts of live vertices, a != b, faceOf(a) == faceOf(b), and that
  * face is a surface (non-boundary) face. a and b may be adjacent (consecutive in the face): the
  * two resulting faces always have degree >= 3 because each receives both new vertices plus at
  * least one old vertex. The faces across edge(a) and edge(b) may be boundary faces (the contour
  * then gains a vertex) and may be the same face (it then gains two vertices). */
bool canInsertEdge(const SimplexMesh& mesh, DartId a, DartId b);

/** \brief Insert an edge across a surface face: split edge(a) at a new vertex x (position pa),
  * edge(b) at a new vertex y (position pb), and connect x - y.
  *
  * With a = a0 -> a1 and b = b0 -> b1, both with f on their left, f = (.. a0 a1 .. b0 b1 ..):
  * \code
  *        b1 <------------- b0                 b1 <---- y <---- b0
  *        |                 ^        =>        |   f2   |   f    ^        ga = face across edge(a)
  *        |        f        |                  |        |        |        gb = face across edge(b)
  *        v                 |                  v        |        |
  *        a0 -------------> a1                 a0 ----> x -----> a1
  *                ga                                  ga
  * \endcode
  *
  * New neighbour orders (CCW seen from outside, by construction):
  *   x: (a1, y, a0)  -- slots 0, 1, 2: faces f, f2, ga;
  *   y: (b1, x, b0)  -- slots 0, 1, 2: faces f2, f, gb.
  * The darts a and twin(a) keep their ids and now point to x (a0 -> x, a1 -> x); likewise b.
  *
  * \pre canInsertEdge(mesh, a, b).
  * \post V + 2, E + 3, F + 1 (a surface face), boundary faces unchanged, V - E + F unchanged.
  *       f (same id) = (x, a1, .., b0, y); f2 (new id) = (y, b1, .., a0, x); ga gains x between
  *       a1 and a0; gb gains y between b1 and b0 (a boundary contour gains a contour vertex).
  *       With k = deg(f) and j = number of darts from a to b (b = faceNext^j(a)),
  *       deg(f) = j + 2 and deg(f2) = k - j + 2.
  * \return the dart x -> y (f2 on its left, f on the left of its twin), or an invalid DartId
  *         (nothing changed) when canInsertEdge() is false.
  * Inverse: removeEdge(mesh, insertEdge(mesh, a, b, pa, pb)) restores the counts, the face ids of
  * f, ga, gb, their cyclic vertex sequences, and the twins of a and b. */
DartId insertEdge(SimplexMesh& mesh, DartId a, DartId b, const Vec3& pa, const Vec3& pb);

// ---------------------------------------------------------------------------------------------
// Edge removal (face merge), T_2^2 / Gilles' TO1
// ---------------------------------------------------------------------------------------------

/** \brief True when removeEdge(mesh, d) is possible.
  *
  * With d = x -> y, f2 = faceOf(d), f = faceOf(twin(d)), ga = faceOf(rotCcw(d)),
  * gb = faceOf(rotCcw(twin(d))), a0 = headOf(rotCcw(d)), a1 = headOf(rotCw(d)),
  * b0 = headOf(rotCcw(twin(d))), b1 = headOf(rotCw(twin(d))):
  *  - d is a valid dart of a live vertex;
  *  - f and f2 are distinct surface faces (an edge on a boundary contour is never removed: that
  *    would merge a hole with a face);
  *  - the merged face has degree deg(f) + deg(f2) - 4 >= 3;
  *  - ga and gb keep degree >= 3 after losing x resp. y (deg - 2 >= 3 when ga == gb); they may be
  *    boundary faces (a contour then loses a vertex);
  *  - f and f2 share no vertex besides x and y (otherwise the merged face would visit a vertex
  *    twice, i.e. the mesh would be pinched, and an edge would have the merged face on both sides);
  *  - f and f2 have no common neighbouring face besides ga and gb (the dual "link condition" of an
  *    edge collapse: otherwise the merged face would meet that face along two separate edges, a
  *    pinched neck of the surface). Together with the exchange preconditions this keeps the dual
  *    of the mesh a simplicial triangulation when it starts as one (e.g. every builder's output);
  *  - no multi-edge and no loop: after reconnecting a0 - a1 and b0 - b1, each of a0, a1, b0, b1
  *    still has three distinct neighbours (in particular a0, a1 were not already adjacent, and the
  *    two new edges are different). */
bool canRemoveEdge(const SimplexMesh& mesh, DartId d);

/** \brief The conditions of canRemoveEdge() on the degrees of f, f2, ga and gb alone (d live, f
  * and f2 distinct surface faces, the merged face and ga, gb of degree >= 3 after the removal):
  * O(1), and false only when canRemoveEdge() is false, so a pass over many edges can drop the
  * failing ones before sorting them while the four faces keep their degrees. */
bool removeEdgeKeepsDegrees(const SimplexMesh& mesh, DartId d);

/** \brief Remove the edge of d = x -> y together with both endpoints (which would drop to degree 2),
  * merging the two faces on its sides; the faces at its far ends lose x resp. y.
  *
  * \code
  *        b1 <---- y <---- b0                 b1 <------------- b0
  *        |   f2   |   f    ^                  |                 ^
  *        |        |        |        =>        |        f        |
  *        v        |        |                  v                 |
  *        a0 ----> x -----> a1                 a0 -------------> a1
  *               ga                                    ga
  * \endcode
  *
  * \pre canRemoveEdge(mesh, d).
  * \post V - 2, E - 3, F - 1 (a surface face), boundary faces unchanged, V - E + F unchanged.
  *       x and y are tombstoned, f2 = faceOf(d) is tombstoned, f = faceOf(twin(d)) keeps its id
  *       and becomes (a1 .. b0 b1 .. a0); ga loses x, gb loses y. The darts
  *       A = twin(rotCcw(d)) (was a0 -> x) and B = twin(rotCcw(twin(d))) (was b0 -> y) keep their
  *       ids and become a0 -> a1 and b0 -> b1, both with the merged face on their left.
  * \return the merged face f, or an invalid FaceId (nothing changed) when canRemoveEdge() is false.
  * Inverse: insertEdge(mesh, A, B, position(x), position(y)) restores counts, face cycles and
  * positions (the new vertex / face ids may differ from the removed ones). */
FaceId removeEdge(SimplexMesh& mesh, DartId d);

// ---------------------------------------------------------------------------------------------
// Edge exchange (dual of a triangle edge flip), Gilles' TOech
// ---------------------------------------------------------------------------------------------

/** \brief Direction in which exchangeEdge() turns the edge (seen from outside). */
enum class EdgeTurn
{
  CounterClockwise, ///< each endpoint keeps the neighbour that follows the edge in its CCW order
  Clockwise         ///< each endpoint keeps the neighbour that precedes the edge in its CCW order
};

/** \brief The opposite turn (the inverse of an exchange). */
constexpr EdgeTurn
opposite(EdgeTurn t)
{
  return t == EdgeTurn::CounterClockwise ? EdgeTurn::Clockwise : EdgeTurn::CounterClockwise;
}

/** \brief True when exchangeEdge(mesh, d, turn) is possible (the same for both turns).
  *
  * With d = p -> q, FL = faceOf(d), FR = faceOf(twin(d)) (the faces sharing the edge) and
  * Ep = faceOf(rotCcw(d)), Eq = faceOf(rotCcw(twin(d))) (the end faces):
  *  - d is a valid dart of a live vertex;
  *  - none of FL, FR, Ep, Eq is a boundary face (contours are never restructured);
  *  - deg(FL) > 3 and deg(FR) > 3 (they lose a vertex);
  *  - Ep != Eq and Ep, Eq share no vertex (otherwise the new edge would have the same face on
  *    both sides, or a thin tube would be destroyed / two faces would meet twice); this also
  *    excludes multi-edges and a face visiting a vertex twice. */
bool canExchangeEdge(const SimplexMesh& mesh, DartId d);

/** \brief Turn the edge of d = p -> q by a quarter turn: the two faces sharing it lose a vertex
  * each, the two end faces gain one each. Positions are not changed.
  *
  * Counter-clockwise turn (p1 = headOf(rotCcw(d)), p2 = headOf(rotCw(d)),
  * q1 = headOf(rotCcw(twin(d))), q2 = headOf(rotCw(twin(d)))):
  * \code
  *      p1            q2                  p1       q2
  *        \    FL    /                       \  FL /
  *         p ------ q           =>            p
  *    Ep  /    FR    \  Eq               Ep   |    Eq        p: (q, q2, p1)
  *      p2            q1                      q              q: (p, p2, q1)
  *                                           /  FR \
  *                                         p2       q1
  * \endcode
  * (after the turn p is adjacent to p1, q2, q and q to p2, q1, p; FL = (.. p1 p q2 ..),
  * FR = (.. q1 q p2 ..), Ep = (.. p2 q p p1 ..), Eq = (.. q2 p q q1 ..)). The clockwise turn is
  * the mirror image: p becomes adjacent to p2, q1 and q to q2, p1.
  *
  * \pre canExchangeEdge(mesh, d).
  * \post V, E, F unchanged; deg(FL) - 1, deg(FR) - 1, deg(Ep) + 1, deg(Eq) + 1; the dart ids d
  *       and twin(d) still form the edge p - q, which now separates Ep and Eq.
  * \return d (still p -> q), or an invalid DartId (nothing changed) when canExchangeEdge() is false.
  * Inverse: exchangeEdge(mesh, d, opposite(turn)) restores every twin, face cycle and face id
  * (the representative dart faceDart() of the four faces may differ).
  * Exchanging twice with the same turn gives back the original face structure (the dual triangle
  * flip is an involution) but with the roles of p and q swapped. */
DartId exchangeEdge(SimplexMesh& mesh, DartId d, EdgeTurn turn = EdgeTurn::CounterClockwise);

/** \brief Change of the face-degree energy sum_f (deg f - 6)^2 that exchangeEdge(d) would cause:
  * 4 - 2 (n1 + n2 - n3 - n4), with n1, n2 the degrees of the faces sharing the edge and n3, n4
  * the end faces. Negative (an improvement) exactly when n1 + n2 - n3 - n4 > 2. Requires a valid
  * live dart; does not check canExchangeEdge(). */
int exchangeDegreeGain(const SimplexMesh& mesh, DartId d);

} // namespace pcl_simplex
