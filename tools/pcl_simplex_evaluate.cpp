/*
 * pcl_simplex_evaluate: accuracy, completeness, Chamfer-L1, Hausdorff, HD95, normal consistency,
 * F-scores (point-to-triangle, normalised by the reference's bounding-box diagonal) and the
 * topology of a reconstructed mesh; or the distance from a point cloud to a mesh.
 */

#include <pcl_simplex/eval/evaluate.h>
#include <pcl_simplex/eval/mesh_loading.h>
#include <pcl_simplex/eval/report.h>

#include <pcl/console/time.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace pcl::console;
namespace eval = pcl_simplex::eval;

namespace {

const long long default_samples = 200000;
const long long default_seed = 1;
const int default_threads = 0;
const double default_tolerance = 1e-9;

void
printHelp(const char* prog)
{
  print_error("Syntax is: %s reconstruction.{ply,vtk,obj,stl} reference.{ply,vtk,obj,stl} "
              "<options>\n",
              prog);
  print_error("       or: %s mesh.{ply,vtk,obj,stl} -cloud points.{pcd,ply} <options>\n", prog);
  print_info("  where options are:\n");
  print_info("                     -samples N  = surface samples per mesh (default: ");
  print_value("%lld", default_samples);
  print_info(")\n");
  print_info("                     -seed S     = random seed; the reference uses S + 1 (default: ");
  print_value("%lld", default_seed);
  print_info(")\n");
  print_info("                     -threads T  = OpenMP threads, 0 = all cores (default: ");
  print_value("%d", default_threads);
  print_info(")\n");
  print_info("                     -cloud F    = distance-only mode: distances from the points of "
             "F to the mesh, normalised by the cloud's bounding-box diagonal (default: off)\n");
  print_info("                     -tolerance E = self-intersection tolerance as a fraction of the "
             "mesh diagonal (default: ");
  print_value("%g", default_tolerance);
  print_info(")\n");
  print_info("                     -json       = print one JSON object on stdout, progress on "
             "stderr (default: off, human-readable table)\n");
  print_info("                     -no_selfint = skip the self-intersection count (default: off)\n");
  print_info("                     -no_topology = skip the topology of the reconstruction "
             "(default: off)\n");
  print_info("                     -no_weld    = keep vertices with identical coordinates apart "
             "(default: off, they are merged)\n");
  print_info("                     -h          = this help\n");
  print_info("  All distances are point-to-triangle and divided by the reference's bounding-box "
             "diagonal; F-scores at 0.5 %% and 1 %% of it.\n");
}

bool
parseInteger(const std::string& text, long long min_value, long long& value)
{
  if (text.empty())
    return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end == text.c_str() || *end != '\0' || v < min_value)
    return false;
  value = v;
  return true;
}

bool
parseReal(const std::string& text, double& value)
{
  if (text.empty())
    return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end == text.c_str() || *end != '\0' || !(v >= 0.0))
    return false;
  value = v;
  return true;
}

