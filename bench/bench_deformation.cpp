// Throughput of one deformation iteration (geometry + internal + external force + update) at
// 2k, 8k, 32k and 128k vertices, on 100k points sampled on an ellipsoid (FLANN batch queries).
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/flann_closest_point.h>

#include <benchmark/benchmark.h>

#include <random>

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

void
BM_DeformationStep(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0)); // geodesic frequency: 20 n^2 vertices
  const bool attraction = state.range(1) != 0;
  static const pcl_simplex::FlannClosestPoint query(ellipsoidData());
  pcl_simplex::SimplexMesh mesh = pcl_simplex::geodesicSphere(n, 1.2);
  pcl_simplex::Deformer deformer(mesh);
  pcl_simplex::DeformationParams params;
  params.distance = 0.2;
  params.data_attraction = attraction ? 1.0 : 0.0;
  deformer.setParams(params);
  deformer.setData(&query);
  deformer.setDataPoints(&ellipsoidData());
  for (int i = 0; i < 20; ++i) // approach the data first, so the timed steps are typical
    deformer.step();
  for (auto _ : state)
    benchmark::DoNotOptimize(deformer.step());
  state.counters["vertices"] = static_cast<double>(mesh.numVertices());
  state.counters["vertex_iterations_per_s"] =
      benchmark::Counter(static_cast<double>(mesh.numVertices()), benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK(BM_DeformationStep)
    ->ArgNames({"n", "attraction"})
    ->Args({10, 0})
    ->Args({20, 0})
    ->Args({40, 0})
    ->Args({80, 0})
    ->Args({10, 1})
    ->Args({20, 1})
    ->Args({40, 1})
    ->Args({80, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
