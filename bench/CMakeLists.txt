# Google Benchmark targets (PCL_SIMPLEX_BUILD_BENCHMARKS=ON). The evaluation benchmark
# (pcl_simplex_bench_evaluate) is declared in cmake/targets_eval.cmake.
find_package(benchmark REQUIRED)
if(PCL_SIMPLEX_WITH_PCL)
  add_executable(pcl_simplex_bench_deformation bench_deformation.cpp)
  target_link_libraries(pcl_simplex_bench_deformation PRIVATE pcl_simplex benchmark::benchmark)
  pcl_simplex_set_warnings(pcl_simplex_bench_deformation)
endif()

# ITK's simplex mesh filter as a peer, in the same run (Debian: libinsighttoolkit5-dev); never a
# dependency of the library.
find_package(ITK QUIET COMPONENTS ITKDeformableMesh ITKMesh ITKImageGradient ITKSmoothing ITKCommon)
if(ITK_FOUND AND PCL_SIMPLEX_WITH_PCL)
  add_executable(pcl_simplex_bench_itk bench_itk_simplex.cpp)
  target_include_directories(pcl_simplex_bench_itk SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  target_link_libraries(pcl_simplex_bench_itk PRIVATE pcl_simplex ${ITK_LIBRARIES})
  message(STATUS "ITK ${ITK_VERSION}: building pcl_simplex_bench_itk")
else()
  message(STATUS "ITK not found: pcl_simplex_bench_itk is not built")
endif()
