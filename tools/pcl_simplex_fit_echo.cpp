/** \file pcl_simplex_fit_echo.cpp
 *  \brief Fit a simplex mesh to a Cyberware echo scan (paper Figure 4, the Cyberware face) with
 *         the kd-tree and with the O(1) cylindrical closest point, and report time per iteration
 *         and the distance from the data to the mesh before and after adaptation and refinement.
 *
 *  pcl_simplex_fit_echo [echo_file] [-out DIR]
 *  Runs: (1) a 720-vertex sphere fitted without adaptation (gamma 0, no refinement);
 *        (2) the same, then adapted (gamma 0.06) and refined to about 1,700 vertices, kd-tree;
 *        (3) as (2) with the cylindrical projection query (kd-tree fallback for far queries). */
#include "tool_io.h"
#include "tool_paths.h"

#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/triangulation.h>
#include <pcl_simplex/eval/metrics.h>
#include <pcl_simplex/flann_closest_point.h>
#include <pcl_simplex/io/cyberware_echo.h>
#include <pcl_simplex/io/organized_closest_point.h>
#include <pcl_simplex/mesh_conversion.h>

#include <pcl/console/print.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>

using pcl_simplex::tools::OptionTable;

namespace {

struct Row
{
  const char* name;
  std::size_t vertices;
  int iterations;
  double seconds, mean, p95;
};

/** One fit; throws when the mesh cannot be written to out ("" = not written). */
Row
fit(const char* name, const std::vector<pcl_simplex::Vec3>& points, const pcl_simplex::ClosestPointQuery& query,
    const pcl_simplex::ReconstructionParams& params, const std::string& out)
{
  const auto t0 = std::chrono::steady_clock::now();
  pcl_simplex::ReconstructionInputs inputs;
  inputs.query = &query;
  const pcl_simplex::ReconstructionResult r = pcl_simplex::reconstructSurface(points, params, inputs);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const pcl_simplex::eval::CloudDistance d =
      pcl_simplex::eval::cloudToMeshDistance(points, pcl_simplex::toTriangleMesh(
        r.mesh, pcl_simplex::TriangulationMode::FaceFan, nullptr, {}, r.facePoints()));
  if (!out.empty()) {
    pcl::PolygonMesh pm;
    pcl_simplex::toPolygonMesh(r.mesh, false, pm, {}, r.facePoints());
    if (!pcl_simplex::tools::saveMeshAtomically(out, pm))
      throw std::runtime_error("cannot write " + out);
  }
  return {name, r.mesh.numVertices(), r.iterations, seconds, d.distance.mean, d.distance.p95};
}

} // namespace

int
main(int argc, char** argv)
{
  std::string out_dir;
  OptionTable table("[echo_file]", std::string("Paper Figure 4 on a Cyberware echo scan (default: ") +
                                     PCL_SIMPLEX_DEFAULT_ECHO + "), kd-tree and cylindrical O(1) query.");
  table.text("-out", out_dir, "DIR", "also write DIR/fran_before.ply, fran_after.ply, fran_after_organized.ply")
    .positionals(0, 1)
    .note("Exit codes: 0 done; 1 bad arguments, unreadable echo file, unwritable -out folder or a failed fit.");
  std::vector<std::string> files;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, files); code >= 0)
    return code;
  const std::string path = files.empty() ? std::string(PCL_SIMPLEX_DEFAULT_ECHO) : files[0];
  auto file = [&](const char* n) { return out_dir.empty() ? std::string() : out_dir + "/" + n; };
  std::string error;
  if (!out_dir.empty() &&
      (!pcl_simplex::tools::prepareOutputFolder(out_dir, error) ||
       !pcl_simplex::tools::checkNotAnOutput(
         path, {file("fran_before.ply"), file("fran_after.ply"), file("fran_after_organized.ply")}, error))) {
    pcl::console::print_error("%s\n", error.c_str());
    return 1;
  }
  try {
    pcl_simplex::io::EchoReadOptions options;
    options.crop_to_window = true;
    const pcl_simplex::io::EchoRangeImage image = pcl_simplex::io::readEchoFile(path, options);
    auto cylindrical = pcl_simplex::io::makeEchoClosestPoint(image);
    const std::vector<pcl_simplex::Vec3> points = cylindrical->validPoints();
    auto kdtree = std::make_shared<pcl_simplex::FlannClosestPoint>(points);
    cylindrical->setFallback(kdtree);
    std::printf("%s: %zu valid samples\n", path.c_str(), points.size());

    pcl_simplex::ReconstructionParams before;
    before.approach.start = pcl_simplex::InitialShape::Sphere; // the paper's Figure 4: a 720-vertex sphere
    before.approach.initial_vertices = 720;
    before.max_vertices = 720;
    before.adaptation.gamma = 0.0;
    before.refinement.threshold = 0.0;
    pcl_simplex::ReconstructionParams after = before;
    after.max_vertices = 1700;
    after.adaptation.gamma = 0.06;
    after.refinement.threshold = 0.002;
    after.refinement.passes = 20;
    const Row rows[] = {
        fit("720-vertex sphere, no adaptation (kd-tree)", points, *kdtree, before, file("fran_before.ply")),
        fit("adapted (gamma 0.06) and refined (kd-tree)", points, *kdtree, after, file("fran_after.ply")),
        fit("adapted and refined (cylindrical O(1) query)", points, *cylindrical, after, file("fran_after_organized.ply")),
    };
    std::printf("| run | vertices | iterations | ms per iteration | data-to-mesh mean | p95 (fraction of the diagonal) |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (const Row& r : rows)
      std::printf("| %s | %zu | %d | %.3f | %.3e | %.3e |\n", r.name, r.vertices, r.iterations,
                  1000.0 * r.seconds / r.iterations, r.mean, r.p95);
  } catch (const std::exception& e) {
    pcl::console::print_error("%s\n", e.what());
    return 1;
  }
  return 0;
}
