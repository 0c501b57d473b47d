#include "support/fixtures.h"
#include "support/mesh_snapshot.h"

#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/contour.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/topology_cut.h>
#include <pcl_simplex/core/topology_operators.h>

#include <map>
#include <random>
#include <set>

using namespace pcl_simplex;
using pcl_simplex::test::MeshSnapshot;

namespace {

/** The faces of a connected patch grown from f by breadth-first search, at most n faces. */
std::vector<std::uint8_t>
patch(const SimplexMesh& m, FaceId f, std::size_t n)
{
  std::vector<std::uint8_t> in(m.faceCapacity(), 0);
  std::vector<FaceId> queue{f};
  in[f.idx()] = 1;
  std::size_t count = 1;
  for (std::size_t q = 0; q < queue.size() && count < n; ++q)
    for (DartId d : m.faceDarts(queue[q])) {
      const FaceId g = m.faceOf(m.twin(d));
      if (!in[g.idx()] && !m.isBoundary(g) && count < n) {
        in[g.idx()] = 1;
        queue.push_back(g);
        ++count;
      }
    }
  return in;
}

struct Counts
{
  long v, e, f, b;
  std::size_t c;
  long g;
};

Counts
counts(const SimplexMesh& m)
{
  const auto t = validate(m).topology;
  return {static_cast<long>(m.numVertices()), static_cast<long>(m.numEdges()), static_cast<long>(m.numSurfaceFaces()),
          static_cast<long>(m.numBoundaryFaces()), t.components, t.genus};
}

/** The vertex cycles of all faces, keyed by face id (with the boundary flag). */
std::map<std::uint32_t, std::pair<std::vector<std::uint32_t>, bool>>
cycles(const SimplexMesh& m)
{
  std::map<std::uint32_t, std::pair<std::vector<std::uint32_t>, bool>> out;
  for (FaceId f : m.faces()) {
    std::vector<std::uint32_t> c;
    for (VertexId v : m.faceVertices(f))
      c.push_back(v.idx());
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    out[f.idx()] = {c, m.isBoundary(f)};
  }
  return out;
}

/** A loop around the tube of a torus(R, a, nu, nv): the border of one ring of faces, i.e. a
  * meridian: a non-dividing contour. */
Contour
meridian(const SimplexMesh& t)
{
  // The faces whose centroid has angle around z in a thin sector: one ring of the tube.
  std::vector<std::uint8_t> ring(t.faceCapacity(), 0);
  for (FaceId f : t.faces()) {
    const Vec3 c = faceCentroid(t, f);
    const double angle = std::atan2(c.y, c.x);
    ring[f.idx()] = std::abs(angle) < 0.2 ? 1 : 0;
  }
  const std::vector<Contour> borders = contoursAroundFaces(t, ring);
  EXPECT_EQ(borders.size(), 2u); // the ring of faces is an annulus: two borders
  return borders.empty() ? Contour{} : borders[0];
}

} // namespace

TEST(Contours, AroundFacesAndOfHoles)
{
  SimplexMesh m = geodesicSphere(4);
  const std::vector<std::uint8_t> in = patch(m, FaceId(7), 6);
  const std::vector<Contour> borders = contoursAroundFaces(m, in);
  ASSERT_EQ(borders.size(), 1u);
  EXPECT_EQ(contourProblem(m, borders[0]), "");
  // The patch lies on the left of its border.
  for (std::size_t i = 0; i < borders[0].size(); ++i) {
    const VertexId v = borders[0].vertices[i], w = borders[0].vertices[(i + 1) % borders[0].size()];
    const DartId d = SimplexMesh::dart(v, m.slotOfNeighbor(v, w));
    EXPECT_TRUE(in[m.faceOf(d).idx()]);
    EXPECT_FALSE(in[m.faceOf(m.twin(d)).idx()]);
  }
  EXPECT_NE(contourProblem(m, Contour{{VertexId(0), VertexId(1)}}), "");
  Contour not_adjacent = borders[0];
  std::swap(not_adjacent.vertices[0], not_adjacent.vertices[2]);
  EXPECT_NE(contourProblem(m, not_adjacent), "");
  ASSERT_TRUE(openFace(m, FaceId(3)));
  const Contour hole = boundaryContour(m, FaceId(3));
  EXPECT_EQ(contourProblem(m, hole), "");
  for (std::size_t i = 0; i < hole.size(); ++i)
    EXPECT_FALSE(thirdOnTheLeft(m, hole, i)); // the hole is on the left, every third neighbour outside it
}

