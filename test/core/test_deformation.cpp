#include "support/fixtures.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/neighborhoods.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/subdivision.h>

#include <chrono>
#include <random>
#include <string>

using namespace pcl_simplex;

namespace {

/** Points uniformly on the ellipsoid surface-ish (normalised Gaussian directions, scaled). */
std::vector<Vec3>
ellipsoidPoints(int count, double a, double b, double c, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < count; ++i) {
    const Vec3 u = normalized(Vec3{g(rng), g(rng), g(rng)});
    pts.push_back({a * u.x, b * u.y, c * u.z});
  }
  return pts;
}

/** First-order distance of p to the ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 = 1: |F| / |grad F|. */
double
ellipsoidDistance(const Vec3& p, double a, double b, double c)
{
  const double F = p.x * p.x / (a * a) + p.y * p.y / (b * b) + p.z * p.z / (c * c) - 1.0;
  const Vec3 grad{2 * p.x / (a * a), 2 * p.y / (b * b), 2 * p.z / (c * c)};
  return std::abs(F) / norm(grad);
}

/** Inputs that make the fit use query (no point set aside). */
ReconstructionInputs
fixedQuery(const ClosestPointQuery& query)
{
  ReconstructionInputs in;
  in.query = &query;
  return in;
}

void
run(Deformer& d, int steps)
{
  for (int i = 0; i < steps; ++i)
    d.step();
}

} // namespace

TEST(Deformation, ConvergesOntoSphereOfAnotherRadius)
{
  const double R = 1.5;
  const std::vector<Vec3> pts = ellipsoidPoints(4000, R, R, R, 1);
  BruteForceClosestPoint data(pts);
  SimplexMesh m = geodesicSphere(4, 2.5);
  Deformer d(m);
  DeformationParams p;
  p.distance = 2.0;
  d.setParams(p);
  d.setData(&data);
  run(d, 200);
  EXPECT_VALID(m);
  double mean = 0.0;
  for (VertexId v : m.vertices())
    mean += std::abs(norm(m.position(v)) - R);
  mean /= m.numVertices();
  EXPECT_LT(mean, 0.01 * R);
}

TEST(Deformation, ConvergesOntoEllipsoidWithDataAttraction)
{
  const double a = 2.0, b = 1.0, c = 0.8;
  const std::vector<Vec3> pts = ellipsoidPoints(6000, a, b, c, 2);
  BruteForceClosestPoint data(pts);
  SimplexMesh m = geodesicSphere(5, 2.4);
  Deformer d(m);
  DeformationParams p;
  p.distance = 1.5;
  p.data_attraction = 1.0;
  d.setParams(p);
  d.setData(&data);
  d.setDataPoints(&pts);
  run(d, 300);
  double mean = 0.0;
  for (VertexId v : m.vertices())
    mean += ellipsoidDistance(m.position(v), a, b, c);
  mean /= m.numVertices();
  EXPECT_LT(mean, 0.01 * c); // below 1 % of the smallest radius
  EXPECT_GT(signedVolume(m), 0.0);
}

TEST(Deformation, NormalContinuityFlattensABump)
{
  auto bumpHeight = [](ShapeConstraint c, int steps) {
    SimplexMesh m = planePatch(4.0, 4.0, 14, 14);
    for (VertexId v : m.vertices()) {
      Vec3 p = m.position(v);
      p.z = m.isBoundaryVertex(v) ? 0.0 : 0.5 * std::exp(-(p.x * p.x + p.y * p.y) / 0.5);
      m.setPosition(v, p);
    }
    Deformer d(m);
    DeformationParams p;
    p.constraint = c;
    d.setParams(p);
    run(d, steps);
    EXPECT_VALID(m);
    double height = 0.0;
    for (VertexId v : m.vertices())
      height = std::max(height, std::abs(m.position(v).z));
    return height;
  };
  const double before = bumpHeight(ShapeConstraint::NormalContinuity, 0);
  const double flattened = bumpHeight(ShapeConstraint::NormalContinuity, 400);
  const double kept = bumpHeight(ShapeConstraint::NormalDiscontinuity, 400);
  EXPECT_LT(flattened, 0.25 * before) << "normal continuity (phi* = 0) must flatten the bump";
  EXPECT_GT(kept, 0.9 * before) << "control: normal discontinuity (phi* = phi) lets the surface bend";
}

TEST(Deformation, MeanCurvatureContinuityKeepsSphereVolume)
{
  auto perturbedSphere = [] {
    SimplexMesh m = geodesicSphere(6, 1.0);
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0.0, 0.005);
    for (VertexId v : m.vertices())
      m.setPosition(v, m.position(v) * (1.0 + g(rng)));
    return m;
  };
  for (ShapeConstraint c : {ShapeConstraint::MeanCurvatureContinuity, ShapeConstraint::NormalContinuity}) {
    SimplexMesh m = perturbedSphere();
    const double v0 = signedVolume(m);
    Deformer d(m);
    DeformationParams p;
    p.constraint = c;
    p.rigidity = 2;
    d.setParams(p);
    run(d, 200);
    const double change = std::abs(signedVolume(m) - v0) / v0;
    if (c == ShapeConstraint::MeanCurvatureContinuity)
      EXPECT_LT(change, 0.01) << "mean-curvature continuity must not shrink the sphere";
    else
      EXPECT_GT(change, 0.01) << "control: normal continuity shrinks a sphere (membrane)";
  }
}

