#include <pcl_simplex/eval/evaluate.h>

namespace pcl_simplex {
namespace eval {

EvaluationReport
evaluateReconstruction(const TriangleMesh& reconstruction, const TriangleMesh& reference,
                       const EvaluationOptions& options, const TopologyOptions& topology_options,
                       bool with_topology)
{
  EvaluationReport report;
  report.distances = compareMeshes(reconstruction, reference, options);
  if (with_topology) {
    report.topology = computeTopology(reconstruction, topology_options);
    report.topology_computed = true;
  }
  return report;
}

} // namespace eval
} // namespace pcl_simplex
