// The X display probe, alone in its translation unit: Xlib.h defines macros (Bool, Status, None,
// Success, ...) that clash with VTK, PCL and Eigen headers.
#include "display_connection.h"
#include "mesh_render.h"

#include <X11/Xlib.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

namespace pcl_simplex::tools::render {

namespace {
const char* const kHint = " (Debian's VTK 9.1 renders through GLX only; run under xvfb-run -a, "
                          "e.g. `xvfb-run -a pcl_simplex_render mesh.ply -o mesh.png`)";
} // namespace

namespace detail {

void*
openDisplay(std::string* reason)
{
  const char* name = std::getenv("DISPLAY");
  if (name == nullptr || *name == '\0') {
    if (reason)
      *reason = std::string("no X display: DISPLAY is not set") + kHint;
    return nullptr;
  }
  Display* display = nullptr;
  for (int attempt = 0; attempt < 10 && display == nullptr; ++attempt) {
    if (attempt > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    display = XOpenDisplay(nullptr);
  }
  if (display == nullptr) {
    if (reason)
      *reason = std::string("no X display: cannot open DISPLAY=") + name + kHint;
    return nullptr;
  }
  int opcode = 0, first_event = 0, first_error = 0;
  if (XQueryExtension(display, "GLX", &opcode, &first_event, &first_error) == 0) {
    XCloseDisplay(display);
    if (reason)
      *reason = std::string("no X display: DISPLAY=") + name + " has no GLX extension" + kHint;
    return nullptr;
  }
  if (reason)
    reason->clear();
  return display;
}

void
closeDisplay(void* display)
{
  if (display != nullptr)
    XCloseDisplay(static_cast<Display*>(display));
}

} // namespace detail

bool
displayAvailable(std::string* reason)
{
  void* display = detail::openDisplay(reason);
  detail::closeDisplay(display);
  return display != nullptr;
}

} // namespace pcl_simplex::tools::render
