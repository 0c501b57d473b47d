/** \file mesh_render.h
 *  \brief Off-screen PNG pictures of pcl::PolygonMesh with VTK (tools layer, not the core).
 *
 * One mesh, or a row of labelled meshes side by side (one viewport per panel, the same camera for
 * every panel, so the panels are comparable). Debian's VTK 9.1 renders through GLX only, so an X
 * display is needed: without one every call returns an error ("no X display: ...") instead of
 * letting VTK abort the process. Run headless programs under `xvfb-run -a`.
 *
 * No VTK header is included here; errors are returned, no exception leaves these functions.
 */
#pragma once

#include <pcl/PolygonMesh.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pcl_simplex::tools::render {

using Vec3 = std::array<double, 3>;
/** \brief Axis-aligned box in VTK order: xmin, xmax, ymin, ymax, zmin, zmax. */
using Box = std::array<double, 6>;

/** \brief One panel: a mesh (nullptr or an empty mesh gives an empty panel) and its label. */
struct Panel
{
  const pcl::PolygonMesh* mesh = nullptr;
  std::string label; ///< drawn at the top of the panel; empty = no text
};

struct RenderOptions
{
  int width = 800;  ///< pixels per panel
  int height = 800; ///< pixels per panel
  /** Direction from the framed box's centre toward the camera: a 3/4 view from +z, y up (the
    * Stanford bunny's frame). */
  Vec3 view = {{0.6, 0.35, 1.0}};
  Vec3 up = {{0.0, 1.0, 0.0}};
  /** Box framed by the camera; default: the union of the meshes' bounding boxes. */
  std::optional<Box> frame;
  bool parallel = false;   ///< orthographic instead of perspective projection
  double view_angle = 30.; ///< vertical view angle in degrees (perspective)
  double margin = 1.05;    ///< the bounding sphere of the frame, grown by this factor, fills the panel
  Vec3 color = {{0.74, 0.74, 0.76}};
  Vec3 background = {{1.0, 1.0, 1.0}};
  int font_size = 0;        ///< label size in pixels; 0 = height / 28 (at least 12)
  bool antialias = true;    ///< multisampling when the OpenGL implementation offers it
  bool edges = false;       ///< draw the polygon edges (shows the vertex density)
};

/** \brief The camera shared by every panel (world coordinates). */
struct Camera
{
  Vec3 position = {{0, 0, 1}};
  Vec3 focal_point = {{0, 0, 0}};
  Vec3 up = {{0, 1, 0}};
  bool parallel = false;
  double view_angle = 30.0;    ///< degrees, vertical
  double parallel_scale = 1.0; ///< half the visible height (parallel projection)
  double near_clip = 0.1, far_clip = 10.0;
};

/** \brief RGB pixels, rows from top to bottom. */
struct Image
{
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
};

struct RenderResult
{
  bool ok = false;
  std::string message; ///< the error when !ok; otherwise notes (skipped invalid polygons), or ""
  Camera camera;       ///< camera used for every panel
  Box frame = {{0, 0, 0, 0, 0, 0}}; ///< box the camera framed
};

/** \brief True if an X display with GLX is reachable ($DISPLAY set, XOpenDisplay succeeds, GLX
  *  extension present); else false and a reason starting with "no X display". */
bool
displayAvailable(std::string* reason = nullptr);

/** \brief Bounding box of the finite vertices used by valid polygons; nullopt if there is none. */
std::optional<Box>
meshBounds(const pcl::PolygonMesh& mesh);

/** \brief Camera looking along -options.view at the centre of box, at a distance where the
  *  bounding sphere of box (radius half its diagonal times options.margin) fits the panel. */
Camera
frameCamera(const Box& box, const RenderOptions& options);

/** \brief Render the panels side by side into image (width = panels x options.width). */
RenderResult
renderPanels(const std::vector<Panel>& panels, const RenderOptions& options, Image& image);

/** \brief renderPanels, then write a PNG atomically (temporary file beside path, then rename). */
RenderResult
renderPanelsToPng(const std::vector<Panel>& panels, const RenderOptions& options, const std::string& path);

/** \brief One mesh, one picture. */
RenderResult
renderMeshToPng(const pcl::PolygonMesh& mesh, const std::string& label, const RenderOptions& options,
                const std::string& path);

/** \brief Encode image as PNG into path + ".tmp-XXXXXX.png", then rename it to path; the temporary
  *  file is removed on failure. */
bool
writePngAtomically(const Image& image, const std::string& path, std::string* error = nullptr);

} // namespace pcl_simplex::tools::render
