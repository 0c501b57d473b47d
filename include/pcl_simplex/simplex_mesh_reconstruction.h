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
 *
 * The output vertices are of the input's point type: each takes the fields of its nearest input
 * point (colour, intensity, label, ...), its own position and, for types with a normal, the
 * mesh's outward normal. The class follows PCL's template method: reconstruct() (the base's, behind
 * a guard for a missing input cloud) calls performReconstruction(), which runs the fit.
 *
 * Precompiled for PCL_SIMPLEX_POINT_TYPES; other point types need PCL_NO_PRECOMPILE defined before
 * including this header.
 */
#pragma once

#include <pcl_simplex/core/parts_model.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/simplex_mesh.h>

#include <pcl/surface/reconstruction.h>

#include <functional>
#include <memory>

/** Point types pcl::SimplexMeshReconstruction is precompiled for (a Boost.PP sequence, as PCL's
 *  PCL_XYZ_POINT_TYPES). */
#define PCL_SIMPLEX_POINT_TYPES                                                                            \
  (pcl::PointXYZ)(pcl::PointXYZI)(pcl::PointXYZRGB)(pcl::PointXYZRGBA)(pcl::PointNormal)(pcl::PointXYZRGBNormal)( \
      pcl::PointXYZINormal)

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
  /** \brief Progress callback (iteration, stage 1-4 as pcl_simplex::ProgressInfo::stage, mean
    *  vertex-to-data distance); return false to cancel. */
  using ProgressCallback = std::function<bool(int iteration, int stage, double residual)>;

  SimplexMeshReconstruction() { this->check_tree_ = false; }
  ~SimplexMeshReconstruction() override = default;

  /** \brief Reconstruct a triangle (or, with setOutputPolygons, a simplex-polygon) mesh whose
    *  vertex cloud has PointInT's fields. */
  void reconstruct(pcl::PolygonMesh& output) override;
  /** \brief Reconstruct into a cloud of the mesh's vertices and its polygons. */
  void reconstruct(pcl::PointCloud<PointInT>& points, std::vector<pcl::Vertices>& polygons) override;

  // Parameters: every setter writes the core's pcl_simplex::ReconstructionParams (see its
  // documentation, include/pcl_simplex/core/reconstruction.h, for ranges and the reasons of the
  // defaults); getParameters() / setParameters() read and write all of them at once.

  /** \brief What the fit starts from without an initial mesh: the envelope of the data (its genus;
    *  when the data encloses no volume a sheet, a plane patch or a sphere, see
    *  pcl_simplex::InitialShape), a sphere, or a plane patch. */
  inline void setInitialShape(pcl_simplex::InitialShape shape) { params_.approach.start = shape; }
  inline pcl_simplex::InitialShape getInitialShape() const { return params_.approach.start; }
  /** \brief Vertices of the initial geodesic sphere, rounded to 20 n^2 (default 500). */
  inline void setInitialVertices(int n) { params_.approach.initial_vertices = n; }
  inline int getInitialVertices() const { return params_.approach.initial_vertices; }
  /** \brief Upper bound on the simplex vertex count (default 0), 0 choosing it from the data
    *  (pcl_simplex::maxVerticesForData(): 20,000, up to 40,000 on clean samples of curved surfaces). */
  inline void setMaxVertices(int n) { params_.max_vertices = n; }
  inline int getMaxVertices() const { return params_.max_vertices; }
  /** \brief Iteration cap of each deformation run (default 200). */
  inline void setIterations(int n) { params_.dynamics.iterations = n; }
  inline int getIterations() const { return params_.dynamics.iterations; }
  /** \brief Internal-force gain alpha in (0, 1] (default 0.3). */
  inline void setAlpha(double a) { params_.dynamics.alpha = a; }
  inline double getAlpha() const { return params_.dynamics.alpha; }
  /** \brief External-force gain beta in [0, 1] (default 0.6). */
  inline void setBeta(double b) { params_.dynamics.beta = b; }
  inline double getBeta() const { return params_.dynamics.beta; }
  /** \brief Damping in [0.1, 1] (default 0.65). */
  inline void setDamping(double g) { params_.dynamics.damping = g; }
  inline double getDamping() const { return params_.dynamics.damping; }
  /** \brief Rigidity (rings of mean-curvature averaging) of the approach (default 4). */
  inline void setRigidity(int r) { params_.approach.rigidity = r; }
  inline int getRigidity() const { return params_.approach.rigidity; }
  /** \brief Rigidity of the last level (default 1). */
  inline void setMinRigidity(int r) { params_.levels.min_rigidity = r; }
  inline int getMinRigidity() const { return params_.levels.min_rigidity; }
  /** \brief Final attraction distance D as a fraction of the bounding-box diagonal (default 0.05). */
  inline void setDistance(double d) { params_.levels.distance = d; }
  inline double getDistance() const { return params_.levels.distance; }
  /** \brief Attraction distance of the approach as a fraction of the diagonal (default 0.5). */
  inline void setInitialDistance(double d) { params_.approach.distance = d; }
  inline double getInitialDistance() const { return params_.approach.distance; }
  /** \brief Convergence threshold on mean displacement / mean edge length (default 0.002). */
  inline void setConvergence(double c) { params_.dynamics.convergence = c; }
  inline double getConvergence() const { return params_.dynamics.convergence; }
  /** \brief Weight of the data-to-mesh attraction, 0 = the paper's vertex-to-data force only (default 1). */
  inline void setDataAttraction(double w) { params_.dynamics.data_attraction = w; }
  inline double getDataAttraction() const { return params_.dynamics.data_attraction; }
  /** \brief Attract each vertex to the mean of its k nearest data points; 1 = the closest point, as
    *  in the paper; 0 = chosen from the data's noise ratio (pcl_simplex/core/noise.h) (default 0). */
  inline void setNeighbors(int k) { params_.data.neighbors = k; }
  inline int getNeighbors() const { return params_.data.neighbors; }
  /** \brief k used by the last reconstruction. */
  inline int getUsedNeighbors() const { return result_.neighbors; }
  /** \brief Noise ratio estimated by the last reconstruction (when setNeighbors(0); else 0). */
  inline double getNoiseRatio() const { return result_.noise_ratio; }
  /** \brief Ignore isolated points: those whose 8th nearest neighbour is farther than factor x the
    *  median 8th-neighbour distance (pcl_simplex/core/outliers.h); 0 keeps every point (default 3).
    *  Not applied with setClosestPointQuery or setSearchMethod (the index covers every point). */
  inline void setOutlierFactor(double factor) { params_.data.outlier_factor = factor; }
  inline double getOutlierFactor() const { return params_.data.outlier_factor; }
  /** \brief Points ignored as isolated by the last reconstruction. */
  inline std::size_t getRemovedOutliers() const { return result_.removed_outliers; }
  /** \brief Metric-parameter adaptation gain (paper §4.1, 0.03-0.25), 0 = off (default 0.06). */
  inline void setAdaptationGain(double g) { params_.adaptation.gamma = g; }
  inline double getAdaptationGain() const { return params_.adaptation.gamma; }
  /** \brief Iterations between two metric adaptations (default 10). */
  inline void setAdaptEvery(int p) { params_.adaptation.every = p; }
  inline int getAdaptEvery() const { return params_.adaptation.every; }
  /** \brief Refinement threshold as a fraction of the initial mean face area (paper §4.2), 0 = off (default 0.01). */
  inline void setRefine(double t) { params_.refinement.threshold = t; }
  inline double getRefine() const { return params_.refinement.threshold; }
  /** \brief Stop refining below the budget once the faces' RMS residual is within F x the noise a
    *  target keeps (RefinementParams::noise_stop; 0 = refine to the budget). */
  inline void setRefineNoiseStop(double f) { params_.refinement.noise_stop = f; }
  inline double getRefineNoiseStop() const { return params_.refinement.noise_stop; }
  /** \brief The data's noise deviation estimated by the last reconstruction (absolute units). */
  inline double getNoiseDeviation() const { return result_.noise_sigma; }
  /** \brief Open the surface where the data is missing: zones of faces with no data point within
    *  k x the median point spacing become holes whose contours fit the border of the data (end
    *  contours); 0 = closed surface (default 3). */
  inline void setOpenMissing(double k) { params_.cleanup.open_missing = k; }
  inline double getOpenMissing() const { return params_.cleanup.open_missing; }
  /** \brief Passes of self-intersection removal after the fit (pcl_simplex/core/untangle.h), 0 = off (default 24). */
  inline void setUntanglePasses(int n) { params_.cleanup.untangle_passes = n; }
  inline int getUntanglePasses() const { return params_.cleanup.untangle_passes; }
  /** \brief OpenMP threads of the fit, 0 = OpenMP's default (default 0). */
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
  /** \brief Build the model from parts (Delingette 1994, §4.4; core/parts_model.h): each part, a list
    *  of indices into the input cloud, is fitted on its own, the parts are connected where they face
    *  each other and the joined mesh is refitted to all the (indexed) input points. The parameters
    *  set on this object drive every fit; the parts start from spheres, an initial mesh, a search
    *  method or a closest-point query is not used (each fit indexes its points with FLANN). Indices
    *  of non-finite points are skipped; an index outside the cloud fails the reconstruction. */
  inline void setParts(std::vector<pcl::Indices> parts) { parts_ = std::move(parts); }
  inline const std::vector<pcl::Indices>& getParts() const { return parts_; }
  /** \brief Back to one fit of the whole cloud. */
  inline void clearParts() { parts_.clear(); }
  /** \brief With parts: the fitted parts before joining, their fits and the junctions of the last
    *  reconstruction (its whole fit, the model, is getResult()). */
  inline const pcl_simplex::PartsResult& getPartsResult() const { return parts_result_; }
  /** \brief Use this closest-point query instead of a search tree, e.g. the O(1) projection of an
    *  organized range image (pcl_simplex::io::makeCylindricalClosestPoint / makePinholeClosestPoint).
    *  It must index the same finite input points; nullptr restores the default. */
  inline void setClosestPointQuery(std::shared_ptr<const pcl_simplex::ClosestPointQuery> query) { query_ = std::move(query); }
  /** \brief The input is one range image of a pinhole camera at its sensor_origin_ (e.g. an organized
    *  cloud makePinholeClosestPoint() fits): when it encloses no volume the fit starts from the sheet
    *  over the camera's directions and moves along its rays, so the result cannot cross itself
    *  (ReconstructionInputs::pinhole_view). Default false. */
  inline void setPinholeView(bool pinhole) { pinhole_view_ = pinhole; }
  inline bool getPinholeView() const { return pinhole_view_; }
  /** \brief Called after every iteration; returning false cancels (the current mesh is output). */
  inline void setProgressCallback(ProgressCallback cb)
  {
    progress_info_ = nullptr;
    progress_ = std::move(cb);
  }
  /** \brief Same, with everything the core reports: stage, level, vertices, residual, elapsed
    *  seconds and the estimate of the seconds left (pcl_simplex::ProgressInfo), and before the
    *  iterations the start-up steps (stage 0, ProgressInfo::task). Replaces a callback set by
    *  setProgressCallback() and the other way round. */
  inline void setProgressInfoCallback(pcl_simplex::ProgressCallback cb)
  {
    progress_ = nullptr;
    progress_info_ = std::move(cb);
  }

  /** \brief The simplex mesh of the last successful reconstruction. */
  inline const pcl_simplex::SimplexMesh& getSimplexMesh() const { return result_.mesh; }
  /** \brief Iterations, levels and final distances of the last reconstruction. */
  inline const pcl_simplex::ReconstructionResult& getResult() const { return result_; }

