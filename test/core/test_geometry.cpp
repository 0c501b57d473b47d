#include "support/fixtures.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/geometry.h>

#include <random>

using namespace pcl_simplex;

namespace {

/** Vertex P at the north pole of a sphere (centre c, radius R), neighbours on the circle at polar
  * angle theta0, azimuths a0 < a1 < a2 (CCW seen from outside, i.e. from +z). */
struct Config
{
  Vec3 p, p1, p2, p3;
};
Config
polarConfig(double R, const Vec3& c, double theta0, double a0, double a1, double a2)
{
  auto at = [&](double az) {
    return c + R * Vec3{std::sin(theta0) * std::cos(az), std::sin(theta0) * std::sin(az), std::cos(theta0)};
  };
  return {c + Vec3{0, 0, R}, at(a0), at(a1), at(a2)};
}

void
expectReconstructs(const VertexGeometry& g, const Config& k, double tol)
{
  const Vec3 q = reconstructVertex(k.p1, k.p2, k.p3, g.eps, g.phi);
  EXPECT_LT(norm(q - k.p), tol) << "phi = " << g.phi;
}

} // namespace

TEST(Geometry, SphereCurvatureAndReconstruction)
{
  for (int n : {3, 6, 10}) {
    const double R = 2.5;
    const Vec3 c{0.3, -1.0, 2.0};
    const SimplexMesh m = geodesicSphere(n, R, c);
    SimplexGeometry g;
    computeGeometry(m, g);
    for (VertexId v : m.vertices()) {
      const auto i = v.idx();
      EXPECT_EQ(g.flags[i], kGeometryOk);
      EXPECT_NEAR(g.mean_curvature[i], 1.0 / R, 1e-9 / R) << "n " << n << " vertex " << i;
      EXPECT_NEAR(g.sphere_radius[i], R, 1e-9 * R);
      EXPECT_GT(g.phi[i], 0.0);
      EXPECT_LT(g.phi[i], kPi / 2);
      EXPECT_NEAR(g.eps[i][0] + g.eps[i][1] + g.eps[i][2], 1.0, 1e-12);
      EXPECT_GT(dot(g.normal[i], m.position(v) - c), 0.0) << "normal must point outward";
      const auto nb = m.neighbors(v);
      const Vec3 q = reconstructVertex(m.position(nb[0]), m.position(nb[1]), m.position(nb[2]), g.eps[i], g.phi[i]);
      EXPECT_LT(norm(q - m.position(v)), 1e-10 * R);
      EXPECT_NEAR(std::sin(g.phi[i]) / g.circle_radius[i], g.mean_curvature[i], 1e-12 / R);
    }
    // Gauss-Bonnet: the spherical polygons of the normals tile the Gauss sphere once.
    double total = 0.0;
    for (FaceId f : m.faces())
      total += faceGaussCurvature(m, g, f);
    EXPECT_NEAR(total, 4 * kPi, 1e-9);
  }
}

TEST(Geometry, BigCapConfigurations)
{
  const double R = 5.0;
  const Vec3 c{1, 2, 3};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);
  for (double theta0 : {0.3, 1.0, 1.4, 2.0, 2.6, 3.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double a0 = jitter(rng), a1 = 2 * kPi / 3 + jitter(rng), a2 = 4 * kPi / 3 + jitter(rng);
      const Config k = polarConfig(R, c, theta0, a0, a1, a2);
      const VertexGeometry g = computeVertexGeometry(k.p, k.p1, k.p2, k.p3);
      EXPECT_NEAR(g.mean_curvature, 1.0 / R, 1e-9 / R) << "theta0 " << theta0;
      EXPECT_NEAR(g.sphere_radius, R, 1e-9 * R);
      EXPECT_EQ(std::abs(g.phi) > kPi / 2, theta0 > kPi / 2) << "theta0 " << theta0 << " phi " << g.phi;
      EXPECT_GT(g.phi, 0.0);
      expectReconstructs(g, k, 1e-10 * R);
      // Reversed orientation (swap two neighbours): the normal flips, so phi and H change sign.
      const VertexGeometry r = computeVertexGeometry(k.p, k.p1, k.p3, k.p2);
      EXPECT_NEAR(r.phi, -g.phi, 1e-12);
      EXPECT_NEAR(r.mean_curvature, -g.mean_curvature, 1e-12);
      expectReconstructs(r, Config{k.p, k.p1, k.p3, k.p2}, 1e-10 * R);
    }
  }
}

