/** \file pcl_simplex_reconstruct.cpp
 *  \brief Reconstruct a closed surface from a point cloud (no normals needed) with a deformable
 *         simplex mesh; pcl_tools style. */
#include "tool_io.h"
#include "tool_paths.h"

#include <pcl_simplex/core/triangulation.h>
#include <pcl_simplex/core/bvh_intersection_finder.h>
#include <pcl_simplex/eval/mesh_loading.h>
#include <pcl_simplex/mesh_conversion.h>
#include <pcl_simplex/simplex_mesh_reconstruction.h>

#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/common/io.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#ifdef PCL_SIMPLEX_HAVE_ORGANIZED
#include <pcl_simplex/flann_closest_point.h>
#include <pcl_simplex/io/organized_query_factory.h>
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace pcl::console;
using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;         // bad arguments, unreadable input, unwritable output
constexpr int kExitFailed = 2;        // the reconstruction failed (no mesh written)
constexpr int kExitIntersections = 3; // mesh written, but it still crosses itself

/** Everything the command line sets; defaults from the core and the adapter. */
struct Settings
{
  pcl_simplex::ReconstructionParams params;
  std::string start = "envelope";
  int sor = 0;
  std::string init;
  bool polygons = false;
  bool quiet = false;
  bool allow_intersections = false;
  std::vector<std::string> part_boxes;   ///< -part, as given
  std::vector<std::string> part_files;   ///< -part_indices
  std::string parts_output;
  std::vector<std::array<double, 6>> boxes;           ///< parsed -part boxes
  std::vector<std::vector<long long>> file_indices;   ///< read -part_indices files
};

/** The one place where the options are bound to their fields: help, parsing and ranges. The ranges
 *  are those of ReconstructionParams (core/reconstruction.h, deformation.h; validate() still checks
 *  the relations between fields, e.g. min_rigidity <= rigidity). */
