#include "support/fixtures.h"
#include "support/mesh_snapshot.h"

#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/topology_operators.h>

#include <algorithm>
#include <iostream>
#include <random>

using namespace pcl_simplex;
using pcl_simplex::test::canonicalCycle;
using pcl_simplex::test::faceCycles;
using pcl_simplex::test::MeshSnapshot;
using pcl_simplex::test::positionCycles;

namespace {

VertexId
randomVertex(const SimplexMesh& m, std::mt19937& rng)
{
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(m.vertexCapacity() - 1));
  for (;;) {
    const VertexId v(pick(rng));
    if (m.isAlive(v))
      return v;
  }
}

DartId
randomDart(const SimplexMesh& m, std::mt19937& rng)
{
  return SimplexMesh::dart(randomVertex(m, rng), std::uniform_int_distribution<int>(0, 2)(rng));
}

FaceId
randomSurfaceFace(const SimplexMesh& m, std::mt19937& rng)
{
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(m.faceCapacity() - 1));
  for (;;) {
    const FaceId f(pick(rng));
    if (m.isAlive(f) && !m.isBoundary(f))
      return f;
  }
}

Vec3
midpoint(const SimplexMesh& m, DartId d)
{
  return 0.5 * (m.position(SimplexMesh::vertexOf(d)) + m.position(m.headOf(d)));
}

/** Insert an edge between two random distinct darts of a random surface face (flat midpoints). */
DartId
randomInsert(SimplexMesh& m, std::mt19937& rng)
{
  const FaceId f = randomSurfaceFace(m, rng);
  const auto darts = m.faceDarts(f);
  std::uniform_int_distribution<std::size_t> pick(0, darts.size() - 1);
  const std::size_t i = pick(rng);
  std::size_t j = pick(rng);
  while (j == i)
    j = pick(rng);
  return insertEdge(m, darts[i], darts[j], midpoint(m, darts[i]), midpoint(m, darts[j]));
}

struct Counts
{
  long v, e, f, b;
};
Counts
counts(const SimplexMesh& m)
{
  return {static_cast<long>(m.numVertices()), static_cast<long>(m.numEdges()), static_cast<long>(m.numSurfaceFaces()),
          static_cast<long>(m.numBoundaryFaces())};
}

} // namespace

// ---------------------------------------------------------------------------------------------
// insertEdge
// ---------------------------------------------------------------------------------------------

TEST(TopologyOperators, InsertEdgeCountsDegreesAndOrder)
{
  const SimplexMesh base = geodesicSphere(3);
  for (FaceId f : base.faces()) {
    const auto darts = base.faceDarts(f);
    const int k = static_cast<int>(darts.size());
    for (int i = 0; i < k; ++i)
      for (int jj = 1; jj < k; ++jj) {
        SimplexMesh m = base;
        const DartId a = darts[i], b = darts[(i + jj) % k];
        ASSERT_TRUE(canInsertEdge(m, a, b));
        const VertexId a0 = SimplexMesh::vertexOf(a), a1 = m.headOf(a);
        const VertexId b0 = SimplexMesh::vertexOf(b), b1 = m.headOf(b);
        const FaceId ga = m.faceOf(m.twin(a)), gb = m.faceOf(m.twin(b));
        const int deg_ga = m.faceDegree(ga), deg_gb = m.faceDegree(gb);
        const Counts c0 = counts(m);
        const DartId xy = insertEdge(m, a, b, midpoint(m, a), midpoint(m, b));
        ASSERT_TRUE(xy.isValid());
        const Counts c1 = counts(m);
        EXPECT_EQ(c1.v - c0.v, 2);
        EXPECT_EQ(c1.e - c0.e, 3);
        EXPECT_EQ(c1.f - c0.f, 1);
        EXPECT_EQ(c1.b, c0.b);
        EXPECT_VALID(m);
        const VertexId x = SimplexMesh::vertexOf(xy), y = m.headOf(xy);
        // Neighbour orders by construction: x (a1, y, a0), y (b1, x, b0).
        EXPECT_EQ(m.neighbor(x, 0), a1);
        EXPECT_EQ(m.neighbor(x, 1), y);
        EXPECT_EQ(m.neighbor(x, 2), a0);
        EXPECT_EQ(m.neighbor(y, 0), b1);
        EXPECT_EQ(m.neighbor(y, 1), x);
        EXPECT_EQ(m.neighbor(y, 2), b0);
        // f keeps x -> a1 .. b0 -> y (jj + 2 vertices), the new face the rest.
        EXPECT_EQ(m.faceOf(m.twin(xy)), f);
        EXPECT_EQ(m.faceDegree(f), jj + 2);
        EXPECT_EQ(m.faceDegree(m.faceOf(xy)), k - jj + 2);
        EXPECT_EQ(m.faceDegree(ga), deg_ga + 1);
        EXPECT_EQ(m.faceDegree(gb), deg_gb + 1);
      }
  }
}

