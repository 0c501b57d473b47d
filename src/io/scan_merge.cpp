#include <pcl_simplex/io/io_errors.h>
#include <pcl_simplex/io/scan_merge.h>
#include "number_parsing.h"

#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/ply_io.h>
#include <pcl/search/kdtree.h>
#include <pcl/common/common.h>
#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

namespace pcl_simplex {
namespace io {

namespace fs = std::filesystem;

using detail::parseReal;

namespace {

std::string
where(const std::string& source, int line)
{
  return source + ":" + std::to_string(line) + ": ";
}

void
checkOptions(const ScanMergeOptions& o, bool normals)
{
  if (o.every < 1)
    throw ParameterError("every=" + std::to_string(o.every) + " (expected an integer >= 1)");
  if (!(o.leaf_size >= 0.0) || !std::isfinite(o.leaf_size)) {
    std::ostringstream s;
    s << "leaf size " << o.leaf_size << " (expected a finite value >= 0; 0 = no voxel grid)";
    throw ParameterError(s.str());
  }
  if (o.leaf_size > 0.0 && o.every > 1)
    throw ParameterError("every=" + std::to_string(o.every) +
                         " and a voxel leaf size were both given (expected one of them)");
  if (normals && o.k_neighbours < 3)
    throw ParameterError("k=" + std::to_string(o.k_neighbours) +
                         " neighbours for normal estimation (expected an integer >= 3)");
}

/** VoxelGrid silently returns its input when the voxel count overflows int32; refuse first. */
template <typename PointT>
void
checkLeafFits(const pcl::PointCloud<PointT>& cloud, double leaf)
{
  PointT min_p, max_p;
  pcl::getMinMax3D(cloud, min_p, max_p);
  const double nx = std::floor((max_p.x - min_p.x) / leaf) + 1.0;
  const double ny = std::floor((max_p.y - min_p.y) / leaf) + 1.0;
  const double nz = std::floor((max_p.z - min_p.z) / leaf) + 1.0;
  if (nx * ny * nz > static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
    std::ostringstream s;
    s << "leaf size " << leaf << " m is too small for the merged extent (" << nx << " x "
      << ny << " x " << nz << " voxels; expected at most 2^31-1)";
    throw ParameterError(s.str());
  }
}

template <typename PointT>
void
keepEvery(const pcl::PointCloud<PointT>& in, int every, pcl::PointCloud<PointT>& out)
{
  out.clear();
  out.reserve(in.size() / static_cast<std::size_t>(every) + 1);
  for (std::size_t i = 0; i < in.size(); i += static_cast<std::size_t>(every))
    out.push_back(in[i]);
}

template <typename PointT>
void
voxelize(const typename pcl::PointCloud<PointT>::Ptr& in, double leaf, pcl::PointCloud<PointT>& out)
{
  checkLeafFits(*in, leaf);
  pcl::VoxelGrid<PointT> grid;
  grid.setInputCloud(in);
  const float l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.filter(out);
}

template <typename PointT>
void
finish(pcl::PointCloud<PointT>& cloud)
{
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  cloud.sensor_origin_.setZero();
  cloud.sensor_orientation_ = Eigen::Quaternionf::Identity();
}

/** Loads and poses every scan; with \a normals, estimates normals per scan as well. */
void
gatherScans(const std::vector<ScanPose>& poses,
            const ScanMergeOptions& options,
            bool normals,
            pcl::PointCloud<pcl::PointNormal>& all,
            ScanMergeReport& report)
{
  if (poses.empty())
    throw ParameterError("no scans to merge (expected at least one bmesh entry)");
  all.clear();
  for (const ScanPose& pose : poses) {
    pcl::PointCloud<pcl::PointXYZ> scan;
    loadScan(pose, scan);
    pcl::PointCloud<pcl::PointXYZ>::Ptr world(new pcl::PointCloud<pcl::PointXYZ>);
    poseScan(scan, pose, *world);
    report.finite_per_scan.push_back(world->size());
    report.total_finite += world->size();

    pcl::PointCloud<pcl::Normal> scan_normals;
    if (normals && !world->empty()) {
      pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
      estimation.setInputCloud(world);
      estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(
          new pcl::search::KdTree<pcl::PointXYZ>(false)));
      estimation.setKSearch(options.k_neighbours);
      const Eigen::Vector3d& t = pose.translation;
      estimation.setViewPoint(static_cast<float>(t.x()), static_cast<float>(t.y()),
                              static_cast<float>(t.z()));
      estimation.compute(scan_normals);
    }
    const std::size_t offset = all.size();
    all.resize(offset + world->size());
    for (std::size_t i = 0; i < world->size(); ++i) {
      pcl::PointNormal& p = all[offset + i];
      p.x = (*world)[i].x;
      p.y = (*world)[i].y;
      p.z = (*world)[i].z;
      if (normals) {
        p.normal_x = scan_normals[i].normal_x;
        p.normal_y = scan_normals[i].normal_y;
        p.normal_z = scan_normals[i].normal_z;
        p.curvature = scan_normals[i].curvature;
      }
      else {
        p.normal_x = p.normal_y = p.normal_z = p.curvature = 0.0f;
      }
    }
  }
}

} // namespace

std::vector<ScanPose>
parseScanConf(std::istream& in, const std::string& base_dir, const std::string& source_name)
{
  std::vector<ScanPose> poses;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    std::istringstream tokens(line);
    std::vector<std::string> words;
    for (std::string w; tokens >> w;)
      words.push_back(w);
    if (words.empty() || words[0][0] == '#' || words[0] == "camera")
      continue;
    if (words[0] != "bmesh")
      throw FormatError(where(source_name, line_number) + "unknown keyword '" + words[0] +
                        "' (expected 'bmesh', 'camera' or '#')");
    if (words.size() != 9)
      throw FormatError(where(source_name, line_number) + "bmesh line has " +
                        std::to_string(words.size() - 1) +
                        " fields (expected 8: file tx ty tz qx qy qz qw)");
    double v[7];
    static const char* const NAMES[7] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    for (int i = 0; i < 7; ++i)
      if (!parseReal(words[static_cast<std::size_t>(i) + 2], v[i]))
        throw FormatError(where(source_name, line_number) + NAMES[i] + "='" +
                          words[static_cast<std::size_t>(i) + 2] +
                          "' is not a finite number");
    ScanPose pose;
    pose.file = words[1];
    const fs::path file(pose.file);
    pose.path = file.is_absolute() ? file.string() : (fs::path(base_dir) / file).string();
    pose.translation = Eigen::Vector3d(v[0], v[1], v[2]);
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]); // Eigen order: w, x, y, z
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= 1e-2)) {
      std::ostringstream s;
      s << where(source_name, line_number) << "quaternion (qx qy qz qw) has norm " << norm
        << " (expected a unit quaternion, 1 +- 0.01)";
      throw FormatError(s.str());
    }
    pose.rotation = q.normalized();
    pose.line = line_number;
    poses.push_back(pose);
  }
  if (in.bad())
    throw FileError(source_name + ": read error");
  if (poses.empty())
    throw FormatError(source_name + ": no 'bmesh file tx ty tz qx qy qz qw' line found");
  return poses;
}

