// Runs build/bin/pcl_simplex_reconstruct as a user would: exit codes, messages and output files.
#include "tool_test_util.h"

#include <gtest/gtest.h>

#include <string>

namespace fs = std::filesystem;

namespace {

using pcl_simplex::test::quote;
using pcl_simplex::test::readAll;
using pcl_simplex::test::runTool;
using pcl_simplex::test::ToolRun;

const std::string kTool = PCL_SIMPLEX_TOOL;
const std::string kSample = PCL_SIMPLEX_SAMPLE;
// A quick fit of the bundled sample; single-threaded, so the counts below are reproducible.
const std::string kQuick = " -max_vertices 1000 -iterations 40 -threads 1 -quiet";

class ReconstructTool : public pcl_simplex::test::ToolDir
{
protected:
  ToolRun
  run(const std::string& args, const std::string& cwd = "")
  {
    return runTool(kTool, args, cwd);
  }
};

} // namespace

TEST_F(ReconstructTool, HelpExitsZeroAndDocumentsTheExitCodes)
{
  const ToolRun r = run("-h");
  EXPECT_EQ(r.code, 0);
  for (const char* text : {"-vertices N", "(20 to 5000000; default: 500)", "-alpha A", "((0, 1]; default: 0.3)",
                           "-outliers F", "0 (off) or (1, 1000000]", "-allow_intersections", "Exit codes:",
                           "3 written, but self-intersections remain", "Open3D", "-h "})
    EXPECT_CONTAINS(r.log, text);
}

TEST_F(ReconstructTool, ArgumentErrorsExitNonZeroAndWriteNothing)
{
  const std::string out = quote(path("bad.ply"));
  const std::string sample = quote(kSample);
  EXPECT_EQ(run("").code, 1);
  EXPECT_EQ(run(sample).code, 1);                                 // no output
  EXPECT_EQ(run("/nonexistent/in.pcd " + out).code, 1);           // unreadable input
  EXPECT_EQ(run(sample + " " + out + " -vertices abc").code, 1);  // not a number
  EXPECT_EQ(run(sample + " " + out + " -alpha").code, 1);         // missing value
  EXPECT_EQ(run(sample + " " + out + " -alpha 5").code, 1);       // out of range
  EXPECT_EQ(run(sample + " " + out + " -damping 0").code, 1);
  EXPECT_EQ(run(sample + " " + out + " -bogus 1").code, 1);       // unknown option
  EXPECT_EQ(run(sample + " " + out + " -sor -3").code, 1);        // negative neighbour count
  EXPECT_EQ(run(sample + " " + quote(path("x.stl"))).code, 1);    // unsupported output
  // A truncated input file.
  const std::string bytes = readAll(kSample);
  std::ofstream(path("truncated.pcd"), std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  EXPECT_EQ(run(quote(path("truncated.pcd")) + " " + out).code, 1);
  EXPECT_TRUE(leftovers({"truncated.pcd"}).empty());
}

// Issue 16.1: a 0-byte or blank .pcd crashed inside PCL's PCDReader::read (exit 139).
TEST_F(ReconstructTool, EmptyPcdIsAnErrorNotACrash)
{
  std::ofstream(path("e.pcd")).close();
  ToolRun r = run(quote(path("e.pcd")) + " " + quote(path("o.ply")));
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "e.pcd is empty (0 bytes)");
  std::ofstream(path("blank.pcd")) << "\n";
  r = run(quote(path("blank.pcd")) + " " + quote(path("o.ply")));
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "blank.pcd is not a PCD file");
  EXPECT_TRUE(leftovers({"e.pcd", "blank.pcd"}).empty());
}

// Issue 16.2: x, y, z stored as float64 gave "zero extent" (every point read as 0, 0, 0).
TEST_F(ReconstructTool, ReadsDoublePrecisionCoordinates)
{
  const pcl_simplex::test::Point center{10, 20, 30};
  pcl_simplex::test::writePcd(path("double.pcd"), pcl_simplex::test::spherePoints(3000, center, 2.0), true);
  const ToolRun r = run(quote(path("double.pcd")) + " " + quote(path("o.obj")) +
                        " -max_vertices 500 -iterations 40 -threads 1 -quiet -allow_intersections");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "3000 points");
  const auto vertices = pcl_simplex::test::objVertices(path("o.obj"));
  ASSERT_GT(vertices.size(), 100u);
  for (const auto& v : vertices) {
    const double d = std::sqrt((v[0] - 10) * (v[0] - 10) + (v[1] - 20) * (v[1] - 20) + (v[2] - 30) * (v[2] - 30));
    ASSERT_NEAR(d, 2.0, 0.2) << v[0] << " " << v[1] << " " << v[2];
  }
}

