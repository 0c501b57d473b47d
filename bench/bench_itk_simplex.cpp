// ITK's simplex mesh in the same run: the time of one deformation iteration of
// itk::DeformableSimplexMesh3DFilter (ITK 5, one thread: its loop over the points is serial) and of
// pcl_simplex's Deformer on the same initial mesh at the same vertex counts.
//
// Set-up as in ITK's own test of the filter: a binary image of an object (here an ellipsoid with
// semi-axes 48, 32 and 25.6 voxels in a 128^3 image, unit spacing: the filter reads the gradient at
// a vertex's coordinates as voxel indices), its gradient magnitude (recursive Gaussian, sigma 1)
// and the gradient of that (sigma 1) as the external force field; the initial mesh is the dual of
// itk::RegularSphereMeshSource's triangulation scaled to the ellipsoid (the state of most steps of
// a fit: every vertex within reach of its force), made a simplex mesh by
// itk::TriangleMeshToSimplexMeshFilter for ITK and by dualOfTriangles() for pcl_simplex, so both
// start from the same vertices. pcl_simplex runs twice: with the image force
// (targets where the image crosses 0.5 along each normal line, O(1) per vertex like ITK's gradient
// lookup) and with 100,000 points sampled on the ellipsoid (FLANN's kd-tree, the point-cloud case).
// An iteration's time is the difference between runs of `long` and `short` iterations, divided by
// the difference (ITK's filter starts over from its input at every Update()).
//
// Usage: pcl_simplex_bench_itk [max resolution 3..8 = 512 .. 524,288 vertices, default 8]
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/image_force.h>
#include <pcl_simplex/core/triangle_mesh.h>
#include <pcl_simplex/core/volume_image.h>
#include <pcl_simplex/flann_closest_point.h>

#include <itkDeformableSimplexMesh3DFilter.h>
#include <itkGradientMagnitudeRecursiveGaussianImageFilter.h>
#include <itkGradientRecursiveGaussianImageFilter.h>
#include <itkImage.h>
#include <itkDefaultDynamicMeshTraits.h>
#include <itkMesh.h>
#include <itkRegularSphereMeshSource.h>
#include <itkSimplexMesh.h>
#include <itkTriangleMeshToSimplexMeshFilter.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace {

constexpr int kSize = 128;
constexpr double kCentre = 64.0;
const double kAxes[3] = {48.0, 32.0, 25.6};
/** How far the external forces reach, in voxels: ITK's (the gradient of a gradient magnitude
  * smoothed with sigma 1) fades within about three voxels of the edge; pcl_simplex's D the same. */
constexpr double kReach = 3.0;
constexpr int kShort = 5, kLong = 25;

using MeshTraits = itk::DefaultDynamicMeshTraits<double, 3, 3, double, double>; // as ITK's test
using TriangleMeshType = itk::Mesh<double, 3, MeshTraits>;
using SimplexMeshType = itk::SimplexMesh<double, 3, MeshTraits>;
using ImageType = itk::Image<float, 3>;

