/**
 * \file reconstruction.h
 * \brief The whole fit, as the stages of Delingette (1994, §5), PCL-free.
 *
 * reconstructSurface() runs, in order:
 *  0. **data preparation**: isolated points are set aside (outliers.h), the noise ratio chooses
 *     how many nearest points the external force averages (noise.h), the points are indexed;
 *  1. **approach** (stage 1): the initial mesh (the envelope of the data, which has its genus, or a
 *     sphere, or the given mesh) deforms rigidly toward the data with a large attraction
 *     distance D, for a smooth, stable approach;
 *  2. **uniform levels** (stage 2): the mesh is refined 1-to-4 while four times its vertices stay
 *     within half the vertex budget; at every level the rigidity falls toward its minimum and D
 *     toward its final value, and the metric parameters adapt to the curvature (§4.1);
 *  3. **adaptation and refinement** (§4.2): faces whose criterion exceeds a threshold are split,
 *     the mesh deforms again, until no face exceeds it or the budget is reached;
 *  4. **coarsening at the budget**: flat, well-fitted faces are merged to free vertices for the
 *     faces that still fit badly, in cycles that stop when they no longer pay;
 *  5. **clean-up**: self-intersections are smoothed away (untangle.h), zones of faces with no data
 *     near them are opened by topology operators and the contours of the holes deform to the border
 *     of the data (end contours, §4.3: end_contours.h, border_points.h).
 * Each stage has its own parameter struct below. A deformation run ends when the mean displacement
 * stays below convergence x mean edge length, when the mean vertex-to-data distance has changed by
 * less than 0.2 % over 10 iterations (not before 8 adaptation cycles while metrics adapt), or at
 * the iteration cap.
 */
#pragma once

#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/envelope.h>
#include <pcl_simplex/core/plane_start.h>
#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/triangulation.h>
#include <pcl_simplex/core/untangle.h>

#include <functional>
#include <memory>
#include <vector>

