/**
 * \file metrics.h
 * \brief Mesh-to-mesh and cloud-to-mesh distance metrics (point-to-triangle, exact).
 *
 * Definitions follow shared/reference/evaluation-and-formats.md §1.8 (ConvONet set + Hausdorff):
 *  - S_R: N samples on the reconstruction R, S_G: N samples on the reference G (area-uniform,
 *    sampling.h), d(x, M) the exact distance from x to the triangles of M (core/bvh.h).
 *  - accuracy = mean over S_R of d(r, G), completeness = mean over S_G of d(g, R),
 *    chamfer_l1 = (accuracy + completeness) / 2,
 *    hausdorff = max(max d(r, G), max d(g, R)), hd95 = max of the two one-sided 95th percentiles,
 *    normal_consistency = 1/2 mean |n(r) . n(closest face of G)| + 1/2 mean |n(g) . n(closest face
 *    of R)| (face normals, orientation-blind),
 *    F-score at tau: precision = fraction of S_R with d <= tau, recall = fraction of S_G with
 *    d <= tau, F = 2 P R / (P + R) (0 when P + R = 0).
 *  - Every distance (and tau) is divided by the diagonal of the reference's bounding box, taken
 *    over its referenced vertices.
 *  - Triangles with twice-area <= 1e-12 x the largest twice-area of their mesh are left out of the
 *    distance index (their normal is undefined; they carry no area and so never get samples).
 *  - Percentiles interpolate linearly between order statistics (numpy's default).
 */
#pragma once

#include <pcl_simplex/core/triangle_mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace eval {

/** \brief The F-score thresholds of §1.8: 0.5 % and 1 % of the reference diagonal. */
std::vector<double>
defaultFScoreThresholds();

/** \brief Parameters of a metric run. */
struct EvaluationOptions
{
  std::size_t samples = 200000; ///< samples per surface
  std::uint64_t seed = 1;       ///< reconstruction uses seed, reference seed + 1
  int threads = 0;              ///< OpenMP threads, 0 = OpenMP default
  /** \brief F-score thresholds as fractions of the reference diagonal. */
  std::vector<double> fscore_thresholds = defaultFScoreThresholds();
};

/** \brief Summary of a set of (normalised) distances. NaN when empty. */
struct DistanceStatistics
{
  std::size_t count = 0;
  double mean = 0.0;
  double rms = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};

/** \brief Precision, recall and F-score at one threshold. */
struct FScore
{
  double threshold = 0.0; ///< fraction of the reference diagonal
  double precision = 0.0;
  double recall = 0.0;
  double fscore = 0.0;
};

/** \brief Result of compareMeshes(). All distances are divided by diagonal. */
struct MeshComparison
{
  bool valid = false;  ///< false if a mesh is empty, has zero area or bad indices
  std::string error;   ///< reason when !valid
  double diagonal = 0; ///< reference bounding-box diagonal, in input units
  DistanceStatistics reconstruction_to_reference; ///< accuracy side (S_R to G)
  DistanceStatistics reference_to_reconstruction; ///< completeness side (S_G to R)
  double accuracy = 0.0;
  double completeness = 0.0;
  double chamfer_l1 = 0.0;
  double hausdorff = 0.0;
  double hd95 = 0.0;
  double normal_consistency = 0.0;
  std::vector<FScore> fscores; ///< one per EvaluationOptions::fscore_thresholds, same order
  double seconds = 0.0;        ///< wall time of the comparison
};

/** \brief Result of cloudToMeshDistance(). Distances are divided by diagonal. */
struct CloudDistance
{
  bool valid = false;
  std::string error;
  double diagonal = 0.0; ///< bounding-box diagonal of the cloud, in input units
  DistanceStatistics distance;
  double seconds = 0.0;
};

/** \brief Result of borderDistance(). Distances are divided by diagonal. */
struct BorderDistance
{
  bool valid = false;
  std::string error;
  double diagonal = 0.0;           ///< bounding-box diagonal of the cloud, in input units
  double spacing = 0.0;            ///< median nearest-neighbour distance of the cloud, divided by diagonal
  std::size_t boundary_vertices = 0; ///< mesh vertices on a boundary edge
  std::size_t border_points = 0;     ///< cloud points on the border of the data (findBorderPoints())
  DistanceStatistics boundary_to_border; ///< from each boundary vertex to the nearest border point
  DistanceStatistics border_to_boundary; ///< from each border point to the nearest boundary vertex
};

/** \brief How the open borders of mesh follow the border of the data (the paper's end contours):
  * the vertices of the mesh's boundary edges against the cloud's border points (core
  * findBorderPoints(), 32 neighbours), both ways. Invalid when either set is empty. */
BorderDistance
borderDistance(const std::vector<Vec3>& cloud, const TriangleMesh& mesh, int threads = 0);

/** \brief Symmetric sampled distance metrics between a reconstruction and a reference mesh. */
MeshComparison
compareMeshes(const TriangleMesh& reconstruction, const TriangleMesh& reference,
              const EvaluationOptions& options = EvaluationOptions());

/** \brief Distance from every point of cloud to the surface of mesh (no sampling), normalised by
 * the cloud's bounding-box diagonal. Non-finite points are skipped. */
CloudDistance
cloudToMeshDistance(const std::vector<Vec3>& cloud, const TriangleMesh& mesh,
                    const EvaluationOptions& options = EvaluationOptions());

/** \brief Exact distance from each query to mesh, plus the closest triangle per query.
 * \param[out] distances absolute distances, one per query
 * \param[out] closest_triangles optional closest triangle ids, one per query
 * \return false if mesh fails isValidMesh() or has no triangle of positive area */
bool
pointsToMeshDistances(const std::vector<Vec3>& queries, const TriangleMesh& mesh,
                      std::vector<double>& distances,
                      std::vector<std::uint32_t>* closest_triangles = nullptr, int threads = 0);

/** \brief Summary statistics of values (already normalised). */
DistanceStatistics
summarize(std::vector<double> values);

/** \brief Value at fraction q in [0, 1] of values, linear interpolation between order statistics
 * (numpy.percentile's default). values is reordered. NaN when empty. */
double
percentile(std::vector<double>& values, double q);

} // namespace eval
} // namespace pcl_simplex
