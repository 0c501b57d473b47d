/*
 * pcl_simplex_evaluate: accuracy, completeness, Chamfer-L1, Hausdorff, HD95, normal consistency,
 * F-scores (point-to-triangle, normalised by the reference's bounding-box diagonal) and the
 * topology of a reconstructed mesh; or the distance from a point cloud to a mesh.
 */

#include "tool_io.h"

#include <pcl_simplex/eval/evaluate.h>
#include <pcl_simplex/eval/mesh_loading.h>
#include <pcl_simplex/eval/report.h>

#include <pcl/console/time.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

using namespace pcl::console;
using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;
namespace eval = pcl_simplex::eval;

namespace {

/** Everything the command line sets. */
struct Settings
{
  long long samples = 200000;
  long long seed = 1;
  int threads = 0;
  std::string cloud;
  double tolerance = 1e-9;
  bool json = false;
  bool no_selfint = false;
  bool no_topology = false;
  bool no_weld = false;
  bool border = false;
};

/** The one place where the options are bound to their fields: help, parsing and ranges. */
OptionTable
makeOptions(Settings& s)
{
  OptionTable t("reconstruction.{ply,vtk,obj,stl,off,g} reference.{ply,vtk,obj,stl,off,g}  |  "
                "mesh.{ply,vtk,obj,stl,off,g} -cloud points.{pcd,ply}",
                "Accuracy, completeness, Chamfer-L1, Hausdorff, HD95, normal consistency, F-scores and the\n"
                "  topology of a reconstruction; or the distance from a point cloud to a mesh.");
  t.integer("-samples", s.samples, Range::closed(1, 1e10), "N", "surface samples per mesh")
    .integer("-seed", s.seed, Range::closed(0, 9007199254740992.0), "S", "random seed; the reference uses S + 1")
    .integer("-threads", s.threads, Range::closed(0, 1024), "T", "OpenMP threads, 0 = all cores")
    .text("-cloud", s.cloud, "F",
          "distance-only mode: distances from the points of F to the mesh, normalised by\n"
          "the cloud's bounding-box diagonal")
    .defaultText("off")
    .real("-tolerance", s.tolerance, Range::atLeast(0), "E",
          "self-intersection tolerance as a fraction of the mesh diagonal")
    .flag("-border", s.border,
          "with -cloud: also how the mesh's open borders follow the border of the data (its\n"
          "boundary vertices against the cloud's border points, both ways)")
    .flag("-json", s.json, "print one JSON object on stdout, progress on stderr (else a table)")
    .flag("-no_selfint", s.no_selfint, "skip the self-intersection count")
    .flag("-no_topology", s.no_topology, "skip the topology of the reconstruction")
    .flag("-no_weld", s.no_weld, "keep vertices with identical coordinates apart (else they are merged)")
    .positionals(1, 2)
    .note("Meshes: PLY (also with a 'tristrips' element), OBJ, VTK, STL, ASCII OFF, BYU (.g, .byu).")
    .note("All distances are point-to-triangle and divided by the reference's bounding-box diagonal;\n"
          "  F-scores at 0.5 % and 1 % of it. Exit codes: 0 evaluated; 1 bad arguments or unreadable files.");
  return t;
}

bool
loadMesh(FILE* log, const std::string& path, pcl_simplex::TriangleMesh& mesh, bool weld)
{
  pcl::console::TicToc tt;
  tt.tic();
  print_highlight(log, "Loading ");
  print_value(log, "%s ", path.c_str());
  eval::MeshLoadInfo info;
  if (!pcl_simplex::tools::loadEvalMesh(path, mesh, weld, &info)) {
    print_info(log, "\n");
    std::fflush(log);
    return false;
  }
  print_info(log, "[done, ");
  print_value(log, "%g", tt.toc());
  print_info(log, " ms : ");
  print_value(log, "%zu", mesh.points.size());
  print_info(log, " vertices, ");
  print_value(log, "%zu", mesh.triangles.size());
  print_info(log, " triangles");
  if (info.fan_triangulated > 0) {
    print_info(log, ", ");
    print_value(log, "%zu", info.fan_triangulated);
    print_info(log, " polygons fan-triangulated");
  }
  if (info.skipped_polygons > 0) {
    print_info(log, ", ");
    print_value(log, "%zu", info.skipped_polygons);
    print_info(log, " invalid polygons skipped");
  }
  if (info.merged_vertices > 0) {
    print_info(log, ", ");
    print_value(log, "%zu", info.merged_vertices);
    print_info(log, " duplicate vertices merged");
  }
  print_info(log, "]\n");
  return true;
}

} // namespace

