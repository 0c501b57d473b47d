/** \file test_organized_closest_point.cpp
 * \brief O(1) organized closest point (cylindrical and pinhole grids) against brute force:
 *        synthetic cylinder / tilted plane / sphere with voids, off-grid queries, the pinhole
 *        fit and factory, bad input, threads, and the real fran_cut / Kinect / bunny data.
 */
#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/io/cyberware_echo.h>
#include <pcl_simplex/io/cyberware_echo_cloud.h>
#include <pcl_simplex/io/organized_closest_point.h>
#include <pcl_simplex/io/organized_query_factory.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

using pcl_simplex::BruteForceClosestPoint;
using pcl_simplex::InvalidInputError;
using pcl_simplex::Vec3;
using pcl_simplex::io::CylindricalGridClosestPoint;
using pcl_simplex::io::CylindricalProjection;
using pcl_simplex::io::OrganizedGrid;
using pcl_simplex::io::OrganizedGridClosestPoint;
using pcl_simplex::io::OrganizedSearchResult;
using pcl_simplex::io::OrganizedSearchStatus;
using pcl_simplex::io::PinholeFit;
using pcl_simplex::io::PinholeGridClosestPoint;
using pcl_simplex::io::PinholeIntrinsics;

namespace fs = std::filesystem;

namespace {

constexpr double kPi = pcl_simplex::kPi;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

using Key = std::array<double, 3>;
Key
key(const Vec3& p)
{
  return {p.x, p.y, p.z};
}

// ------------------------------------------------------------------ synthetic data

struct CylinderData
{
  OrganizedGrid grid;
  CylindricalProjection proj;
  std::vector<Vec3> voided; // where the voided samples would have been
};

/** A (bumpy) cylinder of radius ~0.1 scanned in a general frame; angles decrease with the
 * column; random voids plus one rectangular hole. cols_used < cols: an open arc (no wrap). */
CylinderData
makeCylinder(int rows, int cols, int cols_used, double void_fraction, double bump, unsigned seed)
{
  CylinderData d;
  CylindricalProjection& p = d.proj;
  p.origin = {0.02, -0.01, 0.3};
  p.axis = pcl_simplex::normalized(Vec3{1.0, 1.0, 1.0});
  p.zero_direction = pcl_simplex::normalized(pcl_simplex::cross(p.axis, Vec3{1.0, 0.0, 0.0}));
  p.quarter_direction = pcl_simplex::cross(p.axis, p.zero_direction);
  p.theta0 = 0.3;
  p.theta_step = -2.0 * kPi / cols;
  p.height0 = -0.1;
  p.height_step = 0.2 / (rows - 1);
  p.wrap = cols_used == cols;
  d.grid.rows = rows;
  d.grid.cols = cols_used;
  d.grid.points.resize(static_cast<std::size_t>(rows) * cols_used);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols_used; ++c) {
      const double h = p.height0 + r * p.height_step;
      const double th = p.theta0 + c * p.theta_step;
      const double rho = 0.1 * (1.0 + bump * std::sin(3.0 * th) * std::cos(40.0 * h));
      const Vec3 pt = p.origin + h * p.axis +
                      rho * (std::cos(th) * p.zero_direction + std::sin(th) * p.quarter_direction);
      const bool hole = r >= 80 && r < 92 && c >= 40 && c < 52;
      Vec3& cell = d.grid.points[static_cast<std::size_t>(r) * cols_used + c];
      if (hole || uni(rng) < void_fraction) {
        cell = {kNaN, kNaN, kNaN};
        d.voided.push_back(pt);
      }
      else
        cell = pt;
    }
  return d;
}

/** A pinhole image: ray(r, c) hits the surface at depth t (NaN: background). */
OrganizedGrid
makePinholeImage(int rows, int cols, const PinholeIntrinsics& k,
                 const std::function<double(const Vec3&)>& hit, double void_fraction,
                 unsigned seed)
{
  OrganizedGrid g;
  g.rows = rows;
  g.cols = cols;
  g.points.resize(static_cast<std::size_t>(rows) * cols);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const Vec3 dir{(c - k.cx) / k.fx, (r - k.cy) / k.fy, 1.0};
      const double t = hit(dir);
      Vec3& cell = g.points[static_cast<std::size_t>(r) * cols + c];
      cell = (std::isfinite(t) && uni(rng) >= void_fraction) ? t * dir : Vec3{kNaN, kNaN, kNaN};
    }
  return g;
}

