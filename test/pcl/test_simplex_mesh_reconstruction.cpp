// The one PCL test TU for the adapter: pcl::SimplexMeshReconstruction on synthetic clouds.
#include <pcl_simplex/core/triangle_mesh.h>
#include <pcl_simplex/mesh_conversion.h>
#include <pcl_simplex/simplex_mesh_reconstruction.h>

#include <pcl/conversions.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <regex>

namespace {

template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr
sphereCloud(int n, float radius, float cx = 0.f, unsigned seed = 1)
{
  typename pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  for (int i = 0; i < n; ++i) {
    float x = g(rng), y = g(rng), z = g(rng);
    const float l = std::sqrt(x * x + y * y + z * z);
    PointT p;
    p.x = cx + radius * x / l;
    p.y = radius * y / l;
    p.z = radius * z / l;
    cloud->push_back(p);
  }
  return cloud;
}

template <typename PointT>
void
fastParameters(pcl::SimplexMeshReconstruction<PointT>& s)
{
  s.setInitialVertices(180);
  s.setMaxVertices(800);
  s.setIterations(120);
}

pcl::PointCloud<pcl::PointXYZ>
verticesOf(const pcl::PolygonMesh& mesh)
{
  pcl::PointCloud<pcl::PointXYZ> v;
  pcl::fromPCLPointCloud2(mesh.cloud, v);
  return v;
}

} // namespace

TEST(SimplexMeshReconstruction, ReconstructsAClosedSphere)
{
  const float R = 0.3f;
  auto cloud = sphereCloud<pcl::PointXYZ>(4000, R);
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  s.setInputCloud(cloud);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  const auto& sm = s.getSimplexMesh();
  EXPECT_GE(sm.numVertices(), 720u); // 180 -> 720 uniformly, then adaptive refinement
  EXPECT_LE(sm.numVertices(), 800u);
  // The base class copies the input into output.cloud; the adapter must overwrite it with the
  // mesh's own vertices (simplex vertices + one point per face for the triangle fans).
  const auto v = verticesOf(mesh);
  EXPECT_EQ(v.size(), sm.numVertices() + sm.numFaces());
  EXPECT_NE(v.size(), cloud->size());
  for (const auto& p : v)
    EXPECT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), R, 0.02 * R);
  const pcl_simplex::TriangleMesh t = pcl_simplex::toTriangleMesh(mesh);
  EXPECT_TRUE(pcl_simplex::checkTriangleMesh(t).isClosedManifold());
  EXPECT_GT(pcl_simplex::signedVolume(t), 0.0);
}

TEST(SimplexMeshReconstruction, OpensTheSurfaceWhereDataIsMissing)
{
  // A unit sphere seen from above: its cap below z = -0.5 (radius 0.87) has no data.
  auto sphere = sphereCloud<pcl::PointXYZ>(6000, 1.0f);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : *sphere)
    if (p.z > -0.5f)
      cloud->push_back(p);
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  s.setInitialShape(pcl_simplex::InitialShape::Sphere); // a closed model, opened where the data is missing
  s.setInputCloud(cloud);
  pcl::PolygonMesh open_mesh;
  s.reconstruct(open_mesh);
  ASSERT_FALSE(open_mesh.polygons.empty());
  EXPECT_GT(s.getResult().end_contours, 0u);
  const pcl_simplex::TriangleMeshTopology open_check = pcl_simplex::checkTriangleMesh(pcl_simplex::toTriangleMesh(open_mesh));
  EXPECT_GT(open_check.boundary_edges, 0u);
  EXPECT_EQ(open_check.non_manifold_edges, 0u);
  EXPECT_EQ(open_check.non_manifold_vertices, 0u);
  // The membrane across the unseen cap is gone: no output vertex lies far below the data.
  ASSERT_GT(s.getResult().point_spacing, 0.0);
  for (const auto& p : verticesOf(open_mesh))
    ASSERT_GT(p.z, -0.5f - 0.1f) << "a vertex far below the data";
  s.setOpenMissing(0.0);
  pcl::PolygonMesh closed_mesh;
  s.reconstruct(closed_mesh);
  EXPECT_EQ(s.getResult().end_contours, 0u);
  EXPECT_TRUE(pcl_simplex::checkTriangleMesh(pcl_simplex::toTriangleMesh(closed_mesh)).isClosedManifold());
}