TEST(Deformation, ShapeMemoryRestoresAPerturbedShape)
{
  SimplexMesh m = geodesicSphere(5, 1.0);
  for (VertexId v : m.vertices()) {
    const Vec3 p = m.position(v);
    m.setPosition(v, {1.6 * p.x, p.y, 0.8 * p.z}); // an ellipsoid as the reference shape
  }
  captureReferenceShape(m);
  const SolverState state = SolverState::of(m);
  const std::vector<double> phi0 = state.reference_phi.vector();
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 0.02);
  SimplexGeometry geo;
  for (VertexId v : m.vertices()) {
    computeGeometry(m, geo);
    m.setPosition(v, m.position(v) + g(rng) * vertexGeometry(m, v).normal);
  }
  state.stop();
  auto phiError = [&] {
    computeGeometry(m, geo);
    double e = 0.0;
    for (VertexId v : m.vertices())
      e += std::abs(geo.phi[v.idx()] - phi0[v.idx()]);
    return e / m.numVertices();
  };
  const double before = phiError();
  Deformer d(m);
  DeformationParams p;
  p.constraint = ShapeConstraint::ShapeMemory;
  d.setParams(p);
  run(d, 300);
  EXPECT_LT(phiError(), 0.2 * before);
}

TEST(Deformation, OutliersBeyondDDoNotMoveTheMesh)
{
  const double R = 1.0;
  std::vector<Vec3> surface = ellipsoidPoints(3000, R, R, R, 3);
  std::vector<Vec3> with_outliers = surface;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double D = 0.05;
  for (int i = 0; i < 300; ++i) {
    const Vec3 dir = normalized(Vec3{u(rng), u(rng), u(rng)});
    with_outliers.push_back((R + 4.0 * D + 0.5 * u(rng) * D + 0.5 * D) * dir); // >= 3.5 D off the surface
  }
  auto fit = [&](const std::vector<Vec3>& pts) {
    BruteForceClosestPoint data(pts);
    SimplexMesh m = geodesicSphere(4, 1.02 * R);
    Deformer d(m);
    DeformationParams p;
    p.distance = D;
    p.data_attraction = 1.0;
    d.setParams(p);
    d.setData(&data);
    d.setDataPoints(&pts);
    run(d, 100);
    return m.positions();
  };
  const auto a = fit(surface), b = fit(with_outliers);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i], b[i]) << "vertex " << i;
}

TEST(Deformation, StableAndFiniteForAnyValidParameters)
{
  std::vector<Vec3> pts = ellipsoidPoints(800, 1.5, 1.0, 0.7, 6);
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (Vec3& p : pts)
    p += Vec3{noise(rng), noise(rng), noise(rng)};
  BruteForceClosestPoint data(pts);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    SimplexMesh m = geodesicSphere(3, 2.0);
    Deformer d(m);
    DeformationParams p;
    p.alpha = u01(rng);
    p.beta = u01(rng);
    p.damping = 0.1 + 0.9 * u01(rng);
    p.rigidity = 1 + static_cast<int>(5 * u01(rng));
    p.distance = 0.05 + 2.0 * u01(rng);
    p.data_attraction = 2.0 * u01(rng);
    p.max_step = 0.05 + 0.95 * u01(rng);
    p.constraint = static_cast<ShapeConstraint>(trial % 4);
    d.setParams(p);
    d.setData(&data);
    d.setDataPoints(&pts);
    ASSERT_NO_THROW(run(d, 100)) << "trial " << trial;
    for (VertexId v : m.vertices()) {
      ASSERT_TRUE(isFinite(m.position(v)));
      ASSERT_LT(norm(m.position(v)), 20.0) << "trial " << trial << " exploded: alpha " << p.alpha << " beta " << p.beta << " damping " << p.damping << " rigidity " << p.rigidity << " D " << p.distance << " attraction " << p.data_attraction << " max_step " << p.max_step << " constraint " << trial % 4;
    }
  }
}

TEST(Deformation, DeterministicForAGivenInput)
{
  const std::vector<Vec3> pts = ellipsoidPoints(1000, 1.5, 1.0, 1.0, 7);
  BruteForceClosestPoint data(pts);
  auto fit = [&] {
    SimplexMesh m = geodesicSphere(3, 2.0);
    Deformer d(m);
    DeformationParams p;
    p.distance = 1.0;
    p.data_attraction = 1.0;
    d.setParams(p);
    d.setData(&data);
    d.setDataPoints(&pts);
    run(d, 80);
    return m.positions();
  };
  EXPECT_EQ(fit(), fit());
}

