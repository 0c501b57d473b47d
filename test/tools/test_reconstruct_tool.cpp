// Runs build/bin/pcl_simplex_reconstruct as a user would: exit codes and output files.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

int
run(const std::string& args)
{
  const std::string cmd = std::string(PCL_SIMPLEX_TOOL) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool
exists(const std::string& path)
{
  return std::ifstream(path).good();
}

std::string
tempPath(const std::string& name)
{
  return "/tmp/pcl_simplex_tool_test_" + std::to_string(::getpid()) + "_" + name;
}

} // namespace

TEST(ReconstructTool, HelpExitsZero) { EXPECT_EQ(run("-h"), 0); }

TEST(ReconstructTool, ArgumentErrorsExitNonZeroAndWriteNothing)
{
  const std::string out = tempPath("bad.ply");
  const std::string sample = PCL_SIMPLEX_SAMPLE;
  EXPECT_NE(run(""), 0);
  EXPECT_NE(run(sample), 0);                                     // no output
  EXPECT_NE(run("/nonexistent/in.pcd " + out), 0);               // unreadable input
  EXPECT_NE(run(sample + " " + out + " -vertices abc"), 0);      // not a number
  EXPECT_NE(run(sample + " " + out + " -alpha"), 0);             // missing value
  EXPECT_NE(run(sample + " " + out + " -alpha 5"), 0);           // out of range
  EXPECT_NE(run(sample + " " + out + " -damping 0"), 0);
  EXPECT_NE(run(sample + " " + out + " -bogus 1"), 0);           // unknown option
  EXPECT_NE(run(sample + " " + out + " -sor -3"), 0);            // negative neighbour count
  EXPECT_NE(run(sample + " " + tempPath("x.stl")), 0);           // unsupported output
  EXPECT_FALSE(exists(out));
  // A truncated input file.
  const std::string truncated = tempPath("truncated.pcd");
  {
    std::ifstream in(sample, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  EXPECT_NE(run(truncated + " " + out), 0);
  EXPECT_FALSE(exists(out));
  std::remove(truncated.c_str());
}

TEST(ReconstructTool, OutlierFilterOption)
{
  const std::string out = tempPath("bunny_sor.ply");
  ASSERT_EQ(run(std::string(PCL_SIMPLEX_SAMPLE) + " " + out + " -sor 16 -max_vertices 500 -iterations 20 -quiet"), 0);
  EXPECT_TRUE(exists(out));
  std::remove(out.c_str());
}

TEST(ReconstructTool, ReconstructsTheBundledSample)
{
  const std::string out = tempPath("bunny.ply");
  ASSERT_EQ(run(std::string(PCL_SIMPLEX_SAMPLE) + " " + out + " -max_vertices 1000 -iterations 40 -quiet"), 0);
  EXPECT_TRUE(exists(out));
  std::ifstream f(out);
  std::string magic;
  f >> magic;
  EXPECT_EQ(magic, "ply");
  std::remove(out.c_str());
}
