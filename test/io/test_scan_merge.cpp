/** \file test_scan_merge.cpp
 * \brief Stanford .conf parsing, posing, PLY range-grid loading and scan merging (bunny).
 */
#include <pcl_simplex/io/io_errors.h>
#include <pcl_simplex/io/scan_merge.h>

#include <pcl/io/ply_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <pcl/common/point_tests.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <tuple>

using pcl_simplex::io::FileError;
using pcl_simplex::io::FormatError;
using pcl_simplex::io::ParameterError;
using pcl_simplex::io::ScanMergeOptions;
using pcl_simplex::io::ScanPose;

namespace fs = std::filesystem;

namespace {

std::string
bunnyDir()
{
  return std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/stanford_bunny";
}

#define SKIP_WITHOUT_BUNNY()                                                               \
  do {                                                                                     \
    if (!fs::exists(bunnyDir() + "/data/bun.conf") ||                                      \
        !fs::exists(bunnyDir() + "/reconstruction/bun_zipper.ply"))                        \
      GTEST_SKIP() << "shared data not found in " << bunnyDir()                            \
                   << "; set PCL_SIMPLEX_SHARED_DATA_DIR";                                 \
  } while (0)

std::vector<ScanPose>
parseText(const std::string& text)
{
  std::istringstream in(text);
  return pcl_simplex::io::parseScanConf(in, "/scans", "test.conf");
}

std::string
confErrorOf(const std::string& text)
{
  try {
    parseText(text);
  }
  catch (const FormatError& e) {
    return e.what();
  }
  return "no FormatError";
}

/** The textbook rotation matrix of the unit quaternion (x, y, z, w). */
Eigen::Matrix3d
rotationOf(double x, double y, double z, double w)
{
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return r;
}

/** Distances from each point of \a cloud to its nearest point of \a reference. */
std::vector<double>
nearestDistances(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                 const pcl::KdTreeFLANN<pcl::PointXYZ>& tree)
{
  std::vector<double> out;
  out.reserve(cloud.size());
  pcl::Indices index(1);
  std::vector<float> sqr(1);
  for (const auto& p : cloud) {
    tree.nearestKSearch(p, 1, index, sqr);
    out.push_back(std::sqrt(static_cast<double>(sqr[0])));
  }
  return out;
}

double
median(std::vector<double> v)
{
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

} // namespace

// ---------------------------------------------------------------------------------------------
// .conf parsing and the pose convention
// ---------------------------------------------------------------------------------------------

TEST(ScanConf, ParsesBmeshLinesAndIgnoresCamera)
{
  const auto poses = parseText("camera 1 2 3 0 0 0 1\n"
                               "# comment\n"
                               "\n"
                               "bmesh a.ply 0.1 0.2 0.3 0 0 0 1\r\n"
                               "bmesh sub/b.ply -1 -2 -3 0 0 0.7071068 0.7071068\n"
                               "bmesh /abs/c.ply 0 0 0 0 0 0 1\n");
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_EQ(poses[0].file, "a.ply");
  EXPECT_EQ(poses[0].path, "/scans/a.ply");
  EXPECT_EQ(poses[0].line, 4);
  EXPECT_DOUBLE_EQ(poses[0].translation.x(), 0.1);
  EXPECT_DOUBLE_EQ(poses[0].translation.z(), 0.3);
  EXPECT_EQ(poses[1].path, "/scans/sub/b.ply");
  EXPECT_EQ(poses[2].path, "/abs/c.ply");
  // qw is the last number: (0, 0, s, s) is a rotation about z, not about w.
  EXPECT_NEAR(poses[1].rotation.w(), std::sqrt(0.5), 1e-7);
  EXPECT_NEAR(poses[1].rotation.z(), std::sqrt(0.5), 1e-7);
  EXPECT_NEAR(poses[1].rotation.norm(), 1.0, 1e-15);
}

TEST(ScanConf, RejectsMalformedLines)
{
  EXPECT_NE(confErrorOf("").find("no 'bmesh file tx ty tz qx qy qz qw' line"), std::string::npos);
  EXPECT_NE(confErrorOf("mesh a.ply 0 0 0 0 0 0 1\n").find("test.conf:1: unknown keyword 'mesh'"),
            std::string::npos);
  EXPECT_NE(confErrorOf("camera 0\nbmesh a.ply 0 0 0 0 0 1\n")
                .find("test.conf:2: bmesh line has 7 fields (expected 8"),
            std::string::npos);
  EXPECT_NE(confErrorOf("bmesh a.ply 0 0 x 0 0 0 1\n").find("tz='x' is not a finite number"),
            std::string::npos);
  EXPECT_NE(confErrorOf("bmesh a.ply 0 0 0 0 0 0 0\n").find("quaternion (qx qy qz qw) has norm 0"),
            std::string::npos);
  EXPECT_NE(confErrorOf("bmesh a.ply 0 0 0 0 0 0 2\n").find("has norm 2"), std::string::npos);
}

TEST(ScanConf, MissingConfFile)
{
  EXPECT_THROW(pcl_simplex::io::readScanConf("/nonexistent/folder/x.conf"), FileError);
}

TEST(ScanPoseConvention, WorldIsTransposedRotationPlusTranslation)
{
  // 90 degrees about z: R(q) maps x to y, so R(q)^T maps x to -y.
  auto poses = parseText("bmesh a.ply 1 2 3 0 0 0.70710678118654752 0.70710678118654752\n");
  const Eigen::Vector3d w = pcl_simplex::io::scanToWorld(poses[0]) * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(w.x(), 1.0, 1e-12);
  EXPECT_NEAR(w.y(), 1.0, 1e-12);
  EXPECT_NEAR(w.z(), 3.0, 1e-12);

  // A general quaternion against the textbook matrix.
  const double x = 0.1, y = -0.5, z = 0.3, qw = 0.8;
  const double n = std::sqrt(x * x + y * y + z * z + qw * qw);
  std::ostringstream line;
  line.precision(17);
  line << "bmesh a.ply 0.5 -0.25 2 " << x / n << " " << y / n << " " << z / n << " " << qw / n;
  poses = parseText(line.str());
  const Eigen::Matrix3d r = rotationOf(x / n, y / n, z / n, qw / n);
  const Eigen::Vector3d p(0.3, -0.7, 1.1);
  const Eigen::Vector3d expected = r.transpose() * p + Eigen::Vector3d(0.5, -0.25, 2);
  EXPECT_LT((pcl_simplex::io::scanToWorld(poses[0]) * p - expected).norm(), 1e-12);
}

TEST(ScanPoseConvention, PoseScanDropsNonFinitePoints)
{
  pcl::PointCloud<pcl::PointXYZ> scan(3, 2); // organized 3 x 2
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < scan.size(); ++i)
    scan[i] = pcl::PointXYZ(static_cast<float>(i), 0, 0);
  scan[1] = pcl::PointXYZ(nan, nan, nan);
  scan[4].z = std::numeric_limits<float>::infinity();
  scan.is_dense = false;
  const auto poses = parseText("bmesh a.ply 0 0 1 0 0 0 1\n");
  pcl::PointCloud<pcl::PointXYZ> world;
  pcl_simplex::io::poseScan(scan, poses[0], world);
  ASSERT_EQ(world.size(), 4u);
  EXPECT_TRUE(world.is_dense);
  EXPECT_EQ(world.height, 1u);
  EXPECT_FLOAT_EQ(world[1].x, 2.0f);
  EXPECT_FLOAT_EQ(world[1].z, 1.0f);
}

