#include "support/fixtures.h"
#include "support/mesh_snapshot.h"

#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/topology_operators.h>

#include <random>

using namespace pcl_simplex;

namespace {

void
expectValidMetrics(const SimplexMesh& m, const std::vector<std::array<double, 3>>& eps)
{
  for (VertexId v : m.vertices()) {
    const auto& e = eps[v.idx()];
    const bool contour = m.isBoundaryVertex(v);
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(std::isfinite(e[k])) << "vertex " << v.idx();
      if (!contour) {
        EXPECT_GE(e[k], kMinReferenceEps - 1e-15) << "vertex " << v.idx();
        EXPECT_LE(e[k], kMaxReferenceEps + 1e-15) << "vertex " << v.idx();
      }
    }
    EXPECT_NEAR(e[0] + e[1] + e[2], 1.0, 1e-12) << "vertex " << v.idx();
  }
}

/** Geodesic sphere scaled to the ellipsoid (x/3)^2 + y^2 + z^2 = 1. */
SimplexMesh
ellipsoid(int n)
{
  SimplexMesh m = geodesicSphere(n);
  for (VertexId v : m.vertices()) {
    Vec3 p = m.position(v);
    p.x *= 3.0;
    m.setPosition(v, p);
  }
  return m;
}

Vec3
projectOnEllipsoid(const Vec3& p)
{
  return p / std::sqrt(p.x * p.x / 9.0 + p.y * p.y + p.z * p.z);
}

/** Mean length of the edges with both endpoints at |x| > 2.5 (the tips); count of tip vertices. */
double
tipEdgeLength(const SimplexMesh& m, int& tip_vertices)
{
  double sum = 0.0;
  int count = 0;
  tip_vertices = 0;
  for (VertexId v : m.vertices()) {
    if (std::abs(m.position(v).x) > 2.5)
      ++tip_vertices;
    for (int i = 0; i < 3; ++i) {
      const VertexId w = m.neighbor(v, i);
      if (v < w && std::abs(m.position(v).x) > 2.5 && std::abs(m.position(w).x) > 2.5) {
        sum += norm(m.position(v) - m.position(w));
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : 0.0;
}

/** Tangential-only relaxation on the ellipsoid with metric adaptation every 10 steps. */
SimplexMesh
relaxOnEllipsoid(double gamma, int steps)
{
  SimplexMesh m = ellipsoid(5);
  Deformer deformer(m);
  DeformationParams params;
  params.alpha = 0.3;
  params.beta = 0.0;
  params.constraint = ShapeConstraint::NormalDiscontinuity;
  params.rigidity = 1;
  deformer.setParams(params);
  SimplexGeometry g;
  for (int it = 0; it < steps; ++it) {
    if (it % 10 == 0) {
      computeGeometry(m, g);
      adaptReferenceMetrics(m, g, gamma);
    }
    deformer.step();
    for (VertexId v : m.vertices())
      m.setPosition(v, projectOnEllipsoid(m.position(v)));
  }
  return m;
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

/** A surface face of the plane patch far from its contour. */
FaceId
centralFace(const SimplexMesh& m)
{
  FaceId best;
  double best_d = 1e300;
  for (FaceId f : m.faces()) {
    if (m.isBoundary(f))
      continue;
    bool touches = false;
    for (VertexId v : m.faceVertices(f))
      touches = touches || m.isBoundaryVertex(v);
    const double d = norm(faceCentroid(m, f));
    if (!touches && d < best_d) {
      best_d = d;
      best = f;
    }
  }
  return best;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Reference metrics
// ---------------------------------------------------------------------------------------------

TEST(Adaptation, ProjectReferenceMetricsKeepsBoundsAndSum)
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 3.0);
  for (int t = 0; t < 2000; ++t) {
    const std::array<double, 3> e{{u(rng), u(rng), u(rng)}};
    const auto p = projectReferenceMetrics(e);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p[k], kMinReferenceEps);
      EXPECT_LE(p[k], kMaxReferenceEps);
    }
    EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-14);
  }
  const std::array<double, 3> inside{{0.2, 0.3, 0.5}};
  EXPECT_EQ(projectReferenceMetrics(inside), inside);
  const auto nan = projectReferenceMetrics({{std::nan(""), 0.5, 0.5}});
  for (double x : nan)
    EXPECT_TRUE(std::isfinite(x));
}

