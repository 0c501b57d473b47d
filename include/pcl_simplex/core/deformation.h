/**
 * \file deformation.h
 * \brief Delingette's damped Newtonian deformation of a simplex mesh (explicit scheme).
 *
 *   P(t+1) = P(t) + (1 - gamma) (P(t) - P(t-1)) + alpha_i F_int + beta_i F_ext
 *
 *   F_int = sum_j (eps~_j - eps_j) P_j + (L(r, d, phi*) - L(r, d, phi)) n      (tangential + normal)
 *   F_ext = G(|PM| / D) ((PM . n) n),  M the target of P,  G = 1 on [0,1], exp(-8 (x-1)^2) above
 *
 * The target M is the closest data point (k = 1, the paper) or the mean of the k nearest data
 * points within cutoff x D (DeformationParams::neighbors), whatever index answers the queries; on
 * images, the target found along the vertex's normal line (setNormalLineData()).
 *
 * phi* follows the shape constraint: normal discontinuity (phi* = phi, no normal force), normal
 * continuity (phi* = 0), mean-curvature continuity with rigidity s (H* = mean of H over rings 1..s,
 * sin phi* = r H*, on the cap branch of phi: pi - asin when |phi| > pi/2; on the big cap the
 * normal force only ever pulls inward, see the guard in deformation.cpp), shape memory (phi* = the
 * reference angle, eps~ = the reference metrics). L(r, d, phi*) is taken on the root of the
 * vertex's own configuration (lFunction()'s near_root argument), so a vertex that satisfies its
 * constraint gets exactly no normal force, on either cap and with its foot inside or outside the
 * circumcircle. The displacement of a step is bounded by max_step times the vertex's mean edge
 * length (and twice the mesh's reference edge length), so no parameter choice explodes the mesh;
 * a non-finite position stops with NumericalError.
 *
 * ## State
 * The solver state lives in vertex properties of the mesh (solver_state.h), so it follows every
 * topology operator. Contour vertices (touching a boundary face) are vertices of a 1-simplex mesh,
 * the contour: their internal force centres them between their two contour neighbours and gives
 * them the mean of the neighbours' offsets from their chords (curvature continuity along the curve),
 * with no surface-normal constraint across the hole (except under ShapeMemory, which uses the
 * memorised shape); with border data (setBorderData()) their external force pulls them, across
 * the contour, to the border of the data (Delingette 1994, §4.3). The Deformer itself keeps derived caches
 * stamped with the mesh's revision (rigidity neighbourhoods, contour slots, the assignment of data
 * points to vertices) and per-step scratch arrays; it can live through topology changes.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/neighbor_cache.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/neighborhoods.h>
#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/solver_state.h>
#include <pcl_simplex/core/thread_tuner.h>

#include <array>
#include <vector>

namespace pcl_simplex {

/** \brief Choice of the reference simplex angle phi* (Delingette 1994, §3.2). */
enum class ShapeConstraint
{
  NormalDiscontinuity,     ///< phi* = phi: the surface bends freely (tangential force only)
  NormalContinuity,        ///< phi* = 0: membrane-like flattening
  MeanCurvatureContinuity, ///< H* = mean H over the rigidity neighbourhood
  ShapeMemory              ///< phi* = "v:reference_phi", eps~ = "v:reference_eps" (captureReferenceShape())
};

