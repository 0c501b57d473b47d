#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/noise.h>
#include <pcl_simplex/core/outliers.h>
#include <pcl_simplex/core/plane_start.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/subdivision.h>

#include "fit_stages.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace pcl_simplex {

namespace {

using detail::requireInRange;

void
requireIntInRange(int value, int lo, int hi, const char* name)
{
  if (value < lo || value > hi)
    throw InvalidInputError(std::string(name) + " = " + std::to_string(value) + ", expected " + std::to_string(lo) +
                            " to " + std::to_string(hi));
}

} // namespace

int
maxVerticesForData(double noise_ratio, int neighbors, std::size_t points)
{
  if (neighbors != 1 || !(noise_ratio > 0.0) || points == 0)
    return kBaseVertices;
  const double scaled = noise_ratio * std::sqrt(static_cast<double>(points) / kCurvedSamplePoints);
  const double curved = std::min(1.0, scaled / kCurvedSampleRatio);
  return static_cast<int>(std::lround(kBaseVertices * (1.0 + curved)));
}

void
ReconstructionParams::validate() const
{
  if (max_vertices != 0)
    requireIntInRange(max_vertices, 20, 50000000, "max vertices (0 = from the data)");
  requireInRange(data.outlier_factor, 0.0, 1e6, false, "outlier factor");
  if (data.outlier_factor != 0.0)
    checkIsolatedPointParameters(8, data.outlier_factor);
  requireIntInRange(data.neighbors, 0, 64, "neighbours");
  requireIntInRange(dynamics.iterations, 1, 1000000, "iterations");
  requireInRange(dynamics.convergence, 0.0, 1.0, true, "convergence");
  requireInRange(dynamics.attraction_max_edge, 0.0, 1e6, false, "attraction max edge");
  requireIntInRange(approach.initial_vertices, 20, 5000000, "initial vertices");
  approach.envelope.validate();
  requireIntInRange(approach.rigidity, 1, 64, "rigidity");
  requireIntInRange(levels.min_rigidity, 1, approach.rigidity, "min rigidity");
  requireInRange(levels.distance, 0.0, 1.0, true, "distance");
  requireInRange(approach.distance, 0.0, 10.0, true, "initial distance");
  if (approach.distance < levels.distance)
    throw InvalidInputError("initial distance = " + std::to_string(approach.distance) + ", expected >= distance (" +
                            std::to_string(levels.distance) + ")");
  requireInRange(adaptation.gamma, 0.0, 0.5, false, "gamma");
  requireIntInRange(adaptation.every, 1, 1000000, "adapt every");
  requireInRange(refinement.threshold, 0.0, 10.0, false, "refine");
  requireIntInRange(refinement.passes, 0, 1000, "refine passes");
  requireIntInRange(refinement.iterations, 1, 1000000, "refine iterations");
  requireInRange(refinement.noise_stop, 0.0, 100.0, false, "refine noise stop");
  requireInRange(coarsening.threshold, 0.0, 100.0, false, "coarsen");
  requireIntInRange(coarsening.cycles, 0, 1000, "coarsen cycles");
  requireInRange(coarsening.floor, 0.0, 1.0, true, "coarsen floor");
  if (!(coarsening.min_gain >= 0.0 && coarsening.min_gain < 1.0))
    throw InvalidInputError("coarsen min gain = " + std::to_string(coarsening.min_gain) + ", expected [0, 1)");
  requireIntInRange(cleanup.untangle_passes, 0, 100, "untangle passes");
  requireInRange(cleanup.open_missing, 0.0, 1000.0, false, "open missing");
  requireIntInRange(cleanup.contour_iterations, 0, 100000, "contour iterations");
  requireIntInRange(cleanup.min_region, 1, 1000000, "open min region");
  requireInRange(cleanup.void_ratio, 1.0, 1000.0, false, "open void ratio");
  requireIntInRange(threads, 0, 1024, "threads");
  DeformationParams d;
  d.alpha = dynamics.alpha;
  d.beta = dynamics.beta;
  d.damping = dynamics.damping;
  d.data_attraction = dynamics.data_attraction;
  d.validate();
}

int
sphereVertexCount(int vertices)
{
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(vertices / 20.0))));
  return 20 * n * n;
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