// Issue 16.3: -max_vertices is an upper bound; an initial mesh above it is refused before the fit.
TEST_F(ReconstructTool, InitialMeshAboveTheVertexBudgetIsRefused)
{
  const std::string out = quote(path("o.ply"));
  ToolRun r = run(quote(kSample) + " " + out + " -vertices 5000 -max_vertices 2000");
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "-vertices 5000 gives an initial sphere of 5120 vertices (20 x 16^2), more than "
                         "-max_vertices 2000 (use -vertices 2000 or less");
  EXPECT_EQ(r.log.find("Reconstructing"), std::string::npos) << r.log;
  // The default -vertices 500 above a small budget.
  r = run(quote(kSample) + " " + out + " -max_vertices 300");
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "use -vertices 180 or less");
  // An -init mesh of T triangles is a simplex mesh of T vertices.
  pcl_simplex::test::writeIcosphere(path("ico.obj"), 3); // 1280 triangles
  r = run(quote(kSample) + " " + out + " -init " + quote(path("ico.obj")) + " -max_vertices 1000");
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "its 1280 triangles give a simplex mesh of 1280 vertices, more than -max_vertices 1000");
  EXPECT_TRUE(leftovers({"ico.obj"}).empty());
}

// Issue 16.4: a mesh that still crosses itself is written, with exit code 3 unless accepted.
TEST_F(ReconstructTool, RemainingSelfIntersectionsExitThree)
{
  // Two unit spheres whose centres are 1 apart, sampled and given as the initial mesh (one mesh of
  // two components): each component fits its own sphere, so the two surfaces cross whatever the
  // fit does, and one untangle pass cannot separate them.
  std::vector<pcl_simplex::test::Point> points = pcl_simplex::test::spherePoints(3000);
  for (const pcl_simplex::test::Point& q : pcl_simplex::test::spherePoints(3000, {1.0, 0.0, 0.0}))
    points.push_back(q);
  pcl_simplex::test::writePlyCloud(path("two.ply"), points);
  pcl_simplex::test::writeIcosphere(path("a.ply"), 2);
  pcl_simplex::test::writeIcosphere(path("b.ply"), 2);
  const std::string init = path("init.ply");
  {
    // One PLY holding both icospheres, the second shifted by 1 along x.
    const auto a = pcl_simplex::test::plyVerticesAndFaces(path("a.ply"));
    std::ofstream o(init);
    o << "ply\nformat ascii 1.0\nelement vertex " << 2 * a.first.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << 2 * a.second.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (int copy = 0; copy < 2; ++copy)
      for (const pcl_simplex::test::Point& v : a.first)
        o << v[0] + copy << " " << v[1] << " " << v[2] << "\n";
    for (int copy = 0; copy < 2; ++copy)
      for (const auto& f : a.second)
        o << "3 " << f[0] + copy * a.first.size() << " " << f[1] + copy * a.first.size() << " "
          << f[2] + copy * a.first.size() << "\n";
  }
  const std::string fit = " -init " + quote(init) + " -max_vertices 2000 -refine 0 -iterations 5 -open_missing 0 -quiet";
  const std::string tangled = fit + " -untangle 1";
  ToolRun r = run(quote(path("two.ply")) + " " + quote(path("o.ply")) + tangled);
  EXPECT_EQ(r.code, 3) << r.log;
  EXPECT_CONTAINS(r.log, "o.ply was written but crosses itself: ");
  EXPECT_CONTAINS(r.log, "self-intersecting triangles remain after the clean-up");
  EXPECT_TRUE(fs::exists(path("o.ply")));
  r = run(quote(path("two.ply")) + " " + quote(path("accepted.ply")) + tangled + " -allow_intersections");
  EXPECT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "(accepted: -allow_intersections)");
  // Without the clean-up (-untangle 0) the crossings are counted by the tool.
  r = run(quote(path("two.ply")) + " " + quote(path("raw.ply")) + fit + " -untangle 0");
  EXPECT_EQ(r.code, 3) << r.log;
  EXPECT_CONTAINS(r.log, "(-untangle 0: none removed");
  EXPECT_TRUE(leftovers({"two.ply", "a.ply", "b.ply", "init.ply", "o.ply", "accepted.ply", "raw.ply"}).empty());
}

