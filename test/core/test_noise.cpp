#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/face_residual.h>
#include <pcl_simplex/core/noise.h>
#include <pcl_simplex/core/reconstruction.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace pcl_simplex;

namespace {

/** n points evenly spread on the sphere of radius R (Fibonacci lattice), plus Gaussian noise sigma. */
std::vector<Vec3>
noisySphere(int n, double R, double sigma, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts = test::fibonacciSphere(n, R);
  for (Vec3& p : pts)
    p = p + sigma * Vec3{g(rng), g(rng), g(rng)};
  return pts;
}

} // namespace

TEST(Noise, SmallestEigenvalueOfSymmetricMatrices)
{
  EXPECT_DOUBLE_EQ(smallestSymmetricEigenvalue(3, 0, 0, 1, 0, 2), 1.0);
  // R diag(1, 2, 5) R^T with R a rotation about (1, 1, 1) by 0.7 rad: smallest eigenvalue 1.
  const double c = std::cos(0.7), s = std::sin(0.7), t = 1 - c;
  const Vec3 u = Vec3{1, 1, 1} / std::sqrt(3.0);
  const double R[3][3] = {{c + u.x * u.x * t, u.x * u.y * t - u.z * s, u.x * u.z * t + u.y * s},
                          {u.y * u.x * t + u.z * s, c + u.y * u.y * t, u.y * u.z * t - u.x * s},
                          {u.z * u.x * t - u.y * s, u.z * u.y * t + u.x * s, c + u.z * u.z * t}};
  const double d[3] = {1, 2, 5};
  double A[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        A[i][j] += R[i][k] * d[k] * R[j][k];
  EXPECT_NEAR(smallestSymmetricEigenvalue(A[0][0], A[0][1], A[0][2], A[1][1], A[1][2], A[2][2]), 1.0, 1e-12);
  // Nearly planar covariance: the small eigenvalue keeps its relative precision.
  EXPECT_NEAR(smallestSymmetricEigenvalue(1, 0.5, 0, 1, 0, 1e-8), 1e-8, 1e-14);
  EXPECT_NEAR(smallestSymmetricEigenvalue(2, 2, 2, 2, 2, 2), 0.0, 1e-12); // rank one
}

TEST(Noise, RatioIsZeroOnAPlaneAndSmallOnASmoothSurface)
{
  std::vector<Vec3> grid;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j)
      grid.push_back({0.1 * i, 0.1 * j, 2.0});
  EXPECT_NEAR(estimateNoiseRatio(grid), 0.0, 1e-6);
  const double clean = estimateNoiseRatio(noisySphere(20000, 1.0, 0.0, 1));
  EXPECT_GT(clean, 0.0);
  EXPECT_LT(clean, 0.05); // curvature only: 16 neighbours span ~2 % of the radius
  EXPECT_EQ(neighborsForNoise(clean), 1);  // one clean sample: the closest point
}

TEST(Noise, RatioGrowsWithTheNoiseAndRaisesTheNeighbours)
{
  // Spacing of 20,000 points on the unit sphere: ~0.025.
  double last = 0.0;
  for (double sigma : {0.003, 0.006, 0.012, 0.025}) {
    const double ratio = estimateNoiseRatio(noisySphere(20000, 1.0, sigma, 2));
    EXPECT_GT(ratio, last) << "sigma " << sigma;
    last = ratio;
  }
  EXPECT_GT(last, 0.5);
  EXPECT_GE(neighborsForNoise(last), 16);
}

TEST(Noise, NeighboursRuleAndBadInput)
{
  EXPECT_EQ(neighborsForNoise(0.0), 1);
  EXPECT_EQ(neighborsForNoise(0.15), 1);
  EXPECT_EQ(neighborsForNoise(0.16), 2);  // 1 + 3 x 0.2 = 1.6
  EXPECT_EQ(neighborsForNoise(0.19), 3);  // 1 + 3 x 0.8 = 3.4
  EXPECT_EQ(neighborsForNoise(0.2), 4);
  EXPECT_EQ(neighborsForNoise(0.25), 4);
  EXPECT_EQ(neighborsForNoise(0.55), 16);
  EXPECT_EQ(neighborsForNoise(5.0), 32);
  EXPECT_EQ(neighborsForNoise(std::nan("")), 4);
  EXPECT_EQ(neighborsForNoise(-1.0), 4);
  EXPECT_EQ(estimateNoiseRatio({{0, 0, 0}, {1, 0, 0}}), 0.0); // too few points
  std::vector<Vec3> same(100, Vec3{1, 2, 3});
  EXPECT_EQ(estimateNoiseRatio(same), 0.0); // zero spacing
  std::vector<Vec3> pts = noisySphere(500, 1.0, 0.0, 3);
  EXPECT_THROW(estimateNoiseRatio(pts, 2), InvalidInputError);
  EXPECT_THROW(estimateNoiseRatio(pts, 65), InvalidInputError);
  EXPECT_THROW(estimateNoiseRatio(pts, 16, 0), InvalidInputError);
  pts[7].y = std::numeric_limits<double>::infinity();
  EXPECT_THROW(estimateNoiseRatio(pts), InvalidInputError);
}

