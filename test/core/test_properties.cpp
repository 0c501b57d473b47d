#include "support/fixtures.h"

#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/subdivision.h>
#include <pcl_simplex/core/topology_operators.h>

#include <random>

using namespace pcl_simplex;

TEST(Properties, AddGetRemoveAndDefaults)
{
  SimplexMesh m = geodesicSphere(2);
  VertexProperty<double> w = m.addVertexProperty<double>("v:weight", 2.5);
  ASSERT_TRUE(w);
  EXPECT_EQ(w.vector().size(), m.vertexCapacity());
  for (VertexId v : m.vertices())
    EXPECT_EQ(w[v], 2.5);
  EXPECT_THROW(m.addVertexProperty<double>("v:weight"), InvalidInputError);        // name taken
  EXPECT_THROW(m.vertexProperty<int>("v:weight"), InvalidInputError);              // other type
  EXPECT_FALSE(m.getVertexProperty<int>("v:weight"));                              // typed lookup
  EXPECT_TRUE(m.getVertexProperty<double>("v:weight") == w);                        // same array
  EXPECT_TRUE(m.vertexProperty<double>("v:weight", 7.0) == w);                     // get, not add
  w[VertexId(3)] = -1.0;
  // A copy of the mesh has its own arrays with the same values.
  SimplexMesh copy = m;
  VertexProperty<double> wc = copy.getVertexProperty<double>("v:weight");
  ASSERT_TRUE(wc);
  EXPECT_FALSE(wc == w);
  EXPECT_EQ(wc[VertexId(3)], -1.0);
  wc[VertexId(3)] = 4.0;
  EXPECT_EQ(w[VertexId(3)], -1.0);
  m.removeVertexProperty(w);
  EXPECT_FALSE(w);
  EXPECT_FALSE(m.getVertexProperty<double>("v:weight"));
  FaceProperty<std::uint8_t> f = m.faceProperty<std::uint8_t>("f:flag", 1);
  EXPECT_EQ(f.vector().size(), m.faceCapacity());
  DartProperty<float> d = m.addDartProperty<float>("d:length", 0.5f);
  EXPECT_EQ(d.vector().size(), 3 * m.vertexCapacity());
  EXPECT_VALID(m);
}

namespace {

/** Each element's own handle, as properties (default: the invalid handle). */
struct SelfProperties
{
  VertexProperty<VertexId> vertex;
  FaceProperty<FaceId> face;
  DartProperty<DartId> dart;
  explicit SelfProperties(SimplexMesh& m)
  : vertex(m.addVertexProperty<VertexId>("v:self")), face(m.addFaceProperty<FaceId>("f:self")),
    dart(m.addDartProperty<DartId>("d:self"))
  {
    stamp(m);
  }
  /** Give the new elements (those holding the default) their own handle; count them. */
  std::array<std::size_t, 2> stamp(const SimplexMesh& m) const
  {
    std::array<std::size_t, 2> fresh{{0, 0}};
    for (VertexId v : m.vertices()) {
      if (!vertex[v].isValid()) {
        vertex[v] = v;
        ++fresh[0];
        for (int i = 0; i < 3; ++i) {
          EXPECT_FALSE(dart[SimplexMesh::dart(v, i)].isValid()) << "a new vertex's dart kept an old value";
          dart[SimplexMesh::dart(v, i)] = SimplexMesh::dart(v, i);
        }
      }
    }
    for (FaceId f : m.faces())
      if (!face[f].isValid()) {
        face[f] = f;
        ++fresh[1];
      }
    return fresh;
  }
  /** Every live element holds its own handle. */
  void expectConsistent(const SimplexMesh& m, int step) const
  {
    for (VertexId v : m.vertices()) {
      ASSERT_EQ(vertex[v], v) << "step " << step;
      for (int i = 0; i < 3; ++i)
        ASSERT_EQ(dart[SimplexMesh::dart(v, i)], SimplexMesh::dart(v, i)) << "step " << step;
    }
    for (FaceId f : m.faces())
      ASSERT_EQ(face[f], f) << "step " << step;
  }
};

DartId
randomLiveDart(const SimplexMesh& m, std::mt19937& rng)
{
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(3 * m.vertexCapacity() - 1));
  for (;;) {
    const DartId d(pick(rng));
    if (m.isLiveDart(d))
      return d;
  }
}

} // namespace

