/** \file pcl_simplex_sphere_info.cpp
 *  \brief Core demo: build a geodesic simplex sphere and print its topology and geometry statistics. */
#include "options.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/validation.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

int
main(int argc, char** argv)
{
  int n = 6;
  double radius = 1.0;
  pcl_simplex::tools::OptionTable table("", "Builds a geodesic simplex sphere of 20 N^2 vertices and prints its "
                                            "geometry (no PCL).");
  table.integer("-n", n, pcl_simplex::tools::Range::closed(1, 500), "N", "subdivision: 20 N^2 vertices")
    .real("-radius", radius, pcl_simplex::tools::Range::above(0), "R", "radius")
    .note("Exit codes: 0 valid sphere; 1 bad arguments; 2 the sphere fails validation.");
  std::vector<std::string> files;
  std::string error;
  switch (table.parse(argc, argv, files, error)) {
  case pcl_simplex::tools::OptionTable::Status::Help:
    std::printf("%s", table.help(argv[0]).c_str());
    return 0;
  case pcl_simplex::tools::OptionTable::Status::Error:
    std::fprintf(stderr, "Error: %s\n", error.c_str());
    return 1;
  case pcl_simplex::tools::OptionTable::Status::Ok:
    break;
  }
  try {
    const pcl_simplex::SimplexMesh mesh = pcl_simplex::geodesicSphere(n, radius);
    const pcl_simplex::ValidationReport report = pcl_simplex::validate(mesh);
    pcl_simplex::SimplexGeometry g;
    pcl_simplex::computeGeometry(mesh, g);
    double max_h_error = 0.0, min_phi = 1e300, max_phi = -1e300, area = 0.0, gauss = 0.0;
    for (pcl_simplex::VertexId v : mesh.vertices()) {
      max_h_error = std::max(max_h_error, std::abs(g.mean_curvature[v.idx()] - 1.0 / radius));
      min_phi = std::min(min_phi, g.phi[v.idx()]);
      max_phi = std::max(max_phi, g.phi[v.idx()]);
    }
    for (pcl_simplex::FaceId f : mesh.faces()) {
      area += pcl_simplex::faceArea(mesh, f);
      gauss += pcl_simplex::faceGaussCurvature(mesh, g, f);
    }
    const auto& t = report.topology;
    std::printf("geodesic simplex sphere n = %d, radius = %g\n", n, radius);
    std::printf("  vertices %zu, edges %zu, faces %zu, V-E+F = %ld, genus %ld, valid: %s\n", t.vertices, t.edges,
                t.faces, t.euler_characteristic, t.genus, report.ok() ? "yes" : "NO");
    std::printf("  simplex angle phi in [%.6f, %.6f] rad\n", min_phi, max_phi);
    std::printf("  max |H - 1/R| * R = %.3e\n", max_h_error * radius);
    std::printf("  surface area %.6f (sphere %.6f), total Gaussian curvature %.12f (4 pi = %.12f)\n", area,
                4 * pcl_simplex::kPi * radius * radius, gauss, 4 * pcl_simplex::kPi);
    std::printf("  enclosed volume %.6f (sphere %.6f)\n", pcl_simplex::signedVolume(mesh),
                4.0 / 3.0 * pcl_simplex::kPi * radius * radius * radius);
    if (!report.ok()) {
      std::fprintf(stderr, "%s", report.str().c_str());
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "Error: %s\n", e.what());
    return 1;
  }
  return 0;
}