OptionTable
makeOptions(Settings& s)
{
  pcl_simplex::ReconstructionParams& p = s.params;
  OptionTable t("input.{pcd,ply} output.{ply,vtk,obj}",
                "Fits a closed 2-simplex mesh to the points (Delingette 1994). Normals are not needed.");
  t.integer("-vertices", p.approach.initial_vertices, Range::closed(20, 5000000), "N",
            "vertices of the initial sphere: 20 n^2 with n = round(sqrt(N / 20))")
    .integer("-max_vertices", p.max_vertices, Range::closed(20, 50000000).orZero("from the data"), "N",
             "upper bound on the output vertices (and never more than the points): uniform 4x levels,\n"
             "then adaptive refinement; at least the initial mesh's vertices. 0: 20,000, up to 40,000 on\n"
             "a clean sample of a curved surface (k = 1, noise ratio x sqrt(points / 50,000) >= 0.05)")
    .integer("-iterations", p.dynamics.iterations, Range::closed(1, 1000000), "N", "iteration cap of each deformation run")
    .real("-alpha", p.dynamics.alpha, Range::openLow(0, 1), "A", "internal-force gain")
    .real("-beta", p.dynamics.beta, Range::closed(0, 1), "B", "external-force gain")
    .real("-damping", p.dynamics.damping, Range::closed(0.1, 1), "G", "damping")
    .integer("-rigidity", p.approach.rigidity, Range::closed(1, 64), "R", "rigidity (rings) of the first stage")
    .integer("-min_rigidity", p.levels.min_rigidity, Range::closed(1, 64), "R",
             "rigidity of the last level, at most -rigidity")
    .real("-distance", p.levels.distance, Range::openLow(0, 1), "D",
          "final attraction distance, fraction of the bounding-box diagonal")
    .real("-initial_distance", p.approach.distance, Range::openLow(0, 10), "D",
          "first-stage attraction distance, fraction of the diagonal, at least -distance")
    .real("-convergence", p.dynamics.convergence, Range::openLow(0, 1), "C",
          "stop a level when the mean displacement < C x the mean edge length")
    .real("-attraction", p.dynamics.data_attraction, Range::closed(0, 10), "W",
          "weight of the data-to-mesh attraction, 0 = the paper's force only")
    .integer("-neighbors", p.data.neighbors, Range::closed(0, 64), "K",
             "attract to the mean of the K nearest points, 1 = closest point,\n"
             "0 = from the data's noise ratio: 1 on one clean sample, 4 on clean\n"
             "scans, up to 32")
    .real("-attraction_max_edge", p.dynamics.attraction_max_edge, Range::closed(0, 1e6), "E",
          "the data-to-mesh pull acts on levels whose mean edge is at most E x the\n"
          "median point spacing, 0 = every level")
    .integer("-refine_passes", p.refinement.passes, Range::closed(0, 1000), "N", "largest number of refinement passes")
    .real("-coarsen", p.coarsening.threshold, Range::closed(0, 100), "F",
          "at the vertex budget, merge faces whose criteria sum below F x the refinement\n"
          "threshold, then refine on, 0 = off")
    .integer("-coarsen_cycles", p.coarsening.cycles, Range::closed(0, 1000), "N", "coarsening cycles at the budget")
    .integer("-untangle", p.cleanup.untangle_passes, Range::closed(0, 100), "N",
             "passes of self-intersection removal after the fit, 0 = off (the crossings\n"
             "are then only counted)")
    .real("-gamma", p.adaptation.gamma, Range::closed(0, 0.5), "G", "metric-parameter adaptation gain, 0 = off")
    .integer("-adapt_every", p.adaptation.every, Range::atLeast(1), "P", "iterations between adaptations")
    .real("-refine", p.refinement.threshold, Range::closed(0, 10), "T",
          "faces whose refinement criterion exceeds T x the initial mean face area are\n"
          "split, 0 = no refinement")
    .real("-refine_noise", p.refinement.noise_stop, Range::closed(0, 100), "F",
          "stop refining before the budget once the faces' RMS residual is at most F x the\n"
          "noise a target keeps (the data's noise deviation / sqrt(K)), 0 = refine to the budget")
    .real("-open_missing", p.cleanup.open_missing, Range::closed(0, 1000), "K",
          "leave out faces with no data point within K x the median point spacing\n"
          "(opens the surface where the data is missing), 0 = closed")
    .integer("-contour_iterations", p.cleanup.contour_iterations, Range::closed(0, 100000), "N",
             "iterations in which the contours of the opened holes move to the border of the data")
    .real("-outliers", p.data.outlier_factor, Range::openLow(1, 1e6).orZero(), "F",
          "ignore points whose 8th nearest neighbour is farther than F x the median\n"
          "8th-neighbour distance, 0 = keep all")
    .integer("-sor", s.sor, Range::closed(0, 1000), "K",
             "drop outliers first (pcl::StatisticalOutlierRemoval, K neighbours,\n1 standard deviation), 0 = off")
    .integer("-threads", p.threads, Range::closed(0, 1024), "T",
             "OpenMP threads, 0 = one thread or all, chosen by timing the deformation steps")
    .text("-start", s.start, "envelope|sphere|sheet",
          "initial mesh: the envelope of the data (its genus; when the data encloses no volume,\n"
          "for a single view the sheet over the camera's directions fitted along its rays, a\n"
          "plane patch for a height field, a sphere for an open scan of a closed object), a\n"
          "sphere of -vertices vertices, or an open sheet draped over the points as the file's\n"
          "VIEWPOINT sees them (along the rays for a pinhole range image)")
    .integer("-envelope_resolution", p.approach.envelope.resolution, Range::closed(16, 1024), "N",
             "voxels along the diagonal of the envelope's grid (holes narrower than about\n"
             "2 voxels are closed)")
    .integer("-envelope_vertices", p.approach.envelope.vertices, Range::atLeast(20), "N",
             "vertices of the envelope after decimation (at most -max_vertices / 2)")
    .text("-init", s.init, "mesh.{ply,vtk,obj}",
          "closed triangle mesh to start from instead of a sphere (T triangles give a\n"
          "simplex mesh of T vertices: at most -max_vertices)")
    .defaultText("sphere")
    .texts("-part", s.part_boxes, "xmin,ymin,zmin,xmax,ymax,zmax",
           "a model from parts (paper 4.4): the points in this box are one part (a point in\n"
           "several boxes goes to the first). Each part is fitted from a sphere, the parts are\n"
           "connected where their points meet and the joined mesh is refitted to all the points.\n"
           "The points in no part form one more part")
    .texts("-part_indices", s.part_files, "file.txt",
           "a part as a list of point indices (0-based, whitespace-separated), with or\n"
           "without -part")
    .text("-parts_output", s.parts_output, "parts.{ply,vtk,obj}",
          "also write the fitted parts before they are joined")
    .flag("-polygons", s.polygons,
          "write the simplex faces as polygons instead of triangles; they are not planar:\n"
          "OBJ readers that triangulate (Open3D) may read 0 triangles from an .obj, use .ply")
    .flag("-allow_intersections", s.allow_intersections,
          "exit 0 even when the mesh still crosses itself after the clean-up")
    .flag("-quiet", s.quiet, "no progress bar")
    .positionals(2, 2)
    .note("Exit codes: 0 written; 1 bad arguments, unreadable input or unwritable output (nothing written);\n"
          "  2 the reconstruction failed, or two parts that meet could not be connected (nothing written);\n"
          "  3 written, but self-intersections remain after the clean-up (-untangle; use -allow_intersections\n"
          "  to accept them with exit 0).");
  return t;
}

} // namespace