TEST(SimplexMeshReconstruction, IgnoresScatteredOutliers)
{
  const float R = 0.5f;
  auto cloud = sphereCloud<pcl::PointXYZ>(5000, R);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.1f * R, 1.1f * R);
  std::size_t scattered = 0;
  while (scattered < 250) { // 5 % uniform outliers in the box, more than 0.3 R off the surface
    pcl::PointXYZ p(u(rng), u(rng), u(rng));
    if (std::abs(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) - R) < 0.3f * R)
      continue;
    cloud->push_back(p);
    ++scattered;
  }
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  s.setInputCloud(cloud);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  EXPECT_GE(s.getRemovedOutliers(), 240u);
  EXPECT_LE(s.getRemovedOutliers(), 255u);
  for (const auto& p : verticesOf(mesh))
    ASSERT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), R, 0.03 * R);
  s.setOutlierFactor(0.5); // neither off nor > 1
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());
  s.setOutlierFactor(1e7); // above the core's bound: an error, not an exception out of reconstruct()
  EXPECT_NO_THROW(s.reconstruct(mesh));
  EXPECT_TRUE(mesh.polygons.empty());
}

TEST(SimplexMeshReconstruction, NoisyDataIsAveragedOverMoreNeighbours)
{
  const float R = 0.5f;
  auto clean = sphereCloud<pcl::PointXYZ>(6000, R);
  pcl::PointCloud<pcl::PointXYZ>::Ptr noisy(new pcl::PointCloud<pcl::PointXYZ>(*clean));
  std::mt19937 rng(4);
  std::normal_distribution<float> g(0.f, 0.012f); // about one point spacing
  for (auto& p : *noisy) {
    p.x += g(rng);
    p.y += g(rng);
    p.z += g(rng);
  }
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  // Over the simplex vertices, the output's first ones (the fans' face points follow): the points
  // the attraction places (a clean fit's face points lie where the tangent planes meet, off the
  // sphere by design, triangulation.h).
  auto meanRadialError = [R, &s](const pcl::PolygonMesh& mesh) {
    double sum = 0.0;
    const auto v = verticesOf(mesh);
    const std::size_t n = std::min(v.size(), s.getResult().mesh.numVertices());
    for (std::size_t i = 0; i < n; ++i)
      sum += std::abs(std::sqrt(v[i].x * v[i].x + v[i].y * v[i].y + v[i].z * v[i].z) - R);
    return sum / static_cast<double>(std::max<std::size_t>(1, n));
  };
  fastParameters(s);
  EXPECT_EQ(s.getNeighbors(), 0); // chosen from the data by default
  s.setInputCloud(clean);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  EXPECT_EQ(s.getUsedNeighbors(), 1); // one clean sample: the closest point
  EXPECT_LT(s.getNoiseRatio(), 0.15);
  const double clean_automatic = meanRadialError(mesh);
  s.setNeighbors(4);
  s.reconstruct(mesh);
  // The mean of 4 points lies inside the sphere: the closest point fits the clean sample closer.
  EXPECT_LT(clean_automatic, meanRadialError(mesh));
  s.setNeighbors(0);
  s.setInputCloud(noisy);
  s.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  EXPECT_GT(s.getNoiseRatio(), 0.4);
  EXPECT_GT(s.getUsedNeighbors(), 8);
  const double automatic = meanRadialError(mesh);
  s.setNeighbors(4);
  s.reconstruct(mesh);
  EXPECT_EQ(s.getUsedNeighbors(), 4);
  EXPECT_DOUBLE_EQ(s.getNoiseRatio(), 0.0);
  EXPECT_LT(automatic, meanRadialError(mesh));
  // The noise deviation and the refinement's noise stop: with the points' own k the fit stops
  // below its budget where it reaches the noise; with the stop off it refines to the budget.
  s.setNeighbors(0);
  s.reconstruct(mesh);
  EXPECT_NEAR(s.getNoiseDeviation() / 0.012, 1.0, 0.15);
  EXPECT_TRUE(s.getResult().refinement_at_noise);
  EXPECT_LT(s.getResult().mesh.numVertices() + 2, s.getResult().vertex_budget);
  s.setRefineNoiseStop(0.0);
  s.reconstruct(mesh);
  EXPECT_FALSE(s.getResult().refinement_at_noise);
  EXPECT_GE(s.getResult().mesh.numVertices() + 2, s.getResult().vertex_budget);
  s.setRefineNoiseStop(-1.0);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());
  s.setRefineNoiseStop(pcl_simplex::kSqrt2);
  s.setNeighbors(-1);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());
  s.setNeighbors(65);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());
}

