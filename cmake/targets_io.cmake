# Range-data input layer: Cyberware echo reader, scan merging, their tools and tests.
# Included by the top-level CMakeLists.txt after find_package(PCL ... io features filters).
# Owns: include/pcl_simplex/io, src/io, tools/pcl_cyberware2pcd.cpp,
#       tools/pcl_simplex_merge_scans.cpp, test/io, test/fuzz.

# ---------------------------------------------------------------------------
# Library
# ---------------------------------------------------------------------------
add_library(pcl_simplex_io
  ${PROJECT_SOURCE_DIR}/src/io/cyberware_echo.cpp
  ${PROJECT_SOURCE_DIR}/src/io/cyberware_echo_cloud.cpp
  ${PROJECT_SOURCE_DIR}/src/io/atomic_save.cpp
  ${PROJECT_SOURCE_DIR}/src/io/scan_merge.cpp
)
add_library(pcl_simplex::io ALIAS pcl_simplex_io)
set_target_properties(pcl_simplex_io PROPERTIES EXPORT_NAME io)
target_include_directories(pcl_simplex_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pcl_simplex_io PUBLIC cxx_std_17)
# PCL 1.13 has no PCL:: namespace. The public headers only need pcl_common (point types).
target_link_libraries(pcl_simplex_io
  PUBLIC pcl_common
  PRIVATE pcl_io pcl_filters pcl_features pcl_kdtree pcl_search)
pcl_simplex_set_warnings(pcl_simplex_io)
install(TARGETS pcl_simplex_io EXPORT pcl_simplexTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---------------------------------------------------------------------------
# Tools (land in build/bin through CMAKE_RUNTIME_OUTPUT_DIRECTORY)
# ---------------------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TOOLS)
  foreach(_io_tool pcl_cyberware2pcd pcl_simplex_merge_scans)
    add_executable(${_io_tool} ${PROJECT_SOURCE_DIR}/tools/${_io_tool}.cpp)
    # pcl_simplex_tool_io (tools/CMakeLists.txt): the option table and the output-path checks.
    target_link_libraries(${_io_tool} PRIVATE pcl_simplex_io pcl_simplex_tool_io pcl_common pcl_io)
    pcl_simplex_set_warnings(${_io_tool})
  endforeach()
  install(TARGETS pcl_cyberware2pcd pcl_simplex_merge_scans EXPORT pcl_simplexTargets
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---------------------------------------------------------------------------
# Tests (ctest -R '^io\.')
# ---------------------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TESTS)
  set(_io_test_defs
    PCL_SIMPLEX_SHARED_DATA_DIR="${PCL_SIMPLEX_SHARED_DATA_DIR}"
    PCL_SIMPLEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  add_executable(test_io_cyberware_echo ${PROJECT_SOURCE_DIR}/test/io/test_cyberware_echo.cpp)
  target_link_libraries(test_io_cyberware_echo PRIVATE
    pcl_simplex_io pcl_common pcl_kdtree GTest::gtest_main)
  target_compile_definitions(test_io_cyberware_echo PRIVATE ${_io_test_defs})
  pcl_simplex_set_warnings(test_io_cyberware_echo)
  gtest_discover_tests(test_io_cyberware_echo TEST_PREFIX "io." DISCOVERY_TIMEOUT 120)

  add_executable(test_io_scan_merge ${PROJECT_SOURCE_DIR}/test/io/test_scan_merge.cpp)
  target_link_libraries(test_io_scan_merge PRIVATE
    pcl_simplex_io pcl_common pcl_io pcl_kdtree GTest::gtest_main)
  target_compile_definitions(test_io_scan_merge PRIVATE ${_io_test_defs})
  pcl_simplex_set_warnings(test_io_scan_merge)
  gtest_discover_tests(test_io_scan_merge TEST_PREFIX "io." DISCOVERY_TIMEOUT 120)

  if(PCL_SIMPLEX_BUILD_TOOLS)
    add_executable(test_io_tools ${PROJECT_SOURCE_DIR}/test/io/test_io_tools.cpp)
    target_link_libraries(test_io_tools PRIVATE pcl_simplex_io pcl_common pcl_io GTest::gtest_main)
    target_compile_definitions(test_io_tools PRIVATE ${_io_test_defs}
      PCL_SIMPLEX_CYBERWARE2PCD="$<TARGET_FILE:pcl_cyberware2pcd>"
      PCL_SIMPLEX_MERGE_SCANS="$<TARGET_FILE:pcl_simplex_merge_scans>")
    add_dependencies(test_io_tools pcl_cyberware2pcd pcl_simplex_merge_scans)
    pcl_simplex_set_warnings(test_io_tools)
    gtest_discover_tests(test_io_tools TEST_PREFIX "io." DISCOVERY_TIMEOUT 120)
  endif()

  # The libFuzzer entry point, built with the normal compiler and replayed over the
  # regression corpus (the real fuzzing run is scripts/run_fuzz.sh, a separate clang build).
  add_executable(fuzz_cyberware_echo_replay
    ${PROJECT_SOURCE_DIR}/test/fuzz/fuzz_cyberware_echo.cpp
    ${PROJECT_SOURCE_DIR}/test/fuzz/replay_main.cpp
    ${PROJECT_SOURCE_DIR}/src/io/cyberware_echo.cpp)
  target_include_directories(fuzz_cyberware_echo_replay PRIVATE ${PROJECT_SOURCE_DIR}/include)
  pcl_simplex_set_warnings(fuzz_cyberware_echo_replay)
  add_test(NAME io.fuzz_corpus_replay
    COMMAND fuzz_cyberware_echo_replay ${PROJECT_SOURCE_DIR}/test/fuzz/corpus_cyberware)
endif()
