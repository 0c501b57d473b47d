#include <pcl_simplex/core/geometry.h>

#include "parallel.h"

#include <algorithm>
#include <cmath>

namespace pcl_simplex {

namespace {
constexpr double kPlanarTolerance = 1e-12;   // |h| relative to the local edge scale
constexpr double kDegenerateTolerance = 1e-24; // |u x v|^2 relative to max(|u|^2, |v|^2)^2
constexpr double kMaxHeightOverRadius = 1e6;
} // namespace

namespace {

/** Largest absolute coordinate of the differences, used to rescale to unit size (so that squared
  * norms neither underflow nor overflow at extreme scales). */
double
scaleOf(const Vec3& a, const Vec3& b, const Vec3& c)
{
  return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z), std::abs(b.x), std::abs(b.y), std::abs(b.z),
                   std::abs(c.x), std::abs(c.y), std::abs(c.z)});
}

/** Circumcircle of (0, u, v) for unit-scale u, v. */
bool
unitCircumcircle(const Vec3& u, const Vec3& v, Vec3& center, double& radius)
{
  const Vec3 w = cross(u, v);
  const double w2 = squaredNorm(w);
  const double scale = std::max(squaredNorm(u), squaredNorm(v));
  if (!(scale > 0.0) || !(w2 > kDegenerateTolerance * scale * scale)) {
    center = (u + v) / 3.0;
    radius = 0.0;
    return false;
  }
  // Circumcentre: (|u|^2 (v x w) + |v|^2 (w x u)) / (2 |w|^2).
  center = (squaredNorm(u) * cross(v, w) + squaredNorm(v) * cross(w, u)) / (2.0 * w2);
  radius = norm(center);
  return true;
}

} // namespace

bool
circumcircle(const Vec3& a, const Vec3& b, const Vec3& c, Vec3& center, double& radius)
{
  const Vec3 u = b - a, v = c - a;
  const double s = scaleOf(u, v, Vec3{0, 0, 0});
  if (!(s > 0.0) || !std::isfinite(s)) {
    center = (a + b + c) / 3.0;
    radius = 0.0;
    return false;
  }
  Vec3 cu;
  double ru;
  const bool ok = unitCircumcircle(u / s, v / s, cu, ru);
  center = ok ? a + s * cu : (a + b + c) / 3.0;
  radius = s * ru;
  return ok;
}

VertexGeometry
computeVertexGeometry(const Vec3& p, const Vec3& p1, const Vec3& p2, const Vec3& p3)
{
  VertexGeometry g;
  if (!isFinite(p) || !isFinite(p1) || !isFinite(p2) || !isFinite(p3)) {
    g.flags = kDegenerateNeighbors; // non-finite input: report, never propagate NaN
    return g;
  }
  // Work in coordinates relative to p1, scaled to unit size; lengths are scaled back at the end.
  const double s = scaleOf(p2 - p1, p3 - p1, p - p1);
  if (!(s > 0.0) || !std::isfinite(s)) {
    g.flags = kDegenerateNeighbors;
    g.circle_center = p1;
    return g;
  }
  const Vec3 u = (p2 - p1) / s, v = (p3 - p1) / s, e = (p - p1) / s;
  Vec3 cu;
  double r;
  if (!unitCircumcircle(u, v, cu, r)) {
    g.flags = kDegenerateNeighbors;
    g.circle_center = (p1 + p2 + p3) / 3.0;
    return g;
  }
  const Vec3 w = cross(u, v);
  const double w2 = squaredNorm(w);
  g.normal = w / std::sqrt(w2);
  g.circle_center = p1 + s * cu;
  g.circle_radius = s * r;
  const double h = dot(e, g.normal);
  const Vec3 foot = e - h * g.normal;
  const double d = norm(foot - cu);
  g.height = s * h;
  g.foot_distance = s * d;
  // Barycentric coordinates of the foot (signed sub-triangle areas over the full area).
  g.eps[0] = dot(cross(u - foot, v - foot), w) / w2;
  g.eps[1] = dot(cross(v - foot, -foot), w) / w2;
  g.eps[2] = 1.0 - g.eps[0] - g.eps[1];
  if (d > r)
    g.flags |= kFootOutside;
  const double scale = std::sqrt(std::max({squaredNorm(u), squaredNorm(v), squaredNorm(e)}));
  if (std::abs(h) <= kPlanarTolerance * scale) {
    g.flags |= kPlanar;
    g.height = 0.0;
    return g; // phi = 0, H = 0, R = 0 (infinite)
  }
  // phi = atan2(2 r h, r^2 - d^2 - h^2): Delingette's (sin, cos) pair times 2|h| R > 0.
  const double sn = 2.0 * r * h;
  const double cs = r * r - d * d - h * h;
  const double len = std::sqrt(sn * sn + cs * cs); // unit-scaled coordinates: no overflow, and faster than hypot
  if (!(len > 0.0)) { // P on the circumcircle itself: four concyclic points
    g.flags |= kPlanar;
    return g;
  }
  g.phi = std::atan2(sn, cs);
  if (g.phi == -kPi)
    g.phi = kPi; // keep the range (-pi, pi]
  g.mean_curvature = 2.0 * h / len / s;
  g.sphere_radius = s * len / (2.0 * std::abs(h));
  return g;
}