double
seconds(const std::chrono::steady_clock::time_point& start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ImageType::Pointer
ellipsoidImage()
{
  auto image = ImageType::New();
  ImageType::SizeType size;
  size.Fill(kSize);
  image->SetRegions(ImageType::RegionType(size));
  image->Allocate();
  for (int k = 0; k < kSize; ++k)
    for (int j = 0; j < kSize; ++j)
      for (int i = 0; i < kSize; ++i) {
        const double x = (i - kCentre) / kAxes[0], y = (j - kCentre) / kAxes[1], z = (k - kCentre) / kAxes[2];
        image->SetPixel({{i, j, k}}, x * x + y * y + z * z <= 1.0 ? 1.0f : 0.0f);
      }
  return image;
}

TriangleMeshType::Pointer
sphereTriangles(unsigned int resolution)
{
  // The unit sphere mapped onto the ellipsoid afterwards (the source's own non-uniform scale gives
  // a triangulation whose neighbouring triangles disagree in orientation).
  using SourceType = itk::RegularSphereMeshSource<TriangleMeshType>;
  auto source = SourceType::New();
  source->SetResolution(resolution);
  source->Update();
  TriangleMeshType::Pointer mesh = source->GetOutput();
  mesh->DisconnectPipeline();
  for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
    for (int c = 0; c < 3; ++c)
      it.Value()[c] = kCentre + kAxes[c] * it.Value()[c];
  return mesh;
}

/** The same triangulation as pcl_simplex's TriangleMesh, oriented outward. */
pcl_simplex::TriangleMesh
fromItkTriangles(const TriangleMeshType& mesh)
{
  pcl_simplex::TriangleMesh out;
  for (auto it = mesh.GetPoints()->Begin(); it != mesh.GetPoints()->End(); ++it) {
    const auto& p = it.Value();
    out.points.push_back({p[0], p[1], p[2]});
  }
  for (auto it = mesh.GetCells()->Begin(); it != mesh.GetCells()->End(); ++it) {
    if (it.Value()->GetNumberOfPoints() != 3)
      continue;
    const auto* ids = it.Value()->GetPointIds();
    std::array<std::uint32_t, 3> t{static_cast<std::uint32_t>(ids[0]), static_cast<std::uint32_t>(ids[1]),
                                   static_cast<std::uint32_t>(ids[2])};
    const auto onSphere = [&](std::uint32_t i) { // the source's unit sphere: a robust orientation test
      const pcl_simplex::Vec3 p = out.points[i];
      return pcl_simplex::Vec3{(p.x - kCentre) / kAxes[0], (p.y - kCentre) / kAxes[1], (p.z - kCentre) / kAxes[2]};
    };
    const pcl_simplex::Vec3 a = onSphere(t[0]), b = onSphere(t[1]), c = onSphere(t[2]);
    if (pcl_simplex::dot(pcl_simplex::cross(b - a, c - a), a + b + c) < 0.0)
      std::swap(t[1], t[2]);
    out.triangles.push_back(t);
  }
  return out;
}

/** Seconds of ITK's filter for `iterations` iterations from the simplex mesh dual to the sphere's
  * triangulation (made anew for every run: the conversion edits its input, and the filter takes
  * over the simplex mesh's geometry data and frees it). */
template <typename Gradient>
double
itkRun(unsigned int resolution, const Gradient* gradient, int iterations, std::size_t& vertices)
{
  using ToSimplexType = itk::TriangleMeshToSimplexMeshFilter<TriangleMeshType, SimplexMeshType>;
  auto to_simplex = ToSimplexType::New();
  TriangleMeshType::Pointer triangles = sphereTriangles(resolution);
  to_simplex->SetInput(triangles);
  to_simplex->Update();
  SimplexMeshType::Pointer simplex = to_simplex->GetOutput();
  simplex->DisconnectPipeline(); // else the filter's update runs the conversion again on its edited input
  vertices = simplex->GetNumberOfPoints();
  using DeformType = itk::DeformableSimplexMesh3DFilter<SimplexMeshType, SimplexMeshType>;
  auto deform = DeformType::New();
  deform->SetInput(simplex);
  deform->SetGradient(gradient);
  deform->SetAlpha(0.2);
  deform->SetBeta(0.1);
  deform->SetGamma(0.05);
  deform->SetRigidity(1);
  deform->SetIterations(iterations);
  const auto start = std::chrono::steady_clock::now();
  deform->Update();
  return seconds(start);
}

/** Seconds of pcl_simplex's Deformer for `iterations` steps from the dual of the triangulation. */
double
ownRun(const pcl_simplex::TriangleMesh& triangles, const pcl_simplex::NormalLineQuery* image,
       const pcl_simplex::ClosestPointQuery* points, int iterations, double& distance)
{
  pcl_simplex::SimplexMesh mesh = pcl_simplex::dualOfTriangles(triangles);
  pcl_simplex::Deformer deformer(mesh);
  pcl_simplex::DeformationParams params;
  params.alpha = 0.2;
  params.beta = 0.1;
  params.distance = kReach;
  params.threads = 1;
  deformer.setParams(params);
  if (image != nullptr)
    deformer.setNormalLineData(image);
  else
    deformer.setData(points);
  const auto start = std::chrono::steady_clock::now();
  pcl_simplex::StepReport r;
  for (int i = 0; i < iterations; ++i)
    r = deformer.step();
  const double t = seconds(start);
  distance = r.mean_data_distance;
  return t;
}

} // namespace