TEST(TopologyOperators, InsertThenRemoveRestoresFaceCycles)
{
  const SimplexMesh base = geodesicSphere(3);
  int tested = 0;
  for (FaceId f : base.faces()) {
    if (tested > 40)
      break;
    const auto darts = base.faceDarts(f);
    const std::size_t k = darts.size();
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j) {
        if (i == j)
          continue;
        SimplexMesh m = base;
        const auto cycles = faceCycles(m);
        const Counts c0 = counts(m);
        const DartId a = darts[i], b = darts[j];
        const std::uint32_t twin_a = m.rawTwin()[a.idx()], twin_b = m.rawTwin()[b.idx()];
        const DartId xy = insertEdge(m, a, b, midpoint(m, a), midpoint(m, b));
        ASSERT_TRUE(xy.isValid());
        ASSERT_TRUE(canRemoveEdge(m, xy)) << "the inserted edge must be removable";
        const FaceId merged = removeEdge(m, xy);
        ASSERT_TRUE(merged.isValid());
        EXPECT_EQ(merged, f);
        const Counts c1 = counts(m);
        EXPECT_EQ(c1.v, c0.v);
        EXPECT_EQ(c1.e, c0.e);
        EXPECT_EQ(c1.f, c0.f);
        EXPECT_EQ(faceCycles(m), cycles) << "face " << f.idx() << " darts " << i << ", " << j;
        EXPECT_EQ(m.rawTwin()[a.idx()], twin_a);
        EXPECT_EQ(m.rawTwin()[b.idx()], twin_b);
        EXPECT_VALID(m);
        ++tested;
      }
  }
  EXPECT_GT(tested, 40);
}

TEST(TopologyOperators, InsertEdgeInTrianglesRoundTrip)
{
  // Small faces: every ordered dart pair of every triangle of the tetrahedron (adjacent darts).
  const SimplexMesh base = pcl_simplex::test::tetrahedron();
  for (FaceId f : base.faces()) {
    const auto darts = base.faceDarts(f);
    ASSERT_EQ(darts.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) {
        if (i == j)
          continue;
        SimplexMesh m = base;
        const auto cycles = faceCycles(m);
        const DartId xy = insertEdge(m, darts[i], darts[j], midpoint(m, darts[i]), midpoint(m, darts[j]));
        ASSERT_TRUE(xy.isValid());
        EXPECT_VALID(m);
        const int d1 = m.faceDegree(m.faceOf(xy)), d2 = m.faceDegree(m.faceOf(m.twin(xy)));
        EXPECT_EQ(std::min(d1, d2), 3);
        EXPECT_EQ(std::max(d1, d2), 4);
        ASSERT_TRUE(removeEdge(m, xy).isValid());
        EXPECT_EQ(faceCycles(m), cycles);
        EXPECT_VALID(m);
      }
  }
}

// ---------------------------------------------------------------------------------------------
// removeEdge
// ---------------------------------------------------------------------------------------------