TEST(Geometry, InvariantUnderRigidMotionAndScaling)
{
  const Config k = polarConfig(2.0, {0, 0, 0}, 0.8, 0.1, 2.0, 4.3);
  const VertexGeometry g = computeVertexGeometry(k.p, k.p1, k.p2, k.p3);
  const double s = 3.7;
  const Vec3 t{10, -4, 2};
  auto motion = [&](const Vec3& p) {
    // rotation about z by 0.9 rad, then scale and translate
    const double cz = std::cos(0.9), sz = std::sin(0.9);
    return s * Vec3{cz * p.x - sz * p.y, sz * p.x + cz * p.y, p.z} + t;
  };
  const VertexGeometry h = computeVertexGeometry(motion(k.p), motion(k.p1), motion(k.p2), motion(k.p3));
  EXPECT_NEAR(h.phi, g.phi, 1e-12);
  EXPECT_NEAR(h.mean_curvature, g.mean_curvature / s, 1e-12);
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(h.eps[j], g.eps[j], 1e-12);
}

TEST(Geometry, PlanePatchIsFlat)
{
  const SimplexMesh m = planePatch(3.0, 2.0, 9, 7);
  SimplexGeometry g;
  computeGeometry(m, g);
  for (VertexId v : m.vertices()) {
    EXPECT_EQ(g.phi[v.idx()], 0.0);
    EXPECT_EQ(g.mean_curvature[v.idx()], 0.0);
    EXPECT_TRUE(g.flags[v.idx()] & kPlanar);
  }
  for (FaceId f : m.faces()) {
    if (!m.isBoundary(f)) {
      EXPECT_NEAR(faceGaussCurvature(m, g, f), 0.0, 1e-12);
    }
  }
}

TEST(Geometry, TorusMeanCurvatureChangesSign)
{
  // R < 2a makes the continuous mean curvature negative on the inner equator:
  // H = (k_u + k_v) / 2 with k_v = 1/a and k_u = cos v / (R + a cos v), i.e. 0.7 on the outer
  // equator and -0.5 on the inner one for R = 1.5, a = 1. The discrete H of a vertex is the
  // curvature of the sphere through it and its 3 neighbours: with neighbours spaced equally in
  // three directions it is the mean of the normal curvatures (exact H); with anisotropic spacing it
  // lies between the principal curvatures. nu = 30, nv = 60 makes the inner equator isotropic.
  const double R = 1.5, a = 1.0;
  const SimplexMesh m = torus(R, a, 30, 60);
  SimplexGeometry g;
  computeGeometry(m, g);
  int outer = 0, inner = 0;
  for (VertexId v : m.vertices()) {
    const Vec3 p = m.position(v);
    if (std::abs(p.z) > 0.1 * a)
      continue;
    const double rho = std::hypot(p.x, p.y);
    const double H = g.mean_curvature[v.idx()];
    if (rho > R) {
      ++outer;
      EXPECT_GT(H, 0.0);
      EXPECT_GE(H, 1.0 / (R + a) * 0.95); // between k_u = 0.4 and k_v = 1
      EXPECT_LE(H, 1.0 / a * 1.05);
    }
    else {
      ++inner;
      EXPECT_LT(H, 0.0);
      EXPECT_NEAR(H, -0.5, 0.15 * 0.5);
    }
  }
  EXPECT_GT(outer, 10);
  EXPECT_GT(inner, 10);
  double total = 0.0;
  for (FaceId f : m.faces())
    total += faceGaussCurvature(m, g, f);
  EXPECT_NEAR(total, 0.0, 1e-6); // Gauss-Bonnet, genus 1
}

