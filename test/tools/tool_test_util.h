/** \file tool_test_util.h
 *  \brief Helpers of the tests that run the built tools as a user would: a fresh folder per test,
 *         running a tool with its output captured, and small inputs written in code (a sphere of
 *         points as PCD/PLY, in float or double; an icosphere as PLY/OBJ). No PCL. */
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace pcl_simplex {
namespace test {

namespace fs = std::filesystem;

using Point = std::array<double, 3>;

inline std::string
quote(const std::string& s)
{
  std::string out = "'";
  for (const char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::string
readAll(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/** \brief The tool to run: built (a path compiled in), or the file of that name in the folder
 *  $PCL_SIMPLEX_TEST_TOOL_DIR when it is set (to run the tests against other builds of the tools,
 *  e.g. to see a regression test fail on the code before its fix). */
inline std::string
toolPath(const std::string& built)
{
  const char* dir = std::getenv("PCL_SIMPLEX_TEST_TOOL_DIR");
  return dir && *dir ? (fs::path(dir) / fs::path(built).filename()).string() : built;
}

/** \brief Exit status of a tool run and everything it printed. */
struct ToolRun
{
  int code = -1; ///< exit code, or 128 + signal when it died from a signal (a crash is 139)
  std::string log;
};

/** \brief Runs tool with args (already quoted where needed) through the shell, in cwd if given. */
inline ToolRun
runTool(const std::string& tool, const std::string& args, const std::string& cwd = "")
{
  static int counter = 0;
  const std::string log =
    (fs::temp_directory_path() / ("pcl_simplex_tool_log_" + std::to_string(::getpid()) + "_" +
                                  std::to_string(counter++)))
      .string();
  const std::string command = (cwd.empty() ? "" : "cd " + quote(cwd) + " && ") + quote(toolPath(tool)) + " " + args +
                              " > " + quote(log) + " 2>&1";
  const int status = std::system(command.c_str());
  ToolRun r;
  r.log = readAll(log);
  fs::remove(log);
  // The shell reports a child killed by a signal as 128 + signal.
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  return r;
}

/** \brief A fresh folder per test, removed afterwards unless the test failed. */
class ToolDir : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("pcl_simplex_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void
  TearDown() override
  {
    if (!HasFailure())
      fs::remove_all(dir_);
  }
  std::string
  path(const std::string& name) const
  {
    return (dir_ / name).string();
  }
  /** Names in the folder other than expected (left-overs: temporary files, partial outputs). */
  std::vector<std::string>
  leftovers(const std::vector<std::string>& expected) const
  {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string name = fs::relative(e.path(), dir_).string();
      if (std::find(expected.begin(), expected.end(), name) == expected.end())
        out.push_back(name);
    }
    return out;
  }
  fs::path dir_;
};

/** \brief n Fibonacci points on a sphere. */
inline std::vector<Point>
spherePoints(int n, const Point& center = {0, 0, 0}, double radius = 1.0)
{
  std::vector<Point> p;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - y * y);
    p.push_back({center[0] + radius * r * std::cos(golden * i), center[1] + radius * y,
                 center[2] + radius * r * std::sin(golden * i)});
  }
  return p;
}

/** \brief ASCII PCD of points, x y z as float (SIZE 4) or double (SIZE 8). */
inline void
writePcd(const std::string& path, const std::vector<Point>& points, bool doubles = false)
{
  std::ofstream f(path);
  const char* size = doubles ? "8" : "4";
  f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE " << size << " " << size << " " << size
    << "\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << points.size() << "\nDATA ascii\n";
  f.precision(doubles ? 17 : 9);
  for (const Point& p : points)
    f << p[0] << " " << p[1] << " " << p[2] << "\n";
}

/** \brief ASCII PLY holding only the vertices (a point cloud). */
inline void
writePlyCloud(const std::string& path, const std::vector<Point>& points)
{
  std::ofstream f(path);
  f << "ply\nformat ascii 1.0\nelement vertex " << points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const Point& p : points)
    f << p[0] << " " << p[1] << " " << p[2] << "\n";
}

/** \brief Icosahedron subdivided levels times (20 x 4^levels triangles) on the unit sphere, as ASCII
 *  PLY or OBJ (by the extension of path). */
inline void
writeIcosphere(const std::string& path, int levels)
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Point> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [](Point p) {
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return Point{p[0] / l, p[1] / l, p[2] / l};
  };
  for (auto& p : v)
    p = normalize(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      v.push_back(normalize({(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2}));
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  std::ofstream o(path);
  const bool obj = path.size() > 4 && path.compare(path.size() - 4, 4, ".obj") == 0;
  if (!obj)
    o << "ply\nformat ascii 1.0\nelement vertex " << v.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << f.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : v)
    o << (obj ? "v " : "") << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& tri : f) {
    if (obj)
      o << "f " << tri[0] + 1 << " " << tri[1] + 1 << " " << tri[2] + 1 << "\n";
    else
      o << "3 " << tri[0] << " " << tri[1] << " " << tri[2] << "\n";
  }
}

/** \brief Vertices and triangles of an ASCII PLY written by writeIcosphere(). */
inline std::pair<std::vector<Point>, std::vector<std::array<int, 3>>>
plyVerticesAndFaces(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  std::size_t nv = 0, nf = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream s(line);
    std::string a, b;
    std::size_t n = 0;
    s >> a >> b >> n;
    if (a == "element" && b == "vertex")
      nv = n;
    if (a == "element" && b == "face")
      nf = n;
  }
  std::pair<std::vector<Point>, std::vector<std::array<int, 3>>> out;
  for (std::size_t i = 0; i < nv; ++i) {
    Point p;
    in >> p[0] >> p[1] >> p[2];
    out.first.push_back(p);
  }
  for (std::size_t i = 0; i < nf; ++i) {
    int k;
    std::array<int, 3> f;
    in >> k >> f[0] >> f[1] >> f[2];
    out.second.push_back(f);
  }
  return out;
}

/** \brief The "v x y z" lines of an OBJ file. */
inline std::vector<Point>
objVertices(const std::string& path)
{
  std::vector<Point> v;
  std::istringstream in(readAll(path));
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("v ", 0) == 0) {
      std::istringstream ls(line.substr(2));
      Point p{0, 0, 0};
      ls >> p[0] >> p[1] >> p[2];
      v.push_back(p);
    }
  return v;
}

/** \brief Whether process pid runs (a zombie that its new parent does not reap counts as gone). */
inline bool
processAlive(pid_t pid)
{
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line))
    return false;
  const auto paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
}

/** \brief Living processes whose parent is pid (from /proc/<pid>/stat). */
inline std::vector<pid_t>
childProcesses(pid_t parent)
{
  std::vector<pid_t> children;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos)
      continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line))
      continue;
    const auto paren = line.rfind(')');
    if (paren == std::string::npos)
      continue;
    std::istringstream rest(line.substr(paren + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z')
      children.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return children;
}

/** \brief Polls condition every 10 ms for at most seconds. */
template <typename Condition>
bool
waitUntil(Condition condition, double seconds)
{
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    if (condition())
      return true;
    ::usleep(10000);
  }
  return condition();
}

/** \brief Whether text contains part; streams both for a readable failure. */
#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << "expected: " << (part) << "\nin:\n" << (text)

} // namespace test
} // namespace pcl_simplex
