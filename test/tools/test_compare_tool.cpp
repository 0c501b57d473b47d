// Runs build/bin/pcl_simplex_compare end to end on a synthetic sphere (3,000 points, no normals)
// against an icosphere reference, plus the argument errors. With PNG rendering built in
// (PCL_SIMPLEX_COMPARE_RENDERS), ctest runs this under xvfb-run when it exists
// (PCL_SIMPLEX_EXPECT_PNG): the pictures must then be written.
#include "tool_test_util.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <fcntl.h>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using pcl_simplex::test::quote;
using pcl_simplex::test::readAll;

extern char** environ;

namespace {

int
run(const std::string& args, const std::string& log = "/dev/null", const std::string& env = "")
{
  const std::string cmd =
    env + pcl_simplex::test::toolPath(PCL_SIMPLEX_COMPARE_TOOL) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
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

class CompareTool : public pcl_simplex::test::ToolDir
{
protected:
  void
  SetUp() override
  {
    ToolDir::SetUp();
    cloud_ = path("sphere.pcd");
    reference_ = path("icosphere.ply");
    pcl_simplex::test::writePcd(cloud_, pcl_simplex::test::spherePoints(3000));
    pcl_simplex::test::writeIcosphere(reference_, 4);
  }
  pcl_simplex::test::ToolRun
  runLogged(const std::string& args)
  {
    return pcl_simplex::test::runTool(PCL_SIMPLEX_COMPARE_TOOL, args);
  }
  /** Starts the tool without waiting (output to log); its pid. */
  pid_t
  spawn(const std::vector<std::string>& args, const std::string& log)
  {
    std::vector<std::string> words = {pcl_simplex::test::toolPath(PCL_SIMPLEX_COMPARE_TOOL)};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& w : words)
      argv.push_back(w.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    return rc == 0 ? pid : -1;
  }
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

// Issue 16.1: a 0-byte or blank .pcd crashed inside PCL's PCDReader::read (exit 139).
TEST_F(CompareTool, EmptyPcdIsAnErrorNotACrash)
{
  std::ofstream(path("e.pcd")).close();
  std::ofstream(path("blank.pcd")) << "\n";
  for (const char* name : {"e.pcd", "blank.pcd"}) {
    const auto r = runLogged(quote(path(name)) + " -out " + quote(path("out")) + " -no_png");
    EXPECT_EQ(r.code, 1) << r.log;
    EXPECT_CONTAINS(r.log, name);
  }
  EXPECT_CONTAINS(runLogged(quote(path("e.pcd")) + " -out " + quote(path("out"))).log, "is empty (0 bytes)");
  EXPECT_FALSE(fs::exists(path("out"))); // nothing created
}

// Issue 16.2: x, y, z stored as float64 were read as 0: every method failed, exit 0.
TEST_F(CompareTool, DoublePrecisionInput)
{
  pcl_simplex::test::writePcd(path("double.pcd"), pcl_simplex::test::spherePoints(3000, {5, 6, 7}, 2.0), true);
  const auto r = runLogged(quote(path("double.pcd")) + " -out " + quote(path("out")) +
                           " -methods simplex,poisson -depth 5 -samples 2000 -threads 2 -no_png");
  ASSERT_EQ(r.code, 0) << r.log;
  std::istringstream csv(readAll(path("out/results.csv")));
  std::string header, simplex, poisson;
  ASSERT_TRUE(std::getline(csv, header) && std::getline(csv, simplex) && std::getline(csv, poisson));
  EXPECT_EQ(simplex.rfind("simplex,ok,", 0), 0u) << simplex;
  EXPECT_EQ(poisson.rfind("poisson,ok,", 0), 0u) << poisson;
  // cloud_to_mesh_mean (5th column), a fraction of the diagonal: both fit the right sphere.
  for (const std::string& row : {simplex, poisson}) {
    std::vector<std::string> cells;
    std::stringstream ss(row);
    for (std::string c; std::getline(ss, c, ',');)
      cells.push_back(c);
    ASSERT_GT(cells.size(), 5u) << row;
    EXPECT_LT(std::stod(cells[4]), 0.01) << row;
  }
}

TEST_F(CompareTool, RepeatedRunsAndGenusColumns)
{
  // -runs 3: every method runs three times (median time, largest peak), the table says so; the
  // genus and Euler characteristic of each mesh and the CPU time of each method are columns (a
  // sphere: genus 0, chi 2).
  const auto r = runLogged(quote(cloud_) + " -reference " + quote(reference_) + " -out " + quote(path("out")) +
                           " -methods simplex,poisson -depth 6 -samples 5000 -threads 2 -runs 3 -no_png");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "(run 3 of 3)");
  std::istringstream csv(readAll(path("out/results.csv")));
  std::string header;
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_EQ(header, "method,status,vertices,faces,chamfer_l1,hd95,normal_consistency,watertight,boundary_edges,"
                    "nonmanifold_edges,components,genus,euler,self_intersecting_pairs,time_s,cpu_s,peak_mb,runs");
  for (const char* method : {"simplex", "poisson"}) {
    std::string row;
    ASSERT_TRUE(std::getline(csv, row));
    std::vector<std::string> cells;
    std::stringstream ss(row);
    for (std::string c; std::getline(ss, c, ',');)
      cells.push_back(c);
    ASSERT_EQ(cells.size(), 18u) << row;
    EXPECT_EQ(cells[0], method);
    EXPECT_EQ(cells[1], "ok") << row;
    EXPECT_EQ(cells[11], "0") << row; // genus
    EXPECT_GT(std::stod(cells[15]), 0.0) << row; // CPU s: the method's threads did work
    EXPECT_EQ(cells[17], "3") << row; // runs
    const std::string json = readAll(path(std::string("out/") + method + ".json"));
    EXPECT_CONTAINS(json, "\"runs\": 3");
    EXPECT_CONTAINS(json, "\"seconds_min\": ");
  }
  EXPECT_CONTAINS(readAll(path("out/results.md")), "median of the runs");
  EXPECT_NE(run(quote(cloud_) + " -out " + quote(path("out")) + " -runs 0"), 0); // out of range
}

TEST_F(CompareTool, EveryMethodFailedExitsTwo)
{
  // Three points: too few for the simplex mesh (Poisson makes a mesh of them).
  pcl_simplex::test::writePcd(path("three.pcd"), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const auto r = runLogged(quote(path("three.pcd")) + " -out " + quote(path("out")) +
                           " -methods simplex -samples 1000 -no_png");
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_CONTAINS(r.log, "Every method failed");
  EXPECT_CONTAINS(readAll(path("out/results.csv")), "simplex,failed");
}

// Issue 16.5: no output of the folder may replace an input (they are removed before the run).
TEST_F(CompareTool, InputInsideTheOutputFolderIsRefused)
{
  fs::create_directories(path("out"));
  pcl_simplex::test::writePlyCloud(path("out/poisson.ply"), pcl_simplex::test::spherePoints(1000));
  const std::string before = readAll(path("out/poisson.ply"));
  auto r = runLogged(quote(path("out/poisson.ply")) + " -out " + quote(path("out/.")) + " -methods poisson -no_png");
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "refusing to replace an input");
  fs::copy_file(reference_, path("out/simplex.ply"));
  r = runLogged(quote(cloud_) + " -reference " + quote(path("out/simplex.ply")) + " -out " + quote(path("out")) +
                " -methods simplex -no_png");
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "refusing to replace an input");
  EXPECT_EQ(readAll(path("out/poisson.ply")), before);
  EXPECT_EQ(readAll(path("out/simplex.ply")), readAll(reference_));
  EXPECT_TRUE(leftovers({"sphere.pcd", "icosphere.ply", "out", "out/poisson.ply", "out/simplex.ply"}).empty());
}

// Issue 16.6: integers parse as integers, every range is checked.
TEST_F(CompareTool, NumbersAreParsedStrictly)
{
  const std::string args = quote(cloud_) + " -out " + quote(path("out")) + " ";
  const std::pair<const char*, const char*> cases[] = {
    {"-depth 6.5", "-depth 6.5: not an integer (expected an integer 1 to 16)"},
    {"-depth 17", "-depth 17: out of range"},
    {"-samples 1e5", "-samples 1e5: not an integer"},
    {"-samples 99999999999999999999", "-samples 99999999999999999999: out of range"},
    {"-threads 1.5", "-threads 1.5: not an integer"},
    {"-threads -1", "-threads -1: out of range"},
  };
  for (const auto& c : cases) {
    const auto r = runLogged(args + c.first);
    EXPECT_EQ(r.code, 1) << c.first << "\n" << r.log;
    EXPECT_CONTAINS(r.log, c.second);
  }
  EXPECT_FALSE(fs::exists(path("out")));
}

// Issue 16.9: an unwritable folder is reported before any method runs.
TEST_F(CompareTool, UnwritableFolderIsReportedFirst)
{
  const auto r = runLogged(quote(cloud_) + " -out /proc/pcl_simplex_compare -methods poisson");
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "cannot create the output folder '/proc/pcl_simplex_compare'");
  EXPECT_EQ(r.log.find("Running"), std::string::npos) << r.log;
}

