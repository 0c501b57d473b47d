// Runs build/bin/pcl_simplex_compare end to end on a synthetic sphere (3,000 points, no normals)
// against an icosphere reference, plus the argument errors. With PNG rendering built in
// (PCL_SIMPLEX_COMPARE_RENDERS), ctest runs this under xvfb-run when it exists
// (PCL_SIMPLEX_EXPECT_PNG): the pictures must then be written.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

int
run(const std::string& args, const std::string& log = "/dev/null", const std::string& env = "")
{
  const std::string cmd = env + std::string(PCL_SIMPLEX_COMPARE_TOOL) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string
readAll(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/** Width and height from a PNG's IHDR chunk; false if path is not a PNG. */
bool
pngSize(const std::string& path, unsigned& w, unsigned& h)
{
  const std::string bytes = readAll(path);
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || bytes.compare(12, 4, "IHDR") != 0)
    return false;
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 3]));
  };
  w = be32(16);
  h = be32(20);
  return true;
}

/** 3,000 Fibonacci points on the unit sphere, ASCII PCD, no normals. */
void
writeSpherePcd(const std::string& path, int n)
{
  std::ofstream f(path);
  f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << n
    << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA ascii\n";
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - y * y);
    const double phi = golden * i;
    f << r * std::cos(phi) << " " << y << " " << r * std::sin(phi) << "\n";
  }
}

/** Icosahedron subdivided levels times, projected on the unit sphere, ASCII PLY. */
void
writeIcospherePly(const std::string& path, int levels)
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                          {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                          {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [](std::array<double, 3> p) {
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{{p[0] / l, p[1] / l, p[2] / l}};
  };
  for (auto& p : v)
    p = normalize(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      v.push_back(normalize({{(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2}}));
      const int id = static_cast<int>(v.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({{tri[0], a, c}});
      g.push_back({{tri[1], b, a}});
      g.push_back({{tri[2], c, b}});
      g.push_back({{a, b, c}});
    }
    f.swap(g);
  }
  std::ofstream o(path);
  o << "ply\nformat ascii 1.0\nelement vertex " << v.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << f.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : v)
    o << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& tri : f)
    o << "3 " << tri[0] << " " << tri[1] << " " << tri[2] << "\n";
}

class CompareTool : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("pcl_simplex_compare_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    cloud_ = (dir_ / "sphere.pcd").string();
    reference_ = (dir_ / "icosphere.ply").string();
    writeSpherePcd(cloud_, 3000);
    writeIcospherePly(reference_, 4);
  }
  void
  TearDown() override
  {
    if (!HasFailure())
      fs::remove_all(dir_);
  }
  fs::path dir_;
  std::string cloud_, reference_;
};

} // namespace

TEST_F(CompareTool, HelpExitsZero) { EXPECT_EQ(run("-h"), 0); }

TEST_F(CompareTool, ArgumentErrorsExitNonZero)
{
  const std::string out = (dir_ / "bad").string();
  EXPECT_NE(run(""), 0);                                                     // no input
  EXPECT_NE(run("/nonexistent/in.pcd -out " + out), 0);                      // unreadable input
  EXPECT_NE(run(cloud_ + " -out " + out + " -methods simplex,frobnicate"), 0); // unknown method
  EXPECT_NE(run(cloud_ + " -out " + out + " -depth abc"), 0);                // not a number
  EXPECT_NE(run(cloud_ + " -out " + out + " -samples 0"), 0);                // out of range
  EXPECT_NE(run(cloud_ + " -out " + out + " -samples"), 0);                  // missing value
  EXPECT_NE(run(cloud_ + " -out " + out + " -bogus 1"), 0);                  // unknown option
  EXPECT_NE(run(cloud_ + " -out " + out + " -reference /nonexistent/ref.ply"), 0);
  EXPECT_FALSE(fs::exists(fs::path(out) / "results.csv"));
}