TEST(Noise, OutliersSetAsideKeepTheMeanOfFourOnCleanData)
{
  // A clean sample takes the closest point; the same sample with 2 % of uniform outliers in a box
  // around it (most set aside as isolated, more than 1 in 1,000 of the points) averages 4.
  std::vector<Vec3> pts = noisySphere(5000, 1.0, 0.0, 5);
  ReconstructionParams p;
  p.max_vertices = 500;
  p.approach.initial_vertices = 180;
  const ReconstructionResult clean = reconstructSurface(pts, p);
  EXPECT_EQ(clean.removed_outliers, 0u);
  EXPECT_EQ(clean.neighbors, 1);
  for (int i = 0; i < 100; ++i)
    pts.push_back({4.0 * test::unitRandom(9, 3 * i) - 2.0, 4.0 * test::unitRandom(9, 3 * i + 1) - 2.0,
                   4.0 * test::unitRandom(9, 3 * i + 2) - 2.0});
  const ReconstructionResult dirty = reconstructSurface(pts, p);
  EXPECT_GT(static_cast<double>(dirty.removed_outliers), kContaminatedShare * static_cast<double>(pts.size()));
  EXPECT_EQ(dirty.neighbors, kContaminatedNeighbors);
}

TEST(Noise, CleanSamplesPutTheFacePointsOnTheTangentPlanesNoisyOnesOnTheSurface)
{
  // On a clean sample the vertices sit on the surface and their tangent planes follow it: the
  // output's face points go where the planes meet and its triangles lie closer to the sphere than
  // with the surface points. Noisy vertices' planes scatter: the output keeps the surface points.
  ReconstructionParams p;
  p.max_vertices = 2000;
  p.approach.initial_vertices = 320;
  const ReconstructionResult clean = reconstructSurface(noisySphere(20000, 1.0, 0.0, 6), p);
  ASSERT_EQ(clean.neighbors, 1);
  EXPECT_EQ(clean.facePoints(), FacePoints::TangentPlanes);
  const auto error = [](const TriangleMesh& t) {
    double sum = 0.0;
    for (const auto& tri : t.triangles)
      sum += std::abs(norm((t.points[tri[0]] + t.points[tri[1]] + t.points[tri[2]]) / 3.0) - 1.0);
    return sum / static_cast<double>(t.triangles.size());
  };
  const double planes = error(toTriangleMesh(clean.mesh, TriangulationMode::FaceFan, nullptr, {}, clean.facePoints()));
  const double surface = error(toTriangleMesh(clean.mesh, TriangulationMode::FaceFan, nullptr, {}, FacePoints::OnSurface));
  EXPECT_LT(planes, 0.8 * surface);
  const ReconstructionResult noisy = reconstructSurface(noisySphere(20000, 1.0, 0.012, 7), p);
  EXPECT_GT(noisy.neighbors, 1);
  EXPECT_EQ(noisy.facePoints(), FacePoints::OnSurface);
}

TEST(Noise, VertexBudgetFromTheData)
{
  // The rule: kBaseVertices, up to twice that for a clean sample (closest point) by its ratio scaled
  // to kCurvedSamplePoints points (a ratio proportional to the spacing, so to 1 / sqrt(points)).
  const std::size_t n = static_cast<std::size_t>(kCurvedSamplePoints);
  EXPECT_EQ(maxVerticesForData(0.0, 1, n), kBaseVertices);
  EXPECT_EQ(maxVerticesForData(0.5 * kCurvedSampleRatio, 1, n), kBaseVertices + kBaseVertices / 2);
  EXPECT_EQ(maxVerticesForData(kCurvedSampleRatio, 1, n), 2 * kBaseVertices);
  EXPECT_EQ(maxVerticesForData(0.12, 1, n), 2 * kBaseVertices);
  EXPECT_EQ(maxVerticesForData(0.12, 4, n), kBaseVertices);
  EXPECT_EQ(maxVerticesForData(std::nan(""), 1, n), kBaseVertices);
  // Four times the points of the same surface: half the spacing, half the ratio, the same budget.
  EXPECT_EQ(maxVerticesForData(0.25 * kCurvedSampleRatio, 1, 4 * n), kBaseVertices + kBaseVertices / 2);
  EXPECT_EQ(maxVerticesForData(0.5 * kCurvedSampleRatio, 1, n / 4), kBaseVertices + kBaseVertices / 4);

  // The fit applies it when max_vertices is 0, and never beyond the points; a bound given stays.
  // (Cancelled at the first step: the budget is set by then.)
  ReconstructionInputs inputs;
  inputs.progress = [](const ProgressInfo& info) { return info.stage == 0; };
  ReconstructionParams p;
  EXPECT_EQ(p.max_vertices, 0);
  const std::vector<Vec3> clean = noisySphere(30000, 1.0, 0.0, 8);
  const ReconstructionResult a = reconstructSurface(clean, p, inputs);
  ASSERT_EQ(a.neighbors, 1);
  EXPECT_GT(a.noise_ratio, 0.0);
  const std::size_t expected = std::min<std::size_t>(30000, maxVerticesForData(a.noise_ratio, 1, clean.size()));
  EXPECT_EQ(a.vertex_budget, expected);
  EXPECT_GT(a.vertex_budget, static_cast<std::size_t>(kBaseVertices));
  const ReconstructionResult b = reconstructSurface(noisySphere(30000, 1.0, 0.012, 9), p, inputs);
  EXPECT_GT(b.neighbors, 1);
  EXPECT_EQ(b.vertex_budget, static_cast<std::size_t>(kBaseVertices));
  p.max_vertices = 5000;
  EXPECT_EQ(reconstructSurface(clean, p, inputs).vertex_budget, 5000u);
  p.max_vertices = 10; // 0 or 20 to 5e7
  EXPECT_THROW(reconstructSurface(clean, p, inputs), InvalidInputError);
}