TEST(TopologyCut, DividingContourSplitsTheMeshAndConnectJoinsItBack)
{
  SimplexMesh m = geodesicSphere(5);
  const std::vector<Contour> borders = contoursAroundFaces(m, patch(m, FaceId(11), 20));
  ASSERT_EQ(borders.size(), 1u);
  const Contour contour = borders[0];
  const MeshSnapshot before(m);
  const auto cycles_before = cycles(m);
  const Counts c0 = counts(m);
  ASSERT_EQ(cutProblem(m, contour), "");
  const CutResult r = cut(m, contour);
  ASSERT_TRUE(r.ok());
  EXPECT_VALID(m);
  const Counts c1 = counts(m);
  EXPECT_EQ(c1.v, c0.v);
  EXPECT_EQ(c1.e, c0.e);
  EXPECT_EQ(c1.f, c0.f);
  EXPECT_EQ(c1.b, c0.b + 2);
  EXPECT_EQ(c1.c, c0.c + 1); // dividing: two components, genus unchanged
  EXPECT_EQ(c1.g, c0.g);
  EXPECT_TRUE(m.isBoundary(r.left_hole) && m.isBoundary(r.right_hole));
  EXPECT_EQ(r.left.size() + r.right.size(), contour.size());
  // The inverse: connect the right hole to the left one along the contour.
  const Contour merged = connect(m, r.right_hole, r.left_hole, ConnectMatch{contour});
  ASSERT_EQ(merged.size(), contour.size());
  EXPECT_VALID(m);
  EXPECT_EQ(m.rawTwin(), before.twin);
  EXPECT_EQ(cycles(m), cycles_before);
  const Counts c2 = counts(m);
  EXPECT_EQ(c2.b, c0.b);
  EXPECT_EQ(c2.c, c0.c);
}

TEST(TopologyCut, NonDividingContourLowersTheGenus)
{
  SimplexMesh t = torus(2.0, 0.7, 24, 12);
  const Contour loop = meridian(t);
  ASSERT_EQ(contourProblem(t, loop), "");
  const Counts c0 = counts(t);
  ASSERT_EQ(c0.g, 1);
  const CutResult r = cut(t, loop);
  ASSERT_TRUE(r.ok()) << cutProblem(t, loop);
  EXPECT_VALID(t);
  const Counts c1 = counts(t);
  EXPECT_EQ(c1.c, 1u); // a tube: one component ...
  EXPECT_EQ(c1.g, 0);  // ... of genus 0 with two holes
  EXPECT_EQ(c1.b, 2);
  // Connecting the two ends again (matched by geometry) gives the handle back.
  ASSERT_FALSE(connect(t, r.right_hole, r.left_hole).vertices.empty());
  EXPECT_VALID(t);
  EXPECT_EQ(counts(t).g, 1);
  EXPECT_EQ(counts(t).b, 0);
}

