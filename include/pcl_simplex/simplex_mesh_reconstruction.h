/**
 * \file simplex_mesh_reconstruction.h
 * \brief pcl::SimplexMeshReconstruction: surface reconstruction by a deformable 2-simplex mesh
 *        (Delingette 1994), on the pcl::SurfaceReconstruction API.
 *
 * \code
 * pcl::SimplexMeshReconstruction<pcl::PointXYZ> simplex;
 * simplex.setInputCloud (cloud);        // no normals needed
 * simplex.setMaxVertices (20000);
 * pcl::PolygonMesh mesh;
 * simplex.reconstruct (mesh);           // closed, consistently oriented triangle mesh
 * \endcode
 *
 * Errors never throw into user code: bad input or parameters print PCL_ERROR and leave an empty
 * output. Non-finite points are skipped; indices set with setIndices are respected. The search
 * method set with setSearchMethod is used; otherwise a pcl::search::KdTree (KdTreeFLANN), even on
 * organized clouds.
 */
#pragma once

#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/simplex_mesh.h>

#include <pcl/surface/reconstruction.h>

#include <functional>
#include <memory>

namespace pcl {

/** \brief Deformable simplex-mesh surface reconstruction.
  * \ingroup surface */
template <typename PointInT>
class SimplexMeshReconstruction : public SurfaceReconstruction<PointInT>
{
public:
  using Ptr = shared_ptr<SimplexMeshReconstruction<PointInT>>;
  using ConstPtr = shared_ptr<const SimplexMeshReconstruction<PointInT>>;
  using SurfaceReconstruction<PointInT>::reconstruct;
  using KdTree = pcl::search::Search<PointInT>;
  using KdTreePtr = typename KdTree::Ptr;
  /** \brief Progress callback (iteration, stage 1 or 2, mean vertex-to-data distance); return false to cancel. */
  using ProgressCallback = std::function<bool(int iteration, int stage, double residual)>;

  SimplexMeshReconstruction() { this->check_tree_ = false; }
  ~SimplexMeshReconstruction() override = default;

  /** \brief Reconstruct a triangle (or, with setOutputPolygons, a simplex-polygon) mesh. */
  void reconstruct(pcl::PolygonMesh& output) override;
  /** \brief Reconstruct into a cloud of the mesh's vertices and its polygons. */
  void reconstruct(pcl::PointCloud<PointInT>& points, std::vector<pcl::Vertices>& polygons) override;

