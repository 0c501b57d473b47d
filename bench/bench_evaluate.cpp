// Google Benchmark of the evaluation metrics on two ~100k-triangle meshes, 200k samples per side.
#include <pcl_simplex/core/bvh.h>
#include <pcl_simplex/eval/evaluate.h>
#include <pcl_simplex/eval/sampling.h>

#include "test_meshes.h"

#include <benchmark/benchmark.h>

namespace eval = pcl_simplex::eval;
using pcl_simplex::TriangleMesh;

namespace {

// 224 x 224 x 2 = 100,352 triangles each; different tessellations and a bumpy surface, so the
// closest faces are not trivially corresponding ones.
const TriangleMesh&
reconstruction()
{
  static const TriangleMesh m = pcl_simplex::test::bumpyTorus(1.0, 0.35, 224, 224, 0.03, 7, 5);
  return m;
}

const TriangleMesh&
reference()
{
  static const TriangleMesh m = pcl_simplex::test::bumpyTorus(1.0, 0.35, 256, 196, 0.0, 0, 0);
  return m;
}

void
BM_CompareMeshes(benchmark::State& state)
{
  eval::EvaluationOptions options;
  options.samples = 200000;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const eval::MeshComparison c = eval::compareMeshes(reconstruction(), reference(), options);
    benchmark::DoNotOptimize(c.chamfer_l1);
  }
  state.counters["triangles"] = static_cast<double>(reconstruction().triangles.size());
  state.counters["queries"] = benchmark::Counter(2.0 * options.samples * state.iterations(),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CompareMeshes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void
BM_FullEvaluation(benchmark::State& state)
{
  // Distances + topology + self-intersections of the reconstruction.
  eval::EvaluationOptions options;
  options.samples = 200000;
  options.threads = static_cast<int>(state.range(0));
  eval::TopologyOptions topology;
  topology.threads = options.threads;
  for (auto _ : state) {
    const eval::EvaluationReport r =
        eval::evaluateReconstruction(reconstruction(), reference(), options, topology);
    benchmark::DoNotOptimize(r.topology.self_intersections.pairs);
  }
}
BENCHMARK(BM_FullEvaluation)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void
BM_Topology(benchmark::State& state)
{
  eval::TopologyOptions topology;
  topology.self_intersections = state.range(0) != 0;
  topology.threads = 2;
  for (auto _ : state) {
    const eval::TopologyReport r = eval::computeTopology(reconstruction(), topology);
    benchmark::DoNotOptimize(r.genus);
  }
}
BENCHMARK(BM_Topology)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void
BM_BuildBvh(benchmark::State& state)
{
  for (auto _ : state) {
    pcl_simplex::TriangleBvh bvh;
    bvh.build(reference());
    benchmark::DoNotOptimize(bvh.size());
  }
}
BENCHMARK(BM_BuildBvh)->Unit(benchmark::kMillisecond);

void
BM_Sampling(benchmark::State& state)
{
  for (auto _ : state) {
    const eval::SurfaceSamples s = eval::sampleSurface(reference(), 200000, 1, 1);
    benchmark::DoNotOptimize(s.points.data());
  }
}
BENCHMARK(BM_Sampling)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