TEST(Adaptation, GammaZeroLeavesMetricsUnchanged)
{
  SimplexMesh m = ellipsoid(4);
  SimplexGeometry g;
  computeGeometry(m, g);
  const SolverState state = SolverState::of(m);
  for (VertexId v : m.vertices())
    state.reference_eps[v] = {{0.2, 0.3, 0.5}};
  const auto before = state.reference_eps.vector();
  adaptReferenceMetrics(m, g, 0.0);
  EXPECT_EQ(state.reference_eps.vector(), before);
  EXPECT_THROW(adaptReferenceMetrics(m, g, -0.1), InvalidInputError);
  EXPECT_THROW(adaptReferenceMetrics(m, g, std::nan("")), InvalidInputError);
  SimplexGeometry small;
  small.resize(3);
  EXPECT_THROW(adaptReferenceMetrics(m, small, 0.1), InvalidInputError);
}

TEST(Adaptation, SphereKeepsUniformMetrics)
{
  // Every vertex has the same H: delta = 0, the metrics stay at 1/3.
  SimplexMesh m = geodesicSphere(4, 3.0);
  SimplexGeometry g;
  computeGeometry(m, g);
  const SolverState state = SolverState::of(m);
  for (int i = 0; i < 10; ++i)
    adaptReferenceMetrics(m, g, 0.25);
  for (VertexId v : m.vertices())
    for (double e : state.reference_eps[v])
      EXPECT_NEAR(e, 1.0 / 3.0, 1e-9);
}

TEST(Adaptation, MetricsFollowCurvatureOnEllipsoid)
{
  // On the ellipsoid, |H| grows toward the tips: each vertex's largest reference metric must
  // point to its neighbour closest to a tip (largest |x|), and the metrics stay in range.
  SimplexMesh m = ellipsoid(5);
  SimplexGeometry g;
  computeGeometry(m, g);
  const SolverState state = SolverState::of(m);
  for (int i = 0; i < 20; ++i)
    adaptReferenceMetrics(m, g, 0.15);
  expectValidMetrics(m, state.reference_eps.vector());
  int agree = 0, tested = 0;
  for (VertexId v : m.vertices()) {
    const double x = std::abs(m.position(v).x);
    if (x < 0.5 || x > 2.7)
      continue; // flat-ish middle band and the umbilic tips are ambiguous
    const auto& e = state.reference_eps[v];
    const int kmax = static_cast<int>(std::max_element(e.begin(), e.end()) - e.begin());
    int kfar = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(m.position(m.neighbor(v, k)).x) > std::abs(m.position(m.neighbor(v, kfar)).x))
        kfar = k;
    agree += kmax == kfar;
    ++tested;
  }
  EXPECT_GT(agree, 0.8 * tested) << agree << " of " << tested;
}

TEST(Adaptation, RaisesVertexDensityAtEllipsoidTips)
{
  int tips_uniform = 0, tips_adapted = 0;
  const SimplexMesh uniform = relaxOnEllipsoid(0.0, 200);
  const SimplexMesh adapted = relaxOnEllipsoid(0.1, 200);
  const double edge_uniform = tipEdgeLength(uniform, tips_uniform);
  const double edge_adapted = tipEdgeLength(adapted, tips_adapted);
  EXPECT_VALID(adapted);
  ASSERT_GT(edge_uniform, 0.0);
  ASSERT_GT(edge_adapted, 0.0);
  EXPECT_LT(edge_adapted, 0.8 * edge_uniform) << "tip edge length gamma=0.1: " << edge_adapted
                                              << ", gamma=0: " << edge_uniform;
  EXPECT_GT(tips_adapted, tips_uniform);
  std::cout << "tip edge length: gamma 0 " << edge_uniform << " (" << tips_uniform << " tip vertices), gamma 0.1 "
            << edge_adapted << " (" << tips_adapted << ")\n";
}

