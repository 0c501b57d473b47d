# Mesh evaluation: library pcl_simplex_eval (PCL-free metrics), pcl_simplex_eval_io (PCL readers),
# tool pcl_simplex_evaluate, tests (eval.*) and benchmark pcl_simplex_bench_evaluate.
# Included from the top-level CMakeLists.txt after find_package(PCL ...) and after the core
# (target pcl_simplex_core, whose types, BVH and self-intersection search the metrics use). Paths
# are relative to this file.
get_filename_component(_eval_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

# ---- PCL-free metrics -------------------------------------------------------------------------
add_library(pcl_simplex_eval
  ${_eval_root}/src/eval/sampling.cpp
  ${_eval_root}/src/eval/metrics.cpp
  ${_eval_root}/src/eval/topology.cpp
  ${_eval_root}/src/eval/evaluate.cpp
  ${_eval_root}/src/eval/report.cpp
)
add_library(pcl_simplex::eval ALIAS pcl_simplex_eval)
set_target_properties(pcl_simplex_eval PROPERTIES EXPORT_NAME eval)
target_include_directories(pcl_simplex_eval PUBLIC
  $<BUILD_INTERFACE:${_eval_root}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(pcl_simplex_eval PUBLIC cxx_std_17)
target_link_libraries(pcl_simplex_eval PUBLIC pcl_simplex_core)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_simplex_eval PRIVATE OpenMP::OpenMP_CXX)
endif()
pcl_simplex_set_warnings(pcl_simplex_eval)

# ---- PCL readers (PolygonMesh / PCLPointCloud2 -> TriangleMesh / points) ------------------------
add_library(pcl_simplex_eval_io ${_eval_root}/src/eval/mesh_loading.cpp)
add_library(pcl_simplex::eval_io ALIAS pcl_simplex_eval_io)
set_target_properties(pcl_simplex_eval_io PROPERTIES EXPORT_NAME eval_io)
target_link_libraries(pcl_simplex_eval_io PUBLIC pcl_simplex_eval PRIVATE pcl_common pcl_io)
pcl_simplex_set_warnings(pcl_simplex_eval_io)

install(TARGETS pcl_simplex_eval pcl_simplex_eval_io EXPORT pcl_simplexTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- Tool -------------------------------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TOOLS)
  add_executable(pcl_simplex_evaluate ${_eval_root}/tools/pcl_simplex_evaluate.cpp)
  target_link_libraries(pcl_simplex_evaluate PRIVATE pcl_simplex_eval_io pcl_simplex_eval
                        pcl_simplex_tool_io pcl_common pcl_io) # tool_io: tools/CMakeLists.txt
  pcl_simplex_set_warnings(pcl_simplex_evaluate)
  install(TARGETS pcl_simplex_evaluate EXPORT pcl_simplexTargets
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- Tests ------------------------------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TESTS)
  # PCL-free unit tests: sampling, metrics, topology report (the BVH, point-triangle distance and
  # self-intersection search are tested with the core, test/core).
  add_executable(pcl_simplex_eval_tests
    ${_eval_root}/test/core/test_meshes.cpp
    ${_eval_root}/test/eval/metrics_test.cpp
    ${_eval_root}/test/eval/topology_test.cpp
  )
  target_include_directories(pcl_simplex_eval_tests PRIVATE ${_eval_root}/test/core)
  target_link_libraries(pcl_simplex_eval_tests PRIVATE pcl_simplex_eval GTest::gtest_main)
  pcl_simplex_set_warnings(pcl_simplex_eval_tests)
  gtest_discover_tests(pcl_simplex_eval_tests TEST_PREFIX "eval." DISCOVERY_TIMEOUT 120)

  # Loading through PCL, and the bunny cross-check on the shared data (skipped when absent).
  add_executable(pcl_simplex_eval_io_tests ${_eval_root}/test/core/test_meshes.cpp
                                         ${_eval_root}/test/eval/mesh_loading_test.cpp)
  target_include_directories(pcl_simplex_eval_io_tests PRIVATE ${_eval_root}/test/core)
  target_compile_definitions(pcl_simplex_eval_io_tests PRIVATE
    PCL_SIMPLEX_SHARED_DATA_DIR="${PCL_SIMPLEX_SHARED_DATA_DIR}")
  target_link_libraries(pcl_simplex_eval_io_tests PRIVATE pcl_simplex_eval_io pcl_simplex_eval
                        GTest::gtest_main)
  pcl_simplex_set_warnings(pcl_simplex_eval_io_tests)
  gtest_discover_tests(pcl_simplex_eval_io_tests TEST_PREFIX "eval." DISCOVERY_TIMEOUT 120)

  if(PCL_SIMPLEX_BUILD_TOOLS)
    # Command line: help succeeds, bad usage fails with a message, a real run prints JSON.
    add_test(NAME eval.tool.help COMMAND pcl_simplex_evaluate -h)
    add_test(NAME eval.tool.no_arguments COMMAND pcl_simplex_evaluate)
    add_test(NAME eval.tool.missing_file
             COMMAND pcl_simplex_evaluate does_not_exist.ply does_not_exist_either.ply)
    add_test(NAME eval.tool.bad_samples COMMAND pcl_simplex_evaluate a.ply b.ply -samples -3)
    add_test(NAME eval.tool.unknown_option COMMAND pcl_simplex_evaluate a.ply b.ply -frobnicate)
    add_test(NAME eval.tool.border_without_cloud COMMAND pcl_simplex_evaluate a.ply b.ply -border)
    set_tests_properties(eval.tool.border_without_cloud PROPERTIES
      PASS_REGULAR_EXPRESSION "-border needs -cloud")
    set_tests_properties(eval.tool.no_arguments eval.tool.missing_file eval.tool.bad_samples
                         eval.tool.unknown_option PROPERTIES WILL_FAIL TRUE)
    set(_eval_bunny "${PCL_SIMPLEX_SHARED_DATA_DIR}/stanford_bunny/reconstruction")
    if(EXISTS "${_eval_bunny}/bun_zipper_res2.ply")
      add_test(NAME eval.tool.bunny_json
               COMMAND pcl_simplex_evaluate "${_eval_bunny}/bun_zipper_res2.ply"
                       "${_eval_bunny}/bun_zipper.ply" -samples 20000 -json)
      set_tests_properties(eval.tool.bunny_json PROPERTIES
        PASS_REGULAR_EXPRESSION "\\{\"mode\": \"mesh_to_mesh\".*\"chamfer_l1\": [0-9.e-]+.*\\}")
    endif()
  endif()
endif()

# ---- Benchmark (bench/CMakeLists.txt is not ours: the target is defined here) ---------------------
if(PCL_SIMPLEX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(pcl_simplex_bench_evaluate ${_eval_root}/bench/bench_evaluate.cpp
                                            ${_eval_root}/test/core/test_meshes.cpp)
  target_include_directories(pcl_simplex_bench_evaluate PRIVATE ${_eval_root}/test/core)
  target_link_libraries(pcl_simplex_bench_evaluate PRIVATE pcl_simplex_eval benchmark::benchmark)
  pcl_simplex_set_warnings(pcl_simplex_bench_evaluate)
endif()