/** \brief Parameters of one deformation run. Lengths are absolute (same unit as the data). */
struct DeformationParams
{
  /** \brief Internal-force gain alpha, in (0, 1]; typical 0.1-0.5. */
  double alpha = 0.3;
  /** \brief External-force gain beta, in [0, 1]; typical 0.1-0.8. */
  double beta = 0.5;
  /** \brief Damping gamma, in [0.1, 1]: (1 - gamma) of the last displacement is kept. Paper: 0.65. */
  double damping = 0.65;
  /** \brief Reference simplex angle rule. */
  ShapeConstraint constraint = ShapeConstraint::MeanCurvatureContinuity;
  /** \brief Rigidity s: rings of the mean-curvature neighbourhood, >= 1 (typical 1-8). */
  int rigidity = 2;
  /** \brief D: data within D of a vertex attracts it fully; > 0 when a query is set. */
  double distance = 0.0;
  /** \brief Data beyond cutoff * D is ignored (G(cutoff) ~ 0); >= 1. */
  double cutoff = 2.5;
  /** \brief Target of the external force: the mean of the k nearest data points within cutoff * D,
    *  in [1, 64]; 1 is the paper's closest point. The mean of a few points averages scanner noise
    *  and the offsets between overlapping scans; the mean of many lies inside curved parts. */
  int neighbors = 1;
  /** \brief Largest displacement per step as a fraction of the vertex's mean edge length, in (0, 1]. */
  double max_step = 0.5;
  /** \brief Weight of the reverse (data-to-mesh) attraction, relative to beta, in [0, 10]: every data
    *  point within cutoff * D pulls its nearest vertex (the vertex moves toward the mean of the data
    *  points it is nearest to). 0 gives the paper's vertex-to-data force alone. The reverse term makes
    *  the fit cover thin parts and concavities that no vertex is otherwise responsible for. */
  double data_attraction = 0.0;
  /** \brief Fraction of the reverse pull's tangential part that is applied, in [0, 1] (1 = full
    *  vector, 0 = along the normal only, like the vertex-to-data force). */
  double attraction_tangential = 0.3;
  /** \brief 1-ring smoothing passes of the reverse pull, in [0, 16]. */
  int attraction_smoothing = 1;
  /** \brief Steps between exact re-assignments of data points to their nearest vertex, >= 1 (in
    *  between, each assignment follows its vertex by greedy descent on the mesh). */
  int reassign_every = 50;
  /** \brief Move every vertex only along the ray from ray_origin through it. A mesh over a single
    *  view's directions (sheetOverPoints(), SheetView::Sensor) then stays a height field over them
    *  and cannot cross itself: two triangles that cross share a point, whose ray would meet the
    *  mesh twice. The mesh's image over the view is kept as it is; the view's depths are fitted. */
  bool along_rays = false;
  /** \brief The rays' common origin (the sensor's viewpoint) when along_rays is set. */
  Vec3 ray_origin{0, 0, 0};
  /** \brief OpenMP threads of the step's parallel loops, >= 0; 0 = OpenMP's default, or the choice
    *  of a ThreadTuner when one is set (Deformer::setThreadTuner()). */
  int threads = 0;
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief Stiffness function G: 1 on [0, 1], exp(-8 (x - 1)^2) above. */
double stiffness(double x);

/** \brief What one step did. */
struct StepReport
{
  double mean_displacement = 0;   ///< mean |P(t+1) - P(t)|
  double max_displacement = 0;
  double mean_edge_length = 0;
  double mean_data_distance = 0;  ///< mean |PM| over vertices that found data
  double max_data_distance = 0;
  std::size_t data_found = 0;     ///< vertices with a data point within cutoff * D
  std::size_t clamped = 0;        ///< vertices whose step was bounded
  std::size_t requeried = 0;      ///< vertices whose data targets were searched again this step
};

/** \brief Runs deformation steps on a mesh; keeps scratch buffers between steps (no per-step
  *  allocation once sizes settle). The mesh may change topology between steps. */
class Deformer
{
public:
  /** \brief mesh must outlive the Deformer; its solver properties are added when missing. */
  explicit Deformer(SimplexMesh& mesh);

  /** \brief Set parameters (validated). */
  void setParams(const DeformationParams& params);
  const DeformationParams& params() const { return params_; }
  /** \brief Data to attract to (nullptr: no external force). Not owned. */
  void setData(const ClosestPointQuery* data)
  {
    data_ = data;
    targets_revision_ = 0;
    own_neighbors_ = NeighborCache{}; // another index, maybe at the same address
  }
  /** \brief Targets along the normals instead of the nearest data points (images), or nullptr.
    *  Not owned. Queried for every vertex at every step (the normals turn as the mesh moves). */
  void setNormalLineData(const NormalLineQuery* data)
  {
    normal_line_ = data;
    targets_revision_ = 0;
  }
  /** \brief The border points of the data (border_points.h): contour vertices (on a hole) are
    *  attracted to the nearest of them, across the contour, instead of to the nearest data point.
    *  nullptr: contour vertices follow the data like the others. Not owned. */
  void setBorderData(const ClosestPointQuery* border) { border_ = border; }
  /** \brief Data points for the reverse attraction (DeformationParams::data_attraction). Not owned. */
  void setDataPoints(const std::vector<Vec3>* points)
  {
    data_points_ = points;
    assignment_revision_ = 0;
  }
  /** \brief Let tuner choose the threads of each step (when DeformationParams::threads is 0) and
    *  time the steps for it. Not owned; may be shared by the Deformers of one fit. */
  void setThreadTuner(ThreadTuner* tuner);
  /** \brief Keep the vertices' nearest data points (the targets' candidates, neighbor_cache.h) in
    *  `cache` instead of the Deformer: the Deformers of one fit's runs share them, so a run starts
    *  from the candidates the last one left. Not owned; nullptr: the Deformer's own. Entries are
    *  known by the index's address: a shared cache serves one index for its whole life. */
  void setNeighborCache(NeighborCache* cache) { shared_neighbors_ = cache; }
  /** \brief The data for the reverse attraction set with setDataPoints (or nullptr). */
  const std::vector<Vec3>* dataPoints() const { return data_points_; }

