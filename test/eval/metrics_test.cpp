#include <pcl_simplex/eval/evaluate.h>
#include <pcl_simplex/eval/metrics.h>
#include <pcl_simplex/core/point_triangle.h>
#include <pcl_simplex/eval/report.h>
#include <pcl_simplex/eval/sampling.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pcl_simplex::eval;
using pcl_simplex::TriangleMesh;
using pcl_simplex::Vec3;
namespace test = pcl_simplex::test;

namespace {

/** Grid of nx x ny quads (2 triangles each) over [x0, x1] x [y0, y1] at z = 0, normal +z. */
TriangleMesh
planeGrid(double x0, double x1, double y0, double y1, int nx, int ny)
{
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.points.push_back({x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny, 0.0});
  auto id = [nx](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1)}});
      m.triangles.push_back({{id(i, j), id(i + 1, j + 1), id(i, j + 1)}});
    }
  return m;
}

double
minFacetPlaneDistance(const TriangleMesh& mesh)
{
  double h_min = 1e300;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 n = faceNormal(mesh, t);
    const Vec3& a = mesh.points[mesh.triangles[t][0]];
    h_min = std::min(h_min, n[0] * a[0] + n[1] * a[1] + n[2] * a[2]);
  }
  return h_min;
}

} // namespace

TEST(Sampling, DeterministicOnSurfaceAndThreadIndependent)
{
  const TriangleMesh mesh = test::bumpyTorus(1.0, 0.3, 40, 20, 0.05, 3, 2);
  const SurfaceSamples a = sampleSurface(mesh, 5000, 7, 1);
  const SurfaceSamples b = sampleSurface(mesh, 5000, 7, 2);
  const SurfaceSamples c = sampleSurface(mesh, 5000, 8, 2);
  ASSERT_EQ(a.points.size(), 5000u);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_NE(a.points, c.points);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto& t = mesh.triangles[a.triangles[i]];
    EXPECT_LT(squaredDistancePointTriangle(a.points[i], mesh.points[t[0]], mesh.points[t[1]],
                                           mesh.points[t[2]]),
              1e-28);
    if (i > 0) {
      EXPECT_LE(a.triangles[i - 1], a.triangles[i]); // sorted by triangle
    }
  }
}

TEST(Sampling, UniformByArea)
{
  // Two triangles of areas 1 and 3 and a zero-area one: expected shares 1/4, 3/4, 0.
  TriangleMesh mesh;
  mesh.points = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 0, 1}, {3, 0, 1}, {0, 2, 1},
                 {5, 5, 5}, {6, 6, 6}, {7, 7, 7}};
  mesh.triangles = {{{0, 1, 2}}, {{6, 7, 8}}, {{3, 4, 5}}};
  const std::size_t n = 200000;
  const SurfaceSamples s = sampleSurface(mesh, n, 3);
  std::size_t counts[3] = {};
  double mean_x_first = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ++counts[s.triangles[i]];
    if (s.triangles[i] == 0)
      mean_x_first += s.points[i][0];
  }
  mean_x_first /= static_cast<double>(counts[0]);
  // Binomial standard deviation sqrt(n p (1 - p)) = 194 samples; allow 5 sigma.
  EXPECT_NEAR(static_cast<double>(counts[0]), 0.25 * n, 5 * 194.0);
  EXPECT_EQ(counts[1], 0u);
  // Uniform inside the triangle: the mean is the centroid (x = 2/3); the x-variance of a uniform
  // triangle with x-range [0, 2] is 2/9, so the standard error is sqrt(2/9 / 50000) = 0.0021.
  EXPECT_NEAR(mean_x_first, 2.0 / 3.0, 5 * 0.0021);
}

TEST(Metrics, IdenticalMeshesGiveZero)
{
  const TriangleMesh mesh = test::bumpyTorus(1.0, 0.3, 120, 60, 0.05, 5, 3);
  EvaluationOptions options;
  options.samples = 50000;
  const MeshComparison c = compareMeshes(mesh, mesh, options);
  ASSERT_TRUE(c.valid) << c.error;
  // Samples lie on the same triangles: only rounding of the barycentric combination remains.
  EXPECT_LT(c.chamfer_l1, 1e-12);
  EXPECT_GE(c.chamfer_l1, 0.0);
  EXPECT_LT(c.hausdorff, 1e-12);
  EXPECT_NEAR(c.normal_consistency, 1.0, 1e-9);
  for (const FScore& f : c.fscores) {
    EXPECT_EQ(f.precision, 1.0);
    EXPECT_EQ(f.recall, 1.0);
    EXPECT_EQ(f.fscore, 1.0);
  }
}