TEST(Adaptation, NoNaNOnFlatAndCurvedMeshes)
{
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<SimplexMesh> meshes;
  meshes.push_back(planePatch(2.0, 2.0, 10, 10));
  SimplexMesh noisy_plane = planePatch(2.0, 2.0, 10, 10);
  for (VertexId v : noisy_plane.vertices()) {
    Vec3 p = noisy_plane.position(v);
    p.z += 1e-9 * noise(rng); // almost flat: |H| ~ 1e-8, relative variations of order 1
    noisy_plane.setPosition(v, p);
  }
  meshes.push_back(noisy_plane);
  meshes.push_back(geodesicSphere(4));
  SimplexMesh noisy_sphere = geodesicSphere(4);
  for (VertexId v : noisy_sphere.vertices())
    noisy_sphere.setPosition(v, noisy_sphere.position(v) * (1.0 + 0.02 * noise(rng)));
  meshes.push_back(noisy_sphere);
  for (double gamma : {0.03, 0.1, 0.25}) {
    for (const SimplexMesh& base : meshes) {
      SimplexMesh m = base;
      const SolverState state = SolverState::of(m);
      const auto contour_before = state.reference_eps.vector();
      Deformer deformer(m);
      DeformationParams params;
      params.constraint = ShapeConstraint::NormalDiscontinuity;
      params.beta = 0.0;
      deformer.setParams(params);
      SimplexGeometry g;
      for (int it = 0; it < 60; ++it) {
        if (it % 10 == 0) {
          computeGeometry(m, g);
          adaptReferenceMetrics(m, g, gamma);
          expectValidMetrics(m, state.reference_eps.vector());
        }
        ASSERT_NO_THROW(deformer.step());
      }
      for (VertexId v : m.vertices()) {
        ASSERT_TRUE(isFinite(m.position(v)));
        if (m.isBoundaryVertex(v)) { // contour vertices keep the (1/2, 1/2, 0) pattern
          EXPECT_EQ(state.reference_eps[v], contour_before[v.idx()]);
        }
      }
    }
  }
}

TEST(Adaptation, FlatPlaneKeepsUniformMetrics)
{
  SimplexMesh m = planePatch(2.0, 2.0, 8, 8);
  SimplexGeometry g;
  computeGeometry(m, g);
  const SolverState state = SolverState::of(m);
  const auto before = state.reference_eps.vector();
  for (int i = 0; i < 5; ++i)
    adaptReferenceMetrics(m, g, 0.25);
  EXPECT_EQ(state.reference_eps.vector(), before) << "H = 0 everywhere: the guard must give delta = 0";
}

// ---------------------------------------------------------------------------------------------
// Criterion
// ---------------------------------------------------------------------------------------------

TEST(Adaptation, FaceElongation)
{
  const SimplexMesh plane = planePatch(2.0, 2.0, 8, 8);
  const FaceId f = centralFace(plane);
  ASSERT_TRUE(f.isValid());
  const double round = faceElongation(plane, f);
  EXPECT_GE(round, 1.0);
  EXPECT_LT(round, 1.3);
  SimplexMesh stretched = plane;
  for (VertexId v : stretched.vertices()) {
    Vec3 p = stretched.position(v);
    p.x *= 3.0;
    stretched.setPosition(v, p);
  }
  EXPECT_GT(faceElongation(stretched, f), 2.0); // the hexagons of planePatch are 1.2 : 1 in y
  for (FaceId h : stretched.faces())
    EXPECT_LE(faceElongation(stretched, h), 10.0);
}