TEST(TopologyOperators, RemoveThenInsertRestoresFaceCycles)
{
  const SimplexMesh base = geodesicSphere(3);
  int tested = 0;
  for (VertexId v : base.vertices())
    for (int s = 0; s < 3; ++s) {
      const DartId d = SimplexMesh::dart(v, s);
      if (!canRemoveEdge(base, d))
        continue;
      SimplexMesh m = base;
      const auto cycles = positionCycles(m);
      const Counts c0 = counts(m);
      const DartId e = m.twin(d);
      const VertexId x = SimplexMesh::vertexOf(d), y = SimplexMesh::vertexOf(e);
      const Vec3 px = m.position(x), py = m.position(y);
      const DartId A = m.twin(SimplexMesh::rotCcw(d)), B = m.twin(SimplexMesh::rotCcw(e));
      const FaceId f = m.faceOf(e), ga = m.faceOf(SimplexMesh::rotCcw(d)), gb = m.faceOf(SimplexMesh::rotCcw(e));
      const int expected_degree = m.faceDegree(f) + m.faceDegree(m.faceOf(d)) - 4;
      const int deg_ga = m.faceDegree(ga), deg_gb = m.faceDegree(gb);
      const FaceId merged = removeEdge(m, d);
      ASSERT_TRUE(merged.isValid());
      EXPECT_EQ(merged, f);
      EXPECT_FALSE(m.isAlive(x));
      EXPECT_FALSE(m.isAlive(y));
      const Counts c1 = counts(m);
      EXPECT_EQ(c1.v - c0.v, -2);
      EXPECT_EQ(c1.e - c0.e, -3);
      EXPECT_EQ(c1.f - c0.f, -1);
      EXPECT_EQ(m.faceDegree(merged), expected_degree);
      EXPECT_EQ(m.faceDegree(ga), deg_ga - (ga == gb ? 2 : 1));
      EXPECT_EQ(m.faceDegree(gb), deg_gb - (ga == gb ? 2 : 1));
      EXPECT_EQ(m.faceOf(A), merged);
      EXPECT_EQ(m.faceOf(B), merged);
      EXPECT_VALID(m);
      const DartId xy = insertEdge(m, A, B, px, py);
      ASSERT_TRUE(xy.isValid());
      EXPECT_EQ(counts(m).v, c0.v);
      EXPECT_EQ(counts(m).f, c0.f);
      EXPECT_EQ(positionCycles(m), cycles);
      EXPECT_VALID(m);
      ++tested;
    }
  EXPECT_GT(tested, 100);
}

TEST(TopologyOperators, RemoveEdgeRefusals)
{
  // Tetrahedron: four triangles; merging two gives a 2-gon.
  SimplexMesh tet = pcl_simplex::test::tetrahedron();
  const MeshSnapshot before(tet);
  for (VertexId v : tet.vertices())
    for (int s = 0; s < 3; ++s) {
      const DartId d = SimplexMesh::dart(v, s);
      EXPECT_FALSE(canRemoveEdge(tet, d));
      EXPECT_FALSE(removeEdge(tet, d).isValid());
      EXPECT_FALSE(canExchangeEdge(tet, d));
      EXPECT_FALSE(exchangeEdge(tet, d).isValid());
    }
  EXPECT_TRUE(MeshSnapshot(tet) == before);
  // Invalid and dead darts.
  EXPECT_FALSE(canRemoveEdge(tet, DartId()));
  EXPECT_FALSE(canRemoveEdge(tet, DartId(1000)));
  EXPECT_FALSE(canExchangeEdge(tet, DartId()));
  EXPECT_FALSE(canInsertEdge(tet, DartId(), DartId(0)));

  // Geodesic sphere (pentagons and hexagons, simplicial dual): every edge is removable.
  const SimplexMesh m = geodesicSphere(3);
  for (VertexId v : m.vertices())
    for (int s = 0; s < 3; ++s)
      EXPECT_TRUE(canRemoveEdge(m, SimplexMesh::dart(v, s)));
}

