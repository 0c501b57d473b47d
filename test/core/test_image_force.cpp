// The image external force (image_force.h), the volume image it reads (volume_image.h), the
// iso-surface points (iso_points.h) and the fit of a volume (volume_reconstruction.h), on analytic
// volumes: sampled distance fields of a sphere and a torus, and smoothed steps across them, on
// anisotropic grids with a non-zero origin. Every expected value comes from the analytic surface.
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/image_cut.h>
#include <pcl_simplex/core/image_force.h>
#include <pcl_simplex/core/iso_points.h>
#include <pcl_simplex/core/surface_distance_map.h>
#include <pcl_simplex/core/triangulation.h>
#include <pcl_simplex/core/volume_image.h>
#include <pcl_simplex/core/volume_reconstruction.h>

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

namespace {

/** Line search taking crossings of either polarity (the accuracy tests turn half the normals inward). */
LineSearchParams
anyPolarity()
{
  LineSearchParams p;
  p.polarity = Polarity::Any;
  return p;
}

/** A unit vector at angle `tilt` from n, turned by `turn` around it. */
Vec3
tilted(const Vec3& n, double tilt, double turn)
{
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e1 = normalized(cross(n, helper)), e2 = cross(n, e1);
  return std::cos(tilt) * n + std::sin(tilt) * (std::cos(turn) * e1 + std::sin(turn) * e2);
}

struct SearchStats
{
  int queries = 0, found = 0;
  double worst = 0.0; // largest |sdf(target)|, in voxels
};

/** Lines through points offset from the surface by up to max_offset along the normal, tilted by up
  * to 25 degrees, searched within D: the found targets' distance to the analytic surface. */
SearchStats
searchNearSurface(const NormalLineQuery& query, const Shape& s, double max_offset, double D, int count,
                  unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> positions, normals;
  for (int i = 0; i < count; ++i) {
    const Vec3 q = s.surface(unit(rng), unit(rng));
    const Vec3 n = s.normal(q);
    positions.push_back(q + (2.0 * unit(rng) - 1.0) * max_offset * n);
    const Vec3 line = tilted(n, 25.0 * kPi / 180.0 * unit(rng), 2.0 * kPi * unit(rng));
    normals.push_back(i % 2 == 0 ? line : -1.0 * line); // either orientation of the normal
  }
  std::vector<Vec3> targets(positions.size(), Vec3{0, 0, 0});
  std::vector<std::uint8_t> found(positions.size(), 0);
  query.targetsAlongNormals(positions.data(), normals.data(), positions.size(), D, targets.data(), found.data(), 2);
  SearchStats st;
  st.queries = count;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!found[i])
      continue;
    ++st.found;
    EXPECT_TRUE(isFinite(targets[i]));
    EXPECT_LE(norm(targets[i] - positions[i]), D * (1 + 1e-12));
    // On the line through the position.
    EXPECT_LT(norm(cross(targets[i] - positions[i], normals[i])), 1e-9);
    st.worst = std::max(st.worst, std::abs(s.sdf(targets[i])) / kVoxel);
  }
  return st;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Iso mode on distance fields. The trilinear interpolant of a distance field deviates from it by at
// most sum_a s_a^2 / (8 r), r the smallest radius of curvature: 0.025 voxel on the sphere (r = 14),
// 0.035 on the torus (r = 10), so the 0.05-voxel bound measures the search, not the sampling.
// ---------------------------------------------------------------------------------------------