// Issue 16.5: the output is never one of the inputs, however it is spelled.
TEST_F(ReconstructTool, OutputEqualToAnInputIsRefused)
{
  pcl_simplex::test::writePlyCloud(path("in.ply"), pcl_simplex::test::spherePoints(500));
  const std::string before = readAll(path("in.ply"));
  ToolRun r = run("in.ply ./in.ply" + kQuick, dir_.string());
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "the output './in.ply' is the input 'in.ply': refusing to replace an input");
  pcl_simplex::test::writeIcosphere(path("ico.ply"), 1);
  r = run("in.ply sub/../ico.ply -init ico.ply" + kQuick, dir_.string());
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "refusing to replace an input");
  EXPECT_EQ(readAll(path("in.ply")), before);
  EXPECT_TRUE(leftovers({"in.ply", "ico.ply"}).empty());
}

// Issue 16.6: integers parse as integers, every range is checked before any conversion.
TEST_F(ReconstructTool, NumbersAreParsedStrictly)
{
  const std::string args = quote(kSample) + " " + quote(path("o.ply"));
  const std::pair<const char*, const char*> cases[] = {
    {"-vertices 1e12", "-vertices 1e12: not an integer (expected an integer 20 to 5000000)"},
    {"-vertices inf", "-vertices inf: not an integer"},
    {"-vertices 99999999999", "-vertices 99999999999: out of range"},
    {"-neighbors 1e20", "-neighbors 1e20: not an integer (expected an integer 0 to 64)"},
    {"-sor 1e10", "-sor 1e10: not an integer"},
    {"-sor 10000000000", "-sor 10000000000: out of range (expected an integer 0 to 1000)"},
    {"-iterations 2.7", "-iterations 2.7: not an integer"},
    {"-vertices 20.9", "-vertices 20.9: not an integer"},
    {"-threads 1.5", "-threads 1.5: not an integer"},
    {"-alpha 0", "-alpha 0: out of range (expected a number in (0, 1])"},
    {"-alpha nan", "-alpha nan: not a finite number"},
    {"-distance inf", "-distance inf: not a finite number"},
    {"-outliers 0.5", "-outliers 0.5: out of range (expected 0 (off) or a number in (1, 1000000])"},
    {"-alpha 0.2 -alpha 0.3", "option -alpha is given twice"},
  };
  for (const auto& c : cases) {
    const ToolRun r = run(args + " " + c.first);
    EXPECT_EQ(r.code, 1) << c.first << "\n" << r.log;
    EXPECT_CONTAINS(r.log, c.second);
  }
  EXPECT_TRUE(leftovers({}).empty());
}

// Issue 16.9: an unwritable output is reported before the fit, not after it.
TEST_F(ReconstructTool, UnwritableOutputIsReportedBeforeTheFit)
{
  ToolRun r = run(quote(kSample) + " " + quote(path("missing/o.ply")));
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "folder '" + path("missing") + "' does not exist");
  EXPECT_EQ(r.log.find("Loading"), std::string::npos) << r.log;
  r = run(quote(kSample) + " /proc/o.ply");
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "cannot create a file in '/proc'");
  EXPECT_EQ(r.log.find("Reconstructing"), std::string::npos) << r.log;
}

// Issue 16.9: an OBJ vertex "v nan nan nan" is refused, like PLY's.
TEST_F(ReconstructTool, InitMeshWithNonFiniteVertexIsRefused)
{
  std::ofstream(path("nan.obj")) << "v nan nan nan\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  const ToolRun r = run(quote(kSample) + " " + quote(path("o.ply")) + " -init " + quote(path("nan.obj")));
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_CONTAINS(r.log, "nan.obj: a vertex has a non-finite coordinate");
  EXPECT_TRUE(leftovers({"nan.obj"}).empty());
}

// Issue 16.9: simplex polygons in an OBJ are read as 0 triangles by Open3D: the tool says so.
TEST_F(ReconstructTool, PolygonsInObjAreWarnedAbout)
{
  const ToolRun r = run(quote(kSample) + " " + quote(path("p.obj")) + " -polygons" + kQuick + " -allow_intersections");
  EXPECT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "-polygons: the simplex faces are not planar; OBJ readers that triangulate them (Open3D)");
}

TEST_F(ReconstructTool, OutlierFilterOption)
{
  const ToolRun r = run(quote(kSample) + " " + quote(path("bunny_sor.ply")) +
                        " -sor 16 -max_vertices 500 -iterations 20 -threads 1 -quiet");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "statistical outlier removal (k = 16)");
  EXPECT_TRUE(fs::exists(path("bunny_sor.ply")));
}

TEST_F(ReconstructTool, ReconstructsTheBundledSample)
{
  const ToolRun r = run(quote(kSample) + " " + quote(path("bunny.ply")) + kQuick);
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_EQ(readAll(path("bunny.ply")).substr(0, 4), "ply\n");
  EXPECT_TRUE(leftovers({"bunny.ply"}).empty()); // no temporary file
}