/** Independent statement of removeEdge's preconditions, written from the face point of view. */
static bool
referenceCanRemove(const SimplexMesh& m, DartId d, int& multi, int& pinch, int& link)
{
  const DartId e = m.twin(d);
  const VertexId x = SimplexMesh::vertexOf(d), y = SimplexMesh::vertexOf(e);
  const FaceId f2 = m.faceOf(d), f = m.faceOf(e);
  const FaceId ga = m.faceOf(SimplexMesh::rotCcw(d)), gb = m.faceOf(SimplexMesh::rotCcw(e));
  if (m.isBoundary(f) || m.isBoundary(f2) || m.faceDegree(f) + m.faceDegree(f2) - 4 < 3)
    return false;
  if (ga == gb ? m.faceDegree(ga) < 5 : (m.faceDegree(ga) < 4 || m.faceDegree(gb) < 4))
    return false;
  bool ok = true;
  const VertexId a0 = m.headOf(SimplexMesh::rotCcw(d)), a1 = m.headOf(SimplexMesh::rotCw(d));
  const VertexId b0 = m.headOf(SimplexMesh::rotCcw(e)), b1 = m.headOf(SimplexMesh::rotCw(e));
  const bool same_pair = (a0 == b0 && a1 == b1) || (a0 == b1 && a1 == b0);
  if (m.slotOfNeighbor(a0, a1) >= 0 || m.slotOfNeighbor(b0, b1) >= 0 || same_pair) {
    ++multi;
    ok = false;
  }
  for (VertexId u : m.faceVertices(f))
    for (VertexId w : m.faceVertices(f2))
      if (u == w && u != x && u != y) {
        ++pinch;
        ok = false;
      }
  std::vector<FaceId> nf, nf2;
  for (DartId u : m.faceDarts(f))
    nf.push_back(m.faceOf(m.twin(u)));
  for (DartId u : m.faceDarts(f2))
    nf2.push_back(m.faceOf(m.twin(u)));
  for (FaceId h : nf)
    if (h != ga && h != gb && h != f2 && std::find(nf2.begin(), nf2.end(), h) != nf2.end()) {
      ++link;
      ok = false;
    }
  return ok;
}

TEST(TopologyOperators, RemoveEdgePredicateMatchesReference)
{
  // Irregular meshes (random inserts, removes and exchanges) and a thin tube: canRemoveEdge must
  // agree with the independent statement of its preconditions, refusals must change nothing and
  // accepted removals must keep the mesh valid.
  std::vector<SimplexMesh> meshes = {geodesicSphere(3), cylinder(1.0, 2.0, 3, 4), torus(2.0, 0.6, 8, 5),
                                     torus(2.0, 0.6, 3, 3)};
  std::mt19937 rng(11);
  int multi = 0, pinch = 0, link = 0, accepted = 0;
  for (SimplexMesh& m : meshes) {
    for (int step = 0; step < 250; ++step) {
      randomInsert(m, rng);
      for (int t = 0; t < 12; ++t) {
        const DartId d = randomDart(m, rng);
        const bool expected = referenceCanRemove(m, d, multi, pinch, link);
        ASSERT_EQ(canRemoveEdge(m, d), expected) << "dart " << d.idx() << " step " << step;
        if (!expected) {
          const MeshSnapshot before(m);
          EXPECT_FALSE(removeEdge(m, d).isValid());
          EXPECT_TRUE(MeshSnapshot(m) == before);
        }
        else if (std::uniform_int_distribution<int>(0, 3)(rng) == 0) {
          ASSERT_TRUE(removeEdge(m, d).isValid());
          ++accepted;
          const auto report = validate(m);
          ASSERT_TRUE(report.ok()) << report.str();
        }
        const DartId x = randomDart(m, rng);
        if (canExchangeEdge(m, x) && std::uniform_int_distribution<int>(0, 3)(rng) == 0) {
          ASSERT_TRUE(exchangeEdge(m, x).isValid());
        }
      }
    }
    EXPECT_VALID(m);
  }
  EXPECT_GT(accepted, 50);
  EXPECT_GT(multi + pinch + link, 0) << "no refused configuration was generated";
  std::cout << "refusals: multi-edge " << multi << ", pinch " << pinch << ", link " << link << "\n";
}

// ---------------------------------------------------------------------------------------------
// exchangeEdge
// ---------------------------------------------------------------------------------------------

