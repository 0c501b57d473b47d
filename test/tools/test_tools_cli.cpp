// The other tools, run as a user would (exit codes, messages, files): pcl_simplex_perturb,
// pcl_simplex_figure2_cube, pcl_simplex_evaluate, pcl_simplex_sphere_info, and where they are
// built pcl_simplex_organized_bench, pcl_simplex_fit_echo and pcl_simplex_render.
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

// ---------------------------------------------------------------------------------------------
// pcl_simplex_evaluate (issue 16.6; 16.1 and 16.9 for its loaders)
// ---------------------------------------------------------------------------------------------

const std::string kEvaluate = PCL_SIMPLEX_EVALUATE;

TEST_F(ToolsCli, EvaluateParsesNumbersStrictly)
{
  pcl_simplex::test::writeIcosphere(path("a.ply"), 2);
  const std::string files = quote(path("a.ply")) + " " + quote(path("a.ply"));
  expectRun(runTool(kEvaluate, "-h"), 0, {"-samples N", "-tolerance E", "-no_weld", "Exit codes"}, "-h");
  expectRun(runTool(kEvaluate, files + " -samples 1.5"), 1, {"-samples 1.5: not an integer"}, "samples");
  expectRun(runTool(kEvaluate, files + " -samples 0"), 1, {"-samples 0: out of range"}, "samples 0");
  expectRun(runTool(kEvaluate, files + " -threads 2.5"), 1, {"-threads 2.5: not an integer"}, "threads");
  expectRun(runTool(kEvaluate, files + " -tolerance -1"), 1, {"-tolerance -1: out of range"}, "tolerance");
  expectRun(runTool(kEvaluate, files + " -tolerance nan"), 1, {"-tolerance nan: not a finite number"}, "nan");
  expectRun(runTool(kEvaluate, ""), 1, {"expected 1 to 2 file arguments"}, "no file");
  expectRun(runTool(kEvaluate, files + " -samples 1000 -no_selfint"), 0, {"chamfer-L1"}, "run");
}

TEST_F(ToolsCli, EvaluateRefusesNonFiniteAndEmptyInputs)
{
  pcl_simplex::test::writeIcosphere(path("a.obj"), 2);
  std::ofstream(path("nan.obj")) << "v nan nan nan\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  // A "v nan nan nan" vertex is refused, as reconstruction or as reference.
  expectRun(runTool(kEvaluate, quote(path("nan.obj")) + " " + quote(path("a.obj"))), 1,
            {"nan.obj' has non-finite vertex coordinates"}, "nan");
  expectRun(runTool(kEvaluate, quote(path("a.obj")) + " " + quote(path("nan.obj"))), 1, {"non-finite"}, "nan ref");
  std::ofstream(path("e.pcd")).close();
  expectRun(runTool(kEvaluate, quote(path("a.obj")) + " -cloud " + quote(path("e.pcd"))), 1, {"is empty"}, "empty");
}

// ---------------------------------------------------------------------------------------------
// pcl_simplex_sphere_info (issue 16.6: -n 2.5 was truncated to 2)
// ---------------------------------------------------------------------------------------------

const std::string kSphereInfo = PCL_SIMPLEX_SPHERE_INFO;

TEST_F(ToolsCli, SphereInfoParsesNumbersStrictly)
{
  expectRun(runTool(kSphereInfo, "-h"), 0, {"-n N", "(1 to 500; default: 6)", "-radius R"}, "-h");
  expectRun(runTool(kSphereInfo, "-n 2.5"), 1, {"-n 2.5: not an integer"}, "2.5");
  expectRun(runTool(kSphereInfo, "-n 0"), 1, {"-n 0: out of range"}, "0");
  expectRun(runTool(kSphereInfo, "-radius inf"), 1, {"-radius inf: not a finite number"}, "inf");
  expectRun(runTool(kSphereInfo, "-radius 0"), 1, {"-radius 0: out of range"}, "radius 0");
  expectRun(runTool(kSphereInfo, "-n 3"), 0, {"vertices 180", "valid: yes"}, "n 3");
}

// ---------------------------------------------------------------------------------------------
// pcl_simplex_organized_bench (issue 16.1, 16.2, 16.6)
// ---------------------------------------------------------------------------------------------

#ifdef PCL_SIMPLEX_ORGANIZED_BENCH
const std::string kBench = PCL_SIMPLEX_ORGANIZED_BENCH;

namespace {

/** An organized pinhole range image (f = 50 px, centre (20, 15)) of a wavy surface, x y z as double. */
void
writePinholeGrid(const std::string& path, int width, int height)
{
  std::ofstream f(path);
  f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << width
    << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << width * height << "\nDATA ascii\n";
  f.precision(17);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const double z = 1.0 + 0.05 * std::sin(0.3 * u) * std::cos(0.2 * v);
      f << (u - 20) / 50.0 * z << " " << (v - 15) / 50.0 * z << " " << z << "\n";
    }
}

} // namespace

