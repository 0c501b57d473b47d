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
  core/test_border_query.cpp
  core/test_point_grid.cpp
  core/test_outliers.cpp
  core/test_noise.cpp
  core/test_face_residual.cpp
  core/test_neighbor_cache.cpp
  core/test_properties.cpp
  core/test_envelope.cpp
  core/test_topology_cut.cpp
  core/test_thread_tuner.cpp
  core/test_plane_start.cpp
  core/test_along_rays.cpp
  core/test_untangle.cpp
  core/test_meshes.cpp
  core/test_point_triangle.cpp
  core/test_bvh.cpp
  core/test_self_intersection.cpp
  core/test_image_force.cpp
  core/test_parts_model.cpp
)
target_link_libraries(test_core PRIVATE pcl_simplex_core GTest::gtest_main)
# The internal headers of src/ too: some tests check the core's private parts.
target_include_directories(test_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
pcl_simplex_set_warnings(test_core)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 120)

# The tools' command-line layer: option table, output paths, clean-up on interruption (PCL-free).
if(PCL_SIMPLEX_BUILD_TOOLS)
  add_executable(test_tool_options tools/test_tool_options.cpp)
  target_link_libraries(test_tool_options PRIVATE pcl_simplex_tool_cli GTest::gtest_main)
  pcl_simplex_set_warnings(test_tool_options)
  gtest_discover_tests(test_tool_options TEST_PREFIX "tool." DISCOVERY_TIMEOUT 120)
endif()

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

    # The other tools as a user runs them (the ones built in this configuration).
    add_executable(test_tools_cli tools/test_tools_cli.cpp)
    target_link_libraries(test_tools_cli PRIVATE pcl_common pcl_io GTest::gtest_main)
    target_compile_definitions(test_tools_cli PRIVATE
      PCL_SIMPLEX_SHARED_DATA_DIR="${PCL_SIMPLEX_SHARED_DATA_DIR}"
      PCL_SIMPLEX_FIGURE2_CUBE="$<TARGET_FILE:pcl_simplex_figure2_cube>"
      PCL_SIMPLEX_EVALUATE="$<TARGET_FILE:pcl_simplex_evaluate>"
      PCL_SIMPLEX_SPHERE_INFO="$<TARGET_FILE:pcl_simplex_sphere_info>")
    add_dependencies(test_tools_cli pcl_simplex_figure2_cube pcl_simplex_evaluate pcl_simplex_sphere_info)
    foreach(_tool pcl_simplex_perturb pcl_simplex_organized_bench pcl_simplex_fit_echo pcl_simplex_render_tool)
      if(TARGET ${_tool})
        string(TOUPPER ${_tool} _define)
        string(REPLACE "PCL_SIMPLEX_" "" _define ${_define})
        target_compile_definitions(test_tools_cli PRIVATE PCL_SIMPLEX_${_define}="$<TARGET_FILE:${_tool}>")
        add_dependencies(test_tools_cli ${_tool})
      endif()
    endforeach()
    pcl_simplex_set_warnings(test_tools_cli)
    gtest_discover_tests(test_tools_cli TEST_PREFIX "tool." DISCOVERY_TIMEOUT 120)

    # The shared loaders and writer of the tools (tools/tool_io).
    add_executable(test_tool_io tools/test_tool_io.cpp)
    target_link_libraries(test_tool_io PRIVATE pcl_simplex_tool_io GTest::gtest_main)
    pcl_simplex_set_warnings(test_tool_io)
    gtest_discover_tests(test_tool_io TEST_PREFIX "tool." DISCOVERY_TIMEOUT 120)
  endif()
endif()

if(PCL_SIMPLEX_WITH_PCL)
  # find_package(pcl_simplex) from the install tree, in a separate CMake project.
  add_test(NAME consumer_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer_test -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer_package PROPERTIES TIMEOUT 600)
endif()
