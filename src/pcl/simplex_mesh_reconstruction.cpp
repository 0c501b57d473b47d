// Explicit instantiations of pcl::SimplexMeshReconstruction for PCL_SIMPLEX_POINT_TYPES.
#include <pcl_simplex/impl/simplex_mesh_reconstruction.hpp>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#define PCL_INSTANTIATE_SimplexMeshReconstruction(T) template class pcl::SimplexMeshReconstruction<T>;
PCL_INSTANTIATE(SimplexMeshReconstruction, PCL_SIMPLEX_POINT_TYPES)