/** Parse the -part boxes and read the -part_indices files into s; false (with a printed error). */
bool
parseParts(Settings& s)
{
  std::string error;
  for (const std::string& word : s.part_boxes) {
    std::vector<double> v;
    if (!pcl_simplex::tools::parseRealList("-part", word, 6, v, error)) {
      print_error("%s\n", error.c_str());
      return false;
    }
    if (!(v[0] < v[3] && v[1] < v[4] && v[2] < v[5])) {
      print_error("-part %s: expected xmin,ymin,zmin,xmax,ymax,zmax with each min below its max\n", word.c_str());
      return false;
    }
    s.boxes.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  for (const std::string& path : s.part_files) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    if (!in || !(text << in.rdbuf())) {
      print_error("-part_indices %s: cannot read the file\n", path.c_str());
      return false;
    }
    std::vector<long long> indices;
    if (!pcl_simplex::tools::parseIndexList("-part_indices " + path, text.str(), indices, error)) {
      print_error("%s\n", error.c_str());
      return false;
    }
    s.file_indices.push_back(std::move(indices));
  }
  if (s.sor > 0 && !s.file_indices.empty()) {
    print_error("-part_indices number the input's points, -sor removes some of them: use one or the other\n");
    return false;
  }
  if (!s.parts_output.empty() && s.boxes.empty() && s.file_indices.empty()) {
    print_error("-parts_output needs parts (-part or -part_indices)\n");
    return false;
  }
  return true;
}

/** The parts of cloud: each -part box's points (a point in several boxes goes to the first), each
 *  -part_indices list, then the points in none of them when there are enough for a fit. False (with
 *  a printed error) for an index outside the cloud. */
bool
partsOf(const Settings& s, const pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<pcl::Indices>& parts)
{
  parts.assign(s.boxes.size(), {});
  std::vector<std::uint8_t> in_part(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    for (std::size_t b = 0; b < s.boxes.size(); ++b) {
      const auto& x = s.boxes[b];
      if (p.x >= x[0] && p.y >= x[1] && p.z >= x[2] && p.x <= x[3] && p.y <= x[4] && p.z <= x[5]) {
        parts[b].push_back(static_cast<pcl::index_t>(i));
        in_part[i] = 1;
        break;
      }
    }
  }
  for (std::size_t f = 0; f < s.file_indices.size(); ++f) {
    pcl::Indices part;
    for (const long long k : s.file_indices[f]) {
      if (k >= static_cast<long long>(cloud.size())) {
        print_error("-part_indices %s: index %lld is beyond the %zu points\n", s.part_files[f].c_str(), k, cloud.size());
        return false;
      }
      part.push_back(static_cast<pcl::index_t>(k));
      in_part[static_cast<std::size_t>(k)] = 1;
    }
    parts.push_back(std::move(part));
  }
  pcl::Indices rest;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (!in_part[i])
      rest.push_back(static_cast<pcl::index_t>(i));
  if (rest.size() >= pcl_simplex::kMinFitPoints)
    parts.push_back(std::move(rest));
  for (std::size_t k = 0; k < parts.size(); ++k)
    print_info("  part %zu: %zu points%s\n", k + 1, parts[k].size(),
               k >= s.boxes.size() + s.file_indices.size() ? " (in no box or list)" : "");
  return true;
}

