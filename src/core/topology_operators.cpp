#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/topology_operators.h>

#include <array>

namespace pcl_simplex {

namespace {

/** True when d names a dart of a live vertex whose twin is set and alive. */
bool
isLiveDart(const SimplexMesh& mesh, DartId d)
{
  return mesh.isLiveDart(d);
}

/** Head of dart d (the neighbour it points to). */
inline VertexId
head(const SimplexMesh& mesh, DartId d)
{
  return mesh.headOf(d);
}

/** Neighbours of u after replacing `from` by `to` (up to two replacements); true when the three
  * resulting neighbours are distinct and differ from u. */
bool
neighboursStayDistinct(const SimplexMesh& mesh, VertexId u, const std::array<VertexId, 2>& from,
                       const std::array<VertexId, 2>& to)
{
  std::array<VertexId, 3> n = mesh.neighbors(u);
  for (auto& w : n)
    for (int k = 0; k < 2; ++k)
      if (w == from[k]) {
        w = to[k];
        break;
      }
  return n[0] != n[1] && n[1] != n[2] && n[0] != n[2] && n[0] != u && n[1] != u && n[2] != u;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// insertEdge
// ---------------------------------------------------------------------------------------------

bool
canInsertEdge(const SimplexMesh& mesh, DartId a, DartId b)
{
  if (!isLiveDart(mesh, a) || !isLiveDart(mesh, b) || a == b)
    return false;
  const FaceId f = mesh.faceOf(a);
  return f == mesh.faceOf(b) && !mesh.isBoundary(f);
}

DartId
insertEdge(SimplexMesh& mesh, DartId a, DartId b, const Vec3& pa, const Vec3& pb)
{
  if (!canInsertEdge(mesh, a, b))
    return DartId();
  // Record everything before rewiring.
  const DartId ta = mesh.twin(a), tb = mesh.twin(b);
  const FaceId f = mesh.faceOf(a);
  const FaceId ga = mesh.faceOf(ta), gb = mesh.faceOf(tb);

  // Copies first: pa and pb may be the mesh's own positions, which the first addVertex() can move.
  const Vec3 position_a = pa, position_b = pb;
  const VertexId x = mesh.addVertex(position_a);
  const VertexId y = mesh.addVertex(position_b);
  // x: (a1, y, a0), y: (b1, x, b0), CCW seen from outside.
  const DartId x0 = SimplexMesh::dart(x, 0), x1 = SimplexMesh::dart(x, 1), x2 = SimplexMesh::dart(x, 2);
  const DartId y0 = SimplexMesh::dart(y, 0), y1 = SimplexMesh::dart(y, 1), y2 = SimplexMesh::dart(y, 2);
  mesh.setTwin(x0, ta); // x -> a1
  mesh.setTwin(x2, a);  // x -> a0
  mesh.setTwin(y0, tb); // y -> b1
  mesh.setTwin(y2, b);  // y -> b0
  mesh.setTwin(x1, y1); // x -> y

  // Faces: f keeps the side of x -> a1, the new face f2 is on the left of x -> y.
  mesh.assignFace(f, x0);
  mesh.addFace(x1, false);
  mesh.assignFace(ga, ta);
  mesh.assignFace(gb, tb);
  return x1;
}

// ---------------------------------------------------------------------------------------------
// removeEdge
// ---------------------------------------------------------------------------------------------

bool
removeEdgeKeepsDegrees(const SimplexMesh& mesh, DartId d)
{
  if (!isLiveDart(mesh, d))
    return false;
  const DartId e = mesh.twin(d);
  const FaceId f2 = mesh.faceOf(d), f = mesh.faceOf(e);
  if (f == f2 || mesh.isBoundary(f) || mesh.isBoundary(f2))
    return false;
  if (mesh.faceDegree(f) + mesh.faceDegree(f2) - 4 < 3)
    return false;
  const FaceId ga = mesh.faceOf(SimplexMesh::rotCcw(d)), gb = mesh.faceOf(SimplexMesh::rotCcw(e));
  if (ga == gb)
    return mesh.faceDegree(ga) - 2 >= 3;
  return mesh.faceDegree(ga) - 1 >= 3 && mesh.faceDegree(gb) - 1 >= 3;
}

bool
canRemoveEdge(const SimplexMesh& mesh, DartId d)
{
  if (!removeEdgeKeepsDegrees(mesh, d))
    return false;
  const DartId e = mesh.twin(d);
  const VertexId x = SimplexMesh::vertexOf(d), y = SimplexMesh::vertexOf(e);
  const FaceId f2 = mesh.faceOf(d), f = mesh.faceOf(e);
  const FaceId ga = mesh.faceOf(SimplexMesh::rotCcw(d)), gb = mesh.faceOf(SimplexMesh::rotCcw(e));
  // f and f2 must share no vertex besides x and y.
  for (DartId du : mesh.faceCycle(f)) {
    const VertexId u = SimplexMesh::vertexOf(du);
    if (u == x || u == y)
      continue;
    for (DartId dw : mesh.faceCycle(f2))
      if (u == SimplexMesh::vertexOf(dw))
        return false;
  }
  // Dual link condition: f and f2 have no common neighbouring face besides ga and gb (otherwise
  // the merged face would meet that face along two separate edges: a pinched, thin neck).
  for (DartId u : mesh.faceCycle(f)) {
    const FaceId h = mesh.faceOf(mesh.twin(u));
    if (h == f2 || h == ga || h == gb)
      continue;
    for (DartId w : mesh.faceCycle(f2))
      if (mesh.faceOf(mesh.twin(w)) == h)
        return false;
  }
  // Simulate the reconnection a0 - a1 (through x) and b0 - b1 (through y).
  const VertexId a0 = head(mesh, SimplexMesh::rotCcw(d)), a1 = head(mesh, SimplexMesh::rotCw(d));
  const VertexId b0 = head(mesh, SimplexMesh::rotCcw(e)), b1 = head(mesh, SimplexMesh::rotCw(e));
  auto partnerVia = [&](VertexId u, VertexId through) -> VertexId {
    if (through == x)
      return u == a0 ? a1 : a0;
    return u == b0 ? b1 : b0;
  };
  for (VertexId u : {a0, a1, b0, b1}) {
    std::array<VertexId, 2> from{{x, y}}, to{{VertexId(), VertexId()}};
    const bool touches_x = (u == a0 || u == a1), touches_y = (u == b0 || u == b1);
    to[0] = touches_x ? partnerVia(u, x) : x;
    to[1] = touches_y ? partnerVia(u, y) : y;
    if (!neighboursStayDistinct(mesh, u, from, to))
      return false;
  }
  return true;
}

FaceId
removeEdge(SimplexMesh& mesh, DartId d)
{
  if (!canRemoveEdge(mesh, d))
    return FaceId();
  const DartId e = mesh.twin(d);
  const VertexId x = SimplexMesh::vertexOf(d), y = SimplexMesh::vertexOf(e);
  const FaceId f2 = mesh.faceOf(d), f = mesh.faceOf(e);
  const FaceId ga = mesh.faceOf(SimplexMesh::rotCcw(d)), gb = mesh.faceOf(SimplexMesh::rotCcw(e));
  const DartId A = mesh.twin(SimplexMesh::rotCcw(d));  // a0 -> x
  const DartId TA = mesh.twin(SimplexMesh::rotCw(d));  // a1 -> x
  const DartId B = mesh.twin(SimplexMesh::rotCcw(e));  // b0 -> y
  const DartId TB = mesh.twin(SimplexMesh::rotCw(e));  // b1 -> y

  mesh.setTwin(A, TA); // a0 <-> a1
  mesh.setTwin(B, TB); // b0 <-> b1
  mesh.removeFace(f2);
  mesh.assignFace(f, A);
  mesh.assignFace(ga, TA);
  mesh.assignFace(gb, TB);
  mesh.removeVertex(x);
  mesh.removeVertex(y);
  return f;
}

// ---------------------------------------------------------------------------------------------
// exchangeEdge
// ---------------------------------------------------------------------------------------------

bool
canExchangeEdge(const SimplexMesh& mesh, DartId d)
{
  if (!isLiveDart(mesh, d))
    return false;
  const DartId e = mesh.twin(d);
  const FaceId fl = mesh.faceOf(d), fr = mesh.faceOf(e);
  const FaceId ep = mesh.faceOf(SimplexMesh::rotCcw(d)), eq = mesh.faceOf(SimplexMesh::rotCcw(e));
  if (mesh.isBoundary(fl) || mesh.isBoundary(fr) || mesh.isBoundary(ep) || mesh.isBoundary(eq))
    return false;
  if (mesh.faceDegree(fl) <= 3 || mesh.faceDegree(fr) <= 3)
    return false;
  if (ep == eq)
    return false;
  for (DartId du : mesh.faceCycle(ep))
    for (DartId dw : mesh.faceCycle(eq))
      if (SimplexMesh::vertexOf(du) == SimplexMesh::vertexOf(dw))
        return false;
  return true;
}

DartId
exchangeEdge(SimplexMesh& mesh, DartId d, EdgeTurn turn)
{
  if (!canExchangeEdge(mesh, d))
    return DartId();
  const DartId e = mesh.twin(d);
  const DartId dccw = SimplexMesh::rotCcw(d), dcw = SimplexMesh::rotCw(d);
  const DartId eccw = SimplexMesh::rotCcw(e), ecw = SimplexMesh::rotCw(e);
  const FaceId fl = mesh.faceOf(d), fr = mesh.faceOf(e);
  const FaceId ep = mesh.faceOf(dccw), eq = mesh.faceOf(eccw);
  const DartId P1 = mesh.twin(dccw), P2 = mesh.twin(dcw); // p1 -> p, p2 -> p
  const DartId Q1 = mesh.twin(eccw), Q2 = mesh.twin(ecw); // q1 -> q, q2 -> q
  // One dart of each of the four faces that touches neither p nor q (exists: deg(FL), deg(FR) > 3,
  // and Ep, Eq share no vertex so q is not in Ep and p is not in Eq). Their ids are stable.
  const DartId in_fl = SimplexMesh::rotCw(Q2); // q2 -> next vertex of FL
  const DartId in_fr = SimplexMesh::rotCw(P2); // p2 -> next vertex of FR
  const DartId in_ep = SimplexMesh::rotCw(P1); // p1 -> next vertex of Ep
  const DartId in_eq = SimplexMesh::rotCw(Q1); // q1 -> next vertex of Eq
  if (turn == EdgeTurn::CounterClockwise) {
    // p: (q, q2, p1), q: (p, p2, q1)
    mesh.setTwin(dccw, Q2);
    mesh.setTwin(dcw, P1);
    mesh.setTwin(eccw, P2);
    mesh.setTwin(ecw, Q1);
  }
  else {
    // p: (q, p2, q1), q: (p, q2, p1)
    mesh.setTwin(dccw, P2);
    mesh.setTwin(dcw, Q1);
    mesh.setTwin(eccw, Q2);
    mesh.setTwin(ecw, P1);
  }
  mesh.assignFace(fl, in_fl);
  mesh.assignFace(fr, in_fr);
  mesh.assignFace(ep, in_ep);
  mesh.assignFace(eq, in_eq);
  return d;
}

int
exchangeDegreeGain(const SimplexMesh& mesh, DartId d)
{
  const DartId e = mesh.twin(d);
  const int n1 = mesh.faceDegree(mesh.faceOf(d)), n2 = mesh.faceDegree(mesh.faceOf(e));
  const int n3 = mesh.faceDegree(mesh.faceOf(SimplexMesh::rotCcw(d)));
  const int n4 = mesh.faceDegree(mesh.faceOf(SimplexMesh::rotCcw(e)));
  return 4 - 2 * (n1 + n2 - n3 - n4);
}

} // namespace pcl_simplex
