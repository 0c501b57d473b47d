#include <pcl_simplex/eval/topology.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace pcl_simplex::eval;
using pcl_simplex::TriangleMesh;
using pcl_simplex::Vec3;
namespace test = pcl_simplex::test;

namespace {

TopologyReport
topologyOf(const TriangleMesh& mesh)
{
  return computeTopology(mesh);
}

void
expectClosedSurface(const TopologyReport& r, long genus)
{
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.non_manifold_vertices, 0u);
  EXPECT_EQ(r.inconsistent_edges, 0u);
  EXPECT_TRUE(r.orientable);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.watertight);
  EXPECT_EQ(r.euler_characteristic, 2 - 2 * genus);
  EXPECT_EQ(r.genus, genus);
  EXPECT_TRUE(r.self_intersections_computed);
  EXPECT_EQ(r.self_intersections.pairs, 0u);
}

} // namespace

TEST(Topology, CubeIsWatertightGenusZero)
{
  const TriangleMesh c = test::cube(1);
  EXPECT_GT(signedVolume(c), 0.0);
  const TopologyReport r = topologyOf(c);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.faces, 12u);
  EXPECT_EQ(r.edges, 18u);
  expectClosedSurface(r, 0);
  // A finer cube has coplanar neighbours everywhere (edge-sharing pairs are not intersections).
  const TopologyReport fine = topologyOf(test::cube(6));
  expectClosedSurface(fine, 0);
  EXPECT_EQ(fine.faces, 6u * 72u);
}

TEST(Topology, SphereIsWatertightGenusZero)
{
  const TriangleMesh s = test::icosphere(4);
  EXPECT_NEAR(signedVolume(s), 4.0 / 3.0 * 3.14159265358979, 0.02);
  const TopologyReport r = topologyOf(s);
  EXPECT_EQ(r.faces, 20u * 256u);
  EXPECT_EQ(r.vertices, 10u * 256u + 2u);
  expectClosedSurface(r, 0);
}

TEST(Topology, TorusHasGenusOne)
{
  const TopologyReport r = topologyOf(test::torus(1.0, 0.3, 40, 16));
  expectClosedSurface(r, 1);
  EXPECT_EQ(r.euler_characteristic, 0);
}

TEST(Topology, SeveralComponents)
{
  // A sphere plus a torus (apart): 2 components, chi = 2 + 0, genus 0 + 1.
  TriangleMesh m = test::icosphere(2, 1.0);
  const TriangleMesh t = test::torus(1.0, 0.3, 20, 10);
  const std::uint32_t off = static_cast<std::uint32_t>(m.points.size());
  for (Vec3 p : t.points)
    m.points.push_back({p[0] + 5.0, p[1], p[2]});
  for (auto f : t.triangles)
    m.triangles.push_back({{f[0] + off, f[1] + off, f[2] + off}});
  const TopologyReport r = topologyOf(m);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 1);
  EXPECT_TRUE(r.watertight);
}

TEST(Topology, HolesGiveBoundaryLoops)
{
  const TriangleMesh sphere = test::icosphere(3);
  // One triangle removed: a triangular hole (3 boundary edges, 1 loop); a disk, chi = 1, genus 0.
  TopologyReport r = topologyOf(test::withoutTriangles(sphere, 100, 1));
  EXPECT_EQ(r.boundary_edges, 3u);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_EQ(r.genus, 0);
  EXPECT_FALSE(r.watertight);
  EXPECT_TRUE(r.manifold);

  // Subdivision emits the 4 children of a parent triangle consecutively; the 4th is the centre
  // one, so removing children 0..3 of a parent leaves a hole bounded by the parent's 3 edges,
  // each split in 2: 6 boundary edges, one loop.
  r = topologyOf(test::withoutTriangles(sphere, 40, 4));
  EXPECT_EQ(r.boundary_edges, 6u);
  EXPECT_EQ(r.boundary_loops, 1u);

  // Two separate holes: two loops, chi = 0 (an annulus), genus 0.
  TriangleMesh two = test::withoutTriangles(sphere, 1000, 1);
  two = test::withoutTriangles(two, 10, 1);
  r = topologyOf(two);
  EXPECT_EQ(r.boundary_edges, 6u);
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_EQ(r.genus, 0);

  // An open cylinder (torus grid without the wrap in one direction) has two boundary loops.
  TriangleMesh tube = test::torus(1.0, 0.3, 30, 12);
  tube = test::withoutTriangles(tube, 0, 2 * 12); // the first ring of quads
  r = topologyOf(tube);
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_EQ(r.boundary_edges, 24u);
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_EQ(r.genus, 0);
}