TEST(TopologyOperators, ExchangeDegreesAndInverse)
{
  const SimplexMesh base = geodesicSphere(3);
  int tested = 0;
  for (VertexId v : base.vertices())
    for (int s = 0; s < 3; ++s) {
      const DartId d = SimplexMesh::dart(v, s);
      if (!canExchangeEdge(base, d))
        continue;
      for (EdgeTurn turn : {EdgeTurn::CounterClockwise, EdgeTurn::Clockwise}) {
        SimplexMesh m = base;
        const MeshSnapshot before(m);
        const auto cycles = faceCycles(m);
        const DartId e = m.twin(d);
        const VertexId p = SimplexMesh::vertexOf(d), q = SimplexMesh::vertexOf(e);
        const VertexId p1 = m.headOf(SimplexMesh::rotCcw(d)), p2 = m.headOf(SimplexMesh::rotCw(d));
        const VertexId q1 = m.headOf(SimplexMesh::rotCcw(e)), q2 = m.headOf(SimplexMesh::rotCw(e));
        const FaceId fl = m.faceOf(d), fr = m.faceOf(e), ep = m.faceOf(SimplexMesh::rotCcw(d)),
                     eq = m.faceOf(SimplexMesh::rotCcw(e));
        const int nfl = m.faceDegree(fl), nfr = m.faceDegree(fr), nep = m.faceDegree(ep), neq = m.faceDegree(eq);
        const int predicted_gain = exchangeDegreeGain(m, d);
        const Counts c0 = counts(m);
        ASSERT_EQ(exchangeEdge(m, d, turn), d);
        const Counts c1 = counts(m);
        EXPECT_EQ(c1.v, c0.v);
        EXPECT_EQ(c1.e, c0.e);
        EXPECT_EQ(c1.f, c0.f);
        EXPECT_VALID(m);
        EXPECT_EQ(m.faceDegree(fl), nfl - 1);
        EXPECT_EQ(m.faceDegree(fr), nfr - 1);
        EXPECT_EQ(m.faceDegree(ep), nep + 1);
        EXPECT_EQ(m.faceDegree(eq), neq + 1);
        const int energy_change = (nfl - 7) * (nfl - 7) - (nfl - 6) * (nfl - 6) + (nfr - 7) * (nfr - 7) -
                                  (nfr - 6) * (nfr - 6) + (nep - 5) * (nep - 5) - (nep - 6) * (nep - 6) +
                                  (neq - 5) * (neq - 5) - (neq - 6) * (neq - 6);
        EXPECT_EQ(predicted_gain, energy_change);
        EXPECT_EQ(m.headOf(d), q);
        // The edge p-q now separates the end faces.
        EXPECT_TRUE((m.faceOf(d) == ep && m.faceOf(e) == eq) || (m.faceOf(d) == eq && m.faceOf(e) == ep));
        if (turn == EdgeTurn::CounterClockwise) {
          EXPECT_GE(m.slotOfNeighbor(p, p1), 0);
          EXPECT_GE(m.slotOfNeighbor(p, q2), 0);
          EXPECT_GE(m.slotOfNeighbor(q, p2), 0);
          EXPECT_GE(m.slotOfNeighbor(q, q1), 0);
        }
        else {
          EXPECT_GE(m.slotOfNeighbor(p, p2), 0);
          EXPECT_GE(m.slotOfNeighbor(p, q1), 0);
          EXPECT_GE(m.slotOfNeighbor(q, q2), 0);
          EXPECT_GE(m.slotOfNeighbor(q, p1), 0);
        }
        // Inverse: the opposite turn restores every array.
        ASSERT_TRUE(canExchangeEdge(m, d));
        ASSERT_EQ(exchangeEdge(m, d, opposite(turn)), d);
        EXPECT_EQ(faceCycles(m), cycles);
        EXPECT_EQ(m.rawTwin(), before.twin);
        EXPECT_EQ(m.rawDartFace(), before.dart_face);
        EXPECT_EQ(m.positions(), before.positions);
        // Same turn twice: the face structure comes back with p and q swapped.
        SimplexMesh twice = base;
        ASSERT_TRUE(exchangeEdge(twice, d, turn).isValid());
        ASSERT_TRUE(exchangeEdge(twice, d, turn).isValid());
        EXPECT_VALID(twice);
        auto swapped = faceCycles(twice);
        for (auto& kv : swapped) {
          auto& c = kv.second;
          for (std::size_t i = 0; i + 1 < c.size(); ++i)
            c[i] = c[i] == p.idx() ? q.idx() : (c[i] == q.idx() ? p.idx() : c[i]);
          const std::uint32_t flag = c.back();
          c.pop_back();
          std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
          c.push_back(flag);
        }
        EXPECT_EQ(swapped, cycles);
        ++tested;
      }
    }
  EXPECT_GT(tested, 100);
}

