#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/subdivision.h>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl_simplex {

namespace {

/** Sets the thread count and disables nested parallelism for the fit, restoring both on exit.
  * FLANN opens an OpenMP region inside every single query; nested inside our parallel loops those
  * would each create a team (measured: more than half the run time in libgomp and futex calls). */
class OpenMpScope
{
public:
  explicit OpenMpScope(int threads)
  {
#ifdef _OPENMP
    saved_threads_ = omp_get_max_threads();
    saved_levels_ = omp_get_max_active_levels();
    if (threads > 0)
      omp_set_num_threads(threads);
    omp_set_max_active_levels(1);
#else
    (void)threads;
#endif
  }
  ~OpenMpScope()
  {
#ifdef _OPENMP
    omp_set_num_threads(saved_threads_);
    omp_set_max_active_levels(saved_levels_);
#endif
  }
  OpenMpScope(const OpenMpScope&) = delete;
  OpenMpScope& operator=(const OpenMpScope&) = delete;

private:
  int saved_threads_ = 1;
  int saved_levels_ = 1;
};

} // namespace

void
ReconstructionParams::validate() const
{
  if (initial_vertices < 20 || initial_vertices > 5000000)
    throw InvalidInputError("initial vertices = " + std::to_string(initial_vertices) + ", expected 20 to 5000000");
  if (max_vertices < 20 || max_vertices > 50000000)
    throw InvalidInputError("max vertices = " + std::to_string(max_vertices) + ", expected 20 to 50000000");
  if (iterations < 1 || iterations > 1000000)
    throw InvalidInputError("iterations = " + std::to_string(iterations) + ", expected 1 to 1000000");
  if (rigidity < 1 || rigidity > 64)
    throw InvalidInputError("rigidity = " + std::to_string(rigidity) + ", expected 1 to 64");
  if (min_rigidity < 1 || min_rigidity > rigidity)
    throw InvalidInputError("min rigidity = " + std::to_string(min_rigidity) + ", expected 1 to rigidity (" +
                            std::to_string(rigidity) + ")");
  detail::requireInRange(distance, 0.0, 1.0, true, "distance");
  detail::requireInRange(initial_distance, 0.0, 10.0, true, "initial distance");
  if (initial_distance < distance)
    throw InvalidInputError("initial distance = " + std::to_string(initial_distance) + ", expected >= distance (" +
                            std::to_string(distance) + ")");
  detail::requireInRange(convergence, 0.0, 1.0, true, "convergence");
  if (!std::isfinite(gamma) || gamma < 0.0 || gamma > 0.5)
    throw InvalidInputError("gamma = " + std::to_string(gamma) + ", expected 0 (off) to 0.5");
  if (adapt_every < 1)
    throw InvalidInputError("adapt every = " + std::to_string(adapt_every) + ", expected >= 1");
  if (!std::isfinite(refine) || refine < 0.0 || refine > 10.0)
    throw InvalidInputError("refine = " + std::to_string(refine) + ", expected 0 (off) to 10");
  detail::requireInRange(coarsen, 0.0, 100.0, false, "coarsen");
  if (coarsen_cycles < 0 || coarsen_cycles > 1000)
    throw InvalidInputError("coarsen cycles = " + std::to_string(coarsen_cycles) + ", expected 0 to 1000");
  if (refine_passes < 0 || refine_passes > 1000)
    throw InvalidInputError("refine passes = " + std::to_string(refine_passes) + ", expected 0 to 1000");
  if (refine_iterations < 1)
    throw InvalidInputError("refine iterations = " + std::to_string(refine_iterations) + ", expected >= 1");
  detail::requireInRange(open_missing, 0.0, 1000.0, false, "open missing");
  detail::requireInRange(attraction_max_edge, 0.0, 1e6, false, "attraction max edge");
  if (untangle_passes < 0 || untangle_passes > 100)
    throw InvalidInputError("untangle passes = " + std::to_string(untangle_passes) + ", expected 0 to 100");
  if (threads < 0 || threads > 1024)
    throw InvalidInputError("threads = " + std::to_string(threads) + ", expected 0 (default) to 1024");
  DeformationParams d;
  d.data_attraction = data_attraction;
  d.alpha = alpha;
  d.beta = beta;
  d.damping = damping;
  d.validate();
}