/** What main() has settled before the fit. */
struct Run
{
  Settings& s;
  const std::string& input;
  const std::string& output;
  const pcl_simplex::SimplexMesh& initial_mesh;
  TicToc& total;
};

/** The field called name (or, if absent, alt) of blob, or nullptr. */
const pcl::PCLPointField*
findField(const pcl::PCLPointCloud2& blob, const std::string& name, const std::string& alt = "")
{
  for (const auto& f : blob.fields)
    if (f.name == name || (!alt.empty() && f.name == alt))
      return &f;
  return nullptr;
}

/** Byte address of point i's field f. */
const std::uint8_t*
fieldOf(const pcl::PCLPointCloud2& blob, std::size_t i, const pcl::PCLPointField& f)
{
  return blob.data.data() + (i / blob.width) * blob.row_step + (i % blob.width) * blob.point_step + f.offset;
}

/** The input points with their colour (PCL's packed rgb or rgba, 4 bytes) or intensity (any
 *  numeric type); positions from xyz, read from coordinates of any numeric type. */
template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr
withFields(const pcl::PCLPointCloud2& blob, const pcl::PointCloud<pcl::PointXYZ>& xyz)
{
  typename pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
  cloud->resize(xyz.size());
  cloud->width = xyz.width;
  cloud->height = xyz.height;
  cloud->is_dense = xyz.is_dense;
  cloud->sensor_origin_ = xyz.sensor_origin_;
  cloud->sensor_orientation_ = xyz.sensor_orientation_;
  const pcl::PCLPointField* colour = findField(blob, "rgba", "rgb");
  const pcl::PCLPointField* intensity = findField(blob, "intensity");
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    PointT& q = (*cloud)[i];
    q.x = xyz[i].x;
    q.y = xyz[i].y;
    q.z = xyz[i].z;
    if constexpr (pcl::traits::has_color_v<PointT>) {
      std::uint32_t packed = 0;
      if (colour && pcl::getFieldSize(colour->datatype) == 4)
        std::memcpy(&packed, fieldOf(blob, i, *colour), 4);
      if (colour && colour->name == "rgb")
        packed |= 0xff000000u; // rgb has no alpha: opaque
      q.rgba = packed;
    }
    if constexpr (pcl::traits::has_intensity_v<PointT>) {
      const double value = intensity ? pcl_simplex::eval::readFieldNumber(fieldOf(blob, i, *intensity), intensity->datatype) : 0.0;
      q.intensity = static_cast<float>(value);
    }
  }
  return cloud;
}

/** Outlier removal, the fit, the output and its report; the exit code. xyz holds the positions of
 *  cloud (the organized closest-point query is built on them). */