TEST(TopologyOperators, ExchangeRefusesThinTubeAndBoundary)
{
  // Cylinder with 3 faces around: the end faces of an axial edge share vertices (thin tube).
  SimplexMesh tube = cylinder(1.0, 2.0, 3, 4);
  EXPECT_VALID(tube);
  int refused_shared = 0;
  for (VertexId v : tube.vertices())
    for (int s = 0; s < 3; ++s) {
      const DartId d = SimplexMesh::dart(v, s);
      const FaceId ep = tube.faceOf(SimplexMesh::rotCcw(d)), eq = tube.faceOf(SimplexMesh::rotCcw(tube.twin(d)));
      bool share = ep == eq;
      for (VertexId a : tube.faceVertices(ep))
        for (VertexId b : tube.faceVertices(eq))
          share = share || a == b;
      const bool boundary = tube.isBoundary(tube.faceOf(d)) || tube.isBoundary(tube.faceOf(tube.twin(d))) ||
                            tube.isBoundary(ep) || tube.isBoundary(eq);
      if (share || boundary) {
        const MeshSnapshot before(tube);
        EXPECT_FALSE(canExchangeEdge(tube, d));
        EXPECT_FALSE(exchangeEdge(tube, d).isValid());
        EXPECT_TRUE(MeshSnapshot(tube) == before);
        refused_shared += share;
      }
    }
  EXPECT_GT(refused_shared, 0);
}

// ---------------------------------------------------------------------------------------------
// Predicates false => nothing changes
// ---------------------------------------------------------------------------------------------

TEST(TopologyOperators, PredicatesFalseChangeNothing)
{
  SimplexMesh m = geodesicSphere(3);
  std::mt19937 rng(3);
  for (int i = 0; i < 150; ++i)
    randomInsert(m, rng); // irregular mesh with triangles and quads
  ASSERT_TRUE(validate(m).ok());
  int refused_insert = 0, refused_remove = 0, refused_exchange = 0;
  for (int t = 0; t < 3000; ++t) {
    const DartId a = randomDart(m, rng), b = randomDart(m, rng);
    const MeshSnapshot before(m);
    if (!canInsertEdge(m, a, b)) {
      EXPECT_FALSE(insertEdge(m, a, b, Vec3{0, 0, 0}, Vec3{1, 1, 1}).isValid());
      EXPECT_TRUE(MeshSnapshot(m) == before);
      ++refused_insert;
    }
    if (!canInsertEdge(m, a, a)) {
      EXPECT_FALSE(insertEdge(m, a, a, Vec3{0, 0, 0}, Vec3{1, 1, 1}).isValid());
      EXPECT_TRUE(MeshSnapshot(m) == before);
    }
    if (!canRemoveEdge(m, a)) {
      EXPECT_FALSE(removeEdge(m, a).isValid());
      EXPECT_TRUE(MeshSnapshot(m) == before);
      ++refused_remove;
    }
    if (!canExchangeEdge(m, a)) {
      EXPECT_FALSE(exchangeEdge(m, a, EdgeTurn::CounterClockwise).isValid());
      EXPECT_FALSE(exchangeEdge(m, a, EdgeTurn::Clockwise).isValid());
      EXPECT_TRUE(MeshSnapshot(m) == before);
      ++refused_exchange;
    }
  }
  EXPECT_GT(refused_insert, 0);
  EXPECT_GT(refused_remove, 0);
  EXPECT_GT(refused_exchange, 0);
  // Boundary faces may not be split.
  SimplexMesh plane = planePatch(2.0, 2.0, 4, 4);
  for (FaceId f : plane.faces())
    if (plane.isBoundary(f)) {
      const auto darts = plane.faceDarts(f);
      const MeshSnapshot before(plane);
      EXPECT_FALSE(canInsertEdge(plane, darts[0], darts[2]));
      EXPECT_FALSE(insertEdge(plane, darts[0], darts[2], Vec3{0, 0, 0}, Vec3{0, 0, 0}).isValid());
      EXPECT_TRUE(MeshSnapshot(plane) == before);
    }
}