TEST(Deformation, NonFinitePositionStopsWithAnError)
{
  SimplexMesh m = geodesicSphere(2, 1.0);
  Deformer d(m);
  m.setPosition(VertexId(3), {std::nan(""), 0.0, 0.0});
  EXPECT_THROW(d.step(), NumericalError);
}

TEST(Deformation, ParameterValidation)
{
  const auto bad = [](auto change) {
    DeformationParams p;
    change(p);
    EXPECT_THROW(p.validate(), InvalidInputError);
  };
  bad([](DeformationParams& p) { p.alpha = -0.1; });
  bad([](DeformationParams& p) { p.alpha = 0.0; }); // (0, 1]: no internal force is no model
  bad([](DeformationParams& p) { p.alpha = std::nan(""); });
  bad([](DeformationParams& p) { p.beta = 1.5; });
  bad([](DeformationParams& p) { p.damping = 0.0; });
  bad([](DeformationParams& p) { p.damping = 0.05; });
  bad([](DeformationParams& p) { p.rigidity = 0; });
  bad([](DeformationParams& p) { p.distance = -1.0; });
  bad([](DeformationParams& p) { p.max_step = 0.0; });
  bad([](DeformationParams& p) { p.data_attraction = 1e9; });
  EXPECT_NO_THROW(DeformationParams{}.validate());
  EXPECT_EQ(stiffness(0.5), 1.0);
  EXPECT_EQ(stiffness(1.0), 1.0);
  EXPECT_LT(stiffness(2.0), 1e-3);
  EXPECT_LT(stiffness(2.5), 1e-7);
}

TEST(Neighborhoods, RingSizesOnAHexagonalRegion)
{
  const SimplexMesh m = geodesicSphere(8, 1.0);
  const Neighborhoods nb = computeNeighborhoods(m, 3);
  // Away from the 12 pentagons, rings of a honeycomb have 3, 6, 9 vertices.
  std::size_t regular = 0;
  for (VertexId v : m.vertices()) {
    std::array<int, 4> count{};
    for (std::uint32_t k = nb.offsets[v.idx()]; k < nb.offsets[v.idx() + 1]; ++k)
      ++count[nb.distance[k]];
    EXPECT_EQ(count[1], 3);
    if (count[2] == 6 && count[3] == 9)
      ++regular;
  }
  EXPECT_GT(regular, m.numVertices() / 2);
  EXPECT_THROW(computeNeighborhoods(m, -1), InvalidInputError);
}

TEST(Subdivision, QuadruplesVerticesAndKeepsTopology)
{
  for (const SimplexMesh& m : {geodesicSphere(3), torus(2.0, 0.7, 12, 8)}) {
    const SimplexMesh s = subdivide(m);
    EXPECT_VALID(s);
    EXPECT_EQ(s.numVertices(), 4 * m.numVertices());
    EXPECT_EQ(s.numFaces(), m.numFaces() + m.numEdges());
    EXPECT_EQ(validate(s).topology.genus, validate(m).topology.genus);
    EXPECT_GT(signedVolume(s), 0.0);
  }
  EXPECT_THROW(subdivide(planePatch(1, 1, 3, 3)), InvalidInputError);
}

