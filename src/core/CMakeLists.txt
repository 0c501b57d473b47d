add_library(pcl_simplex_core
  simplex_mesh.cpp
  validation.cpp
  triangle_mesh.cpp
  bounds.cpp
  builders.cpp
  triangulation.cpp
  geometry.cpp
  closest_point.cpp
  neighborhoods.cpp
  solver_state.cpp
  thread_tuner.cpp
  deformation.cpp
  subdivision.cpp
  reconstruction.cpp
  fit_stages.cpp
  envelope.cpp
  border_points.cpp
  border_query.cpp
  point_grid.cpp
  plane_start.cpp
  end_contours.cpp
  parts_model.cpp
  voxel_grid.cpp
  rtree_closest_point.cpp
  missing_data.cpp
  outliers.cpp
  noise.cpp
  untangle.cpp
  point_triangle.cpp
  triangle_triangle.cpp
  bvh.cpp
  self_intersection.cpp
  bvh_intersection_finder.cpp
  topology_operators.cpp
  topology_cut.cpp
  contour.cpp
  adaptation.cpp
  face_residual.cpp
  neighbor_cache.cpp
  volume_image.cpp
  image_force.cpp
  iso_points.cpp
  surface_distance_map.cpp
  volume_reconstruction.cpp
  image_cut.cpp
)
add_library(pcl_simplex::core ALIAS pcl_simplex_core)
set_target_properties(pcl_simplex_core PROPERTIES EXPORT_NAME core)
target_include_directories(pcl_simplex_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pcl_simplex_core PUBLIC cxx_std_17)
if(OpenMP_CXX_FOUND)
  target_link_libraries(pcl_simplex_core PUBLIC OpenMP::OpenMP_CXX)
endif()
target_link_libraries(pcl_simplex_core PRIVATE Boost::headers Eigen3::Eigen)
pcl_simplex_set_warnings(pcl_simplex_core)
install(TARGETS pcl_simplex_core EXPORT pcl_simplexTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