TEST_F(ToolsCli, OrganizedBenchArguments)
{
  expectRun(runTool(kBench, "-h"), 0, {"-echo file", "-cloud file", "repeatable", "-max_distance m,..."}, "-h");
  expectRun(runTool(kBench, "--echo x"), 1, {"unknown option '--echo' (did you mean -echo?)"}, "--echo");
  expectRun(runTool(kBench, "-queries 1.5"), 1, {"-queries 1.5: not an integer"}, "queries");
  expectRun(runTool(kBench, "-max_distance 0.003,abc"), 1, {"-max_distance abc: not a finite number"}, "list");
  expectRun(runTool(kBench, "-radius 3,99"), 1, {"-radius 99: out of range (expected an integer 0 to 16)"}, "radius");
  // A 0-byte cloud crashed in PCL's reader (exit 139); it is refused before the benchmark.
  std::ofstream(path("e.pcd")).close();
  expectRun(runTool(kBench, "-cloud " + quote(path("e.pcd"))), 1, {"e.pcd is empty (0 bytes)"}, "empty");
}

TEST_F(ToolsCli, OrganizedBenchReadsDoubleClouds)
{
  const std::string echo = std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/cyberware_fran/fran_cut";
  if (!fs::exists(echo))
    GTEST_SKIP() << "shared data not found: " << echo;
  writePinholeGrid(path("grid.pcd"), 40, 30);
  const ToolRun r = runTool(kBench, "-cloud " + quote(path("grid.pcd")) + " -queries 200 -repeat 1 -radius 3");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "grid.pcd: 40 x 30, organized yes");
  EXPECT_CONTAINS(r.log, "pinhole fit over 1200 valid pixels: fx 50.0000 fy 50.0000 cx 20.0000 cy 15.0000");
}
#endif

// ---------------------------------------------------------------------------------------------
// pcl_simplex_fit_echo (issue 16.6, 16.9)
// ---------------------------------------------------------------------------------------------

#ifdef PCL_SIMPLEX_FIT_ECHO
TEST_F(ToolsCli, FitEchoArguments)
{
  const std::string tool = PCL_SIMPLEX_FIT_ECHO;
  expectRun(runTool(tool, "-h"), 0, {"[echo_file]", "-out DIR"}, "-h");
  expectRun(runTool(tool, "-bogus"), 1, {"unknown option '-bogus'"}, "unknown");
  expectRun(runTool(tool, "a b"), 1, {"expected 0 to 1 file arguments"}, "two files");
  expectRun(runTool(tool, quote(path("missing.echo"))), 1, {"missing.echo"}, "missing");
  // Refused before the three fits.
  const ToolRun r = runTool(tool, "-out /proc/pcl_simplex_fit_echo");
  expectRun(r, 1, {"cannot create the output folder '/proc/pcl_simplex_fit_echo'"}, "unwritable");
  EXPECT_EQ(r.log.find("valid samples"), std::string::npos) << r.log;
}
#endif

// ---------------------------------------------------------------------------------------------
// pcl_simplex_render (issue 16.6, 16.9): checked before anything is drawn (no display needed)
// ---------------------------------------------------------------------------------------------

#ifdef PCL_SIMPLEX_RENDER_TOOL
TEST_F(ToolsCli, RenderArguments)
{
  const std::string tool = PCL_SIMPLEX_RENDER_TOOL;
  pcl_simplex::test::writeIcosphere(path("a.ply"), 1);
  const std::string mesh = quote(path("a.ply")), png = " -o " + quote(path("a.png"));
  expectRun(runTool(tool, "-h"), 0, {"-size W,H", "(each 16 to 16384; default: 800,800)", "-view x,y,z"}, "-h");
  expectRun(runTool(tool, mesh + png + " -size 10,abc"), 1, {"-size 10: out of range"}, "size");
  expectRun(runTool(tool, mesh + png + " -size 100.5,200"), 1, {"-size 100.5: not an integer"}, "size");
  expectRun(runTool(tool, mesh + png + " -view 0,0,0"), 1, {"Invalid -view: the direction is (0, 0, 0)"}, "view");
  expectRun(runTool(tool, mesh + png + " -box 1,0,0,1,0,1"), 1, {"Invalid -box"}, "box");
  expectRun(runTool(tool, mesh + " -o /proc/a.png"), 1, {"cannot create a file in '/proc'"}, "unwritable");
  EXPECT_TRUE(leftovers({"a.ply"}).empty());
}
#endif