TEST(Reconstruction, FitsAnEllipsoidThroughTheSchedule)
{
  const double a = 1.5, b = 1.0, c = 0.75;
  const std::vector<Vec3> pts = ellipsoidPoints(5000, a, b, c, 12);
  BruteForceClosestPoint data(pts);
  ReconstructionParams p;
  p.approach.start = InitialShape::Sphere; // the schedule from a sphere is what these tests check
  p.approach.initial_vertices = 180;
  p.max_vertices = 800;
  p.dynamics.iterations = 150;
  int calls = 0;
  ProgressInfo previous;
  double first_fraction = -1.0;
  bool monotone = true, bounded = true;
  ReconstructionInputs in;
  in.query = &data;
  std::vector<std::string> startup;
  in.progress = [&](const ProgressInfo& info) {
    // Start-up steps come first, named; then one report per iteration.
    if (info.stage == 0) {
      monotone = monotone && calls == 0 && info.task != nullptr && info.elapsed >= previous.elapsed;
      startup.emplace_back(info.task != nullptr ? info.task : "");
      previous.elapsed = info.elapsed;
      return true;
    }
    ++calls;
    // Time and the share done only go forward; the estimate of what is left is a finite duration.
    monotone = monotone && info.elapsed >= previous.elapsed && info.fraction_done >= previous.fraction_done &&
               info.iteration > previous.iteration && info.task == nullptr;
    bounded = bounded && info.fraction_done >= 0.0 && info.fraction_done <= 1.0 && info.seconds_left >= 0.0 &&
              std::isfinite(info.seconds_left);
    if (first_fraction < 0.0)
      first_fraction = info.fraction_done;
    previous = info;
    return true;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const ReconstructionResult r = reconstructSurface(pts, p, in);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_VALID(r.mesh);
  // The stages in the order of the file documentation, their times within the call's.
  std::vector<std::string> stages;
  double sum = 0.0;
  for (const StageTime& t : r.stage_times) {
    stages.push_back(t.stage);
    EXPECT_GE(t.seconds, 0.0) << t.stage;
    sum += t.seconds;
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"data", "start", "approach", "uniform", "adapt", "clean-up"}));
  EXPECT_LE(sum, wall);
  EXPECT_TRUE(monotone);
  EXPECT_TRUE(bounded);
  EXPECT_LE(previous.elapsed, wall);
  EXPECT_GT(previous.fraction_done, first_fraction); // the share done advanced over the fit
  EXPECT_GE(r.mesh.numVertices(), 720u); // 180 -> 720 uniformly, then adaptive refinement
  EXPECT_LE(r.mesh.numVertices(), 800u); // never above max_vertices
  EXPECT_TRUE(r.mesh.isClosed());
  EXPECT_EQ(calls, r.iterations);
  // A given index: the statistics, then the initial mesh.
  EXPECT_EQ(startup, (std::vector<std::string>{"noise and spacing estimated", "initial mesh built"}));
  double mean = 0.0;
  for (VertexId v : r.mesh.vertices())
    mean += ellipsoidDistance(r.mesh.position(v), a, b, c);
  EXPECT_LT(mean / r.mesh.numVertices(), 0.01 * c);
}

TEST(Reconstruction, CancelsDuringTheStartUp)
{
  // Cancelled at the first start-up report (the points indexed): no mesh, nothing else run.
  const std::vector<Vec3> pts = ellipsoidPoints(3000, 1.0, 1.0, 1.0, 13);
  ReconstructionParams p;
  p.max_vertices = 500;
  ReconstructionInputs in;
  std::vector<std::string> tasks;
  int steps = 0;
  in.progress = [&](const ProgressInfo& info) {
    if (info.stage == 0)
      tasks.emplace_back(info.task);
    else
      ++steps;
    return false;
  };
  const ReconstructionResult r = reconstructSurface(pts, p, in);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.mesh.numVertices(), 0u);
  EXPECT_EQ(tasks, (std::vector<std::string>{"points indexed"}));
  EXPECT_EQ(steps, 0);
}

namespace {

/** n points on the unit sphere with a narrow bump (30 % higher) at the north pole. */
std::vector<Vec3>
bumpySpherePoints(int n, unsigned seed)
{
  std::vector<Vec3> pts = ellipsoidPoints(n, 1.0, 1.0, 1.0, seed);
  for (Vec3& p : pts) {
    const double w = std::exp(-(squaredNorm(p - Vec3{0, 0, 1})) / 0.02);
    p = p * (1.0 + 0.3 * w);
  }
  return pts;
}

/** Vertices near the bump (unit direction z > 0.9) per vertex near the opposite pole. */
double
bumpDensityRatio(const SimplexMesh& m)
{
  int near_bump = 0, far_side = 0;
  for (VertexId v : m.vertices()) {
    const Vec3 u = normalized(m.position(v));
    near_bump += u.z > 0.9;
    far_side += u.z < -0.9;
  }
  return static_cast<double>(near_bump) / std::max(1, far_side);
}

/** Schedule of the coarsening tests on bumpySpherePoints(6000, 21): a 180-vertex start, a fine
  * refinement threshold, coarsening off (the tests turn it on). */
ReconstructionParams
coarseningParams(int max_vertices)
{
  ReconstructionParams p;
  p.approach.start = InitialShape::Sphere; // the schedule from a sphere is what these tests check
  p.approach.initial_vertices = 180;
  p.max_vertices = max_vertices;
  p.dynamics.iterations = 100;
  p.refinement.threshold = 0.002;
  p.coarsening.threshold = 0.0;
  return p;
}

} // namespace

TEST(Reconstruction, AdaptiveRefinementAddsVerticesWhereTheFitIsPoor)
{
  // A sphere with a narrow bump: refinement must spend its budget near the bump.
  const std::vector<Vec3> pts = bumpySpherePoints(8000, 14);
  BruteForceClosestPoint data(pts);
  ReconstructionParams p;
  p.approach.start = InitialShape::Sphere; // the schedule from a sphere is what these tests check
  p.approach.initial_vertices = 180;
  p.max_vertices = 1500;
  p.dynamics.iterations = 120;
  p.refinement.threshold = 0.005;
  const ReconstructionResult r = reconstructSurface(pts, p, fixedQuery(data));
  EXPECT_VALID(r.mesh);
  EXPECT_GT(r.refinement_passes, 0);
  EXPECT_GT(r.mesh.numVertices(), 720u);
  EXPECT_LE(r.mesh.numVertices(), 1500u);
  // Vertex density (per unit of sphere area) near the bump vs. the opposite pole.
  EXPECT_GT(bumpDensityRatio(r.mesh), 1.3);
}