PinholeIntrinsics
camera(double fy_sign = 1.0)
{
  return {200.0, 200.0 * fy_sign, 79.5, 59.5};
}

/** Tilted plane through (0, 0, 1). */
double
hitPlane(const Vec3& dir)
{
  const Vec3 n = pcl_simplex::normalized(Vec3{0.5, 0.3, -1.0});
  const double d0 = pcl_simplex::dot(n, Vec3{0.0, 0.0, 1.0});
  return d0 / pcl_simplex::dot(n, dir);
}

/** Sphere of radius 0.25 at (0.05, -0.02, 1); the near intersection. */
double
hitSphere(const Vec3& dir)
{
  const Vec3 c{0.05, -0.02, 1.0};
  const double a = pcl_simplex::dot(dir, dir), b = -2.0 * pcl_simplex::dot(dir, c),
               cc = pcl_simplex::dot(c, c) - 0.25 * 0.25;
  const double disc = b * b - 4.0 * a * cc;
  if (disc < 0.0)
    return kNaN;
  return (-b - std::sqrt(disc)) / (2.0 * a);
}

std::vector<Vec3>
validOf(const OrganizedGrid& g)
{
  std::vector<Vec3> v;
  for (const Vec3& p : g.points)
    if (OrganizedGrid::isValid(p))
      v.push_back(p);
  return v;
}

/** Queries within D of the data: a random sample moved by < D in a random direction. */
std::vector<Vec3>
nearQueries(const std::vector<Vec3>& samples, double D, int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Vec3> q;
  q.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 dir = pcl_simplex::normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)});
    q.push_back(samples[pick(rng)] + (0.999 * D * uni(rng)) * dir);
  }
  return q;
}

bool
agree(bool f1, const Vec3& p1, bool f2, const Vec3& p2, const Vec3& q)
{
  if (f1 != f2)
    return false;
  if (!f1)
    return true;
  return p1 == p2 || std::fabs(pcl_simplex::norm(p1 - q) - pcl_simplex::norm(p2 - q)) <= 1e-9;
}

struct Agreement
{
  int total = 0, agree_all = 0, exact = 0, exact_agree = 0, bad_distance = 0, not_a_sample = 0,
      voids_returned = 0;
};

/** Runs closest()/search() against brute force on the queries. */
Agreement
compare(const OrganizedGridClosestPoint& org, const BruteForceClosestPoint& bf,
        const std::vector<Vec3>& queries, double D, const std::set<Key>& valid,
        const std::set<Key>& voided = {})
{
  Agreement a;
  for (const Vec3& q : queries) {
    Vec3 pb{0, 0, 0}, po{0, 0, 0}, ps{0, 0, 0};
    const bool fb = bf.closest(q, D, pb);
    const bool fo = org.closest(q, D, po);
    const OrganizedSearchResult r = org.search(q, D, ps);
    ++a.total;
    if (agree(fo, po, fb, pb, q))
      ++a.agree_all;
    if (r.exact()) {
      ++a.exact;
      if (agree(r.found(), ps, fb, pb, q))
        ++a.exact_agree;
    }
    if (fo) {
      if (!(pcl_simplex::norm(po - q) <= D))
        ++a.bad_distance;
      if (!valid.count(key(po)))
        ++a.not_a_sample;
      if (voided.count(key(po)))
        ++a.voids_returned;
    }
  }
  return a;
}

void
expectGood(const Agreement& a, const char* what)
{
  SCOPED_TRACE(what);
  std::printf("[   info   ] %s: %d / %d agree with brute force, %d exact (all agree: %s)\n", what,
              a.agree_all, a.total, a.exact, a.exact_agree == a.exact ? "yes" : "no");
  EXPECT_GE(a.agree_all, static_cast<int>(std::ceil(0.99 * a.total)))
      << a.agree_all << " / " << a.total << " agree with brute force";
  EXPECT_EQ(a.exact_agree, a.exact) << "an answer reported exact differs from brute force";
  EXPECT_EQ(a.bad_distance, 0);
  EXPECT_EQ(a.not_a_sample, 0);
  EXPECT_EQ(a.voids_returned, 0);
}

