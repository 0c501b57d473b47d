/** \file pcl_simplex_volume.cpp
 *  \brief Fit a simplex mesh to an iso-surface (or the edges) of a volume image (CT, MR): the
 *         paper's CT skull; pcl_tools style. Every option lives in one table (kOptions below),
 *         which gives the parser, the help and the defaults. */
#include "tool_io.h"

#include <pcl_simplex/core/volume_reconstruction.h>
#include <pcl_simplex/mesh_conversion.h>
#include <pcl_simplex/volume/volume_reader.h>

#include <pcl/console/print.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

using namespace pcl::console;

namespace {

constexpr int kExitOk = 0, kExitBadInput = 1, kExitFitFailed = 2;

/** Everything the command line sets. */
struct Settings
{
  pcl_simplex::VolumeFitParams volume;
  pcl_simplex::ReconstructionParams fit = pcl_simplex::volumeReconstructionDefaults();
  bool have_iso = false, edge = false, polygons = false, quiet = false, help = false;
};

/** One command-line option: its name, value placeholder (empty for a switch), meaning, and how it
  * reads its value into the settings (false + message when the value is bad). */
struct Option
{
  const char* name;
  const char* value;
  const char* meaning;
  std::function<bool(Settings&, const std::string&, std::string&)> set;
  std::function<std::string(const Settings&)> current; ///< printed as the default
};

bool
readDouble(const std::string& text, double& out)
{
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    return false;
  out = v;
  return true;
}

bool
readInt(const std::string& text, long lo, long hi, long& out)
{
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    return false;
  out = v;
  return true;
}

std::string
number(double v)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

template <class Field>
Option
real(const char* name, const char* value, const char* meaning, Field field)
{
  return {name, value, meaning,
          [field](Settings& s, const std::string& text, std::string& error) {
            double v = 0.0;
            if (!readDouble(text, v)) {
              error = "cannot read '" + text + "' as a number";
              return false;
            }
            field(s) = v;
            return true;
          },
          [field](const Settings& s) {
            Settings copy = s;
            return number(field(copy));
          }};
}

template <class Field>
Option
integer(const char* name, const char* value, const char* meaning, Field field)
{
  return {name, value, meaning,
          [field](Settings& s, const std::string& text, std::string& error) {
            long v = 0;
            if (!readInt(text, 0, INT_MAX, v)) {
              error = "cannot read '" + text + "' as a non-negative integer";
              return false;
            }
            field(s) = static_cast<std::remove_reference_t<decltype(field(s))>>(v);
            return true;
          },
          [field](const Settings& s) {
            Settings copy = s;
            return std::to_string(field(copy));
          }};
}

/** An option taking one of a few names, each standing for a value of a field. */
template <class Value, class Field>
Option
choice(const char* name, const char* meaning, std::vector<std::pair<std::string, Value>> names, Field field)
{
  std::string list;
  for (const auto& n : names)
    list += (list.empty() ? "" : ", ") + n.first;
  return {name, "NAME", meaning,
          [names, field, list](Settings& s, const std::string& text, std::string& error) {
            for (const auto& [n, value] : names)
              if (text == n) {
                field(s) = value;
                return true;
              }
            error = "expected one of " + list + ", got '" + text + "'";
            return false;
          },
          [names, field](const Settings& s) {
            Settings copy = s;
            for (const auto& [n, value] : names)
              if (field(copy) == value)
                return n;
            return std::string("?");
          }};
}

Option
flag(const char* name, const char* meaning, bool Settings::*member)
{
  return {name, "", meaning,
          [member](Settings& s, const std::string&, std::string&) {
            s.*member = true;
            return true;
          },
          [](const Settings&) { return std::string("off"); }};
}

// The options, with the meaning of each (defaults are printed from a default Settings).
const std::vector<Option> kOptions = {
  real("-iso", "V", "iso-value of the surface: its voxel-edge crossings are the data points",
       [](Settings& s) -> double& { return s.volume.iso; }),
  flag("-edge", "attract to the nearest maximum of the gradient magnitude along the normal instead of the iso crossing",
       &Settings::edge),
  real("-min_gradient", "G", "-edge: smallest gradient magnitude of an edge (value per mm), 0 = half the median at the iso points",
       [](Settings& s) -> double& { return s.volume.min_gradient; }),
  real("-step", "S", "march step along the normal, fraction of the smallest voxel spacing, (0,1]",
       [](Settings& s) -> double& { return s.volume.line.step; }),
  integer("-max_steps", "N", "most steps on each side of a vertex (longer searches take longer steps)",
          [](Settings& s) -> int& { return s.volume.line.max_steps; }),
  choice("-polarity",
         "side of the object: bright (values above the iso-value inside, CT bone and skin), dark, or any "
         "crossing",
         std::vector<std::pair<std::string, pcl_simplex::Polarity>>{{"bright", pcl_simplex::Polarity::BrighterInside},
                                                                    {"dark", pcl_simplex::Polarity::DarkerInside},
                                                                    {"any", pcl_simplex::Polarity::Any}},
         [](Settings& s) -> pcl_simplex::Polarity& { return s.volume.line.polarity; }),
  real("-open_cuts", "K", "leave out the faces spanning a cut of the object by the image border (on the border plane "
       "or K voxels inside the object), 0 = keep them", [](Settings& s) -> double& { return s.volume.open_cuts; }),
  real("-min_piece", "F", "where faces are left out, leave out the pieces of the rest with fewer than F of its faces",
       [](Settings& s) -> double& { return s.volume.min_piece; }),
  integer("-stride", "K", "keep every K-th iso-surface point for the fit",
          [](Settings& s) -> std::size_t& { return s.volume.point_stride; }),
  integer("-vertices", "N", "vertices of the initial sphere (rounded to 20 n^2)",
          [](Settings& s) -> int& { return s.fit.approach.initial_vertices; }),
  integer("-max_vertices", "N",
          "upper bound on the output's simplex vertices: uniform 4x levels, then adaptive refinement; 0: 20,000",
          [](Settings& s) -> int& { return s.fit.max_vertices; }),
  integer("-iterations", "N", "iteration cap of each deformation run", [](Settings& s) -> int& { return s.fit.dynamics.iterations; }),
  real("-alpha", "A", "internal-force gain in (0,1]", [](Settings& s) -> double& { return s.fit.dynamics.alpha; }),
  real("-beta", "B", "external-force gain in [0,1]", [](Settings& s) -> double& { return s.fit.dynamics.beta; }),
  real("-damping", "G", "damping in [0.1,1]", [](Settings& s) -> double& { return s.fit.dynamics.damping; }),
  choice("-constraint",
         "internal force: curvature (mean-curvature continuity over the rigidity rings), normal (normal "
         "continuity, a membrane) or none",
         std::vector<std::pair<std::string, pcl_simplex::ShapeConstraint>>{
           {"curvature", pcl_simplex::ShapeConstraint::MeanCurvatureContinuity},
           {"normal", pcl_simplex::ShapeConstraint::NormalContinuity},
           {"none", pcl_simplex::ShapeConstraint::NormalDiscontinuity}},
         [](Settings& s) -> pcl_simplex::ShapeConstraint& { return s.fit.dynamics.constraint; }),
  integer("-rigidity", "R", "rigidity (rings) of the first stage", [](Settings& s) -> int& { return s.fit.approach.rigidity; }),
  integer("-min_rigidity", "R", "rigidity of the last level", [](Settings& s) -> int& { return s.fit.levels.min_rigidity; }),
  real("-distance", "D", "final attraction distance, fraction of the bounding-box diagonal of the iso points",
       [](Settings& s) -> double& { return s.fit.levels.distance; }),
  real("-initial_distance", "D", "first-stage attraction distance, fraction of the diagonal",
       [](Settings& s) -> double& { return s.fit.approach.distance; }),
  real("-convergence", "C", "a run stops when the mean displacement < C x edge length",
       [](Settings& s) -> double& { return s.fit.dynamics.convergence; }),
  real("-attraction", "W", "weight of the data-to-mesh pull of the iso points, 0 = the image force only",
       [](Settings& s) -> double& { return s.fit.dynamics.data_attraction; }),
  real("-attraction_max_edge", "E", "the pull acts on levels whose mean edge is at most E x the point spacing, 0 = every level",
       [](Settings& s) -> double& { return s.fit.dynamics.attraction_max_edge; }),
  real("-gamma", "G", "metric-parameter adaptation gain, 0 = off", [](Settings& s) -> double& { return s.fit.adaptation.gamma; }),
  integer("-adapt_every", "P", "iterations between adaptations", [](Settings& s) -> int& { return s.fit.adaptation.every; }),
  real("-refine", "T", "refinement threshold, fraction of the initial mean face area, 0 = off",
       [](Settings& s) -> double& { return s.fit.refinement.threshold; }),
  integer("-refine_passes", "N", "largest number of refinement passes", [](Settings& s) -> int& { return s.fit.refinement.passes; }),
  real("-refine_noise", "F", "stop refining below the budget once the faces' RMS residual is within F x the iso points' noise, 0 = refine to the budget",
       [](Settings& s) -> double& { return s.fit.refinement.noise_stop; }),
  real("-coarsen", "F", "at the vertex budget, merge faces whose criteria sum below F x the refinement threshold, 0 = off",
       [](Settings& s) -> double& { return s.fit.coarsening.threshold; }),
  integer("-coarsen_cycles", "N", "coarsening cycles at the budget", [](Settings& s) -> int& { return s.fit.coarsening.cycles; }),
  integer("-untangle", "N", "passes of self-intersection removal after the fit, 0 = off",
          [](Settings& s) -> int& { return s.fit.cleanup.untangle_passes; }),
  real("-open_missing", "K", "leave out faces with no iso point within K x the point spacing (openings of the surface, as the orbits of a skull), 0 = closed",
       [](Settings& s) -> double& { return s.fit.cleanup.open_missing; }),
  real("-outliers", "F", "ignore iso points whose 8th neighbour is farther than F x the median, 0 = keep all",
       [](Settings& s) -> double& { return s.fit.data.outlier_factor; }),
  integer("-threads", "T", "OpenMP threads, 0 = all cores", [](Settings& s) -> int& { return s.fit.threads; }),
  flag("-polygons", "write the simplex faces as polygons instead of triangles", &Settings::polygons),
  flag("-quiet", "no progress", &Settings::quiet),
  flag("-h", "this help", &Settings::help),
};

void
printHelp(const char* name)
{
  const Settings d;
  print_error("Syntax is: %s input.{nhdr,nrrd,mhd,mha,vti} output.{ply,vtk,obj} -iso V [-edge] <options>\n", name);
  print_info("  Fits a 2-simplex mesh (Delingette 1994) to the iso-surface of a volume image, read with VTK;\n"
             "  the external force searches the image along every vertex's normal.\n");
  print_info("  where options are:\n");
  for (const Option& o : kOptions) {
    const std::string head = std::string(o.name) + (o.value[0] != '\0' ? std::string(" ") + o.value : "");
    if (std::string(o.name) == "-iso" || std::string(o.name) == "-h")
      print_info("    %-22s: %s\n", head.c_str(), o.meaning);
    else
      print_info("    %-22s: %s (default: %s)\n", head.c_str(), o.meaning, o.current(d).c_str());
  }
  print_info("  Exit codes: %d ok, %d bad arguments or unreadable input or output, %d the fit failed.\n", kExitOk,
             kExitBadInput, kExitFitFailed);
}

/** Fill settings and the positional arguments from argv; false with a message on a bad argument. */
bool
parse(int argc, char** argv, Settings& s, std::vector<std::string>& positional, std::string& error)
{
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help") {
      s.help = true;
      continue;
    }
    if (arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    const Option* option = nullptr;
    for (const Option& o : kOptions)
      if (arg == o.name)
        option = &o;
    if (option == nullptr) {
      error = "unknown option '" + arg + "' (use -h for the list)";
      return false;
    }
    std::string value;
    if (option->value[0] != '\0') {
      if (i + 1 >= argc) {
        error = "option " + arg + " needs a value";
        return false;
      }
      value = argv[++i];
    }
    std::string why;
    if (!option->set(s, value, why)) {
      error = "option " + arg + ": " + why;
      return false;
    }
    if (arg == "-iso")
      s.have_iso = true;
  }
  s.volume.mode = s.edge ? pcl_simplex::ImageForceMode::Edge : pcl_simplex::ImageForceMode::Iso;
  return true;
}

} // namespace