TEST(ImageForce, IsoCrossingOnSphereDistanceField)
{
  const Shape s = sphere(14.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const IsoCrossingQuery query(image, 0.0, anyPolarity());
  const SearchStats st = searchNearSurface(query, s, 2.5, 4.0, 4000, 1);
  EXPECT_EQ(st.found, st.queries); // every line crosses within D
  EXPECT_LE(st.worst, 0.05);
}

TEST(ImageForce, IsoCrossingOnTorusDistanceField)
{
  const Shape s = torus(20.0, 10.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const IsoCrossingQuery query(image, 0.0, anyPolarity());
  const SearchStats st = searchNearSurface(query, s, 2.5, 4.0, 4000, 2);
  EXPECT_EQ(st.found, st.queries);
  EXPECT_LE(st.worst, 0.05);
}

TEST(ImageForce, IsoCrossingOfAnOffsetLevelSet)
{
  // The level set sdf = 2 is the sphere of radius R + 2.
  const Shape s = sphere(12.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const IsoCrossingQuery query(image, 2.0, anyPolarity());
  const Shape bigger = sphere(14.0);
  const SearchStats st = searchNearSurface(query, bigger, 2.0, 3.0, 1000, 3);
  EXPECT_EQ(st.found, st.queries);
  EXPECT_LE(st.worst, 0.05);
}

TEST(ImageForce, NearestOfTwoCrossings)
{
  // A shell between radii 10 and 13 (|sdf| - 1.5 about radius 11.5): from a point at radius 12 the
  // nearest crossing is the outer one (1 away), not the inner one (2 away), along either normal.
  const Shape s = sphere(11.5);
  const auto shell = [&](const Vec3& p) { return std::abs(s.sdf(p)) - 1.5; };
  const VolumeImage image = sampled(s.centre, s.half_extent, shell);
  const IsoCrossingQuery query(image, 0.0, anyPolarity());
  const Vec3 dir = normalized(Vec3{0.3, -0.5, 0.8});
  const Vec3 p = kCentre + 12.0 * dir;
  for (double sign : {1.0, -1.0}) {
    Vec3 t;
    ASSERT_TRUE(query.target(p, sign * dir, 5.0, t));
    EXPECT_NEAR(norm(t - kCentre), 13.0, 0.05 * kVoxel);
  }
  Vec3 t;
  EXPECT_FALSE(query.target(p, dir, 0.9, t)); // both beyond D
  ASSERT_TRUE(query.target(kCentre + 11.2 * dir, dir, 5.0, t));
  EXPECT_NEAR(norm(t - kCentre), 10.0, 0.05 * kVoxel);
}

TEST(ImageForce, PolarityChoosesTheSideOfTheObject)
{
  // A shell between radii 10 and 13, darker inside (|sdf| - 1.5 about radius 11.5). From radius 12,
  // the crossing where the image rises along the normal is the outer one for an outward normal and
  // the inner one for an inward normal; BrighterInside takes the other crossings.
  const Shape s = sphere(11.5);
  const auto shell = [&](const Vec3& p) { return std::abs(s.sdf(p)) - 1.5; };
  const VolumeImage image = sampled(s.centre, s.half_extent, shell);
  LineSearchParams darker, brighter;
  darker.polarity = Polarity::DarkerInside;
  brighter.polarity = Polarity::BrighterInside;
  const IsoCrossingQuery dark(image, 0.0, darker), bright(image, 0.0, brighter);
  const Vec3 dir = normalized(Vec3{-0.6, 0.2, 0.7});
  const Vec3 p = kCentre + 12.0 * dir;
  Vec3 t;
  ASSERT_TRUE(dark.target(p, dir, 5.0, t));
  EXPECT_NEAR(norm(t - kCentre), 13.0, 0.05 * kVoxel);
  ASSERT_TRUE(dark.target(p, -1.0 * dir, 5.0, t));
  EXPECT_NEAR(norm(t - kCentre), 10.0, 0.05 * kVoxel);
  // From radius 14 (outside the shell), the outer wall rises outward: a DarkerInside target, not a
  // BrighterInside one (whose crossings, where the image falls outward, are 4 mm away or more).
  const Vec3 q = kCentre + 14.0 * dir;
  EXPECT_FALSE(bright.target(q, dir, 2.0, t));
  ASSERT_TRUE(dark.target(q, dir, 2.0, t));
  EXPECT_NEAR(norm(t - kCentre), 13.0, 0.05 * kVoxel);
}

TEST(ImageForce, EdgePolarity)
{
  // The smoothed sphere is brighter inside: with an outward normal its edge is a BrighterInside
  // target, with an inward one it is not.
  const Shape s = sphere(14.0);
  const double sigma = 0.9, peak = 1000.0 / (sigma * std::sqrt(2.0 * kPi));
  const VolumeImage image = sampled(s.centre, s.half_extent, smoothedStep(s, sigma));
  const GradientEdgeQuery bright(image, 0.25 * peak); // BrighterInside is the default
  const Vec3 q = s.surface(0.7, 0.1), n = s.normal(q);
  Vec3 t;
  ASSERT_TRUE(bright.target(q + 1.5 * n, n, 3.0, t));
  EXPECT_LE(std::abs(s.sdf(t)), 0.05 * kVoxel);
  EXPECT_FALSE(bright.target(q + 1.5 * n, -1.0 * n, 3.0, t));
}

TEST(SurfaceDistanceMap, NearestSurfacePointEverywhere)
{
  // The iso points of a torus; for positions inside the grid, the map's point is at most one voxel
  // diagonal farther than the brute-force nearest one, and never closer (it is one of the points).
  const Shape s = torus(20.0, 10.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const std::vector<Vec3> points = isoSurfacePoints(image, 0.0);
  const SurfaceDistanceMap map(image, points, 2);
  const double diagonal = norm(kSpacing);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(-1.2, 1.2);
  double excess = 0.0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = kCentre + Vec3{unit(rng) * s.half_extent.x, unit(rng) * s.half_extent.y, unit(rng) * s.half_extent.z};
    Vec3 q;
    ASSERT_TRUE(map.nearest(p, q));
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& x : points)
      best = std::min(best, norm(x - p));
    const double got = norm(q - p);
    EXPECT_GE(got, best - 1e-12);
    if (image.insideVoxel(image.worldToVoxel(p))) {
      EXPECT_LE(got, best + diagonal) << "at " << p.x << " " << p.y << " " << p.z;
    }
    excess += got - best;
  }
  EXPECT_LT(excess / n, 0.1 * diagonal); // and on average much closer than that
  Vec3 q;
  EXPECT_FALSE(map.nearest({std::nan(""), 0, 0}, q));
  EXPECT_THROW(SurfaceDistanceMap(image, {}), InvalidInputError);
  EXPECT_THROW(SurfaceDistanceMap(VolumeImage(), points), InvalidInputError);
  EXPECT_THROW(SurfaceDistanceMap(image, {Vec3{0, std::nan(""), 0}}), InvalidInputError);
}

TEST(ImageForce, FarCrossingsGiveWayToTheNearestSurfacePoint)
{
  // Two balls of radius 5: A at the centre, B 16 mm along y and 6 along x. From 1 mm outside A, a
  // normal along y misses A and meets B 11 mm away. Alone, the line search takes B; with the map of
  // the surface the crossing is beyond near_ratio x 1 mm + near_slack, and A's nearest point is the target.
  const Vec3 b = kCentre + Vec3{6.0, 16.0, 0.0};
  Shape s = sphere(5.0);
  s.half_extent = {20.0, 26.0, 12.0};
  const auto both = [&](const Vec3& p) { return std::min(norm(p - kCentre), norm(p - b)) - 5.0; };
  s.centre = kCentre + Vec3{3.0, 8.0, 0.0};
  const VolumeImage image = sampled(s.centre, s.half_extent, both);
  const SurfaceDistanceMap map(image, isoSurfacePoints(image, 0.0));
  const IsoCrossingQuery alone(image, 0.0, anyPolarity()), near(image, 0.0, anyPolarity(), &map);
  const Vec3 p = kCentre + Vec3{6.0, 0.0, 0.0}, n{0.0, 1.0, 0.0};
  Vec3 t;
  ASSERT_TRUE(alone.target(p, n, 15.0, t));
  EXPECT_NEAR(norm(t - b), 5.0, 0.05 * kVoxel);
  ASSERT_TRUE(near.target(p, n, 15.0, t));
  EXPECT_NEAR(norm(t - kCentre), 5.0, 0.05 * kVoxel); // on A
  EXPECT_LT(norm(t - p), 1.0 + norm(kSpacing));        // near its nearest point
  // Nothing within D: neither the line nor the nearest point.
  EXPECT_FALSE(near.target(p, n, 0.5, t));
  // Near the surface the line's crossing stays the target: 1 mm out along A's normal.
  ASSERT_TRUE(near.target(p, {1.0, 0.0, 0.0}, 15.0, t));
  EXPECT_NEAR(norm(t - (kCentre + Vec3{5.0, 0.0, 0.0})), 0.0, 0.05 * kVoxel);
}

TEST(ImageForce, NothingBeyondTheAttractionDistance)
{
  const Shape s = sphere(14.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const IsoCrossingQuery query(image, 0.0, anyPolarity());
  const double D = 3.0;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Vec3 q = s.surface(unit(rng), unit(rng));
    const Vec3 n = s.normal(q);
    const double offset = D * (1.05 + unit(rng)); // outside, farther than D along the normal
    Vec3 t{0, 0, 0};
    EXPECT_FALSE(query.target(q + offset * n, n, D, t));
    EXPECT_FALSE(query.target(q + offset * n, -1.0 * n, D, t));
    // Just within D, it is found.
    EXPECT_TRUE(query.target(q + 0.95 * D * n, n, D, t));
  }
}

TEST(ImageForce, NoTargetAndNoNaNForDegenerateQueries)
{
  const Shape s = sphere(14.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const IsoCrossingQuery iso(image, 0.0, anyPolarity());
  const GradientEdgeQuery edge(image, 0.1, anyPolarity());
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const Vec3 on = kCentre + Vec3{14.0, 0.0, 0.0};
  const std::vector<Vec3> positions = {{nan, 0, 0}, on, on, on, kCentre + Vec3{500, 0, 0}, on, on, on};
  const std::vector<Vec3> normals = {{1, 0, 0}, {0, 0, 0}, {nan, 1, 0}, {inf, 0, 0}, {0, 0, 1}, {1, 0, 0},
                                     {1, 0, 0}, {1, 0, 0}};
  const std::vector<double> distance = {5, 5, 5, 5, 5, 0.0, -1.0, nan};
  for (const NormalLineQuery* q : {static_cast<const NormalLineQuery*>(&iso), static_cast<const NormalLineQuery*>(&edge)})
    for (std::size_t i = 0; i < positions.size(); ++i) {
      Vec3 t{0, 0, 0};
      std::uint8_t found = 7;
      q->targetsAlongNormals(&positions[i], &normals[i], 1, distance[i], &t, &found, 1);
      EXPECT_EQ(found, 0) << "case " << i;
    }
  // An infinite D is clamped to the image: the nearest crossing is still found.
  Vec3 t;
  ASSERT_TRUE(iso.target(on + Vec3{3, 0, 0}, {1, 0, 0}, inf, t));
  EXPECT_NEAR(norm(t - on), 0.0, 0.05 * kVoxel);
  // Non-unit normals are normalised.
  ASSERT_TRUE(iso.target(on + Vec3{1, 0, 0}, {7, 0, 0}, 2.0, t));
  EXPECT_NEAR(norm(t - on), 0.0, 0.05 * kVoxel);
}

TEST(ImageForce, ConstantImageHasNoTargets)
{
  const VolumeImage flat({10, 10, 10}, kSpacing, kOrigin, std::vector<float>(1000, 5.0f));
  const IsoCrossingQuery iso(flat, 5.0); // equal everywhere: no crossing from below to above
  const GradientEdgeQuery edge(flat, 0.0);
  const Vec3 p = flat.voxelToWorld({4.5, 4.5, 4.5});
  Vec3 t;
  EXPECT_FALSE(iso.target(p, {0, 0, 1}, 3.0, t));
  EXPECT_FALSE(edge.target(p, {0, 0, 1}, 3.0, t));
}

TEST(ImageForce, RejectsBadParameters)
{
  const VolumeImage image({4, 4, 4}, kSpacing, kOrigin, std::vector<float>(64, 0.0f));
  EXPECT_THROW(IsoCrossingQuery(VolumeImage(), 0.0), InvalidInputError);
  EXPECT_THROW(IsoCrossingQuery(image, std::nan("")), InvalidInputError);
  EXPECT_THROW(GradientEdgeQuery(image, -1.0), InvalidInputError);
  LineSearchParams p;
  p.step = 0.0;
  EXPECT_THROW(IsoCrossingQuery(image, 0.0, p), InvalidInputError);
  p = {};
  p.max_steps = 2;
  EXPECT_THROW(IsoCrossingQuery(image, 0.0, p), InvalidInputError);
  p = {};
  p.tolerance = 0.9;
  EXPECT_THROW(GradientEdgeQuery(image, 0.0, p), InvalidInputError);
}

TEST(ImageForce, BatchEqualsSingleQueriesForAnyThreadCount)
{
  const Shape s = torus(20.0, 10.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  const IsoCrossingQuery query(image, 0.0, anyPolarity());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> p, n;
  for (int i = 0; i < 3000; ++i) {
    p.push_back(s.surface(unit(rng), unit(rng)) + Vec3{unit(rng) * 4 - 2, unit(rng) * 4 - 2, unit(rng) * 4 - 2});
    n.push_back(normalized(Vec3{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5}));
  }
  std::vector<Vec3> t1(p.size()), t2(p.size());
  std::vector<std::uint8_t> f1(p.size()), f2(p.size());
  query.targetsAlongNormals(p.data(), n.data(), p.size(), 5.0, t1.data(), f1.data(), 1);
  query.targetsAlongNormals(p.data(), n.data(), p.size(), 5.0, t2.data(), f2.data(), 2);
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 t;
    const bool found = query.target(p[i], n[i], 5.0, t);
    ASSERT_EQ(f1[i], found ? 1 : 0);
    ASSERT_EQ(f2[i], f1[i]);
    if (found) {
      EXPECT_EQ(t1[i], t);
      EXPECT_EQ(t2[i], t);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Edge mode on a smoothed step (a blurred object: 1000 inside, 0 outside, Gaussian blur of one voxel
// of the coarsest axis). |grad I| = 1000 G_sigma(sdf) peaks on the surface.
// ---------------------------------------------------------------------------------------------

namespace {

/** The edge search near a smoothed step across the shape: worst distance to the surface, in voxels. */
SearchStats
edgeSearch(const Shape& s, unsigned seed, double* magnitude_on_surface = nullptr)
{
  const double sigma = 0.9;
  const VolumeImage image = sampled(s.centre, s.half_extent, smoothedStep(s, sigma));
  const double peak = 1000.0 / (sigma * std::sqrt(2.0 * kPi));
  const GradientEdgeQuery query(image, 0.25 * peak, anyPolarity(), 2);
  if (magnitude_on_surface != nullptr)
    *magnitude_on_surface = query.gradientMagnitude(s.surface(0.3, 0.6)) / peak;
  return searchNearSurface(query, s, 2.5, 4.0, 4000, seed);
}

} // namespace

TEST(ImageForce, GradientEdgeOnSmoothedSphere)
{
  double magnitude = 0.0;
  const SearchStats st = edgeSearch(sphere(14.0), 6, &magnitude);
  EXPECT_EQ(st.found, st.queries);
  EXPECT_LE(st.worst, 0.05);
  // The magnitude on the surface is close to the analytic peak (the differences smooth it a little).
  EXPECT_NEAR(magnitude, 1.0, 0.1);
}

TEST(ImageForce, GradientEdgeOnSmoothedTorus)
{
  const SearchStats st = edgeSearch(torus(20.0, 10.0), 7);
  EXPECT_EQ(st.found, st.queries);
  EXPECT_LE(st.worst, 0.05);
}

TEST(ImageForce, GradientEdgeBelowTheThresholdIsIgnored)
{
  const Shape s = sphere(14.0);
  const double sigma = 0.9;
  const VolumeImage image = sampled(s.centre, s.half_extent, smoothedStep(s, sigma));
  const double peak = 1000.0 / (sigma * std::sqrt(2.0 * kPi));
  const GradientEdgeQuery weak(image, 2.0 * peak);
  const Vec3 q = s.surface(0.4, 0.2), n = s.normal(q);
  Vec3 t;
  EXPECT_FALSE(weak.target(q + 1.0 * n, n, 4.0, t));
  const GradientEdgeQuery strong(image, 0.5 * peak);
  ASSERT_TRUE(strong.target(q + 1.0 * n, n, 4.0, t));
  EXPECT_LE(std::abs(s.sdf(t)), 0.05 * kVoxel);
}

// ---------------------------------------------------------------------------------------------
// The whole fit on a volume
// ---------------------------------------------------------------------------------------------

namespace {

ReconstructionParams
smallFit()
{
  ReconstructionParams p;
  p.approach.start = InitialShape::Sphere; // the schedule 320 -> 1280 from a sphere
  p.approach.initial_vertices = 320;
  p.max_vertices = 1280;
  p.refinement.threshold = 0.0; // uniform levels only: 320 -> 1280
  p.threads = 1; // ctest runs the suites side by side
  return p;
}

/** Largest |sdf| over the vertices of the fitted mesh, in voxels. */
double
worstVertex(const SimplexMesh& mesh, const Shape& s)
{
  double worst = 0.0;
  for (VertexId v : mesh.vertices())
    worst = std::max(worst, std::abs(s.sdf(mesh.position(v))) / kVoxel);
  return worst;
}

} // namespace

TEST(VolumeReconstruction, FitsTheIsoSurfaceOfASphere)
{
  const Shape s = sphere(14.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  VolumeFitParams force;
  force.iso = 0.0;
  force.line.polarity = Polarity::DarkerInside; // a distance field: negative inside
  const VolumeReconstructionResult r = reconstructFromVolume(image, force, smallFit());
  EXPECT_GT(r.iso_points, 1000u);
  EXPECT_EQ(r.points, r.iso_points);
  EXPECT_EQ(r.fit.mesh.numVertices(), 1280u);
  EXPECT_LT(worstVertex(r.fit.mesh, s), 0.1);
  EXPECT_EQ(r.fit.end_contours, 0u); // the surface is inside the image: nothing opened
  EXPECT_TRUE(r.fit.mesh.isClosed());
  const TriangleMeshTopology topo = checkTriangleMesh(toTriangleMesh(r.fit.mesh));
  EXPECT_TRUE(topo.watertight);
}

TEST(VolumeReconstruction, FitsTheEdgesOfASmoothedTorusFromASphere)
{
  // Genus 1 from a sphere: the membranes over the hole (two disks of radius Rt - a = 10, 7 % of the
  // area of mesh) have no data near them and are left open; the rest lies on the torus.
  const Shape s = torus(20.0, 10.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, smoothedStep(s, 0.9));
  VolumeFitParams force;
  force.iso = 500.0; // the blurred step's middle: the surface
  force.mode = ImageForceMode::Edge;
  force.point_stride = 2;
  const ReconstructionParams params = smallFit();
  const VolumeReconstructionResult r = reconstructFromVolume(image, force, params);
  EXPECT_EQ(r.points, (r.iso_points + 1) / 2);
  EXPECT_GT(r.min_gradient, 0.0);
  ASSERT_GT(r.fit.end_contours, 0u); // the membranes over the hole are opened
  std::vector<double> error;
  for (FaceId f : r.fit.mesh.faces())
    if (!r.fit.mesh.isBoundary(f))
      error.push_back(std::abs(s.sdf(facePoint(r.fit.mesh, f))) / kVoxel);
  EXPECT_LT(r.fit.opened_faces, 15 * (r.fit.mesh.numSurfaceFaces() + r.fit.opened_faces) / 100); // only the membranes
  std::sort(error.begin(), error.end());
  EXPECT_LT(error[error.size() / 2], 0.25); // on the surface
  // Every kept face has an iso point within open_missing point spacings (the opening rule).
  EXPECT_LT(error.back(), (params.cleanup.open_missing * r.fit.point_spacing) / kVoxel + 0.05);
  EXPECT_EQ(r.fit.untangled.final_triangles, 0u);
}

TEST(VolumeReconstruction, ABallCutByTheImageBorderIsOpenOnlyAtTheCut)
{
  // A ball of radius 14, brighter inside, whose image ends 6 mm above its centre: the iso-surface is
  // a sphere cut by the border plane. The model spans the cut with a membrane that is left out; the
  // rest is closed: one piece with one boundary loop, every kept face on the sphere.
  const double R = 14.0;
  Shape s = sphere(R);
  s.centre = kCentre + Vec3{0.0, 0.0, 0.5 * (6.0 - (R + 9.0))}; // the box's top is at kCentre.z + 6
  s.half_extent = {R + 9.0, R + 9.0, 0.5 * (6.0 + R + 9.0)};
  const VolumeImage image = sampled(s.centre, s.half_extent, [&](const Vec3& p) { return -sphere(R).sdf(p); });
  ASSERT_LT(image.bounds().max.z, kCentre.z + 6.0 + kSpacing.z);
  VolumeFitParams volume; // BrighterInside
  ReconstructionParams params = smallFit();
  params.cleanup.open_missing = 0.0; // closed, except where the image cuts the ball
  const VolumeReconstructionResult r = reconstructFromVolume(image, volume, params);
  EXPECT_GT(r.cut_faces, 0u);
  const TriangleMesh mesh = toTriangleMesh(r.fit.mesh);
  const TriangleMeshTopology topo = checkTriangleMesh(mesh);
  EXPECT_EQ(topo.components, 1u);
  EXPECT_EQ(topo.boundary_loops, 1u);
  EXPECT_EQ(topo.non_manifold_edges, 0u);
  double worst = 0.0;
  for (FaceId f : r.fit.mesh.faces())
    if (!r.fit.mesh.isBoundary(f)) {
      const Vec3 p = facePoint(r.fit.mesh, f);
      worst = std::max(worst, std::abs(sphere(R).sdf(p)));
      EXPECT_LT(p.z, image.bounds().max.z + volume.open_cuts * kSpacing.y); // nothing beyond the rim
    }
  // On the sphere within the membrane's reach of the rim (1.5 voxels of the largest spacing).
  EXPECT_LT(worst, volume.open_cuts * kSpacing.y);
}

TEST(ImageCut, FragmentsSmallerThanTheFractionAreOmitted)
{
  // On a sphere, a flagged band between z = 0.5 R and 0.7 R cuts off the cap above it (15 % of the area).
  const SimplexMesh m = geodesicSphere(8, 1.0, Vec3{0, 0, 0});
  std::vector<std::uint8_t> band(m.faceCapacity(), 0);
  std::size_t cap = 0;
  for (FaceId f : m.faces()) {
    const double z = facePoint(m, f).z;
    band[f.idx()] = z > 0.5 && z < 0.7;
    cap += z >= 0.7 ? 1 : 0;
  }
  std::vector<std::uint8_t> omitted = band;
  EXPECT_EQ(omitFragments(m, omitted, 0.10), 0u);
  EXPECT_EQ(omitted, band);
  EXPECT_EQ(omitFragments(m, omitted, 0.25), cap);
  for (FaceId f : m.faces())
    EXPECT_EQ(omitted[f.idx()] != 0, facePoint(m, f).z > 0.5);
  std::vector<std::uint8_t> wrong(3, 0);
  EXPECT_THROW(omitFragments(m, wrong, 0.1), InvalidInputError);
  EXPECT_THROW(omitFragments(m, omitted, 1.5), InvalidInputError);
}

TEST(VolumeReconstruction, ClearErrors)
{
  const Shape s = sphere(14.0);
  const VolumeImage image = sampled(s.centre, s.half_extent, s.sdf);
  VolumeFitParams force;
  force.iso = 1e6; // above every value
  try {
    reconstructFromVolume(image, force, smallFit());
    FAIL() << "no error for an iso-value outside the image's values";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("image values"), std::string::npos) << e.what();
  }
  force.iso = 0.0;
  force.point_stride = 0;
  EXPECT_THROW(reconstructFromVolume(image, force, smallFit()), InvalidInputError);
  force.point_stride = 1;
  force.min_gradient = -2.0;
  EXPECT_THROW(reconstructFromVolume(image, force, smallFit()), InvalidInputError);
  force.min_gradient = 0.0;
  const IsoCrossingQuery other(image, 0.0);
  ReconstructionInputs inputs;
  inputs.normal_line = &other;
  EXPECT_THROW(reconstructFromVolume(image, force, smallFit(), inputs), InvalidInputError);
  EXPECT_THROW(reconstructFromVolume(VolumeImage(), force, smallFit()), InvalidInputError);
}
