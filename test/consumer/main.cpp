// Consumer of the installed pcl_simplex package: core geometry plus the PCL adapter.
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/validation.h>
#include <pcl_simplex/simplex_mesh_reconstruction.h>

#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>

int
main()
{
  const pcl_simplex::SimplexMesh sphere = pcl_simplex::geodesicSphere(6, 2.0);
  if (!pcl_simplex::validate(sphere).ok() || sphere.numVertices() != 720)
    return 1;
  const double H = pcl_simplex::vertexGeometry(sphere, pcl_simplex::VertexId(0)).mean_curvature;
  if (std::abs(H - 0.5) > 1e-9)
    return 2;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 2000; ++i) {
    const double z = -1.0 + 2.0 * (i + 0.5) / 2000, t = 2.399963 * i, r = std::sqrt(1 - z * z);
    cloud->push_back(pcl::PointXYZ(static_cast<float>(r * std::cos(t)), static_cast<float>(r * std::sin(t)),
                                   static_cast<float>(z)));
  }
  pcl::SimplexMeshReconstruction<pcl::PointXYZ> simplex;
  simplex.setInitialVertices(180);
  simplex.setMaxVertices(800);
  simplex.setInputCloud(cloud);
  pcl::PolygonMesh mesh;
  simplex.reconstruct(mesh);
  std::printf("consumer: %zu polygons\n", mesh.polygons.size());
  return mesh.polygons.empty() ? 3 : 0;
}