TEST(Noise, DeviationIsTheNoiseOffTheSurfaceWhateverItsCurvature)
{
  // A plane and clean spheres score about 0: the quadric follows the curvature that the noise
  // ratio's plane cannot (ratio x spacing is many times the estimate), at 20,000 points on the unit
  // sphere and at 2,000 (three times the spacing, three times the bending between neighbours).
  std::vector<Vec3> grid;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j)
      grid.push_back({0.1 * i, 0.1 * j, 2.0});
  EXPECT_NEAR(estimateNoise(grid).sigma, 0.0, 1e-9);
  for (int n : {20000, 2000}) {
    const NoiseEstimate e = estimateNoise(noisySphere(n, 1.0, 0.0, 11));
    const double spacing = std::sqrt(4.0 * kPi / n);
    EXPECT_LT(e.sigma, 0.002 * spacing) << n << " points";
    EXPECT_GT(e.ratio * spacing, 10.0 * e.sigma) << n << " points";
  }
  // Gaussian noise of deviation s per coordinate departs from the surface by s along its normal:
  // the estimate is s within 15 % (the median of an RMS over 11 degrees of freedom is 0.97 s).
  for (int n : {20000, 2000})
    for (double s : {0.001, 0.003, 0.01}) {
      const double sigma = estimateNoise(noisySphere(n, 1.0, s, 12)).sigma;
      EXPECT_NEAR(sigma / s, 1.0, 0.15) << n << " points, s " << s;
    }
  EXPECT_EQ(estimateNoise({{0, 0, 0}, {1, 0, 0}}).sigma, 0.0); // too few points
  EXPECT_EQ(estimateNoise(noisySphere(500, 1.0, 0.01, 3), 8).sigma, 0.0); // too few for the quadric
  EXPECT_THROW(estimateNoise(grid, 2), InvalidInputError);
  EXPECT_THROW(estimateNoise(grid, 16, 0), InvalidInputError);
}

TEST(Noise, RefinementStopsWhereTheFitReachesTheNoise)
{
  // A noisy sphere with a budget it does not need: refinement stops once the faces' RMS residual
  // is within noise_stop x sigma / sqrt(k), below the budget; without the stop it goes on to it.
  // A clean sample (sigma about 0) is refined to the budget.
  ReconstructionParams p;
  p.max_vertices = 8000;
  p.approach.initial_vertices = 320;
  const std::vector<Vec3> noisy = noisySphere(20000, 1.0, 0.01, 13);
  const ReconstructionResult a = reconstructSurface(noisy, p);
  EXPECT_NEAR(a.noise_sigma / 0.01, 1.0, 0.15);
  EXPECT_TRUE(a.refinement_at_noise);
  EXPECT_LT(a.mesh.numVertices() + 2, a.vertex_budget);
  EXPECT_GT(a.face_residual, 0.0);
  EXPECT_LE(a.face_residual, p.refinement.noise_stop * a.noise_sigma / std::sqrt(static_cast<double>(a.neighbors)));
  // The stop's residual is measured, not assumed: the faces lie that close to the data.
  const FaceResiduals r = faceResiduals(a.mesh, BruteForceClosestPoint(noisy), static_cast<std::size_t>(a.neighbors),
                                        1.0, a.facePoints());
  EXPECT_LT(std::abs(r.rms / a.face_residual - 1.0), 0.1);

  p.refinement.noise_stop = 0.0;
  const ReconstructionResult b = reconstructSurface(noisy, p);
  EXPECT_FALSE(b.refinement_at_noise);
  EXPECT_GE(b.mesh.numVertices() + 2, b.vertex_budget);

  p.refinement.noise_stop = kSqrt2;
  const ReconstructionResult c = reconstructSurface(noisySphere(20000, 1.0, 0.0, 14), p);
  EXPECT_FALSE(c.refinement_at_noise);
  EXPECT_GE(c.mesh.numVertices() + 2, c.vertex_budget);

  p.refinement.noise_stop = -1.0;
  EXPECT_THROW(p.validate(), InvalidInputError);
}
