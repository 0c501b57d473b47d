#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/border_points.h>
#include <pcl_simplex/core/bvh_intersection_finder.h>
#include <pcl_simplex/core/end_contours.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/face_residual.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/noise.h>
#include <pcl_simplex/core/outliers.h>
#include <pcl_simplex/core/subdivision.h>

#include "border_query.h"
#include "fit_stages.h"
#include "point_statistics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

namespace pcl_simplex {
namespace detail {

namespace {

/** k of the isolated-point test: the distance to the 8th nearest neighbour. */
constexpr int kOutlierNeighbors = 8;
/** A run has converged when the mean vertex-to-data distance changed by less than this fraction
  * over the last kResidualWindow steps... */
constexpr double kResidualTolerance = 2e-3;
constexpr int kResidualWindow = 10;
/** ... or when the mean displacement stayed below the convergence threshold for this many steps. */
constexpr int kCalmSteps = 5;
/** Metric adaptation needs a few update cycles to move the vertices: no early stop before. */
constexpr int kAdaptationCycles = 8;
/** Faces are over missing data only beyond this share of the mean edge length from it, however
  * dense the data (the open sheet's rule, openSheetGaps(), uses the same share). */
constexpr double kMissingEdgeShare = 0.25;
/** The data-to-mesh pull runs on a random subset of the data when the cloud has more than
  * kPullMinPoints points and more than kPullPointsPerVertex per vertex of the budget: its cost per
  * step is a fixed time per point, which at millions of points outweighs the rest of a step, while
  * a vertex's pull is the mean of its points, whose scatter barely changes past 64 of them. Smaller
  * clouds keep every point: a subset changes which points pull each vertex, a coarse open start can
  * end up differently for it, and below a million points the pull is cheap enough not to risk that
  * (the measurements are in the README's notes on millions of points). */
constexpr std::size_t kPullPointsPerVertex = 64;
constexpr std::size_t kPullMinPoints = 1000000;

/** `most` of points drawn at random with a fixed seed, kept in their order (selection sampling:
  * every subset of that size equally likely; a stride could alias with the rows of a scan).
  * Empty when there are no more than `most`. */
std::vector<Vec3>
pullSubset(const std::vector<Vec3>& points, std::size_t most)
{
  if (points.size() <= most)
    return {};
  std::vector<Vec3> kept;
  kept.reserve(most);
  std::mt19937_64 rng(0x5eed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t left = points.size();
  for (const Vec3& p : points) {
    if (u(rng) * static_cast<double>(left) < static_cast<double>(most - kept.size()))
      kept.push_back(p);
    --left;
    if (kept.size() == most)
      break;
  }
  return kept;
}

/** The mean edge length is above attraction_max_edge point spacings: too coarse for the pull. */
bool
coarseForThePull(const FitContext& fit)
{
  const double limit = fit.params.dynamics.attraction_max_edge;
  return limit > 0.0 && fit.data.spacing > 0.0 && meanEdgeLength(fit.mesh) > limit * fit.data.spacing;
}

/** Refinement criterion of the current mesh, with each vertex's distance to its target. */
std::vector<double>
currentCriterion(FitContext& fit, const DeformationParams& dp)
{
  SimplexGeometry geometry;
  computeGeometry(fit.mesh, geometry, fit.threads());
  const std::size_t capacity = fit.mesh.vertexCapacity();
  std::vector<Vec3> target(capacity);
  std::vector<std::uint8_t> found(capacity, 0);
  std::vector<std::uint32_t> live;
  live.reserve(fit.mesh.numVertices());
  for (VertexId v : fit.mesh.vertices())
    live.push_back(v.idx());
  CachedQueryScratch scratch;
  nearestMeanCached(*fit.data.query, fit.neighbors, static_cast<std::size_t>(dp.neighbors), fit.mesh.positions().data(),
                    capacity, live, dp.cutoff * dp.distance, target.data(), found.data(), fit.threads(), scratch);
  std::vector<double> distance(capacity, -1.0);
  for (VertexId v : fit.mesh.vertices())
    if (found[v.idx()])
      distance[v.idx()] = norm(target[v.idx()] - fit.mesh.position(v));
  return refinementCriterion(fit.mesh, geometry, distance, dp.distance);
}

/** Faces whose residual the noise stop measures (face_residual.h): as many as the points of the
  * noise estimate (kNoiseSamples), so the two sides of the test are measured alike. */
constexpr std::size_t kNoiseStopFaces = kNoiseSamples;

/** RefinementParams::noise_stop: whether the faces' residual is within the stop's multiple of the
  * targets' noise; records the residual, and that the stop was reached. */
bool
reachedNoiseFloor(const FitContext& fit, const DeformationParams& dp, ReconstructionResult& result)
{
  const double stop = fit.params.refinement.noise_stop;
  if (!(stop > 0.0) || !(fit.data.noise_sigma > 0.0))
    return false;
  const FaceResiduals r = faceResiduals(fit.mesh, *fit.data.query, static_cast<std::size_t>(dp.neighbors),
                                        dp.cutoff * dp.distance, fit.facePoints(), {}, fit.threads(), kNoiseStopFaces);
  result.face_residual = r.rms;
  const double floor = stop * fit.data.noise_sigma / std::sqrt(static_cast<double>(dp.neighbors));
  const bool reached = r.measured > 0 && r.rms <= floor;
  result.refinement_at_noise = result.refinement_at_noise || reached;
  return reached;
}

} // namespace

FitContext::FitContext(SimplexMesh& m, const FitData& d, const ReconstructionParams& p, const ProgressCallback& cb,
                       ThreadTuner& t)
: mesh(m), data(d), params(p), progress(cb), tuner(t)
{
  // The mesh never gets more vertices than the data has points.
  budget = std::max(mesh.numVertices(), std::min(static_cast<std::size_t>(data.max_vertices), data.points.size()));
  // Uniform 4x levels while they stay within half the budget: at least half of it goes to adaptive
  // refinement, where the fit needs it. Without refinement the whole budget goes to uniform levels.
  const std::size_t uniform_budget = budget / (params.refinement.threshold > 0.0 ? 2 : 1);
  levels = 1;
  // Uniform levels subdivide closed meshes; an open start is refined adaptively only.
  if (mesh.isClosed())
    for (std::size_t v = mesh.numVertices(); 4 * v <= uniform_budget; v *= 4)
      ++levels;
  double area = 0.0;
  for (FaceId f : mesh.faces())
    if (!mesh.isBoundary(f))
      area += faceArea(mesh, f);
  initial_face_area = area / static_cast<double>(std::max<std::size_t>(1, mesh.numSurfaceFaces()));
}

bool
reportStartup(const ReconstructionInputs& inputs, std::chrono::steady_clock::time_point started, const char* task)
{
  if (!inputs.progress)
    return true;
  ProgressInfo info;
  info.stage = 0;
  info.task = task;
  info.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return inputs.progress(info);
}

FitData
prepareData(const std::vector<Vec3>& points, const ReconstructionParams& params, const ReconstructionInputs& inputs,
            ReconstructionResult& result, int threads, std::chrono::steady_clock::time_point started, bool* cancelled)
{
  const auto report = [&](const char* task) {
    if (!*cancelled && !reportStartup(inputs, started, task))
      *cancelled = true;
    return !*cancelled;
  };
  FitData data;
  // One index serves the isolated-point test, the noise ratio, the spacing and the fit (rebuilt
  // only when isolated points were set aside); a caller's index may be no exact k-nearest search
  // (an organized image's answers from its pixel window): then an R-tree serves the statistics.
  requireFinitePoints(points, "reconstruction");
  const auto makeIndex = [&inputs](const std::vector<Vec3>& p) {
    std::unique_ptr<ClosestPointQuery> index = inputs.make_query ? inputs.make_query(p) : makeRTreeClosestPoint(p);
    if (!index)
      throw InvalidInputError("the closest-point factory returned no index");
    return index;
  };
  std::unique_ptr<ClosestPointQuery> statistics; // the statistics' index when it is not the fit's
  if (inputs.query != nullptr) {
    data.points = points;
    data.query = inputs.query;
    statistics = makeRTreeClosestPoint(data.points);
  }
  else {
    std::unique_ptr<ClosestPointQuery> all = makeIndex(points);
    if (!report("points indexed"))
      return data;
    if (params.data.outlier_factor > 0.0) {
      checkIsolatedPointParameters(kOutlierNeighbors, params.data.outlier_factor);
      std::unique_ptr<ClosestPointQuery> exact; // when the factory's index answers fewer neighbours
      if (all->maxNeighbors() < static_cast<std::size_t>(kOutlierNeighbors) + 1)
        exact = makeRTreeClosestPoint(points);
      const std::vector<std::uint8_t> isolated = detail::findIsolatedPoints(
          points, exact ? *exact : *all, kOutlierNeighbors, params.data.outlier_factor, threads);
      data.points.reserve(points.size());
      for (std::size_t i = 0; i < points.size(); ++i)
        if (!isolated[i])
          data.points.push_back(points[i]);
      result.removed_outliers = points.size() - data.points.size();
      if (!report("isolated points set aside"))
        return data;
      if (data.points.size() < kMinFitPoints)
        throw InvalidInputError("only " + std::to_string(data.points.size()) +
                                " points are left after setting isolated points aside, at least " +
                                std::to_string(kMinFitPoints) + " are needed");
    }
    else
      data.points = points;
    if (result.removed_outliers > 0) {
      all.reset();
      all = makeIndex(data.points);
    }
    data.owned = std::move(all);
    data.query = data.owned.get();
    if (data.query->maxNeighbors() < static_cast<std::size_t>(kNoiseNeighbors) + 1)
      statistics = makeRTreeClosestPoint(data.points);
  }
  const ClosestPointQuery& index = statistics ? *statistics : *data.query;
  const NoiseEstimate noise = detail::estimateNoise(data.points, index, kNoiseNeighbors, kNoiseSamples, threads);
  data.noise_sigma = result.noise_sigma = noise.sigma;
  int k = params.data.neighbors;
  if (k == 0) {
    result.noise_ratio = noise.ratio;
    k = neighborsForNoise(result.noise_ratio);
    // Isolated points set aside mark contaminated data: outliers near the surface stayed, and a
    // single closest point follows each of them.
    if (static_cast<double>(result.removed_outliers) > kContaminatedShare * static_cast<double>(points.size()))
      k = std::max(k, kContaminatedNeighbors);
  }
  k = static_cast<int>(std::min<std::size_t>({static_cast<std::size_t>(k), data.query->maxNeighbors(), data.points.size()}));
  data.neighbors = std::max(1, k);
  result.neighbors = data.neighbors;
  data.max_vertices = params.max_vertices > 0 ? params.max_vertices : maxVerticesForData(result.noise_ratio, data.neighbors, data.points.size());
  data.diagonal = computeBounds(data.points).diagonal();
  if (!(data.diagonal > 0.0))
    throw InvalidInputError("the data has zero extent (all points coincide)");
  data.spacing = detail::medianPointSpacing(data.points, index, kSpacingSamples, threads);
  data.pull_subset =
      pullSubset(data.points, std::max(kPullMinPoints, static_cast<std::size_t>(data.max_vertices) * kPullPointsPerVertex));
  report("noise and spacing estimated");
  return data;
}

DeformationParams
deformationParams(const FitContext& fit, const Run& run)
{
  const DynamicsParams& dyn = fit.params.dynamics;
  DeformationParams dp;
  dp.alpha = dyn.alpha;
  dp.beta = dyn.beta;
  dp.damping = dyn.damping;
  dp.constraint = dyn.constraint;
  // The last level always pulls: nothing finer inherits its folds, and untangle() removes them.
  dp.data_attraction = (run.level + 1 < fit.levels && coarseForThePull(fit)) ? 0.0 : dyn.data_attraction;
  dp.rigidity = run.rigidity;
  dp.distance = run.distance;
  dp.neighbors = fit.data.neighbors;
  dp.threads = fit.params.threads;
  if (fit.ray_origin) {
    dp.along_rays = true;
    dp.ray_origin = *fit.ray_origin;
  }
  return dp;
}

namespace {

/** A Deformer of the fit's mesh set up for run: its parameters, data, image and thread tuner. */
void
configureDeformer(Deformer& deformer, FitContext& fit, const Run& run)
{
  deformer.setNeighborCache(&fit.neighbors);
  deformer.setParams(deformationParams(fit, run));
  deformer.setData(fit.data.query);
  deformer.setNormalLineData(fit.normal_line);
  deformer.setDataPoints(&fit.data.pullPoints());
  deformer.setThreadTuner(&fit.tuner);
}

/** The vertex-iterations of the runs that follow run, at their maximum iterations: uniform levels
  * multiply the vertices by 4; refinement passes, as many as adaptAndRefine() expects
  * (WorkTally::passes_expected), before the first one the passes the budget needs if each pass
  * doubled the vertices (the most a pass can: every face split once) plus one coarsening cycle;
  * the contours' iterations at the budget. */
double
plannedAfter(const FitContext& fit, const Run& run)
{
  const ReconstructionParams& p = fit.params;
  const double budget = static_cast<double>(fit.budget);
  double after = 0.0;
  double v = static_cast<double>(fit.mesh.numVertices());
  if (run.stage <= 2) {
    // The approach runs on level 0's mesh; uniform level l has 4^l times its vertices.
    v *= run.stage == 2 ? 4.0 : 1.0;
    for (int level = run.stage == 1 ? 0 : run.level + 1; level < fit.levels; ++level, v *= 4.0)
      after += p.dynamics.iterations * v;
    v /= 4.0; // the last level's vertices, where refinement starts
  }
  if (run.stage <= 4 && p.refinement.threshold > 0.0) {
    const int passes_left = run.stage <= 2 ? p.refinement.passes : std::max(0, p.refinement.passes - run.pass - 1);
    double passes = 0.0, cycles = 0.0;
    if (fit.work.passes_expected >= 0.0 && run.stage >= 3) {
      passes = fit.work.passes_expected;
      cycles = fit.work.cycles_expected;
    }
    else {
      cycles = p.coarsening.threshold > 0.0 && p.coarsening.cycles > 0 ? 1.0 : 0.0;
      passes = (budget > v && v > 0.0 ? std::ceil(std::log2(budget / v)) : 0.0) + cycles;
    }
    passes = std::min(passes, static_cast<double>(passes_left));
    cycles = std::min(cycles, passes);
    const double full = p.refinement.iterations * budget, half = std::max(1, p.refinement.iterations / 2) * budget;
    after += (passes - cycles) * full + cycles * half;
  }
  if (run.stage <= 4 && p.cleanup.open_missing > 0.0)
    after += p.cleanup.contour_iterations * budget;
  return after;
}

/** Reports a step to the progress callback (if any); false, with fit.cancelled set, when it cancels. */
bool
reportStep(FitContext& fit, const Run& run, const StepReport& r, double displacement)
{
  if (!fit.progress)
    return true;
  ProgressInfo info;
  WorkTally& w = fit.work;
  info.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - fit.started).count();
  // The finished runs used this share of their maximum; the others are assumed to do the same.
  const double share = w.finished_planned > 0.0 ? w.finished_done / w.finished_planned : 1.0;
  const double left = std::max(0.0, share * w.run_planned - w.run_done) + share * w.after_run;
  const double working = std::chrono::duration<double>(std::chrono::steady_clock::now() - w.first_step).count();
  info.seconds_left = w.done > 0.0 ? working / w.done * left : 0.0;
  const double total = info.elapsed + info.seconds_left;
  w.fraction_done = std::max(w.fraction_done, total > 0.0 ? info.elapsed / total : 0.0);
  info.fraction_done = w.fraction_done;
  info.iteration = fit.iterations;
  info.level = run.level;
  info.levels = fit.levels;
  info.stage = run.stage;
  info.vertices = fit.mesh.numVertices();
  info.residual = r.mean_data_distance;
  info.displacement = displacement;
  if (fit.progress(info))
    return true;
  fit.cancelled = true;
  return false;
}

/** untangle() with the clean-up's passes and the given finder, else the core's BVH one. */
UntangleReport
untangleMesh(FitContext& fit, const IntersectionFinder* intersections)
{
  const BvhIntersectionFinder bvh(fit.threads());
  UntangleParams up;
  up.passes = fit.params.cleanup.untangle_passes;
  up.ray_origin = fit.ray_origin;
  up.face_points = fit.facePoints();
  return untangle(fit.mesh, intersections != nullptr ? *intersections : bvh, up);
}

} // namespace

bool
deform(FitContext& fit, const Run& run, int max_iterations)
{
  SolverState::of(fit.mesh).stop(); // a run starts at rest and keeps the adapted metrics
  Deformer deformer(fit.mesh);
  configureDeformer(deformer, fit, run);
  const AdaptationParams& adapt = fit.params.adaptation;
  const bool adapting = run.adaptive && adapt.gamma > 0.0;
  const int min_iterations = adapting ? std::min(max_iterations, kAdaptationCycles * adapt.every) : 0;
  int calm = 0;
  double residuals[kResidualWindow] = {};
  const double vertices = static_cast<double>(fit.mesh.numVertices());
  WorkTally& w = fit.work;
  if (w.done == 0.0)
    w.first_step = std::chrono::steady_clock::now();
  w.run_planned = max_iterations * vertices;
  w.run_done = 0.0;
  w.after_run = plannedAfter(fit, run);
  // Whatever way the run ends, it counts among the finished ones.
  struct FinishRun
  {
    WorkTally& w;
    ~FinishRun()
    {
      w.finished_planned += w.run_planned;
      w.finished_done += w.run_done;
      w.run_planned = w.run_done = 0.0;
    }
  } finish{w};
  for (int it = 0; it < max_iterations; ++it) {
    if (adapting && it > 0 && it % adapt.every == 0)
      adaptReferenceMetrics(fit.mesh, deformer.geometry(), adapt.gamma);
    const StepReport r = deformer.step();
    ++fit.iterations;
    w.done += vertices;
    w.run_done += vertices;
    fit.mean_distance = r.mean_data_distance;
    fit.max_distance = r.max_data_distance;
    const double rel = r.mean_edge_length > 0 ? r.mean_displacement / r.mean_edge_length : 0.0;
    calm = rel < fit.params.dynamics.convergence ? calm + 1 : 0;
    if (!reportStep(fit, run, r, rel))
      return false;
    const double before = residuals[it % kResidualWindow];
    residuals[it % kResidualWindow] = r.mean_data_distance;
    if (it < min_iterations)
      continue;
    if (calm >= kCalmSteps && it >= 2 * kCalmSteps)
      break;
    if (it >= 2 * kResidualWindow && r.data_found > 0 &&
        std::abs(r.mean_data_distance - before) <= kResidualTolerance * r.mean_data_distance)
      break;
  }
  return true;
}

std::size_t
openSheetGaps(FitContext& fit)
{
  const CleanupParams& c = fit.params.cleanup;
  if (!(c.open_missing > 0.0 && fit.data.spacing > 0.0))
    return 0;
  // The sheet's vertices lie on the data; a face point farther than a quarter of an edge from it
  // is over a gap or a depth step (the face's own sagitta is allowed for by facesAwayFromData).
  const double max_distance = std::max(c.open_missing * fit.data.spacing, kMissingEdgeShare * meanEdgeLength(fit.mesh));
  const std::vector<std::uint8_t> away =
    facesAwayFromData(fit.mesh, *fit.data.query, max_distance, static_cast<std::size_t>(c.min_region), 0.0,
                      fit.facePoints());
  if (std::find(away.begin(), away.end(), std::uint8_t(1)) == away.end())
    return 0;
  return openZones(fit.mesh, away).holes;
}

void
approach(FitContext& fit)
{
  Run run;
  run.level = 0;
  run.stage = 1;
  run.rigidity = fit.params.approach.rigidity;
  run.distance = fit.data.diagonal * fit.params.approach.distance;
  run.adaptive = false;
  fit.last_run = run;
  SolverState::of(fit.mesh);
  deform(fit, run, fit.params.dynamics.iterations);
}

void
uniformLevels(FitContext& fit)
{
  const ReconstructionParams& p = fit.params;
  for (int level = 0; level < fit.levels && !fit.cancelled; ++level) {
    if (level > 0) {
      fit.mesh = subdivide(fit.mesh);
      SolverState::of(fit.mesh).reset(); // new connectivity: default metrics
    }
    // Rigidity and D fall geometrically from the approach's values to the final ones.
    const double t = static_cast<double>(level + 1) / fit.levels;
    Run run;
    run.level = level;
    run.stage = 2;
    run.rigidity = static_cast<int>(std::lround(p.approach.rigidity + t * (p.levels.min_rigidity - p.approach.rigidity)));
    run.distance =
      fit.data.diagonal * p.approach.distance * std::pow(p.levels.distance / p.approach.distance, t);
    run.adaptive = true;
    fit.last_run = run;
    deform(fit, run, p.dynamics.iterations);
  }
}

void
adaptAndRefine(FitContext& fit, ReconstructionResult& result)
{
  const ReconstructionParams& p = fit.params;
  if (!(p.refinement.threshold > 0.0) || fit.cancelled)
    return;
  Run run = fit.last_run;
  run.stage = 3;
  const double threshold = p.refinement.threshold * fit.initial_face_area;
  const DeformationParams dp = deformationParams(fit, run);
  // A sheet fitted along rays is not coarsened: a removed edge merges two faces whose images make a
  // non-convex one, and its fan may then cross its neighbours' (SplitPlacement::Chord).
  int cycles_left = p.coarsening.threshold > 0.0 && !fit.ray_origin ? p.coarsening.cycles : 0;
  double cycle_total = -1.0; // total criterion when the last coarsening cycle started (-1: none yet)
  double last_gain = -1.0;   // relative decrease of the total over the last cycle (-1: none yet)
  double cycles_expected = cycles_left > 0 ? 1.0 : 0.0;
  for (int pass = 0; pass < p.refinement.passes && !fit.cancelled; ++pass) {
    // At the vertex budget: coarsen flat, well-fitted regions (while cycles are left) to free
    // vertices for the faces that still fit badly, else stop.
    bool at_budget = fit.mesh.numVertices() + 2 > fit.budget;
    // Where the fit has come down to the noise its targets keep, the data asks for no more
    // vertices: their number is the budget from here on, and the coarsening cycles redistribute
    // them (from faces that fit to the noise to those that fit worse).
    if (!at_budget && reachedNoiseFloor(fit, dp, result)) {
      fit.budget = fit.mesh.numVertices();
      at_budget = true;
    }
    if (at_budget && cycles_left-- <= 0)
      break;
    std::vector<double> criterion = currentCriterion(fit, dp);
    if (at_budget) {
      const double total = std::accumulate(criterion.begin(), criterion.end(), 0.0);
      if (cycle_total >= 0.0 && total > (1.0 - p.coarsening.min_gain) * cycle_total)
        break;
      // The cycles go on while each lowers the total by min_gain: with two gains, their ratio
      // extrapolates when that ends; with one, one more cycle is expected.
      if (cycle_total > 0.0) {
        const double gain = 1.0 - total / cycle_total;
        const double ratio = last_gain > 0.0 ? gain / last_gain : 0.0;
        cycles_expected = ratio > 0.0 && ratio < 1.0
                            ? std::max(0.0, std::ceil(std::log(p.coarsening.min_gain / gain) / std::log(ratio)))
                            : 1.0;
        last_gain = gain;
      }
      cycle_total = total;
      const std::size_t before = fit.mesh.numVertices();
      coarsen(fit.mesh, criterion, p.coarsening.threshold * threshold,
              static_cast<std::size_t>(p.coarsening.floor * static_cast<double>(fit.budget)));
      if (fit.mesh.numVertices() == before)
        break;
      result.coarsened_vertices += before - fit.mesh.numVertices();
      ++result.coarsening_cycles;
      criterion = currentCriterion(fit, dp);
    }
    const std::size_t before_refine = fit.mesh.numVertices();
    const RefineResult rr = refine(fit.mesh, criterion, threshold, fit.budget, {},
                                   fit.ray_origin ? SplitPlacement::Chord : SplitPlacement::Surface);
    if (rr.faces_split == 0)
      break;
    // The passes still expected: to the budget at this pass's growth, then the cycles.
    const double grown = static_cast<double>(fit.mesh.numVertices()), budget = static_cast<double>(fit.budget);
    const double growth = grown / static_cast<double>(std::max<std::size_t>(1, before_refine));
    const double to_budget =
        at_budget || grown + 2.0 > budget ? 0.0 : (growth > 1.001 ? std::ceil(std::log(budget / grown) / std::log(growth)) : p.refinement.passes);
    fit.work.cycles_expected = std::min(cycles_expected, static_cast<double>(std::max(0, cycles_left)));
    fit.work.passes_expected = to_budget + fit.work.cycles_expected;
    ++result.refinement_passes;
    result.refined_faces += rr.faces_split;
    // After a coarsening cycle half the iterations do: the mesh already matches the data nearly
    // everywhere and only the redistributed vertices move.
    run.stage = at_budget ? 4 : 3;
    run.pass = pass;
    run.cycles_left = std::max(0, cycles_left);
    const int iterations = at_budget ? std::max(1, p.refinement.iterations / 2) : p.refinement.iterations;
    deform(fit, run, iterations);
  }
}

void
cleanUp(FitContext& fit, const IntersectionFinder* intersections, ReconstructionResult& result)
{
  if (fit.cancelled)
    return;
  const CleanupParams& c = fit.params.cleanup;
  // A sheet fitted along a view's rays crosses itself only where its faces span what the camera did
  // not see (depth steps, gaps): the opening removes those faces, so it comes first there.
  const bool open_first = fit.ray_origin.has_value();
  if (c.untangle_passes > 0 && !open_first)
    result.untangled = untangleMesh(fit, intersections);
  if (c.open_missing > 0.0 && fit.data.spacing > 0.0) {
    // Data much denser than the mesh: the fitted surface itself departs from the points by more
    // than a few of their spacings (a fraction of an edge where the shape bends faster than the
    // mesh can follow), which is no gap.
    const double max_distance =
        std::max(c.open_missing * fit.data.spacing, kMissingEdgeShare * meanEdgeLength(fit.mesh));
    const std::vector<std::uint8_t> away = facesAwayFromData(
        fit.mesh, *fit.data.query, max_distance, static_cast<std::size_t>(c.min_region), c.void_ratio * max_distance,
        fit.facePoints());
    if (std::find(away.begin(), away.end(), std::uint8_t(1)) != away.end()) {
      const ZoneOpening z = openZones(fit.mesh, away);
      result.end_contours = z.holes;
      result.opened_faces = z.faces_removed;
      result.zones_kept_closed = z.kept_closed;
      // Contours move within the surface, across their edges: not along rays. A sheet fitted along
      // them keeps the border the opening gave it.
      if (z.holes > 0 && c.contour_iterations > 0 && !open_first)
        fitContours(fit, intersections, result); // untangles after the contours moved
    }
  }
  if (c.untangle_passes > 0 && open_first)
    result.untangled = untangleMesh(fit, intersections);
}

void
fitContours(FitContext& fit, const IntersectionFinder* intersections, ReconstructionResult& result)
{
  // The border of the data: the contours' targets, tested near the contours only. The test's
  // neighbours come from the fit's own index when it built one (an exact k-nearest search; a
  // caller's index may answer otherwise, an organized image's from its pixel window).
  const BorderPointQuery border(fit.data.points, fit.data.owned.get(), kBorderNeighbors, kBorderRatio,
                                fit.threads());
  Run run = fit.last_run;
  run.stage = 5;
  SolverState::of(fit.mesh).stop();
  Deformer deformer(fit.mesh);
  configureDeformer(deformer, fit, run);
  deformer.setBorderData(&border);
  const double vertices = static_cast<double>(fit.mesh.numVertices());
  fit.work.run_planned = fit.params.cleanup.contour_iterations * vertices;
  fit.work.run_done = fit.work.after_run = 0.0;
  for (int it = 0; it < fit.params.cleanup.contour_iterations && !fit.cancelled; ++it) {
    const StepReport r = deformer.step();
    ++fit.iterations;
    fit.work.done += vertices;
    fit.work.run_done += vertices;
    reportStep(fit, run, r, 0.0);
  }
  // The contours moved: smooth away any crossing they made.
  if (fit.params.cleanup.untangle_passes > 0) {
    const UntangleReport again = untangleMesh(fit, intersections);
    result.untangled.final_triangles = again.final_triangles;
    result.untangled.passes += again.passes;
    result.untangled.initial_triangles = std::max(result.untangled.initial_triangles, again.initial_triangles);
  }
}

} // namespace detail
} // namespace pcl_simplex