std::set<Key>
keys(const std::vector<Vec3>& v)
{
  std::set<Key> s;
  for (const Vec3& p : v)
    s.insert(key(p));
  return s;
}

/** Queries anywhere in a box (near, far, on the axis, off the grid) with random radii. */
void
expectExactAnswersAreExact(const OrganizedGridClosestPoint& org, const BruteForceClosestPoint& bf,
                           const Vec3& lo, const Vec3& hi, unsigned seed, int n = 3000)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(lo.x, hi.x), uy(lo.y, hi.y), uz(lo.z, hi.z);
  std::uniform_real_distribution<double> ud(-3.5, -0.5); // D from 0.3 mm to 0.3 m
  int exact = 0, wrong = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 q{ux(rng), uy(rng), uz(rng)};
    const double D = std::pow(10.0, ud(rng));
    Vec3 ps{0, 0, 0}, pb{0, 0, 0};
    const OrganizedSearchResult r = org.search(q, D, ps);
    const bool fb = bf.closest(q, D, pb);
    if (r.exact()) {
      ++exact;
      if (!agree(r.found(), ps, fb, pb, q))
        ++wrong;
    }
    else if (r.found()) {
      EXPECT_LE(pcl_simplex::norm(ps - q), D);
    }
  }
  EXPECT_EQ(wrong, 0) << "of " << exact << " exact answers";
  EXPECT_GT(exact, n / 4);
}

/** The k nearest of an exact organized search equal the brute-force k nearest (by distance), and
  * the fallback makes every answer exact. */
void
expectNearestKAgree(OrganizedGridClosestPoint& org, const std::vector<Vec3>& valid, const std::vector<Vec3>& queries,
                    double D)
{
  auto bf = std::make_shared<BruteForceClosestPoint>(valid);
  for (const std::size_t k : {std::size_t(4), std::size_t(16)}) {
    SCOPED_TRACE(k);
    std::vector<Vec3> po(k), pb(k), ps(k);
    int exact = 0, with_fallback = 0;
    for (const Vec3& q : queries) {
      const std::size_t nb = bf->nearest(q, k, D, pb.data());
      std::size_t ns = 0;
      const OrganizedSearchResult r = org.searchNearest(q, k, D, ps.data(), ns);
      for (std::size_t j = 0; j + 1 < ns; ++j)
        ASSERT_LE(pcl_simplex::norm(ps[j] - q), pcl_simplex::norm(ps[j + 1] - q)) << "not nearest first";
      if (r.exact()) {
        ++exact;
        ASSERT_EQ(ns, nb);
        for (std::size_t j = 0; j < nb; ++j)
          ASSERT_NEAR(pcl_simplex::norm(ps[j] - q), pcl_simplex::norm(pb[j] - q), 1e-12);
      }
      org.setFallback(bf);
      const std::size_t no = org.nearest(q, k, D, po.data());
      org.setFallback(nullptr);
      ASSERT_EQ(no, nb);
      for (std::size_t j = 0; j < nb; ++j)
        ASSERT_NEAR(pcl_simplex::norm(po[j] - q), pcl_simplex::norm(pb[j] - q), 1e-12);
      ++with_fallback;
    }
    // The 7 x 7 window proves 4 nearest for most queries near the surface, 16 for fewer.
    std::printf("[   info   ] k = %zu: %d / %zu exact within the window\n", k, exact, queries.size());
    EXPECT_GT(exact, static_cast<int>(queries.size()) * (k == 4 ? 3 : 1) / 4);
    EXPECT_EQ(with_fallback, static_cast<int>(queries.size()));
  }
}

std::string
dataFile(const std::string& rel)
{
  return std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/" + rel;
}

} // namespace

// ============================================================================ cylinder

TEST(OrganizedClosestPoint, CylinderAgreesWithBruteForce)
{
  const CylinderData d = makeCylinder(200, 300, 300, 0.05, 0.0, 1);
  const std::vector<Vec3> valid = validOf(d.grid);
  CylindricalGridClosestPoint org(d.grid, d.proj);
  BruteForceClosestPoint bf(valid);
  EXPECT_EQ(org.size(), valid.size());
  EXPECT_LT(org.heightDeviation(), 1e-12);
  EXPECT_LT(org.angleDeviation(), 1e-12);
  for (const double D : {0.001, 0.003, 0.006}) {
    const std::vector<Vec3> q = nearQueries(valid, D, 3000, 7);
    const Agreement a = compare(org, bf, q, D, keys(valid), keys(d.voided));
    expectGood(a, ("D = " + std::to_string(D)).c_str());
    if (D <= 0.003) {
      EXPECT_GE(a.exact, static_cast<int>(0.95 * a.total)) << "D " << D;
    }
  }
}