namespace pcl_simplex {

/** \brief Stage 0: what is done to the points before the fit. */
struct DataParams
{
  /** \brief Isolated points (8th nearest neighbour farther than outlier_factor x the median
    *  8th-neighbour distance, outliers.h) are ignored; 0 keeps every point, else > 1. Not applied
    *  when a fixed closest-point query is given (it indexes every point). */
  double outlier_factor = 3.0;
  /** \brief k of the external force's target (the mean of the k nearest points), 1 to 64; 1 is the
    *  paper's closest point; 0 chooses it from the data's noise ratio (noise.h: 1 on one clean
    *  sample, 4 on clean scans, up to 32 on noisy ones). A larger k averages more noise but biases the fit: the mean of k
    *  points lies inside a curved surface, and on thin parts it mixes both sides. */
  int neighbors = 0;
};

/** \brief The law of motion shared by every stage (deformation.h). */
struct DynamicsParams
{
  /** \brief Internal-force gain, (0, 1]. */
  double alpha = 0.3;
  /** \brief External-force gain, [0, 1]. */
  double beta = 0.6;
  /** \brief Damping gamma, [0.1, 1]. */
  double damping = 0.65;
  /** \brief Shape constraint of the internal force. */
  ShapeConstraint constraint = ShapeConstraint::MeanCurvatureContinuity;
  /** \brief Iteration cap of each deformation run, >= 1. */
  int iterations = 200;
  /** \brief A run has converged when mean displacement < convergence x mean edge length, (0, 1]. */
  double convergence = 2e-3;
  /** \brief Weight of the reverse (data-to-mesh) attraction, [0, 10]; 0 = the paper's force alone. */
  double data_attraction = 1.0;
  /** \brief The data-to-mesh pull acts only on levels whose mean edge length is at most this
    *  multiple of the data's median point spacing; coarser levels use the paper's vertex-to-data
    *  force alone (the last level always pulls). Pulled toward data in a gap narrower than its
    *  faces, a coarse mesh is pushed in from several sides and crosses itself, and every finer
    *  level inherits the crossing. 0 = the pull acts on every level. */
  double attraction_max_edge = 5.0;
};

/** \brief What the fit starts from when no initial mesh is given. */
enum class InitialShape
{
  Envelope, ///< the envelope of the data (envelope.h), with its genus; when the data encloses no
            ///< volume, the sheet of a single view (ReconstructionInputs::pinhole_view, occludedShare()),
            ///< a plane patch for a height field over the principal plane, else (an open scan of a
            ///< closed object, layeredShare()) a sphere
  Sphere,   ///< a geodesic sphere enclosing the data (genus 0)
  Plane,    ///< a plane patch over the data (plane_start.h, planeOverPoints), open
  Sheet     ///< an open sheet draped over the data as the viewpoint sees it (sheetOverPoints), its
            ///< spans over gaps and depth steps opened before the fit
};

/** \brief Stage 1: the rigid approach from the initial mesh. */
struct ApproachParams
{
  /** \brief The initial mesh when none is given. */
  InitialShape start = InitialShape::Envelope;
  /** \brief How the envelope is built (its vertex count is capped at max_vertices / 2). */
  EnvelopeParams envelope;
  /** \brief Vertices of the initial geodesic sphere (rounded to 20 n^2), 20 to max_vertices. */
  int initial_vertices = 500;
  /** \brief Rigidity (rings of the mean-curvature neighbourhood) of the approach, 1 to 64. */
  int rigidity = 4;
  /** \brief Attraction distance D of the approach, as a fraction of the bounding-box diagonal,
    *  (0, 10], >= LevelParams::distance. */
  double distance = 0.5;
};

/** \brief Stage 2: the uniform levels. */
struct LevelParams
{
  /** \brief Rigidity of the last level, 1 to ApproachParams::rigidity. */
  int min_rigidity = 1;
  /** \brief Final attraction distance D, as a fraction of the bounding-box diagonal, (0, 1]. */
  double distance = 0.05;
};

/** \brief Metric-parameter adaptation (§4.1), in stage 2 and after. */
struct AdaptationParams
{
  /** \brief Adaptation gain gamma (paper: 0.03-0.25), [0, 0.5]; 0 turns adaptation off. */
  double gamma = 0.06;
  /** \brief Iterations between two adaptations, >= 1 (paper: 10). */
  int every = 10;
};

/** \brief sqrt 2, RefinementParams::noise_stop's default. */
inline constexpr double kSqrt2 = 1.4142135623730951;

/** \brief Stage 3: adaptive refinement (§4.2). */
struct RefinementParams
{
  /** \brief Threshold as a fraction of the initial mean face area, [0, 10]; faces whose criterion
    *  (area x curvature, distance and elongation terms, adaptation.h) exceeds it are split after
    *  the last uniform level. 0 turns refinement off (the whole budget then goes to uniform levels). */
  double threshold = 0.01;
  /** \brief Largest number of refinement passes, coarsening cycles included, [0, 1000]. */
  int passes = 20;
  /** \brief Iterations of deformation after each pass, >= 1 (half of them after a coarsening cycle). */
  int iterations = 30;
  /** \brief Refinement stops adding vertices before the budget once the faces' RMS residual
    *  (face_residual.h) is at most noise_stop x the noise a target keeps, sigma / sqrt(k) (sigma:
    *  NoiseEstimate of the data, k: the force's neighbours), [0, 100]; 0 refines to the budget. The
    *  vertices it has then are the budget of the coarsening cycles. The residual is the fit's error
    *  and the target's noise added in quadrature, so at the default sqrt 2 the fit's error has come
    *  down to the targets' own noise: smaller faces would follow the noise. A clean sample of a
    *  smooth surface (sigma about 0) is refined to the budget. */
  double noise_stop = kSqrt2;
};

/** \brief Stage 4: coarsening cycles at the vertex budget. */
struct CoarseningParams
{
  /** \brief Edges between two faces whose criteria sum below threshold x the refinement threshold
    *  (flat, well fitted) are removed (coarsen() of adaptation.h), [0, 100]; 0 = off. */
  double threshold = 2.0;
  /** \brief Largest number of cycles, [0, 1000]. Each costs a refinement pass. */
  int cycles = 12;
  /** \brief A cycle never takes the mesh below this fraction of the vertex budget, (0, 1]: the
    *  rest of the budget is what the next refinement pass may redistribute. */
  double floor = 0.8;
  /** \brief Cycles go on while each lowers the total refinement criterion by at least this
    *  fraction, [0, 1): below it, a cycle moves vertices without improving the fit. */
  double min_gain = 0.02;
};

/** \brief Stage 5: clean-up. */
struct CleanupParams
{
  /** \brief Passes of untangle() after the fit, [0, 100]; 0 = off. */
  int untangle_passes = 24;
  /** \brief Open the mesh where the data is missing: zones of faces with no data point within
    *  open_missing x the median point spacing of their face point (missing_data.h) become holes
    *  (end_contours.h), [0, 1000]; 0 keeps the surface closed. */
  double open_missing = 3.0;
  /** \brief Iterations of deformation after the holes are opened, in which their contours move to
    *  the border of the data (border_points.h), [0, 100000]; 0 leaves them where the faces were. */
  int contour_iterations = 40;
  /** \brief Connected regions of fewer faces stay closed (sampling voids), >= 1 ... */
  int min_region = 3;
  /** \brief ... unless a face point is void_ratio times farther from the data (a hole, not a
    *  void), >= 1: in a Poisson sample of median spacing s, a given spot has no point within k s
    *  with chance 2^(-k^2), so 5 spacings (5/3 of the default open_missing) is a hole with
    *  certainty (2^-25) while 3 spacings happen once per 512 spots. */
  double void_ratio = 5.0 / 3.0;
};

/** \brief The vertex budget of a fit on data that gives the mean of several points (noisy data, or
  * k given by the caller) or a flat sample: enough for a scanned object's detail at the scanners'
  * noise, and what the fit's time was measured against (README). */
inline constexpr int kBaseVertices = 20000;
/** \brief The noise ratio at and above which a clean sample of kCurvedSamplePoints points (attraction
  * to the closest point) gets twice kBaseVertices: half that of a clean sample of a smooth surface
  * (noise.h). */
inline constexpr double kCurvedSampleRatio = 0.05;
/** \brief The sample size kCurvedSampleRatio refers to. A clean sample's ratio is proportional to its
  * spacing, so for the same surface to 1 / sqrt(points): the ratio is scaled to this size. */
inline constexpr double kCurvedSamplePoints = 50000.0;

/** \brief The vertex budget of ReconstructionParams::max_vertices = 0: kBaseVertices x (1 + c), with
  * c = min(1, noise_ratio x sqrt(points / kCurvedSamplePoints) / kCurvedSampleRatio) when the
  * attraction takes the closest point (neighbors = 1) and 0 otherwise. A clean sample's ratio
  * measures how far the surface bends between its points (its curvature times the spacing,
  * noise.h); scaled to a fixed sample size it measures the surface's bending at the scale of the
  * object. A surface that bends everywhere needs vertices near a sample's density to follow it (the
  * face points then lie on the vertices' tangent planes, FacePoints::TangentPlanes); a flat one
  * (ratio near 0, the faces of a machined part) fits with fewer; noise sets a floor that more
  * vertices do not lower. */
int maxVerticesForData(double noise_ratio, int neighbors, std::size_t points);

/** \brief Parameters of reconstructSurface(), one struct per stage. */
struct ReconstructionParams
{
  /** \brief Upper bound on the vertex count of the result, 20 to 5e7, or 0 (the default) for
    *  maxVerticesForData() of the data's noise ratio: uniform levels while 4 V <= max_vertices / 2
    *  (max_vertices when refinement is off; an open initial mesh has no uniform levels, and a plane
    *  patch starts with max_vertices / 4), then adaptive refinement up to it. Also never above the
    *  number of data points: beyond that, vertices have no data of their own and crumple between
    *  the samples. An initial mesh must not exceed a bound given here (with 0 the budget grows to
    *  hold it). */
  int max_vertices = 0;
  DataParams data;
  DynamicsParams dynamics;
  ApproachParams approach;
  LevelParams levels;
  AdaptationParams adaptation;
  RefinementParams refinement;
  CoarseningParams coarsening;
  CleanupParams cleanup;
  /** \brief OpenMP threads of the fit, 0 = OpenMP's default, 1 to 1024 otherwise. Applied to the
    *  fit's own parallel loops (the caller's OpenMP settings are left alone). */
  int threads = 0;
  /** \brief Throws InvalidInputError naming the first parameter out of range. */
  void validate() const;
};

/** \brief Progress of a fit, passed to the callback after every iteration. */
struct ProgressInfo
{
  int iteration = 0;        ///< iterations done so far (all stages)
  int level = 0;            ///< refinement level
  int levels = 1;           ///< number of uniform levels of this run
  /** \brief 0 start-up (the data's statistics and index, the initial mesh: reported after each
    *  step, see task), 1 approach, 2 uniform levels, 3 refinement, 4 coarsening cycle, 5 end contours. */
  int stage = 1;
  /** \brief At stage 0, the start-up step just done (else null). */
  const char* task = nullptr;
  std::size_t vertices = 0;
  double residual = 0;      ///< mean vertex-to-data distance
  double displacement = 0;  ///< mean displacement / mean edge length
  double elapsed = 0;       ///< seconds since the fit started
  /** \brief Estimated seconds left: the schedule's remaining iterations (each run's maximum times
    *  the vertices it will have, scaled by the share of their maximum that the finished runs
    *  needed; the refinement passes the budget and the fading gain of the coarsening cycles let
    *  expect so far) at the seconds per vertex-iteration measured so far (the work between runs
    *  included in that rate). */
  double seconds_left = 0;
  /** \brief elapsed / (elapsed + seconds_left), never decreasing during a fit. */
  double fraction_done = 0;
};
/** \brief Return false to cancel the fit (the current mesh is returned, cancelled = true; at stage 0
  *  an empty one). */
using ProgressCallback = std::function<bool(const ProgressInfo&)>;

/** \brief Builds the index of the (filtered) data points. */
using ClosestPointQueryFactory = std::function<std::unique_ptr<ClosestPointQuery>(const std::vector<Vec3>&)>;

/** \brief What reconstructSurface() is given besides the points and the parameters. */
struct ReconstructionInputs
{
  /** \brief Closed initial mesh (default: a geodesic sphere enclosing the data). */
  const SimplexMesh* initial = nullptr;
  /** \brief Called after every iteration; returning false cancels. */
  ProgressCallback progress;
  /** \brief Index of the data after the isolated points are set aside (default: the core's
    *  R-tree, makeRTreeClosestPoint()); the PCL adapter passes FLANN's kd-tree. */
  ClosestPointQueryFactory make_query;
  /** \brief A fixed index of all given points instead (e.g. the O(1) projection of a range image);
    *  no point is set aside then. Not owned. */
  const ClosestPointQuery* query = nullptr;
  /** \brief Targets along the vertex normals (volume images) instead of the nearest points; the
    *  points then stand for the surface in everything else (bounds, spacing, vertex budget,
    *  data-to-mesh pull, opening), e.g. voxel-edge crossings of the iso-value. Not owned. */
  const NormalLineQuery* normal_line = nullptr;
  /** \brief Crossing-triangle search for the clean-up's untangle() (nullptr: the core's
    *  BvhIntersectionFinder; CleanupParams::untangle_passes = 0 turns untangling off). */
  const IntersectionFinder* intersections = nullptr;
  /** \brief Where the sensor was, in the points' frame (PCL's sensor_origin_; the origin for clouds
    *  in the camera's frame): an open start is laid out over the directions it sees. */
  Vec3 viewpoint{0, 0, 0};
  /** \brief The points are one range image of a pinhole camera at viewpoint (an organized cloud
    *  the projection fits): every ray from it meets the seen surface once. Data that encloses no
    *  volume then starts from the sheet over the camera's directions (else a plane patch), and a
    *  sheet start (also when asked for) is fitted along the rays (ReconstructionResult::along_rays). */
  bool pinhole_view = false;
};

/** \brief Result of reconstructSurface(). */
/** \brief Wall-clock time of one stage of the fit. */
struct StageTime
{
  std::string stage; ///< "data", "start", "approach", "uniform", "adapt", "clean-up"
  double seconds = 0;
};

struct ReconstructionResult
{
  /** \brief The fitted mesh; where no data is near it has holes (boundary faces) whose borders
    *  were fitted to the border of the data (end contours, CleanupParams::open_missing). */
  SimplexMesh mesh;
  int iterations = 0;
  int levels = 0;
  int refinement_passes = 0;     ///< adaptive refinement passes done
  std::size_t refined_faces = 0; ///< faces split by adaptive refinement
  std::size_t coarsened_vertices = 0; ///< vertices removed by coarsening at the budget
  int coarsening_cycles = 0;     ///< coarsening cycles done
  bool cancelled = false;
  /** min(max_vertices or maxVerticesForData(), data points), at least the initial vertex count */
  std::size_t vertex_budget = 0;
  double mean_distance = 0;  ///< mean vertex-to-target distance at the last iteration (absolute units)
  double max_distance = 0;
  double point_spacing = 0;  ///< median nearest-neighbour distance of the data (absolute units)
  std::size_t removed_outliers = 0; ///< isolated points set aside (DataParams::outlier_factor)
  double noise_ratio = 0;    ///< estimated when DataParams::neighbors is 0, else 0
  /** \brief The data's noise deviation (NoiseEstimate::sigma, absolute units); with neighbors, the
    *  noise floor of the refinement's stop (RefinementParams::noise_stop). */
  double noise_sigma = 0;
  /** \brief RMS residual of the faces (face_residual.h, absolute units) when the refinement's noise
    *  stop last tested it (before each pass below the budget, when the data has a noise estimate;
    *  0 when it never did). */
  double face_residual = 0;
  /** \brief Refinement stopped before the budget because the faces' residual reached the noise
    *  floor (RefinementParams::noise_stop). */
  bool refinement_at_noise = false;
  int neighbors = 0;         ///< k of the target estimate used
  std::size_t end_contours = 0;      ///< holes opened where there is no data (end_contours.h)
  std::size_t opened_faces = 0;      ///< surface faces those holes replace
  std::size_t zones_kept_closed = 0; ///< zones without data that could not be opened
  UntangleReport untangled;  ///< self-intersections before and after untangle()
  /** \brief The initial shape used (a sphere when the envelope failed or was not asked for). */
  InitialShape start = InitialShape::Sphere;
  /** \brief With InitialShape::Sheet: how the sheet was laid out. */
  SheetView sheet = SheetView::Plane;
  /** \brief The fit moved the vertices along the rays from the viewpoint only: a sheet laid over its
    *  directions (SheetView::Sensor) of a pinhole view (ReconstructionInputs::pinhole_view). It stays a height field over the view and cannot cross
    *  itself (DeformationParams::along_rays, SplitPlacement::Chord, FacePoints::Centroid); it cannot
    *  slide sideways either, so the asked-for sheet start of a scan whose rays do not meet at the
    *  viewpoint (a cylindrical scanner's) fits more closely without it. */
  bool along_rays = false;
  /** \brief The face points the output's triangles must use (toTriangleMesh()), those the fit's
    *  crossings were removed for: Centroid for a sheet fitted along the rays (along_rays);
    *  TangentPlanes when the vertices were attracted to single data points (neighbors 1, no image
    *  normal-line targets: the data taken as samples of the surface, so the vertices' tangent
    *  planes follow it), else OnSurface. */
  FacePoints face_points = FacePoints::OnSurface;
  /** \brief face_points. */
  FacePoints facePoints() const { return face_points; }
  /** \brief When an envelope was asked for: what buildEnvelope() reported (mesh moved out). */
  Envelope envelope;
  /** \brief Wall-clock seconds of each stage, in the order they ran. */
  std::vector<StageTime> stage_times;
};

/** \brief Geodesic sphere enclosing points: centre of the bounding box, radius 1.05 x the largest
  * distance to it; vertex count 20 n^2 nearest to vertices. */
SimplexMesh enclosingSphere(const std::vector<Vec3>& points, int vertices);

/** \brief Vertex count of enclosingSphere(points, vertices): 20 n^2, n = round(sqrt(vertices / 20)) >= 1. */
int sphereVertexCount(int vertices);

/** \brief The index the fit builds by default: a Boost.Geometry R-tree (any k). */
std::unique_ptr<ClosestPointQuery> makeRTreeClosestPoint(const std::vector<Vec3>& points);

/** \brief Smallest number of data points of a fit: the mesh never has more vertices than the
  *  data has points, and a simplex mesh of fewer vertices cannot represent a surface. */
constexpr std::size_t kMinFitPoints = 20;

/** \brief Fit a simplex mesh to points (see the file documentation for the stages).
  * \param[in] points finite data points (>= kMinFitPoints, not collinear)
  * \param[in] params one parameter struct per stage
  * \param[in] inputs initial mesh, progress callback, index and crossing-triangle search
  * \throw InvalidInputError for bad data or parameters; NumericalError if the solver breaks down */
ReconstructionResult reconstructSurface(const std::vector<Vec3>& points, const ReconstructionParams& params,
                                        const ReconstructionInputs& inputs = {});

} // namespace pcl_simplex