double
lFunction(double r, double d, double phi, bool near_root)
{
  if (!(r > 0.0) || !std::isfinite(r) || !std::isfinite(d) || !std::isfinite(phi))
    return 0.0;
  const double q = r * r - d * d;
  const double sp = std::sin(phi), cp = std::cos(phi);
  const double cap = kMaxHeightOverRadius * r;
  // h = num / sp, guarded against sp -> 0 (a vertex at the antipode of its circumsphere).
  auto over_sin = [&](double num) {
    return std::abs(sp) * cap > std::abs(num) ? num / sp : std::copysign(cap, sp == 0.0 ? num : num * sp);
  };
  const double radicand = r * r * cp * cp + q * sp * sp;
  double L;
  if (radicand < 0.0)
    L = over_sin(-r * cp); // no height has this angle over this foot: the double root
  else {
    const double s = std::sqrt(radicand);
    if (near_root && q < 0.0 && cp < 0.0)
      L = q * sp / (r * cp - s); // den < 0: no cancellation
    else if (cp >= 0.0) {
      const double den = s + r * cp;
      L = den > 0.0 ? q * sp / den : 0.0;
    }
    else
      L = over_sin(s - r * cp); // s - r cos phi > 0
  }
  return std::clamp(L, -cap, cap);
}

Vec3
reconstructVertex(const Vec3& p1, const Vec3& p2, const Vec3& p3, const std::array<double, 3>& eps, double phi)
{
  Vec3 center;
  double r;
  const Vec3 foot = eps[0] * p1 + eps[1] * p2 + eps[2] * p3;
  if (!circumcircle(p1, p2, p3, center, r))
    return foot;
  const Vec3 n = normalized(cross(p2 - p1, p3 - p1));
  return foot + lFunction(r, norm(foot - center), phi) * n;
}

void
SimplexGeometry::resize(std::size_t n)
{
  normal.resize(n);
  circle_center.resize(n);
  circle_radius.resize(n);
  sphere_radius.resize(n);
  height.resize(n);
  foot_distance.resize(n);
  phi.resize(n);
  mean_curvature.resize(n);
  eps.resize(n);
  flags.resize(n);
}

VertexGeometry
SimplexGeometry::at(std::size_t v) const
{
  VertexGeometry g;
  g.normal = normal[v];
  g.circle_center = circle_center[v];
  g.circle_radius = circle_radius[v];
  g.sphere_radius = sphere_radius[v];
  g.height = height[v];
  g.foot_distance = foot_distance[v];
  g.phi = phi[v];
  g.mean_curvature = mean_curvature[v];
  g.eps = eps[v];
  g.flags = flags[v];
  return g;
}

VertexGeometry
vertexGeometry(const SimplexMesh& mesh, VertexId v)
{
  const auto n = mesh.neighbors(v);
  return computeVertexGeometry(mesh.position(v), mesh.position(n[0]), mesh.position(n[1]), mesh.position(n[2]));
}

