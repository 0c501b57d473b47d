/**
 * \file sampling.h
 * \brief Deterministic area-uniform random sampling of a triangle mesh surface.
 */
#pragma once

#include <pcl_simplex/core/triangle_mesh.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {
namespace eval {

/** \brief Points on a mesh surface with the triangle each one was drawn from. */
struct SurfaceSamples
{
  std::vector<Vec3> points;
  std::vector<std::uint32_t> triangles; ///< index into TriangleMesh::triangles, one per point
};

/** \brief Draw count points uniformly by area on the surface of mesh.
 *
 * Sample i is a pure function of (seed, i) (counter-based SplitMix64 stream): a triangle is picked
 * with probability proportional to its area, then a point uniformly inside it
 * (sqrt-barycentric warp). The result is identical for every thread count and platform.
 * Samples are returned sorted by triangle id (stable), which makes nearby queries adjacent.
 * Zero-area triangles are never drawn; a mesh of total area 0, or one failing isValidMesh(),
 * gives no samples.
 * \param[in] threads OpenMP threads, 0 = OpenMP default
 */
SurfaceSamples
sampleSurface(const TriangleMesh& mesh, std::size_t count, std::uint64_t seed, int threads = 0);

} // namespace eval
} // namespace pcl_simplex