TEST(SimplexMeshReconstruction, PolygonOutputAndCloudOverload)
{
  auto cloud = sphereCloud<pcl::PointXYZ>(2000, 1.0f);
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  s.setOutputPolygons(true);
  s.setInputCloud(cloud);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  EXPECT_EQ(mesh.polygons.size(), s.getSimplexMesh().numSurfaceFaces());
  EXPECT_EQ(verticesOf(mesh).size(), s.getSimplexMesh().numVertices());
  pcl::PointCloud<pcl::PointXYZ> points;
  std::vector<pcl::Vertices> polygons;
  s.reconstruct(points, polygons);
  EXPECT_EQ(points.size(), s.getSimplexMesh().numVertices());
  EXPECT_EQ(polygons.size(), s.getSimplexMesh().numSurfaceFaces());
}

TEST(SimplexMeshReconstruction, BadInputGivesAnEmptyMeshNotACrash)
{
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh); // no input at all (stock PCL 1.13 reconstructors segfault here)
  EXPECT_TRUE(mesh.polygons.empty());

  pcl::PointCloud<pcl::PointXYZ>::Ptr empty(new pcl::PointCloud<pcl::PointXYZ>);
  s.setInputCloud(empty);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());

  pcl::PointCloud<pcl::PointXYZ>::Ptr nan_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 100; ++i)
    nan_cloud->push_back(pcl::PointXYZ(nan, nan, nan));
  nan_cloud->is_dense = false;
  s.setInputCloud(nan_cloud);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());

  pcl::PointCloud<pcl::PointXYZ>::Ptr three(new pcl::PointCloud<pcl::PointXYZ>);
  three->push_back({0, 0, 0});
  three->push_back({1, 0, 0});
  three->push_back({0, 1, 0});
  s.setInputCloud(three);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());

  pcl::PointCloud<pcl::PointXYZ>::Ptr same(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 50; ++i)
    same->push_back({1, 2, 3});
  s.setInputCloud(same);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());

  auto good = sphereCloud<pcl::PointXYZ>(500, 1.0f);
  s.setInputCloud(good);
  for (double bad : {-1.0, 0.0 / 0.0, 7.0}) {
    s.setAlpha(bad);
    s.reconstruct(mesh);
    EXPECT_TRUE(mesh.polygons.empty()) << "alpha " << bad;
  }
  s.setAlpha(0.3);
  s.setMaxVertices(-5);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());
}

TEST(SimplexMeshReconstruction, SkipsNaNPointsAndRespectsIndices)
{
  // Sphere A (radius 1 at the origin) plus sphere B far away; indices select A only; NaNs mixed in.
  auto cloud = sphereCloud<pcl::PointXYZ>(3000, 1.0f);
  auto other = sphereCloud<pcl::PointXYZ>(3000, 1.0f, 10.0f, 2);
  pcl::IndicesPtr indices(new pcl::Indices);
  for (int i = 0; i < static_cast<int>(cloud->size()); ++i)
    indices->push_back(i);
  *cloud += *other;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 50; ++i) {
    indices->push_back(static_cast<int>(cloud->size()));
    cloud->push_back(pcl::PointXYZ(nan, 0.f, nan));
  }
  cloud->is_dense = false;
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  s.setInputCloud(cloud);
  s.setIndices(indices);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  for (const auto& p : verticesOf(mesh)) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    EXPECT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 1.0, 0.03);
  }
}

