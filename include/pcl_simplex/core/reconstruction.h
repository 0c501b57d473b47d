/**
 * \file reconstruction.h
 * \brief The whole fit: initial mesh, coarse-to-fine schedule, convergence (PCL-free).
 *
 * Schedule (Delingette 1994, §5): level 0 deforms a coarse initial mesh with a high rigidity and a
 * large attraction distance D, for a smooth, stable approach. Every following level refines the
 * mesh (uniform 1-to-4 through the dual triangulation), lowers the rigidity toward its minimum and
 * shrinks D toward its final value. A run ends when the mean displacement stays below
 * convergence x mean edge length, when the mean vertex-to-data distance has changed by less than
 * 0.2 % over 10 iterations (not before 8 adaptation cycles while metrics adapt), or at the
 * iteration cap.
 */
#pragma once

#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/untangle.h>

#include <functional>
#include <vector>

namespace pcl_simplex {

/** \brief Parameters of reconstructSurface(). Distances are fractions of the data's bounding-box diagonal. */
struct ReconstructionParams
{
  /** \brief Vertices of the initial geodesic sphere (rounded to 20 n^2), >= 20. */
  int initial_vertices = 500;
  /** \brief Upper bound on the final vertex count, also never above the number of data points
    *  (nor below the initial mesh): uniform levels while 4 V <= budget / 2 (budget when refine = 0),
    *  then adaptive refinement up to the budget. */
  int max_vertices = 20000;
  /** \brief Iteration cap of each level, >= 1. */
  int iterations = 200;
  /** \brief Internal-force gain, (0, 1]. */
  double alpha = 0.3;
  /** \brief External-force gain, [0, 1]. */
  double beta = 0.6;
  /** \brief Damping gamma, [0.1, 1]. */
  double damping = 0.65;
  /** \brief Rigidity (rings) of level 0; lowered to min_rigidity at the last level. */
  int rigidity = 4;
  /** \brief Rigidity of the last level, >= 1. */
  int min_rigidity = 1;
  /** \brief Final attraction distance D, as a fraction of the bounding-box diagonal, (0, 1]. */
  double distance = 0.05;
  /** \brief Attraction distance of level 0, as a fraction of the diagonal, >= distance. */
  double initial_distance = 0.5;
  /** \brief A level has converged when mean displacement < convergence x mean edge length. */
  double convergence = 2e-3;
  /** \brief Weight of the reverse (data-to-mesh) attraction, [0, 10]; 0 = the paper's force alone. */
  double data_attraction = 1.0;
  /** \brief The data-to-mesh pull (data_attraction) acts only on levels whose mean edge length is
    *  at most this multiple of the data's median point spacing; coarser levels use the paper's
    *  vertex-to-data force alone (the last level always pulls). Pulled toward data in a gap narrower
    *  than its faces (under the bunny's ears), a coarse mesh is pushed in from several sides and
    *  crosses itself, and every finer level inherits the crossing. 0 = the pull acts on every level. */
  double attraction_max_edge = 5.0;
  /** \brief Passes of untangle() after the fit when an IntersectionFinder is given, [0, 100]; 0 = off. */
  int untangle_passes = 24;
  /** \brief Metric-parameter adaptation gain gamma (paper §4.1: 0.03-0.25), applied in stage 2
    *  every adapt_every iterations; 0 turns adaptation off. */
  double gamma = 0.06;
  /** \brief Iterations between two metric adaptations, >= 1. */
  int adapt_every = 10;
  /** \brief Refinement threshold as a fraction of the initial mean face area (paper §4.2); faces whose
    *  criterion (area x curvature, distance and elongation terms) exceeds it are split after the
    *  last uniform level, then the mesh deforms again, until no face exceeds it or max_vertices is
    *  reached. 0 turns refinement off. */
  double refine = 0.01;
  /** \brief Largest number of refinement passes, >= 0 (coarsening cycles included). */
  int refine_passes = 20;
  /** \brief Coarsening at the vertex budget: when refinement reaches max_vertices, edges between
    *  two faces whose criteria sum below coarsen x the refinement threshold (flat, well fitted)
    *  are removed (coarsen() in adaptation.h, down to 80 % of max_vertices) and refinement goes on
    *  where the fit is still poor. [0, 100]; 0 = off. */
  double coarsen = 2.0;
  /** \brief Largest number of coarsening cycles at the budget, [0, 1000]. Each costs a refinement
    *  pass; cycles stop earlier once one lowers the total refinement criterion by less than 2 %
    *  (bunny: about 5 cycles at 10,000 vertices, 1-2 at 20,000). */
  int coarsen_cycles = 12;
  /** \brief Iterations of deformation after each refinement pass, >= 1 (half of them after a coarsening cycle). */
  int refine_iterations = 30;
  /** \brief Open the mesh where the data is missing: faces with no data point within
    *  open_missing x the median point spacing of their face point are left out of the output
    *  (missing_data.h), in regions of at least 3 faces, or in smaller ones when a face point has
    *  no data within 5/3 x that distance (a hole, not a sampling void). 0 keeps the surface closed. */
  double open_missing = 3.0;
  /** \brief Shape constraint of the internal force. */
  ShapeConstraint constraint = ShapeConstraint::MeanCurvatureContinuity;
  /** \brief OpenMP threads, 0 = default. */
  int threads = 0;
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief Progress of a fit, passed to the callback after every iteration. */
struct ProgressInfo
{
  int iteration = 0;        ///< iterations done so far (all levels)
  int level = 0;            ///< refinement level
  int levels = 1;           ///< number of levels of this run
  int stage = 1;            ///< 1: rigid approach (level 0), 2: refinement levels
  std::size_t vertices = 0;
  double residual = 0;      ///< mean vertex-to-data distance
  double displacement = 0;  ///< mean displacement / mean edge length
};
/** \brief Return false to cancel the fit (the current mesh is returned, cancelled = true). */
using ProgressCallback = std::function<bool(const ProgressInfo&)>;

/** \brief Result of reconstructSurface(). */
struct ReconstructionResult
{
  SimplexMesh mesh;
  int iterations = 0;
  int levels = 0;
  int refinement_passes = 0;     ///< adaptive refinement passes done
  std::size_t refined_faces = 0; ///< faces split by adaptive refinement
  std::size_t coarsened_vertices = 0; ///< vertices removed by coarsening at the budget
  bool cancelled = false;
  std::size_t vertex_budget = 0; ///< min(max_vertices, data points), at least the initial vertex count
  double mean_distance = 0;  ///< mean vertex-to-closest-data distance (absolute units)
  double max_distance = 0;
  double point_spacing = 0;  ///< median nearest-neighbour distance of the data (absolute units)
  /** \brief Per face id: 1 = left out of the output, no data near it (see open_missing); empty
    *  when the surface is kept closed. Pass to toTriangleMesh() / toPolygonMesh(). */
  std::vector<std::uint8_t> omitted_faces;
  std::size_t num_omitted_faces = 0;
  UntangleReport untangled;  ///< self-intersections before and after untangle()
};

/** \brief Geodesic sphere enclosing points: centre of the bounding box, radius 1.05 x the largest
  * distance to it; vertex count 20 n^2 nearest to vertices. */
SimplexMesh enclosingSphere(const std::vector<Vec3>& points, int vertices);

/** \brief Fit a simplex mesh to points.
  * \param[in] points finite data points (>= 4, non-zero extent)
  * \param[in] query closest-point search over the same points
  * \param[in] params schedule and force parameters
  * \param[in] initial optional closed initial mesh (default: enclosingSphere)
  * \param[in] progress optional callback; returning false cancels
  * \param[in] intersections optional crossing-triangle search; with it, the fit ends with
  *            untangle() (ReconstructionParams::untangle_passes)
  * \throw InvalidInputError for bad data or parameters; NumericalError if the solver breaks down */
ReconstructionResult reconstructSurface(const std::vector<Vec3>& points, const ClosestPointQuery& query,
                                        const ReconstructionParams& params, const SimplexMesh* initial = nullptr,
                                        const ProgressCallback& progress = {},
                                        const IntersectionFinder* intersections = nullptr);

} // namespace pcl_simplex
