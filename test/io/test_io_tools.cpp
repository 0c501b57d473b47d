/** \file test_io_tools.cpp
 * \brief Command-line behaviour of pcl_cyberware2pcd and pcl_simplex_merge_scans:
 *        argument errors and bad input give a non-zero exit and no output file.
 */
#include "echo_test_file.h"
#include "../tools/tool_test_util.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <pcl/common/point_tests.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using pcl_simplex::test::quote;

const std::string CYBERWARE2PCD = PCL_SIMPLEX_CYBERWARE2PCD;
const std::string MERGE_SCANS = PCL_SIMPLEX_MERGE_SCANS;

std::string
bunnyConf()
{
  return std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/stanford_bunny/data/bun.conf";
}

std::string
readText(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/** A fresh folder per test (pcl_simplex::test::ToolDir) holding a small echo file. */
class ToolTest : public pcl_simplex::test::ToolDir
{
protected:
  void
  SetUp() override
  {
    ToolDir::SetUp();
    good_echo_ = path("good.echo");
    pcl_simplex::test::writeFile(good_echo_, pcl_simplex::test::smallCylindricalEcho().bytes());
  }

  /** Runs \a tool with \a args (already quoted), returns the exit status; output in log_. */
  int
  run(const std::string& tool, const std::string& args)
  {
    const pcl_simplex::test::ToolRun r = pcl_simplex::test::runTool(tool, args);
    log_ = r.log;
    return r.code;
  }

  std::string good_echo_;
  std::string log_;
};

using Cyberware2Pcd = ToolTest;
using MergeScans = ToolTest;

} // namespace

// ---------------------------------------------------------------------------------------------
// pcl_cyberware2pcd
// ---------------------------------------------------------------------------------------------

TEST_F(Cyberware2Pcd, HelpListsEveryOption)
{
  EXPECT_EQ(run(CYBERWARE2PCD, "-h"), 0);
  for (const char* text : {"-window", "-binary", "-h", "default"})
    EXPECT_NE(log_.find(text), std::string::npos) << text << "\n" << log_;
}

TEST_F(Cyberware2Pcd, ArgumentErrors)
{
  const std::string out = path("out.pcd");
  EXPECT_NE(run(CYBERWARE2PCD, ""), 0);
  EXPECT_NE(run(CYBERWARE2PCD, quote(good_echo_)), 0);
  EXPECT_NE(run(CYBERWARE2PCD, quote(good_echo_) + " " + quote(out) + " extra.pcd"), 0);
  EXPECT_NE(run(CYBERWARE2PCD, quote(good_echo_) + " " + quote(out) + " -bogus"), 0);
  EXPECT_NE(log_.find("unknown option '-bogus'"), std::string::npos) << log_;
  EXPECT_NE(run(CYBERWARE2PCD, quote(good_echo_) + " " + quote(path("out.txt"))), 0);
  EXPECT_NE(log_.find("expected .pcd or .ply"), std::string::npos) << log_;
  EXPECT_NE(run(CYBERWARE2PCD, quote(good_echo_) + " " + quote(path("no/such/dir/out.pcd"))), 0);
  EXPECT_TRUE(leftovers({"good.echo"}).empty());
}

// Issue 16.5: the output never replaces the input, however it is spelled.
TEST_F(Cyberware2Pcd, OutputEqualToTheInputIsRefused)
{
  pcl_simplex::test::writeFile(path("scan.pcd"), pcl_simplex::test::smallCylindricalEcho().bytes());
  const std::string before = readText(path("scan.pcd"));
  EXPECT_EQ(run(CYBERWARE2PCD, quote(path("scan.pcd")) + " " + quote((dir_ / "." / "scan.pcd").string())), 1);
  EXPECT_NE(log_.find("refusing to replace an input"), std::string::npos) << log_;
  EXPECT_EQ(readText(path("scan.pcd")), before);
  EXPECT_TRUE(leftovers({"good.echo", "scan.pcd"}).empty());
}