TEST(OrganizedClosestPoint, BumpyOpenArcCylinderAgreesWithBruteForce)
{
  // 120 of 300 columns (144 degrees, no wrap), radial bumps of +-8 %.
  const CylinderData d = makeCylinder(200, 300, 120, 0.05, 0.08, 2);
  ASSERT_FALSE(d.proj.wrap);
  const std::vector<Vec3> valid = validOf(d.grid);
  CylindricalGridClosestPoint org(d.grid, d.proj);
  BruteForceClosestPoint bf(valid);
  const double D = 0.003;
  expectGood(compare(org, bf, nearQueries(valid, D, 3000, 8), D, keys(valid), keys(d.voided)),
             "open arc");
}

TEST(OrganizedClosestPoint, CylinderExactAnswersAreAlwaysExact)
{
  for (const int cols_used : {300, 120}) {
    SCOPED_TRACE(cols_used);
    const CylinderData d = makeCylinder(200, 300, cols_used, 0.05, 0.08, 3);
    CylindricalGridClosestPoint org(d.grid, d.proj);
    BruteForceClosestPoint bf(validOf(d.grid));
    // Box around the cylinder (axis along (1,1,1) through (0.02,-0.01,0.3), height +-0.1).
    expectExactAnswersAreExact(org, bf, {-0.2, -0.23, 0.08}, {0.24, 0.21, 0.52}, 11);
  }
}

TEST(OrganizedClosestPoint, NearestKAgreesWithBruteForce)
{
  // The external force averages the k nearest samples: the organized query must find the same
  // k as any other index (the proof now bounds the k-th best), on both sensor models.
  const CylinderData d = makeCylinder(200, 300, 300, 0.05, 0.08, 5);
  CylindricalGridClosestPoint cyl(d.grid, d.proj);
  const std::vector<Vec3> cvalid = validOf(d.grid);
  expectNearestKAgree(cyl, cvalid, nearQueries(cvalid, 0.01, 400, 6), 0.01);
  const PinholeIntrinsics k = camera(1.0);
  const OrganizedGrid g = makePinholeImage(120, 160, k, &hitSphere, 0.03, 7);
  PinholeGridClosestPoint pin(g, k);
  const std::vector<Vec3> pvalid = validOf(g);
  expectNearestKAgree(pin, pvalid, nearQueries(pvalid, 0.015, 400, 8), 0.015);
  std::vector<Vec3> out(65);
  EXPECT_THROW(pin.nearest(pvalid[0], 65, 0.1, out.data()), InvalidInputError);
  EXPECT_EQ(pin.maxNeighbors(), pcl_simplex::io::ORGANIZED_MAX_NEIGHBORS);
}

TEST(OrganizedClosestPoint, CylinderWithFallbackIsExact)
{
  const CylinderData d = makeCylinder(200, 300, 300, 0.05, 0.08, 4);
  const std::vector<Vec3> valid = validOf(d.grid);
  CylindricalGridClosestPoint org(d.grid, d.proj);
  auto bf = std::make_shared<BruteForceClosestPoint>(valid);
  org.setFallback(bf);
  org.setMaxWindowRadius(1);
  const double D = 0.02; // large: many approximate searches, all delegated
  const Agreement a = compare(org, *bf, nearQueries(valid, D, 1500, 9), D, keys(valid));
  EXPECT_EQ(a.agree_all, a.total);
  EXPECT_LT(a.exact, a.total); // the fallback was needed
}