template <typename PointT>
int
fitAndSave(const Run& run, typename pcl::PointCloud<PointT>::Ptr cloud, pcl::PointCloud<pcl::PointXYZ>::Ptr xyz)
{
  Settings& s = run.s;
  const std::string& output = run.output;
  const pcl_simplex::SimplexMesh& initial_mesh = run.initial_mesh;
  TicToc& total = run.total;
  pcl_simplex::ReconstructionParams& p = s.params;
  if (s.sor > 0) {
    pcl::StatisticalOutlierRemoval<PointT> filter;
    filter.setInputCloud(cloud);
    filter.setMeanK(s.sor);
    filter.setStddevMulThresh(1.0);
    typename pcl::PointCloud<PointT>::Ptr kept(new pcl::PointCloud<PointT>);
    filter.filter(*kept);
    print_info("  statistical outlier removal (k = %d): %zu points kept\n", s.sor, kept->size());
    kept->sensor_origin_ = cloud->sensor_origin_;
    cloud = kept;
    xyz.reset(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::copyPointCloud(*kept, *xyz);
  }

  pcl::SimplexMeshReconstruction<PointT> simplex;
  simplex.setParameters(p);
  simplex.setOutputPolygons(s.polygons);
  if (!s.init.empty())
    simplex.setInitialMesh(initial_mesh);
  simplex.setInputCloud(cloud);
  if (!s.boxes.empty() || !s.file_indices.empty()) {
    std::vector<pcl::Indices> parts;
    if (!partsOf(s, *xyz, parts))
      return kExitError;
    simplex.setParts(std::move(parts));
  }
#ifdef PCL_SIMPLEX_HAVE_ORGANIZED
  // Organized input from a pinhole range camera: O(1) closest point by projection onto the image
  // (paper §3.3), with the kd-tree as fallback for far queries. Other organized clouds (e.g. the
  // Stanford range grids, which no pinhole model fits) keep the kd-tree.
  if (xyz->isOrganized()) {
    try {
      pcl_simplex::io::PinholeFit fit;
      auto organized = pcl_simplex::io::makePinholeClosestPoint(*xyz, {}, &fit);
      if (organized) {
        organized->setFallback(std::make_shared<pcl_simplex::FlannClosestPoint>(organized->validPoints()));
        print_info("  organized %u x %u cloud: pinhole projection fits, O(1) closest point\n", cloud->width,
                   cloud->height);
        simplex.setClosestPointQuery(std::move(organized));
        simplex.setPinholeView(true);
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
  if (!s.quiet)
    simplex.setProgressInfoCallback([&](const pcl_simplex::ProgressInfo& info) {
      const auto now = std::chrono::steady_clock::now();
      if (info.stage == 0) { // start-up: each step as it ends
        drew = true;
        std::fprintf(stderr, "\r  [stage 0] %s (%.1f s)%-60s", info.task != nullptr ? info.task : "start-up", info.elapsed, "");
      }
      else if (now - start > std::chrono::seconds(1) && now - last > std::chrono::milliseconds(500)) {
        last = now;
        drew = true;
        std::fprintf(stderr, "\r  [stage %d] iteration %5d  %zu vertices  mean distance %.4g  %3.0f %%, ~%.0f s left (estimate)   ",
                     info.stage, info.iteration, info.vertices, info.residual, 100.0 * info.fraction_done,
                     info.seconds_left);
      }
      return true;
    });
  TicToc tt;
  tt.tic();
  print_highlight("Reconstructing ");
  if (p.max_vertices > 0)
    print_info("(up to %d vertices)\n", p.max_vertices);
  else
    print_info("(vertex budget from the data)\n");
  pcl::PolygonMesh mesh;
  simplex.reconstruct(mesh);
  if (drew)
    std::fprintf(stderr, "\n");
  if (mesh.polygons.empty()) {
    print_error("Reconstruction failed (see the error above)\n");
    return kExitFailed;
  }
  const double fit_ms = tt.toc();
  if (!s.parts_output.empty()) {
    pcl::PolygonMesh parts_mesh;
    pcl_simplex::toPolygonMesh(simplex.getPartsResult().parts, s.polygons, parts_mesh);
    if (!pcl_simplex::tools::saveMeshAtomically(s.parts_output, parts_mesh))
      return kExitError;
  }
  // A model from parts whose parts meet but could not be joined is no model of the object.
  if (!simplex.getParts().empty())
    for (const auto& j : simplex.getPartsResult().junctions)
      if (!j.problem.empty()) {
        print_error("Parts %u and %u meet at %zu points but were not connected (%s): %s not written%s\n",
                    j.contact.a + 1, j.contact.b + 1, j.contact.points, j.problem.c_str(), output.c_str(),
                    s.parts_output.empty() ? "" : " (the parts apart are in -parts_output)");
        return kExitFailed;
      }
  if (!pcl_simplex::tools::saveMeshAtomically(output, mesh))
    return kExitError;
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
  // Self-intersections left: after untangle(), or counted here when it is off (-untangle 0).
  std::size_t crossing = r.untangled.final_triangles;
  if (r.untangled.initial_triangles > 0)
    print_info("  self-intersecting triangles: %zu, after %zu faces given their surface point and %d untangle "
               "passes %zu\n",
               r.untangled.initial_triangles, r.untangled.on_surface_faces, r.untangled.passes,
               r.untangled.final_triangles);
  if (p.cleanup.untangle_passes == 0) {
    const std::vector<std::uint8_t> flags =
      pcl_simplex::BvhIntersectionFinder(p.threads).intersectingTriangles(pcl_simplex::toTriangleMesh(
        r.mesh, pcl_simplex::TriangulationMode::FaceFan, nullptr, {}, r.facePoints()));
    crossing = static_cast<std::size_t>(std::count(flags.begin(), flags.end(), std::uint8_t(1)));
    print_info("  self-intersecting triangles: %zu (-untangle 0: not removed)\n", crossing);
  }
  if (!simplex.getParts().empty()) {
    const pcl_simplex::PartsResult& pr = simplex.getPartsResult();
    for (std::size_t k = 0; k < pr.part_fits.size(); ++k)
      print_info("  part %zu: %zu simplex vertices, %zu holes where its data ends, vertex-to-data distance mean %g\n",
                 k + 1, pr.part_vertices[k], pr.part_fits[k].end_contours, pr.part_fits[k].mean_distance);
    std::size_t joints = 0;
    for (const auto& j : pr.junctions) {
      joints += j.problem.empty();
      print_info("  parts %u and %u meet at %zu points: %s\n", j.contact.a + 1, j.contact.b + 1, j.contact.points,
                 j.problem.empty() ? ("connected (T4), a tube of " + std::to_string(j.vertices) + " vertices").c_str()
                                   : ("not connected: " + j.problem).c_str());
    }
    print_info("  %zu of %zu parts' junctions connected (%zu cut zones found)\n", joints, pr.junctions.size(),
               pr.cut_zones);
    if (!s.parts_output.empty())
      print_info("  parts before joining written to %s\n", s.parts_output.c_str());
  }
  else if (r.start == pcl_simplex::InitialShape::Envelope)
    print_info("  started from the envelope of the data: genus %ld, %zu components (voxel %g, closing radius %g)\n",
               r.envelope.genus, r.envelope.components, r.envelope.voxel, r.envelope.closing_radius);
  else if (r.start == pcl_simplex::InitialShape::Sheet)
    print_info("  started from an open sheet draped over the data %s\n",
               r.along_rays
                 ? "along the rays from the viewpoint, fitted along them (a height field over the image)"
               : r.sheet == pcl_simplex::SheetView::Sensor ? "along the rays from the viewpoint"
                                                         : "along the normal of its principal plane");
  else if (r.start == pcl_simplex::InitialShape::Plane)
    print_info("  started from a plane patch over the data%s%s\n",
               p.approach.start == pcl_simplex::InitialShape::Envelope ? ": " : "",
               p.approach.start == pcl_simplex::InitialShape::Envelope ? r.envelope.reason.c_str() : "");
  else if (p.approach.start == pcl_simplex::InitialShape::Envelope && s.init.empty())
    print_info("  started from a sphere: %s\n", r.envelope.reason.c_str());
  if (p.data.neighbors == 0)
    print_info("  attraction to the mean of %d nearest points (noise ratio %.2f, -neighbors 0)\n",
               simplex.getUsedNeighbors(), simplex.getNoiseRatio());
  print_info("  noise deviation of the data %g (%.3g x the point spacing)", r.noise_sigma,
             r.point_spacing > 0.0 ? r.noise_sigma / r.point_spacing : 0.0);
  if (r.face_residual > 0.0 && !r.refinement_at_noise)
    print_info(", faces' RMS residual %g at the last refinement pass below the budget", r.face_residual);
  print_info("\n");
  if (r.refinement_at_noise)
    print_info("  refinement stopped below the budget: the faces' RMS residual %g is within %g x the noise a "
               "target keeps (noise deviation %g / sqrt(%d); -refine_noise 0 refines to the budget)\n",
               r.face_residual, p.refinement.noise_stop, r.noise_sigma, r.neighbors);
  if (simplex.getRemovedOutliers() > 0)
    print_info("  %zu isolated points ignored (-outliers %g)\n", simplex.getRemovedOutliers(), p.data.outlier_factor);
  if (r.end_contours > 0)
    print_info("  %zu holes opened where no data lies within %g x the point spacing %g, their contours fitted to "
               "the border of the data (%zu faces removed; -open_missing 0 keeps it closed)\n",
               r.end_contours, p.cleanup.open_missing, r.point_spacing, r.opened_faces);
  if (r.zones_kept_closed > 0)
    print_info("  %zu zones without data kept closed (they touch a hole or cannot be cut)\n", r.zones_kept_closed);
  std::string stages;
  for (const auto& t : r.stage_times)
    stages += (stages.empty() ? "" : ", ") + t.stage + " " + std::to_string(static_cast<long>(std::lround(t.seconds * 1000)));
  print_info("  fit %.0f ms (%s ms), total %.0f ms\n", fit_ms, stages.c_str(), total.toc());
  if (crossing > 0) {
    if (s.allow_intersections) {
      print_warn("%s crosses itself: %zu self-intersecting triangles remain (accepted: -allow_intersections)\n",
                 output.c_str(), crossing);
      return kExitOk;
    }
    print_error("%s was written but crosses itself: %zu self-intersecting triangles remain %s (-allow_intersections "
                "accepts them); exit code %d\n",
                output.c_str(), crossing,
                p.cleanup.untangle_passes == 0 ? "(-untangle 0: none removed; -untangle N removes them)"
                                       : "after the clean-up (more -untangle passes or another -max_vertices may "
                                         "remove them)",
                kExitIntersections);
    return kExitIntersections;
  }
  return kExitOk;
}

int
main(int argc, char** argv)
{
  Settings s;
  OptionTable table = makeOptions(s);
  std::vector<std::string> positional;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, positional); code >= 0)
    return code;
  print_info("Reconstruct a surface with a deformable simplex mesh. For more information, use: %s -h\n", argv[0]);
  const std::string input = positional[0], output = positional[1];
  const std::string out_ext = pcl_simplex::tools::extension(output);
  if (out_ext != ".ply" && out_ext != ".vtk" && out_ext != ".obj") {
    print_error("Output must be .ply, .vtk or .obj, got '%s'\n", output.c_str());
    return kExitError;
  }
  std::string error;
  if (!pcl_simplex::tools::checkOutputFile(output, {input, s.init}, error)) {
    print_error("%s\n", error.c_str());
    return kExitError;
  }
  if (!s.parts_output.empty()) {
    const std::string parts_ext = pcl_simplex::tools::extension(s.parts_output);
    if (parts_ext != ".ply" && parts_ext != ".vtk" && parts_ext != ".obj") {
      print_error("-parts_output must be .ply, .vtk or .obj, got '%s'\n", s.parts_output.c_str());
      return kExitError;
    }
    if (s.parts_output == output ||
        !pcl_simplex::tools::checkOutputFile(s.parts_output, {input, s.init}, error)) {
      print_error("%s\n", s.parts_output == output ? "-parts_output is the output file" : error.c_str());
      return kExitError;
    }
  }
  pcl_simplex::ReconstructionParams& p = s.params;
  if (s.start != "envelope" && s.start != "sphere" && s.start != "sheet") {
    print_error("-start %s: expected envelope, sphere or sheet\n", s.start.c_str());
    return kExitError;
  }
  p.approach.start = s.start == "sphere"  ? pcl_simplex::InitialShape::Sphere
                     : s.start == "sheet" ? pcl_simplex::InitialShape::Sheet
                                          : pcl_simplex::InitialShape::Envelope;
  if (p.levels.min_rigidity > p.approach.rigidity && !table.given("-min_rigidity"))
    p.levels.min_rigidity = p.approach.rigidity;
  try {
    p.validate();
  } catch (const std::exception& e) {
    print_error("Invalid parameter: %s\n", e.what());
    return kExitError;
  }
  if (!parseParts(s))
    return kExitError;
  if (s.polygons && out_ext == ".obj")
    print_warn("-polygons: the simplex faces are not planar; OBJ readers that triangulate them (Open3D) may read "
               "0 triangles from %s (.ply keeps them)\n", output.c_str());

  // The vertex budget is an upper bound: an initial mesh above it is refused before any work.
  pcl_simplex::SimplexMesh initial_mesh;
  if (!s.init.empty()) {
    pcl::PolygonMesh init_mesh;
    if (!pcl_simplex::tools::loadMesh(s.init, init_mesh))
      return kExitError;
    try {
      initial_mesh = pcl_simplex::simplexMeshFromPolygonMesh(init_mesh);
    } catch (const std::exception& e) {
      print_error("Cannot start from %s: %s\n", s.init.c_str(), e.what());
      return kExitError;
    }
    if (p.max_vertices > 0 && initial_mesh.numVertices() > static_cast<std::size_t>(p.max_vertices)) {
      print_error("-init %s: its %zu triangles give a simplex mesh of %zu vertices, more than -max_vertices %d "
                  "(raise -max_vertices or start from a coarser mesh)\n",
                  s.init.c_str(), init_mesh.polygons.size(), initial_mesh.numVertices(), p.max_vertices);
      return kExitError;
    }
    if (table.given("-vertices"))
      print_warn("-vertices is ignored with -init (the initial mesh is %s)\n", s.init.c_str());
  }
  else if (p.max_vertices > 0 && pcl_simplex::sphereVertexCount(p.approach.initial_vertices) > p.max_vertices) {
    const long n = std::lround(std::sqrt(pcl_simplex::sphereVertexCount(p.approach.initial_vertices) / 20.0));
    const long largest = static_cast<long>(std::floor(std::sqrt(p.max_vertices / 20.0))); // >= 1: max >= 20
    print_error("-vertices %d gives an initial sphere of %ld vertices (20 x %ld^2), more than -max_vertices %d "
                "(use -vertices %ld or less, or raise -max_vertices)\n",
                p.approach.initial_vertices, 20 * n * n, n, p.max_vertices, 20 * largest * largest);
    return kExitError;
  }

  TicToc total;
  total.tic();
  print_highlight("Loading ");
  print_value("%s\n", input.c_str());
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  std::string load_error;
  Eigen::Vector4f viewpoint = Eigen::Vector4f::Zero();
  if (!pcl_simplex::tools::loadCloud(input, blob, &viewpoint))
    return kExitError;
  if (!pcl_simplex::tools::toPointXYZ(blob, *xyz, load_error)) {
    print_error("Cannot read the points of %s: %s\n", input.c_str(), load_error.c_str());
    return kExitError;
  }
  xyz->sensor_origin_ = viewpoint; // the file's VIEWPOINT: an open start is laid out as it sees the points
  print_info("  %zu points\n", xyz->size());
  // The output vertices take the colour (as rgb: PCL writes it to PLY and VTK; alpha is dropped) or
  // the intensity of their nearest input point.
  const Run run{s, input, output, initial_mesh, total};
  if (findField(blob, "rgba", "rgb")) {
    print_info("  colour carried to the output vertices\n");
    return fitAndSave<pcl::PointXYZRGB>(run, withFields<pcl::PointXYZRGB>(blob, *xyz), xyz);
  }
  if (findField(blob, "intensity")) {
    print_info("  intensity carried to the output vertices\n");
    return fitAndSave<pcl::PointXYZI>(run, withFields<pcl::PointXYZI>(blob, *xyz), xyz);
  }
  return fitAndSave<pcl::PointXYZ>(run, xyz, xyz);
}
