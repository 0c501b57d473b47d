// Explicit instantiations of pcl::SimplexMeshReconstruction for the common point types.
#include <pcl_simplex/impl/simplex_mesh_reconstruction.hpp>

#include <pcl/point_types.h>

template class pcl::SimplexMeshReconstruction<pcl::PointXYZ>;
template class pcl::SimplexMeshReconstruction<pcl::PointXYZI>;
template class pcl::SimplexMeshReconstruction<pcl::PointXYZRGB>;
template class pcl::SimplexMeshReconstruction<pcl::PointNormal>;
template class pcl::SimplexMeshReconstruction<pcl::PointXYZRGBNormal>;
