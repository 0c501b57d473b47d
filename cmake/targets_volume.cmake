# Volume images (CT, MR) through VTK's readers: library pcl_simplex_volume_io (the core's
# VolumeImage from .nhdr/.nrrd, .mhd/.mha, .vti), tools pcl_simplex_volume (the fit of an
# iso-surface or edges) and pcl_simplex_flying_edges (VTK's iso-surface, the reference of
# scripts/bench_volume.sh), and their tests (volume.*). The image force itself is in the PCL-free
# core (core/image_force.h). Included from the top-level CMakeLists.txt after find_package(PCL ...);
# the tools write meshes with tools/tool_io (target pcl_simplex_tool_io, defined in tools/).
# Owns: include/pcl_simplex/volume, src/volume, tools/pcl_simplex_volume.cpp,
#       tools/pcl_simplex_flying_edges.cpp, test/volume.
get_filename_component(_volume_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

set(_volume_vtk_components IOImage IOXML ImagingCore FiltersCore CommonCore CommonDataModel
                           CommonExecutionModel CommonMath metaio)
find_package(VTK QUIET COMPONENTS ${_volume_vtk_components})
set(_volume_vtk_targets)
foreach(_c IN LISTS _volume_vtk_components)
  if(NOT TARGET VTK::${_c})
    message(STATUS "volume images: not built (VTK module ${_c} not found)")
    return()
  endif()
  list(APPEND _volume_vtk_targets VTK::${_c})
endforeach()

# ---- Reader (not exported: it would give every consumer a VTK dependency) ----------------------
add_library(pcl_simplex_volume_io STATIC ${_volume_root}/src/volume/volume_reader.cpp)
target_include_directories(pcl_simplex_volume_io PUBLIC $<BUILD_INTERFACE:${_volume_root}/include>)
target_link_libraries(pcl_simplex_volume_io PUBLIC pcl_simplex_core PRIVATE ${_volume_vtk_targets})
vtk_module_autoinit(TARGETS pcl_simplex_volume_io MODULES ${_volume_vtk_targets})
pcl_simplex_set_warnings(pcl_simplex_volume_io)

# ---- Tools --------------------------------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TOOLS)
  add_executable(pcl_simplex_volume ${_volume_root}/tools/pcl_simplex_volume.cpp)
  target_link_libraries(pcl_simplex_volume PRIVATE pcl_simplex_volume_io pcl_simplex pcl_simplex_tool_io)
  pcl_simplex_set_warnings(pcl_simplex_volume)

  add_executable(pcl_simplex_flying_edges ${_volume_root}/tools/pcl_simplex_flying_edges.cpp)
  target_link_libraries(pcl_simplex_flying_edges PRIVATE pcl_simplex_volume_io pcl_simplex_tool_io pcl_io
                        ${_volume_vtk_targets})
  vtk_module_autoinit(TARGETS pcl_simplex_flying_edges MODULES ${_volume_vtk_targets})
  pcl_simplex_set_warnings(pcl_simplex_flying_edges)
  install(TARGETS pcl_simplex_volume pcl_simplex_flying_edges EXPORT pcl_simplexTargets
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- Tests (ctest -R '^volume\.') ---------------------------------------------------------------
if(PCL_SIMPLEX_BUILD_TESTS)
  add_executable(test_volume_reader ${_volume_root}/test/volume/test_volume_reader.cpp)
  target_link_libraries(test_volume_reader PRIVATE pcl_simplex_volume_io ${_volume_vtk_targets} GTest::gtest_main)
  target_compile_definitions(test_volume_reader PRIVATE
    PCL_SIMPLEX_SHARED_DATA_DIR="${PCL_SIMPLEX_SHARED_DATA_DIR}")
  vtk_module_autoinit(TARGETS test_volume_reader MODULES ${_volume_vtk_targets})
  pcl_simplex_set_warnings(test_volume_reader)
  gtest_discover_tests(test_volume_reader TEST_PREFIX "volume." DISCOVERY_TIMEOUT 120)

  if(PCL_SIMPLEX_BUILD_TOOLS)
    add_executable(test_volume_tools ${_volume_root}/test/volume/test_volume_tools.cpp)
    target_link_libraries(test_volume_tools PRIVATE GTest::gtest_main)
    target_compile_definitions(test_volume_tools PRIVATE
      PCL_SIMPLEX_SHARED_DATA_DIR="${PCL_SIMPLEX_SHARED_DATA_DIR}"
      PCL_SIMPLEX_VOLUME_TOOL="$<TARGET_FILE:pcl_simplex_volume>"
      PCL_SIMPLEX_FLYING_EDGES_TOOL="$<TARGET_FILE:pcl_simplex_flying_edges>")
    add_dependencies(test_volume_tools pcl_simplex_volume pcl_simplex_flying_edges)
    pcl_simplex_set_warnings(test_volume_tools)
    gtest_discover_tests(test_volume_tools TEST_PREFIX "volume." DISCOVERY_TIMEOUT 120)
  endif()
endif()