TEST(SimplexMeshReconstruction, OtherPointTypesAndAUserSearchMethod)
{
  auto normals = sphereCloud<pcl::PointNormal>(1500, 1.0f);
  pcl::SimplexMeshReconstruction<pcl::PointNormal> a;
  fastParameters(a);
  a.setInputCloud(normals);
  pcl::PolygonMesh mesh;
  a.reconstruct(mesh);
  EXPECT_FALSE(mesh.polygons.empty());

  auto rgb = sphereCloud<pcl::PointXYZRGB>(1500, 1.0f);
  pcl::SimplexMeshReconstruction<pcl::PointXYZRGB> b;
  fastParameters(b);
  b.setInputCloud(rgb);
  pcl::search::KdTree<pcl::PointXYZRGB>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZRGB>);
  b.setSearchMethod(tree); // the user's search method is used instead of the batched FLANN index
  b.reconstruct(mesh);
  EXPECT_FALSE(mesh.polygons.empty());
  for (const auto& p : verticesOf(mesh))
    EXPECT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 1.0, 0.03);
}

TEST(SimplexMeshReconstruction, ProgressCallbackCancels)
{
  auto cloud = sphereCloud<pcl::PointXYZ>(1000, 1.0f);
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  s.setInputCloud(cloud);
  int last = 0;
  s.setProgressCallback([&](int iteration, int stage, double residual) {
    EXPECT_TRUE(stage == 1 || stage == 2);
    EXPECT_TRUE(std::isfinite(residual));
    last = iteration;
    return iteration < 7;
  });
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  EXPECT_EQ(last, 7);
  EXPECT_TRUE(s.getResult().cancelled);
  EXPECT_FALSE(mesh.polygons.empty()); // the mesh reached so far is output
}

TEST(SimplexMeshReconstruction, ProgressInfoCallbackSeesTheCoresReportAndCancels)
{
  // The full report reaches the caller: vertices of the mesh, elapsed time going forward; false
  // cancels, and setting the three-value callback afterwards replaces it.
  auto cloud = sphereCloud<pcl::PointXYZ>(1000, 1.0f);
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  fastParameters(s);
  s.setInputCloud(cloud);
  int calls = 0;
  double elapsed = -1.0;
  s.setProgressInfoCallback([&](const pcl_simplex::ProgressInfo& info) {
    EXPECT_GE(info.elapsed, elapsed);
    elapsed = info.elapsed;
    if (info.stage == 0) // start-up steps: no mesh yet
      return true;
    ++calls;
    EXPECT_GE(info.vertices, 20u);
    EXPECT_GE(info.seconds_left, 0.0);
    elapsed = info.elapsed;
    return info.iteration < 5;
  });
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  EXPECT_EQ(calls, 5);
  EXPECT_TRUE(s.getResult().cancelled);
  int plain = 0;
  s.setProgressCallback([&](int, int, double) { return ++plain < 3; });
  s.reconstruct(mesh);
  EXPECT_EQ(plain, 3);
  EXPECT_EQ(calls, 5); // the info callback was replaced
}

TEST(SimplexMeshReconstruction, InitialMeshFromAPolygonMesh)
{
  // A closed cube as the initial mesh (converted to its dual), and an open one rejected.
  pcl::PointCloud<pcl::PointXYZ> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(pcl::PointXYZ((i & 1) ? 2.f : -2.f, (i & 2) ? 2.f : -2.f, (i & 4) ? 2.f : -2.f));
  pcl::PolygonMesh cube;
  pcl::toPCLPointCloud2(corners, cube.cloud);
  const int tris[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : tris) {
    pcl::Vertices v;
    v.vertices = {t[0], t[1], t[2]};
    cube.polygons.push_back(v);
  }
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  ASSERT_TRUE(s.setInitialMesh(cube));
  pcl::PolygonMesh open = cube;
  open.polygons.pop_back();
  EXPECT_FALSE(s.setInitialMesh(open));
  ASSERT_TRUE(s.setInitialMesh(cube));
  s.setMaxVertices(12 * 16);
  s.setIterations(150);
  auto cloud = sphereCloud<pcl::PointXYZ>(3000, 1.0f);
  s.setInputCloud(cloud);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  EXPECT_EQ(s.getSimplexMesh().numVertices(), 12u * 16u); // 12 -> 48 -> 192
  EXPECT_FALSE(mesh.polygons.empty());
}

