// Runs pcl_simplex_volume and pcl_simplex_flying_edges as a user would: exit codes, messages, and
// no output file unless the run succeeded.
#include "temp_folder.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

const std::string kMr = std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/mr_head_small/HeadMRVolume.mhd";

struct ToolRun
{
  int code = -1;
  std::string output; ///< stdout and stderr
};

ToolRun
run(const std::string& tool, const std::string& args)
{
  ToolRun r;
  const std::string cmd = tool + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  if (!pipe)
    return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), pipe.get()) != nullptr)
    r.output += buf.data();
  const int status = ::pclose(pipe.release());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

ToolRun
volume(const std::string& args)
{
  return run(PCL_SIMPLEX_VOLUME_TOOL, args);
}

ToolRun
flyingEdges(const std::string& args)
{
  return run(PCL_SIMPLEX_FLYING_EDGES_TOOL, args);
}

class VolumeTools : public TempFolder
{
protected:
  bool haveData() const { return fs::exists(kMr); }
};

} // namespace

TEST_F(VolumeTools, HelpListsEveryOptionWithItsDefault)
{
  const ToolRun r = volume("-h");
  EXPECT_EQ(r.code, 0);
  for (const char* option : {"-iso", "-edge", "-polarity", "-open_cuts", "-vertices", "-max_vertices", "-refine",
                             "-gamma", "-constraint", "-threads", "-quiet"})
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  EXPECT_NE(r.output.find("(default: normal)"), std::string::npos);
  EXPECT_EQ(flyingEdges("-h").code, 0);
}

TEST_F(VolumeTools, BadArgumentsFailWithAMessageAndWriteNothing)
{
  const std::string out = path("out.ply");
  const std::string in = haveData() ? kMr : path("absent.mhd");
  const struct
  {
    std::string args, message;
  } cases[] = {
    {"", "Expected one input and one output"},
    {in + " " + out, "-iso V is required"},
    {in + " " + out + " -iso", "needs a value"},
    {in + " " + out + " -iso abc", "cannot read 'abc'"},
    {in + " " + out + " -iso 15 -vertices 2.5", "non-negative integer"},
    {in + " " + out + " -iso 15 -alpha 5", "Invalid parameter"},
    {in + " " + out + " -iso 15 -step 0", "Invalid parameter"},
    {in + " " + out + " -iso 15 -constraint stiff", "expected one of curvature, normal, none"},
    {in + " " + out + " -iso 15 -polarity up", "expected one of bright, dark, any"},
    {in + " " + out + " -iso 15 -bogus 1", "unknown option '-bogus'"},
    {in + " " + path("out.stl") + " -iso 15", "Output must be .ply, .vtk or .obj"},
    {path("absent.nhdr") + " " + out + " -iso 15", "no such file"},
    {path("head.dcm") + " " + out + " -iso 15", "unknown volume format"},
  };
  for (const auto& c : cases) {
    const ToolRun r = volume(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(flyingEdges(in + " " + out).code, 1);
  EXPECT_EQ(flyingEdges(in + " " + out + " -iso x").code, 1);
  EXPECT_EQ(flyingEdges(path("absent.nhdr") + " " + out + " -iso 15").code, 1);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(VolumeTools, BrokenInputFailsAndLeavesNoOutput)
{
  if (!haveData())
    GTEST_SKIP() << "shared data not found";
  // The MR head with a raw file cut short.
  fs::copy_file(kMr, path("head.mhd"));
  fs::copy_file(fs::path(kMr).parent_path() / "HeadMRVolume.raw", path("HeadMRVolume.raw"));
  fs::resize_file(path("HeadMRVolume.raw"), 5000);
  const ToolRun r = volume(path("head.mhd") + " " + path("out.ply") + " -iso 15 -quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("has 5000 bytes, the header describes 124992"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("out.ply")));
  EXPECT_EQ(flyingEdges(path("head.mhd") + " " + path("out.ply") + " -iso 15").code, 1);
  EXPECT_FALSE(fs::exists(path("out.ply")));
}

TEST_F(VolumeTools, AnIsoValueOutsideTheImageFailsTheFit)
{
  if (!haveData())
    GTEST_SKIP() << "shared data not found";
  const ToolRun r = volume(kMr + " " + path("out.ply") + " -iso 1000 -quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("image values 0"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("out.ply")));
  EXPECT_EQ(flyingEdges(kMr + " " + path("out.ply") + " -iso 1000").code, 2);
  EXPECT_FALSE(fs::exists(path("out.ply")));
}

TEST_F(VolumeTools, FitsTheMrHeadAndFlyingEdgesToo)
{
  if (!haveData())
    GTEST_SKIP() << "shared data not found";
  // Uniform levels only: 320 -> 1280 vertices.
  const ToolRun r = volume(kMr + " " + path("head.ply") + " -iso 15 -vertices 320 -max_vertices 1280 -refine 0 -quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  // 1280 after the levels, fewer once the holes are opened (their faces' vertices go).
  const std::size_t at = r.output.find(" simplex vertices");
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::size_t start = r.output.rfind(' ', at - 1) + 1;
  const long fitted = std::stol(r.output.substr(start, at - start));
  EXPECT_LE(fitted, 1280) << r.output;
  EXPECT_GT(fitted, 1000) << r.output;
  EXPECT_NE(r.output.find("fit "), std::string::npos);
  std::ifstream f(path("head.ply"));
  std::string magic;
  f >> magic;
  EXPECT_EQ(magic, "ply");
  // Nothing but the output in the folder (the temporary file was renamed).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);

  // The counts it prints are those of the mesh it writes.
  const ToolRun fe = flyingEdges(kMr + " " + path("fe.ply") + " -iso 15");
  ASSERT_EQ(fe.code, 0) << fe.output;
  long points = -1, triangles = -1;
  ASSERT_EQ(std::sscanf(fe.output.c_str(), "points %ld triangles %ld", &points, &triangles), 2) << fe.output;
  std::ifstream ply(path("fe.ply"));
  std::string line;
  long vertices = -2, faces = -2;
  while (std::getline(ply, line) && line != "end_header") {
    std::sscanf(line.c_str(), "element vertex %ld", &vertices);
    std::sscanf(line.c_str(), "element face %ld", &faces);
  }
  EXPECT_EQ(vertices, points);
  EXPECT_EQ(faces, triangles);
  EXPECT_GT(triangles, 1000);
}
