# O(1) closest data point on organized range data (Delingette 1994: project onto the image):
# cylindrical Cyberware echo grids and pinhole range images, their benchmark tool and tests.
# Included by the top-level CMakeLists.txt inside the PCL block, after targets_io.cmake
# (needs pcl_simplex_io, pcl_simplex_core and find_package(PCL ... kdtree search io)).
# Owns: include/pcl_simplex/io/organized_closest_point.h, include/pcl_simplex/io/organized_query_factory.h,
#       src/io/organized_closest_point.cpp, src/io/organized_query_factory.cpp,
#       tools/pcl_simplex_organized_bench.cpp, test/io/test_organized_closest_point.cpp.

if(NOT TARGET pcl_simplex_io OR NOT TARGET pcl_simplex_core)
  message(STATUS "pcl_simplex: organized closest point skipped (pcl_simplex_io/pcl_simplex_core missing)")
  return()
endif()

# ---------------------------------------------------------------------------
# Library
# ---------------------------------------------------------------------------
add_library(pcl_simplex_organized
  ${PROJECT_SOURCE_DIR}/src/io/organized_closest_point.cpp
  ${PROJECT_SOURCE_DIR}/src/io/organized_query_factory.cpp
)
add_library(pcl_simplex::organized ALIAS pcl_simplex_organized)
set_target_properties(pcl_simplex_organized PROPERTIES EXPORT_NAME organized)
target_include_directories(pcl_simplex_organized PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pcl_simplex_organized PUBLIC cxx_std_17)
# organized_closest_point.h is PCL-free; organized_query_factory.h needs pcl_common (point types).
target_link_libraries(pcl_simplex_organized
  PUBLIC pcl_simplex_core pcl_simplex_io pcl_common)
pcl_simplex_set_warnings(pcl_simplex_organized)
install(TARGETS pcl_simplex_organized EXPORT pcl_simplexTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---------------------------------------------------------------------------
# Tools (land in build/bin through CMAKE_RUNTIME_OUTPUT_DIRECTORY)
# ---------------------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TOOLS)
  add_executable(pcl_simplex_organized_bench ${PROJECT_SOURCE_DIR}/tools/pcl_simplex_organized_bench.cpp)
  # KdTree<PointXYZ> comes precompiled from pcl_search/pcl_kdtree (no kdtree_flann.hpp here).
  target_link_libraries(pcl_simplex_organized_bench PRIVATE
    pcl_simplex_organized pcl_simplex_io pcl_simplex_core pcl_simplex_tool_io pcl_common pcl_io pcl_kdtree
    pcl_search) # pcl_simplex_tool_io: tools/CMakeLists.txt (option table, the guarded cloud loader)
  target_compile_definitions(pcl_simplex_organized_bench PRIVATE
    PCL_SIMPLEX_DEFAULT_ECHO="${PCL_SIMPLEX_SHARED_DATA_DIR}/cyberware_fran/fran_cut")
  pcl_simplex_set_warnings(pcl_simplex_organized_bench)
  install(TARGETS pcl_simplex_organized_bench EXPORT pcl_simplexTargets
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------------------
# Tests (ctest -R '^io\.')
# ---------------------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TESTS)
  add_executable(test_io_organized_closest_point
    ${PROJECT_SOURCE_DIR}/test/io/test_organized_closest_point.cpp)
  target_link_libraries(test_io_organized_closest_point PRIVATE
    pcl_simplex_organized pcl_simplex_io pcl_simplex_core pcl_common pcl_io GTest::gtest_main)
  target_compile_definitions(test_io_organized_closest_point PRIVATE
    PCL_SIMPLEX_SHARED_DATA_DIR="${PCL_SIMPLEX_SHARED_DATA_DIR}"
    PCL_SIMPLEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  pcl_simplex_set_warnings(test_io_organized_closest_point)
  gtest_discover_tests(test_io_organized_closest_point TEST_PREFIX "io." DISCOVERY_TIMEOUT 120)
endif()