void
computeGeometry(const SimplexMesh& mesh, SimplexGeometry& geometry, int threads)
{
  const long n = static_cast<long>(mesh.vertexCapacity());
  geometry.resize(static_cast<std::size_t>(n));
  const auto& pos = mesh.positions();
#pragma omp parallel for schedule(static) num_threads(detail::threadCount(threads))
  for (long i = 0; i < n; ++i) {
    const std::size_t v = static_cast<std::size_t>(i);
    const VertexId vid(static_cast<std::uint32_t>(v));
    if (!mesh.isAlive(vid)) {
      geometry.flags[v] = kDegenerateNeighbors;
      continue;
    }
    const VertexGeometry g = computeVertexGeometry(pos[v], pos[mesh.neighbor(vid, 0).idx()],
                                                   pos[mesh.neighbor(vid, 1).idx()], pos[mesh.neighbor(vid, 2).idx()]);
    geometry.normal[v] = g.normal;
    geometry.circle_center[v] = g.circle_center;
    geometry.circle_radius[v] = g.circle_radius;
    geometry.sphere_radius[v] = g.sphere_radius;
    geometry.height[v] = g.height;
    geometry.foot_distance[v] = g.foot_distance;
    geometry.phi[v] = g.phi;
    geometry.mean_curvature[v] = g.mean_curvature;
    geometry.eps[v] = g.eps;
    geometry.flags[v] = g.flags;
  }
}

Vec3
faceCentroid(const SimplexMesh& mesh, FaceId f)
{
  Vec3 c{0, 0, 0};
  int k = 0;
  const DartId start = mesh.faceDart(f);
  DartId d = start;
  do {
    c += mesh.position(SimplexMesh::vertexOf(d));
    ++k;
    d = mesh.faceNext(d);
  } while (d != start);
  return c / static_cast<double>(k);
}

double
faceArea(const SimplexMesh& mesh, FaceId f)
{
  const Vec3 c = faceCentroid(mesh, f);
  double area = 0.0;
  const DartId start = mesh.faceDart(f);
  DartId d = start;
  do {
    const DartId e = mesh.faceNext(d);
    area += 0.5 * norm(cross(mesh.position(SimplexMesh::vertexOf(d)) - c, mesh.position(SimplexMesh::vertexOf(e)) - c));
    d = e;
  } while (d != start);
  return area;
}

Vec3
faceNormal(const SimplexMesh& mesh, FaceId f)
{
  const Vec3 c = faceCentroid(mesh, f);
  Vec3 area{0, 0, 0};
  const DartId start = mesh.faceDart(f);
  DartId d = start;
  do {
    const DartId e = mesh.faceNext(d);
    area += cross(mesh.position(SimplexMesh::vertexOf(d)) - c, mesh.position(SimplexMesh::vertexOf(e)) - c);
    d = e;
  } while (d != start);
  return normalized(area);
}

double
faceGaussCurvature(const SimplexMesh& mesh, const SimplexGeometry& geometry, FaceId f)
{
  Vec3 m{0, 0, 0};
  const DartId start = mesh.faceDart(f);
  DartId d = start;
  do {
    m += geometry.normal[SimplexMesh::vertexOf(d).idx()];
    d = mesh.faceNext(d);
  } while (d != start);
  m = normalized(m);
  if (squaredNorm(m) == 0.0)
    return 0.0;
  double total = 0.0;
  d = start;
  do {
    const DartId e = mesh.faceNext(d);
    const Vec3& a = geometry.normal[SimplexMesh::vertexOf(d).idx()];
    const Vec3& b = geometry.normal[SimplexMesh::vertexOf(e).idx()];
    if (squaredNorm(a) > 0.0 && squaredNorm(b) > 0.0) {
      // Solid angle of the spherical triangle (m, a, b), signed (Van Oosterom & Strackee 1983).
      const double num = dot(m, cross(a, b));
      const double den = 1.0 + dot(m, a) + dot(a, b) + dot(b, m);
      total += 2.0 * std::atan2(num, den);
    }
    d = e;
  } while (d != start);
  return total;
}

double
meanEdgeLength(const SimplexMesh& mesh)
{
  // Every edge is seen from both of its vertices (each vertex has three neighbours): the mean
  // over all darts is the mean over the edges.
  double sum = 0.0;
  std::size_t count = 0;
  for (VertexId v : mesh.vertices())
    for (int i = 0; i < 3; ++i) {
      sum += norm(mesh.position(v) - mesh.position(mesh.neighbor(v, i)));
      ++count;
    }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

double
signedVolume(const SimplexMesh& mesh)
{
  double volume = 0.0;
  for (FaceId f : mesh.faces()) {
    if (mesh.isBoundary(f))
      continue;
    const Vec3 c = faceCentroid(mesh, f);
    const DartId start = mesh.faceDart(f);
    DartId d = start;
    do {
      const DartId e = mesh.faceNext(d);
      volume += dot(mesh.position(SimplexMesh::vertexOf(d)), cross(mesh.position(SimplexMesh::vertexOf(e)), c));
      d = e;
    } while (d != start);
  }
  return volume / 6.0;
}

} // namespace pcl_simplex
