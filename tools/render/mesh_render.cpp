#include "mesh_render.h"
#include "display_connection.h"
#include "interrupt.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/conversions.h>
#include <pcl/surface/vtk_smoothing/vtk_utils.h>
#include <pcl_simplex/eval/mesh_loading.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkImageData.h>
#include <vtkLight.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace pcl_simplex::tools::render {

namespace {

constexpr int kMinPanelSize = 16;
constexpr int kMaxWindowSize = 16384; // a common GL_MAX_RENDERBUFFER_SIZE (Mesa llvmpipe)

bool
finite(const pcl_simplex::Vec3& p)
{
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

/** The drawable part of a mesh: finite float vertices used by polygons of >= 3 valid, finite,
 * in-range indices, re-indexed. */
struct CleanMesh
{
  pcl::PolygonMesh mesh;
  std::size_t skipped_polygons = 0;
};

CleanMesh
clean(const pcl::PolygonMesh& in)
{
  CleanMesh out;
  std::vector<pcl_simplex::Vec3> points;
  if (!eval::pointsFromCloud(in.cloud, points)) {
    out.skipped_polygons = in.polygons.size();
    return out;
  }
  std::vector<std::int64_t> map(points.size(), -1);
  pcl::PointCloud<pcl::PointXYZ> kept;
  for (const auto& poly : in.polygons) {
    bool valid = poly.vertices.size() >= 3;
    for (const auto v : poly.vertices)
      valid = valid && v >= 0 && static_cast<std::size_t>(v) < points.size() && finite(points[v]);
    if (!valid) {
      ++out.skipped_polygons;
      continue;
    }
    pcl::Vertices q;
    q.vertices.reserve(poly.vertices.size());
    for (const auto v : poly.vertices) {
      if (map[v] < 0) {
        map[v] = static_cast<std::int64_t>(kept.size());
        kept.push_back(pcl::PointXYZ(static_cast<float>(points[v][0]), static_cast<float>(points[v][1]),
                                     static_cast<float>(points[v][2])));
      }
      q.vertices.push_back(static_cast<pcl::index_t>(map[v]));
    }
    out.mesh.polygons.push_back(std::move(q));
  }
  pcl::toPCLPointCloud2(kept, out.mesh.cloud);
  return out;
}

Vec3
sub(const Vec3& a, const Vec3& b)
{
  return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
}

double
dot(const Vec3& a, const Vec3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

Vec3
cross(const Vec3& a, const Vec3& b)
{
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

bool
normalize(Vec3& v)
{
  const double n = std::sqrt(dot(v, v));
  if (!(n > 1e-300) || !std::isfinite(n))
    return false;
  for (double& c : v)
    c /= n;
  return true;
}

void
merge(std::optional<Box>& into, const Box& b)
{
  if (!into) {
    into = b;
    return;
  }
  for (int k = 0; k < 3; ++k) {
    (*into)[2 * k] = std::min((*into)[2 * k], b[2 * k]);
    (*into)[2 * k + 1] = std::max((*into)[2 * k + 1], b[2 * k + 1]);
  }
}

vtkSmartPointer<vtkRenderer>
makeRenderer(const RenderOptions& o, const Camera& cam, const pcl::PolygonMesh* mesh, const std::string& label,
             int index, int count)
{
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetViewport(static_cast<double>(index) / count, 0.0, static_cast<double>(index + 1) / count, 1.0);
  renderer->SetBackground(o.background[0], o.background[1], o.background[2]);
  renderer->AutomaticLightCreationOff();
  renderer->TwoSidedLightingOn();
  auto head = vtkSmartPointer<vtkLight>::New();
  head->SetLightTypeToHeadlight();
  head->SetIntensity(0.7);
  renderer->AddLight(head);
  auto key = vtkSmartPointer<vtkLight>::New(); // from the upper left of the viewer
  key->SetLightTypeToCameraLight();
  key->SetPosition(-1.0, 1.0, 1.0);
  key->SetFocalPoint(0.0, 0.0, 0.0);
  key->SetIntensity(0.35);
  renderer->AddLight(key);

  vtkCamera* c = renderer->GetActiveCamera();
  c->SetPosition(cam.position.data());
  c->SetFocalPoint(cam.focal_point.data());
  c->SetViewUp(cam.up.data());
  c->SetParallelProjection(cam.parallel ? 1 : 0);
  c->SetViewAngle(cam.view_angle);
  c->SetParallelScale(cam.parallel_scale);
  c->SetClippingRange(cam.near_clip, cam.far_clip);

  if (mesh != nullptr && !mesh->polygons.empty()) {
    vtkSmartPointer<vtkPolyData> poly;
    pcl::VTKUtils::mesh2vtk(*mesh, poly);
    auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
    bool has_non_triangles = false;
    for (const auto& p : mesh->polygons)
      has_non_triangles = has_non_triangles || p.vertices.size() > 3;
    if (has_non_triangles) { // ear-clipping, not the mapper's fan, for non-convex polygons
      auto triangles = vtkSmartPointer<vtkTriangleFilter>::New();
      triangles->SetInputData(poly);
      normals->SetInputConnection(triangles->GetOutputPort());
    }
    else
      normals->SetInputData(poly);
    normals->ComputePointNormalsOn();
    normals->ComputeCellNormalsOff();
    normals->SplittingOff();
    normals->ConsistencyOn();
    normals->AutoOrientNormalsOff();
    normals->NonManifoldTraversalOn();
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(normals->GetOutputPort());
    mapper->ScalarVisibilityOff();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    vtkProperty* p = actor->GetProperty();
    p->SetColor(o.color[0], o.color[1], o.color[2]);
    p->SetAmbient(0.15);
    p->SetDiffuse(0.75);
    p->SetSpecular(0.1);
    p->SetSpecularPower(20.0);
    p->SetInterpolationToPhong();
    if (o.edges) {
      p->EdgeVisibilityOn();
      p->SetEdgeColor(0.25, 0.25, 0.3);
    }
    renderer->AddActor(actor);
  }

  if (!label.empty()) {
    auto text = vtkSmartPointer<vtkTextActor>::New();
    text->SetInput(label.c_str());
    vtkTextProperty* tp = text->GetTextProperty();
    tp->SetFontSize(o.font_size > 0 ? o.font_size : std::max(12, o.height / 28));
    tp->SetColor(0.1, 0.1, 0.1);
    tp->SetJustificationToCentered();
    tp->SetVerticalJustificationToTop();
    tp->SetFontFamilyToArial();
    text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text->SetPosition(0.5, 0.98);
    renderer->AddActor2D(text);
  }
  return renderer;
}

} // namespace

std::optional<Box>
meshBounds(const pcl::PolygonMesh& mesh)
{
  std::vector<pcl_simplex::Vec3> points;
  if (!eval::pointsFromCloud(mesh.cloud, points))
    return std::nullopt;
  std::optional<Box> box;
  for (const auto& poly : mesh.polygons) {
    bool valid = poly.vertices.size() >= 3;
    for (const auto v : poly.vertices)
      valid = valid && v >= 0 && static_cast<std::size_t>(v) < points.size() && finite(points[v]);
    if (!valid)
      continue;
    for (const auto v : poly.vertices) {
      const pcl_simplex::Vec3& p = points[v];
      merge(box, Box{{p[0], p[0], p[1], p[1], p[2], p[2]}});
    }
  }
  return box;
}

Camera
frameCamera(const Box& box, const RenderOptions& o)
{
  Camera cam;
  const Vec3 lo = {{box[0], box[2], box[4]}}, hi = {{box[1], box[3], box[5]}};
  const Vec3 centre = {{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])}};
  const Vec3 diagonal = sub(hi, lo);
  double radius = 0.5 * std::sqrt(dot(diagonal, diagonal)) * std::max(o.margin, 1e-3);
  if (!(radius > 0.0) || !std::isfinite(radius))
    radius = std::max(1.0, std::sqrt(dot(centre, centre))) * 1e-3;
  Vec3 view = o.view;
  if (!normalize(view))
    view = {{0.0, 0.0, 1.0}};
  Vec3 up = o.up;
  if (!normalize(up))
    up = {{0.0, 1.0, 0.0}};
  // Orthogonalise up against the view direction; pick another axis if they are parallel.
  Vec3 side = cross(up, view);
  if (!normalize(side)) {
    up = std::abs(view[1]) < 0.9 ? Vec3{{0.0, 1.0, 0.0}} : Vec3{{0.0, 0.0, 1.0}};
    side = cross(up, view);
    normalize(side);
  }
  up = cross(view, side);
  normalize(up);

  const double aspect = static_cast<double>(std::max(1, o.width)) / std::max(1, o.height);
  cam.parallel = o.parallel;
  cam.view_angle = std::clamp(o.view_angle, 1.0, 170.0);
  cam.focal_point = centre;
  cam.up = up;
  double distance = 0.0;
  if (o.parallel) {
    cam.parallel_scale = aspect < 1.0 ? radius / aspect : radius;
    distance = 3.0 * radius;
  }
  else {
    const double half_v = 0.5 * cam.view_angle * M_PI / 180.0;
    const double half_h = std::atan(std::tan(half_v) * aspect);
    distance = radius / std::sin(std::min(half_v, half_h));
    cam.parallel_scale = radius;
  }
  for (int k = 0; k < 3; ++k)
    cam.position[k] = centre[k] + distance * view[k];
  cam.near_clip = std::max(distance - 1.01 * radius, 1e-4 * distance);
  cam.far_clip = distance + 1.01 * radius;
  return cam;
}

RenderResult
renderPanels(const std::vector<Panel>& panels, const RenderOptions& o, Image& image)
{
  RenderResult result;
  image = Image();
  try {
    if (panels.empty()) {
      result.message = "nothing to render (no panel)";
      return result;
    }
    const int count = static_cast<int>(panels.size());
    if (o.width < kMinPanelSize || o.height < kMinPanelSize || o.height > kMaxWindowSize ||
        o.width > kMaxWindowSize / count) {
      result.message = "invalid picture size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                       " per panel for " + std::to_string(count) + " panel(s) (each side at least " +
                       std::to_string(kMinPanelSize) + ", the whole picture at most " +
                       std::to_string(kMaxWindowSize) + " pixels wide and high)";
      return result;
    }
    // The check has to come before any render window exists: VTK aborts without a display. The
    // window then uses this connection (declared first, so closed after the window is gone).
    std::string why;
    const detail::DisplayConnection display(&why);
    if (display.get() == nullptr) {
      result.message = why;
      return result;
    }

    std::vector<CleanMesh> meshes(panels.size());
    std::optional<Box> frame = o.frame;
    std::size_t skipped = 0;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      if (panels[i].mesh == nullptr)
        continue;
      meshes[i] = clean(*panels[i].mesh);
      skipped += meshes[i].skipped_polygons;
      if (!o.frame)
        if (const auto b = meshBounds(meshes[i].mesh))
          merge(frame, *b);
    }
    if (!frame)
      frame = Box{{-1.0, 1.0, -1.0, 1.0, -1.0, 1.0}};
    result.frame = *frame;
    result.camera = frameCamera(*frame, o);

    auto window = vtkSmartPointer<vtkRenderWindow>::New();
    window->SetDisplayId(display.get());
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(o.antialias ? 8 : 0);
    window->SetSize(count * o.width, o.height);
    for (int i = 0; i < count; ++i) {
      const pcl::PolygonMesh* mesh = panels[i].mesh != nullptr ? &meshes[i].mesh : nullptr;
      window->AddRenderer(makeRenderer(o, result.camera, mesh, panels[i].label, i, count));
    }
    window->Render();

    auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkImageData* data = grab->GetOutput();
    int dims[3] = {0, 0, 0};
    if (data != nullptr)
      data->GetDimensions(dims);
    vtkDataArray* scalars = data != nullptr ? data->GetPointData()->GetScalars() : nullptr;
    auto* bytes = vtkUnsignedCharArray::SafeDownCast(scalars);
    if (bytes == nullptr || bytes->GetNumberOfComponents() != 3 || dims[0] != count * o.width ||
        dims[1] != o.height) {
      result.message = "the render window returned no image of the expected size (OpenGL failure?)";
      return result;
    }
    image.width = dims[0];
    image.height = dims[1];
    image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
    const unsigned char* src = bytes->GetPointer(0);
    const std::size_t row = static_cast<std::size_t>(image.width) * 3;
    for (int y = 0; y < image.height; ++y) // VTK's first row is the bottom one
      std::memcpy(&image.rgb[static_cast<std::size_t>(y) * row],
                  src + static_cast<std::size_t>(image.height - 1 - y) * row, row);
    result.ok = true;
    if (skipped > 0)
      result.message = std::to_string(skipped) + " invalid polygon(s) skipped";
  } catch (const std::exception& e) {
    image = Image();
    result.ok = false;
    result.message = std::string("rendering failed: ") + e.what();
  } catch (...) {
    image = Image();
    result.ok = false;
    result.message = "rendering failed: unknown exception";
  }
  return result;
}

bool
writePngAtomically(const Image& image, const std::string& path, std::string* error)
{
  auto fail = [&](const std::string& text) {
    if (error)
      *error = text;
    return false;
  };
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    return fail("no image to write");
  std::string tmp = path + ".tmp-XXXXXX.png";
  try {
    auto data = vtkSmartPointer<vtkImageData>::New();
    data->SetDimensions(image.width, image.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* dst = static_cast<unsigned char*>(data->GetScalarPointer());
    const std::size_t row = static_cast<std::size_t>(image.width) * 3;
    for (int y = 0; y < image.height; ++y)
      std::memcpy(dst + static_cast<std::size_t>(image.height - 1 - y) * row,
                  &image.rgb[static_cast<std::size_t>(y) * row], row);
    auto writer = vtkSmartPointer<vtkPNGWriter>::New();
    writer->SetInputData(data);
    writer->WriteToMemoryOn();
    writer->Write();
    vtkUnsignedCharArray* png = writer->GetResult();
    if (png == nullptr || png->GetNumberOfValues() <= 0)
      return fail("PNG encoding failed");

    std::vector<char> name(tmp.begin(), tmp.end());
    name.push_back('\0');
    const int fd = ::mkstemps(name.data(), 4);
    if (fd < 0)
      return fail("cannot create " + tmp + ": " + std::strerror(errno));
    tmp = name.data();
    const interrupt::RegisteredFile registered(tmp); // removed if the process is interrupted
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask); // mkstemps creates 0600
    const unsigned char* p = png->GetPointer(0);
    std::size_t left = static_cast<std::size_t>(png->GetNumberOfValues());
    bool ok = true;
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0 && errno == EINTR)
        continue;
      if (n <= 0) {
        ok = false;
        break;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    const std::string write_error = ok ? "" : std::strerror(errno);
    if (::close(fd) != 0)
      ok = false;
    if (!ok) {
      std::remove(tmp.c_str());
      return fail("cannot write " + tmp + (write_error.empty() ? "" : ": " + write_error));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      std::remove(tmp.c_str());
      return fail("cannot move the picture into place at " + path + ": " + why);
    }
  } catch (const std::exception& e) {
    if (tmp.find("XXXXXX") == std::string::npos)
      std::remove(tmp.c_str());
    return fail(std::string("PNG writing failed: ") + e.what());
  } catch (...) {
    if (tmp.find("XXXXXX") == std::string::npos)
      std::remove(tmp.c_str());
    return fail("PNG writing failed: unknown exception");
  }
  if (error)
    error->clear();
  return true;
}

RenderResult
renderPanelsToPng(const std::vector<Panel>& panels, const RenderOptions& options, const std::string& path)
{
  Image image;
  RenderResult result = renderPanels(panels, options, image);
  if (!result.ok)
    return result;
  std::string error;
  if (!writePngAtomically(image, path, &error)) {
    result.ok = false;
    result.message = error;
  }
  return result;
}

RenderResult
renderMeshToPng(const pcl::PolygonMesh& mesh, const std::string& label, const RenderOptions& options,
                const std::string& path)
{
  return renderPanelsToPng({Panel{&mesh, label}}, options, path);
}

} // namespace pcl_simplex::tools::render
