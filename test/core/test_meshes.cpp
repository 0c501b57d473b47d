#include "test_meshes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace pcl_simplex {
namespace test {

namespace {

Vec3
onSphere(const Vec3& p, double radius, const Vec3& centre)
{
  const double n = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
  return {centre.x + radius * p.x / n, centre.y + radius * p.y / n, centre.z + radius * p.z / n};
}

} // namespace

TriangleMesh
icosphere(int levels, double radius, const Vec3& centre)
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> p = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                         {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                         {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {
      {{0, 11, 5}}, {{0, 5, 1}},  {{0, 1, 7}},   {{0, 7, 10}}, {{0, 10, 11}},
      {{1, 5, 9}},  {{5, 11, 4}}, {{11, 10, 2}}, {{10, 7, 6}}, {{7, 1, 8}},
      {{3, 9, 4}},  {{3, 4, 2}},  {{3, 2, 6}},   {{3, 6, 8}},  {{3, 8, 9}},
      {{4, 9, 5}},  {{2, 4, 11}}, {{6, 2, 10}},  {{8, 6, 7}},  {{9, 8, 1}}};
  for (auto& q : p)
    q = onSphere(q, 1.0, {0, 0, 0});
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = midpoint.find(key);
      if (it != midpoint.end())
        return it->second;
      const Vec3 m{0.5 * (p[a].x + p[b].x), 0.5 * (p[a].y + p[b].y), 0.5 * (p[a].z + p[b].z)};
      p.push_back(onSphere(m, 1.0, {0, 0, 0}));
      const std::uint32_t id = static_cast<std::uint32_t>(p.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    g.reserve(4 * f.size());
    for (const auto& tri : f) {
      const std::uint32_t ab = mid(tri[0], tri[1]), bc = mid(tri[1], tri[2]),
                          ca = mid(tri[2], tri[0]);
      g.push_back({{tri[0], ab, ca}});
      g.push_back({{tri[1], bc, ab}});
      g.push_back({{tri[2], ca, bc}});
      g.push_back({{ab, bc, ca}});
    }
    f.swap(g);
  }
  TriangleMesh mesh;
  for (const auto& q : p)
    mesh.points.push_back(onSphere(q, radius, centre));
  mesh.triangles = f;
  return mesh;
}

TriangleMesh
cube(int n, double size)
{
  TriangleMesh mesh;
  std::map<std::array<long, 3>, std::uint32_t> index;
  auto vertex = [&](long i, long j, long k) {
    const std::array<long, 3> key{{i, j, k}};
    const auto it = index.find(key);
    if (it != index.end())
      return it->second;
    mesh.points.push_back({size * i / n, size * j / n, size * k / n});
    const std::uint32_t id = static_cast<std::uint32_t>(mesh.points.size() - 1);
    index.emplace(key, id);
    return id;
  };
  // For each of the 6 faces: fixed axis a at value s (0 or n), spanning axes (b, c) oriented so
  // that b x c points outward.
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      int b = (a + 1) % 3, c = (a + 2) % 3;
      if (side == 0)
        std::swap(b, c);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          std::uint32_t q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            long x[3];
            x[a] = side == 0 ? 0 : n;
            x[b] = i + di[k];
            x[c] = j + dj[k];
            q[k] = vertex(x[0], x[1], x[2]);
          }
          mesh.triangles.push_back({{q[0], q[1], q[2]}});
          mesh.triangles.push_back({{q[0], q[2], q[3]}});
        }
    }
  return mesh;
}

TriangleMesh
bumpyTorus(double R, double r, int u, int v, double amplitude, int k_u, int k_v)
{
  TriangleMesh mesh;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < u; ++i)
    for (int j = 0; j < v; ++j) {
      const double theta = 2.0 * pi * i / u; // around the main axis
      const double phi = 2.0 * pi * j / v;   // around the tube
      const double rr = r + amplitude * std::sin(k_u * theta) * std::sin(k_v * phi);
      mesh.points.push_back({(R + rr * std::cos(phi)) * std::cos(theta),
                             (R + rr * std::cos(phi)) * std::sin(theta), rr * std::sin(phi)});
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>((i % u) * v + (j % v)); };
  for (int i = 0; i < u; ++i)
    for (int j = 0; j < v; ++j) {
      // (theta, phi) -> outward normal is d/dtheta x d/dphi.
      mesh.triangles.push_back({{id(i, j), id(i + 1, j), id(i + 1, j + 1)}});
      mesh.triangles.push_back({{id(i, j), id(i + 1, j + 1), id(i, j + 1)}});
    }
  return mesh;
}

TriangleMesh
torus(double R, double r, int u, int v)
{
  return bumpyTorus(R, r, u, v, 0.0, 0, 0);
}

TriangleMesh
withoutTriangles(const TriangleMesh& mesh, std::size_t first, std::size_t count)
{
  TriangleMesh out;
  out.points = mesh.points;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (t < first || t >= first + count)
      out.triangles.push_back(mesh.triangles[t]);
  return out;
}

std::vector<Vec3>
fibonacciSphere(int n, double R)
{
  std::vector<Vec3> pts;
  pts.reserve(static_cast<std::size_t>(std::max(0, n)));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), a = golden * i;
    pts.push_back({R * r * std::cos(a), R * r * std::sin(a), R * z});
  }
  return pts;
}

double
unitRandom(std::uint64_t seed, std::uint64_t i)
{
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + i + 0x632BE59BD9B4E019ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

} // namespace test
} // namespace pcl_simplex