TEST(Adaptation, CriterionSmallForFlatFittedRoundFaces)
{
  const SimplexMesh plane = planePatch(2.0, 2.0, 8, 8);
  SimplexGeometry g;
  computeGeometry(plane, g);
  const FaceId f = centralFace(plane);
  const double area = faceArea(plane, f);
  const std::vector<double> fitted(plane.vertexCapacity(), 0.0);
  const double flat = faceRefinementCriterion(plane, g, f, fitted, 0.1);
  EXPECT_GE(flat, 0.0);
  EXPECT_LT(flat, 0.3 * area) << "only the (small) elongation term contributes";
  // The same face far from the data.
  std::vector<double> far = fitted;
  for (VertexId v : plane.faceVertices(f))
    far[v.idx()] = 0.2;
  EXPECT_GT(faceRefinementCriterion(plane, g, f, far, 0.1), flat + 1.5 * area);
  // No data (-1) counts as no evidence.
  const std::vector<double> none(plane.vertexCapacity(), -1.0);
  EXPECT_NEAR(faceRefinementCriterion(plane, g, f, none, 0.1), flat, 1e-15);
  // Boundary faces score 0.
  for (FaceId h : plane.faces())
    if (plane.isBoundary(h)) {
      EXPECT_EQ(faceRefinementCriterion(plane, g, h, far, 0.1), 0.0);
    }
  // A curved face of similar area scores more than the flat one.
  const SimplexMesh sphere = geodesicSphere(3, 0.4);
  SimplexGeometry gs;
  computeGeometry(sphere, gs);
  const auto c = refinementCriterion(sphere, gs, {}, 0.1);
  for (FaceId h : sphere.faces()) {
    const double a = faceArea(sphere, h);
    EXPECT_GT(c[h.idx()] / a, flat / area + 0.5) << "face " << h.idx();
  }
}

TEST(Adaptation, CountFacesAboveAndRegion)
{
  SimplexMesh sphere = geodesicSphere(3);
  SimplexGeometry g;
  computeGeometry(sphere, g);
  const auto c = refinementCriterion(sphere, g, {}, 0.0);
  EXPECT_EQ(countFacesAbove(sphere, c, -1.0), sphere.numSurfaceFaces());
  EXPECT_EQ(countFacesAbove(sphere, c, 1e9), 0u);
  RefinementRegion box;
  box.use_box = true;
  box.box_min = {0.0, -2.0, -2.0};
  box.box_max = {2.0, 2.0, 2.0};
  const std::size_t half = countFacesAbove(sphere, c, -1.0, box);
  EXPECT_GT(half, sphere.numSurfaceFaces() / 3);
  EXPECT_LT(half, 2 * sphere.numSurfaceFaces() / 3);
  RefinementRegion mask;
  mask.face_mask = sphere.faceProperty<std::uint8_t>("f:test_mask", 0);
  mask.face_mask[FaceId(0)] = mask.face_mask[FaceId(5)] = 1;
  EXPECT_EQ(countFacesAbove(sphere, c, -1.0, mask), 2u);
}

// ---------------------------------------------------------------------------------------------
// Placement and splitFace
// ---------------------------------------------------------------------------------------------

TEST(Adaptation, EdgeMidpointOnSurface)
{
  const double R = 1.5;
  const SimplexMesh sphere = geodesicSphere(3, R);
  double worst = 0.0, worst_flat = 0.0;
  for (VertexId v : sphere.vertices())
    for (int s = 0; s < 3; ++s) {
      const DartId d = SimplexMesh::dart(v, s);
      const Vec3 p = edgeMidpointOnSurface(sphere, d);
      const Vec3 flat = 0.5 * (sphere.position(v) + sphere.position(sphere.neighbor(v, s)));
      worst = std::max(worst, std::abs(norm(p) - R));
      worst_flat = std::max(worst_flat, std::abs(norm(flat) - R));
    }
  EXPECT_LT(worst, 1e-3 * R);
  EXPECT_LT(worst, 0.1 * worst_flat);
  // Plane: the midpoint itself.
  const SimplexMesh plane = planePatch(2.0, 2.0, 6, 6);
  for (VertexId v : plane.vertices()) {
    const DartId d = SimplexMesh::dart(v, 0);
    const Vec3 p = edgeMidpointOnSurface(plane, d);
    const Vec3 flat = 0.5 * (plane.position(v) + plane.position(plane.neighbor(v, 0)));
    EXPECT_LT(norm(p - flat), 1e-12);
  }
  // Cylinder contour edges: on the end circles.
  const SimplexMesh tube = cylinder(1.0, 2.0, 16, 4);
  int contour_edges = 0;
  for (FaceId f : tube.faces())
    if (tube.isBoundary(f))
      for (DartId d : tube.faceDarts(f)) {
        const Vec3 p = edgeMidpointOnSurface(tube, d);
        EXPECT_NEAR(std::hypot(p.x, p.y), 1.0, 1e-9);
        ++contour_edges;
      }
  EXPECT_GT(contour_edges, 0);
}

