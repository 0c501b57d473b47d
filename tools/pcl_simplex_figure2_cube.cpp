/** \file pcl_simplex_figure2_cube.cpp
 *  \brief Paper Figure 2: a simplex mesh fitted to points on a cube's surface, with metric
 *         adaptation gamma = 0, 0.15 and 0.20. Reports the vertex density (vertices per unit area)
 *         within 5 % of an edge (of the edge length) against the face interiors, and optionally
 *         writes each mesh.
 *
 *  pcl_simplex_figure2_cube [-out DIR] [-points N] [-vertices V] */
#include "tool_io.h"

#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/flann_closest_point.h>
#include <pcl_simplex/mesh_conversion.h>

#include <pcl/console/parse.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace {

/** Points uniformly on the surface of [-1, 1]^3. */
std::vector<pcl_simplex::Vec3>
cubePoints(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 5);
  std::vector<pcl_simplex::Vec3> p;
  for (int i = 0; i < n; ++i) {
    const int f = face(rng);
    const double a = u(rng), b = u(rng), s = (f % 2) ? 1.0 : -1.0;
    if (f < 2)
      p.push_back({s, a, b});
    else if (f < 4)
      p.push_back({a, s, b});
    else
      p.push_back({a, b, s});
  }
  return p;
}

/** Distance of a point of the cube's surface (after projection) to the nearest cube edge. */
double
edgeDistance(const pcl_simplex::Vec3& v)
{
  // Project onto the surface: the coordinate of largest magnitude is the face normal axis.
  const double c[3] = {v.x, v.y, v.z};
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(c[k]) > std::abs(c[axis]))
      axis = k;
  double d = 1e300;
  for (int k = 0; k < 3; ++k)
    if (k != axis)
      d = std::min(d, 1.0 - std::min(1.0, std::abs(c[k])));
  return d;
}

} // namespace

int
main(int argc, char** argv)
{
  if (pcl::console::find_switch(argc, argv, "-h")) {
    std::printf("Usage: %s [-out DIR] [-points N (60000)] [-vertices V (2000)]\n", argv[0]);
    return 0;
  }
  std::string out;
  int n_points = 60000, vertices = 2000;
  pcl::console::parse_argument(argc, argv, "-out", out);
  pcl::console::parse_argument(argc, argv, "-points", n_points);
  pcl::console::parse_argument(argc, argv, "-vertices", vertices);
  const std::vector<pcl_simplex::Vec3> points = cubePoints(n_points, 1);
  const pcl_simplex::FlannClosestPoint query(points);
  // Band within 5 % of the edge length (2) of an edge: 0.1. Per face: 4 - 1.8^2 = 0.76.
  const double band = 0.1, band_area = 6 * (4.0 - 1.8 * 1.8), interior_area = 6 * 1.8 * 1.8;
  std::printf("| gamma | vertices | near edges (within 5 %%) | face interiors | density ratio edge / interior |\n");
  std::printf("|---|---|---|---|---|\n");
  for (double gamma : {0.0, 0.15, 0.20}) {
    pcl_simplex::ReconstructionParams p;
    p.approach.initial_vertices = vertices;
    p.max_vertices = vertices;
    p.refinement.threshold = 0.0;
    p.adaptation.gamma = gamma;
    p.levels.min_rigidity = 1;
    pcl_simplex::ReconstructionInputs inputs;
    inputs.query = &query;
    const pcl_simplex::ReconstructionResult r = pcl_simplex::reconstructSurface(points, p, inputs);
    int near = 0, inside = 0;
    for (pcl_simplex::VertexId v : r.mesh.vertices())
      (edgeDistance(r.mesh.position(v)) < band ? near : inside)++;
    const double ratio = (near / band_area) / std::max(1e-12, inside / interior_area);
    std::printf("| %.2f | %zu | %d | %d | %.2f |\n", gamma, r.mesh.numVertices(), near, inside, ratio);
    if (!out.empty()) {
      pcl::PolygonMesh mesh;
      pcl_simplex::toPolygonMesh(r.mesh, true, mesh);
      char name[64];
      std::snprintf(name, sizeof(name), "/cube_gamma_%.2f.ply", gamma);
      pcl_simplex::tools::saveMeshAtomically(out + name, mesh);
    }
  }
  return 0;
}