TEST(SimplexMeshReconstruction, DocumentedDefaultsAreTheCoresDefaults)
{
  // Every "(default X)" written in the adapter's header above a setter must be the value its
  // getter returns on a new object, and that value must be the core's ReconstructionParams{}:
  // one set of defaults, whoever runs the fit.
  std::ifstream header(PCL_SIMPLEX_SOURCE_DIR "/include/pcl_simplex/simplex_mesh_reconstruction.h");
  ASSERT_TRUE(header.good());
  const std::string text((std::istreambuf_iterator<char>(header)), std::istreambuf_iterator<char>());
  std::map<std::string, double> documented;
  const std::regex doc(R"(\(default ([0-9.eE+-]+)\)[^\n]*\n(?:[^\n]*\n)*?\s*inline void (set\w+)\s*\()");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), doc); it != std::sregex_iterator(); ++it)
    documented[(*it)[2]] = std::stod((*it)[1]);
  const pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  const pcl_simplex::ReconstructionParams core;
  const std::map<std::string, std::pair<double, double>> actual = {
      {"setInitialVertices", {s.getInitialVertices(), core.approach.initial_vertices}},
      {"setMaxVertices", {s.getMaxVertices(), core.max_vertices}},
      {"setIterations", {s.getIterations(), core.dynamics.iterations}},
      {"setAlpha", {s.getAlpha(), core.dynamics.alpha}},
      {"setBeta", {s.getBeta(), core.dynamics.beta}},
      {"setDamping", {s.getDamping(), core.dynamics.damping}},
      {"setRigidity", {s.getRigidity(), core.approach.rigidity}},
      {"setMinRigidity", {s.getMinRigidity(), core.levels.min_rigidity}},
      {"setDistance", {s.getDistance(), core.levels.distance}},
      {"setInitialDistance", {s.getInitialDistance(), core.approach.distance}},
      {"setConvergence", {s.getConvergence(), core.dynamics.convergence}},
      {"setDataAttraction", {s.getDataAttraction(), core.dynamics.data_attraction}},
      {"setNeighbors", {s.getNeighbors(), core.data.neighbors}},
      {"setOutlierFactor", {s.getOutlierFactor(), core.data.outlier_factor}},
      {"setAdaptationGain", {s.getAdaptationGain(), core.adaptation.gamma}},
      {"setAdaptEvery", {s.getAdaptEvery(), core.adaptation.every}},
      {"setRefine", {s.getRefine(), core.refinement.threshold}},
      {"setOpenMissing", {s.getOpenMissing(), core.cleanup.open_missing}},
      {"setUntanglePasses", {s.getUntanglePasses(), core.cleanup.untangle_passes}},
      {"setNumberOfThreads", {s.getNumberOfThreads(), core.threads}},
  };
  for (const auto& [setter, values] : actual) {
    ASSERT_TRUE(documented.count(setter)) << setter << " has no \"(default X)\" in the header";
    EXPECT_DOUBLE_EQ(documented[setter], values.first) << setter << ": documented vs getter";
    EXPECT_DOUBLE_EQ(values.first, values.second) << setter << ": adapter vs core";
  }
  for (const auto& [setter, value] : documented)
    EXPECT_TRUE(actual.count(setter)) << setter << " documents a default (" << value << ") this test does not check";
}