TEST(Metrics, ConcentricSpheresGiveTheOffset)
{
  // Icosphere (81,920 faces) of radius 1 against the same mesh scaled to radius 1.01.
  // Exact bounds for every sample (no sampling error): the reconstruction lies in the unit ball
  // and the reference is the convex polyhedron whose facets are at >= 1.01 h_min from the centre
  // (h_min: smallest facet-plane distance of the unit mesh), so d >= 1.01 h_min - 1; and x -> 1.01 x
  // maps one mesh onto the other with |1.01 x - x| <= 0.01, so d <= 0.01. Level 6 faceting makes
  // 1 - h_min ~ 6e-5, i.e. the bounds are within 0.6 % of the 0.01 offset.
  const TriangleMesh inner = test::icosphere(6, 1.0);
  const TriangleMesh outer = test::icosphere(6, 1.01);
  const double lower = 1.01 * minFacetPlaneDistance(inner) - 1.0;
  ASSERT_GT(lower, 0.0099);
  const double diag = boundingBox(outer).diagonal();
  ASSERT_GT(diag, 2 * 1.01 * std::sqrt(3.0) * 0.98);
  const MeshComparison c = compareMeshes(inner, outer);
  ASSERT_TRUE(c.valid) << c.error;
  EXPECT_DOUBLE_EQ(c.diagonal, diag);
  const double tiny = 1e-12; // rounding of the distance computation
  for (double v : {c.accuracy, c.completeness, c.chamfer_l1, c.hausdorff, c.hd95}) {
    EXPECT_GE(v * diag, lower - tiny);
    EXPECT_LE(v * diag, 0.01 + tiny);
  }
  EXPECT_GE(c.reconstruction_to_reference.median * diag, lower - tiny);
  // The known offset, to the faceting error.
  EXPECT_NEAR(c.chamfer_l1 * diag, 0.01, 0.01 * 0.006);
  // Matched faces are the parallel copies or a neighbour (< 1.5 degrees apart at level 6).
  EXPECT_GT(c.normal_consistency, 0.9996);
  // tau = 0.5 % of diag ~ 0.0175 > 0.01: everything is within both thresholds.
  ASSERT_EQ(c.fscores.size(), 2u);
  EXPECT_EQ(c.fscores[0].fscore, 1.0);
  EXPECT_EQ(c.fscores[1].fscore, 1.0);
  // A threshold below the offset: nothing within it.
  EvaluationOptions tight;
  tight.samples = 20000;
  tight.fscore_thresholds = {0.5 * lower / diag};
  const MeshComparison t = compareMeshes(inner, outer, tight);
  EXPECT_EQ(t.fscores[0].precision, 0.0);
  EXPECT_EQ(t.fscores[0].recall, 0.0);
  EXPECT_EQ(t.fscores[0].fscore, 0.0);
}

TEST(Metrics, HalfSquareAgainstSquareIsAnalytic)
{
  // Reference: unit square at z = 0 (diag sqrt 2). Reconstruction: its left half [0, 0.5] x [0, 1].
  // Accuracy is 0 (recon samples lie on the reference). A reference sample at x has distance
  // max(0, x - 0.5), x ~ U[0, 1]: mean 1/8, 95th percentile 0.45, max -> 0.5, and
  // P(d <= tau) = 0.5 + tau. Tolerances: 5 standard errors for N = 200,000 (mean: sd 0.161 ->
  // 1.8e-3; quantile: sqrt(.95 .05 / N) / density 1 -> 2.4e-3; fraction: 5.4e-3; max: the gap
  // to 0.5 exceeds 1e-3 with probability (1 - 1e-3)^(N/2) ~ 1e-43).
  const TriangleMesh reference = planeGrid(0, 1, 0, 1, 20, 20);
  const TriangleMesh half = planeGrid(0, 0.5, 0, 1, 10, 20);
  const double diag = std::sqrt(2.0);
  EvaluationOptions options;
  options.fscore_thresholds = {0.1, 0.2};
  const MeshComparison c = compareMeshes(half, reference, options);
  ASSERT_TRUE(c.valid) << c.error;
  EXPECT_DOUBLE_EQ(c.diagonal, diag);
  EXPECT_LT(c.accuracy, 1e-15);
  EXPECT_NEAR(c.completeness * diag, 0.125, 1.8e-3);
  EXPECT_NEAR(c.chamfer_l1 * diag, 0.0625, 0.9e-3);
  EXPECT_NEAR(c.hausdorff * diag, 0.5, 1e-3);
  EXPECT_LE(c.hausdorff * diag, 0.5 + 1e-15);
  EXPECT_NEAR(c.hd95 * diag, 0.45, 2.4e-3);
  EXPECT_NEAR(c.normal_consistency, 1.0, 1e-12);
  for (const FScore& f : c.fscores) {
    const double recall = 0.5 + f.threshold * diag;
    EXPECT_EQ(f.precision, 1.0);
    EXPECT_NEAR(f.recall, recall, 5.4e-3);
    EXPECT_NEAR(f.fscore, 2 * recall / (1 + recall), 5.4e-3);
  }
}

