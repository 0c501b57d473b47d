# Comparison tool pcl_simplex_compare (simplex vs PCL's Poisson, GP3, marching cubes Hoppe) and its
# end-to-end test. Included at the end of tools/CMakeLists.txt, where every needed target exists.
# Only the precompiled PCL instantiations (PointNormal) are used: no pcl/surface/impl headers.
get_filename_component(_cmp_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

if(TARGET pcl_simplex AND TARGET pcl_simplex_eval AND TARGET pcl_simplex_eval_io AND TARGET pcl_simplex_tool_io)
  add_executable(pcl_simplex_compare ${_cmp_root}/tools/pcl_simplex_compare.cpp)
  target_link_libraries(pcl_simplex_compare PRIVATE pcl_simplex pcl_simplex_eval_io pcl_simplex_eval
                        pcl_simplex_tool_io pcl_surface pcl_features pcl_search pcl_kdtree pcl_io pcl_common)
  if(TARGET pcl_simplex_render) # pictures DIR/<method>.png, side_by_side.png (cmake/targets_render.cmake)
    target_link_libraries(pcl_simplex_compare PRIVATE pcl_simplex_render)
    target_compile_definitions(pcl_simplex_compare PRIVATE PCL_SIMPLEX_HAVE_RENDER)
  endif()
  pcl_simplex_set_warnings(pcl_simplex_compare)
  install(TARGETS pcl_simplex_compare EXPORT pcl_simplexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  if(PCL_SIMPLEX_BUILD_TESTS)
    add_executable(test_compare_tool ${_cmp_root}/test/tools/test_compare_tool.cpp)
    target_link_libraries(test_compare_tool PRIVATE GTest::gtest_main)
    target_compile_definitions(test_compare_tool PRIVATE
      PCL_SIMPLEX_COMPARE_TOOL="$<TARGET_FILE:pcl_simplex_compare>"
      PCL_SIMPLEX_SAMPLE="${_cmp_root}/data/bunny_36k.pcd")
    add_dependencies(test_compare_tool pcl_simplex_compare)
    pcl_simplex_set_warnings(test_compare_tool)
    if(TARGET pcl_simplex_render)
      target_compile_definitions(test_compare_tool PRIVATE PCL_SIMPLEX_COMPARE_RENDERS)
      # Under xvfb-run the pictures must be written; without it they may be skipped (no display).
      find_program(PCL_SIMPLEX_XVFB_RUN xvfb-run DOC "xvfb-run, to give the rendering tests an X display")
      if(PCL_SIMPLEX_XVFB_RUN)
        set_property(TARGET test_compare_tool PROPERTY CROSSCOMPILING_EMULATOR "${PCL_SIMPLEX_XVFB_RUN};-a")
        target_compile_definitions(test_compare_tool PRIVATE PCL_SIMPLEX_EXPECT_PNG)
      endif()
    endif()
    gtest_discover_tests(test_compare_tool TEST_PREFIX "tool." DISCOVERY_TIMEOUT 120
                         PROPERTIES TIMEOUT 600)
  endif()
endif()