bool
loadMesh(FILE* log, const std::string& path, pcl_simplex::TriangleMesh& mesh, bool weld)
{
  pcl::console::TicToc tt;
  tt.tic();
  print_highlight(log, "Loading ");
  print_value(log, "%s ", path.c_str());
  std::string error;
  eval::MeshLoadInfo info;
  if (!eval::loadMesh(path, mesh, &error, weld, &info)) {
    print_info(log, "\n");
    std::fflush(log);
    print_error("Error: %s\n", error.c_str());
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
  const bool json = find_switch(argc, argv, "-json");
  FILE* log = json ? stderr : stdout;
  print_info(log,
             "Evaluate a reconstruction against a reference mesh (pcl_simplex::eval). For more "
             "information, use: %s -h\n",
             argv[0]);
  if (argc < 2 || find_switch(argc, argv, "-h") || find_switch(argc, argv, "--help")) {
    printHelp(argv[0]);
    return (argc < 2) ? -1 : 0;
  }

  // Options with a value, switches, and positional file names.
  const std::vector<std::string> valued = {"-samples", "-seed", "-threads", "-cloud",
                                           "-tolerance"};
  const std::vector<std::string> switches = {"-json", "-no_selfint", "-no_topology", "-no_weld"};
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (std::find(valued.begin(), valued.end(), arg) != valued.end()) {
      if (i + 1 >= argc) {
        print_error("Error: option %s needs a value. Use -h for help.\n", arg.c_str());
        return -1;
      }
      ++i;
      continue;
    }
    if (std::find(switches.begin(), switches.end(), arg) != switches.end())
      continue;
    if (!arg.empty() && arg[0] == '-') {
      print_error("Error: unknown option %s. Use -h for help.\n", arg.c_str());
      return -1;
    }
    files.push_back(arg);
  }

  std::string text;
  long long samples = default_samples, seed = default_seed, threads = default_threads;
  double tolerance = default_tolerance;
  if (parse_argument(argc, argv, "-samples", text) >= 0 && !parseInteger(text, 1, samples)) {
    print_error("Error: -samples needs a positive integer, got '%s'.\n", text.c_str());
    return -1;
  }
  if (parse_argument(argc, argv, "-seed", text) >= 0 && !parseInteger(text, 0, seed)) {
    print_error("Error: -seed needs a non-negative integer, got '%s'.\n", text.c_str());
    return -1;
  }
  if (parse_argument(argc, argv, "-threads", text) >= 0 && !parseInteger(text, 0, threads)) {
    print_error("Error: -threads needs a non-negative integer, got '%s'.\n", text.c_str());
    return -1;
  }
  if (parse_argument(argc, argv, "-tolerance", text) >= 0 && !parseReal(text, tolerance)) {
    print_error("Error: -tolerance needs a non-negative number, got '%s'.\n", text.c_str());
    return -1;
  }
  std::string cloud_path;
  const bool cloud_mode = parse_argument(argc, argv, "-cloud", cloud_path) >= 0;
  const bool weld = !find_switch(argc, argv, "-no_weld");
  const bool with_topology = !find_switch(argc, argv, "-no_topology");

  if (cloud_mode && files.size() != 1) {
    print_error("Error: with -cloud give exactly one mesh file (got %zu). Use -h for help.\n",
                files.size());
    return -1;
  }
  if (!cloud_mode && files.size() != 2) {
    print_error("Error: need a reconstruction and a reference mesh file (got %zu). Use -h for "
                "help.\n",
                files.size());
    return -1;
  }

  eval::EvaluationOptions options;
  options.samples = static_cast<std::size_t>(samples);
  options.seed = static_cast<std::uint64_t>(seed);
  options.threads = static_cast<int>(threads);
  eval::TopologyOptions topology_options;
  topology_options.self_intersections = !find_switch(argc, argv, "-no_selfint");
  topology_options.self_intersection_tolerance = tolerance;
  topology_options.threads = options.threads;

  pcl_simplex::TriangleMesh reconstruction;
  if (!loadMesh(log, files[0], reconstruction, weld))
    return -1;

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
      return -1;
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
      return -1;
    }
    print_info(log, "[done, ");
    print_value(log, "%g", tt.toc());
    print_info(log, " ms]\n");
    out.add("mode", "cloud_to_mesh").add("mesh", files[0]).add("cloud", cloud_path);
    out.add("threads", static_cast<long long>(threads));
    out.merge(eval::toJson(distance));
    table += eval::formatTable(distance);
  }
  else {
    pcl_simplex::TriangleMesh reference;
    if (!loadMesh(log, files[1], reference, weld))
      return -1;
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
      return -1;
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

  if (json)
    std::printf("%s\n", out.str().c_str());
  else
    std::printf("%s", table.c_str());
  return 0;
}
/* ]--- */
