/** \file pcl_simplex_reconstruct.cpp
 *  \brief Reconstruct a closed surface from a point cloud (no normals needed) with a deformable
 *         simplex mesh; pcl_tools style. */
#include "io_tool_args.h"
#include "tool_io.h"

#include <pcl_simplex/core/outliers.h>
#include <pcl_simplex/simplex_mesh_reconstruction.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/conversions.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#ifdef PCL_SIMPLEX_HAVE_ORGANIZED
#include <pcl_simplex/flann_closest_point.h>
#include <pcl_simplex/io/organized_query_factory.h>
#endif

#include <chrono>
#include <set>
#include <cstdio>

using namespace pcl::console;

namespace {

void
printHelp(const char* name)
{
  const pcl_simplex::ReconstructionParams d;
  print_error("Syntax is: %s input.{pcd,ply} output.{ply,vtk,obj} <options>\n", name);
  print_info("  Fits a closed 2-simplex mesh to the points (Delingette 1994). Normals are not needed.\n");
  print_info("  where options are:\n");
  print_info("    -vertices N          : vertices of the initial sphere (default: %d)\n", d.approach.initial_vertices);
  print_info("    -max_vertices N      : upper bound on the output vertices: uniform 4x levels, then adaptive refinement (default: %d)\n",
             d.max_vertices);
  print_info("    -iterations N        : iteration cap of each deformation run (default: %d)\n", d.dynamics.iterations);
  print_info("    -alpha A             : internal-force gain in (0,1] (default: %g)\n", d.dynamics.alpha);
  print_info("    -beta B              : external-force gain in [0,1] (default: %g)\n", d.dynamics.beta);
  print_info("    -damping G           : damping in [0.1,1] (default: %g)\n", d.dynamics.damping);
  print_info("    -rigidity R          : rigidity (rings) of the first stage (default: %d)\n", d.approach.rigidity);
  print_info("    -min_rigidity R      : rigidity of the last level (default: %d)\n", d.levels.min_rigidity);
  print_info("    -distance D          : final attraction distance, fraction of the bbox diagonal (default: %g)\n",
             d.levels.distance);
  print_info("    -initial_distance D  : first-stage attraction distance, fraction of the diagonal (default: %g)\n",
             d.approach.distance);
  print_info("    -convergence C       : stop a level when mean displacement < C x edge length (default: %g)\n",
             d.dynamics.convergence);
  print_info("    -attraction W        : weight of the data-to-mesh attraction, 0 = paper's force only (default: %g)\n",
             d.dynamics.data_attraction);
  print_info("    -neighbors K         : attract to the mean of the K nearest points, 1 = closest point,\n"
             "                           0 = from the data's noise ratio: 4 on clean scans, up to 32 (default: %d)\n",
             pcl::SimplexMeshReconstruction<pcl::PointXYZ>().getNeighbors());
  print_info("    -attraction_max_edge E : the data-to-mesh pull acts on levels whose mean edge is at most E x the\n"
             "                           median point spacing, 0 = every level (default: %g)\n",
             d.dynamics.attraction_max_edge);
  print_info("    -refine_passes N     : largest number of refinement passes (default: %d)\n", d.refinement.passes);
  print_info("    -coarsen F           : at the vertex budget, merge faces whose criteria sum below F x the refinement\n"
             "                           threshold, then refine on, 0 = off (default: %g)\n", d.coarsening.threshold);
  print_info("    -coarsen_cycles N    : coarsening cycles at the budget (default: %d)\n", d.coarsening.cycles);
  print_info("    -untangle N          : passes of self-intersection removal after the fit, 0 = off (default: %d)\n",
             d.cleanup.untangle_passes);
  print_info("    -gamma G             : metric-parameter adaptation gain, 0 = off (default: %g)\n", d.adaptation.gamma);
  print_info("    -adapt_every P       : iterations between adaptations (default: %d)\n", d.adaptation.every);
  print_info("    -refine T            : refinement threshold, fraction of the initial mean face area, 0 = off (default: %g)\n",
             d.refinement.threshold);
  print_info("    -open_missing K      : leave out faces with no data point within K x the median point spacing\n"
             "                           (opens the surface where the data is missing), 0 = closed (default: %g)\n",
             d.cleanup.open_missing);
  print_info("    -outliers F          : ignore points whose 8th nearest neighbour is farther than F x the median\n"
             "                           8th-neighbour distance, 0 = keep all (default: %g)\n",
             pcl::SimplexMeshReconstruction<pcl::PointXYZ>().getOutlierFactor());
  print_info("    -sor K               : drop outliers first (pcl::StatisticalOutlierRemoval, K neighbours,\n"
             "                           1 standard deviation), 0 = off (default: 0)\n");
  print_info("    -threads T           : OpenMP threads, 0 = all cores (default: 0)\n");
  print_info("    -init mesh.{ply,vtk,obj} : closed triangle mesh to start from instead of a sphere\n");
  print_info("    -polygons            : write the simplex faces as polygons instead of triangles\n");
  print_info("    -quiet               : no progress bar\n");
}

const std::set<std::string> kValueOptions = {"-vertices", "-max_vertices", "-iterations", "-alpha", "-beta",
                                             "-damping", "-rigidity", "-min_rigidity", "-distance",
                                             "-initial_distance", "-convergence", "-threads", "-init", "-attraction",
                                             "-neighbors", "-gamma", "-adapt_every", "-refine", "-sor",
                                             "-open_missing", "-outliers", "-untangle",
                                             "-attraction_max_edge", "-refine_passes", "-coarsen",
                                             "-coarsen_cycles"};
const std::set<std::string> kSwitches = {"-polygons", "-quiet", "-h", "--help"};

/** Parse a numeric option strictly: a present option without a readable value is an error. */
template <typename T>
bool
parseChecked(int argc, char** argv, const char* opt, T& value)
{
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) != opt)
      continue;
    if (i + 1 >= argc) {
      print_error("Option %s needs a value\n", opt);
      return false;
    }
    const std::string text = argv[i + 1];
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0') {
      print_error("Option %s: cannot read '%s' as a number\n", opt, text.c_str());
      return false;
    }
    value = static_cast<T>(v);
  }
  return true;
}

} // namespace