TEST(Metrics, NormalConsistencyIsTheCosineOfTheTilt)
{
  // Reconstruction: the unit square rotated by 30 degrees about the x axis. Every face normal
  // makes 30 degrees with every reference normal, whichever face is matched.
  const TriangleMesh reference = planeGrid(0, 1, 0, 1, 8, 8);
  TriangleMesh tilted = reference;
  const double a = 30.0 * 3.14159265358979323846 / 180.0;
  for (Vec3& p : tilted.points)
    p = {p[0], p[1] * std::cos(a), p[1] * std::sin(a)};
  EvaluationOptions options;
  options.samples = 20000;
  const MeshComparison c = compareMeshes(tilted, reference, options);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.normal_consistency, std::cos(a), 1e-12);
}

TEST(Metrics, ResultsDoNotDependOnThreads)
{
  const TriangleMesh a = test::bumpyTorus(1.0, 0.3, 80, 40, 0.05, 5, 3);
  const TriangleMesh b = test::torus(1.0, 0.31, 70, 30);
  EvaluationOptions one, two;
  one.samples = two.samples = 30000;
  one.threads = 1;
  two.threads = 2;
  const MeshComparison c1 = compareMeshes(a, b, one);
  const MeshComparison c2 = compareMeshes(a, b, two);
  EXPECT_EQ(c1.accuracy, c2.accuracy);
  EXPECT_EQ(c1.completeness, c2.completeness);
  EXPECT_EQ(c1.hausdorff, c2.hausdorff);
  EXPECT_EQ(c1.hd95, c2.hd95);
  EXPECT_EQ(c1.fscores[0].fscore, c2.fscores[0].fscore);
  // The normal sum is a floating-point reduction: same to rounding.
  EXPECT_NEAR(c1.normal_consistency, c2.normal_consistency, 1e-12);
}

TEST(Metrics, InvalidInputsAreReported)
{
  const TriangleMesh good = test::icosphere(1);
  TriangleMesh empty;
  MeshComparison c = compareMeshes(empty, good);
  EXPECT_FALSE(c.valid);
  EXPECT_NE(c.error.find("no triangles"), std::string::npos);
  EXPECT_TRUE(std::isnan(c.chamfer_l1));
  TriangleMesh flat;
  flat.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{{0, 1, 2}}};
  EXPECT_FALSE(compareMeshes(good, flat).valid);
  TriangleMesh bad = good;
  bad.triangles[0][0] = 100000;
  EXPECT_FALSE(compareMeshes(bad, good).valid);
  EXPECT_FALSE(cloudToMeshDistance({}, good).valid);
  // The JSON of an invalid result carries the message and nulls.
  const std::string json = toJson(c).str();
  EXPECT_NE(json.find("\"valid\": false"), std::string::npos);
  EXPECT_NE(json.find("\"chamfer_l1\": null"), std::string::npos);
}

TEST(Metrics, CloudToMeshDistance)
{
  // Points (i/10, i/10, i/10): distance i/10 to the square z = 0; cloud diagonal sqrt 3.
  const TriangleMesh square = planeGrid(0, 1, 0, 1, 4, 4);
  std::vector<Vec3> cloud;
  for (int i = 0; i <= 10; ++i)
    cloud.push_back({i / 10.0, i / 10.0, i / 10.0});
  cloud.push_back({std::nan(""), 0.0, 0.0}); // skipped
  const CloudDistance d = cloudToMeshDistance(cloud, square);
  ASSERT_TRUE(d.valid) << d.error;
  const double s3 = std::sqrt(3.0);
  EXPECT_DOUBLE_EQ(d.diagonal, s3);
  EXPECT_EQ(d.distance.count, 11u);
  EXPECT_NEAR(d.distance.mean, 0.5 / s3, 1e-15);
  EXPECT_NEAR(d.distance.max, 1.0 / s3, 1e-15);
  EXPECT_NEAR(d.distance.p95, 0.95 / s3, 1e-15);
  EXPECT_NEAR(d.distance.median, 0.5 / s3, 1e-15);
}

