#include <pcl_simplex/core/border_points.h>
#include <pcl_simplex/core/bvh.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/eval/metrics.h>
#include <pcl_simplex/eval/sampling.h>

#include "../core/parallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

namespace pcl_simplex {
namespace eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kQueryChunk = 1024; // fixed chunking keeps results thread-count independent

double
secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/** Distances (absolute) and closest triangles of queries against bvh. */
void
queryAll(const TriangleBvh& bvh, const std::vector<Vec3>& queries, std::vector<double>& distances,
         std::vector<std::uint32_t>* closest, int threads)
{
  const std::size_t n = queries.size();
  distances.resize(n);
  if (closest)
    closest->resize(n);
  const std::int64_t chunks = static_cast<std::int64_t>((n + kQueryChunk - 1) / kQueryChunk);
#pragma omp parallel for schedule(dynamic, 4) num_threads(detail::threadCount(threads)) if (n > 4096)
  for (std::int64_t c = 0; c < chunks; ++c) {
    const std::size_t begin = static_cast<std::size_t>(c) * kQueryChunk;
    const std::size_t end = std::min(n, begin + kQueryChunk);
    std::uint32_t hint = ClosestPointResult::kNoTriangle;
    for (std::size_t i = begin; i < end; ++i) {
      const ClosestPointResult r =
          bvh.closestPoint(queries[i], std::numeric_limits<double>::infinity(), hint);
      hint = r.triangle;
      distances[i] = std::sqrt(r.squared_distance);
      if (closest)
        (*closest)[i] = r.triangle;
    }
  }
}

std::string
checkMesh(const TriangleMesh& mesh, const char* name)
{
  if (mesh.triangles.empty())
    return std::string(name) + " has no triangles";
  if (!isValidMesh(mesh))
    return std::string(name) + " has out-of-range vertex indices or non-finite coordinates";
  if (!(surfaceArea(mesh) > 0.0))
    return std::string(name) + " has zero surface area";
  return std::string();
}

/** One direction: samples of `from` against the index of `to`. */
struct OneSided
{
  std::vector<double> distances; // normalised
  double normal_sum = 0.0;
};

OneSided
oneSided(const TriangleMesh& from, const TriangleMesh& to, const TriangleBvh& to_index,
         std::size_t count, std::uint64_t seed, double inv_diag, int threads)
{
  OneSided out;
  const SurfaceSamples samples = sampleSurface(from, count, seed, threads);
  std::vector<std::uint32_t> closest;
  queryAll(to_index, samples.points, out.distances, &closest, threads);
  const std::int64_t n = static_cast<std::int64_t>(samples.points.size());
  double normal_sum = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : normal_sum)                               \
    num_threads(detail::threadCount(threads)) if (n > 20000)
  for (std::int64_t i = 0; i < n; ++i) {
    out.distances[i] *= inv_diag;
    const Vec3 a = faceNormal(from, samples.triangles[i]);
    const Vec3 b = faceNormal(to, closest[i]);
    normal_sum += std::abs(dot(a, b));
  }
  out.normal_sum = normal_sum;
  return out;
}

double
fractionWithin(const std::vector<double>& values, double tau)
{
  if (values.empty())
    return kNaN;
  std::size_t inside = 0;
  for (double v : values)
    inside += v <= tau ? 1 : 0;
  return static_cast<double>(inside) / static_cast<double>(values.size());
}

} // namespace

std::vector<double>
defaultFScoreThresholds()
{
  return {0.005, 0.01};
}

double
percentile(std::vector<double>& values, double q)
{
  if (values.empty())
    return kNaN;
  q = std::clamp(q, 0.0, 1.0);
  const double pos = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const double frac = pos - static_cast<double>(lo);
  std::nth_element(values.begin(), values.begin() + lo, values.end());
  const double v_lo = values[lo];
  if (frac == 0.0 || lo + 1 >= values.size())
    return v_lo;
  // The next order statistic is the minimum of the upper part.
  const double v_hi = *std::min_element(values.begin() + lo + 1, values.end());
  return v_lo + frac * (v_hi - v_lo);
}

DistanceStatistics
summarize(std::vector<double> values)
{
  DistanceStatistics s;
  s.count = values.size();
  if (values.empty()) {
    s.mean = s.rms = s.median = s.p95 = s.max = kNaN;
    return s;
  }
  double sum = 0.0, sum2 = 0.0, max = values.front();
  for (double v : values) {
    sum += v;
    sum2 += v * v;
    max = std::max(max, v);
  }
  const double n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum2 / n);
  s.max = max;
  s.p95 = percentile(values, 0.95);
  s.median = percentile(values, 0.5);
  return s;
}

bool
pointsToMeshDistances(const std::vector<Vec3>& queries, const TriangleMesh& mesh,
                      std::vector<double>& distances, std::vector<std::uint32_t>* closest_triangles,
                      int threads)
{
  if (!isValidMesh(mesh))
    return false;
  TriangleBvh bvh;
  bvh.build(mesh, nonDegenerateTriangles(mesh));
  if (bvh.empty())
    return false;
  queryAll(bvh, queries, distances, closest_triangles, threads);
  return true;
}