// Issue 16.7: killed (SIGTERM, SIGINT, even SIGKILL), the tool leaves no running child and no
// partial output; before, the orphaned child went on and wrote poisson.ply.
TEST_F(CompareTool, InterruptedRunLeavesNoChildAndNoPartialOutput)
{
  for (int sig : {SIGTERM, SIGINT, SIGKILL}) {
    const std::string out = path("out" + std::to_string(sig));
    const pid_t tool = spawn({PCL_SIMPLEX_SAMPLE, "-out", out, "-methods", "poisson", "-depth", "10", "-no_png"},
                             path("log.txt"));
    ASSERT_GT(tool, 0);
    std::vector<pid_t> children;
    ASSERT_TRUE(pcl_simplex::test::waitUntil(
      [&] { return !(children = pcl_simplex::test::childProcesses(tool)).empty(); }, 60))
      << readAll(path("log.txt"));
    ::usleep(300000); // the child is reconstructing
    ASSERT_EQ(kill(tool, sig), 0);
    int status = 0;
    ASSERT_EQ(waitpid(tool, &status, 0), tool);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status << " signal " << sig;
    for (const pid_t child : children)
      EXPECT_TRUE(pcl_simplex::test::waitUntil([&] { return !pcl_simplex::test::processAlive(child); }, 10))
        << "child " << child << " survived signal " << sig;
    ::usleep(500000); // a surviving child would write its mesh now
    EXPECT_FALSE(fs::exists(out + "/poisson.ply")) << sig;
    EXPECT_FALSE(fs::exists(out + "/results.md")) << sig;
    for (const auto& e : fs::directory_iterator(out))
      ADD_FAILURE() << "left in " << out << ": " << e.path().filename() << " (signal " << sig << ")";
  }
}
