// The volume image (volume_image.h) and its iso-surface points (iso_points.h) on analytic volumes:
// sampled distance fields of a sphere and a torus, and smoothed steps across them, on anisotropic
// grids with a non-zero origin. Every expected value comes from the analytic surface.
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/iso_points.h>
#include <pcl_simplex/core/volume_image.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

using namespace pcl_simplex;

namespace {

// Anisotropic voxels (the CT head is 3.2 x 3.2 x 1.5 mm) and an origin away from 0.
const Vec3 kSpacing{0.7, 0.9, 0.6};
const Vec3 kOrigin{-23.4, 11.7, -5.3};
constexpr double kVoxel = 0.6; // the smallest spacing: "a voxel" of the tolerances

/** A volume whose voxels hold f at their world positions, covering centre +- half_extent; its origin
  * is off the centre's voxel grid (the surface meets the voxels at arbitrary fractions). */
VolumeImage
sampled(const Vec3& centre, const Vec3& half_extent, const std::function<double(const Vec3&)>& f)
{
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a)
    dims[a] = static_cast<int>(std::ceil(2.0 * half_extent[a] / kSpacing[a])) + 1;
  const Vec3 origin = centre - half_extent + Vec3{0.123, -0.217, 0.071};
  const std::size_t n = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  const VolumeImage grid(dims, kSpacing, origin, std::vector<float>(n, 0.0f));
  std::vector<float> values(n);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        values[grid.index(i, j, k)] = static_cast<float>(f(grid.voxelToWorld({double(i), double(j), double(k)})));
  return VolumeImage(dims, kSpacing, origin, std::move(values));
}

// Signed distances (negative inside), their outward normals, and a surface point per (u, v) in [0, 1)^2.
struct Shape
{
  std::function<double(const Vec3&)> sdf;
  std::function<Vec3(const Vec3&)> normal; // unit outward normal at a point near the surface
  std::function<Vec3(double, double)> surface;
  Vec3 centre, half_extent;
};

const Vec3 kCentre{1.3, 30.2, 12.9};

Shape
sphere(double R)
{
  Shape s;
  s.centre = kCentre;
  s.half_extent = {R + 9.0, R + 9.0, R + 9.0};
  s.sdf = [R](const Vec3& p) { return norm(p - kCentre) - R; };
  s.normal = [](const Vec3& p) { return normalized(p - kCentre); };
  s.surface = [R](double u, double v) {
    const double z = 2.0 * u - 1.0, phi = 2.0 * kPi * v, r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return kCentre + R * Vec3{r * std::cos(phi), r * std::sin(phi), z};
  };
  return s;
}

/** Torus around the z axis through kCentre: tube radius a at distance Rt from the axis. */
Shape
torus(double Rt, double a)
{
  Shape s;
  s.centre = kCentre;
  s.half_extent = {Rt + a + 9.0, Rt + a + 9.0, a + 9.0};
  s.sdf = [Rt, a](const Vec3& p) {
    const Vec3 q = p - kCentre;
    return std::hypot(std::hypot(q.x, q.y) - Rt, q.z) - a;
  };
  s.normal = [Rt](const Vec3& p) {
    const Vec3 q = p - kCentre;
    const double rho = std::hypot(q.x, q.y);
    const Vec3 axis_point{q.x / rho * Rt, q.y / rho * Rt, 0.0};
    return normalized(q - axis_point);
  };
  s.surface = [Rt, a](double u, double v) {
    const double phi = 2.0 * kPi * u, theta = 2.0 * kPi * v;
    return kCentre + Vec3{(Rt + a * std::cos(theta)) * std::cos(phi), (Rt + a * std::cos(theta)) * std::sin(phi),
                          a * std::sin(theta)};
  };
  return s;
}

/** A blurred step across the surface: 1000 inside, 0 outside, Gaussian profile of width sigma. */
std::function<double(const Vec3&)>
smoothedStep(const Shape& s, double sigma)
{
  return [s, sigma](const Vec3& p) { return 500.0 * std::erfc(s.sdf(p) / (sigma * std::sqrt(2.0))); };
}

} // namespace

// ---------------------------------------------------------------------------------------------
// VolumeImage
// ---------------------------------------------------------------------------------------------

TEST(VolumeImage, RejectsBadGeometryAndValues)
{
  const std::vector<float> eight(8, 1.0f);
  EXPECT_THROW(VolumeImage({1, 2, 4}, {1, 1, 1}, {0, 0, 0}, eight), InvalidInputError);
  EXPECT_THROW(VolumeImage({2, 2, 2}, {1, 0, 1}, {0, 0, 0}, eight), InvalidInputError);
  EXPECT_THROW(VolumeImage({2, 2, 2}, {1, -1, 1}, {0, 0, 0}, eight), InvalidInputError);
  EXPECT_THROW(VolumeImage({2, 2, 2}, {1, 1, 1}, {0, std::nan(""), 0}, eight), InvalidInputError);
  EXPECT_THROW(VolumeImage({2, 2, 3}, {1, 1, 1}, {0, 0, 0}, eight), InvalidInputError);
  std::vector<float> bad = eight;
  bad[5] = std::numeric_limits<float>::infinity();
  try {
    VolumeImage({2, 2, 2}, {1, 1, 1}, {0, 0, 0}, bad);
    FAIL() << "no error for an infinite value";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 0, 1)"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(VolumeImage({2, 2, 2}, {1, 1, 1}, {0, 0, 0}, eight));
}

