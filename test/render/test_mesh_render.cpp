// pcl_simplex_render (library and tool): silhouette of a sphere against the camera model, panels
// side by side, empty meshes, atomic PNG writing, and the missing-display error (no abort).
// The drawing tests need an X display: ctest runs this binary under `xvfb-run -a` when it exists;
// otherwise they use $DISPLAY and are skipped when there is none.
#include "render/mesh_render.h"

#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace render = pcl_simplex::tools::render;

namespace {

#define REQUIRE_DISPLAY()                                                                          \
  do {                                                                                             \
    std::string why_;                                                                              \
    if (!render::displayAvailable(&why_))                                                          \
      GTEST_SKIP() << why_;                                                                        \
  } while (0)

pcl::PolygonMesh
makeMesh(const std::vector<std::array<double, 3>>& v, const std::vector<pcl::Indices>& faces)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& p : v)
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])));
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2(cloud, mesh.cloud);
  for (const auto& f : faces) {
    pcl::Vertices poly;
    poly.vertices = f;
    mesh.polygons.push_back(poly);
  }
  return mesh;
}

/** Icosahedron subdivided `levels` times, on the sphere of the given centre and radius. */
pcl::PolygonMesh
icosphere(int levels, double radius, const std::array<double, 3>& c)
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                          {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                          {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {
    {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
    {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  auto unit = [](std::array<double, 3> p) {
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{{p[0] / l, p[1] / l, p[2] / l}};
  };
  for (auto& p : v)
    p = unit(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      v.push_back(unit({{(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2}}));
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (const auto& tri : f) {
      const auto a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), d = midpoint(tri[2], tri[0]);
      g.push_back({{tri[0], a, d}});
      g.push_back({{tri[1], b, a}});
      g.push_back({{tri[2], d, b}});
      g.push_back({{a, b, d}});
    }
    f.swap(g);
  }
  for (auto& p : v)
    for (int k = 0; k < 3; ++k)
      p[k] = c[k] + radius * p[k];
  std::vector<pcl::Indices> faces;
  for (const auto& tri : f)
    faces.push_back({static_cast<pcl::index_t>(tri[0]), static_cast<pcl::index_t>(tri[1]),
                     static_cast<pcl::index_t>(tri[2])});
  return makeMesh(v, faces);
}

/** Axis-aligned cube made of quads (non-triangle polygons). */
pcl::PolygonMesh
quadCube(double half)
{
  std::vector<std::array<double, 3>> v;
  for (int i = 0; i < 8; ++i)
    v.push_back({{(i & 1) ? half : -half, (i & 2) ? half : -half, (i & 4) ? half : -half}});
  return makeMesh(v, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
}

pcl::PolygonMesh
tetrahedron()
{
  return makeMesh({{{1, 1, 1}}, {{1, -1, -1}}, {{-1, 1, -1}}, {{-1, -1, 1}}},
                  {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

bool
foreground(const render::Image& img, int x, int y)
{
  const unsigned char* p = &img.rgb[(static_cast<std::size_t>(y) * img.width + x) * 3];
  return std::abs(255 - p[0]) + std::abs(255 - p[1]) + std::abs(255 - p[2]) > 24;
}

/** Non-background pixels in the rectangle [x0, x1) x [y0, y1) (y from the top). */
long
countForeground(const render::Image& img, int x0, int x1, int y0, int y1)
{
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      n += foreground(img, x, y) ? 1 : 0;
  return n;
}

double
distance(const render::Vec3& a, const render::Vec3& b)
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

bool
pngSize(const std::string& path, int& w, int& h)
{
  if (!fs::exists(path))
    return false;
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  if (!reader->CanReadFile(path.c_str()))
    return false;
  reader->SetFileName(path.c_str());
  reader->Update();
  int dims[3] = {0, 0, 0};
  reader->GetOutput()->GetDimensions(dims);
  w = dims[0];
  h = dims[1];
  return true;
}

std::string
readAll(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RenderTest : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("pcl_simplex_render_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void
  TearDown() override
  {
    if (!HasFailure())
      fs::remove_all(dir_);
  }
  /** Files in the test folder whose name contains ".tmp-" (left-over temporaries). */
  std::vector<std::string>
  temporaries() const
  {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().find(".tmp-") != std::string::npos)
        out.push_back(e.path().string());
    return out;
  }
  fs::path dir_;
};

const std::array<double, 3> kCentre = {{1.0, -0.5, 3.0}};
constexpr double kRadius = 2.0;

render::Box
sphereBox()
{
  return {{kCentre[0] - kRadius, kCentre[0] + kRadius, kCentre[1] - kRadius, kCentre[1] + kRadius,
           kCentre[2] - kRadius, kCentre[2] + kRadius}};
}

} // namespace

// ---- Camera model (no display needed) ----------------------------------------------------------

TEST(RenderCamera, FramesTheBoundingSphere)
{
  render::RenderOptions o;
  const render::Box box = {{-1, 1, -2, 2, 0, 4}};
  const double r = 0.5 * std::sqrt(4.0 + 16.0 + 16.0) * o.margin;
  const render::Camera cam = render::frameCamera(box, o);
  EXPECT_NEAR(cam.focal_point[0], 0.0, 1e-12);
  EXPECT_NEAR(cam.focal_point[1], 0.0, 1e-12);
  EXPECT_NEAR(cam.focal_point[2], 2.0, 1e-12);
  const double d = distance(cam.position, cam.focal_point);
  EXPECT_NEAR(d, r / std::sin(0.5 * o.view_angle * M_PI / 180.0), 1e-9);
  EXPECT_LT(cam.near_clip, d - r);
  EXPECT_GT(cam.far_clip, d + r);
  // Up is orthogonal to the view direction and keeps its +y sense.
  const render::Vec3 dir = {{cam.position[0] - cam.focal_point[0], cam.position[1] - cam.focal_point[1],
                             cam.position[2] - cam.focal_point[2]}};
  EXPECT_NEAR(dir[0] * cam.up[0] + dir[1] * cam.up[1] + dir[2] * cam.up[2], 0.0, 1e-9);
  EXPECT_GT(cam.up[1], 0.5);
  // The view direction is the option's (0.6, 0.35, 1) normalised.
  EXPECT_NEAR(dir[0] / d, 0.6 / std::sqrt(0.36 + 0.1225 + 1.0), 1e-9);

  o.parallel = true;
  const render::Camera ortho = render::frameCamera(box, o);
  EXPECT_NEAR(ortho.parallel_scale, r, 1e-9);
  o.width = 400; // a tall panel: the width limits the scale
  EXPECT_NEAR(render::frameCamera(box, o).parallel_scale, r * 2.0, 1e-9);
}

TEST(RenderCamera, DegenerateInputsGiveAUsableCamera)
{
  render::RenderOptions o;
  o.view = {{0, 1, 0}}; // parallel to the default up
  const render::Camera cam = render::frameCamera({{1, 1, 2, 2, 3, 3}}, o); // a single point
  EXPECT_GT(distance(cam.position, cam.focal_point), 0.0);
  EXPECT_GT(cam.far_clip, cam.near_clip);
  EXPECT_GT(cam.near_clip, 0.0);
  EXPECT_NEAR(std::sqrt(cam.up[0] * cam.up[0] + cam.up[1] * cam.up[1] + cam.up[2] * cam.up[2]), 1.0, 1e-9);
  EXPECT_NEAR(cam.up[1], 0.0, 1e-9);
}

TEST(RenderCamera, MeshBoundsSkipInvalidPolygons)
{
  pcl::PolygonMesh mesh = tetrahedron();
  EXPECT_FALSE(render::meshBounds(pcl::PolygonMesh()).has_value());
  auto box = render::meshBounds(mesh);
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ((*box)[0], -1.0);
  EXPECT_EQ((*box)[5], 1.0);
  pcl::Vertices bad;
  bad.vertices = {0, 1, 99}; // out of range: ignored
  mesh.polygons = {bad};
  EXPECT_FALSE(render::meshBounds(mesh).has_value());
}

// ---- No display: an error, never VTK's abort ---------------------------------------------------

TEST(RenderNoDisplay, ReturnsAnErrorInsteadOfAborting)
{
  const std::string never =
    (fs::temp_directory_path() / ("pcl_simplex_render_never_" + std::to_string(::getpid()) + ".png")).string();
  for (const char* display : {"", ":4321"}) {
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    std::fflush(nullptr);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(fds[0]);
      if (*display == '\0')
        unsetenv("DISPLAY");
      else
        setenv("DISPLAY", display, 1);
      const pcl::PolygonMesh mesh = tetrahedron();
      render::Image image;
      const render::RenderResult r = render::renderPanels({{&mesh, "tetrahedron"}}, render::RenderOptions(), image);
      const render::RenderResult p =
        render::renderMeshToPng(mesh, "x", render::RenderOptions(), never);
      const std::string text = r.message + "\n" + p.message;
      ssize_t w = write(fds[1], text.data(), text.size());
      (void)w;
      close(fds[1]);
      _exit(r.ok || p.ok || !image.rgb.empty() ? 1 : 0);
    }
    close(fds[1]);
    std::string message;
    char buf[512];
    ssize_t n;
    while ((n = read(fds[0], buf, sizeof(buf))) > 0)
      message.append(buf, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "the child died from signal " << WTERMSIG(status) << " with DISPLAY='"
                                   << display << "'";
    EXPECT_EQ(WEXITSTATUS(status), 0) << message;
    EXPECT_EQ(message.rfind("no X display", 0), 0u) << message;
    EXPECT_NE(message.find("xvfb-run -a"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(never));
  }
}

// ---- Drawing (needs a display) -----------------------------------------------------------------

TEST_F(RenderTest, SphereSilhouetteOrthographic)
{
  REQUIRE_DISPLAY();
  const pcl::PolygonMesh sphere = icosphere(4, kRadius, kCentre);
  render::RenderOptions o;
  o.width = 400;
  o.height = 400;
  o.parallel = true;
  o.frame = sphereBox();
  render::Image img;
  const render::RenderResult r = render::renderPanels({{&sphere, ""}}, o, img);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 400);
  // Parallel scale = half the visible height in world units.
  const double radius_px = kRadius / r.camera.parallel_scale * 0.5 * o.height;
  const double expected = M_PI * radius_px * radius_px;
  const long got = countForeground(img, 0, img.width, 0, img.height);
  std::printf("silhouette: %ld pixels, expected %.0f (ratio %.4f)\n", got, expected, got / expected);
  EXPECT_NEAR(static_cast<double>(got) / expected, 1.0, 0.03) << got << " pixels, expected " << expected;
}

TEST_F(RenderTest, SphereSilhouettePerspective)
{
  REQUIRE_DISPLAY();
  const pcl::PolygonMesh sphere = icosphere(4, kRadius, kCentre);
  render::RenderOptions o;
  o.width = 500;
  o.height = 400; // wider than high: the height limits the framing
  o.frame = sphereBox();
  o.view = {{-0.3, 0.8, 0.5}};
  render::Image img;
  const render::RenderResult r = render::renderPanels({{&sphere, ""}}, o, img);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(img.width, 500);
  ASSERT_EQ(img.height, 400);
  // The sphere is centred on the view axis: its silhouette is a disc of angular radius
  // asin(R / d); the image plane's half height is tan(view angle / 2).
  const double d = distance(r.camera.position, {{kCentre[0], kCentre[1], kCentre[2]}});
  const double radius_px = std::tan(std::asin(kRadius / d)) /
                           std::tan(0.5 * r.camera.view_angle * M_PI / 180.0) * 0.5 * o.height;
  const double expected = M_PI * radius_px * radius_px;
  long got = 0;
  double sx = 0, sy = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (foreground(img, x, y)) {
        ++got;
        sx += x + 0.5;
        sy += y + 0.5;
      }
  std::printf("silhouette: %ld pixels, expected %.0f (ratio %.4f)\n", got, expected, got / expected);
  EXPECT_NEAR(static_cast<double>(got) / expected, 1.0, 0.03) << got << " pixels, expected " << expected;
  ASSERT_GT(got, 0);
  EXPECT_NEAR(sx / got, 0.5 * img.width, 1.5);
  EXPECT_NEAR(sy / got, 0.5 * img.height, 1.5);
}

TEST_F(RenderTest, ThreePanelsSideBySide)
{
  REQUIRE_DISPLAY();
  const pcl::PolygonMesh sphere = icosphere(3, 1.0, {{0, 0, 0}});
  const pcl::PolygonMesh cube = quadCube(0.8);
  const pcl::PolygonMesh tetra = tetrahedron();
  render::RenderOptions o;
  o.width = 300;
  o.height = 240;
  const std::string path = (dir_ / "three.png").string();
  const render::RenderResult r =
    render::renderPanelsToPng({{&sphere, "sphere"}, {&cube, "quad cube"}, {&tetra, "tetrahedron"}}, o, path);
  ASSERT_TRUE(r.ok) << r.message;
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(path, w, h));
  EXPECT_EQ(w, 3 * o.width);
  EXPECT_EQ(h, o.height);
  EXPECT_TRUE(temporaries().empty());

  render::Image img;
  ASSERT_TRUE(render::renderPanels({{&sphere, "sphere"}, {&cube, "quad cube"}, {&tetra, "tetrahedron"}}, o, img).ok);
  ASSERT_EQ(img.width, 3 * o.width);
  for (int i = 0; i < 3; ++i) {
    // Below the label: a drawn mesh covers a good part of the panel.
    const long n = countForeground(img, i * o.width, (i + 1) * o.width, o.height / 5, o.height);
    EXPECT_GT(n, o.width * o.height / 20) << "panel " << i;
    // The label is drawn at the top.
    EXPECT_GT(countForeground(img, i * o.width, (i + 1) * o.width, 0, o.height / 12), 20) << "label " << i;
  }
  // The same camera for every panel: the union box of the three meshes is framed.
  EXPECT_NEAR(r.frame[0], -1.0, 1e-6);
  EXPECT_NEAR(r.frame[1], 1.0, 1e-6);
}

TEST_F(RenderTest, EmptyMeshesGiveEmptyPanels)
{
  REQUIRE_DISPLAY();
  const pcl::PolygonMesh empty;
  pcl::PolygonMesh invalid = tetrahedron();
  for (auto& p : invalid.polygons)
    p.vertices[2] = 1000; // every polygon out of range
  render::RenderOptions o;
  o.width = 200;
  o.height = 160;
  render::Image img;
  const render::RenderResult r =
    render::renderPanels({{&empty, "empty"}, {nullptr, "none"}, {&invalid, "invalid"}}, o, img);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NE(r.message.find("4 invalid polygon"), std::string::npos) << r.message;
  ASSERT_EQ(img.width, 600);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(countForeground(img, i * o.width, (i + 1) * o.width, o.height / 4, o.height), 0) << i;
    EXPECT_GT(countForeground(img, i * o.width, (i + 1) * o.width, 0, o.height / 8), 10) << i;
  }
  // One empty mesh without a label, written as a PNG.
  const std::string path = (dir_ / "empty.png").string();
  const render::RenderResult e = render::renderMeshToPng(empty, "", o, path);
  ASSERT_TRUE(e.ok) << e.message;
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(path, w, h));
  EXPECT_EQ(w, 200);
}

TEST_F(RenderTest, PngWritingIsAtomic)
{
  render::Image img;
  img.width = 4;
  img.height = 3;
  img.rgb.assign(4 * 3 * 3, 200);
  const std::string path = (dir_ / "small.png").string();
  std::string error;
  ASSERT_TRUE(render::writePngAtomically(img, path, &error)) << error;
  { std::ofstream(path + ".old") << "x"; }
  ASSERT_TRUE(render::writePngAtomically(img, path, &error)) << error; // replaces
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(path, w, h));
  EXPECT_EQ(w, 4);
  EXPECT_EQ(h, 3);
  EXPECT_TRUE(temporaries().empty());
  EXPECT_FALSE(render::writePngAtomically(img, (dir_ / "no" / "such" / "dir.png").string(), &error));
  EXPECT_NE(error.find("cannot create"), std::string::npos) << error;
  render::Image bad = img;
  bad.rgb.pop_back();
  EXPECT_FALSE(render::writePngAtomically(bad, path, &error));
  EXPECT_TRUE(temporaries().empty());

  // Invalid sizes are refused before any window exists.
  const pcl::PolygonMesh t = tetrahedron();
  render::RenderOptions o;
  o.width = 4;
  EXPECT_FALSE(render::renderPanels({{&t, ""}}, o, img).ok);
  EXPECT_FALSE(render::renderPanels({}, render::RenderOptions(), img).ok);
}

// ---- The tool ----------------------------------------------------------------------------------

namespace {
int
runTool(const std::string& args, const std::string& log, const std::string& env = "")
{
  const std::string cmd = env + std::string(PCL_SIMPLEX_RENDER_TOOL) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void
writePly(const std::string& path, const pcl::PolygonMesh& mesh)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(mesh.cloud, cloud);
  std::ofstream o(path);
  o << "ply\nformat ascii 1.0\nelement vertex " << cloud.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << mesh.polygons.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : cloud)
    o << p.x << " " << p.y << " " << p.z << "\n";
  for (const auto& f : mesh.polygons) {
    o << f.vertices.size();
    for (const auto v : f.vertices)
      o << " " << v;
    o << "\n";
  }
}
} // namespace

TEST_F(RenderTest, ToolErrorsAndNoDisplay)
{
  const std::string log = (dir_ / "log.txt").string();
  const std::string mesh = (dir_ / "tetra.ply").string();
  writePly(mesh, tetrahedron());
  EXPECT_EQ(runTool("-h", log), 0);
  EXPECT_EQ(runTool("", log), 1);
  EXPECT_EQ(runTool(mesh, log), 1);                                        // no -o
  EXPECT_EQ(runTool(mesh + " -o " + (dir_ / "x.jpg").string(), log), 1);  // not .png
  EXPECT_EQ(runTool((dir_ / "missing.ply").string() + " -o " + (dir_ / "x.png").string(), log), 1);
  EXPECT_NE(readAll(log).find("Cannot open"), std::string::npos) << readAll(log);
  EXPECT_EQ(runTool(mesh + " -o " + (dir_ / "x.png").string() + " -size 800", log), 1);
  EXPECT_EQ(runTool(mesh + " -o " + (dir_ / "x.png").string() + " -view 0,0,0", log), 1);
  EXPECT_EQ(runTool(mesh + " " + mesh + " -o " + (dir_ / "x.png").string() + " -labels a", log), 1);
  EXPECT_EQ(runTool(mesh + " -o " + (dir_ / "x.png").string() + " -frobnicate", log), 1);
  EXPECT_EQ(runTool(mesh + " -o " + (dir_ / "x.png").string(), log, "env -u DISPLAY "), 2);
  EXPECT_NE(readAll(log).find("no X display"), std::string::npos) << readAll(log);
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  EXPECT_TRUE(temporaries().empty());
}

TEST_F(RenderTest, ToolWritesOneOrSeveralPanels)
{
  REQUIRE_DISPLAY();
  const std::string log = (dir_ / "log.txt").string();
  const std::string a = (dir_ / "tetra.ply").string(), b = (dir_ / "cube.ply").string();
  writePly(a, tetrahedron());
  writePly(b, quadCube(1.0));
  const std::string one = (dir_ / "one.png").string(), two = (dir_ / "two.png").string();
  ASSERT_EQ(runTool(a + " -o " + one + " -size 200,150", log), 0) << readAll(log);
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(one, w, h));
  EXPECT_EQ(w, 200);
  EXPECT_EQ(h, 150);
  ASSERT_EQ(runTool(a + " " + b + " -o " + two + " -size 200,150 -labels tetra,cube -view 1,1,1 -up 0,0,1 -ortho",
                    log),
            0)
    << readAll(log);
  ASSERT_TRUE(pngSize(two, w, h));
  EXPECT_EQ(w, 400);
  EXPECT_EQ(h, 150);
  EXPECT_TRUE(temporaries().empty());
}

