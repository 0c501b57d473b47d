# Off-screen PNG pictures of meshes (VTK): library pcl_simplex_render (tools layer), tool
# pcl_simplex_render and its tests (render.*). Included at the end of tools/CMakeLists.txt, before
# targets_compare.cmake (the compare tool renders its meshes when this target exists).
# VTK comes from PCL's own find_package(VTK ...) (io/surface need it); it is only searched here
# when PCL did not bring the rendering modules.
get_filename_component(_render_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

set(_render_vtk_components RenderingCore RenderingOpenGL2 RenderingFreeType IOImage FiltersCore
                           CommonCore CommonDataModel CommonExecutionModel)
set(_render_vtk_targets)
foreach(_c IN LISTS _render_vtk_components)
  list(APPEND _render_vtk_targets VTK::${_c})
endforeach()

function(_pcl_simplex_render_have_vtk out)
  set(_ok TRUE)
  foreach(_t IN LISTS _render_vtk_targets)
    if(NOT TARGET ${_t})
      set(_ok FALSE)
    endif()
  endforeach()
  if(NOT COMMAND vtk_module_autoinit)
    set(_ok FALSE)
  endif()
  set(${out} ${_ok} PARENT_SCOPE)
endfunction()

_pcl_simplex_render_have_vtk(_render_have_vtk)
if(NOT _render_have_vtk)
  find_package(VTK QUIET COMPONENTS ${_render_vtk_components})
  _pcl_simplex_render_have_vtk(_render_have_vtk)
endif()
find_package(X11 QUIET)

if(NOT TARGET pcl_simplex_tool_io)
  message(STATUS "pcl_simplex_render: not built (needs PCL and the tools)")
elseif(NOT _render_have_vtk)
  message(STATUS "pcl_simplex_render: not built (VTK rendering modules ${_render_vtk_components} not found)")
elseif(NOT TARGET X11::X11)
  message(STATUS "pcl_simplex_render: not built (libX11 not found; needed to probe the display)")
else()
  add_library(pcl_simplex_render STATIC
    ${_render_root}/tools/render/mesh_render.cpp
    ${_render_root}/tools/render/display_check.cpp)
  target_include_directories(pcl_simplex_render PUBLIC ${_render_root}/tools)
  # The header only needs pcl::PolygonMesh; VTK and X11 stay private.
  target_link_libraries(pcl_simplex_render PUBLIC pcl_common
                        PRIVATE pcl_surface pcl_simplex_eval_io pcl_simplex_tool_cli ${_render_vtk_targets} X11::X11)
  # VTK's object factories (OpenGL render window, FreeType text) are registered by the sources
  # that include the VTK headers, i.e. in this library.
  vtk_module_autoinit(TARGETS pcl_simplex_render MODULES ${_render_vtk_targets})
  pcl_simplex_set_warnings(pcl_simplex_render)

  if(PCL_SIMPLEX_BUILD_TOOLS)
    add_executable(pcl_simplex_render_tool ${_render_root}/tools/pcl_simplex_render.cpp)
    set_target_properties(pcl_simplex_render_tool PROPERTIES OUTPUT_NAME pcl_simplex_render)
    target_link_libraries(pcl_simplex_render_tool PRIVATE pcl_simplex_render pcl_simplex_tool_io)
    pcl_simplex_set_warnings(pcl_simplex_render_tool)
    install(TARGETS pcl_simplex_render_tool EXPORT pcl_simplexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()

  if(PCL_SIMPLEX_BUILD_TESTS)
    # Tests that draw run through xvfb-run when it exists (ctest and the test discovery); without
    # it they use $DISPLAY, and skip (GTEST_SKIP, reported as "Skipped") when there is none.
    find_program(PCL_SIMPLEX_XVFB_RUN xvfb-run DOC "xvfb-run, to give the rendering tests an X display")
    add_executable(pcl_simplex_render_tests ${_render_root}/test/render/test_mesh_render.cpp)
    target_link_libraries(pcl_simplex_render_tests PRIVATE pcl_simplex_render VTK::IOImage VTK::CommonDataModel
                          GTest::gtest_main)
    target_compile_definitions(pcl_simplex_render_tests PRIVATE
      PCL_SIMPLEX_RENDER_TOOL="$<TARGET_FILE:pcl_simplex_render_tool>")
    add_dependencies(pcl_simplex_render_tests pcl_simplex_render_tool)
    pcl_simplex_set_warnings(pcl_simplex_render_tests)
    if(PCL_SIMPLEX_XVFB_RUN)
      set_property(TARGET pcl_simplex_render_tests PROPERTY CROSSCOMPILING_EMULATOR "${PCL_SIMPLEX_XVFB_RUN};-a")
    endif()
    gtest_discover_tests(pcl_simplex_render_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 120
                         PROPERTIES TIMEOUT 300)

    # The tool as a user runs it; no_display: an unset display gives the message, not VTK's abort.
    set(_render_tetra "${_render_root}/test/render/tetrahedron.ply")
    add_test(NAME render.tool.help COMMAND pcl_simplex_render_tool -h)
    add_test(NAME render.tool.no_output COMMAND pcl_simplex_render_tool "${_render_tetra}")
    add_test(NAME render.tool.missing_file
             COMMAND pcl_simplex_render_tool does_not_exist.ply -o ${PROJECT_BINARY_DIR}/render_missing.png)
    add_test(NAME render.tool.bad_size
             COMMAND pcl_simplex_render_tool "${_render_tetra}" -o ${PROJECT_BINARY_DIR}/render_bad.png -size 10,abc)
    set_tests_properties(render.tool.no_output render.tool.missing_file render.tool.bad_size
                         PROPERTIES WILL_FAIL TRUE)
    add_test(NAME render.tool.no_display
             COMMAND pcl_simplex_render_tool "${_render_tetra}" -o ${PROJECT_BINARY_DIR}/render_no_display.png)
    set_tests_properties(render.tool.no_display PROPERTIES ENVIRONMENT "DISPLAY="
                         PASS_REGULAR_EXPRESSION "no X display: DISPLAY is not set")
  endif()
endif()