// ---------------------------------------------------------------------------------------------
// Random sequences
// ---------------------------------------------------------------------------------------------

TEST(TopologyOperators, ThousandRandomOperations)
{
  SimplexMesh m = geodesicSphere(3);
  std::mt19937 rng(20240607);
  int inserts = 0, removes = 0, exchanges = 0;
  for (int step = 0; step < 1000; ++step) {
    const int op = std::uniform_int_distribution<int>(0, 2)(rng);
    const Counts c0 = counts(m);
    long dv = 0, de = 0, df = 0;
    bool done = false;
    if (op == 0 || m.numVertices() < 60) {
      done = randomInsert(m, rng).isValid();
      dv = 2, de = 3, df = 1;
      inserts += done;
    }
    else if (op == 1) {
      for (int t = 0; t < 50 && !done; ++t) {
        const DartId d = randomDart(m, rng);
        if (canRemoveEdge(m, d))
          done = removeEdge(m, d).isValid();
      }
      dv = -2, de = -3, df = -1;
      removes += done;
    }
    else {
      const EdgeTurn turn = std::uniform_int_distribution<int>(0, 1)(rng) ? EdgeTurn::Clockwise : EdgeTurn::CounterClockwise;
      for (int t = 0; t < 50 && !done; ++t) {
        const DartId d = randomDart(m, rng);
        if (canExchangeEdge(m, d))
          done = exchangeEdge(m, d, turn).isValid();
      }
      exchanges += done;
    }
    const Counts c1 = counts(m);
    if (done) {
      ASSERT_EQ(c1.v - c0.v, dv) << "step " << step << " op " << op;
      ASSERT_EQ(c1.e - c0.e, de) << "step " << step << " op " << op;
      ASSERT_EQ(c1.f - c0.f, df) << "step " << step << " op " << op;
    }
    else {
      ASSERT_EQ(c1.v, c0.v) << "step " << step;
    }
    const auto report = validate(m);
    ASSERT_TRUE(report.ok()) << "step " << step << " op " << op << "\n" << report.str();
    ASSERT_EQ(report.topology.genus, 0) << "step " << step;
    ASSERT_EQ(report.topology.components, 1u) << "step " << step;
  }
  EXPECT_GT(inserts, 200);
  EXPECT_GT(removes, 200);
  EXPECT_GT(exchanges, 200);
}

TEST(TopologyOperators, OrientationStaysOutwardOnSphere)
{
  // Random inserts (random faces, splitFace's cut and on-surface placement).
  const double R = 2.0;
  const Vec3 c{0.5, -0.25, 1.0};
  SimplexMesh m = geodesicSphere(3, R, c);
  std::mt19937 rng(5);
  for (int step = 0; step < 300; ++step) {
    // splitFace(): insertEdge across the face, new vertices placed with edgeMidpointOnSurface();
    // every other split also runs the equalising exchanges.
    const FaceId f = randomSurfaceFace(m, rng);
    ASSERT_EQ(splitFace(m, f, step % 2 == 0).size(), 2u);
  }
  EXPECT_VALID(m);
  EXPECT_GT(signedVolume(m), 0.0);
  SimplexGeometry g;
  computeGeometry(m, g);
  double worst_radius_error = 0.0;
  for (VertexId v : m.vertices()) {
    EXPECT_GT(dot(g.normal[v.idx()], m.position(v) - c), 0.0) << "vertex " << v.idx();
    worst_radius_error = std::max(worst_radius_error, std::abs(norm(m.position(v) - c) - R));
  }
  EXPECT_LT(worst_radius_error, 0.01 * R) << "on-surface placement should stay close to the sphere";
}