protected:
  using SurfaceReconstruction<PointInT>::input_;
  using SurfaceReconstruction<PointInT>::indices_;
  using SurfaceReconstruction<PointInT>::tree_;

  std::string getClassName() const override { return "SimplexMeshReconstruction"; }
  /** \brief Fits the mesh to the finite points among indices_; on failure prints PCL_ERROR and
    *  returns false. */
  bool fit();
  /** \brief fit() with parts: the finite points, inputs with the progress set. */
  bool fitParts(const std::vector<pcl_simplex::Vec3>& points, pcl_simplex::ReconstructionInputs inputs);
  /** \brief The fit (called by the base's reconstruct() between initCompute and deinitCompute);
    *  an empty output when it fails. */
  void performReconstruction(pcl::PolygonMesh& output) override;
  void performReconstruction(pcl::PointCloud<PointInT>& points, std::vector<pcl::Vertices>& polygons) override;
  /** \brief The output mesh's vertices as PointInT: positions from the mesh, the other fields from
    *  the nearest input point, normals (for types that have them) from the mesh's faces. */
  void outputVertices(const pcl::PolygonMesh& mesh, pcl::PointCloud<PointInT>& vertices) const;

private:
  pcl_simplex::ReconstructionParams params_;
  bool output_polygons_ = false;
  std::shared_ptr<pcl_simplex::SimplexMesh> initial_;
  std::shared_ptr<const pcl_simplex::ClosestPointQuery> query_;
  bool pinhole_view_ = false;
  ProgressCallback progress_;
  pcl_simplex::ProgressCallback progress_info_;
  pcl_simplex::ReconstructionResult result_;
  std::vector<pcl::Indices> parts_;
  pcl_simplex::PartsResult parts_result_;
  /** Finite input points the last fit used (indices into input_). */
  pcl::IndicesPtr finite_;
};

} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_simplex/impl/simplex_mesh_reconstruction.hpp>
#endif
