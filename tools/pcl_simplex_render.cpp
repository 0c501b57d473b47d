/** \file pcl_simplex_render.cpp
 *  \brief PNG picture of one or several meshes side by side (same camera for every panel),
 *         rendered off-screen with VTK; pcl_tools style. Needs an X display: `xvfb-run -a`.
 */
#include "render/mesh_render.h"
#include "tool_io.h"
#include "tool_paths.h"

#include <pcl/console/print.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

using namespace pcl::console;
using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;
namespace render = pcl_simplex::tools::render;

namespace {

constexpr int kExitError = 1;
constexpr int kExitNoDisplay = 2;

/** Everything the command line sets. */
struct Settings
{
  std::string out;
  std::string labels;
  bool no_labels = false;
  std::vector<int> size;
  std::vector<double> view, up, box;
  bool edges = false;
  bool ortho = false;
};

/** The one place where the options are bound to their fields: help, parsing and ranges. */
OptionTable
makeOptions(Settings& s, const render::RenderOptions& d, const std::string& program)
{
  s.size = {d.width, d.height};
  s.view = {d.view[0], d.view[1], d.view[2]};
  s.up = {d.up[0], d.up[1], d.up[2]};
  OptionTable t("mesh1.{ply,vtk,obj} [mesh2 ...] -o out.png",
                "One mesh gives one picture; several are drawn side by side, one panel each, with the same\n"
                "  camera (framing the union of their bounding boxes), so the panels are comparable.");
  t.text("-o", s.out, "out.png", "output picture (required; written atomically)")
    .text("-labels", s.labels, "a,b,...", "one label per mesh")
    .defaultText("the file names")
    .flag("-no_labels", s.no_labels, "no text")
    .integers("-size", s.size, 2, Range::closed(16, 16384), "W,H", "pixels per panel")
    .reals("-view", s.view, 3, Range(), "x,y,z", "direction from the meshes toward the camera, not all zero")
    .reals("-up", s.up, 3, Range(), "x,y,z", "camera up direction, not all zero")
    .reals("-box", s.box, 6, Range(), "x0,x1,y0,y1,z0,z1",
           "frame this box instead of the meshes' bounding boxes (x0 <= x1, ...)")
    .defaultText("off")
    .flag("-edges", s.edges, "draw the polygon edges")
    .flag("-ortho", s.ortho, "orthographic projection (else perspective, " + std::to_string(int(d.view_angle)) +
                               " degrees)")
    .positionals(1, static_cast<std::size_t>(-1))
    .note("Needs an X display with GLX (Debian's VTK renders through GLX only); headless, run it as\n"
          "  `xvfb-run -a " + program + " ...`. Exit codes: 0 ok, " + std::to_string(kExitError) +
          " bad arguments, unreadable mesh or\n  unwritable output, " + std::to_string(kExitNoDisplay) +
          " no display.");
  return t;
}

std::string
baseName(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool
allZero(const std::vector<double>& v)
{
  return std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
}

} // namespace

int
main(int argc, char** argv)
{
  render::RenderOptions options;
  Settings s;
  OptionTable table = makeOptions(s, options, argv[0]);
  std::vector<std::string> files;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, files); code >= 0)
    return code; // 0 after -h, kExitError on bad arguments
  print_info("Render meshes to a PNG picture. For more information, use: %s -h\n", argv[0]);
  if (s.out.empty()) {
    print_error("Missing the output picture: -o out.png (see -h)\n");
    return kExitError;
  }
  if (pcl_simplex::tools::extension(s.out) != ".png") {
    print_error("The output %s must end in .png\n", s.out.c_str());
    return kExitError;
  }
  std::string error;
  if (!pcl_simplex::tools::checkOutputFile(s.out, files, error)) {
    print_error("%s\n", error.c_str());
    return kExitError;
  }
  if (allZero(s.view) || allZero(s.up)) {
    print_error("Invalid %s: the direction is (0, 0, 0)\n", allZero(s.view) ? "-view" : "-up");
    return kExitError;
  }
  if (!s.box.empty() && (s.box[0] > s.box[1] || s.box[2] > s.box[3] || s.box[4] > s.box[5])) {
    print_error("Invalid -box: expected xmin <= xmax, ymin <= ymax, zmin <= zmax\n");
    return kExitError;
  }
  options.width = s.size[0];
  options.height = s.size[1];
  options.view = {{s.view[0], s.view[1], s.view[2]}};
  options.up = {{s.up[0], s.up[1], s.up[2]}};
  if (!s.box.empty())
    options.frame = render::Box{{s.box[0], s.box[1], s.box[2], s.box[3], s.box[4], s.box[5]}};
  options.parallel = s.ortho;
  options.edges = s.edges;

  std::vector<std::string> labels;
  for (const auto& f : files)
    labels.push_back(baseName(f));
  if (s.no_labels)
    labels.assign(files.size(), "");
  else if (table.given("-labels")) {
    labels.clear();
    std::stringstream ss(s.labels);
    std::string item;
    while (std::getline(ss, item, ','))
      labels.push_back(item);
    if (s.labels.back() == ',')
      labels.push_back("");
    if (labels.size() != files.size()) {
      print_error("-labels gives %zu label(s) for %zu mesh(es)\n", labels.size(), files.size());
      return kExitError;
    }
  }

  std::vector<pcl::PolygonMesh> meshes(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    print_highlight("Loading ");
    print_value("%s\n", files[i].c_str());
    if (!pcl_simplex::tools::loadMesh(files[i], meshes[i]))
      return kExitError;
  }
  std::vector<render::Panel> panels;
  for (std::size_t i = 0; i < files.size(); ++i)
    panels.push_back(render::Panel{&meshes[i], labels[i]});

  print_highlight("Rendering ");
  print_value("%zu", panels.size());
  print_info(" panel(s) of %dx%d\n", options.width, options.height);
  const render::RenderResult result = render::renderPanelsToPng(panels, options, s.out);
  if (!result.ok) {
    print_error("Cannot render %s: %s\n", s.out.c_str(), result.message.c_str());
    return result.message.rfind("no X display", 0) == 0 ? kExitNoDisplay : kExitError;
  }
  if (!result.message.empty())
    print_warn("Note: %s\n", result.message.c_str());
  print_info("Wrote ");
  print_value("%s", s.out.c_str());
  print_info(" (%dx%d)\n", options.width * static_cast<int>(panels.size()), options.height);
  return 0;
}