MeshComparison
compareMeshes(const TriangleMesh& reconstruction, const TriangleMesh& reference,
              const EvaluationOptions& options)
{
  const auto start = std::chrono::steady_clock::now();
  MeshComparison result;
  result.error = checkMesh(reconstruction, "reconstruction");
  if (result.error.empty())
    result.error = checkMesh(reference, "reference");
  if (result.error.empty() && options.samples == 0)
    result.error = "the number of samples must be positive";
  result.diagonal = boundingBox(reference).diagonal();
  if (result.error.empty() && !(result.diagonal > 0.0))
    result.error = "reference bounding box has zero diagonal";
  if (!result.error.empty()) {
    result.accuracy = result.completeness = result.chamfer_l1 = result.hausdorff = result.hd95 =
        result.normal_consistency = kNaN;
    return result;
  }
  const double inv_diag = 1.0 / result.diagonal;

  TriangleBvh reconstruction_index, reference_index;
  reconstruction_index.build(reconstruction, nonDegenerateTriangles(reconstruction));
  reference_index.build(reference, nonDegenerateTriangles(reference));

  const OneSided acc = oneSided(reconstruction, reference, reference_index, options.samples,
                                options.seed, inv_diag, options.threads);
  const OneSided comp = oneSided(reference, reconstruction, reconstruction_index, options.samples,
                                 options.seed + 1, inv_diag, options.threads);

  for (double tau : options.fscore_thresholds) {
    FScore f;
    f.threshold = tau;
    f.precision = fractionWithin(acc.distances, tau);
    f.recall = fractionWithin(comp.distances, tau);
    f.fscore = f.precision + f.recall > 0.0
                   ? 2.0 * f.precision * f.recall / (f.precision + f.recall)
                   : 0.0;
    result.fscores.push_back(f);
  }
  result.normal_consistency = 0.5 * acc.normal_sum / static_cast<double>(acc.distances.size()) +
                              0.5 * comp.normal_sum / static_cast<double>(comp.distances.size());
  result.reconstruction_to_reference = summarize(acc.distances);
  result.reference_to_reconstruction = summarize(comp.distances);
  const DistanceStatistics& a = result.reconstruction_to_reference;
  const DistanceStatistics& c = result.reference_to_reconstruction;
  result.accuracy = a.mean;
  result.completeness = c.mean;
  result.chamfer_l1 = 0.5 * (a.mean + c.mean);
  result.hausdorff = std::max(a.max, c.max);
  result.hd95 = std::max(a.p95, c.p95);
  result.valid = true;
  result.seconds = secondsSince(start);
  return result;
}

CloudDistance
cloudToMeshDistance(const std::vector<Vec3>& cloud, const TriangleMesh& mesh,
                    const EvaluationOptions& options)
{
  const auto start = std::chrono::steady_clock::now();
  CloudDistance result;
  result.error = checkMesh(mesh, "mesh");
  std::vector<Vec3> finite;
  finite.reserve(cloud.size());
  for (const Vec3& p : cloud)
    if (isFinite(p))
      finite.push_back(p);
  if (result.error.empty() && finite.empty())
    result.error = "the point cloud has no finite point";
  result.diagonal = boundingBox(finite).diagonal();
  if (result.error.empty() && !(result.diagonal > 0.0))
    result.error = "the point cloud's bounding box has zero diagonal";
  if (!result.error.empty()) {
    result.distance = summarize({});
    return result;
  }
  std::vector<double> distances;
  pointsToMeshDistances(finite, mesh, distances, nullptr, options.threads);
  const double inv_diag = 1.0 / result.diagonal;
  for (double& d : distances)
    d *= inv_diag;
  result.distance = summarize(std::move(distances));
  result.valid = true;
  result.seconds = secondsSince(start);
  return result;
}

namespace {

/** Distance from each query to the nearest of points, divided by diagonal. */
DistanceStatistics
nearestDistances(const std::vector<Vec3>& queries, const std::vector<Vec3>& points, double diagonal, int threads)
{
  const std::unique_ptr<ClosestPointQuery> index = makeRTreeClosestPoint(points);
  std::vector<Vec3> nearest(queries.size());
  std::vector<std::uint32_t> found(queries.size(), 0);
  index->nearestBatch(queries.data(), queries.size(), 1, std::numeric_limits<double>::infinity(), nearest.data(),
                      found.data(), threads);
  std::vector<double> d(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i)
    d[i] = found[i] ? norm(nearest[i] - queries[i]) / diagonal : std::numeric_limits<double>::infinity();
  return summarize(std::move(d));
}

} // namespace

BorderDistance
borderDistance(const std::vector<Vec3>& cloud, const TriangleMesh& mesh, int threads)
{
  BorderDistance result;
  result.error = checkMesh(mesh, "mesh");
  std::vector<Vec3> finite;
  for (const Vec3& p : cloud)
    if (isFinite(p))
      finite.push_back(p);
  result.diagonal = boundingBox(finite).diagonal();
  if (result.error.empty() && !(result.diagonal > 0.0))
    result.error = "the point cloud's bounding box has zero diagonal";
  if (!result.error.empty())
    return result;
  std::vector<Vec3> boundary, border;
  const std::vector<std::uint8_t> on_boundary = boundaryVertices(mesh);
  for (std::size_t v = 0; v < on_boundary.size(); ++v)
    if (on_boundary[v])
      boundary.push_back(mesh.points[v]);
  const std::vector<std::uint8_t> on_border = findBorderPoints(finite, kBorderNeighbors, kBorderRatio, threads);
  for (std::size_t i = 0; i < on_border.size(); ++i)
    if (on_border[i])
      border.push_back(finite[i]);
  result.boundary_vertices = boundary.size();
  result.border_points = border.size();
  result.spacing = medianPointSpacing(finite) / result.diagonal;
  if (boundary.empty())
    result.error = "the mesh has no boundary edge";
  else if (border.empty())
    result.error = "the point cloud has no border point";
  if (!result.error.empty())
    return result;
  result.boundary_to_border = nearestDistances(boundary, border, result.diagonal, threads);
  result.border_to_boundary = nearestDistances(border, boundary, result.diagonal, threads);
  result.valid = true;
  return result;
}

} // namespace eval
} // namespace pcl_simplex