TEST(Metrics, PercentileFollowsNumpyLinearRule)
{
  std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(percentile(v, 0.95), 3.85); // position 0.95 * 3 = 2.85
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 2.5);
  std::vector<double> one = {7};
  EXPECT_DOUBLE_EQ(percentile(one, 0.95), 7.0);
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(percentile(none, 0.5)));
}

TEST(Report, JsonHasTheDocumentedKeys)
{
  const TriangleMesh a = test::icosphere(2, 1.0);
  const TriangleMesh b = test::icosphere(2, 1.02);
  EvaluationOptions options;
  options.samples = 2000;
  const EvaluationReport r = evaluateReconstruction(a, b, options);
  const std::string json = toJson(r).str();
  for (const char* key : {"\"accuracy\"", "\"completeness\"", "\"chamfer_l1\"", "\"hausdorff\"",
                          "\"hd95\"", "\"normal_consistency\"", "\"fscore_0.005\"",
                          "\"fscore_0.01\"", "\"precision_0.01\"", "\"recall_0.005\"",
                          "\"topology\"", "\"watertight\": true", "\"genus\": 0",
                          "\"self_intersecting\": false"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
  EXPECT_EQ(JsonObject::quote("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
}

TEST(Metrics, BoundaryVerticesAreThoseOfEdgesOfOneTriangle)
{
  const TriangleMesh square = planeGrid(-1, 1, -1, 1, 10, 10);
  const std::vector<std::uint8_t> rim = pcl_simplex::boundaryVertices(square);
  ASSERT_EQ(rim.size(), square.points.size());
  for (std::size_t v = 0; v < rim.size(); ++v) {
    const Vec3& p = square.points[v];
    const bool on_edge = std::abs(std::abs(p.x) - 1.0) < 1e-12 || std::abs(std::abs(p.y) - 1.0) < 1e-12;
    EXPECT_EQ(rim[v] != 0, on_edge) << "vertex " << v;
  }
  const std::vector<std::uint8_t> none = pcl_simplex::boundaryVertices(test::icosphere(2));
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}

TEST(Metrics, BorderDistanceMeasuresHowFarTheRimIsFromTheBorderOfTheData)
{
  // A square sheet [-1, 1]^2 against grid samples (spacing h) of the same square: its rim lies on the
  // border of the data. Against samples of [-0.8, 0.8]^2 the rim is 0.2 outside it (0.2 at the
  // middle of a side, 0.2 sqrt(2) at a corner), and every border point is 0.2 from the rim.
  const TriangleMesh sheet = planeGrid(-1, 1, -1, 1, 50, 50);
  const double h = 0.02;
  auto samples = [h](double half) {
    std::vector<Vec3> c;
    const int n = static_cast<int>(std::lround(2 * half / h));
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        c.push_back({-half + i * h, -half + j * h, 0.0});
    return c;
  };
  const BorderDistance same = borderDistance(samples(1.0), sheet, 2);
  ASSERT_TRUE(same.valid) << same.error;
  EXPECT_EQ(same.boundary_vertices, 200u);
  EXPECT_GT(same.border_points, 150u);
  EXPECT_NEAR(same.spacing * same.diagonal, h, 1e-9);
  EXPECT_LT(same.boundary_to_border.mean * same.diagonal, 2 * h);
  EXPECT_LT(same.border_to_boundary.mean * same.diagonal, 2 * h);

  const BorderDistance inside = borderDistance(samples(0.8), sheet, 2);
  ASSERT_TRUE(inside.valid) << inside.error;
  const double there = inside.boundary_to_border.mean * inside.diagonal;
  EXPECT_GT(there, 0.2 - 2 * h);
  EXPECT_LT(there, 0.2 * std::sqrt(2.0));
  EXPECT_NEAR(inside.border_to_boundary.mean * inside.diagonal, 0.2, 2 * h);

  // A closed mesh has no rim to compare.
  const BorderDistance closed = borderDistance(samples(1.0), test::icosphere(2), 2);
  EXPECT_FALSE(closed.valid);
  EXPECT_NE(closed.error.find("no boundary edge"), std::string::npos);
}