TEST(Adaptation, SplitFaceDegreesAndCounts)
{
  const SimplexMesh base = geodesicSphere(3);
  for (FaceId f : base.faces()) {
    SimplexMesh m = base;
    const int k = m.faceDegree(f);
    const std::size_t v0 = m.numVertices(), f0 = m.numFaces();
    const auto added = splitFace(m, f, false);
    ASSERT_EQ(added.size(), 2u);
    EXPECT_EQ(m.numVertices(), v0 + 2);
    EXPECT_EQ(m.numFaces(), f0 + 1);
    EXPECT_VALID(m);
    const DartId xy = SimplexMesh::dart(added[0], m.slotOfNeighbor(added[0], added[1]));
    const int d1 = m.faceDegree(m.faceOf(xy)), d2 = m.faceDegree(m.faceOf(m.twin(xy)));
    EXPECT_EQ(std::min(d1, d2), k / 2 + 2);
    EXPECT_EQ(std::max(d1, d2), (k + 1) / 2 + 2);
    for (VertexId v : added)
      EXPECT_NEAR(norm(m.position(v)), 1.0, 1e-3);
  }
  // Small faces: triangle and square.
  SimplexMesh tet = pcl_simplex::test::tetrahedron();
  const auto added = splitFace(tet, FaceId(0));
  EXPECT_EQ(added.size(), 2u);
  EXPECT_VALID(tet);
  // Boundary faces are not split.
  SimplexMesh plane = planePatch(2.0, 2.0, 4, 4);
  for (FaceId f : plane.faces())
    if (plane.isBoundary(f)) {
      EXPECT_TRUE(splitFace(plane, f).empty());
    }
}

TEST(Adaptation, SplitFaceCutsAcrossTheLongAxis)
{
  SimplexMesh plane = planePatch(2.0, 2.0, 8, 8);
  for (VertexId v : plane.vertices()) {
    Vec3 p = plane.position(v);
    p.x *= 3.0;
    plane.setPosition(v, p);
  }
  const FaceId f = centralFace(plane);
  const double before = faceElongation(plane, f);
  // Lengths of the candidate cuts between the midpoints of opposite edges.
  const auto darts = plane.faceDarts(f);
  ASSERT_EQ(darts.size(), 6u);
  double shortest = 1e300, longest = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const DartId a = darts[i], b = darts[i + 3];
    const Vec3 ma = 0.5 * (plane.position(SimplexMesh::vertexOf(a)) + plane.position(plane.headOf(a)));
    const Vec3 mb = 0.5 * (plane.position(SimplexMesh::vertexOf(b)) + plane.position(plane.headOf(b)));
    shortest = std::min(shortest, norm(ma - mb));
    longest = std::max(longest, norm(ma - mb));
  }
  ASSERT_GT(longest, 1.2 * shortest);
  const auto added = splitFace(plane, f, false);
  ASSERT_EQ(added.size(), 2u);
  EXPECT_VALID(plane);
  const DartId xy = SimplexMesh::dart(added[0], plane.slotOfNeighbor(added[0], added[1]));
  const double cut = norm(plane.position(added[1]) - plane.position(added[0]));
  EXPECT_NEAR(cut, shortest, 1e-12) << "the shortest cut crosses the long axis (longest: " << longest << ")";
  EXPECT_LT(faceElongation(plane, plane.faceOf(xy)), before);
  EXPECT_LT(faceElongation(plane, plane.faceOf(plane.twin(xy))), before);
}

TEST(Adaptation, EqualizeFaceDegreesReducesEnergy)
{
  SimplexMesh m = geodesicSphere(3);
  std::mt19937 rng(8);
  for (int i = 0; i < 60; ++i)
    splitFace(m, randomSurfaceFace(m, rng), false);
  auto energy = [](const SimplexMesh& mesh) {
    long e = 0;
    for (FaceId f : mesh.faces())
      e += (mesh.faceDegree(f) - 6) * (mesh.faceDegree(f) - 6);
    return e;
  };
  const long before = energy(m);
  std::vector<FaceId> all;
  for (FaceId f : m.faces())
    all.push_back(f);
  const std::size_t done = equalizeFaceDegrees(m, all, 1000);
  EXPECT_GT(done, 0u);
  EXPECT_LE(energy(m), before - 2 * static_cast<long>(done));
  EXPECT_VALID(m);
  SimplexGeometry g;
  computeGeometry(m, g);
  for (VertexId v : m.vertices()) {
    EXPECT_GT(dot(g.normal[v.idx()], m.position(v)), 0.0) << "vertex " << v.idx();
    EXPECT_NEAR(norm(m.position(v)), 1.0, 5e-3);
  }
  EXPECT_GT(signedVolume(m), 0.0);
}

