# Google Benchmark targets (PCL_SIMPLEX_BUILD_BENCHMARKS=ON). The evaluation benchmark
# (pcl_simplex_bench_evaluate) is declared in cmake/targets_eval.cmake.
find_package(benchmark REQUIRED)
if(PCL_SIMPLEX_WITH_PCL)
  add_executable(pcl_simplex_bench_deformation bench_deformation.cpp)
  target_link_libraries(pcl_simplex_bench_deformation PRIVATE pcl_simplex benchmark::benchmark)
  pcl_simplex_set_warnings(pcl_simplex_bench_deformation)
endif()