int
main(int argc, char** argv)
{
  const int max_resolution = argc > 1 ? std::atoi(argv[1]) : 8;
  if (max_resolution < 3 || max_resolution > 8) {
    std::fprintf(stderr, "max resolution %d: expected 3 to 8\n", max_resolution);
    return 1;
  }
  // The force fields, built once.
  ImageType::Pointer image = ellipsoidImage();
  using MagnitudeType = itk::GradientMagnitudeRecursiveGaussianImageFilter<ImageType, ImageType>;
  auto magnitude = MagnitudeType::New();
  magnitude->SetInput(image);
  magnitude->SetSigma(1.0);
  using GradientType = itk::GradientRecursiveGaussianImageFilter<ImageType>;
  auto gradient = GradientType::New();
  gradient->SetInput(magnitude->GetOutput());
  gradient->SetSigma(1.0);
  gradient->Update();
  using ForceImage = itk::Image<itk::CovariantVector<double, 3>, 3>;
  // The filter wants CovariantVector<double, 3> pixels: copy the float gradient over.
  auto force = ForceImage::New();
  force->SetRegions(gradient->GetOutput()->GetLargestPossibleRegion());
  force->Allocate();
  {
    const auto* src = gradient->GetOutput()->GetBufferPointer();
    auto* dst = force->GetBufferPointer();
    const std::size_t n = force->GetLargestPossibleRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        dst[i][c] = src[i][c];
  }
  std::vector<float> values(image->GetBufferPointer(), image->GetBufferPointer() + kSize * kSize * kSize);
  const pcl_simplex::VolumeImage volume({kSize, kSize, kSize}, {1, 1, 1}, {0, 0, 0}, std::move(values));
  const pcl_simplex::IsoCrossingQuery iso(volume, 0.5);
  std::vector<pcl_simplex::Vec3> samples;
  {
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 0; i < 100000; ++i) {
      const pcl_simplex::Vec3 u = pcl_simplex::normalized({g(rng), g(rng), g(rng)});
      samples.push_back({kCentre + kAxes[0] * u.x, kCentre + kAxes[1] * u.y, kCentre + kAxes[2] * u.z});
    }
  }
  const pcl_simplex::FlannClosestPoint kd(samples);

  std::printf("| vertices | ITK 5 DeformableSimplexMesh3DFilter, M vertex-iterations/s | pcl_simplex, image force | "
              "ratio | pcl_simplex, 100k points (FLANN) | ratio | mean distance after %d iterations (image, points; voxels) |\n",
              kLong);
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int resolution = 3; resolution <= max_resolution; ++resolution) {
    const auto res = static_cast<unsigned int>(resolution);
    const pcl_simplex::TriangleMesh own = fromItkTriangles(*sphereTriangles(res));
    std::size_t itk_vertices = 0;
    const double itk_per = (itkRun(res, force.GetPointer(), kLong, itk_vertices) -
                            itkRun(res, force.GetPointer(), kShort, itk_vertices)) /
                           (kLong - kShort);
    const double vertices = static_cast<double>(itk_vertices);
    double d_image = 0.0, d_points = 0.0, unused = 0.0;
    const double image_per = (ownRun(own, &iso, nullptr, kLong, d_image) - ownRun(own, &iso, nullptr, kShort, unused)) /
                             (kLong - kShort);
    const double points_per = (ownRun(own, nullptr, &kd, kLong, d_points) - ownRun(own, nullptr, &kd, kShort, unused)) /
                              (kLong - kShort);
    const auto rate = [&](double per) { return vertices / per / 1e6; };
    std::printf("| %.0f | %.2f | %.2f | %.1fx | %.2f | %.1fx | %.2f, %.2f |\n", vertices, rate(itk_per), rate(image_per),
                itk_per / image_per, rate(points_per), itk_per / points_per, d_image, d_points);
    std::fflush(stdout);
  }
  return 0;
}