// Issue 16.9: an unwritable output is reported before the input is read.
TEST_F(Cyberware2Pcd, UnwritableOutputIsReportedFirst)
{
  EXPECT_EQ(run(CYBERWARE2PCD, quote(good_echo_) + " /proc/out.pcd"), 1);
  EXPECT_NE(log_.find("cannot create a file in '/proc'"), std::string::npos) << log_;
  EXPECT_EQ(log_.find("Loading"), std::string::npos) << log_;
}

TEST_F(Cyberware2Pcd, BadInputLeavesNoOutput)
{
  const std::string out = path("out.pcd");
  EXPECT_NE(run(CYBERWARE2PCD, quote(path("missing.echo")) + " " + quote(out)), 0);
  EXPECT_NE(log_.find("missing.echo"), std::string::npos) << log_;

  auto bad_magic = pcl_simplex::test::smallCylindricalEcho();
  bad_magic.magic = "Cyberware Digitiser Data";
  pcl_simplex::test::writeFile(path("magic.echo"), bad_magic.bytes());
  EXPECT_NE(run(CYBERWARE2PCD, quote(path("magic.echo")) + " " + quote(out)), 0);
  EXPECT_NE(log_.find("expected 'Cyberware Digitizer Data'"), std::string::npos) << log_;

  std::string truncated = pcl_simplex::test::smallCylindricalEcho().bytes();
  truncated.resize(truncated.size() - 10);
  pcl_simplex::test::writeFile(path("truncated.echo"), truncated);
  EXPECT_NE(run(CYBERWARE2PCD, quote(path("truncated.echo")) + " " + quote(out)), 0);
  EXPECT_NE(log_.find("truncated table"), std::string::npos) << log_;

  auto no_key = pcl_simplex::test::smallCylindricalEcho();
  no_key.erase("RSHIFT");
  pcl_simplex::test::writeFile(path("nokey.echo"), no_key.bytes());
  EXPECT_NE(run(CYBERWARE2PCD, quote(path("nokey.echo")) + " " + quote(out)), 0);
  EXPECT_NE(log_.find("missing required header key 'RSHIFT'"), std::string::npos) << log_;

  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(leftovers({"good.echo", "magic.echo", "truncated.echo", "nokey.echo"}).empty());
}

TEST_F(Cyberware2Pcd, FailureKeepsAnExistingOutput)
{
  const std::string out = path("out.pcd");
  pcl_simplex::test::writeFile(out, "previous content");
  pcl_simplex::test::writeFile(path("bad.echo"), "not an echo file\n");
  EXPECT_NE(run(CYBERWARE2PCD, quote(path("bad.echo")) + " " + quote(out)), 0);
  EXPECT_EQ(readText(out), "previous content");
  EXPECT_TRUE(leftovers({"good.echo", "bad.echo", "out.pcd"}).empty());
}

TEST_F(Cyberware2Pcd, ConvertsToOrganizedPcdAndPly)
{
  const std::string pcd = path("grid.pcd");
  ASSERT_EQ(run(CYBERWARE2PCD, quote(good_echo_) + " " + quote(pcd)), 0) << log_;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(pcd, cloud), 0);
  EXPECT_EQ(cloud.width, 8u);
  EXPECT_EQ(cloud.height, 6u);
  EXPECT_FALSE(cloud.is_dense);
  EXPECT_EQ(std::count_if(cloud.begin(), cloud.end(),
                          [](const pcl::PointXYZ& p) { return pcl::isFinite(p); }),
            46);
  EXPECT_NE(readText(pcd).find("DATA ascii"), std::string::npos);

  const std::string window = path("window.pcd");
  ASSERT_EQ(run(CYBERWARE2PCD, quote(good_echo_) + " " + quote(window) + " -window -binary"), 0)
      << log_;
  ASSERT_EQ(pcl::io::loadPCDFile(window, cloud), 0);
  EXPECT_EQ(cloud.width, 5u);
  EXPECT_EQ(cloud.height, 4u);
  EXPECT_NE(readText(window).find("DATA binary"), std::string::npos);

  const std::string ply = path("window.ply");
  ASSERT_EQ(run(CYBERWARE2PCD, quote(good_echo_) + " " + quote(ply) + " -window"), 0) << log_;
  pcl::PointCloud<pcl::PointXYZ> from_ply;
  ASSERT_GE(pcl::io::loadPLYFile(ply, from_ply), 0);
  EXPECT_EQ(std::count_if(from_ply.begin(), from_ply.end(),
                          [](const pcl::PointXYZ& p) { return pcl::isFinite(p); }),
            19);
  EXPECT_TRUE(leftovers({"good.echo", "grid.pcd", "window.pcd", "window.ply"}).empty());
}