SimplexMesh
enclosingSphere(const std::vector<Vec3>& points, int vertices)
{
  const Bounds b = computeBounds(points);
  const Vec3 c = b.center();
  double radius = 0.0;
  for (const Vec3& p : points)
    radius = std::max(radius, norm(p - c));
  if (!(radius > 0.0))
    throw InvalidInputError("the data has zero extent (all points coincide)");
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(vertices / 20.0))));
  return geodesicSphere(n, 1.05 * radius, c);
}

ReconstructionResult
reconstructSurface(const std::vector<Vec3>& points, const ClosestPointQuery& query, const ReconstructionParams& params,
                   const SimplexMesh* initial, const ProgressCallback& progress,
                   const IntersectionFinder* intersections)
{
  params.validate();
  if (points.size() < 4)
    throw InvalidInputError("only " + std::to_string(points.size()) + " data points, expected at least 4");
  const Bounds bounds = computeBounds(points);
  const double diag = bounds.diagonal();
  if (!(diag > 0.0))
    throw InvalidInputError("the data has zero extent (all points coincide)");
  const OpenMpScope omp_scope(params.threads);

  ReconstructionResult result;
  if (initial)
    result.mesh = *initial;
  else
    result.mesh = enclosingSphere(points, params.initial_vertices);

  int levels = 1;
  // Uniform 4x levels while they stay within half the vertex budget: at least half of it goes to
  // adaptive refinement, where the fit needs it (bunny at 10,000 vertices: Chamfer-L1 9.5e-4 with
  // uniform levels up to 8,000, 4.8e-4 when refinement starts from 2,000).
  // Without refinement the whole budget goes to uniform levels.
  // The mesh never gets more vertices than the data has points: beyond that, vertices have no data
  // of their own and crumple between the samples (PCL's 397-point bun0.pcd at 20,000 vertices:
  // 42,000 crossing triangles).
  const std::size_t budget =
    std::max(result.mesh.numVertices(), std::min(static_cast<std::size_t>(params.max_vertices), points.size()));
  result.vertex_budget = budget;
  const std::size_t uniform_budget = budget / (params.refine > 0.0 ? 2 : 1);
  for (std::size_t v = result.mesh.numVertices(); 4 * v <= uniform_budget; v *= 4)
    ++levels;
  result.levels = levels;
  if (!result.mesh.isClosed() && levels > 1)
    throw InvalidInputError("the initial mesh is open; uniform refinement levels need a closed mesh (set max "
                            "vertices below " + std::to_string(8 * result.mesh.numVertices()) +
                            ", 8x its vertex count, or refine to 0 and below 4x)");

  DeformationState state;
  int total = 0;
  // Stage 1 (level 0 only): rigid, non-adaptive approach from afar. Stage 2 (every level): the
  // rigidity falls toward its minimum and D toward its final value as the mesh is refined.
  struct Run
  {
    int level, stage, rigidity;
    double distance;
  };
  std::vector<Run> runs;
  runs.push_back({0, 1, params.rigidity, diag * params.initial_distance});
  for (int level = 0; level < levels; ++level) {
    const double t = static_cast<double>(level + 1) / levels;
    const int rigidity = static_cast<int>(std::lround(params.rigidity + t * (params.min_rigidity - params.rigidity)));
    const double distance = diag * params.initial_distance * std::pow(params.distance / params.initial_distance, t);
    runs.push_back({level, 2, rigidity, distance});
  }
  // Initial mean face area: the unit of the refinement threshold.
  double initial_area = 0.0;
  for (FaceId f : result.mesh.faces())
    if (!result.mesh.isBoundary(f))
      initial_area += faceArea(result.mesh, f);
  initial_area /= std::max<std::size_t>(1, result.mesh.numSurfaceFaces());

  // One deformation run of at most max_iterations; returns false when cancelled.
  // A run converges when the mean displacement stays below convergence x edge length for 5
  // steps, or when the mean vertex-to-data distance changed by less than kResidualTolerance
  // (relative) over the last kResidualWindow steps.
  constexpr int kResidualWindow = 10;
  constexpr double kResidualTolerance = 2e-3;
  constexpr int kAdaptationCycles = 8;
  // A coarsening cycle never takes the mesh below this fraction of the vertex budget.
  constexpr double kCoarsenFloor = 0.8;
  // A coarsening cycle must lower the total refinement criterion by this fraction, or cycles stop.
  constexpr double kCycleGain = 0.02;
  auto deform = [&](Deformer& deformer, const Run& run, int max_iterations, bool adaptive) {
    int calm = 0;
    double residuals[kResidualWindow] = {};
    // Metric adaptation needs a few update cycles to move the vertices: no early stop before.
    const bool adapting = adaptive && params.gamma > 0.0;
    const int min_iterations = adapting ? std::min(max_iterations, kAdaptationCycles * params.adapt_every) : 0;
    for (int it = 0; it < max_iterations; ++it) {
      if (adaptive && params.gamma > 0.0 && it > 0 && it % params.adapt_every == 0)
        adaptReferenceMetrics(result.mesh, deformer.geometry(), state.reference_eps, params.gamma);
      const StepReport r = deformer.step();
      ++total;
      result.mean_distance = r.mean_data_distance;
      result.max_distance = r.max_data_distance;
      const double rel = r.mean_edge_length > 0 ? r.mean_displacement / r.mean_edge_length : 0.0;
      calm = rel < params.convergence ? calm + 1 : 0;
      if (progress) {
        ProgressInfo info;
        info.iteration = total;
        info.level = run.level;
        info.levels = levels;
        info.stage = run.stage;
        info.vertices = result.mesh.numVertices();
        info.residual = r.mean_data_distance;
        info.displacement = rel;
        if (!progress(info))
          return false;
      }
      const double before = residuals[it % kResidualWindow];
      residuals[it % kResidualWindow] = r.mean_data_distance;
      if (it < min_iterations)
        continue;
      if (calm >= 5 && it >= 10)
        break;
      if (it >= 2 * kResidualWindow && r.data_found > 0 &&
          std::abs(r.mean_data_distance - before) <= kResidualTolerance * r.mean_data_distance)
        break;
    }
    return true;
  };
  // Too coarse for the data-to-mesh pull: mean edge above attraction_max_edge point spacings.
  const double spacing = medianPointSpacing(points);
  auto coarseForThePull = [&]() {
    return params.attraction_max_edge > 0.0 && spacing > 0.0 &&
           meanEdgeLength(result.mesh) > params.attraction_max_edge * spacing;
  };
  auto makeParams = [&](const Run& run) {
    DeformationParams dp;
    dp.alpha = params.alpha;
    dp.beta = params.beta;
    dp.damping = params.damping;
    dp.constraint = params.constraint;
    // The last level always pulls: nothing finer inherits its folds, and untangle() removes them.
    dp.data_attraction = (run.level + 1 < levels && coarseForThePull()) ? 0.0 : params.data_attraction;
    dp.rigidity = run.rigidity;
    dp.distance = run.distance;
    return dp;
  };

  int current_level = 0;
  for (const Run& run : runs) {
    if (result.cancelled)
      break;
    if (run.level != current_level) {
      result.mesh = subdivide(result.mesh);
      current_level = run.level;
      state.reset(result.mesh); // new connectivity: default metrics, zero velocity
    }
    else if (state.previous.size() != result.mesh.vertexCapacity())
      state.reset(result.mesh);
    else
      state.previous = result.mesh.positions(); // a new run starts at rest, keeps adapted metrics
    Deformer deformer(result.mesh, state);
    deformer.setParams(makeParams(run));
    deformer.setData(&query);
    deformer.setDataPoints(&points);
    if (!deform(deformer, run, params.iterations, run.stage == 2))
      result.cancelled = true;
  }

  // Adaptive refinement (stage 2 of the last level): split faces whose criterion exceeds the
  // threshold, deform, repeat. Faces shrink with every split and max_vertices caps the count, so
  // this terminates.
  if (params.refine > 0.0 && !result.cancelled && !runs.empty()) {
    const Run& last = runs.back();
    const double threshold = params.refine * initial_area;
    // Refinement criterion of the current mesh, with each vertex's distance to its closest data point.
    auto currentCriterion = [&](const DeformationParams& dp) {
      SimplexGeometry geometry;
      computeGeometry(result.mesh, geometry);
      const std::size_t capacity = result.mesh.vertexCapacity();
      std::vector<Vec3> target(capacity);
      std::vector<std::uint8_t> found(capacity, 0);
      query.closestBatch(result.mesh.positions().data(), capacity, dp.cutoff * dp.distance, target.data(), found.data());
      std::vector<double> distance(capacity, -1.0);
      for (std::size_t v = 0; v < capacity; ++v)
        if (found[v])
          distance[v] = norm(target[v] - result.mesh.positions()[v]);
      return refinementCriterion(result.mesh, geometry, distance, dp.distance);
    };
    int coarsen_cycles = params.coarsen > 0.0 ? params.coarsen_cycles : 0;
    // Total criterion when the last coarsening cycle started (-1: none yet).
    double cycle_total = -1.0;
    for (int pass = 0; pass < params.refine_passes && !result.cancelled; ++pass) {
      // At the vertex budget: coarsen flat, well-fitted regions (if cycles are left) to free
      // vertices for the faces that still fit badly, else stop.
      const bool at_budget = result.mesh.numVertices() + 2 > budget;
      if (at_budget && coarsen_cycles-- <= 0)
        break;
      const DeformationParams dp = makeParams(last);
      std::vector<double> criterion = currentCriterion(dp);
      if (at_budget) {
        // Cycles go on while each lowers the mesh's total criterion by kCycleGain (bunny: 5 cycles
        // at 10,000 vertices, 1-2 at 20,000, where the vertices already match the data).
        const double total_criterion = std::accumulate(criterion.begin(), criterion.end(), 0.0);
        if (cycle_total >= 0.0 && total_criterion > (1.0 - kCycleGain) * cycle_total)
          break;
        cycle_total = total_criterion;
        const std::size_t before = result.mesh.numVertices();
        coarsen(result.mesh, criterion, params.coarsen * threshold,
                static_cast<std::size_t>(kCoarsenFloor * static_cast<double>(budget)));
        if (result.mesh.numVertices() == before)
          break;
        result.coarsened_vertices += before - result.mesh.numVertices();
        state.refresh(result.mesh, {});
        criterion = currentCriterion(dp);
      }
      const RefineResult rr = refine(result.mesh, criterion, threshold, budget);
      if (rr.faces_split == 0)
        break;
      ++result.refinement_passes;
      result.refined_faces += rr.faces_split;
      state.refresh(result.mesh, rr.new_vertices);
      Deformer deformer(result.mesh, state);
      deformer.setParams(dp);
      deformer.setData(&query);
      deformer.setDataPoints(&points);
      // After a coarsening cycle half the iterations do (bunny, 10,000 and 20,000 vertices: same
      // Chamfer-L1 with 15 as with 30).
      const int iterations = at_budget ? std::max(1, params.refine_iterations / 2) : params.refine_iterations;
      if (!deform(deformer, last, iterations, true))
        result.cancelled = true;
    }
  }
  if (intersections && params.untangle_passes > 0 && !result.cancelled && !runs.empty()) {
    UntangleParams up;
    up.passes = params.untangle_passes;
    result.untangled = untangle(result.mesh, *intersections, up);
  }
  result.iterations = total;
  result.point_spacing = spacing;
  if (params.open_missing > 0.0 && result.point_spacing > 0.0 && !result.cancelled) {
    // Regions of fewer than 3 faces are sampling voids unless a face point is 5/3 farther (5 median
    // spacings at the default): a Poisson sample leaves such a void with chance 2^-25 per spot.
    constexpr std::size_t kMinRegion = 3;
    constexpr double kVoidRatio = 5.0 / 3.0;
    const double max_distance = params.open_missing * result.point_spacing;
    result.omitted_faces = facesAwayFromData(result.mesh, query, max_distance, kMinRegion, kVoidRatio * max_distance);
    result.num_omitted_faces =
      static_cast<std::size_t>(std::count(result.omitted_faces.begin(), result.omitted_faces.end(), 1));
  }
  return result;
}

} // namespace pcl_simplex