TEST(TopologyCut, ConnectTwoHolesOfOneMeshMakesAHandleOfTwoMeshesOneMesh)
{
  SimplexMesh m = geodesicSphere(4, 1.0);
  // Two faces far apart, opened and joined: a sphere with a handle.
  FaceId a = FaceId(0), b;
  double far = 0.0;
  for (FaceId f : m.faces())
    if (norm(faceCentroid(m, f) - faceCentroid(m, a)) > far) {
      far = norm(faceCentroid(m, f) - faceCentroid(m, a));
      b = f;
    }
  ASSERT_TRUE(openFace(m, a));
  ASSERT_TRUE(openFace(m, b));
  EXPECT_VALID(m);
  EXPECT_EQ(counts(m).b, 2);
  EXPECT_EQ(counts(m).g, 0);
  ASSERT_EQ(connectProblem(m, a, b, matchHoles(m, a, b)), "");
  const Contour joined = connect(m, a, b);
  ASSERT_FALSE(joined.vertices.empty());
  EXPECT_VALID(m);
  EXPECT_EQ(counts(m).g, 1);
  EXPECT_EQ(counts(m).b, 0);
  EXPECT_EQ(counts(m).c, 1u);
  // Two spheres in one mesh, a face of each opened and joined: one closed genus-0 mesh.
  SimplexMesh two = geodesicSphere(3, 1.0);
  SimplexMesh other = geodesicSphere(3, 1.0, {3.0, 0.0, 0.0});
  appendMesh(two, other);
  EXPECT_VALID(two);
  ASSERT_EQ(counts(two).c, 2u);
  FaceId fa, fb;
  double xa = -1e9, xb = 1e9;
  for (FaceId f : two.faces()) {
    const Vec3 c = faceCentroid(two, f);
    if (c.x < 1.5 && c.x > xa) {
      xa = c.x;
      fa = f;
    }
    if (c.x > 1.5 && c.x < xb) {
      xb = c.x;
      fb = f;
    }
  }
  ASSERT_TRUE(openFace(two, fa) && openFace(two, fb));
  ASSERT_FALSE(connect(two, fa, fb).vertices.empty());
  EXPECT_VALID(two);
  EXPECT_EQ(counts(two).c, 1u);
  EXPECT_EQ(counts(two).g, 0);
  EXPECT_EQ(counts(two).b, 0);
}

TEST(TopologyCut, RefusalsChangeNothing)
{
  SimplexMesh m = geodesicSphere(3);
  const MeshSnapshot before(m);
  // A face's own cycle as a contour: one side is that face alone, its vertices all on the contour.
  const Contour own = boundaryContour(m, FaceId(5));
  EXPECT_NE(cutProblem(m, own), "");
  EXPECT_FALSE(cut(m, own).ok());
  EXPECT_FALSE(connect(m, FaceId(1), FaceId(2)).vertices.size()); // not holes
  EXPECT_FALSE(openFace(m, FaceId(99999)));
  EXPECT_TRUE(MeshSnapshot(m) == before);
  ASSERT_TRUE(openFace(m, FaceId(4)));
  // A neighbour of an open face cannot open (a vertex would touch two holes), nor connect to it.
  const FaceId neighbour = m.faceOf(m.twin(m.faceDart(FaceId(4))));
  EXPECT_FALSE(canOpenFace(m, neighbour));
  EXPECT_TRUE(closeFace(m, FaceId(4)));
  EXPECT_TRUE(MeshSnapshot(m) == before);
}