TEST_F(Cyberware2Pcd, ConvertsFranCut)
{
  const std::string fran = std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/cyberware_fran/fran_cut";
  if (!fs::exists(fran))
    GTEST_SKIP() << "shared data not found: " << fran;
  const std::string out = path("fran.pcd");
  ASSERT_EQ(run(CYBERWARE2PCD, quote(fran) + " " + quote(out) + " -window -binary"), 0) << log_;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(out, cloud), 0);
  EXPECT_EQ(cloud.width, 135u);
  EXPECT_EQ(cloud.height, 196u);
  EXPECT_EQ(std::count_if(cloud.begin(), cloud.end(),
                          [](const pcl::PointXYZ& p) { return pcl::isFinite(p); }),
            26460);
}

// ---------------------------------------------------------------------------------------------
// pcl_simplex_merge_scans
// ---------------------------------------------------------------------------------------------

TEST_F(MergeScans, HelpListsEveryOption)
{
  EXPECT_EQ(run(MERGE_SCANS, "-h"), 0);
  for (const char* text : {"-every", "-leaf", "-normals", "-k", "-ascii", "default"})
    EXPECT_NE(log_.find(text), std::string::npos) << text << "\n" << log_;
}

TEST_F(MergeScans, ArgumentErrorsLeaveNoOutput)
{
  const std::string out = path("merged.pcd");
  const std::string conf = quote(bunnyConf());
  EXPECT_NE(run(MERGE_SCANS, ""), 0);
  EXPECT_NE(run(MERGE_SCANS, conf), 0);
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -every 0"), 0);
  EXPECT_NE(log_.find("-every 0: out of range (expected an integer >= 1)"), std::string::npos) << log_;
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -every ten"), 0);
  EXPECT_NE(log_.find("-every ten: not an integer"), std::string::npos) << log_;
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -every 2.5"), 0); // was truncated to 2
  EXPECT_NE(log_.find("-every 2.5: not an integer"), std::string::npos) << log_;
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -k 1e3 -normals"), 0);
  EXPECT_NE(log_.find("-k 1e3: not an integer"), std::string::npos) << log_;
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -every"), 0);
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -leaf -0.01"), 0);
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -every 10 -leaf 0.01"), 0);
  EXPECT_NE(log_.find("exclusive"), std::string::npos) << log_;
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -normals -k 2"), 0);
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(out) + " -bogus"), 0);
  EXPECT_NE(run(MERGE_SCANS, conf + " " + quote(path("merged.xyz"))), 0);
  EXPECT_NE(run(MERGE_SCANS, quote(path("missing.conf")) + " " + quote(out)), 0);
  EXPECT_NE(log_.find("missing.conf"), std::string::npos) << log_;

  pcl_simplex::test::writeFile(path("bad.conf"), "bmesh nothere.ply 0 0 0 0 0 0 1\n");
  EXPECT_NE(run(MERGE_SCANS, quote(path("bad.conf")) + " " + quote(out)), 0);
  EXPECT_NE(log_.find("nothere.ply"), std::string::npos) << log_;
  pcl_simplex::test::writeFile(path("garbled.conf"), "bmesh a.ply 0 0 0 0 0 0\n");
  EXPECT_NE(run(MERGE_SCANS, quote(path("garbled.conf")) + " " + quote(out)), 0);
  EXPECT_NE(log_.find("garbled.conf:1:"), std::string::npos) << log_;
  // A scan that is not PLY.
  pcl_simplex::test::writeFile(path("notply.ply"), "hello\n");
  pcl_simplex::test::writeFile(path("notply.conf"), "bmesh notply.ply 0 0 0 0 0 0 1\n");
  EXPECT_NE(run(MERGE_SCANS, quote(path("notply.conf")) + " " + quote(out)), 0);

  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(
      leftovers({"good.echo", "bad.conf", "garbled.conf", "notply.ply", "notply.conf"}).empty());
}