TEST(Reconstruction, CoarseningAtTheBudgetMovesVerticesToTheBump)
{
  // A sphere with one bump: at the budget, coarsening takes vertices from the flat far side and
  // refinement spends them on the bump.
  const std::vector<Vec3> pts = bumpySpherePoints(6000, 21);
  BruteForceClosestPoint data(pts);
  ReconstructionParams p = coarseningParams(600);
  const ReconstructionResult plain = reconstructSurface(pts, p, fixedQuery(data));
  p.coarsening.threshold = 100.0; // the far side's faces (criterion ~ area x curvature of a coarse unit sphere) qualify
  p.coarsening.cycles = 6;
  const ReconstructionResult coarsened = reconstructSurface(pts, p, fixedQuery(data));
  EXPECT_VALID(coarsened.mesh); // the validator also checks every property's size
  // The fit refined and coarsened: its solver state and the opening flags are properties whose
  // sizes still match the element counts.
  EXPECT_GT(coarsened.refined_faces, 0u);
  EXPECT_TRUE(coarsened.mesh.getVertexProperty<Vec3>("v:velocity"));
  EXPECT_TRUE((coarsened.mesh.getVertexProperty<std::array<double, 3>>("v:reference_eps")));
  EXPECT_EQ(coarsened.mesh.vertexProperties().size(), coarsened.mesh.vertexCapacity());
  EXPECT_EQ(coarsened.mesh.faceProperties().size(), coarsened.mesh.faceCapacity());
  EXPECT_EQ(coarsened.mesh.dartProperties().size(), 3 * coarsened.mesh.vertexCapacity());
  EXPECT_EQ(plain.coarsened_vertices, 0u);
  EXPECT_GT(coarsened.coarsened_vertices, 0u);
  EXPECT_LE(coarsened.mesh.numVertices(), 600u);
  EXPECT_GT(bumpDensityRatio(coarsened.mesh), bumpDensityRatio(plain.mesh))
    << "plain " << plain.mesh.numVertices() << " vertices, " << plain.refinement_passes << " passes; coarsened "
    << coarsened.mesh.numVertices() << ", " << coarsened.refinement_passes << " passes, "
    << coarsened.coarsened_vertices << " removed";
}

TEST(Reconstruction, CoarseningCyclesStopWhenTheyNoLongerPay)
{
  // Each cycle must lower the total refinement criterion by 2 %: with room for 200 cycles, the
  // bumpy sphere stops after a few, and the cycles it ran still moved vertices to the bump.
  const std::vector<Vec3> pts = bumpySpherePoints(6000, 21);
  BruteForceClosestPoint data(pts);
  ReconstructionParams p = coarseningParams(1500);
  p.coarsening.threshold = 100.0;
  p.coarsening.cycles = 200; // without the 2 % rule: 200 cycles, 17,000 vertices removed
  p.refinement.passes = 400;
  const ReconstructionResult r = reconstructSurface(pts, p, fixedQuery(data));
  EXPECT_VALID(r.mesh);
  EXPECT_GT(r.coarsened_vertices, 0u);
  EXPECT_LT(r.refinement_passes, 40) << r.coarsened_vertices << " vertices coarsened";
  p.coarsening.threshold = 0.0;
  const ReconstructionResult plain = reconstructSurface(pts, p, fixedQuery(data));
  EXPECT_GT(bumpDensityRatio(r.mesh), bumpDensityRatio(plain.mesh));
}

TEST(Reconstruction, NeverMoreVerticesThanDataPoints)
{
  const std::vector<Vec3> pts = ellipsoidPoints(300, 1.0, 1.0, 1.0, 5);
  BruteForceClosestPoint data(pts);
  ReconstructionParams p;
  p.approach.start = InitialShape::Sphere;
  p.approach.initial_vertices = 80;
  p.max_vertices = 5000;
  p.dynamics.iterations = 60;
  const ReconstructionResult r = reconstructSurface(pts, p, fixedQuery(data));
  EXPECT_VALID(r.mesh);
  EXPECT_EQ(r.vertex_budget, 300u);
  EXPECT_LE(r.mesh.numVertices(), 300u);
  // The initial mesh is never cut down by the budget: 80 vertices on 50 points stay 80 (with the
  // surface kept closed: the sparse sample has gaps the opening rule would open).
  const std::vector<Vec3> few(pts.begin(), pts.begin() + 50);
  BruteForceClosestPoint few_data(few);
  p.cleanup.open_missing = 0.0;
  const ReconstructionResult small = reconstructSurface(few, p, fixedQuery(few_data));
  EXPECT_EQ(small.vertex_budget, 80u);
  EXPECT_EQ(small.mesh.numVertices(), 80u);
}