TEST(OrganizedClosestPoint, CylinderOffGridQueriesReturnFalse)
{
  const CylinderData d = makeCylinder(200, 300, 120, 0.05, 0.0, 5);
  CylindricalGridClosestPoint org(d.grid, d.proj);
  BruteForceClosestPoint bf(validOf(d.grid));
  const CylindricalProjection& p = d.proj;
  const double D = 0.003;
  auto at = [&](double h, double theta, double rho) {
    return p.origin + h * p.axis +
           rho * (std::cos(theta) * p.zero_direction + std::sin(theta) * p.quarter_direction);
  };
  const double th_mid = p.theta0 + 60 * p.theta_step;
  const double th_end = p.theta0 + 119 * p.theta_step;
  const std::vector<Vec3> off = {
      at(0.1 + 2 * D, th_mid, 0.1),           // above the top row
      at(-0.1 - 5 * D, th_mid, 0.1),          // below the bottom row
      at(0.0, th_mid, 0.1 + 2 * D),           // outside the radius
      at(0.0, th_mid, 0.0),                   // on the axis
      at(0.0, th_mid + kPi, 0.1),             // the unscanned side (no wrap)
      at(0.0, th_end + 3 * p.theta_step, 0.1) // three columns past the last one (6 mm)
  };
  for (const Vec3& q : off) {
    Vec3 pt{0, 0, 0};
    const OrganizedSearchResult r = org.search(q, D, pt);
    EXPECT_FALSE(org.closest(q, D, pt));
    EXPECT_EQ(r.status, OrganizedSearchStatus::EXACT_NONE);
    EXPECT_FALSE(bf.closest(q, D, pt));
  }
  // Just past the border, within D of border samples: same answer as brute force.
  const std::vector<Vec3> near_border = {at(0.1 + 0.5 * D, th_mid, 0.1),
                                         at(0.0, th_end + 0.6 * p.theta_step, 0.1)};
  for (const Vec3& q : near_border) {
    Vec3 po{0, 0, 0}, pb{0, 0, 0};
    const bool fo = org.closest(q, D, po);
    const bool fb = bf.closest(q, D, pb);
    EXPECT_TRUE(fb);
    EXPECT_TRUE(agree(fo, po, fb, pb, q));
  }
}

// ============================================================================ pinhole

TEST(OrganizedClosestPoint, PinholePlaneAndSphereAgreeWithBruteForce)
{
  struct Case
  {
    const char* name;
    double (*hit)(const Vec3&);
    double fy_sign;
  };
  for (const Case& cs : {Case{"plane", &hitPlane, 1.0}, Case{"plane, fy < 0", &hitPlane, -1.0},
                         Case{"sphere", &hitSphere, 1.0}}) {
    SCOPED_TRACE(cs.name);
    const PinholeIntrinsics k = camera(cs.fy_sign);
    const OrganizedGrid g = makePinholeImage(120, 160, k, cs.hit, 0.03, 21);
    const std::vector<Vec3> valid = validOf(g);
    PinholeGridClosestPoint org(g, k);
    BruteForceClosestPoint bf(valid);
    EXPECT_LT(org.columnDeviation(), 1e-9);
    EXPECT_LT(org.rowDeviation(), 1e-9);
    for (const double D : {0.005, 0.015}) { // 1 and 3 pixels at 1 m
      const Agreement a = compare(org, bf, nearQueries(valid, D, 3000, 22), D, keys(valid));
      expectGood(a, ("D = " + std::to_string(D)).c_str());
    }
    expectExactAnswersAreExact(org, bf, {-0.6, -0.5, -0.2}, {0.6, 0.5, 1.6}, 23);
  }
}

TEST(OrganizedClosestPoint, PinholeOffGridQueriesReturnFalse)
{
  const PinholeIntrinsics k = camera();
  const OrganizedGrid g = makePinholeImage(120, 160, k, &hitPlane, 0.03, 31);
  PinholeGridClosestPoint org(g, k);
  BruteForceClosestPoint bf(validOf(g));
  const double D = 0.01;
  for (const Vec3& q : {Vec3{0.0, 0.0, -1.0}, Vec3{0.0, 0.0, 0.0}, Vec3{2.0, 0.0, 1.0},
                        Vec3{0.0, -1.5, 1.0}, Vec3{0.0, 0.0, 5.0}, Vec3{-0.8, 0.7, 1.2}}) {
    Vec3 pt{0, 0, 0};
    EXPECT_FALSE(org.closest(q, D, pt)) << q.x << " " << q.y << " " << q.z;
    EXPECT_FALSE(bf.closest(q, D, pt));
  }
  // Non-finite query or radius.
  Vec3 pt{0, 0, 0};
  EXPECT_FALSE(org.closest({kNaN, 0.0, 1.0}, D, pt));
  EXPECT_FALSE(org.closest({0.0, 0.0, 1.0}, 0.0, pt));
  EXPECT_FALSE(org.closest({0.0, 0.0, 1.0}, kNaN, pt));
}

