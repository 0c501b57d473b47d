# Command-line layer of every tool (PCL-free): the option table (help, strict parsing, ranges),
# output-path checks, clean-up on SIGINT/SIGTERM. number_parsing.h is src/io's strict parser.
add_library(pcl_simplex_tool_cli STATIC options.cpp tool_paths.cpp interrupt.cpp)
target_include_directories(pcl_simplex_tool_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
pcl_simplex_set_warnings(pcl_simplex_tool_cli)

# Core-only demo: prints the geometry statistics of a geodesic sphere.
add_executable(pcl_simplex_sphere_info pcl_simplex_sphere_info.cpp)
target_link_libraries(pcl_simplex_sphere_info PRIVATE pcl_simplex_core pcl_simplex_tool_cli)
pcl_simplex_set_warnings(pcl_simplex_sphere_info)
install(TARGETS pcl_simplex_sphere_info EXPORT pcl_simplexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(PCL_SIMPLEX_WITH_PCL)
  # Shared tool helpers (PCL io; compiled once): the guarded cloud and mesh loaders (coordinates of
  # any numeric type through eval::pointsFromCloud), atomic mesh writing, pcl::console arguments.
  add_library(pcl_simplex_tool_io STATIC tool_io.cpp)
  target_link_libraries(pcl_simplex_tool_io PUBLIC pcl_simplex_tool_cli pcl_simplex_eval_io pcl_common pcl_io)
  target_include_directories(pcl_simplex_tool_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  pcl_simplex_set_warnings(pcl_simplex_tool_io)

  add_executable(pcl_simplex_reconstruct pcl_simplex_reconstruct.cpp)
  target_link_libraries(pcl_simplex_reconstruct PRIVATE pcl_simplex pcl_simplex_tool_io pcl_filters)
  if(TARGET pcl_simplex_organized)
    target_link_libraries(pcl_simplex_reconstruct PRIVATE pcl_simplex_organized)
    target_compile_definitions(pcl_simplex_reconstruct PRIVATE PCL_SIMPLEX_HAVE_ORGANIZED)
  endif()
  pcl_simplex_set_warnings(pcl_simplex_reconstruct)
  install(TARGETS pcl_simplex_reconstruct EXPORT pcl_simplexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # Robustness inputs (noise, outliers, analytic torus); clouds written by pcl_simplex_io's saveCloudAtomic.
  if(TARGET pcl_simplex_io)
    add_executable(pcl_simplex_perturb pcl_simplex_perturb.cpp)
    target_link_libraries(pcl_simplex_perturb PRIVATE pcl_simplex pcl_simplex_io pcl_simplex_tool_io)
    pcl_simplex_set_warnings(pcl_simplex_perturb)
  endif()

  # Paper Figure 2: metric adaptation on a cube.
  add_executable(pcl_simplex_figure2_cube pcl_simplex_figure2_cube.cpp)
  target_link_libraries(pcl_simplex_figure2_cube PRIVATE pcl_simplex pcl_simplex_tool_io)
  pcl_simplex_set_warnings(pcl_simplex_figure2_cube)

  # Paper Figure 4 on the Cyberware face, and the kd-tree vs organized query inside a full fit.
  if(TARGET pcl_simplex_organized AND TARGET pcl_simplex_eval)
    add_executable(pcl_simplex_fit_echo pcl_simplex_fit_echo.cpp)
    target_link_libraries(pcl_simplex_fit_echo PRIVATE pcl_simplex_organized pcl_simplex_io pcl_simplex pcl_simplex_eval
                          pcl_simplex_tool_io)
    target_compile_definitions(pcl_simplex_fit_echo PRIVATE
      PCL_SIMPLEX_DEFAULT_ECHO="${PCL_SIMPLEX_SHARED_DATA_DIR}/cyberware_fran/fran_cut")
    pcl_simplex_set_warnings(pcl_simplex_fit_echo)
  endif()
endif()
include(${PROJECT_SOURCE_DIR}/cmake/targets_render.cmake OPTIONAL) # before compare: it uses pcl_simplex_render
include(${PROJECT_SOURCE_DIR}/cmake/targets_compare.cmake OPTIONAL)