int
main(int argc, char** argv)
{
  if (find_switch(argc, argv, "-h") || find_switch(argc, argv, "--help")) {
    printHelp(argv[0]);
    return 0;
  }
  print_info("Reconstruct a surface with a deformable simplex mesh. For more information, use: %s -h\n", argv[0]);
  std::vector<std::string> positional;
  std::string error;
  if (!pcl_simplex::tools::splitArguments(argc, argv, kSwitches, kValueOptions, positional, error)) {
    print_error("%s\n", error.c_str());
    return 1;
  }
  if (positional.size() != 2) {
    print_error("Expected one input and one output file, got %zu file arguments (see -h)\n", positional.size());
    return 1;
  }
  const std::string input = positional[0], output = positional[1];
  const std::string out_ext = pcl_simplex::tools::extension(output);
  if (out_ext != ".ply" && out_ext != ".vtk" && out_ext != ".obj") {
    print_error("Output must be .ply, .vtk or .obj, got '%s'\n", output.c_str());
    return 1;
  }

  pcl_simplex::ReconstructionParams p;
  if (!parseChecked(argc, argv, "-vertices", p.approach.initial_vertices) ||
      !parseChecked(argc, argv, "-max_vertices", p.max_vertices) ||
      !parseChecked(argc, argv, "-iterations", p.dynamics.iterations) || !parseChecked(argc, argv, "-alpha", p.dynamics.alpha) ||
      !parseChecked(argc, argv, "-beta", p.dynamics.beta) || !parseChecked(argc, argv, "-damping", p.dynamics.damping) ||
      !parseChecked(argc, argv, "-rigidity", p.approach.rigidity) ||
      !parseChecked(argc, argv, "-min_rigidity", p.levels.min_rigidity) ||
      !parseChecked(argc, argv, "-distance", p.levels.distance) ||
      !parseChecked(argc, argv, "-initial_distance", p.approach.distance) ||
      !parseChecked(argc, argv, "-convergence", p.dynamics.convergence) || !parseChecked(argc, argv, "-threads", p.threads) ||
      !parseChecked(argc, argv, "-attraction", p.dynamics.data_attraction) || !parseChecked(argc, argv, "-gamma", p.adaptation.gamma) ||
      !parseChecked(argc, argv, "-adapt_every", p.adaptation.every) || !parseChecked(argc, argv, "-refine", p.refinement.threshold) ||
      !parseChecked(argc, argv, "-open_missing", p.cleanup.open_missing) ||
      !parseChecked(argc, argv, "-untangle", p.cleanup.untangle_passes) ||
      !parseChecked(argc, argv, "-attraction_max_edge", p.dynamics.attraction_max_edge) ||
      !parseChecked(argc, argv, "-refine_passes", p.refinement.passes) || !parseChecked(argc, argv, "-coarsen", p.coarsening.threshold) ||
      !parseChecked(argc, argv, "-coarsen_cycles", p.coarsening.cycles))
    return 1;
  if (p.levels.min_rigidity > p.approach.rigidity && !find_switch(argc, argv, "-min_rigidity"))
    p.levels.min_rigidity = p.approach.rigidity;
  try {
    p.validate();
  } catch (const std::exception& e) {
    print_error("Invalid parameter: %s\n", e.what());
    return 1;
  }
  int neighbors = pcl::SimplexMeshReconstruction<pcl::PointXYZ>().getNeighbors(), sor = 0;
  double outliers = pcl::SimplexMeshReconstruction<pcl::PointXYZ>().getOutlierFactor();
  if (!parseChecked(argc, argv, "-neighbors", neighbors) || !parseChecked(argc, argv, "-sor", sor) ||
      !parseChecked(argc, argv, "-outliers", outliers))
    return 1;
  if (sor < 0 || sor > 1000) {
    print_error("Invalid parameter: sor = %d, expected 0 (off) to 1000\n", sor);
    return 1;
  }
  try {
    if (outliers != 0.0)
      pcl_simplex::checkIsolatedPointParameters(8, outliers);
  } catch (const std::exception& e) {
    print_error("Invalid parameter: -outliers: %s (0 = off)\n", e.what());
    return 1;
  }
  if (neighbors < 0 || neighbors > 64) {
    print_error("Invalid parameter: neighbors = %d, expected 0 (from the noise ratio) to 64\n", neighbors);
    return 1;
  }
  const bool quiet = find_switch(argc, argv, "-quiet");

  TicToc total;
  total.tic();
  pcl::PCLPointCloud2 blob;
  print_highlight("Loading ");
  print_value("%s\n", input.c_str());
  if (!pcl_simplex::tools::loadCloud(input, blob))
    return 1;
  int xyz_fields = 0;
  for (const auto& f : blob.fields)
    xyz_fields += (f.name == "x" || f.name == "y" || f.name == "z") ? 1 : 0;
  if (xyz_fields != 3) {
    print_error("Input %s has no x, y, z fields\n", input.c_str());
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::fromPCLPointCloud2(blob, *cloud);
  print_info("  %zu points\n", cloud->size());
  if (sor > 0) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
    filter.setInputCloud(cloud);
    filter.setMeanK(sor);
    filter.setStddevMulThresh(1.0);
    pcl::PointCloud<pcl::PointXYZ>::Ptr kept(new pcl::PointCloud<pcl::PointXYZ>);
    filter.filter(*kept);
    print_info("  statistical outlier removal (k = %d): %zu points kept\n", sor, kept->size());
    cloud = kept;
  }

  pcl::SimplexMeshReconstruction<pcl::PointXYZ> simplex;
  simplex.setParameters(p);
  simplex.setOutputPolygons(find_switch(argc, argv, "-polygons"));
  simplex.setNeighbors(neighbors);
  simplex.setOutlierFactor(outliers);
  std::string init;
  if (parse_argument(argc, argv, "-init", init) >= 0) {
    pcl::PolygonMesh init_mesh;
    if (!pcl_simplex::tools::loadMesh(init, init_mesh) || !simplex.setInitialMesh(init_mesh))
      return 1;
  }
  simplex.setInputCloud(cloud);
#ifdef PCL_SIMPLEX_HAVE_ORGANIZED
  // Organized input from a pinhole range camera: O(1) closest point by projection onto the image
  // (paper §3.3), with the kd-tree as fallback for far queries. Other organized clouds (e.g. the
  // Stanford range grids, which no pinhole model fits) keep the kd-tree.
  if (cloud->isOrganized()) {
    try {
      pcl_simplex::io::PinholeFit fit;
      auto organized = pcl_simplex::io::makePinholeClosestPoint(*cloud, {}, &fit);
      if (organized) {
        organized->setFallback(std::make_shared<pcl_simplex::FlannClosestPoint>(organized->validPoints()));
        print_info("  organized %u x %u cloud: pinhole projection fits, O(1) closest point\n", cloud->width,
                   cloud->height);
        simplex.setClosestPointQuery(std::move(organized));
      }
      else
        print_info("  organized cloud, no pinhole fit: kd-tree closest point\n");
    } catch (const std::exception& e) {
      print_warn("  organized closest point unavailable (%s): kd-tree\n", e.what());
    }
  }
#endif
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  bool drew = false;
  if (!quiet)
    simplex.setProgressCallback([&](int iteration, int stage, double residual) {
      const auto now = std::chrono::steady_clock::now();
      if (now - start > std::chrono::seconds(1) && now - last > std::chrono::milliseconds(500)) {
        last = now;
        drew = true;
        std::fprintf(stderr, "\r  [stage %d] iteration %5d  mean distance %.4g   ", stage, iteration, residual);
      }
      return true;
    });
  TicToc tt;
  tt.tic();
  print_highlight("Reconstructing ");
  print_info("(up to %d vertices)\n", p.max_vertices);
  pcl::PolygonMesh mesh;
  simplex.reconstruct(mesh);
  if (drew)
    std::fprintf(stderr, "\n");
  if (mesh.polygons.empty()) {
    print_error("Reconstruction failed (see the error above)\n");
    return 2;
  }
  const double fit_ms = tt.toc();
  if (!pcl_simplex::tools::saveMeshAtomically(output, mesh))
    return 1;
  const auto& r = simplex.getResult();
  print_highlight("Saved ");
  print_value("%s", output.c_str());
  print_info(": ");
  print_value("%zu", r.mesh.numVertices());
  print_info(" simplex vertices, ");
  print_value("%zu", r.mesh.numSurfaceFaces());
  print_info(" faces (%zu output vertices, %zu polygons)\n",
             static_cast<std::size_t>(mesh.cloud.width) * mesh.cloud.height, mesh.polygons.size());
  print_info("  iterations %d over %d levels, %d refinement passes (%zu faces split, %zu vertices coarsened), "
             "vertex-to-data distance mean %g, max %g\n",
             r.iterations, r.levels, r.refinement_passes, r.refined_faces, r.coarsened_vertices, r.mean_distance,
             r.max_distance);
  if (r.untangled.initial_triangles > 0)
    print_info("  self-intersecting triangles: %zu, after %d untangle passes %zu\n", r.untangled.initial_triangles,
               r.untangled.passes, r.untangled.final_triangles);
  if (neighbors == 0 && simplex.getUsedNeighbors() > 0) // not with the organized query
    print_info("  attraction to the mean of %d nearest points (noise ratio %.2f, -neighbors 0)\n",
               simplex.getUsedNeighbors(), simplex.getNoiseRatio());
  if (simplex.getRemovedOutliers() > 0)
    print_info("  %zu isolated points ignored (-outliers %g)\n", simplex.getRemovedOutliers(), outliers);
  if (r.num_omitted_faces > 0)
    print_info("  %zu faces left out: no data within %g x the point spacing %g (-open_missing 0 keeps it closed)\n",
               r.num_omitted_faces, p.cleanup.open_missing, r.point_spacing);
  print_info("  fit %.0f ms, total %.0f ms\n", fit_ms, total.toc());
  return 0;
}
