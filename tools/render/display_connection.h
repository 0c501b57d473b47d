/** \file display_connection.h
 *  \brief Internal to pcl_simplex_render: the X connection handed to VTK (no Xlib types here). */
#pragma once

#include <string>

namespace pcl_simplex::tools::render::detail {

/** \brief Open $DISPLAY and check for GLX; nullptr and a reason starting with "no X display" if
  *  that fails. Retries for about a second: an X server without -noreset (Xvfb under xvfb-run)
  *  resets when its last client disconnects and refuses connections meanwhile. */
void*
openDisplay(std::string* reason);

/** \brief Close a connection from openDisplay (nullptr is ignored). */
void
closeDisplay(void* display);

/** \brief Closes the connection when it goes out of scope: declare it before the render window
  *  that uses it, so that the window is destroyed first. */
class DisplayConnection
{
public:
  explicit DisplayConnection(std::string* reason) : display_(openDisplay(reason)) {}
  ~DisplayConnection() { closeDisplay(display_); }
  DisplayConnection(const DisplayConnection&) = delete;
  DisplayConnection& operator=(const DisplayConnection&) = delete;
  void* get() const { return display_; }

private:
  void* display_;
};

} // namespace pcl_simplex::tools::render::detail
