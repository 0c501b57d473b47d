// The other tools, run as a user would (exit codes, messages, files): pcl_simplex_perturb and
// pcl_simplex_figure2_cube.
#include "tool_test_util.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fs = std::filesystem;
using pcl_simplex::test::quote;
using pcl_simplex::test::readAll;
using pcl_simplex::test::runTool;
using pcl_simplex::test::ToolRun;

namespace {

using ToolsCli = pcl_simplex::test::ToolDir;

/** Every line of expected must be in a run's log, with the exit code. */
void
expectRun(const ToolRun& r, int code, std::initializer_list<const char*> texts, const std::string& what)
{
  EXPECT_EQ(r.code, code) << what << "\n" << r.log;
  for (const char* t : texts)
    EXPECT_CONTAINS(r.log, t) << what;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// pcl_simplex_perturb (issue 16.8, and 16.1, 16.2, 16.5 for it)
// ---------------------------------------------------------------------------------------------

#ifdef PCL_SIMPLEX_PERTURB
const std::string kPerturb = PCL_SIMPLEX_PERTURB;

TEST_F(ToolsCli, PerturbHelpExitsZero)
{
  expectRun(runTool(kPerturb, "-h"), 0, {"-noise F", "[0, 1)", "-outliers F", "-seed S", "-torus N", "-reference"},
            "-h");
}

TEST_F(ToolsCli, PerturbRefusesBadArguments)
{
  pcl_simplex::test::writePcd(path("in.pcd"), pcl_simplex::test::spherePoints(200));
  const std::string in = quote(path("in.pcd")), out = quote(path("out.pcd"));
  expectRun(runTool(kPerturb, in + " " + out + " -noise abc"), 1, {"-noise abc: not a finite number"}, "abc");
  expectRun(runTool(kPerturb, in + " " + out + " -noise 1"), 1, {"-noise 1: out of range"}, "1");
  expectRun(runTool(kPerturb, in + " " + out + " -bogus"), 1, {"unknown option '-bogus'"}, "unknown");
  expectRun(runTool(kPerturb, in + " " + out + " -seed 1.5"), 1, {"-seed 1.5: not an integer"}, "seed");
  expectRun(runTool(kPerturb, in + " -noise"), 1, {"option -noise needs a value"}, "missing value");
  expectRun(runTool(kPerturb, in + " " + quote(path("out.xyz"))), 1, {"(expected .pcd or .ply)"}, "extension");
  expectRun(runTool(kPerturb, in + " " + out + " -reference " + quote(path("r.ply"))), 1, {"-reference needs -torus"},
            "reference");
  expectRun(runTool(kPerturb, in), 1, {"Expected an input and an output file"}, "one file");
  expectRun(runTool(kPerturb, in + " " + quote(path("missing/out.pcd"))), 1, {"does not exist"}, "unwritable");
  EXPECT_TRUE(leftovers({"in.pcd"}).empty());
}

TEST_F(ToolsCli, PerturbOptionsAnywhereAndFormatByExtension)
{
  pcl_simplex::test::writePcd(path("in.pcd"), pcl_simplex::test::spherePoints(200));
  // "-noise 0.01" before the output was read as the output name "-noise".
  ToolRun r = runTool(kPerturb, quote(path("in.pcd")) + " -noise 0.01 " + quote(path("out.ply")) + " -outliers 0.1");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_EQ(readAll(path("out.ply")).substr(0, 4), "ply\n"); // PLY content for a .ply name
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_GE(pcl::io::loadPLYFile(path("out.ply"), cloud), 0);
  EXPECT_EQ(cloud.size(), 220u); // 10 % outliers
  r = runTool(kPerturb, quote(path("in.pcd")) + " " + quote(path("out.pcd")));
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_EQ(readAll(path("out.pcd")).substr(0, 5), "# .PC");
  EXPECT_TRUE(leftovers({"in.pcd", "out.ply", "out.pcd"}).empty());
}

TEST_F(ToolsCli, PerturbReadsDoublesAndRefusesEmptyInputAndItsInputAsOutput)
{
  const auto points = pcl_simplex::test::spherePoints(100, {100, -50, 3}, 2.0);
  pcl_simplex::test::writePcd(path("double.pcd"), points, true);
  ToolRun r = runTool(kPerturb, quote(path("double.pcd")) + " " + quote(path("out.pcd")));
  ASSERT_EQ(r.code, 0) << r.log;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path("out.pcd"), cloud), 0);
  ASSERT_EQ(cloud.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) { // was (0, 0, 0) for every point
    EXPECT_FLOAT_EQ(cloud[i].x, static_cast<float>(points[i][0]));
    EXPECT_FLOAT_EQ(cloud[i].z, static_cast<float>(points[i][2]));
  }
  std::ofstream(path("e.pcd")).close();
  expectRun(runTool(kPerturb, quote(path("e.pcd")) + " " + quote(path("o.pcd"))), 1, {"e.pcd is empty (0 bytes)"},
            "empty");
  const std::string before = readAll(path("double.pcd"));
  expectRun(runTool(kPerturb, "double.pcd ./double.pcd -noise 0.1", dir_.string()), 1,
            {"refusing to replace an input"}, "same file");
  EXPECT_EQ(readAll(path("double.pcd")), before);
  EXPECT_TRUE(leftovers({"double.pcd", "out.pcd", "e.pcd"}).empty());
}

