// Throughput of one deformation iteration (geometry + internal + external force + update) at 2k,
// 8k, 32k, 128k and 512k vertices, 1 and 2 threads, on 100k points sampled on an ellipsoid (FLANN
// batch queries), a geodesic sphere of radius 1.2 around it (mean gap to the data 0.20).
//
// Every size is timed at the same stage of a fit, not after the same number of steps: a step moves
// a vertex by at most a fixed share of its edge length, so a finer mesh needs more steps to close
// the same gap. After a fixed count it is earlier in its approach, more of its vertices have moved
// past the re-query tolerance (a share of the edge) and its queries start farther from the data,
// which costs a kd-tree more per query; timed that way, 128k vertices looked 2-3.6x slower per
// vertex than 32k. Two stages: "approach" (the mean distance to the data has fallen below 0.05, a
// quarter of the gap) and "near" (below 0.01, about the data's point spacing of 0.012, where a fit
// spends most of its steps).
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/flann_closest_point.h>

#include <benchmark/benchmark.h>

#include <map>
#include <random>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace {

const std::vector<pcl_simplex::Vec3>&
ellipsoidData()
{
  static const std::vector<pcl_simplex::Vec3> points = [] {
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<pcl_simplex::Vec3> p;
    for (int i = 0; i < 100000; ++i) {
      const pcl_simplex::Vec3 u = pcl_simplex::normalized({g(rng), g(rng), g(rng)});
      p.push_back({1.5 * u.x, 1.0 * u.y, 0.8 * u.z});
    }
    return p;
  }();
  return points;
}

const pcl_simplex::FlannClosestPoint&
ellipsoidIndex()
{
  static const pcl_simplex::FlannClosestPoint query(ellipsoidData());
  return query;
}

pcl_simplex::DeformationParams
benchParams(bool attraction, int threads)
{
  pcl_simplex::DeformationParams params;
  params.distance = 0.2;
  params.data_attraction = attraction ? 1.0 : 0.0;
  params.threads = threads;
  return params;
}

/** The geodesic sphere of frequency n deformed until its mean distance to the data is below
  * `until` (with solver state: velocities are mesh properties), computed once per case. */
const pcl_simplex::SimplexMesh&
approached(int n, bool attraction, double until, std::size_t& steps)
{
  static std::map<std::tuple<int, bool, double>, std::pair<pcl_simplex::SimplexMesh, std::size_t>> cache;
  const auto key = std::make_tuple(n, attraction, until);
  auto it = cache.find(key);
  if (it == cache.end()) {
    pcl_simplex::SimplexMesh mesh = pcl_simplex::geodesicSphere(n, 1.2);
    std::size_t count = 0;
    {
      pcl_simplex::Deformer deformer(mesh);
      deformer.setParams(benchParams(attraction, 2));
      deformer.setData(&ellipsoidIndex());
      deformer.setDataPoints(&ellipsoidData());
      for (;;) {
        const pcl_simplex::StepReport r = deformer.step();
        ++count;
        if (r.data_found > 0 && r.mean_data_distance < until)
          break;
        if (count > 5000)
          throw std::runtime_error("the mesh did not approach the data");
      }
    }
    it = cache.emplace(key, std::make_pair(std::move(mesh), count)).first;
  }
  steps = it->second.second;
  return it->second.first;
}

void
BM_DeformationStep(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0)); // geodesic frequency: 20 n^2 vertices
  const int threads = static_cast<int>(state.range(1));
  const bool near = state.range(2) != 0;
  const bool attraction = state.range(3) != 0;
  std::size_t warmup = 0;
  pcl_simplex::SimplexMesh mesh = approached(n, attraction, near ? 0.01 : 0.05, warmup);
  pcl_simplex::Deformer deformer(mesh);
  deformer.setParams(benchParams(attraction, threads));
  deformer.setData(&ellipsoidIndex());
  deformer.setDataPoints(&ellipsoidData());
  deformer.step(); // a new Deformer looks up every target once: not a typical step
  double requeried = 0.0, distance = 0.0;
  for (auto _ : state) {
    const pcl_simplex::StepReport r = deformer.step();
    requeried += static_cast<double>(r.requeried);
    distance += r.mean_data_distance;
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["vertices"] = static_cast<double>(mesh.numVertices());
  state.counters["warmup_steps"] = static_cast<double>(warmup);
  state.counters["requeried_share"] = requeried / (steps * static_cast<double>(mesh.numVertices()));
  state.counters["mean_distance"] = distance / steps;
  state.counters["seconds_per_vertex_iteration"] =
      benchmark::Counter(static_cast<double>(mesh.numVertices()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["vertex_iterations_per_s"] =
      benchmark::Counter(static_cast<double>(mesh.numVertices()), benchmark::Counter::kIsIterationInvariantRate);
}

void
sizes(benchmark::internal::Benchmark* b)
{
  for (int attraction : {0, 1})
    for (int near : {0, 1})
      for (int threads : {1, 2})
        for (int n : {10, 20, 40, 80, 160})
          b->Args({n, threads, near, attraction});
}

} // namespace

BENCHMARK(BM_DeformationStep)
    ->ArgNames({"n", "threads", "near", "attraction"})
    ->Apply(sizes)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
