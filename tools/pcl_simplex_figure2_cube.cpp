/** \file pcl_simplex_figure2_cube.cpp
 *  \brief Paper Figure 2: a simplex mesh fitted to points on a cube's surface, with metric
 *         adaptation gamma = 0, 0.15 and 0.20. Reports the vertex density (vertices per unit area)
 *         within 5 % of an edge (of the edge length) against the face interiors, and optionally
 *         writes each mesh.
 *
 *  pcl_simplex_figure2_cube [-out DIR] [-points N] [-vertices V] */
#include "tool_io.h"
#include "tool_paths.h"

#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/flann_closest_point.h>
#include <pcl_simplex/mesh_conversion.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;

namespace {

/** Everything the command line sets. */
struct Settings
{
  std::string out;
  int points = 60000;
  int vertices = 2000;
};

/** The one place where the options are bound to their fields: help, parsing and ranges. */
OptionTable
makeOptions(Settings& s)
{
  OptionTable t("", "Paper Figure 2: a simplex mesh fitted to points on a cube with metric adaptation gamma 0,\n"
                    "  0.15 and 0.20; prints the vertex density near the edges against the face interiors.");
  t.text("-out", s.out, "DIR", "also write DIR/cube_gamma_<gamma>.ply (the folder is created when missing)")
    .integer("-points", s.points, Range::closed(4, 100000000), "N", "points on the cube's surface")
    .integer("-vertices", s.vertices, Range::closed(20, 5000000), "V",
             "vertices of the initial sphere and of the result")
    .note("Exit codes: 0 done; 1 bad arguments, unwritable -out folder or a failed fit.");
  return t;
}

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
  Settings s;
  OptionTable table = makeOptions(s);
  std::vector<std::string> files;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, files); code >= 0)
    return code;
  std::string error;
  if (!s.out.empty() && !pcl_simplex::tools::prepareOutputFolder(s.out, error)) {
    pcl::console::print_error("%s\n", error.c_str());
    return 1;
  }
  try {
    const std::vector<pcl_simplex::Vec3> points = cubePoints(s.points, 1);
    const pcl_simplex::FlannClosestPoint query(points);
    // Band within 5 % of the edge length (2) of an edge: 0.1. Per face: 4 - 1.8^2 = 0.76.
    const double band = 0.1, band_area = 6 * (4.0 - 1.8 * 1.8), interior_area = 6 * 1.8 * 1.8;
    std::printf("| gamma | vertices | near edges (within 5 %%) | face interiors | density ratio edge / interior |\n");
    std::printf("|---|---|---|---|---|\n");
    for (double gamma : {0.0, 0.15, 0.20}) {
      pcl_simplex::ReconstructionParams p;
      // The paper's Figure 2: a sphere of the given vertices, metric adaptation only.
      p.approach.start = pcl_simplex::InitialShape::Sphere;
      p.approach.initial_vertices = s.vertices;
      p.max_vertices = s.vertices;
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
      if (!s.out.empty()) {
        pcl::PolygonMesh mesh;
        pcl_simplex::toPolygonMesh(r.mesh, true, mesh);
        char name[64];
        std::snprintf(name, sizeof(name), "/cube_gamma_%.2f.ply", gamma);
        if (!pcl_simplex::tools::saveMeshAtomically(s.out + name, mesh))
          return 1;
      }
    }
  } catch (const std::exception& e) {
    pcl::console::print_error("The fit failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
