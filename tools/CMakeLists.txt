# Core-only demo: prints the geometry statistics of a geodesic sphere.
add_executable(pcl_simplex_sphere_info pcl_simplex_sphere_info.cpp)
target_link_libraries(pcl_simplex_sphere_info PRIVATE pcl_simplex_core)
pcl_simplex_set_warnings(pcl_simplex_sphere_info)
install(TARGETS pcl_simplex_sphere_info EXPORT pcl_simplexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(PCL_SIMPLEX_WITH_PCL)
  # Shared tool helpers (PCL io; compiled once).
  add_library(pcl_simplex_tool_io STATIC tool_io.cpp)
  target_link_libraries(pcl_simplex_tool_io PUBLIC pcl_common pcl_io)
  target_include_directories(pcl_simplex_tool_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  pcl_simplex_set_warnings(pcl_simplex_tool_io)

  add_executable(pcl_simplex_reconstruct pcl_simplex_reconstruct.cpp)
  target_link_libraries(pcl_simplex_reconstruct PRIVATE pcl_simplex pcl_simplex_tool_io)
  pcl_simplex_set_warnings(pcl_simplex_reconstruct)
  install(TARGETS pcl_simplex_reconstruct EXPORT pcl_simplexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
