/**
 * \file evaluate.h
 * \brief One call for the whole evaluation of a reconstruction against a reference mesh:
 * distance metrics (metrics.h) plus the topology of the reconstruction (topology.h).
 */
#pragma once

#include <pcl_simplex/eval/metrics.h>
#include <pcl_simplex/eval/topology.h>

namespace pcl_simplex {
namespace eval {

/** \brief Distances between the meshes and topology of the reconstruction. */
struct EvaluationReport
{
  MeshComparison distances;
  bool topology_computed = false;
  TopologyReport topology; ///< of the reconstruction
};

/** \brief Compare reconstruction with reference and analyse the reconstruction's topology.
 *
 * Check report.distances.valid (an empty or zero-area mesh gives valid == false and a message in
 * report.distances.error; the topology is still computed).
 * \param[in] with_topology false skips the topology (and self-intersection) analysis */
EvaluationReport
evaluateReconstruction(const TriangleMesh& reconstruction, const TriangleMesh& reference,
                       const EvaluationOptions& options = EvaluationOptions(),
                       const TopologyOptions& topology_options = TopologyOptions(),
                       bool with_topology = true);

} // namespace eval
} // namespace pcl_simplex
