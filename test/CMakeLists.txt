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
)
target_link_libraries(test_core PRIVATE pcl_simplex_core GTest::gtest_main)
target_include_directories(test_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
pcl_simplex_set_warnings(test_core)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 120)
