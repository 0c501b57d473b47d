/** \file pcl_simplex_perturb.cpp
 *  \brief Robustness inputs: add Gaussian noise and uniform outliers to a cloud, or sample an
 *         analytic torus (with its reference mesh). Fixed seeds; pcl_tools style.
 *
 *  pcl_simplex_perturb input.{pcd,ply} output.{pcd,ply} [-noise F] [-outliers F] [-seed S]
 *  pcl_simplex_perturb -torus N output.{pcd,ply} [-reference torus.{ply,vtk,obj}] [-noise F] [-outliers F] */
#include "tool_io.h"
#include "tool_paths.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/io/atomic_save.h>

#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace pcl::console;
using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;

namespace {

/** Everything the command line sets. */
struct Settings
{
  double noise = 0.0;
  double outliers = 0.0;
  long long seed = 1;
  int torus = 0;
  std::string reference;
};

/** The one place where the options are bound to their fields: help, parsing and ranges. */
OptionTable
makeOptions(Settings& s)
{
  OptionTable t("input.{pcd,ply} output.{pcd,ply}  |  -torus N output.{pcd,ply}",
                "Adds Gaussian noise and uniform outliers to a cloud, or samples a torus R = 1, a = 0.4.\n"
                "  The output is binary PCD or PLY, by its extension.");
  t.real("-noise", s.noise, Range::openHigh(0, 1), "F", "Gaussian noise, sigma = F x the bounding-box diagonal")
    .real("-outliers", s.outliers, Range::closed(0, 10), "F",
          "add F x (number of points) uniform outliers in the bounding box grown by 10 %")
    .integer("-seed", s.seed, Range::closed(0, 4294967295.0), "S", "random seed")
    .integer("-torus", s.torus, Range::closed(10, 100000000), "N",
             "instead of an input: N points uniformly on the torus")
    .defaultText("off")
    .text("-reference", s.reference, "torus.{ply,vtk,obj}", "with -torus: also write the torus as a fine mesh")
    .positionals(1, 2)
    .note("Exit codes: 0 written; 1 bad arguments, unreadable input or unwritable output (nothing written).");
  return t;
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
  const bool torus = table.given("-torus");
  if (files.size() != (torus ? 1u : 2u)) {
    print_error(torus ? "With -torus give only the output file, got %zu file arguments (see -h)\n"
                      : "Expected an input and an output file, got %zu file arguments (see -h)\n",
                files.size());
    return 1;
  }
  if (!s.reference.empty() && !torus) {
    print_error("-reference needs -torus (it writes the torus mesh)\n");
    return 1;
  }
  const std::string input = torus ? "" : files[0];
  const std::string output = files.back();
  std::string error;
  try {
    pcl_simplex::io::cloudFileFormat(output); // .pcd or .ply, refused before any work
  } catch (const std::exception& e) {
    print_error("%s\n", e.what());
    return 1;
  }
  const std::string ref_ext = pcl_simplex::tools::extension(s.reference);
  if (!s.reference.empty() && ref_ext != ".ply" && ref_ext != ".vtk" && ref_ext != ".obj") {
    print_error("-reference %s: expected a .ply, .vtk or .obj mesh name\n", s.reference.c_str());
    return 1;
  }
  if (!pcl_simplex::tools::checkOutputFile(output, {input}, error) ||
      (!s.reference.empty() && !pcl_simplex::tools::checkOutputFile(s.reference, {output}, error, "-reference"))) {
    print_error("%s\n", error.c_str());
    return 1;
  }

  std::mt19937 rng(static_cast<unsigned>(s.seed));
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::PolygonMesh reference_mesh;
  if (torus) {
    const double R = 1.0, a = 0.4;
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    // Uniform by area: accept v with probability (R + a cos v) / (R + a).
    while (static_cast<int>(cloud.size()) < s.torus) {
      const double u = 2 * M_PI * u01(rng), v = 2 * M_PI * u01(rng);
      if (u01(rng) * (R + a) > R + a * std::cos(v))
        continue;
      cloud.push_back(pcl::PointXYZ(static_cast<float>((R + a * std::cos(v)) * std::cos(u)),
                                    static_cast<float>((R + a * std::cos(v)) * std::sin(u)),
                                    static_cast<float>(a * std::sin(v))));
    }
    if (!s.reference.empty()) {
      const pcl_simplex::TriangleMesh t = pcl_simplex::torusTriangles(R, a, 400, 160);
      pcl::PointCloud<pcl::PointXYZ> v;
      for (const auto& p : t.points)
        v.push_back(pcl::PointXYZ(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)));
      pcl::PolygonMesh& mesh = reference_mesh;
      pcl::toPCLPointCloud2(v, mesh.cloud);
      for (const auto& tri : t.triangles) {
        pcl::Vertices poly;
        poly.vertices = {static_cast<pcl::index_t>(tri[0]), static_cast<pcl::index_t>(tri[1]),
                         static_cast<pcl::index_t>(tri[2])};
        mesh.polygons.push_back(poly);
      }
    }
  }
  else if (!pcl_simplex::tools::loadPointXYZ(input, cloud))
    return 1;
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
  if (s.noise > 0.0 && !(diag > 0.0)) {
    print_error("-noise: the points have zero extent (all coincide), there is no diagonal to scale the noise\n");
    return 1;
  }
  if (s.noise > 0.0) {
    std::normal_distribution<double> g(0.0, s.noise * diag);
    for (auto& p : finite) {
      p.x += static_cast<float>(g(rng));
      p.y += static_cast<float>(g(rng));
      p.z += static_cast<float>(g(rng));
    }
  }
  const Eigen::Vector3f grow = 0.05f * (hi - lo);
  std::uniform_real_distribution<float> ux(lo.x() - grow.x(), hi.x() + grow.x()), uy(lo.y() - grow.y(), hi.y() + grow.y()),
      uz(lo.z() - grow.z(), hi.z() + grow.z());
  const std::size_t n_out = static_cast<std::size_t>(std::lround(s.outliers * finite.size()));
  for (std::size_t i = 0; i < n_out; ++i)
    finite.push_back(pcl::PointXYZ(ux(rng), uy(rng), uz(rng)));
  finite.width = static_cast<std::uint32_t>(finite.size());
  finite.height = 1;
  try {
    pcl_simplex::io::saveCloudAtomic(output, finite, /*binary=*/true);
  } catch (const std::exception& e) {
    print_error("%s\n", e.what());
    return 1;
  }
  if (!s.reference.empty() && !pcl_simplex::tools::saveMeshAtomically(s.reference, reference_mesh))
    return 1;
  print_info("%s: %zu points (noise %g x diagonal, %zu outliers)\n", output.c_str(), finite.size(), s.noise, n_out);
  return 0;
}