TEST(Reconstruction, CancelAndBadInput)
{
  const std::vector<Vec3> pts = ellipsoidPoints(500, 1.0, 1.0, 1.0, 13);
  BruteForceClosestPoint data(pts);
  ReconstructionParams p;
  p.approach.start = InitialShape::Sphere;
  p.approach.initial_vertices = 80;
  p.max_vertices = 100;
  ReconstructionInputs in;
  in.query = &data;
  in.progress = [](const ProgressInfo& i) { return i.iteration < 5; };
  const ReconstructionResult r = reconstructSurface(pts, p, in);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.iterations, 5);
  EXPECT_VALID(r.mesh);

  EXPECT_THROW(reconstructSurface({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, p, fixedQuery(data)), InvalidInputError);
  EXPECT_THROW(reconstructSurface(std::vector<Vec3>(10, Vec3{1, 2, 3}), p, fixedQuery(data)), InvalidInputError);
  std::vector<Vec3> nan_pts = pts;
  nan_pts[4].y = std::nan("");
  EXPECT_THROW(reconstructSurface(nan_pts, p, fixedQuery(data)), InvalidInputError);
  ReconstructionParams bad = p;
  bad.dynamics.alpha = 7.0;
  EXPECT_THROW(reconstructSurface(pts, bad, fixedQuery(data)), InvalidInputError);
  bad = p;
  bad.levels.distance = 0.0;
  EXPECT_THROW(reconstructSurface(pts, bad, fixedQuery(data)), InvalidInputError);
  bad = p;
  bad.adaptation.gamma = -0.1;
  EXPECT_THROW(reconstructSurface(pts, bad, fixedQuery(data)), InvalidInputError);
  bad = p;
  bad.refinement.threshold = std::nan("");
  EXPECT_THROW(reconstructSurface(pts, bad, fixedQuery(data)), InvalidInputError);
  bad = p;
  bad.levels.min_rigidity = 9;
  EXPECT_THROW(reconstructSurface(pts, bad, fixedQuery(data)), InvalidInputError);
  // The clean-up and schedule parameters: each out of range is rejected.
  for (int k = 0; k < 6; ++k) {
    bad = p;
    switch (k) {
    case 0: bad.cleanup.open_missing = -1.0; break;
    case 1: bad.dynamics.attraction_max_edge = std::nan(""); break;
    case 2: bad.coarsening.threshold = -0.5; break;
    case 3: bad.coarsening.cycles = -1; break;
    case 4: bad.cleanup.untangle_passes = 101; break;
    default: bad.refinement.passes = -1; break;
    }
    EXPECT_THROW(reconstructSurface(pts, bad, fixedQuery(data)), InvalidInputError) << "case " << k;
  }
}

// ---------------------------------------------------------------------------------------------
// Forces against the paper's equations: zero where the constraint already holds
// ---------------------------------------------------------------------------------------------

namespace {

/** A simplex mesh on a convex trivalent polyhedron: each vertex's three neighbours ordered so
  * that (P2 - P1) x (P3 - P1) points away from the centre (outward). */
SimplexMesh
convexTrivalent(const std::vector<Vec3>& p, std::vector<std::array<std::uint32_t, 3>> nb)
{
  for (std::size_t v = 0; v < p.size(); ++v) {
    auto& n = nb[v];
    if (dot(cross(p[n[1]] - p[n[0]], p[n[2]] - p[n[0]]), p[v] - p[n[0]]) < 0.0)
      std::swap(n[1], n[2]);
  }
  return SimplexMesh::fromNeighbors(p, nb);
}

/** Four points on the sphere of radius R around the origin: a tetrahedron (K4). */
SimplexMesh
tetrahedronOnSphere(const std::array<Vec3, 4>& p)
{
  return convexTrivalent({p[0], p[1], p[2], p[3]}, {{{1, 2, 3}}, {{0, 2, 3}}, {{0, 1, 3}}, {{0, 1, 2}}});
}

/** The normal part (along the neighbour-plane normal) of each vertex's internal force after one
  * step with no data (beta = 0): the paper's (L(r, d, phi*) - L(r, d, phi)). */
std::vector<double>
normalForces(SimplexMesh m, ShapeConstraint c, int rigidity = 1)
{
  Deformer d(m);
  DeformationParams p;
  p.constraint = c;
  p.rigidity = rigidity;
  p.beta = 0.0;
  d.setParams(p);
  d.step();
  std::vector<double> out;
  for (VertexId v : m.vertices())
    out.push_back(dot(d.internalForce()[v.idx()], d.geometry().normal[v.idx()]));
  return out;
}

double
maxAbs(const std::vector<double>& x)
{
  double m = 0.0;
  for (double v : x)
    m = std::max(m, std::abs(v));
  return m;
}

} // namespace