// ---------------------------------------------------------------------------------------------
// refine / coarsen
// ---------------------------------------------------------------------------------------------

TEST(Adaptation, RefineTerminatesOnNoisyDataAndRespectsMaxVertices)
{
  for (std::size_t max_vertices : {std::size_t(400), std::size_t(8000)}) {
    SimplexMesh m = geodesicSphere(3);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> dist(0.0, 0.1);
    std::vector<double> distance;
    SimplexGeometry g;
    int passes = 0;
    std::size_t total_split = 0;
    RefineResult r;
    for (; passes < 100; ++passes) {
      // Noisy data: a fresh random distance (10 % without data) for every vertex slot at every pass.
      distance.assign(m.vertexCapacity(), 0.0);
      for (double& d : distance)
        d = std::uniform_int_distribution<int>(0, 9)(rng) == 0 ? -1.0 : dist(rng);
      computeGeometry(m, g);
      const auto c = refinementCriterion(m, g, distance, 0.05);
      r = refine(m, c, 0.02, max_vertices);
      ASSERT_LE(m.numVertices(), max_vertices);
      ASSERT_EQ(r.new_vertices.size(), 2 * r.faces_split);
      for (VertexId v : r.new_vertices)
        ASSERT_TRUE(m.isAlive(v));
      total_split += r.faces_split;
      const auto report = validate(m);
      ASSERT_TRUE(report.ok()) << "pass " << passes << "\n" << report.str();
      if (r.faces_split == 0)
        break;
    }
    EXPECT_LT(passes, 100) << "refinement did not terminate";
    EXPECT_GT(total_split, 0u);
    if (max_vertices == 400) {
      EXPECT_TRUE(r.vertex_limit_reached);
      EXPECT_GE(m.numVertices(), 399u) << "the budget should be used when faces stay above threshold";
    }
    else {
      EXPECT_FALSE(r.vertex_limit_reached);
      EXPECT_EQ(r.faces_above, 0u) << "converged: no face above threshold";
    }
    std::cout << "max_vertices " << max_vertices << ": " << passes << " passes, " << m.numVertices() << " vertices\n";
  }
}

TEST(Adaptation, RefineSkipsFacesChangedInTheSamePass)
{
  SimplexMesh m = geodesicSphere(3);
  const std::vector<double> all_high(m.faceCapacity(), 1.0);
  const std::size_t faces = m.numSurfaceFaces();
  const RefineResult r = refine(m, all_high, 0.5, 100000);
  EXPECT_EQ(r.faces_above, faces);
  EXPECT_GT(r.faces_split, 0u);
  EXPECT_LT(r.faces_split, faces) << "neighbours of a split face wait for the next pass";
  EXPECT_VALID(m);
}

TEST(Adaptation, RefineRespectsRegion)
{
  SimplexMesh m = geodesicSphere(3);
  const std::vector<double> all_high(m.faceCapacity(), 1.0);
  RefinementRegion box;
  box.use_box = true;
  box.box_min = {0.5, -2.0, -2.0};
  box.box_max = {2.0, 2.0, 2.0};
  const RefineResult r = refine(m, all_high, 0.5, 100000, box);
  EXPECT_GT(r.faces_split, 0u);
  for (VertexId v : r.new_vertices)
    EXPECT_GT(m.position(v).x, 0.2) << "new vertex outside the region";
  EXPECT_VALID(m);
}

