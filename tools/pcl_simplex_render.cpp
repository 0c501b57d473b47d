/** \file pcl_simplex_render.cpp
 *  \brief PNG picture of one or several meshes side by side (same camera for every panel),
 *         rendered off-screen with VTK; pcl_tools style. Needs an X display: `xvfb-run -a`.
 */
#include "io_tool_args.h"
#include "render/mesh_render.h"
#include "tool_io.h"

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

using namespace pcl::console;
namespace render = pcl_simplex::tools::render;

namespace {

constexpr int kExitError = 1;
constexpr int kExitNoDisplay = 2;

void
printHelp(const char* name)
{
  const render::RenderOptions d;
  print_error("Syntax is: %s mesh1.{ply,vtk,obj} [mesh2 ...] -o out.png <options>\n", name);
  print_info("  One mesh gives one picture; several are drawn side by side, one panel each, with the same\n"
             "  camera (framing the union of their bounding boxes), so the panels are comparable.\n");
  print_info("  where options are:\n");
  print_info("    -o out.png           : output picture (required; written atomically)\n");
  print_info("    -labels a,b,...      : one label per mesh (default: the file names)\n");
  print_info("    -no_labels           : no text (default: off)\n");
  print_info("    -size W,H            : pixels per panel (default: %d,%d)\n", d.width, d.height);
  print_info("    -view x,y,z          : direction from the meshes toward the camera (default: %g,%g,%g)\n",
             d.view[0], d.view[1], d.view[2]);
  print_info("    -up x,y,z            : camera up direction (default: %g,%g,%g)\n", d.up[0], d.up[1], d.up[2]);
  print_info("    -box x0,x1,y0,y1,z0,z1 : frame this box instead of the meshes' bounding boxes (default: off)\n");
  print_info("    -edges               : draw the polygon edges (default: off)\n");
  print_info("    -ortho               : orthographic projection (default: off, perspective, %g degrees)\n",
             d.view_angle);
  print_info("  Needs an X display with GLX (Debian's VTK renders through GLX only); headless, run it as\n"
             "  `xvfb-run -a %s ...`. Exit codes: 0 ok, %d bad arguments or unreadable mesh, %d no display.\n",
             name, kExitError, kExitNoDisplay);
}

/** Exactly n comma-separated finite numbers. */
bool
parseNumbers(const std::string& text, std::size_t n, std::vector<double>& out)
{
  out.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || errno != 0 || !std::isfinite(v))
      return false;
    out.push_back(v);
  }
  return out.size() == n && (text.empty() || text.back() != ',');
}

bool
stringOption(int argc, char** argv, const char* opt, std::string& value)
{
  return parse_argument(argc, argv, opt, value) >= 0;
}

std::string
baseName(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

} // namespace

int
main(int argc, char** argv)
{
  if (find_switch(argc, argv, "-h") || find_switch(argc, argv, "--help")) {
    printHelp(argv[0]);
    return 0;
  }
  print_info("Render meshes to a PNG picture. For more information, use: %s -h\n", argv[0]);
  std::vector<std::string> files;
  std::string error;
  if (!pcl_simplex::tools::splitArguments(argc, argv, {"-h", "--help", "-no_labels", "-ortho", "-edges"},
                                          {"-o", "-labels", "-size", "-view", "-up", "-box"}, files, error)) {
    print_error("%s\n", error.c_str());
    return kExitError;
  }
  if (files.empty()) {
    print_error("No mesh given (see -h)\n");
    return kExitError;
  }
  std::string out;
  if (!stringOption(argc, argv, "-o", out) || out.empty()) {
    print_error("Missing the output picture: -o out.png (see -h)\n");
    return kExitError;
  }
  if (pcl_simplex::tools::extension(out) != ".png") {
    print_error("The output %s must end in .png\n", out.c_str());
    return kExitError;
  }

  render::RenderOptions options;
  std::string text;
  std::vector<double> v;
  if (stringOption(argc, argv, "-size", text)) {
    if (!parseNumbers(text, 2, v) || v[0] < 16 || v[1] < 16 || v[0] > 16384 || v[1] > 16384 ||
        v[0] != static_cast<int>(v[0]) || v[1] != static_cast<int>(v[1])) {
      print_error("Invalid -size '%s', expected W,H (integers, 16 to 16384)\n", text.c_str());
      return kExitError;
    }
    options.width = static_cast<int>(v[0]);
    options.height = static_cast<int>(v[1]);
  }
  const struct
  {
    const char* name;
    render::Vec3* target;
  } vectors[] = {{"-view", &options.view}, {"-up", &options.up}};
  for (const auto& opt : vectors) {
    if (!stringOption(argc, argv, opt.name, text))
      continue;
    if (!parseNumbers(text, 3, v) || (v[0] == 0 && v[1] == 0 && v[2] == 0)) {
      print_error("Invalid %s '%s', expected x,y,z (not all zero)\n", opt.name, text.c_str());
      return kExitError;
    }
    *opt.target = {{v[0], v[1], v[2]}};
  }
  if (stringOption(argc, argv, "-box", text)) {
    if (!parseNumbers(text, 6, v) || v[0] > v[1] || v[2] > v[3] || v[4] > v[5]) {
      print_error("Invalid -box '%s', expected xmin,xmax,ymin,ymax,zmin,zmax\n", text.c_str());
      return kExitError;
    }
    options.frame = render::Box{{v[0], v[1], v[2], v[3], v[4], v[5]}};
  }
  options.parallel = find_switch(argc, argv, "-ortho");
  options.edges = find_switch(argc, argv, "-edges");

  std::vector<std::string> labels;
  for (const auto& f : files)
    labels.push_back(baseName(f));
  if (find_switch(argc, argv, "-no_labels"))
    labels.assign(files.size(), "");
  else if (stringOption(argc, argv, "-labels", text)) {
    labels.clear();
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ','))
      labels.push_back(item);
    if (!text.empty() && text.back() == ',')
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
  const render::RenderResult result = render::renderPanelsToPng(panels, options, out);
  if (!result.ok) {
    print_error("Cannot render %s: %s\n", out.c_str(), result.message.c_str());
    return result.message.rfind("no X display", 0) == 0 ? kExitNoDisplay : kExitError;
  }
  if (!result.message.empty())
    print_warn("Note: %s\n", result.message.c_str());
  print_info("Wrote ");
  print_value("%s", out.c_str());
  print_info(" (%dx%d)\n", options.width * static_cast<int>(panels.size()), options.height);
  return 0;
}