int
main(int argc, char** argv)
{
  Settings s;
  std::vector<std::string> positional;
  std::string error;
  const bool parsed = parse(argc, argv, s, positional, error);
  if (s.help) {
    printHelp(argv[0]);
    return kExitOk;
  }
  print_info("Fit a simplex mesh to a volume image. For more information, use: %s -h\n", argv[0]);
  if (!parsed) {
    print_error("%s\n", error.c_str());
    return kExitBadInput;
  }
  if (positional.size() != 2) {
    print_error("Expected one input and one output file, got %zu file arguments (see -h)\n", positional.size());
    return kExitBadInput;
  }
  if (!s.have_iso) {
    print_error("-iso V is required (the iso-value of the surface)\n");
    return kExitBadInput;
  }
  const std::string input = positional[0], output = positional[1];
  const std::string out_ext = pcl_simplex::tools::extension(output);
  if (out_ext != ".ply" && out_ext != ".vtk" && out_ext != ".obj") {
    print_error("Output must be .ply, .vtk or .obj, got '%s'\n", output.c_str());
    return kExitBadInput;
  }
  try {
    s.volume.validate();
    s.fit.validate();
  } catch (const std::exception& e) {
    print_error("Invalid parameter: %s\n", e.what());
    return kExitBadInput;
  }

  const auto t0 = std::chrono::steady_clock::now();
  pcl_simplex::VolumeImage image;
  try {
    image = pcl_simplex::volume::readVolume(input);
  } catch (const std::exception& e) {
    print_error("Cannot read the volume: %s\n", e.what());
    return kExitBadInput;
  }
  const auto& d = image.dims();
  print_info("  %s: %d x %d x %d voxels of %g x %g x %g, origin (%g, %g, %g)\n", input.c_str(), d[0], d[1], d[2],
             image.spacing().x, image.spacing().y, image.spacing().z, image.origin().x, image.origin().y,
             image.origin().z);

  pcl_simplex::ReconstructionInputs inputs;
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  bool drew = false;
  if (!s.quiet)
    inputs.progress = [&](const pcl_simplex::ProgressInfo& info) {
      const auto now = std::chrono::steady_clock::now();
      if (now - start > std::chrono::seconds(1) && now - last > std::chrono::milliseconds(500)) {
        last = now;
        drew = true;
        std::fprintf(stderr, "\r  [stage %d] iteration %5d  %zu vertices  mean distance %.4g   ", info.stage,
                     info.iteration, info.vertices, info.residual);
      }
      return true;
    };
  print_highlight("Fitting ");
  print_info("the %s at %g (up to %d vertices)\n", s.edge ? "edges near the iso-surface" : "iso-surface", s.volume.iso,
             s.fit.max_vertices > 0 ? s.fit.max_vertices : pcl_simplex::kBaseVertices);
  pcl_simplex::VolumeReconstructionResult r;
  const std::clock_t cpu_start = std::clock();
  try {
    r = pcl_simplex::reconstructFromVolume(image, s.volume, s.fit, inputs);
  } catch (const std::exception& e) {
    if (drew)
      std::fprintf(stderr, "\n");
    print_error("Fit failed: %s\n", e.what());
    return kExitFitFailed;
  }
  const double fit_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const double fit_cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  if (drew)
    std::fprintf(stderr, "\n");
  pcl::PolygonMesh mesh;
  pcl_simplex::toPolygonMesh(r.fit.mesh, s.polygons, mesh, {}, r.fit.facePoints());
  if (mesh.polygons.empty()) {
    print_error("The fit left no face (every face is away from the iso-surface)\n");
    return kExitFitFailed;
  }
  if (!pcl_simplex::tools::saveMeshAtomically(output, mesh))
    return kExitBadInput;
  print_highlight("Saved ");
  print_value("%s", output.c_str());
  print_info(": ");
  print_value("%zu", r.fit.mesh.numVertices());
  print_info(" simplex vertices, ");
  print_value("%zu", r.fit.mesh.numSurfaceFaces());
  print_info(" faces (%zu output vertices, %zu polygons)\n",
             static_cast<std::size_t>(mesh.cloud.width) * mesh.cloud.height, mesh.polygons.size());
  print_info("  %zu iso-surface points (%zu used), iterations %d over %d levels, %d refinement passes "
             "(%zu faces split, %zu vertices coarsened), vertex-to-target distance mean %g, max %g\n",
             r.iso_points, r.points, r.fit.iterations, r.fit.levels, r.fit.refinement_passes, r.fit.refined_faces,
             r.fit.coarsened_vertices, r.fit.mean_distance, r.fit.max_distance);
  if (s.edge)
    print_info("  edges of gradient magnitude >= %g\n", r.min_gradient);
  if (r.fit.untangled.initial_triangles > 0)
    print_info("  self-intersecting triangles: %zu, after %d untangle passes %zu\n", r.fit.untangled.initial_triangles,
               r.fit.untangled.passes, r.fit.untangled.final_triangles);
  if (r.fit.removed_outliers > 0)
    print_info("  %zu isolated iso points ignored (-outliers %g)\n", r.fit.removed_outliers, s.fit.data.outlier_factor);
  if (r.fit.end_contours > 0)
    print_info("  %zu holes opened (%zu faces): no iso point within %g x the point spacing %g (-open_missing 0), "
               "or across the cuts of the object by the image border\n",
               r.fit.end_contours, r.fit.opened_faces, s.fit.cleanup.open_missing, r.fit.point_spacing);
  if (r.cut_faces > 0)
    print_info("  %zu faces across the cuts of the object by the image border (-open_cuts 0 keeps them)\n",
               r.cut_faces);
  if (r.fragment_faces > 0)
    print_info("  %zu faces in pieces of fewer than %g of the faces (-min_piece 0 keeps them)\n",
               r.fragment_faces, s.volume.min_piece);
  const double total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  print_info("  fit %.0f ms (processor time of all threads %.0f ms), total %.0f ms\n", fit_ms, fit_cpu_ms, total_ms);
  return kExitOk;
}