TEST(SimplexMeshReconstruction, OutputVerticesCarryTheNearestInputPointsColourAndIntensity)
{
  // Red above the equator, blue below; alpha 200. Every output vertex takes the colour of its
  // nearest input point, so a vertex clearly above (below) the equator is red (blue).
  auto cloud = sphereCloud<pcl::PointXYZRGBA>(2000, 1.0f);
  for (auto& p : *cloud) {
    p.r = p.z > 0.f ? 255 : 0;
    p.g = 0;
    p.b = p.z > 0.f ? 0 : 255;
    p.a = 200;
  }
  pcl::SimplexMeshReconstruction<pcl::PointXYZRGBA> s; // links without PCL_NO_PRECOMPILE
  fastParameters(s);
  s.setInputCloud(cloud);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  bool has_rgba = false;
  for (const auto& f : mesh.cloud.fields)
    has_rgba = has_rgba || f.name == "rgba";
  EXPECT_TRUE(has_rgba);
  pcl::PointCloud<pcl::PointXYZRGBA> v;
  pcl::fromPCLPointCloud2(mesh.cloud, v);
  const auto& sm = s.getSimplexMesh();
  ASSERT_EQ(v.size(), sm.numVertices() + sm.numFaces());
  int above = 0, below = 0;
  for (const auto& p : v) {
    EXPECT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 1.0, 0.03); // its own position
    EXPECT_EQ(p.a, 200);
    if (p.z > 0.15f) {
      ++above;
      EXPECT_EQ(p.r, 255);
      EXPECT_EQ(p.b, 0);
    }
    else if (p.z < -0.15f) {
      ++below;
      EXPECT_EQ(p.r, 0);
      EXPECT_EQ(p.b, 255);
    }
  }
  EXPECT_GT(above, 100);
  EXPECT_GT(below, 100);

  // Intensity = x of the point: a vertex's intensity is its nearest point's x, within the
  // nearest-point distance (less than 0.15 on 2,000 points over the unit sphere).
  auto xyzi = sphereCloud<pcl::PointXYZI>(2000, 1.0f);
  for (auto& p : *xyzi)
    p.intensity = p.x;
  pcl::SimplexMeshReconstruction<pcl::PointXYZI> si;
  fastParameters(si);
  si.setInputCloud(xyzi);
  pcl::PointCloud<pcl::PointXYZI> points;
  std::vector<pcl::Vertices> polygons;
  si.reconstruct(points, polygons);
  ASSERT_FALSE(points.empty());
  ASSERT_FALSE(polygons.empty());
  for (const auto& p : points)
    EXPECT_NEAR(p.intensity, p.x, 0.15);
}

TEST(SimplexMeshReconstruction, OutputNormalsAreTheMeshsOutwardNormals)
{
  // Input normals all +x (wrong almost everywhere): the output's come from the mesh, so on a
  // sphere they are radial and point outward.
  auto cloud = sphereCloud<pcl::PointXYZINormal>(2000, 1.0f);
  for (auto& p : *cloud) {
    p.normal_x = 1.f;
    p.normal_y = p.normal_z = 0.f;
  }
  pcl::SimplexMeshReconstruction<pcl::PointXYZINormal> s;
  fastParameters(s);
  s.setInputCloud(cloud);
  for (bool polygons : {false, true}) {
    s.setOutputPolygons(polygons);
    pcl::PolygonMesh mesh;
    s.reconstruct(mesh);
    ASSERT_FALSE(mesh.polygons.empty());
    pcl::PointCloud<pcl::PointXYZINormal> v;
    pcl::fromPCLPointCloud2(mesh.cloud, v);
    double worst = 1.0;
    for (const auto& p : v) {
      const Eigen::Vector3f radial = p.getVector3fMap().normalized();
      EXPECT_NEAR(p.getNormalVector3fMap().norm(), 1.0, 1e-5);
      worst = std::min(worst, static_cast<double>(radial.dot(p.getNormalVector3fMap())));
    }
    EXPECT_GT(worst, 0.95) << (polygons ? "polygons" : "triangles");
  }
}