TEST_F(ReconstructTool, ColourOfTheInputIsCarriedToTheOutputVertices)
{
  // An ASCII PCD with x y z rgba: red above the equator, blue below. The PLY written has colour
  // properties, and its vertices clearly above (below) the equator are red (blue).
  const auto points = pcl_simplex::test::spherePoints(2000);
  {
    std::ofstream out(path("rgba.pcd"));
    out << "VERSION 0.7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " << points.size()
        << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA ascii\n";
    for (const auto& p : points)
      out << p[0] << " " << p[1] << " " << p[2] << " " << (p[2] > 0 ? 0xffff0000u : 0xff0000ffu) << "\n";
  }
  const ToolRun r = run(quote(path("rgba.pcd")) + " " + quote(path("o.vtk")) + kQuick + " -allow_intersections");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "colour carried");
  // PCL's VTK writer: POINTS, then POINT_DATA with COLOR_SCALARS rgb 3 (floats in [0, 1]).
  std::ifstream in(path("o.vtk"));
  std::string word;
  std::vector<std::array<double, 3>> xyz, rgb;
  while (in >> word) {
    if (word == "POINTS") {
      std::size_t n = 0;
      in >> n >> word;
      xyz.resize(n);
      for (auto& p : xyz)
        in >> p[0] >> p[1] >> p[2];
    }
    if (word == "COLOR_SCALARS") {
      in >> word >> word; // name, 3
      rgb.resize(xyz.size());
      for (auto& c : rgb)
        in >> c[0] >> c[1] >> c[2];
    }
  }
  ASSERT_GT(xyz.size(), 100u);
  ASSERT_EQ(rgb.size(), xyz.size()) << "no colour in the output";
  int red = 0, blue = 0;
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    if (xyz[i][2] > 0.15) {
      EXPECT_NEAR(rgb[i][0], 1.0, 1e-3);
      EXPECT_NEAR(rgb[i][2], 0.0, 1e-3);
      ++red;
    }
    else if (xyz[i][2] < -0.15) {
      EXPECT_NEAR(rgb[i][0], 0.0, 1e-3);
      EXPECT_NEAR(rgb[i][2], 1.0, 1e-3);
      ++blue;
    }
  }
  EXPECT_GT(red, 100);
  EXPECT_GT(blue, 100);
}

TEST_F(ReconstructTool, ModelFromPartsOptions)
{
  const std::string sample = quote(kSample), out = quote(path("parts.ply"));
  // Bad parts: the wrong count of numbers, a min above its max, an unreadable or malformed index
  // list, an index beyond the cloud, -parts_output without parts. Exit 1, nothing written.
  EXPECT_CONTAINS(run(sample + " " + out + " -part 1,2,3").log, "expected 6 comma-separated numbers");
  EXPECT_CONTAINS(run(sample + " " + out + " -part 0,0,0,1,-1,1").log, "each min below its max");
  EXPECT_EQ(run(sample + " " + out + " -part_indices " + quote(path("none.txt"))).code, 1);
  std::ofstream(path("bad.txt")) << "1 2 x3\n";
  EXPECT_CONTAINS(run(sample + " " + out + " -part_indices " + quote(path("bad.txt"))).log, "'x3' is not a point index");
  std::ofstream(path("beyond.txt")) << "0 1 2 99999999\n";
  const ToolRun beyond = run(sample + " " + out + " -part_indices " + quote(path("beyond.txt")) + kQuick);
  EXPECT_EQ(beyond.code, 1);
  EXPECT_CONTAINS(beyond.log, "index 99999999 is beyond the 36228 points");
  EXPECT_CONTAINS(run(sample + " " + out + " -parts_output " + quote(path("p.ply"))).log, "needs parts");
  EXPECT_TRUE(leftovers({"bad.txt", "beyond.txt"}).empty());
  // The bunny's top and the rest (below y = 0.11): two parts that meet around the body, one joint.
  const ToolRun r = run(sample + " " + out + " -part -1,0.11,-1,1,1,1 -parts_output " + quote(path("apart.ply")) +
                        " -max_vertices 3000 -threads 1 -quiet");
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_CONTAINS(r.log, "(in no box or list)");
  EXPECT_CONTAINS(r.log, "parts 1 and 2 meet at");
  EXPECT_CONTAINS(r.log, "1 of 1 parts' junctions connected");
  EXPECT_EQ(readAll(path("apart.ply")).substr(0, 4), "ply\n");
  EXPECT_EQ(readAll(path("parts.ply")).substr(0, 4), "ply\n");
}