  /** \brief Vertices of the initial geodesic sphere (default 980 = 20 * 7^2). */
  inline void setInitialVertices(int n) { params_.initial_vertices = n; }
  inline int getInitialVertices() const { return params_.initial_vertices; }
  /** \brief Upper bound on the output vertex count (default 20000). */
  inline void setMaxVertices(int n) { params_.max_vertices = n; }
  inline int getMaxVertices() const { return params_.max_vertices; }
  /** \brief Iteration cap of each stage run (default 200). */
  inline void setIterations(int n) { params_.iterations = n; }
  inline int getIterations() const { return params_.iterations; }
  /** \brief Internal-force gain alpha in (0, 1] (default 0.3). */
  inline void setAlpha(double a) { params_.alpha = a; }
  inline double getAlpha() const { return params_.alpha; }
  /** \brief External-force gain beta in [0, 1] (default 0.6). */
  inline void setBeta(double b) { params_.beta = b; }
  inline double getBeta() const { return params_.beta; }
  /** \brief Damping gamma in [0.1, 1] (default 0.65). */
  inline void setDamping(double g) { params_.damping = g; }
  inline double getDamping() const { return params_.damping; }
  /** \brief Rigidity (rings of mean-curvature averaging) of the first stage (default 4). */
  inline void setRigidity(int r) { params_.rigidity = r; }
  inline int getRigidity() const { return params_.rigidity; }
  /** \brief Rigidity of the last level (default 1). */
  inline void setMinRigidity(int r) { params_.min_rigidity = r; }
  inline int getMinRigidity() const { return params_.min_rigidity; }
  /** \brief Final attraction distance D as a fraction of the bounding-box diagonal (default 0.05). */
  inline void setDistance(double d) { params_.distance = d; }
  inline double getDistance() const { return params_.distance; }
  /** \brief First-stage attraction distance as a fraction of the diagonal (default 0.5). */
  inline void setInitialDistance(double d) { params_.initial_distance = d; }
  inline double getInitialDistance() const { return params_.initial_distance; }
  /** \brief Convergence threshold on mean displacement / mean edge length (default 2e-3). */
  inline void setConvergence(double c) { params_.convergence = c; }
  inline double getConvergence() const { return params_.convergence; }
  /** \brief Weight of the data-to-mesh attraction, 0 = the paper's vertex-to-data force only (default 1). */
  inline void setDataAttraction(double w) { params_.data_attraction = w; }
  inline double getDataAttraction() const { return params_.data_attraction; }
  /** \brief Attract each vertex to the mean of its k nearest data points; 1 = the closest point,
    *  as in the paper; 0 (default) = chosen from the data's noise ratio (pcl_simplex/core/noise.h:
    *  4 on clean scans, up to 32 on noisy ones). Only with the default search (no setSearchMethod).
    *  A larger k averages more noise but biases the fit: the mean of k points lies inside a curved
    *  surface, and on thin parts it mixes both sides (clean bunny, 10,000 vertices: Chamfer-L1
    *  3.55e-4 with 4, 3.88e-4 with 8, 5.8e-4 with 16). */
  inline void setNeighbors(int k) { neighbors_ = k; }
  inline int getNeighbors() const { return neighbors_; }
  /** \brief k used by the last reconstruction (0 when the user's search or query was used). */
  inline int getUsedNeighbors() const { return used_neighbors_; }
  /** \brief Noise ratio estimated by the last reconstruction (only when setNeighbors(0); else 0). */
  inline double getNoiseRatio() const { return noise_ratio_; }
  /** \brief Ignore isolated points: those whose 8th nearest neighbour is farther than factor x the
    *  median 8th-neighbour distance (pcl_simplex/core/outliers.h); 0 keeps every point (default 3).
    *  Not applied with setClosestPointQuery (the query indexes every finite point). */
  inline void setOutlierFactor(double factor) { outlier_factor_ = factor; }
  /** \brief k of the isolated-point test (its k-th nearest neighbour). */
  static constexpr int kOutlierNeighbors = 8;
  inline double getOutlierFactor() const { return outlier_factor_; }
  /** \brief Points ignored as isolated by the last reconstruction. */
  inline std::size_t getRemovedOutliers() const { return removed_outliers_; }
  /** \brief Metric-parameter adaptation gain gamma (paper §4.1, 0.03-0.25), 0 = off (default 0.06). */
  inline void setGamma(double g) { params_.gamma = g; }
  inline double getGamma() const { return params_.gamma; }
  /** \brief Iterations between two metric adaptations (default 10). */
  inline void setAdaptEvery(int p) { params_.adapt_every = p; }
  inline int getAdaptEvery() const { return params_.adapt_every; }
  /** \brief Refinement threshold as a fraction of the initial mean face area (paper §4.2), 0 = off (default 0.01). */
  inline void setRefine(double t) { params_.refine = t; }
  inline double getRefine() const { return params_.refine; }
  /** \brief Leave out the faces with no data point within k x the median point spacing, opening the
    *  surface where the data is missing (paper's end contours); 0 = closed surface (default 3). */
  inline void setOpenMissing(double k) { params_.open_missing = k; }
  inline double getOpenMissing() const { return params_.open_missing; }
  /** \brief Passes of self-intersection removal after the fit (pcl_simplex/core/untangle.h), 0 = off (default 24). */
  inline void setUntanglePasses(int n) { params_.untangle_passes = n; }
  inline int getUntanglePasses() const { return params_.untangle_passes; }
  /** \brief OpenMP threads, 0 = default (default 0). */
  inline void setNumberOfThreads(int n) { params_.threads = n; }
  inline int getNumberOfThreads() const { return params_.threads; }
  /** \brief All parameters at once (the core struct). */
  inline void setParameters(const pcl_simplex::ReconstructionParams& p) { params_ = p; }
  inline const pcl_simplex::ReconstructionParams& getParameters() const { return params_; }
  /** \brief Output the simplex faces as polygons instead of triangles (default false). */
  inline void setOutputPolygons(bool polygons) { output_polygons_ = polygons; }
  inline bool getOutputPolygons() const { return output_polygons_; }
  /** \brief Start from a closed triangle mesh (converted to its dual) instead of a sphere.
    * \return false (with PCL_ERROR) when the mesh is not closed, manifold and consistently oriented. */
  bool setInitialMesh(const pcl::PolygonMesh& mesh);
  /** \brief Start from a simplex mesh. */
  inline void setInitialMesh(const pcl_simplex::SimplexMesh& mesh) { initial_ = std::make_shared<pcl_simplex::SimplexMesh>(mesh); }
  /** \brief Back to the default enclosing sphere. */
  inline void clearInitialMesh() { initial_.reset(); }
  /** \brief Use this closest-point query instead of a search tree, e.g. the O(1) projection of an
    *  organized range image (pcl_simplex::io::makeCylindricalClosestPoint / makePinholeClosestPoint).
    *  It must index the same finite input points; nullptr restores the default. */
  inline void setClosestPointQuery(std::shared_ptr<const pcl_simplex::ClosestPointQuery> query) { query_ = std::move(query); }
  /** \brief Called after every iteration; returning false cancels (the current mesh is output). */
  inline void setProgressCallback(ProgressCallback cb) { progress_ = std::move(cb); }