TEST(TopologyCut, ThousandOperationsKeepTheEulerFormula)
{
  // Eulerian (insert, remove, exchange, split) and non-Eulerian (open, close, cut, connect)
  // operators at random; after each, validate() and chi = 2 C - 2 g - b with C, g, b tracked from
  // the operators' documented deltas (not read back from the mesh).
  SimplexMesh m = geodesicSphere(4);
  std::mt19937 rng(1994);
  long C = 1, g = 0, b = 0;
  std::array<int, 8> done{};
  std::vector<Contour> joins; // contours made by connect(), cut again later
  for (int step = 0; step < 1000; ++step) {
    const int op = std::uniform_int_distribution<int>(0, 7)(rng);
    bool ok = false;
    const auto liveFace = [&](bool boundary) {
      std::vector<FaceId> fs;
      for (FaceId f : m.faces())
        if (m.isBoundary(f) == boundary)
          fs.push_back(f);
      return fs.empty() ? FaceId() : fs[std::uniform_int_distribution<std::size_t>(0, fs.size() - 1)(rng)];
    };
    const auto liveDart = [&]() {
      for (;;) {
        const DartId d(std::uniform_int_distribution<std::uint32_t>(0, 3 * m.vertexCapacity() - 1)(rng));
        if (m.isLiveDart(d))
          return d;
      }
    };
    if (op == 0 && m.numVertices() < 4000) {
      const FaceId f = liveFace(false);
      ok = f.isValid() && !splitFace(m, f).empty();
    }
    else if (op == 1) {
      for (int t = 0; t < 30 && !ok; ++t) {
        const DartId d = liveDart();
        ok = canRemoveEdge(m, d) && removeEdge(m, d).isValid();
      }
    }
    else if (op == 2) {
      for (int t = 0; t < 30 && !ok; ++t) {
        const DartId d = liveDart();
        ok = canExchangeEdge(m, d) && exchangeEdge(m, d).isValid();
      }
    }
    else if (op == 3) { // open a face: b + 1
      for (int t = 0; t < 10 && !ok; ++t)
        ok = openFace(m, liveFace(false));
      b += ok;
    }
    else if (op == 4 && m.numBoundaryFaces() > 2) { // close a hole: b - 1
      ok = closeFace(m, liveFace(true));
      b -= ok;
    }
    else if (op == 5) { // cut off a patch (a dividing contour): C + 1, b + 2
      for (int t = 0; t < 10 && !ok; ++t) {
        const FaceId f = liveFace(false);
        if (!f.isValid())
          break;
        const std::vector<Contour> borders =
            contoursAroundFaces(m, patch(m, f, std::uniform_int_distribution<std::size_t>(3, 15)(rng)));
        if (borders.size() == 1 && canCut(m, borders[0]) && cut(m, borders[0]).ok()) {
          ok = true;
          C += 1;
          b += 2;
        }
      }
    }
    else if (op == 6 && m.numBoundaryFaces() >= 2) { // connect two holes
      const FaceId a = liveFace(true);
      FaceId c;
      for (int t = 0; t < 10 && (!c.isValid() || c == a); ++t)
        c = liveFace(true);
      if (a.isValid() && c.isValid() && a != c) {
        const long comp_a = validate(m).topology.components;
        const Contour joined = connect(m, a, c);
        if (!joined.vertices.empty()) {
          ok = true;
          b -= 2;
          // One component more than... connecting within a component adds a handle, across two
          // components merges them: tell which by the component count after.
          if (static_cast<long>(validate(m).topology.components) < comp_a)
            C -= 1;
          else
            g += 1;
          joins.push_back(joined);
        }
      }
    }
    else if (op == 7 && !joins.empty()) { // cut a connect's contour again
      const Contour c = joins.back();
      joins.pop_back();
      if (canCut(m, c)) {
        const long comp = validate(m).topology.components;
        ok = cut(m, c).ok();
        b += 2;
        if (static_cast<long>(validate(m).topology.components) > comp)
          C += 1;
        else
          g -= 1;
      }
    }
    done[static_cast<std::size_t>(op)] += ok;
    const ValidationReport report = validate(m);
    ASSERT_TRUE(report.ok()) << "step " << step << " op " << op << "\n" << report.str();
    const long chi = static_cast<long>(m.numVertices()) - static_cast<long>(m.numEdges()) +
                     static_cast<long>(m.numSurfaceFaces());
    ASSERT_EQ(static_cast<long>(m.numBoundaryFaces()), b) << "step " << step << " op " << op;
    ASSERT_EQ(chi, 2 * C - 2 * g - b) << "step " << step << " op " << op << " C " << C << " g " << g;
    ASSERT_EQ(static_cast<long>(report.topology.components), C) << "step " << step << " op " << op;
  }
  for (int op : {0, 1, 2, 3, 5, 6})
    EXPECT_GT(done[static_cast<std::size_t>(op)], 20) << "operator " << op;
  EXPECT_GT(done[4] + done[7], 5);
}