namespace {

/** The given mesh, else the shape asked for: the envelope of the data (when the data encloses no
  * volume, the sheet over the camera's directions for a pinhole range image, else a plane patch),
  * a sphere, a plane patch or a sheet. */
SimplexMesh
initialMesh(const detail::FitData& data, const ReconstructionParams& params, const ReconstructionInputs& inputs,
            ReconstructionResult& result, int threads)
{
  if (inputs.initial != nullptr)
    return *inputs.initial;
  const std::size_t budget = std::min(static_cast<std::size_t>(data.max_vertices), data.points.size());
  auto plane = [&]() {
    result.start = InitialShape::Plane;
    return planeOverPoints(data.points, static_cast<int>(std::max<std::size_t>(20, budget / 4)));
  };
  // A sheet over a pinhole camera's directions is fitted along its rays.
  auto sheet = [&]() {
    result.start = InitialShape::Sheet;
    SimplexMesh s = sheetOverPoints(data.points, static_cast<int>(std::max<std::size_t>(20, budget / 4)),
                                    inputs.viewpoint, &result.sheet);
    result.along_rays = result.sheet == SheetView::Sensor && inputs.pinhole_view;
    return s;
  };
  if (params.approach.start == InitialShape::Plane)
    return plane();
  if (params.approach.start == InitialShape::Sheet)
    return sheet();
  if (params.approach.start == InitialShape::Envelope) {
    EnvelopeParams ep = params.approach.envelope;
    ep.vertices = std::max(20, std::min(ep.vertices, data.max_vertices / 2));
    ep.threads = threads;
    result.envelope = buildEnvelope(data.points, data.spacing, ep);
    if (result.envelope.ok && result.envelope.mesh.numVertices() <= static_cast<std::size_t>(data.max_vertices)) {
      result.start = InitialShape::Envelope;
      SimplexMesh mesh = std::move(result.envelope.mesh);
      result.envelope.mesh = SimplexMesh();
      return mesh;
    }
    const bool encloses = result.envelope.ok;
    if (result.envelope.ok)
      result.envelope.reason = "the envelope keeps " + std::to_string(result.envelope.mesh.numVertices()) +
                               " vertices to hold its topology, above max vertices";
    result.envelope.ok = false;
    result.envelope.mesh = SimplexMesh();
    // Data that encloses no volume is a single view when the viewpoint sees nearly all of its points
    // (a pinhole range image is one): it starts from the sheet over the viewpoint's directions and
    // is fitted along its rays. Otherwise a height field over the principal plane starts from a
    // plane patch, and an open scan of a closed object (views merged around it, a hole where none
    // saw it: its far side behind its near side along that plane's normal, by the same share as
    // from a single viewpoint) from a sphere.
    if (!encloses) {
      if (inputs.pinhole_view || occludedShare(data.points, inputs.viewpoint) < kSingleViewOccludedShare) {
        SimplexMesh s = sheet();
        if (result.sheet == SheetView::Sensor) {
          result.along_rays = true;
          return s;
        }
      }
      const double layered = layeredShare(data.points);
      if (layered < kSingleViewOccludedShare)
        return plane();
      result.envelope.reason += "; " + std::to_string(static_cast<int>(std::lround(100.0 * layered))) +
                                " % of the points lie behind others along their principal plane's normal (an "
                                "open scan of a closed object, no height field)";
    }
  }
  result.start = InitialShape::Sphere;
  return enclosingSphere(data.points, params.approach.initial_vertices);
}

} // namespace

ReconstructionResult
reconstructSurface(const std::vector<Vec3>& input_points, const ReconstructionParams& params,
                   const ReconstructionInputs& inputs)
{
  params.validate();
  if (input_points.size() < kMinFitPoints)
    throw InvalidInputError("only " + std::to_string(input_points.size()) + " data points, expected at least " +
                            std::to_string(kMinFitPoints));
  const Bounds bounds = computeBounds(input_points);
  if (!(bounds.diagonal() > 0.0))
    throw InvalidInputError("the data has zero extent (all points coincide)");
  // max_vertices is an upper bound on the result, which never has fewer vertices than its start.
  if (params.max_vertices > 0 && inputs.initial != nullptr &&
      inputs.initial->numVertices() > static_cast<std::size_t>(params.max_vertices))
    throw InvalidInputError("the initial mesh has " + std::to_string(inputs.initial->numVertices()) +
                            " vertices, above max vertices = " + std::to_string(params.max_vertices));
  if (params.max_vertices > 0 && inputs.initial == nullptr &&
      sphereVertexCount(params.approach.initial_vertices) > params.max_vertices)
    throw InvalidInputError("initial vertices = " + std::to_string(params.approach.initial_vertices) +
                            " gives a sphere of " + std::to_string(sphereVertexCount(params.approach.initial_vertices)) +
                            " vertices, above max vertices = " + std::to_string(params.max_vertices));

  ReconstructionResult result;
  // One thread or all: timed on a short loop now, then on the deformation steps (thread_tuner.h).
  ThreadTuner tuner(params.threads);
  if (params.threads == 0)
    tuner.calibrate();
  const int threads = params.threads > 0 ? params.threads : tuner.best();
  const auto fit_start = std::chrono::steady_clock::now();
  auto clock = fit_start;
  const auto lap = [&](const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    result.stage_times.push_back({stage, std::chrono::duration<double>(now - clock).count()});
    clock = now;
  };
  bool cancelled = false;
  detail::FitData data = detail::prepareData(input_points, params, inputs, result, threads, fit_start, &cancelled);
  lap("data");
  if (cancelled) {
    result.cancelled = true;
    return result;
  }
  result.mesh = initialMesh(data, params, inputs, result, threads);
  // A sheet fitted along the rays cannot slide sideways: refined toward one vertex per point it
  // crumples between the samples and crosses itself (the Cyberware face's 26,460 points from
  // 21,700 vertices on), so its refinement keeps the base budget (its start, laid out for the
  // budget from the data, stays as it is).
  if (result.along_rays && params.max_vertices == 0)
    data.max_vertices = std::min(data.max_vertices, kBaseVertices);
  if (!detail::reportStartup(inputs, fit_start, "initial mesh built")) {
    result.mesh = SimplexMesh();
    result.cancelled = true;
    return result;
  }
  detail::FitContext fit(result.mesh, data, params, inputs.progress, tuner);
  fit.normal_line = inputs.normal_line;
  if (result.along_rays)
    fit.ray_origin = inputs.viewpoint;
  fit.started = fit_start;
  result.levels = fit.levels;
  result.vertex_budget = fit.budget;
  result.point_spacing = data.spacing;
  result.face_points = fit.facePoints();
  lap("start");

  if (result.start == InitialShape::Sheet)
    detail::openSheetGaps(fit);
  detail::approach(fit);
  lap("approach");
  detail::uniformLevels(fit);
  lap("uniform");
  detail::adaptAndRefine(fit, result);
  lap("adapt");
  detail::cleanUp(fit, inputs.intersections, result);
  lap("clean-up");

  result.iterations = fit.iterations;
  result.cancelled = fit.cancelled;
  result.mean_distance = fit.mean_distance;
  result.max_distance = fit.max_distance;
  return result;
}

} // namespace pcl_simplex