TEST(TopologyOperators, OpenMeshesStayValid)
{
  std::vector<SimplexMesh> meshes = {planePatch(3.0, 2.0, 8, 6), cylinder(1.0, 3.0, 12, 6)};
  std::mt19937 rng(99);
  for (SimplexMesh& m : meshes) {
    const std::size_t holes = m.numBoundaryFaces();
    int contour_inserts = 0, contour_removes = 0;
    for (int step = 0; step < 400; ++step) {
      const int op = std::uniform_int_distribution<int>(0, 2)(rng);
      if (op == 0) {
        const FaceId f = randomSurfaceFace(m, rng);
        const auto darts = m.faceDarts(f);
        const std::size_t i = std::uniform_int_distribution<std::size_t>(0, darts.size() - 1)(rng);
        const std::size_t j = (i + darts.size() / 2) % darts.size();
        const bool across_contour =
            m.isBoundary(m.faceOf(m.twin(darts[i]))) || m.isBoundary(m.faceOf(m.twin(darts[j])));
        const std::size_t contour_degree = across_contour ? 1 : 0;
        (void)contour_degree;
        const DartId xy = insertEdge(m, darts[i], darts[j], edgeMidpointOnSurface(m, darts[i]),
                                     edgeMidpointOnSurface(m, darts[j]));
        ASSERT_TRUE(xy.isValid());
        if (across_contour) {
          ++contour_inserts;
          EXPECT_TRUE(m.isBoundaryVertex(SimplexMesh::vertexOf(xy)) || m.isBoundaryVertex(m.headOf(xy)));
        }
      }
      else if (op == 1) {
        for (int t = 0; t < 30; ++t) {
          const DartId d = randomDart(m, rng);
          const bool on_contour = m.isBoundary(m.faceOf(d)) || m.isBoundary(m.faceOf(m.twin(d)));
          if (on_contour) {
            EXPECT_FALSE(canRemoveEdge(m, d)) << "an edge on the contour must not be removed";
          }
          if (canRemoveEdge(m, d)) {
            const bool far_contour = m.isBoundary(m.faceOf(SimplexMesh::rotCcw(d))) ||
                                     m.isBoundary(m.faceOf(SimplexMesh::rotCcw(m.twin(d))));
            ASSERT_TRUE(removeEdge(m, d).isValid());
            contour_removes += far_contour;
            break;
          }
        }
      }
      else {
        for (int t = 0; t < 30; ++t) {
          const DartId d = randomDart(m, rng);
          if (canExchangeEdge(m, d)) {
            ASSERT_TRUE(exchangeEdge(m, d).isValid());
            break;
          }
        }
      }
      const auto report = validate(m);
      ASSERT_TRUE(report.ok()) << "step " << step << "\n" << report.str();
      ASSERT_EQ(m.numBoundaryFaces(), holes);
    }
    EXPECT_GT(contour_inserts, 0);
    EXPECT_GE(contour_removes, 0);
  }
}

TEST(TopologyOperators, ContourGainsAndLosesAVertex)
{
  SimplexMesh m = planePatch(2.0, 2.0, 5, 5);
  FaceId hole;
  for (FaceId f : m.faces())
    if (m.isBoundary(f))
      hole = f;
  ASSERT_TRUE(hole.isValid());
  const int contour = m.faceDegree(hole);
  // A surface face with an edge on the contour.
  for (DartId h : m.faceDarts(hole)) {
    const DartId a = m.twin(h); // surface side
    const FaceId f = m.faceOf(a);
    if (m.isBoundary(f))
      continue;
    const auto darts = m.faceDarts(f);
    const std::size_t i = static_cast<std::size_t>(std::find(darts.begin(), darts.end(), a) - darts.begin());
    const DartId b = darts[(i + darts.size() / 2) % darts.size()];
    const auto cycles = faceCycles(m);
    const DartId xy = insertEdge(m, a, b, edgeMidpointOnSurface(m, a), edgeMidpointOnSurface(m, b));
    ASSERT_TRUE(xy.isValid());
    EXPECT_EQ(m.faceDegree(hole), contour + (m.isBoundary(m.faceOf(m.twin(b))) ? 2 : 1));
    EXPECT_TRUE(m.isBoundaryVertex(SimplexMesh::vertexOf(xy)));
    EXPECT_VALID(m);
    ASSERT_TRUE(removeEdge(m, xy).isValid());
    EXPECT_EQ(m.faceDegree(hole), contour);
    EXPECT_EQ(faceCycles(m), cycles);
    EXPECT_VALID(m);
    break;
  }
}