TEST(Geometry, LFunction)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double r = 0.1 + 5 * u01(rng);
    const double d = 0.99 * r * u01(rng);
    const double h = (u01(rng) - 0.5) * 20 * r;
    const double phi = std::atan2(2 * r * h, r * r - d * d - h * h);
    EXPECT_NEAR(lFunction(r, d, phi), h, 1e-9 * (r + std::abs(h))) << "r " << r << " d " << d << " h " << h;
  }
  EXPECT_NEAR(lFunction(2.0, 0.0, 1.0), 2.0 * std::tan(0.5), 1e-14);
  EXPECT_EQ(lFunction(1.0, 0.3, 0.0), 0.0);
  for (double phi : {-kPi, -kPi / 2, 0.0, kPi / 2, kPi, 1e-300, -1e-300})
    for (double d : {0.0, 0.5, 1.0, 2.0}) {
      const double L = lFunction(1.0, d, phi);
      EXPECT_TRUE(std::isfinite(L)) << "phi " << phi << " d " << d;
    }
  EXPECT_EQ(lFunction(0.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(lFunction(1.0, 0.0, std::nan("")), 0.0);
}

TEST(Geometry, DegenerateConfigurationsAreFinite)
{
  auto finite = [](const VertexGeometry& g) {
    bool ok = isFinite(g.normal) && isFinite(g.circle_center) && std::isfinite(g.circle_radius) &&
              std::isfinite(g.sphere_radius) && std::isfinite(g.phi) && std::isfinite(g.mean_curvature) &&
              std::isfinite(g.height) && std::isfinite(g.foot_distance);
    for (double e : g.eps)
      ok = ok && std::isfinite(e);
    return ok;
  };
  const Vec3 o{0, 0, 0};
  // Collinear neighbours.
  VertexGeometry g = computeVertexGeometry({0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0});
  EXPECT_TRUE(finite(g));
  EXPECT_TRUE(g.flags & kDegenerateNeighbors);
  EXPECT_EQ(g.phi, 0.0);
  // Coincident neighbours (zero-length edges).
  g = computeVertexGeometry({0, 0, 1}, o, o, o);
  EXPECT_TRUE(finite(g));
  EXPECT_TRUE(g.flags & kDegenerateNeighbors);
  // Vertex coplanar with its neighbours, inside and outside the circumcircle.
  g = computeVertexGeometry({0.1, 0.1, 0}, {1, 0, 0}, {-0.5, 0.8, 0}, {-0.5, -0.8, 0});
  EXPECT_TRUE(finite(g));
  EXPECT_TRUE(g.flags & kPlanar);
  EXPECT_EQ(g.phi, 0.0);
  EXPECT_EQ(g.mean_curvature, 0.0);
  g = computeVertexGeometry({5, 5, 0}, {1, 0, 0}, {-0.5, 0.8, 0}, {-0.5, -0.8, 0});
  EXPECT_TRUE(finite(g));
  EXPECT_TRUE(g.flags & kFootOutside);
  // Vertex on the neighbour circle but off-plane by a hair, and on the circle itself.
  g = computeVertexGeometry({1, 0, 1e-300}, {1, 0, 0}, {-0.5, 0.8, 0}, {-0.5, -0.8, 0});
  EXPECT_TRUE(finite(g));
  // Vertex coinciding with a neighbour.
  g = computeVertexGeometry({1, 0, 0}, {1, 0, 0}, {-0.5, 0.8, 0}, {-0.5, -0.8, 0});
  EXPECT_TRUE(finite(g));
  // Non-finite input.
  g = computeVertexGeometry({std::nan(""), 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  EXPECT_TRUE(finite(g));
  EXPECT_TRUE(g.flags & kDegenerateNeighbors);
  // Tiny and huge scales.
  for (double s : {1e-150, 1e150}) {
    const Config k = polarConfig(s, {0, 0, 0}, 0.7, 0.0, 2.1, 4.2);
    g = computeVertexGeometry(k.p, k.p1, k.p2, k.p3);
    EXPECT_TRUE(finite(g)) << "scale " << s;
    EXPECT_NEAR(g.mean_curvature * s, 1.0, 1e-9);
  }
}

TEST(Geometry, FaceAreaOfPlanarRegularHexagon)
{
  // A single hexagonal face of a plane patch: its fan area equals the polygon area (shoelace).
  const SimplexMesh m = planePatch(4.0, 4.0, 6, 6);
  for (FaceId f : m.faces()) {
    if (m.isBoundary(f))
      continue;
    const auto vs = m.faceVertices(f);
    double shoelace = 0.0;
    for (std::size_t k = 0; k < vs.size(); ++k) {
      const Vec3 a = m.position(vs[k]), b = m.position(vs[(k + 1) % vs.size()]);
      shoelace += a.x * b.y - b.x * a.y;
    }
    EXPECT_NEAR(faceArea(m, f), 0.5 * shoelace, 1e-12) << "face " << f.idx(); // CCW seen from +z
  }
}