TEST(SimplexMeshReconstruction, ReconstructsThroughPclsBaseInterface)
{
  // Used as a pcl::PCLSurfaceBase, as a pipeline holding any reconstructor would.
  auto cloud = sphereCloud<pcl::PointXYZRGBNormal>(1500, 1.0f);
  pcl::SimplexMeshReconstruction<pcl::PointXYZRGBNormal> s;
  fastParameters(s);
  pcl::PCLSurfaceBase<pcl::PointXYZRGBNormal>& base = s;
  pcl::PolygonMesh mesh;
  base.reconstruct(mesh); // no input: an error, an empty mesh, no crash
  EXPECT_TRUE(mesh.polygons.empty());
  EXPECT_TRUE(mesh.cloud.data.empty());
  base.setInputCloud(cloud);
  base.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  const pcl_simplex::TriangleMesh t = pcl_simplex::toTriangleMesh(mesh);
  EXPECT_TRUE(pcl_simplex::checkTriangleMesh(t).isClosedManifold());
  EXPECT_EQ(t.points.size(), s.getSimplexMesh().numVertices() + s.getSimplexMesh().numFaces());
  // A failing fit after a good one leaves nothing of the input or of the previous mesh.
  s.setAlpha(-1.0);
  base.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());
  EXPECT_TRUE(mesh.cloud.data.empty());
}

TEST(SimplexMeshReconstruction, ModelFromPartsJoinsTheHalvesOfAnEllipsoid)
{
  // The two halves of an ellipsoid (semi-axes 0.15, 0.15, 0.45) as parts (indices into the cloud,
  // a NaN point among them skipped): each is fitted apart, they meet at z = 0, are connected and
  // refitted into one closed ellipsoid.
  const float a = 0.15f, c = 0.45f;
  auto cloud = sphereCloud<pcl::PointXYZ>(8000, 1.f, 0.f, 7);
  for (auto& p : *cloud) {
    p.x *= a;
    p.y *= a;
    p.z *= c;
  }
  pcl::PointXYZ nan_point;
  nan_point.x = nan_point.y = nan_point.z = std::numeric_limits<float>::quiet_NaN();
  cloud->push_back(nan_point);
  std::vector<pcl::Indices> parts(2);
  for (std::size_t i = 0; i < cloud->size(); ++i)
    parts[std::isfinite((*cloud)[i].z) && (*cloud)[i].z < 0.f ? 0 : 1].push_back(static_cast<pcl::index_t>(i));
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> s;
  s.setInitialVertices(180);
  s.setMaxVertices(2000);
  s.setInputCloud(cloud);
  s.setParts(parts);
  pcl::PolygonMesh mesh;
  s.reconstruct(mesh);
  ASSERT_FALSE(mesh.polygons.empty());
  const pcl_simplex::PartsResult& pr = s.getPartsResult();
  ASSERT_EQ(pr.junctions.size(), 1u);
  EXPECT_EQ(pr.junctions[0].problem, "");
  EXPECT_EQ(pr.part_vertices.size(), 2u);
  // On the ellipsoid: its implicit radius sqrt((x/a)^2 + (y/a)^2 + (z/c)^2) within 3 % of 1.
  for (const auto& p : verticesOf(mesh))
    EXPECT_NEAR(std::sqrt(p.x * p.x / (a * a) + p.y * p.y / (a * a) + p.z * p.z / (c * c)), 1.0, 0.03);
  const pcl_simplex::TriangleMesh t = pcl_simplex::toTriangleMesh(mesh);
  const auto topo = pcl_simplex::checkTriangleMesh(t);
  EXPECT_TRUE(topo.isClosedManifold());
  EXPECT_EQ(topo.components, 1u);
  EXPECT_EQ(topo.genus, 0);

  // An index outside the cloud: an empty mesh and no result, not a crash.
  parts[0].push_back(static_cast<pcl::index_t>(cloud->size()));
  s.setParts(parts);
  s.reconstruct(mesh);
  EXPECT_TRUE(mesh.polygons.empty());
  s.clearParts();
  EXPECT_TRUE(s.getParts().empty());
}
