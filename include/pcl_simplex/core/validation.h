/**
 * \file validation.h
 * \brief Structural validation of a SimplexMesh, with reports that name the faulty elements.
 */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <string>
#include <vector>

namespace pcl_simplex {

/** \brief Counts and topological invariants of a simplex mesh. */
struct TopologyStats
{
  std::size_t vertices = 0;       ///< live vertices V
  std::size_t edges = 0;          ///< live edges E = 3V/2
  std::size_t faces = 0;          ///< surface faces F (boundary faces excluded)
  std::size_t boundaries = 0;     ///< boundary faces (holes) b
  std::size_t components = 0;     ///< connected components C
  long euler_characteristic = 0;  ///< V - E + F
  long genus = 0;                 ///< g from V - E + F = 2C - 2g - b (summed over components)
};

/** \brief Connected component of each vertex slot, numbered 0, 1, ... in the order of their lowest
  *  vertex id (kInvalidIndex for dead slots), following the twins as stored (broken ones ignored).
  * \param[out] count the number of components (optional) */
std::vector<std::uint32_t> componentLabels(const SimplexMesh& mesh, std::size_t* count = nullptr);

/** \brief Compute counts, components, Euler characteristic and genus (no validity checks). */
TopologyStats computeTopology(const SimplexMesh& mesh);

/** \brief Result of validate(): ok() is true when problems is empty. */
struct ValidationReport
{
  std::vector<std::string> problems; ///< one line per broken invariant, naming element ids
  TopologyStats topology;
  bool ok() const { return problems.empty(); }
  /** \brief All problems joined by newlines (for test failure messages). */
  std::string str() const;
};

/** \brief Check every invariant listed in simplex_mesh.h.
  * \param[in] mesh the mesh to check
  * \param[in] max_problems stop collecting after this many problems */
ValidationReport validate(const SimplexMesh& mesh, std::size_t max_problems = 50);

} // namespace pcl_simplex