// Issue 16.5: the merged cloud never replaces one of the scans (nor the .conf).
TEST_F(MergeScans, OutputEqualToAScanIsRefused)
{
  if (!fs::exists(bunnyConf()))
    GTEST_SKIP() << "shared data not found: " << bunnyConf();
  fs::copy_file(std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/stanford_bunny/data/bun000.ply", path("scan.ply"));
  pcl_simplex::test::writeFile(path("one.conf"), "bmesh scan.ply 0 0 0 0 0 0 1\n");
  const std::string before = readText(path("scan.ply"));
  EXPECT_EQ(run(MERGE_SCANS, quote(path("one.conf")) + " " + quote((dir_ / "." / "scan.ply").string())), 1);
  EXPECT_NE(log_.find("refusing to replace an input"), std::string::npos) << log_;
  EXPECT_EQ(readText(path("scan.ply")), before);
  EXPECT_TRUE(leftovers({"good.echo", "scan.ply", "one.conf"}).empty());
}

TEST_F(MergeScans, EveryTenthBunnyPoint)
{
  if (!fs::exists(bunnyConf()))
    GTEST_SKIP() << "shared data not found: " << bunnyConf();
  const std::string out = path("bunny.pcd");
  ASSERT_EQ(run(MERGE_SCANS, quote(bunnyConf()) + " " + quote(out) + " -every 10"), 0) << log_;
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(out, blob), 0);
  EXPECT_EQ(blob.width * blob.height, 36228u);
  ASSERT_EQ(blob.fields.size(), 3u); // x y z
  EXPECT_NE(readText(out).find("DATA binary"), std::string::npos);
  EXPECT_TRUE(leftovers({"good.echo", "bunny.pcd"}).empty());
}

TEST_F(MergeScans, NormalsOutputHasNormalFields)
{
  if (!fs::exists(bunnyConf()))
    GTEST_SKIP() << "shared data not found: " << bunnyConf();
  // One scan, referenced by absolute path from a .conf in the test folder.
  const std::string scan = std::string(PCL_SIMPLEX_SHARED_DATA_DIR) +
                           "/stanford_bunny/data/bun000.ply";
  pcl_simplex::test::writeFile(path("one.conf"), "bmesh " + scan + " 0 0 0 0 0 0 1\n");
  const std::string out = path("one.ply");
  ASSERT_EQ(run(MERGE_SCANS, quote(path("one.conf")) + " " + quote(out) +
                                 " -every 50 -normals -k 10 -ascii"),
            0)
      << log_;
  pcl::PointCloud<pcl::PointNormal> cloud;
  ASSERT_GE(pcl::io::loadPLYFile(out, cloud), 0);
  EXPECT_GT(cloud.size(), 700u);
  EXPECT_LE(cloud.size(), (40256u + 49u) / 50u);
  for (const auto& p : cloud)
    ASSERT_NEAR(std::sqrt(p.normal_x * p.normal_x + p.normal_y * p.normal_y +
                          p.normal_z * p.normal_z),
                1.0,
                1e-4);
}