/* ---[ */
int
main(int argc, char** argv)
{
  Settings s;
  OptionTable options_table = makeOptions(s);
  std::vector<std::string> files;
  if (const int code = pcl_simplex::tools::parseArguments(options_table, argc, argv, files); code >= 0)
    return code;
  FILE* log = s.json ? stderr : stdout;
  print_info(log,
             "Evaluate a reconstruction against a reference mesh (pcl_simplex::eval). For more "
             "information, use: %s -h\n",
             argv[0]);
  const bool cloud_mode = options_table.given("-cloud");
  const std::string& cloud_path = s.cloud;
  const bool weld = !s.no_weld;
  const bool with_topology = !s.no_topology;
  const long long samples = s.samples, seed = s.seed, threads = s.threads;

  if (cloud_mode && files.size() != 1) {
    print_error("Error: with -cloud give exactly one mesh file (got %zu). Use -h for help.\n",
                files.size());
    return 1;
  }
  if (s.border && !cloud_mode) {
    print_error("Error: -border needs -cloud (the data whose border the mesh's boundary should follow). Use -h for help.\n");
    return 1;
  }
  if (!cloud_mode && files.size() != 2) {
    print_error("Error: need a reconstruction and a reference mesh file (got %zu). Use -h for "
                "help.\n",
                files.size());
    return 1;
  }

  eval::EvaluationOptions options;
  options.samples = static_cast<std::size_t>(samples);
  options.seed = static_cast<std::uint64_t>(seed);
  options.threads = static_cast<int>(threads);
  eval::TopologyOptions topology_options;
  topology_options.self_intersections = !s.no_selfint;
  topology_options.self_intersection_tolerance = s.tolerance;
  topology_options.threads = options.threads;

  pcl_simplex::TriangleMesh reconstruction;
  if (!loadMesh(log, files[0], reconstruction, weld))
    return 1;

  pcl::console::TicToc tt;
  eval::JsonObject out;
  std::string table;
  if (cloud_mode) {
    tt.tic();
    print_highlight(log, "Loading ");
    print_value(log, "%s ", cloud_path.c_str());
    std::vector<pcl_simplex::Vec3> cloud;
    std::string error;
    if (!eval::loadPoints(cloud_path, cloud, &error)) {
      print_info(log, "\n");
      std::fflush(log);
      print_error("Error: %s\n", error.c_str());
      return 1;
    }
    print_info(log, "[done, ");
    print_value(log, "%g", tt.toc());
    print_info(log, " ms : ");
    print_value(log, "%zu", cloud.size());
    print_info(log, " points]\n");

    tt.tic();
    print_highlight(log, "Computing cloud -> mesh distances ");
    const eval::CloudDistance distance =
        eval::cloudToMeshDistance(cloud, reconstruction, options);
    if (!distance.valid) {
      print_info(log, "\n");
      std::fflush(log);
      print_error("Error: %s\n", distance.error.c_str());
      return 1;
    }
    print_info(log, "[done, ");
    print_value(log, "%g", tt.toc());
    print_info(log, " ms]\n");
    out.add("mode", "cloud_to_mesh").add("mesh", files[0]).add("cloud", cloud_path);
    out.add("threads", static_cast<long long>(threads));
    out.merge(eval::toJson(distance));
    table += eval::formatTable(distance);
    if (s.border) {
      tt.tic();
      print_highlight(log, "Comparing the mesh's boundary with the data's border ");
      const eval::BorderDistance border = eval::borderDistance(cloud, reconstruction, threads);
      print_info(log, "[done, ");
      print_value(log, "%g", tt.toc());
      print_info(log, " ms]\n");
      out.add("border", eval::toJson(border));
      table += eval::formatTable(border);
    }
  }
  else {
    pcl_simplex::TriangleMesh reference;
    if (!loadMesh(log, files[1], reference, weld))
      return 1;
    tt.tic();
    print_highlight(log, "Computing distances (");
    print_value(log, "%lld", samples);
    print_info(log, " samples per side) ");
    const eval::MeshComparison comparison =
        eval::compareMeshes(reconstruction, reference, options);
    if (!comparison.valid) {
      print_info(log, "\n");
      std::fflush(log);
      print_error("Error: %s\n", comparison.error.c_str());
      return 1;
    }
    print_info(log, "[done, ");
    print_value(log, "%g", tt.toc());
    print_info(log, " ms]\n");
    out.add("mode", "mesh_to_mesh").add("reconstruction", files[0]).add("reference", files[1]);
    out.add("samples", samples).add("seed", seed).add("threads", static_cast<long long>(threads));
    out.merge(eval::toJson(comparison));
    table += eval::formatTable(comparison);
  }

  if (with_topology) {
    tt.tic();
    print_highlight(log, "Computing topology%s ",
                    topology_options.self_intersections ? " and self-intersections" : "");
    const eval::TopologyReport topology = eval::computeTopology(reconstruction, topology_options);
    print_info(log, "[done, ");
    print_value(log, "%g", tt.toc());
    print_info(log, " ms]\n");
    out.add("topology", eval::toJson(topology));
    table += eval::formatTable(topology);
  }

  if (s.json)
    std::printf("%s\n", out.str().c_str());
  else
    std::printf("%s", table.c_str());
  return 0;
}
/* ]--- */
