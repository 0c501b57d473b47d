# PCL adapter: pcl::SimplexMeshReconstruction, conversions, the search-based closest point.
add_library(pcl_simplex
  simplex_mesh_reconstruction.cpp
  mesh_conversion.cpp
  flann_closest_point.cpp
)
add_library(pcl_simplex::pcl_simplex ALIAS pcl_simplex)
target_include_directories(pcl_simplex PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Only these components are exported (no VTK for consumers); SurfaceReconstruction is header-only.
target_link_libraries(pcl_simplex PUBLIC pcl_simplex_core pcl_common pcl_kdtree pcl_search)
# FLANN's headers pull LZ4 symbols (serialisation) that Debian's flann_cpp target does not carry.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
target_link_libraries(pcl_simplex PRIVATE PkgConfig::LZ4)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_simplex PRIVATE OpenMP::OpenMP_CXX)
endif()
pcl_simplex_set_warnings(pcl_simplex)
install(TARGETS pcl_simplex EXPORT pcl_simplexTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
