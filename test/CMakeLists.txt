# Core tests: no PCL, fast to compile; also built with ASan/UBSan in CI.
add_executable(test_core
  core/test_simplex_mesh.cpp
  core/test_validation.cpp
  core/test_builders.cpp
  core/test_geometry.cpp
  core/test_triangulation.cpp
  core/test_topology_operators.cpp
  core/test_adaptation.cpp
  core/test_deformation.cpp
  core/test_missing_data.cpp
  core/test_outliers.cpp
  core/test_noise.cpp
  core/test_properties.cpp
  core/test_untangle.cpp
  core/test_meshes.cpp
  core/test_point_triangle.cpp
  core/test_bvh.cpp
  core/test_self_intersection.cpp
  core/test_image_force.cpp
)
target_link_libraries(test_core PRIVATE pcl_simplex_core GTest::gtest_main)
target_include_directories(test_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
pcl_simplex_set_warnings(test_core)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 120)

if(PCL_SIMPLEX_WITH_PCL)
  # The adapter: the only test TU that pays for PCL's headers.
  add_executable(test_pcl_adapter pcl/test_simplex_mesh_reconstruction.cpp)
  target_link_libraries(test_pcl_adapter PRIVATE pcl_simplex pcl_search GTest::gtest_main)
  target_compile_definitions(test_pcl_adapter PRIVATE PCL_SIMPLEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  pcl_simplex_set_warnings(test_pcl_adapter)
  gtest_discover_tests(test_pcl_adapter TEST_PREFIX "pcl." DISCOVERY_TIMEOUT 120)

  # The reconstruct tool, run as a user would (exit codes, no output on failure).
  if(PCL_SIMPLEX_BUILD_TOOLS)
    add_executable(test_reconstruct_tool tools/test_reconstruct_tool.cpp)
    target_link_libraries(test_reconstruct_tool PRIVATE GTest::gtest_main)
    target_compile_definitions(test_reconstruct_tool PRIVATE
      PCL_SIMPLEX_TOOL="$<TARGET_FILE:pcl_simplex_reconstruct>"
      PCL_SIMPLEX_SAMPLE="${PROJECT_SOURCE_DIR}/data/bunny_36k.pcd")
    add_dependencies(test_reconstruct_tool pcl_simplex_reconstruct)
    pcl_simplex_set_warnings(test_reconstruct_tool)
    gtest_discover_tests(test_reconstruct_tool TEST_PREFIX "tool." DISCOVERY_TIMEOUT 120)
  endif()
endif()

if(PCL_SIMPLEX_WITH_PCL)
  # find_package(pcl_simplex) from the install tree, in a separate CMake project.
  add_test(NAME consumer_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer_test -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer_package PROPERTIES TIMEOUT 600)
endif()
