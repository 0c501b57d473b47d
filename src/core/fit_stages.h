// Internal to the core: the stages of reconstructSurface() (reconstruction.h), each a function
// over one FitContext. Not installed.
#pragma once

#include <pcl_simplex/core/neighbor_cache.h>
#include <pcl_simplex/core/reconstruction.h>

#include <chrono>
#include <optional>
#include <memory>
#include <vector>

namespace pcl_simplex {
namespace detail {

/** Stage 0's output: the points the fit uses, their index and what was learnt about them. */
struct FitData
{
  std::vector<Vec3> points;                    ///< the data without the isolated points
  /** A random subset of points for the data-to-mesh pull when they are many more than the mesh
    * needs (kPullMinPoints, kPullPointsPerVertex in fit_stages.cpp), else empty (see pullPoints()). */
  std::vector<Vec3> pull_subset;
  std::unique_ptr<ClosestPointQuery> owned;    ///< the index built here (when no fixed one is given)
  const ClosestPointQuery* query = nullptr;    ///< the index in use
  double diagonal = 0.0;                       ///< bounding-box diagonal of points
  double spacing = 0.0;                        ///< median nearest-neighbour distance
  double noise_sigma = 0.0;                    ///< NoiseEstimate::sigma
  int neighbors = 1;                           ///< k of the target estimate
  /** ReconstructionParams::max_vertices, or maxVerticesForData() when that is 0. */
  int max_vertices = kBaseVertices;
  /** The points of the data-to-mesh pull: the subset, or all points. The pull averages each
    * vertex's points, and its cost per step grows with their number, not the mesh's. */
  const std::vector<Vec3>& pullPoints() const { return pull_subset.empty() ? points : pull_subset; }
};

/** One deformation run: its level, stage and the parameters that change along the schedule. */
struct Run
{
  int level = 0;
  int stage = 1;
  int rigidity = 1;
  double distance = 0.0; ///< absolute D
  bool adaptive = false; ///< metric parameters adapt during the run
  int pass = 0;          ///< refinement pass (stages 3 and 4)
  int cycles_left = 0;   ///< coarsening cycles left (stage 4: each later pass takes one)
};

/** The schedule's work in vertex-iterations, for ProgressInfo::seconds_left. */
struct WorkTally
{
  double done = 0;           ///< vertex-iterations done in the fit
  double run_planned = 0;    ///< of the current run: its maximum iterations x its vertices
  double run_done = 0;       ///< of the current run: done so far
  double after_run = 0;      ///< the maximum of the runs after the current one
  double finished_planned = 0, finished_done = 0; ///< of the finished runs
  double fraction_done = 0;  ///< last reported (reports never go back)
  /** Refinement passes expected to follow the current one (to the budget, then coarsening cycles
    * until their gain fades), from what the passes so far did; -1 before the first pass. */
  double passes_expected = -1;
  /** Of those, the coarsening cycles (run with half the iterations). */
  double cycles_expected = 0;
  std::chrono::steady_clock::time_point first_step; ///< when the first run began: the rate's start
};

/** What every stage reads and updates. */
struct FitContext
{
  FitContext(SimplexMesh& mesh, const FitData& data, const ReconstructionParams& params,
             const ProgressCallback& progress, ThreadTuner& tuner);
  SimplexMesh& mesh;
  const FitData& data;
  const ReconstructionParams& params;
  const ProgressCallback& progress;
  const NormalLineQuery* normal_line = nullptr; ///< image targets instead of the nearest points
  ThreadTuner& tuner;             ///< the threads of the steps when params.threads is 0
  /** The threads of the parallel work outside the steps: the parameter, or the tuner's choice. */
  int threads() const { return params.threads > 0 ? params.threads : tuner.best(); }
  /** The vertices' nearest data points, shared by the runs' Deformers and the refinement criterion. */
  NeighborCache neighbors;
  int levels = 1;                 ///< uniform levels (level 0 is the initial mesh)
  std::size_t budget = 0;         ///< vertex budget
  double initial_face_area = 0.0; ///< mean surface-face area of the initial mesh: the refinement unit
  Run last_run;                   ///< the schedule's last level, which refinement continues
  int iterations = 0;
  bool cancelled = false;
  double mean_distance = 0.0, max_distance = 0.0;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now(); ///< when the fit began
  WorkTally work;
  /** Vertices move along the rays from this viewpoint only (DeformationParams::along_rays): set for
    * a sheet laid over a single view's directions. */
  std::optional<Vec3> ray_origin;
  /** The output's face points: centroids for a sheet fitted along rays; where the tangent planes meet
    * when the vertices are attracted to single data points (data taken as samples of the surface),
    * else on the smooth surface through the vertices. */
  FacePoints facePoints() const
  {
    if (ray_origin)
      return FacePoints::Centroid;
    // Targets found along the normals in an image (normal_line) are no samples of the surface.
    return data.neighbors == 1 && normal_line == nullptr ? FacePoints::TangentPlanes : FacePoints::OnSurface;
  }
};

/** A stage-0 report (ProgressInfo::task) to inputs.progress, if any, with the seconds since started;
  * false when it asks to cancel. */
bool reportStartup(const ReconstructionInputs& inputs, std::chrono::steady_clock::time_point started,
                   const char* task);
/** Stage 0: set isolated points aside, choose k from the noise, index the points (reporting each
  * step through reportStartup(); *cancelled set when a report cancels, and the rest skipped). */
FitData prepareData(const std::vector<Vec3>& points, const ReconstructionParams& params,
                    const ReconstructionInputs& inputs, ReconstructionResult& result, int threads,
                    std::chrono::steady_clock::time_point started, bool* cancelled);
/** Before stage 1, for a sheet draped over the data (sheetOverPoints): open the zones whose face
  * points are off the data, the sheet's spans over gaps and depth steps, so that the approach
  * does not fold them onto the data beside them. \return the holes opened. */
std::size_t openSheetGaps(FitContext& fit);
/** Stage 1: the rigid approach (level 0, large D, no adaptation). */
void approach(FitContext& fit);
/** Stage 2: uniform 1-to-4 levels, rigidity and D falling, metrics adapting. */
void uniformLevels(FitContext& fit);
/** Stages 3 and 4: adaptive refinement, then coarsening cycles at the budget. */
void adaptAndRefine(FitContext& fit, ReconstructionResult& result);
/** Stage 5: untangle (with the given finder, else the core's BVH one), then open the zones far
  * from the data (end contours) and fit their contours. */
void cleanUp(FitContext& fit, const IntersectionFinder* intersections, ReconstructionResult& result);
/** The end contours' deformation: contour vertices attracted to the border of the data. */
void fitContours(FitContext& fit, const IntersectionFinder* intersections, ReconstructionResult& result);

/** The deformation parameters of a run. */
DeformationParams deformationParams(const FitContext& fit, const Run& run);
/** Deform for at most max_iterations; false when the callback cancelled. */
bool deform(FitContext& fit, const Run& run, int max_iterations);

} // namespace detail
} // namespace pcl_simplex