std::vector<ScanPose>
readScanConf(const std::string& conf_path)
{
  std::error_code ec;
  if (!fs::is_regular_file(conf_path, ec))
    throw FileError("scan list '" + conf_path + "' does not exist or is not a regular file");
  std::ifstream in(conf_path);
  if (!in)
    throw FileError("cannot open scan list '" + conf_path + "'");
  const fs::path parent = fs::path(conf_path).parent_path();
  return parseScanConf(in, parent.empty() ? std::string(".") : parent.string(), conf_path);
}

Eigen::Affine3d
scanToWorld(const ScanPose& pose)
{
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  transform.linear() = pose.rotation.toRotationMatrix().transpose();
  transform.translation() = pose.translation;
  return transform;
}

void
poseScan(const pcl::PointCloud<pcl::PointXYZ>& scan,
         const ScanPose& pose,
         pcl::PointCloud<pcl::PointXYZ>& world)
{
  const Eigen::Affine3d transform = scanToWorld(pose);
  world.clear();
  world.reserve(scan.size());
  for (const pcl::PointXYZ& p : scan) {
    if (!pcl::isFinite(p))
      continue;
    const Eigen::Vector3d q = transform * p.getVector3fMap().cast<double>();
    world.push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                  static_cast<float>(q.z())));
  }
  finish(world);
}