TEST(OrganizedClosestPoint, PinholeFitRecoversIntrinsics)
{
  for (const double fy_sign : {1.0, -1.0}) {
    const PinholeIntrinsics k = camera(fy_sign);
    const PinholeFit fit = fitPinholeIntrinsics(makePinholeImage(120, 160, k, &hitSphere, 0.1, 41));
    ASSERT_TRUE(fit.ok) << fit.message;
    EXPECT_NEAR(fit.intrinsics.fx, k.fx, 1e-6);
    EXPECT_NEAR(fit.intrinsics.fy, k.fy, 1e-6);
    EXPECT_NEAR(fit.intrinsics.cx, k.cx, 1e-6);
    EXPECT_NEAR(fit.intrinsics.cy, k.cy, 1e-6);
    EXPECT_LT(fit.max_residual, 1e-6);
  }
  // A cylinder around the origin has z <= 0 samples: no pinhole fit.
  const CylinderData d = makeCylinder(50, 60, 60, 0.0, 0.0, 42);
  CylinderData moved = d;
  for (Vec3& p : moved.grid.points)
    p = p - Vec3{0.0, 0.0, 0.3};
  EXPECT_FALSE(fitPinholeIntrinsics(moved.grid).ok);
}

TEST(OrganizedClosestPoint, PinholeFactoryOnClouds)
{
  const PinholeIntrinsics k = camera();
  const OrganizedGrid g = makePinholeImage(120, 160, k, &hitSphere, 0.05, 51);
  pcl::PointCloud<pcl::PointXYZ> cloud(160, 120);
  for (std::size_t i = 0; i < g.points.size(); ++i)
    cloud[i] = pcl::PointXYZ(static_cast<float>(g.points[i].x), static_cast<float>(g.points[i].y),
                             static_cast<float>(g.points[i].z));
  cloud.is_dense = false;
  PinholeFit fit;
  auto org = pcl_simplex::io::makePinholeClosestPoint(cloud, {}, &fit);
  ASSERT_TRUE(org) << fit.message;
  EXPECT_NEAR(fit.intrinsics.fx, 200.0, 1e-3);
  EXPECT_EQ(org->size(), validOf(g).size());
  // Agreement on the float cloud.
  const std::vector<Vec3> valid = org->validPoints();
  BruteForceClosestPoint bf(valid);
  expectGood(compare(*org, bf, nearQueries(valid, 0.01, 1000, 52), 0.01, keys(valid)), "cloud");

  // Indices: the other cells become voids.
  pcl::Indices half;
  for (std::size_t i = 0; i < cloud.size(); i += 2)
    half.push_back(static_cast<pcl::index_t>(i));
  auto org_half = pcl_simplex::io::makePinholeClosestPoint(cloud, {}, nullptr, &half);
  ASSERT_TRUE(org_half);
  EXPECT_LT(org_half->size(), org->size());

  // Unorganized cloud: nullptr with a message.
  pcl::PointCloud<pcl::PointXYZ> flat = cloud;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  EXPECT_FALSE(pcl_simplex::io::makePinholeClosestPoint(flat, {}, &fit));
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.message.find("not organized"), std::string::npos);

  // Noise of ~1 px: rejected by the residual check.
  pcl::PointCloud<pcl::PointXYZ> noisy = cloud;
  std::mt19937 rng(53);
  std::normal_distribution<float> n(0.0f, 0.005f);
  for (auto& p : noisy.points)
    p.x += n(rng);
  EXPECT_FALSE(pcl_simplex::io::makePinholeClosestPoint(noisy, {}, &fit));
  EXPECT_NE(fit.message.find("residual"), std::string::npos) << fit.message;

  pcl_simplex::io::PinholeFactoryOptions bad;
  bad.max_residual = 0.7;
  EXPECT_THROW(pcl_simplex::io::makePinholeClosestPoint(cloud, bad), InvalidInputError);
  pcl::Indices out_of_range{static_cast<pcl::index_t>(cloud.size())};
  EXPECT_THROW(pcl_simplex::io::makePinholeClosestPoint(cloud, {}, nullptr, &out_of_range),
               InvalidInputError);
}

// ============================================================================ misc