TEST_F(CompareTool, AllMethodsOnSphere)
{
  const std::string out = (dir_ / "out").string();
  const std::string log = (dir_ / "log.txt").string();
  const int code = run(cloud_ + " -reference " + reference_ + " -out " + out +
                         " -methods simplex,poisson,gp3,mc -samples 20000 -depth 6 -threads 2",
                       log);
  ASSERT_EQ(code, 0) << readAll(log);
  EXPECT_TRUE(fs::exists(fs::path(out) / "results.md"));
  ASSERT_TRUE(fs::exists(fs::path(out) / "results.csv"));
  const char* methods[] = {"simplex", "poisson", "gp3", "mc"};
  for (const char* m : methods)
    EXPECT_TRUE(fs::exists(fs::path(out) / (std::string(m) + ".ply"))) << m << "\n" << readAll(log);

  std::istringstream csv(readAll((fs::path(out) / "results.csv").string()));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line.rfind("method,status,vertices,faces,chamfer_l1,hd95,", 0), 0u) << line;
  std::vector<std::string> rows;
  while (std::getline(csv, line))
    if (!line.empty())
      rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u) << readAll((fs::path(out) / "results.csv").string());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].rfind(std::string(methods[i]) + ",ok,", 0), 0u) << rows[i];
  }
  // The simplex mesh of a sphere is closed.
  EXPECT_NE(rows[0].find(",yes,0,0,1,"), std::string::npos) << rows[0];

#ifdef PCL_SIMPLEX_COMPARE_RENDERS
  // Pictures: one per method and the four side by side (800 x 800 panels).
  const std::string md = readAll((fs::path(out) / "results.md").string());
  const bool drawn = fs::exists(fs::path(out) / "side_by_side.png");
#ifdef PCL_SIMPLEX_EXPECT_PNG
  const char* display = std::getenv("DISPLAY"); // set by xvfb-run under ctest
  if (display != nullptr && *display != '\0') {
    EXPECT_TRUE(drawn) << readAll(log);
  }
#endif
  if (drawn) {
    unsigned w = 0, h = 0;
    ASSERT_TRUE(pngSize((fs::path(out) / "side_by_side.png").string(), w, h));
    EXPECT_EQ(w, 4u * 800u);
    EXPECT_EQ(h, 800u);
    EXPECT_NE(md.find("![all methods side by side](side_by_side.png)"), std::string::npos) << md;
    for (const char* m : methods) {
      const std::string png = (fs::path(out) / (std::string(m) + ".png")).string();
      ASSERT_TRUE(pngSize(png, w, h)) << png;
      EXPECT_EQ(w, 800u);
      EXPECT_NE(md.find("![" + std::string(m) + "](" + m + ".png)"), std::string::npos) << md;
    }
    for (const auto& e : fs::directory_iterator(out))
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  else {
    EXPECT_NE(readAll(log).find("PNG rendering skipped: "), std::string::npos) << readAll(log);
    EXPECT_NE(md.find("No pictures: "), std::string::npos) << md;
  }
#endif
}

#ifdef PCL_SIMPLEX_COMPARE_RENDERS
TEST_F(CompareTool, NoDisplayOnlySkipsThePictures)
{
  const std::string out = (dir_ / "nodisplay").string();
  const std::string log = (dir_ / "log3.txt").string();
  ASSERT_EQ(run(cloud_ + " -reference " + reference_ + " -out " + out + " -methods poisson -depth 5 -samples 1000",
                log, "env -u DISPLAY "),
            0)
    << readAll(log);
  EXPECT_NE(readAll(log).find("PNG rendering skipped: no X display"), std::string::npos) << readAll(log);
  EXPECT_TRUE(fs::exists(fs::path(out) / "results.csv"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "poisson.ply"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "poisson.png"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "side_by_side.png"));
  const std::string md = readAll((fs::path(out) / "results.md").string());
  EXPECT_NE(md.find("No pictures: no X display"), std::string::npos) << md;
  EXPECT_EQ(md.find("!["), std::string::npos) << md;
}
#endif

TEST_F(CompareTool, WithoutReferenceReportsCloudDistance)
{
  const std::string out = (dir_ / "noref").string();
  const std::string log = (dir_ / "log2.txt").string();
  ASSERT_EQ(run(cloud_ + " -out " + out + " -methods poisson -depth 6 -samples 1000 -no_png", log), 0) << readAll(log);
  EXPECT_FALSE(fs::exists(fs::path(out) / "poisson.png"));
  EXPECT_EQ(readAll((fs::path(out) / "results.md").string()).find("!["), std::string::npos);
  EXPECT_EQ(readAll(log).find("PNG rendering skipped"), std::string::npos) << readAll(log);
  std::istringstream csv(readAll((fs::path(out) / "results.csv").string()));
  std::string header, row;
  ASSERT_TRUE(std::getline(csv, header));
  ASSERT_TRUE(std::getline(csv, row));
  EXPECT_NE(header.find("cloud_to_mesh_mean"), std::string::npos) << header;
  EXPECT_EQ(row.rfind("poisson,ok,", 0), 0u) << row;
}