void
loadScan(const ScanPose& pose, pcl::PointCloud<pcl::PointXYZ>& scan)
{
  std::error_code ec;
  if (!fs::is_regular_file(pose.path, ec))
    throw FileError("scan '" + pose.path + "' (line " + std::to_string(pose.line) +
                    " of the scan list) does not exist or is not a regular file");
  if (pcl::io::loadPLYFile(pose.path, scan) < 0)
    throw FileError("cannot read scan '" + pose.path + "' as PLY (line " +
                    std::to_string(pose.line) + " of the scan list)");
}

ScanMergeReport
mergeScans(const std::vector<ScanPose>& poses,
           const ScanMergeOptions& options,
           pcl::PointCloud<pcl::PointXYZ>& merged)
{
  checkOptions(options, false);
  ScanMergeReport report;
  pcl::PointCloud<pcl::PointNormal> all;
  gatherScans(poses, options, false, all, report);
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud(all, *xyz);
  if (options.leaf_size > 0.0 && !xyz->empty())
    voxelize<pcl::PointXYZ>(xyz, options.leaf_size, merged);
  else
    keepEvery(*xyz, options.every, merged);
  finish(merged);
  report.output_points = merged.size();
  return report;
}

ScanMergeReport
mergeScans(const std::vector<ScanPose>& poses,
           const ScanMergeOptions& options,
           pcl::PointCloud<pcl::PointNormal>& merged)
{
  checkOptions(options, true);
  ScanMergeReport report;
  pcl::PointCloud<pcl::PointNormal>::Ptr all(new pcl::PointCloud<pcl::PointNormal>);
  gatherScans(poses, options, true, *all, report);

  pcl::PointCloud<pcl::PointNormal> sampled;
  const bool voxel = options.leaf_size > 0.0 && !all->empty();
  if (voxel) {
    // Points without a normal must not pollute the voxel averages.
    pcl::PointCloud<pcl::PointNormal>::Ptr with_normals(new pcl::PointCloud<pcl::PointNormal>);
    with_normals->reserve(all->size());
    for (const auto& p : *all)
      if (std::isfinite(p.normal_x) && std::isfinite(p.normal_y) && std::isfinite(p.normal_z))
        with_normals->push_back(p);
    report.dropped_normals = all->size() - with_normals->size();
    voxelize<pcl::PointNormal>(with_normals, options.leaf_size, sampled);
  }
  else
    keepEvery(*all, options.every, sampled);

  merged.clear();
  merged.reserve(sampled.size());
  for (pcl::PointNormal p : sampled) {
    Eigen::Vector3f n(p.normal_x, p.normal_y, p.normal_z);
    const float length = n.norm();
    if (!std::isfinite(length) || length < 1e-6f) {
      ++report.dropped_normals;
      continue;
    }
    n /= length;
    p.normal_x = n.x();
    p.normal_y = n.y();
    p.normal_z = n.z();
    merged.push_back(p);
  }
  finish(merged);
  report.output_points = merged.size();
  return report;
}

} // namespace io
} // namespace pcl_simplex
