/** \file pcl_simplex_perturb.cpp
 *  \brief Robustness inputs: add Gaussian noise and uniform outliers to a cloud, or sample an
 *         analytic torus (with its reference mesh). Fixed seeds; pcl_tools style.
 *
 *  pcl_simplex_perturb input.{pcd,ply} output.pcd [-noise F] [-outliers F] [-seed S]
 *  pcl_simplex_perturb -torus N output.pcd [-reference torus.ply] [-noise F] [-outliers F]
 *    -noise F     Gaussian noise, sigma = F x bounding-box diagonal (default 0)
 *    -outliers F  add F x (number of points) uniform outliers in the bounding box grown by 10 %
 *    -torus N     instead of an input: N points uniformly on a torus R = 1, a = 0.4 */
#include "tool_io.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/mesh_conversion.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace pcl::console;

int
main(int argc, char** argv)
{
  if (argc < 3 || find_switch(argc, argv, "-h")) {
    print_info("Usage: %s input.{pcd,ply} output.pcd [-noise F (0)] [-outliers F (0)] [-seed S (1)]\n"
               "       %s -torus N output.pcd [-reference torus.ply] [-noise F] [-outliers F] [-seed S]\n",
               argv[0], argv[0]);
    return argc < 3 ? 1 : 0;
  }
  double noise = 0.0, outliers = 0.0;
  int seed = 1, torus_points = 0;
  std::string reference;
  parse_argument(argc, argv, "-noise", noise);
  parse_argument(argc, argv, "-outliers", outliers);
  parse_argument(argc, argv, "-seed", seed);
  parse_argument(argc, argv, "-reference", reference);
  const bool torus = parse_argument(argc, argv, "-torus", torus_points) >= 0;
  if (!(noise >= 0.0 && noise < 1.0) || !(outliers >= 0.0 && outliers <= 10.0) || (torus && torus_points < 10)) {
    print_error("Invalid parameters: noise in [0, 1), outliers in [0, 10], torus >= 10 points\n");
    return 1;
  }
  std::mt19937 rng(static_cast<unsigned>(seed));
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string output;
  if (torus) {
    output = argv[3];
    const double R = 1.0, a = 0.4;
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    // Uniform by area: accept v with probability (R + a cos v) / (R + a).
    while (static_cast<int>(cloud.size()) < torus_points) {
      const double u = 2 * M_PI * u01(rng), v = 2 * M_PI * u01(rng);
      if (u01(rng) * (R + a) > R + a * std::cos(v))
        continue;
      cloud.push_back(pcl::PointXYZ(static_cast<float>((R + a * std::cos(v)) * std::cos(u)),
                                    static_cast<float>((R + a * std::cos(v)) * std::sin(u)),
                                    static_cast<float>(a * std::sin(v))));
    }
    if (!reference.empty()) {
      const pcl_simplex::TriangleMesh t = pcl_simplex::torusTriangles(R, a, 400, 160);
      pcl::PointCloud<pcl::PointXYZ> v;
      for (const auto& p : t.points)
        v.push_back(pcl::PointXYZ(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)));
      pcl::PolygonMesh mesh;
      pcl::toPCLPointCloud2(v, mesh.cloud);
      for (const auto& tri : t.triangles) {
        pcl::Vertices poly;
        poly.vertices = {static_cast<pcl::index_t>(tri[0]), static_cast<pcl::index_t>(tri[1]),
                         static_cast<pcl::index_t>(tri[2])};
        mesh.polygons.push_back(poly);
      }
      if (!pcl_simplex::tools::saveMeshAtomically(reference, mesh))
        return 1;
    }
  }
  else {
    output = argv[2];
    pcl::PCLPointCloud2 blob;
    if (!pcl_simplex::tools::loadCloud(argv[1], blob))
      return 1;
    pcl::fromPCLPointCloud2(blob, cloud);
  }
  pcl::PointCloud<pcl::PointXYZ> finite;
  for (const auto& p : cloud)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      finite.push_back(p);
  if (finite.empty()) {
    print_error("No finite points\n");
    return 1;
  }
  Eigen::Vector3f lo = finite[0].getVector3fMap(), hi = lo;
  for (const auto& p : finite) {
    lo = lo.cwiseMin(p.getVector3fMap());
    hi = hi.cwiseMax(p.getVector3fMap());
  }
  const double diag = (hi - lo).norm();
  std::normal_distribution<double> g(0.0, noise * diag);
  if (noise > 0.0)
    for (auto& p : finite) {
      p.x += static_cast<float>(g(rng));
      p.y += static_cast<float>(g(rng));
      p.z += static_cast<float>(g(rng));
    }
  const Eigen::Vector3f grow = 0.05f * (hi - lo);
  std::uniform_real_distribution<float> ux(lo.x() - grow.x(), hi.x() + grow.x()), uy(lo.y() - grow.y(), hi.y() + grow.y()),
      uz(lo.z() - grow.z(), hi.z() + grow.z());
  const std::size_t n_out = static_cast<std::size_t>(std::lround(outliers * finite.size()));
  for (std::size_t i = 0; i < n_out; ++i)
    finite.push_back(pcl::PointXYZ(ux(rng), uy(rng), uz(rng)));
  finite.width = static_cast<std::uint32_t>(finite.size());
  finite.height = 1;
  const std::string tmp = output + ".tmp.pcd";
  if (pcl::io::savePCDFileBinary(tmp, finite) < 0 || std::rename(tmp.c_str(), output.c_str()) != 0) {
    std::remove(tmp.c_str());
    print_error("Failed to write %s\n", output.c_str());
    return 1;
  }
  print_info("%s: %zu points (noise %g x diagonal, %zu outliers)\n", output.c_str(), finite.size(), noise, n_out);
  return 0;
}
