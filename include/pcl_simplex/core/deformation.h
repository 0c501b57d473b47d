/**
 * \file deformation.h
 * \brief Delingette's damped Newtonian deformation of a simplex mesh (explicit scheme).
 *
 *   P(t+1) = P(t) + (1 - gamma) (P(t) - P(t-1)) + alpha_i F_int + beta_i F_ext
 *
 *   F_int = sum_j (eps~_j - eps_j) P_j + (L(r, d, phi*) - L(r, d, phi)) n      (tangential + normal)
 *   F_ext = G(|PM| / D) ((PM . n) n),  M the closest data point,  G = 1 on [0,1], exp(-8 (x-1)^2) above
 *
 * phi* follows the shape constraint: normal discontinuity (phi* = phi, no normal force), normal
 * continuity (phi* = 0), mean-curvature continuity with rigidity s (H* = mean of H over rings 1..s,
 * sin phi* = r H*, kept on phi's cap branch), shape memory (phi* = phi0 of a reference shape).
 * The normal force is (L(r, min(d, 0.95 r), phi*) - h) n: equal to Delingette's L(phi*) - L(phi)
 * whenever the foot lies inside the circumcircle, and bounded when it does not (the reference angle
 * then stays on the small-cap branch). The displacement of a step is bounded by max_step times the
 * vertex's mean edge length (and twice the mesh's reference edge length), so no
 * parameter choice explodes the mesh; a non-finite position stops with NumericalError.
 *
 * Connectivity (SimplexMesh), derived geometry (SimplexGeometry) and solver state
 * (DeformationState) are separate; the Deformer owns only scratch buffers.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/neighborhoods.h>
#include <pcl_simplex/core/simplex_mesh.h>

#include <array>
#include <vector>

namespace pcl_simplex {

/** \brief Choice of the reference simplex angle phi* (Delingette 1994, §3.2). */
enum class ShapeConstraint
{
  NormalDiscontinuity,     ///< phi* = phi: the surface bends freely (tangential force only)
  NormalContinuity,        ///< phi* = 0: membrane-like flattening
  MeanCurvatureContinuity, ///< H* = mean H over the rigidity neighbourhood
  ShapeMemory              ///< phi* = reference phi (DeformationState::reference_phi)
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
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief Stiffness function G: 1 on [0, 1], exp(-8 (x - 1)^2) above. */
double stiffness(double x);

/** \brief Solver state: previous positions, per-vertex gains and reference shape, by vertex slot. */
struct DeformationState
{
  std::vector<Vec3> previous;                       ///< P(t-1)
  std::vector<double> alpha_weight;                 ///< multiplies alpha (0 freezes), default 1
  std::vector<double> beta_weight;                  ///< multiplies beta, default 1
  std::vector<std::array<double, 3>> reference_eps; ///< eps~, default 1/3 (contour vertices: 1/2, 1/2, 0)
  std::vector<double> reference_phi;                ///< phi0 for ShapeMemory, default 0
  /** \brief Reset for mesh: previous = current positions (zero velocity), default gains and metrics. */
  void reset(const SimplexMesh& mesh);
  /** \brief After a topology change: resize to the mesh's capacity and give the listed (new or
    *  moved) vertices the defaults of reset(); every vertex loses its velocity (previous = current).
    *  Adapted reference metrics of the other vertices are kept. */
  void refresh(const SimplexMesh& mesh, const std::vector<VertexId>& changed);
  /** \brief Set reference_phi from the current shape of mesh (for ShapeMemory). */
  void captureReferenceShape(const SimplexMesh& mesh);
};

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
};

/** \brief Runs deformation steps on a mesh; keeps scratch buffers between steps (no per-step allocation). */
class Deformer
{
public:
  /** \brief mesh and state must outlive the Deformer; state is reset if its size does not match. */
  Deformer(SimplexMesh& mesh, DeformationState& state);

  /** \brief Set parameters (validated) and recompute the rigidity neighbourhoods when needed. */
  void setParams(const DeformationParams& params);
  const DeformationParams& params() const { return params_; }
  /** \brief Data to attract to (nullptr: no external force). Not owned. */
  void setData(const ClosestPointQuery* data)
  {
    data_ = data;
    closest_valid_ = false;
  }
  /** \brief Data points for the reverse attraction (DeformationParams::data_attraction). Not owned. */
  void setDataPoints(const std::vector<Vec3>* points) { data_points_ = points; assigned_step_ = -1; }
  /** \brief Call after a topology change of the mesh (refreshes neighbourhoods and buffers; the
    *  state is reset when its size does not match; use DeformationState::refresh first otherwise). */
  void meshChanged();
  /** \brief The data for the reverse attraction set with setDataPoints (or nullptr). */
  const std::vector<Vec3>* dataPoints() const { return data_points_; }

  /** \brief One explicit step. \throw NumericalError when a position becomes non-finite. */
  StepReport step();

  /** \brief Geometry of the last step's starting positions. */
  const SimplexGeometry& geometry() const { return geometry_; }
  /** \brief Per-vertex distance to the closest data point found at the last step (-1: none). */
  const std::vector<double>& dataDistance() const { return data_distance_; }
  /** \brief Internal force of each vertex at the last step. */
  const std::vector<Vec3>& internalForce() const { return internal_; }
  /** \brief External force of each vertex at the last step. */
  const std::vector<Vec3>& externalForce() const { return external_; }

private:
  void computeTargetCurvature();
  void computeReverseAttraction();
  void updateClosestPoints(double radius);
  SimplexMesh& mesh_;
  DeformationState& state_;
  DeformationParams params_;
  const ClosestPointQuery* data_ = nullptr;
  const std::vector<Vec3>* data_points_ = nullptr;
  std::vector<std::uint32_t> assignment_; ///< nearest vertex of each data point (kInvalidIndex: none)
  std::vector<std::uint32_t> live_;       ///< live vertex slots (R-tree entries of the assignment)
  std::vector<Vec3> reverse_;              ///< mean offset of each vertex's data points
  std::vector<std::uint32_t> reverse_count_;
  std::vector<Vec3> reverse_tmp_;
  std::vector<Vec3> target_;               ///< closest data point of each vertex
  std::vector<std::uint8_t> found_;
  // Closest points are re-queried only for vertices that moved by more than a small fraction of
  // the edge length since their last query (near convergence, few do).
  bool closest_valid_ = false;
  double closest_radius_ = 0.0;
  std::vector<Vec3> queried_at_;           ///< position of each vertex at its last query
  std::vector<std::uint32_t> requery_;     ///< vertices to query at this step
  std::vector<Vec3> requery_pos_, requery_target_;
  std::vector<std::uint8_t> requery_found_;
  long steps_ = 0;
  long assigned_step_ = -1;
  Neighborhoods neighborhoods_;
  SimplexGeometry geometry_;
  std::vector<double> target_h_;
  std::vector<Vec3> internal_, external_, next_;
  std::vector<double> data_distance_;
  std::vector<std::uint8_t> contour_slot_; ///< 255, or the slot i whose face (i, i+1) is a hole
  double reference_edge_ = 0.0;            ///< mean edge length when the mesh was last set
};

} // namespace pcl_simplex
