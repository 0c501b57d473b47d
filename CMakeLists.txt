cmake_minimum_required(VERSION 3.16)
# C is enabled on purpose: Debian's VTK (loaded by PCL's io/surface components) needs MPI::MPI_C.
project(pcl_simplex VERSION 0.1.0 LANGUAGES C CXX)

option(PCL_SIMPLEX_WITH_PCL "Build the PCL adapter, the tools and the PCL tests" ON)
option(PCL_SIMPLEX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PCL_SIMPLEX_BUILD_TOOLS "Build the command-line tools" ON)
option(PCL_SIMPLEX_BUILD_BENCHMARKS "Build the Google Benchmark targets" OFF)
option(PCL_SIMPLEX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PCL_SIMPLEX_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Every executable in build/bin, every library in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

include(GNUInstallDirs)
include(cmake/pcl_simplex_warnings.cmake)

if(PCL_SIMPLEX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP)
find_package(Boost 1.71 REQUIRED) # header-only parts (Boost.Geometry R-tree in the core)
find_package(Eigen3 3.3 REQUIRED NO_MODULE) # header-only, inside the core's sources (not its headers)

# Real third-party data (read-only) beside the repository; tests skip what is missing.
set(PCL_SIMPLEX_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared third-party data sets (stanford_bunny, cyberware_fran, ...)")

if(PCL_SIMPLEX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# ---------------------------------------------------------------------------
# PCL-free core: mesh connectivity, geometry, forces, topology operators.
# ---------------------------------------------------------------------------
add_subdirectory(src/core)

# ---------------------------------------------------------------------------
# PCL adapter, tools (need PCL).
# ---------------------------------------------------------------------------
if(PCL_SIMPLEX_WITH_PCL)
  # Only common/kdtree/search are exported to consumers (no VTK for them); surface/io are
  # needed by the adapter header (SurfaceReconstruction) and the tools.
  find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search surface io features filters)
  # Mesh evaluation (PCL-free metrics on the core's types, their PCL readers and tool).
  include(cmake/targets_eval.cmake)
  add_subdirectory(src/pcl)
  # Optional component fragments (each owns its own sources and tests).
  option(PCL_SIMPLEX_WITH_IO "Build the range-data readers and tools (Cyberware, scan merging)" ON)
  if(PCL_SIMPLEX_WITH_IO)
    include(cmake/targets_io.cmake OPTIONAL)
    include(cmake/targets_organized.cmake OPTIONAL)
  endif()
  option(PCL_SIMPLEX_WITH_VOLUME "Build the volume-image reader and tools (VTK readers, flying edges)" ON)
  if(PCL_SIMPLEX_WITH_VOLUME)
    include(cmake/targets_volume.cmake OPTIONAL)
  endif()
endif()

if(PCL_SIMPLEX_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(PCL_SIMPLEX_BUILD_TESTS)
  add_subdirectory(test)
endif()

if(PCL_SIMPLEX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------
# Install and export: find_package(pcl_simplex) -> pcl_simplex::core, pcl_simplex::pcl_simplex
# ---------------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/pcl_simplex DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pcl_simplexTargets NAMESPACE pcl_simplex::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_simplex)
set(PCL_SIMPLEX_CONFIG_WITH_PCL ${PCL_SIMPLEX_WITH_PCL})
configure_package_config_file(cmake/pcl_simplexConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pcl_simplexConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_simplex)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pcl_simplexConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pcl_simplexConfig.cmake
              ${PROJECT_BINARY_DIR}/pcl_simplexConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_simplex)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/pcl_simplex)