TEST(Forces, MeanCurvatureContinuityIsZeroOnInscribedPolyhedra)
{
  // Every vertex of a polyhedron inscribed in a sphere of radius R has H = 1/R (the circumsphere
  // of a vertex and its neighbours is that sphere), so H* = H and the normal force must vanish,
  // on the small cap (cube, phi = 1.23) and on the big cap (tetrahedron, phi = 1.91) alike.
  const double R = 2.0;
  const double t = R / std::sqrt(3.0);
  std::vector<Vec3> cube;
  std::vector<std::array<std::uint32_t, 3>> cube_nb;
  for (std::uint32_t i = 0; i < 8; ++i) {
    cube.push_back({(i & 1) ? t : -t, (i & 2) ? t : -t, (i & 4) ? t : -t});
    cube_nb.push_back({{i ^ 1u, i ^ 2u, i ^ 4u}});
  }
  const SimplexMesh cube_mesh = convexTrivalent(cube, cube_nb);
  EXPECT_VALID(cube_mesh);
  const double s = std::sqrt(8.0) / 3.0;
  const SimplexMesh tet = tetrahedronOnSphere({{{0, 0, R},
                                               {R * s, 0, -R / 3},
                                               {R * s * std::cos(2 * kPi / 3), R * s * std::sin(2 * kPi / 3), -R / 3},
                                               {R * s * std::cos(4 * kPi / 3), R * s * std::sin(4 * kPi / 3), -R / 3}}});
  EXPECT_VALID(tet);
  const VertexGeometry top = vertexGeometry(tet, VertexId(0));
  EXPECT_NEAR(top.phi, kPi - std::asin(std::sqrt(8.0) / 3.0), 1e-12); // the big cap
  EXPECT_NEAR(top.mean_curvature, 1.0 / R, 1e-12);
  EXPECT_NEAR(vertexGeometry(cube_mesh, VertexId(0)).phi, std::asin(std::sqrt(8.0) / 3.0), 1e-12);
  for (int rigidity : {1, 2})
    for (const SimplexMesh* m : {&cube_mesh, &tet})
      EXPECT_LT(maxAbs(normalForces(*m, ShapeConstraint::MeanCurvatureContinuity, rigidity)), 1e-12 * R);
}

TEST(Forces, MeanCurvatureContinuityIsZeroOnGeodesicSpheres)
{
  // All vertices on the sphere: H = 1/R everywhere, at every resolution (the coarsest ones have
  // vertices on the big cap of their neighbours' circle; tangential forces are not zero there,
  // the normal ones must be).
  for (int n = 1; n <= 6; ++n)
    for (double R : {0.01, 1.0, 300.0}) {
      const SimplexMesh m = geodesicSphere(n, R);
      EXPECT_LT(maxAbs(normalForces(m, ShapeConstraint::MeanCurvatureContinuity)), 1e-10 * R) << "n " << n << " R " << R;
    }
}

TEST(Forces, ZeroWithTheFootNearTheCircumcircle)
{
  // Vertex 0 and its neighbours on the unit sphere, its foot at d = 0.97 r from the centre of the
  // neighbours' circle: H = 1 at every vertex, so no normal force, above the neighbours' plane
  // (small cap) and below it (big cap).
  const double z0 = 0.3, r = std::sqrt(1.0 - z0 * z0), d = 0.97 * r;
  for (double side : {1.0, -1.0}) {
    const double zp = side * std::sqrt(1.0 - d * d);
    const std::array<Vec3, 4> p{{{d, 0.0, zp},
                                 {r, 0.0 + 0.0, z0},
                                 {r * std::cos(2 * kPi / 3), r * std::sin(2 * kPi / 3), z0},
                                 {r * std::cos(4 * kPi / 3), r * std::sin(4 * kPi / 3), z0}}};
    // Rotate the first neighbour away from vertex 0's azimuth so the four points are distinct.
    std::array<Vec3, 4> q = p;
    q[1] = {r * std::cos(0.5), r * std::sin(0.5), z0};
    const SimplexMesh m = tetrahedronOnSphere(q);
    ASSERT_TRUE(validate(m).ok());
    const VertexGeometry g = vertexGeometry(m, VertexId(0));
    EXPECT_NEAR(g.foot_distance / g.circle_radius, 0.97, 0.05);
    EXPECT_NEAR(std::abs(g.mean_curvature), 1.0, 1e-9);
    EXPECT_LT(maxAbs(normalForces(m, ShapeConstraint::MeanCurvatureContinuity)), 1e-10) << "side " << side;
  }
}

TEST(Forces, LFunctionReproducesTheHeightOnBothRoots)
{
  // With the foot outside the circle (d > r) two heights share phi; lFunction() on the vertex's
  // own root gives its height back exactly (the normal force of phi* = phi is zero).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.05, 3.0);
  int near = 0, far = 0;
  for (int t = 0; t < 2000; ++t) {
    const double r = u(rng), d = r * (1.0 + u(rng)), h = u(rng) * (rng() % 2 ? 1.0 : -1.0);
    const double phi = std::atan2(2 * r * h, r * r - d * d - h * h);
    const bool on_near = isNearRoot(r, d, h);
    near += on_near;
    far += !on_near;
    EXPECT_NEAR(lFunction(r, d, phi, on_near), h, 1e-9 * (r + d + std::abs(h))) << "r " << r << " d " << d << " h " << h;
  }
  EXPECT_GT(near, 200);
  EXPECT_GT(far, 200);
}

