/**
 * \file test_meshes.h
 * \brief Procedural triangle meshes for the core and evaluation tests and the benchmark.
 */
#pragma once

#include <pcl_simplex/core/triangle_mesh.h>

#include <cstdint>
#include <ostream>

namespace pcl_simplex {

/** \brief Prints a Vec3 in GoogleTest messages. */
inline void
PrintTo(const Vec3& p, std::ostream* os)
{
  *os << "(" << p.x << ", " << p.y << ", " << p.z << ")";
}

namespace test {

/** \brief Icosahedron subdivided `levels` times (each level splits a triangle in 4), vertices
 * projected on the sphere of the given radius and centre; outward (counter-clockwise) faces.
 * 20 * 4^levels triangles. */
TriangleMesh
icosphere(int levels, double radius = 1.0, const Vec3& centre = {0.0, 0.0, 0.0});

/** \brief Axis-aligned cube [0, size]^3, each face split into n x n quads of 2 triangles,
 * welded, outward faces. */
TriangleMesh
cube(int n = 1, double size = 1.0);

/** \brief Torus of major radius R and minor radius r on a u x v grid (2 u v triangles), welded,
 * outward faces. */
TriangleMesh
torus(double R, double r, int u, int v);

/** \brief Torus whose minor radius is modulated by amplitude * sin(k_u theta) * sin(k_v phi). */
TriangleMesh
bumpyTorus(double R, double r, int u, int v, double amplitude, int k_u, int k_v);

/** \brief Remove the triangles whose index is in [first, first + count). */
TriangleMesh
withoutTriangles(const TriangleMesh& mesh, std::size_t first, std::size_t count);

/** \brief n points evenly spread on the sphere of radius R about the origin (Fibonacci lattice,
 * point i at height z = R (1 - 2 (i + 1/2) / n)). */
std::vector<Vec3>
fibonacciSphere(int n, double R = 1.0);

/** \brief Deterministic uniform double in [0, 1) from (seed, i) (SplitMix64). */
double
unitRandom(std::uint64_t seed, std::uint64_t i);

} // namespace test
} // namespace pcl_simplex