TEST(OrganizedClosestPoint, ConcurrentQueriesMatchSerial)
{
  const CylinderData d = makeCylinder(200, 300, 300, 0.05, 0.08, 61);
  const std::vector<Vec3> valid = validOf(d.grid);
  CylindricalGridClosestPoint org(d.grid, d.proj);
  const std::vector<Vec3> q = nearQueries(valid, 0.004, 4000, 62);
  std::vector<Vec3> serial(q.size());
  std::vector<char> serial_found(q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    serial_found[i] = org.closest(q[i], 0.004, serial[i]);
  std::vector<Vec3> par(q.size());
  std::vector<char> par_found(q.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < q.size(); i += 4)
        par_found[i] = org.closest(q[i], 0.004, par[i]);
    });
  for (auto& th : threads)
    th.join();
  for (std::size_t i = 0; i < q.size(); ++i) {
    ASSERT_EQ(serial_found[i], par_found[i]);
    if (serial_found[i]) {
      ASSERT_TRUE(serial[i] == par[i]);
    }
  }
}

TEST(OrganizedClosestPoint, WindowIsBounded)
{
  const CylinderData d = makeCylinder(200, 300, 300, 0.05, 0.08, 71);
  CylindricalGridClosestPoint org(d.grid, d.proj);
  const std::vector<Vec3> q = nearQueries(validOf(d.grid), 0.05, 500, 72);
  for (const int radius : {0, 1, 3, 5}) {
    org.setMaxWindowRadius(radius);
    for (const Vec3& x : q) {
      Vec3 pt{0, 0, 0};
      const OrganizedSearchResult r = org.search(x, 0.05, pt);
      ASSERT_LE(r.cells, (2 * radius + 1) * (2 * radius + 1));
    }
  }
}