TEST(Topology, NonManifoldEdgeIsDetected)
{
  // Three triangles on edge (0, 1).
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0.2}, {0.5, 0, 1}};
  m.triangles = {{{0, 1, 2}}, {{1, 0, 3}}, {{0, 1, 4}}};
  const TopologyReport r = topologyOf(m);
  EXPECT_EQ(r.edges, 7u);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.non_manifold_vertices, 2u); // the end points of the edge
  EXPECT_EQ(r.boundary_edges, 6u);
  EXPECT_FALSE(r.manifold);
  EXPECT_FALSE(r.watertight);
  EXPECT_EQ(r.genus, -1);
  EXPECT_EQ(r.components, 1u);
}

TEST(Topology, BowTieVertexIsNonManifold)
{
  // Two triangles touching at vertex 0 only.
  TriangleMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  m.triangles = {{{0, 1, 2}}, {{0, 3, 4}}};
  const TopologyReport r = topologyOf(m);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.non_manifold_vertices, 1u);
  EXPECT_EQ(r.boundary_loops, 2u); // the walk stays inside each fan
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.self_intersections.pairs, 0u);
}

TEST(Topology, OrientationDefects)
{
  // Flip one face of a closed sphere: its 3 edges become inconsistent; still orientable.
  TriangleMesh s = test::icosphere(2);
  std::swap(s.triangles[5][1], s.triangles[5][2]);
  TopologyReport r = topologyOf(s);
  EXPECT_EQ(r.inconsistent_edges, 3u);
  EXPECT_TRUE(r.orientable);
  EXPECT_FALSE(r.watertight);
  EXPECT_EQ(r.genus, 0);

  // Moebius strip: a ring of quads whose last quad joins with a half twist.
  TriangleMesh strip;
  const int n = 12;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * pi * i / n, w = 0.3;
    for (int side = -1; side <= 1; side += 2) {
      const double s_off = side * w * std::cos(a / 2), z = side * w * std::sin(a / 2);
      strip.points.push_back({(1 + s_off) * std::cos(a), (1 + s_off) * std::sin(a), z});
    }
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a0 = 2 * i, a1 = 2 * i + 1;
    std::uint32_t b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
    if (i == n - 1)
      std::swap(b0, b1); // the half twist
    strip.triangles.push_back({{a0, b0, b1}});
    strip.triangles.push_back({{a0, b1, a1}});
  }
  r = topologyOf(strip);
  EXPECT_FALSE(r.orientable);
  EXPECT_GT(r.inconsistent_edges, 0u);
  EXPECT_EQ(r.boundary_edges, 2u * n);
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_EQ(r.genus, -1);
  EXPECT_EQ(r.non_manifold_edges, 0u);
}

TEST(Topology, DegenerateDuplicateAndUnreferenced)
{
  TriangleMesh m = test::cube(1);
  m.points.push_back({9, 9, 9});                 // unreferenced
  m.triangles.push_back({{0, 0, 1}});              // repeated index: ignored
  m.triangles.push_back({{0, 1, 100}});            // out of range: ignored
  const TopologyReport r = topologyOf(m);
  EXPECT_EQ(r.vertices, 9u);
  EXPECT_EQ(r.referenced_vertices, 8u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.faces, 14u);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_TRUE(r.watertight);
  EXPECT_EQ(r.genus, 0);

  TriangleMesh d = test::cube(1);
  d.triangles.push_back(d.triangles[3]);
  const TopologyReport rd = topologyOf(d);
  EXPECT_EQ(rd.duplicate_faces, 1u);
  EXPECT_EQ(rd.non_manifold_edges, 3u);
  EXPECT_EQ(rd.self_intersections.pairs, 1u); // a duplicate face coincides with its original
  EXPECT_FALSE(rd.watertight);

  const TopologyReport empty = topologyOf(TriangleMesh());
  EXPECT_EQ(empty.faces, 0u);
  EXPECT_FALSE(empty.watertight);
  EXPECT_EQ(empty.components, 0u);
}
