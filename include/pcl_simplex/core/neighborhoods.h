/**
 * \file neighborhoods.h
 * \brief Topological neighbourhoods Q_s(v) (rings 1..s) in compressed rows, computed by BFS.
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Rings 1..s of every vertex, as compressed rows (vertex itself excluded). */
struct Neighborhoods
{
  int rings = 0;
  std::vector<std::uint32_t> offsets; ///< size vertexCapacity + 1; row v = [offsets[v], offsets[v+1])
  std::vector<std::uint32_t> indices; ///< vertex slots
  std::vector<std::uint8_t> distance; ///< topological distance (1..s) of each entry
  /** \brief Number of entries of row v. */
  std::uint32_t size(std::uint32_t v) const { return offsets[v + 1] - offsets[v]; }
};

/** \brief BFS from every live vertex up to distance rings (>= 0; 0 gives empty rows). O(V |Q|). */
Neighborhoods computeNeighborhoods(const SimplexMesh& mesh, int rings);

} // namespace pcl_simplex