  /** \brief The simplex mesh of the last successful reconstruction. */
  inline const pcl_simplex::SimplexMesh& getSimplexMesh() const { return result_.mesh; }
  /** \brief Iterations, levels and final distances of the last reconstruction. */
  inline const pcl_simplex::ReconstructionResult& getResult() const { return result_; }
  /** \brief Faces left out of the output (no data near them), or nullptr when the surface is closed. */
  inline const std::vector<std::uint8_t>* omittedFaces() const
  {
    return result_.omitted_faces.empty() ? nullptr : &result_.omitted_faces;
  }

protected:
  using SurfaceReconstruction<PointInT>::input_;
  using SurfaceReconstruction<PointInT>::indices_;
  using SurfaceReconstruction<PointInT>::tree_;

  std::string getClassName() const override { return "SimplexMeshReconstruction"; }
  /** \brief Fits the mesh; on failure prints PCL_ERROR and returns false. */
  bool fit();
  /** \brief Input guards, initCompute, fit, deinitCompute. */
  bool guardedFit();
  void performReconstruction(pcl::PolygonMesh& output) override;
  void performReconstruction(pcl::PointCloud<PointInT>& points, std::vector<pcl::Vertices>& polygons) override;

private:
  pcl_simplex::ReconstructionParams params_;
  bool output_polygons_ = false;
  int neighbors_ = 0;
  int used_neighbors_ = 0;
  double noise_ratio_ = 0.0;
  double outlier_factor_ = 3.0;
  std::size_t removed_outliers_ = 0;
  std::shared_ptr<pcl_simplex::SimplexMesh> initial_;
  std::shared_ptr<const pcl_simplex::ClosestPointQuery> query_;
  ProgressCallback progress_;
  pcl_simplex::ReconstructionResult result_;
};

} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_simplex/impl/simplex_mesh_reconstruction.hpp>
#endif