TEST(Adaptation, RefineOnOpenMeshes)
{
  for (SimplexMesh m : {planePatch(2.0, 2.0, 6, 6), cylinder(1.0, 2.0, 10, 4)}) {
    const std::size_t holes = m.numBoundaryFaces();
    SimplexGeometry g;
    for (int pass = 0; pass < 4; ++pass) {
      computeGeometry(m, g);
      std::vector<double> c = refinementCriterion(m, g, {}, 0.0);
      for (double& x : c)
        x += 1.0; // refine everything
      refine(m, c, 0.5, 100000);
      EXPECT_VALID(m);
      EXPECT_EQ(m.numBoundaryFaces(), holes);
    }
  }
}

TEST(Adaptation, CurvatureRefinementConvergesOnSphere)
{
  // Refine by curvature only, projecting new vertices onto the sphere (stand-in for deformation):
  // the faces above threshold must vanish.
  SimplexMesh m = geodesicSphere(2);
  SimplexGeometry g;
  std::size_t above = 1;
  for (int pass = 0; pass < 30 && above > 0; ++pass) {
    computeGeometry(m, g);
    const auto c = refinementCriterion(m, g, {}, 0.0);
    above = countFacesAbove(m, c, 0.02);
    const RefineResult r = refine(m, c, 0.02, 20000);
    for (VertexId v : m.vertices())
      m.setPosition(v, normalized(m.position(v)));
    EXPECT_VALID(m);
    if (r.faces_split == 0)
      break;
  }
  EXPECT_EQ(above, 0u);
  EXPECT_GT(signedVolume(m), 0.0);
}

TEST(Adaptation, CoarsenUndoesRefinementOnFlatRegions)
{
  SimplexMesh m = planePatch(2.0, 2.0, 8, 8);
  const std::size_t v0 = m.numVertices();
  std::vector<double> high(m.faceCapacity(), 1.0);
  refine(m, high, 0.5, 100000);
  const std::size_t v1 = m.numVertices();
  ASSERT_GT(v1, v0);
  EXPECT_VALID(m);
  SimplexGeometry g;
  computeGeometry(m, g);
  const std::vector<double> fitted(m.vertexCapacity(), 0.0);
  const auto c = refinementCriterion(m, g, fitted, 0.1);
  const std::size_t removed = coarsen(m, c, 1.0, v0);
  EXPECT_GT(removed, 0u);
  EXPECT_EQ(m.numVertices(), v1 - 2 * removed);
  EXPECT_GE(m.numVertices(), v0);
  EXPECT_VALID(m);
  // A high threshold never coarsens below min_vertices.
  SimplexMesh s = geodesicSphere(3);
  computeGeometry(s, g);
  const auto cs = refinementCriterion(s, g, {}, 0.0);
  coarsen(s, cs, 1e9, 170);
  EXPECT_GE(s.numVertices(), 170u);
  EXPECT_VALID(s);
}

TEST(Adaptation, EquationEightDividesByTheVertexCurvature)
{
  // Delingette (1994) eq. 8-9 on one vertex with |H_i| = 0.5 and neighbours |H| = 1, 2, 3,
  // gamma = 0.15: |Hbar| = 2, delta = (1 - 2, 2 - 2, 3 - 2) / 0.5 = (-2, 0, 2),
  // eps* = 1/3 + 0.15 delta = (1/30, 1/3, 19/30), and from eps~ = 1/3 half a step toward it:
  // (11/60, 1/3, 29/60), inside [0.05, 0.833] so the projection keeps it.
  SimplexMesh m = geodesicSphere(3);
  SimplexGeometry g;
  computeGeometry(m, g);
  const VertexId v(17);
  std::fill(g.mean_curvature.begin(), g.mean_curvature.end(), 1.0);
  g.mean_curvature[v.idx()] = 0.5;
  for (int k = 0; k < 3; ++k)
    g.mean_curvature[m.neighbor(v, k).idx()] = (k + 1.0) * (k == 1 ? -1.0 : 1.0); // |H| matters, not its sign
  adaptReferenceMetrics(m, g, 0.15);
  const auto eps = SolverState::of(m).reference_eps[v];
  EXPECT_NEAR(eps[0], 11.0 / 60.0, 1e-12);
  EXPECT_NEAR(eps[1], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(eps[2], 29.0 / 60.0, 1e-12);
}