TEST(Forces, ShapeMemoryHoldsItsShapeExactly)
{
  // Memorised, the ellipsoid is an equilibrium: sum eps_j P_j + L(r, d, phi0) n = P at every
  // vertex, so 300 steps move nothing (beyond rounding).
  SimplexMesh m = geodesicSphere(6, 1.0);
  for (VertexId v : m.vertices()) {
    const Vec3 p = m.position(v);
    m.setPosition(v, {1.6 * p.x, p.y, 0.6 * p.z});
  }
  captureReferenceShape(m);
  const std::vector<Vec3> start = m.positions();
  Deformer d(m);
  DeformationParams p;
  p.constraint = ShapeConstraint::ShapeMemory;
  p.beta = 0.0;
  d.setParams(p);
  run(d, 300);
  double moved = 0.0;
  for (VertexId v : m.vertices())
    moved = std::max(moved, norm(m.position(v) - start[v.idx()]));
  EXPECT_LT(moved, 1e-9);
}

namespace {

/** The targets of an image of a sphere of radius R: where each normal line crosses the sphere. */
class SphereAlongNormals : public NormalLineQuery
{
public:
  explicit SphereAlongNormals(double R) : R_(R) {}
  void targetsAlongNormals(const Vec3* p, const Vec3* n, std::size_t count, double max_distance, Vec3* targets,
                           std::uint8_t* found, int) const override
  {
    for (std::size_t i = 0; i < count; ++i) {
      // |p + t n| = R: t^2 + 2 (p.n) t + |p|^2 - R^2 = 0, the root nearest to 0.
      const double b = dot(p[i], n[i]), c = squaredNorm(p[i]) - R_ * R_, disc = b * b - c;
      found[i] = 0;
      if (disc < 0.0 || squaredNorm(n[i]) == 0.0)
        continue;
      const double t1 = -b - std::sqrt(disc), t2 = -b + std::sqrt(disc);
      const double t = std::abs(t1) < std::abs(t2) ? t1 : t2;
      if (std::abs(t) <= max_distance) {
        targets[i] = p[i] + t * n[i];
        found[i] = 1;
      }
    }
  }

private:
  double R_;
};

} // namespace

TEST(Deformation, ConvergesOntoTargetsAlongTheNormals)
{
  // The image force's interface: targets on the normal lines instead of nearest points.
  const double R = 1.2;
  const SphereAlongNormals image(R);
  SimplexMesh m = geodesicSphere(5, 1.6);
  Deformer d(m);
  DeformationParams p;
  p.distance = 0.5;
  d.setParams(p);
  d.setNormalLineData(&image);
  run(d, 150);
  double worst = 0.0;
  for (VertexId v : m.vertices())
    worst = std::max(worst, std::abs(norm(m.position(v)) - R));
  EXPECT_LT(worst, 1e-3 * R);
}

TEST(Deformation, LooksUpAgainOnlyTheTargetsOfVerticesThatMovedPastTheTolerance)
{
  // Data at the vertices themselves and next to no internal force: nothing moves unless moved by hand.
  SimplexMesh m = geodesicSphere(4, 1.0);
  std::vector<Vec3> pts;
  for (VertexId v : m.vertices())
    pts.push_back(m.position(v));
  BruteForceClosestPoint data(pts);
  Deformer d(m);
  DeformationParams p;
  p.alpha = 1e-9;
  p.neighbors = 1;
  p.distance = 0.5;
  d.setParams(p);
  d.setData(&data);
  const double edge = meanEdgeLength(m);
  const StepReport first = d.step();
  EXPECT_EQ(first.requeried, m.numVertices()); // a new Deformer looks every target up
  EXPECT_LT(first.max_displacement, 1e-6 * edge);
  EXPECT_EQ(d.step().requeried, 0u); // nothing moved
  // Every 7th vertex moved by a fifth of an edge (past the tolerance of a twentieth), every 5th
  // (not 7th) by a hundredth: only the first are looked up again.
  std::size_t far = 0;
  for (VertexId v : m.vertices()) {
    const Vec3 out = normalized(m.position(v));
    if (v.idx() % 7 == 0) {
      m.setPosition(v, m.position(v) + 0.2 * edge * out);
      ++far;
    }
    else if (v.idx() % 5 == 0)
      m.setPosition(v, m.position(v) + 0.01 * edge * out);
  }
  ASSERT_GT(far, 0u);
  EXPECT_EQ(d.step().requeried, far);
}