  /** \brief One explicit step. \throw NumericalError when a position becomes non-finite. */
  StepReport step();

  /** \brief Geometry of the last step's starting positions (indexed by vertex slot). */
  const SimplexGeometry& geometry() const { return geometry_; }
  /** \brief Per vertex slot, distance to the target found at the last step (-1: none). */
  const std::vector<double>& dataDistance() const { return data_distance_; }
  /** \brief Internal force of each vertex at the last step. */
  const std::vector<Vec3>& internalForce() const { return internal_; }
  /** \brief External force of each vertex at the last step. */
  const std::vector<Vec3>& externalForce() const { return external_; }

private:
  StepReport stepWith(int threads);
  void refreshTopologyCaches();
  void computeTargetCurvature();
  void computeReverseAttraction();
  void updateTargets(double radius);
  void updateBorderTargets(double radius);
  SimplexMesh& mesh_;
  SolverState state_;
  DeformationParams params_;
  const ClosestPointQuery* data_ = nullptr;
  const NormalLineQuery* normal_line_ = nullptr;
  const ClosestPointQuery* border_ = nullptr;
  bool has_contour_ = false;
  std::vector<Vec3> border_target_;
  std::vector<std::uint8_t> border_found_;
  const std::vector<Vec3>* data_points_ = nullptr;
  int threads_ = 1;       ///< threads of the current step
  int fixed_threads_ = 1; ///< threads from the parameters
  ThreadTuner* tuner_ = nullptr;
  /** The current step rebuilt a cache from scratch (all targets, the points' assignment): its
    *  time is not that of a typical step and is not given to the tuner. */
  bool rebuilt_ = false;
  // Caches of connectivity, valid while mesh_.revision() equals their stamp.
  std::uint64_t topology_revision_ = 0;
  int neighborhood_rings_ = 0;
  Neighborhoods neighborhoods_;
  std::vector<std::uint8_t> contour_slot_; ///< 255, or the slot i whose face (i, i+1) is a hole
  double reference_edge_ = 0.0;            ///< mean edge length when the topology last changed
  // Reverse attraction: nearest vertex of each data point (kInvalidIndex: none).
  std::uint64_t assignment_revision_ = 0;
  long assigned_step_ = -1;
  std::vector<std::uint32_t> assignment_;
  std::vector<std::uint32_t> live_;
  std::vector<Vec3> reverse_, reverse_tmp_;
  std::vector<std::uint32_t> reverse_count_;
  // Targets are re-queried only for vertices that moved by more than a small fraction of the
  // edge length since their last query (near convergence, few do), and answered from the
  // vertices' candidates where those prove the answer (neighbor_cache.h).
  std::uint64_t targets_revision_ = 0;
  double targets_radius_ = 0.0;
  int targets_k_ = 0;
  std::vector<Vec3> target_;
  std::vector<std::uint8_t> found_;
  std::vector<Vec3> queried_at_;
  std::vector<std::uint32_t> requery_;
  CachedQueryScratch scratch_;
  // The border's targets.
  std::vector<Vec3> requery_pos_, requery_target_;
  std::vector<std::uint8_t> requery_found_;
  NearestScratch border_scratch_;
  NeighborCache own_neighbors_;                ///< the candidates, unless setNeighborCache() gave some
  NeighborCache* shared_neighbors_ = nullptr;
  NeighborCache& neighbors() { return shared_neighbors_ != nullptr ? *shared_neighbors_ : own_neighbors_; }
  long steps_ = 0;
  SimplexGeometry geometry_;
  std::vector<double> target_h_;
  std::vector<Vec3> internal_, external_, next_;
  std::vector<double> data_distance_;
};

} // namespace pcl_simplex