TEST(VolumeImage, WorldAndVoxelCoordinates)
{
  const VolumeImage image({5, 6, 7}, kSpacing, kOrigin, std::vector<float>(5 * 6 * 7, 0.0f));
  EXPECT_EQ(image.index(1, 2, 3), 1u + 5u * (2u + 6u * 3u));
  const Vec3 u{1.25, 4.5, 0.75};
  const Vec3 w = image.voxelToWorld(u);
  EXPECT_NEAR(w.x, kOrigin.x + 1.25 * kSpacing.x, 1e-12);
  EXPECT_NEAR(w.y, kOrigin.y + 4.5 * kSpacing.y, 1e-12);
  EXPECT_NEAR(w.z, kOrigin.z + 0.75 * kSpacing.z, 1e-12);
  const Vec3 back = image.worldToVoxel(w);
  EXPECT_NEAR(norm(back - u), 0.0, 1e-12);
  const Bounds b = image.bounds();
  EXPECT_NEAR(norm(b.min - kOrigin), 0.0, 1e-12);
  EXPECT_NEAR(b.max.z, kOrigin.z + 6 * kSpacing.z, 1e-12);
  EXPECT_TRUE(image.insideVoxel({4.0, 5.0, 6.0}));
  EXPECT_FALSE(image.insideVoxel({4.0, 5.0, 6.01}));
  EXPECT_DOUBLE_EQ(image.minSpacing(), 0.6);
}

TEST(VolumeImage, TrilinearSampleAndGradientAreExactOnLinearImages)
{
  // Trilinear interpolation and central differences reproduce an affine function exactly.
  const Vec3 g{2.5, -1.25, 0.5};
  const auto f = [&](const Vec3& p) { return 3.0 + dot(g, p - kOrigin); };
  std::array<int, 3> dims{9, 7, 11};
  VolumeImage geometry(dims, kSpacing, kOrigin, std::vector<float>(9 * 7 * 11, 0.0f));
  std::vector<float> values(geometry.size());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        values[geometry.index(i, j, k)] = static_cast<float>(f(geometry.voxelToWorld({double(i), double(j), double(k)})));
  const VolumeImage image(dims, kSpacing, kOrigin, values);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    const Vec3 u{unit(rng) * 8, unit(rng) * 6, unit(rng) * 10};
    const Vec3 p = image.voxelToWorld(u);
    EXPECT_NEAR(image.sample(p), f(p), 1e-4); // float voxels
    EXPECT_NEAR(norm(image.gradient(p) - g), 0.0, 1e-4);
  }
  // Outside, the position is clamped onto the box.
  const Vec3 far = image.voxelToWorld({-3.0, 2.0, 4.0});
  EXPECT_NEAR(image.sample(far), f(image.voxelToWorld({0.0, 2.0, 4.0})), 1e-4);
  for (float m : image.gradientMagnitude(2))
    EXPECT_NEAR(m, norm(g), 1e-3);
}

// ---------------------------------------------------------------------------------------------
// Iso-surface points
// ---------------------------------------------------------------------------------------------

TEST(IsoPoints, VoxelEdgeCrossingsOfASphere)
{
  const double R = 14.0;
  const Shape s = sphere(R);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const std::vector<Vec3> points = isoSurfacePoints(image, 0.0, 1, 2);
  // Lines parallel to x cross the sphere twice within its projected disk pi R^2, one line per
  // s_y s_z: 2 pi R^2 / (s_y s_z) crossings of x edges, and so on for y and z.
  const double expected = 2.0 * kPi * R * R *
                          (1.0 / (kSpacing.y * kSpacing.z) + 1.0 / (kSpacing.x * kSpacing.z) +
                           1.0 / (kSpacing.x * kSpacing.y));
  EXPECT_NEAR(static_cast<double>(points.size()), expected, 0.01 * expected);
  for (const Vec3& p : points) // linear along an edge: within s^2 / (8 R) of the sphere
    ASSERT_LE(std::abs(s.sdf(p)), 0.05 * kVoxel);
  EXPECT_EQ(isoSurfacePoints(image, 0.0, 1, 1), points); // any thread count
  const std::vector<Vec3> every3rd = isoSurfacePoints(image, 0.0, 3);
  EXPECT_EQ(every3rd.size(), (points.size() + 2) / 3);
  EXPECT_EQ(every3rd[1], points[3]);
}

TEST(IsoPoints, AVoxelOnTheIsoValueIsOnePoint)
{
  std::vector<float> v(27, 0.0f);
  v[13] = 5.0f; // the centre voxel of 3 x 3 x 3 equals the iso-value, its six neighbours are below
  const VolumeImage image({3, 3, 3}, kSpacing, kOrigin, v);
  const std::vector<Vec3> points = isoSurfacePoints(image, 5.0);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(norm(points[0] - image.voxelToWorld({1, 1, 1})), 0.0, 1e-12);
  EXPECT_TRUE(isoSurfacePoints(image, 6.0).empty());
  EXPECT_THROW(isoSurfacePoints(image, 1.0, 0), InvalidInputError);
  EXPECT_THROW(isoSurfacePoints(VolumeImage(), 1.0), InvalidInputError);
}