TEST(Properties, FollowTheElementsThroughAThousandRandomOperations)
{
  // Insert (face split), remove and exchange edges at random; after each operation the new
  // elements (recycled slots included) must hold the default, and every other element its own
  // handle. The validator runs after every operation (it checks the property sizes too).
  SimplexMesh m = geodesicSphere(3);
  const SelfProperties self(m);
  std::mt19937 rng(20261217);
  std::array<int, 4> done{};
  for (int step = 0; step < 1000; ++step) {
    const int op = m.numVertices() < 80 ? 0 : std::uniform_int_distribution<int>(0, 3)(rng);
    std::size_t expected_vertices = 0, expected_faces = 0;
    bool changed = false;
    for (int t = 0; t < 50 && !changed; ++t) {
      const DartId d = randomLiveDart(m, rng);
      if (op == 0) { // edge insertion between two darts of one face
        if (m.isBoundary(m.faceOf(d)))
          continue;
        const auto darts = m.faceDarts(m.faceOf(d));
        const DartId b = darts[std::uniform_int_distribution<std::size_t>(1, darts.size() - 1)(rng)];
        changed = insertEdge(m, d, b, m.position(SimplexMesh::vertexOf(d)), m.position(SimplexMesh::vertexOf(b))).isValid();
        expected_vertices = 2;
        expected_faces = 1;
      }
      else if (op == 1) {
        changed = canRemoveEdge(m, d) && removeEdge(m, d).isValid();
      }
      else if (op == 2) {
        changed = canExchangeEdge(m, d) && exchangeEdge(m, d, EdgeTurn::CounterClockwise).isValid();
      }
      else { // a refinement split with equalising exchanges
        if (m.isBoundary(m.faceOf(d)))
          continue;
        const std::size_t before = m.numVertices();
        changed = !splitFace(m, m.faceOf(d)).empty();
        expected_vertices = m.numVertices() - before;
        expected_faces = expected_vertices / 2;
      }
    }
    done[static_cast<std::size_t>(op)] += changed;
    const auto report = validate(m);
    ASSERT_TRUE(report.ok()) << "step " << step << " op " << op << "\n" << report.str();
    ASSERT_EQ(report.topology.euler_characteristic, 2) << "step " << step;
    const auto fresh = self.stamp(m);
    ASSERT_EQ(fresh[0], changed ? expected_vertices : 0u) << "step " << step << " op " << op;
    ASSERT_EQ(fresh[1], changed ? expected_faces : 0u) << "step " << step << " op " << op;
    self.expectConsistent(m, step);
    for (FaceId f : m.faces()) { // the allocation-free cycle walks the same darts
      std::vector<DartId> cycle;
      for (DartId d : m.faceCycle(f))
        cycle.push_back(d);
      ASSERT_EQ(cycle, m.faceDarts(f)) << "step " << step << " face " << f.idx();
    }
  }
  for (int op = 0; op < 4; ++op)
    EXPECT_GT(done[static_cast<std::size_t>(op)], 100) << "operator " << op;
  // compact() renumbers: every value moves with its element.
  const IndexMaps maps = m.compact();
  EXPECT_VALID(m);
  for (VertexId v : m.vertices())
    EXPECT_EQ(maps.vertex[self.vertex[v].idx()], v.idx());
  for (FaceId f : m.faces())
    EXPECT_EQ(maps.face[self.face[f].idx()], f.idx());
}

TEST(Properties, SubdivisionCarriesTheParentsValues)
{
  SimplexMesh m = geodesicSphere(2);
  VertexProperty<double> vx = m.addVertexProperty<double>("v:x", -1.0);
  FaceProperty<int> fid = m.addFaceProperty<int>("f:id", -1);
  for (VertexId v : m.vertices())
    vx[v] = m.position(v).x;
  for (FaceId f : m.faces())
    fid[f] = static_cast<int>(f.idx());
  const SimplexMesh s = subdivide(m);
  EXPECT_VALID(s);
  const VertexProperty<double> sx = s.getVertexProperty<double>("v:x");
  const FaceProperty<int> sid = s.getFaceProperty<int>("f:id");
  ASSERT_TRUE(sx);
  ASSERT_TRUE(sid);
  // Each child lies inside its parent's dual triangle, so near the parent: its value is the
  // parent's x, within the parent's edge length of its own x.
  const double edge = meanEdgeLength(m);
  for (VertexId v : s.vertices())
    EXPECT_NEAR(sx[v], s.position(v).x, 1.5 * edge);
  // The old faces keep their ids (each exactly once), the new faces take the default.
  std::vector<int> seen(m.faceCapacity(), 0);
  std::size_t defaults = 0;
  for (FaceId f : s.faces()) {
    if (sid[f] < 0)
      ++defaults;
    else
      ++seen[static_cast<std::size_t>(sid[f])];
  }
  EXPECT_EQ(defaults, m.numEdges());
  for (int c : seen)
    EXPECT_EQ(c, 1);
}