TEST_F(ToolsCli, PerturbTorusWithReference)
{
  const ToolRun r = runTool(kPerturb, "-torus 500 " + quote(path("torus.pcd")) + " -reference " +
                                        quote(path("torus.ply")) + " -seed 3");
  ASSERT_EQ(r.code, 0) << r.log;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path("torus.pcd"), cloud), 0);
  EXPECT_EQ(cloud.size(), 500u);
  EXPECT_EQ(readAll(path("torus.ply")).substr(0, 4), "ply\n");
  expectRun(runTool(kPerturb, "-torus 5 " + quote(path("t.pcd"))), 1, {"-torus 5: out of range"}, "torus");
  expectRun(runTool(kPerturb, "-torus 500 " + quote(path("t.ply")) + " -reference " + quote(path("./t.ply"))), 1,
            {"refusing to replace an input"}, "reference == output");
}
#endif

// ---------------------------------------------------------------------------------------------
// pcl_simplex_figure2_cube (issue 16.8)
// ---------------------------------------------------------------------------------------------

const std::string kFigure2 = PCL_SIMPLEX_FIGURE2_CUBE;

TEST_F(ToolsCli, Figure2CubeRefusesBadArguments)
{
  expectRun(runTool(kFigure2, "-h"), 0, {"-points N", "-vertices V", "-out DIR"}, "-h");
  // -points 0 aborted with an uncaught exception (exit 134).
  expectRun(runTool(kFigure2, "-points 0"), 1, {"-points 0: out of range (expected an integer 4 to 100000000)"}, "0");
  expectRun(runTool(kFigure2, "-points 2.5"), 1, {"-points 2.5: not an integer"}, "2.5");
  expectRun(runTool(kFigure2, "-vertices 1e3"), 1, {"-vertices 1e3: not an integer"}, "1e3");
  expectRun(runTool(kFigure2, "extra"), 1, {"expected no file argument"}, "positional");
  // An unwritable -out was ignored; now it is refused before the three fits.
  const ToolRun r = runTool(kFigure2, "-out /proc/pcl_simplex_cube");
  expectRun(r, 1, {"cannot create the output folder '/proc/pcl_simplex_cube'"}, "unwritable");
  EXPECT_EQ(r.log.find("| gamma |"), std::string::npos) << r.log;
}

TEST_F(ToolsCli, Figure2CubeWritesItsMeshes)
{
  const ToolRun r = runTool(kFigure2, "-points 3000 -vertices 180 -out " + quote(path("cube")));
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "| 0.15 | ");
  for (const char* f : {"cube/cube_gamma_0.00.ply", "cube/cube_gamma_0.15.ply", "cube/cube_gamma_0.20.ply"})
    EXPECT_EQ(readAll(path(f)).substr(0, 4), "ply\n") << f;
  EXPECT_TRUE(leftovers({"cube", "cube/cube_gamma_0.00.ply", "cube/cube_gamma_0.15.ply", "cube/cube_gamma_0.20.ply"})
                .empty());
}