TEST(OrganizedClosestPoint, BadInputThrows)
{
  const CylinderData d = makeCylinder(20, 30, 30, 0.0, 0.0, 81);
  // Dimensions.
  OrganizedGrid bad = d.grid;
  bad.points.pop_back();
  EXPECT_THROW(CylindricalGridClosestPoint(bad, d.proj), InvalidInputError);
  OrganizedGrid empty;
  EXPECT_THROW(CylindricalGridClosestPoint(empty, d.proj), InvalidInputError);
  OrganizedGrid voids = d.grid;
  for (Vec3& p : voids.points)
    p = {kNaN, kNaN, kNaN};
  EXPECT_THROW(CylindricalGridClosestPoint(voids, d.proj), InvalidInputError);
  // Projection.
  CylindricalProjection p = d.proj;
  p.theta_step = 0.0;
  EXPECT_THROW(CylindricalGridClosestPoint(d.grid, p), InvalidInputError);
  p = d.proj;
  p.axis = 2.0 * p.axis;
  EXPECT_THROW(CylindricalGridClosestPoint(d.grid, p), InvalidInputError);
  p = d.proj;
  p.quarter_direction = p.zero_direction;
  EXPECT_THROW(CylindricalGridClosestPoint(d.grid, p), InvalidInputError);
  p = d.proj;
  p.theta_step *= 1.1; // wrap with 30 * step != 2 pi
  EXPECT_THROW(CylindricalGridClosestPoint(d.grid, p), InvalidInputError);
  p = d.proj;
  p.height0 += 0.7 * p.height_step; // every sample 0.7 rows off
  EXPECT_THROW(CylindricalGridClosestPoint(d.grid, p), InvalidInputError);
  OrganizedGrid swapped = d.grid;
  std::swap(swapped.points[5], swapped.points[9]); // two samples in each other's column
  try {
    CylindricalGridClosestPoint org(swapped, d.proj);
    ADD_FAILURE() << "no exception";
  }
  catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("col 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CylindricalGridClosestPoint(d.grid, d.proj, 0.0), InvalidInputError);
  EXPECT_THROW(CylindricalGridClosestPoint(d.grid, d.proj, 0.6), InvalidInputError);
  CylindricalGridClosestPoint ok(d.grid, d.proj);
  EXPECT_THROW(ok.setMaxWindowRadius(-1), InvalidInputError);
  EXPECT_THROW(ok.setMaxWindowRadius(pcl_simplex::io::ORGANIZED_MAX_WINDOW_RADIUS_LIMIT + 1),
               InvalidInputError);

  // Pinhole.
  const PinholeIntrinsics k = camera();
  const OrganizedGrid g = makePinholeImage(12, 16, {20.0, 20.0, 7.5, 5.5}, &hitPlane, 0.0, 82);
  EXPECT_NO_THROW(PinholeGridClosestPoint(g, {20.0, 20.0, 7.5, 5.5}));
  EXPECT_THROW(PinholeGridClosestPoint(g, {0.0, 20.0, 7.5, 5.5}), InvalidInputError);
  EXPECT_THROW(PinholeGridClosestPoint(g, {20.0, 20.0, 8.5, 5.5}), InvalidInputError);
  OrganizedGrid behind = g;
  behind.points[3] = -1.0 * behind.points[3];
  EXPECT_THROW(PinholeGridClosestPoint(behind, {20.0, 20.0, 7.5, 5.5}), InvalidInputError);
  (void)k;

  // Cartesian echo.
  pcl_simplex::io::EchoRangeImage cart;
  cart.header.space = pcl_simplex::io::EchoSpace::CARTESIAN;
  cart.header.lg_incr = cart.header.lt_incr = 100;
  EXPECT_THROW(pcl_simplex::io::echoCylindricalProjection(cart), InvalidInputError);
}

// ============================================================================ real data

TEST(OrganizedClosestPointData, FranCutCylindricalAgreesWithBruteForce)
{
  const std::string path = dataFile("cyberware_fran/fran_cut");
  if (!fs::exists(path))
    GTEST_SKIP() << path << " missing";
  for (const bool crop : {false, true}) {
    SCOPED_TRACE(crop ? "window" : "whole grid");
    pcl_simplex::io::EchoReadOptions options;
    options.crop_to_window = crop;
    const pcl_simplex::io::EchoRangeImage image = pcl_simplex::io::readEchoFile(path, options);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl_simplex::io::echoToPointCloud(image, cloud);
    auto org = pcl_simplex::io::makeCylindricalClosestPoint(cloud, image);
    EXPECT_EQ(org->projection().wrap, !crop);
    EXPECT_EQ(org->size(), image.valid_count);
    // The double-precision version builds as well.
    EXPECT_EQ(pcl_simplex::io::makeEchoClosestPoint(image)->size(), image.valid_count);
    const std::vector<Vec3> valid = org->validPoints();
    BruteForceClosestPoint bf(valid);
    const double D = 0.003;
    const Agreement a = compare(*org, bf, nearQueries(valid, D, 1500, 91), D, keys(valid));
    expectGood(a, "fran_cut");
  }
}

TEST(OrganizedClosestPointData, KinectFramePinholeFits)
{
  const std::string path = dataFile("pcl_test/frame_20121214T142255.814212.pcd");
  if (!fs::exists(path))
    GTEST_SKIP() << path << " missing";
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
  PinholeFit fit;
  auto org = pcl_simplex::io::makePinholeClosestPoint(cloud, {}, &fit);
  ASSERT_TRUE(org) << fit.message;
  EXPECT_LT(fit.max_residual, 0.25);
  const std::vector<Vec3> valid = org->validPoints();
  BruteForceClosestPoint bf(valid);
  const double D = 0.01;
  expectGood(compare(*org, bf, nearQueries(valid, D, 300, 92), D, keys(valid)), "kinect");
}

TEST(OrganizedClosestPointData, BunnyRangeGridIsNotPinhole)
{
  // The Stanford scans are Cyberware 3030 sweeps, not pinhole images: the column is affine in x
  // (0.5 mm per column, half a step more on odd rows: "interlaced"), the row a 1-D perspective
  // in the y-z plane from a centre off the origin, and z crosses 0 (no camera at the origin).
  // pcl_simplex_organized_bench --cloud bun000.ply prints these fits.
  const std::string path = dataFile("stanford_bunny/data/bun000.ply");
  if (!fs::exists(path))
    GTEST_SKIP() << path << " missing";
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPLYFile(path, cloud), 0);
  ASSERT_TRUE(cloud.isOrganized());
  EXPECT_EQ(cloud.width, 512u);
  EXPECT_EQ(cloud.height, 400u);
  PinholeFit fit;
  EXPECT_FALSE(pcl_simplex::io::makePinholeClosestPoint(cloud, {}, &fit));
  EXPECT_FALSE(fit.ok);
  EXPECT_FALSE(fit.message.empty());
}
