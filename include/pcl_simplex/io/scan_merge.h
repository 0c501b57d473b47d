/**
 * \file scan_merge.h
 * \brief Merge registered range scans listed in a Stanford `.conf` file into one cloud.
 *
 * A `.conf` line `bmesh <file> tx ty tz qx qy qz qw` poses the scan `<file>` (relative to
 * the folder of the `.conf`): world = R(q)^T * p + t, with R(q) the rotation matrix of the
 * unit quaternion (qx, qy, qz, qw). The scanner sits at the origin of its own frame, hence at
 * world position t. `camera` lines, blank lines and `#` comments are ignored.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace io {

/** \brief One `bmesh` entry of a `.conf` file. */
struct ScanPose
{
  std::string file;                                   ///< as written in the .conf
  std::string path;                                   ///< resolved against the .conf folder
  Eigen::Vector3d translation = Eigen::Vector3d::Zero(); ///< t
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity(); ///< q, normalised
  int line = 0;                                       ///< 1-based line in the .conf
};

/** \brief Parses `.conf` text.
 * \param[in] in the text
 * \param[in] base_dir folder that relative scan paths are resolved against
 * \param[in] source_name name used in error messages
 * \throw FormatError naming the line and the problem; also if no `bmesh` line is present
 */
std::vector<ScanPose>
parseScanConf(std::istream& in, const std::string& base_dir, const std::string& source_name);

/** \brief Reads a `.conf` file; scan paths are resolved against its folder.
 * \throw FileError, FormatError
 */
std::vector<ScanPose>
readScanConf(const std::string& conf_path);

/** \brief Scanner-to-world transform world = R(q)^T * p + t. */
Eigen::Affine3d
scanToWorld(const ScanPose& pose);

/** \brief Poses the finite points of \a scan (NaNs of organized scans are dropped).
 * \param[in] scan points in scanner coordinates
 * \param[in] pose the scan's `.conf` entry
 * \param[out] world finite points in world coordinates, unorganized, is_dense = true
 */
void
poseScan(const pcl::PointCloud<pcl::PointXYZ>& scan,
         const ScanPose& pose,
         pcl::PointCloud<pcl::PointXYZ>& world);

/** \brief Loads one scan with pcl::io::loadPLYFile (organized if it has a range_grid).
 * \throw FileError if the file is missing or PCL cannot read it
 */
void
loadScan(const ScanPose& pose, pcl::PointCloud<pcl::PointXYZ>& scan);

/** \brief How to combine the scans. */
struct ScanMergeOptions
{
  /** \brief Keep every K-th point of the concatenated finite points (1 = all). */
  int every = 1;
  /** \brief VoxelGrid leaf size in metres (0 = off); exclusive with every > 1. */
  double leaf_size = 0.0;
  /** \brief Number of neighbours of the per-scan pcl::NormalEstimation (>= 3). */
  int k_neighbours = 20;
};

/** \brief What mergeScans() did. */
struct ScanMergeReport
{
  std::vector<std::size_t> finite_per_scan; ///< finite points of each scan, in .conf order
  std::size_t total_finite = 0;             ///< sum of finite_per_scan
  std::size_t dropped_normals = 0;          ///< points dropped for a non-finite normal
  std::size_t output_points = 0;            ///< size of the merged cloud
};

/** \brief Loads, poses and concatenates the scans, then subsamples (every K or voxel).
 * \throw ParameterError (bad options), FileError (unreadable scan)
 */
ScanMergeReport
mergeScans(const std::vector<ScanPose>& poses,
           const ScanMergeOptions& options,
           pcl::PointCloud<pcl::PointXYZ>& merged);

/** \brief As above, with normals estimated per scan (k neighbours, full resolution) and
 * oriented toward that scan's sensor position t. Points whose normal cannot be estimated
 * are dropped; after a voxel grid the averaged normals are re-normalised.
 */
ScanMergeReport
mergeScans(const std::vector<ScanPose>& poses,
           const ScanMergeOptions& options,
           pcl::PointCloud<pcl::PointNormal>& merged);

} // namespace io
} // namespace pcl_simplex
