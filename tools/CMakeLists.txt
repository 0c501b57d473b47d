# Core-only demo: prints the geometry statistics of a geodesic sphere.
add_executable(pcl_simplex_sphere_info pcl_simplex_sphere_info.cpp)
target_link_libraries(pcl_simplex_sphere_info PRIVATE pcl_simplex_core)
pcl_simplex_set_warnings(pcl_simplex_sphere_info)
install(TARGETS pcl_simplex_sphere_info EXPORT pcl_simplexTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