TEST(ScanMergeOptionsCheck, RejectsBadOptions)
{
  const auto poses = parseText("bmesh a.ply 0 0 0 0 0 0 1\n");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::PointCloud<pcl::PointNormal> pn;
  ScanMergeOptions o;
  o.every = 0;
  EXPECT_THROW(pcl_simplex::io::mergeScans(poses, o, xyz), ParameterError);
  o = ScanMergeOptions();
  o.leaf_size = -1.0;
  EXPECT_THROW(pcl_simplex::io::mergeScans(poses, o, xyz), ParameterError);
  o = ScanMergeOptions();
  o.leaf_size = 0.01;
  o.every = 10;
  EXPECT_THROW(pcl_simplex::io::mergeScans(poses, o, xyz), ParameterError);
  o = ScanMergeOptions();
  o.k_neighbours = 2;
  EXPECT_THROW(pcl_simplex::io::mergeScans(poses, o, pn), ParameterError);
  // Valid options, but the scan does not exist: FileError naming it.
  try {
    pcl_simplex::io::mergeScans(poses, ScanMergeOptions(), xyz);
    ADD_FAILURE() << "no exception";
  }
  catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/scans/a.ply"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Real data: the Stanford bunny scans
// ---------------------------------------------------------------------------------------------

TEST(BunnyScans, LoadPlyGivesOrganizedRangeGrid)
{
  SKIP_WITHOUT_BUNNY();
  pcl::PointCloud<pcl::PointXYZ> scan;
  ASSERT_GE(pcl::io::loadPLYFile(bunnyDir() + "/data/bun000.ply", scan), 0);
  EXPECT_EQ(scan.width, 512u);
  EXPECT_EQ(scan.height, 400u);
  EXPECT_TRUE(scan.isOrganized());
  const auto finite = std::count_if(scan.begin(), scan.end(),
                                    [](const pcl::PointXYZ& p) { return pcl::isFinite(p); });
  EXPECT_EQ(finite, 40256); // = element vertex 40256 of the header
}

TEST(BunnyScans, EveryTenthPointCountAndAlignment)
{
  SKIP_WITHOUT_BUNNY();
  const auto poses = pcl_simplex::io::readScanConf(bunnyDir() + "/data/bun.conf");
  ASSERT_EQ(poses.size(), 10u);
  ScanMergeOptions options;
  options.every = 10;
  pcl::PointCloud<pcl::PointXYZ> merged;
  const auto report = pcl_simplex::io::mergeScans(poses, options, merged);

  EXPECT_EQ(report.total_finite, 362272u); // sum of the 10 vertex counts (data README)
  EXPECT_EQ(merged.size(), (report.total_finite + 9) / 10);
  EXPECT_EQ(merged.size(), 36228u);
  EXPECT_TRUE(merged.is_dense);
  EXPECT_EQ(merged.height, 1u);

  pcl::PointCloud<pcl::PointXYZ>::Ptr zipper(new pcl::PointCloud<pcl::PointXYZ>);
  ASSERT_GE(pcl::io::loadPLYFile(bunnyDir() + "/reconstruction/bun_zipper.ply", *zipper), 0);
  ASSERT_EQ(zipper->size(), 35947u);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(zipper);
  std::vector<double> d = nearestDistances(merged, tree);
  const double med = median(d);
  std::sort(d.begin(), d.end());
  const double p99 = d[static_cast<std::size_t>(0.99 * static_cast<double>(d.size()))];
  const double max = d.back();
  RecordProperty("median_mm", std::to_string(med * 1e3));
  RecordProperty("max_mm", std::to_string(max * 1e3));
  std::printf("[ bunny ] %zu points; distance to bun_zipper vertices: median %.3f mm, "
              "p99 %.3f mm, max %.3f mm\n",
              merged.size(), med * 1e3, p99 * 1e3, max * 1e3);
  EXPECT_LT(med, 1e-3);
  EXPECT_LT(p99, 3e-3);
  EXPECT_LT(max, 1e-2); // "within a few millimetres"; the zipper mesh has holes at the base
}

TEST(BunnyScans, EachScanIsPosedOntoTheReference)
{
  SKIP_WITHOUT_BUNNY();
  const auto poses = pcl_simplex::io::readScanConf(bunnyDir() + "/data/bun.conf");
  pcl::PointCloud<pcl::PointXYZ>::Ptr zipper(new pcl::PointCloud<pcl::PointXYZ>);
  ASSERT_GE(pcl::io::loadPLYFile(bunnyDir() + "/reconstruction/bun_zipper.ply", *zipper), 0);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(zipper);
  for (const auto& pose : poses) {
    ScanMergeOptions options;
    options.every = 20;
    pcl::PointCloud<pcl::PointXYZ> one;
    pcl_simplex::io::mergeScans({pose}, options, one);
    const double med = median(nearestDistances(one, tree));
    EXPECT_LT(med, 1e-3) << pose.file;
  }
}

TEST(BunnyScans, VoxelGridKeepsOnePointPerVoxel)
{
  SKIP_WITHOUT_BUNNY();
  const auto poses = pcl_simplex::io::readScanConf(bunnyDir() + "/data/bun.conf");
  ScanMergeOptions options;
  options.leaf_size = 0.004;
  pcl::PointCloud<pcl::PointXYZ> merged;
  const auto report = pcl_simplex::io::mergeScans(poses, options, merged);
  ASSERT_GT(merged.size(), 100u);
  EXPECT_LT(merged.size(), report.total_finite / 10);
  // A voxel centroid lies inside its voxel: no two output points share a voxel (voxel index
  // computed as VoxelGrid does, floor(p * (1 / leaf)) in float).
  const float inverse_leaf = 1.0f / static_cast<float>(options.leaf_size);
  std::set<std::tuple<long, long, long>> voxels;
  for (const auto& p : merged)
    voxels.emplace(static_cast<long>(std::floor(p.x * inverse_leaf)),
                   static_cast<long>(std::floor(p.y * inverse_leaf)),
                   static_cast<long>(std::floor(p.z * inverse_leaf)));
  EXPECT_EQ(voxels.size(), merged.size());
}

TEST(BunnyScans, NormalsPerScanFaceTheirSensor)
{
  SKIP_WITHOUT_BUNNY();
  const auto poses = pcl_simplex::io::readScanConf(bunnyDir() + "/data/bun.conf");
  for (const std::size_t s : {std::size_t(0), std::size_t(1), std::size_t(5)}) {
    ScanMergeOptions options;
    options.every = 7;
    options.k_neighbours = 12;
    pcl::PointCloud<pcl::PointNormal> one;
    const auto report = pcl_simplex::io::mergeScans({poses[s]}, options, one);
    ASSERT_GT(one.size(), 1000u);
    EXPECT_LT(report.dropped_normals, one.size() / 100);
    const Eigen::Vector3f sensor = poses[s].translation.cast<float>();
    std::size_t facing = 0;
    for (const auto& p : one) {
      const Eigen::Vector3f n(p.normal_x, p.normal_y, p.normal_z);
      ASSERT_NEAR(n.norm(), 1.0f, 1e-5f);
      if (n.dot(sensor - p.getVector3fMap()) >= 0.0f)
        ++facing;
    }
    EXPECT_EQ(facing, one.size()) << poses[s].file;
  }

  // With normals, -every selects the same points as without (when none is dropped).
  ScanMergeOptions options;
  options.every = 10;
  pcl::PointCloud<pcl::PointNormal> with_normals;
  pcl::PointCloud<pcl::PointXYZ> xyz;
  const auto rn = pcl_simplex::io::mergeScans(poses, options, with_normals);
  pcl_simplex::io::mergeScans(poses, options, xyz);
  EXPECT_EQ(with_normals.size() + rn.dropped_normals, xyz.size());
  if (rn.dropped_normals == 0) {
    for (std::size_t i = 0; i < xyz.size(); i += 997)
      EXPECT_EQ(with_normals[i].x, xyz[i].x);
  }
}
