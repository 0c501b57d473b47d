/* SPDX-License-Identifier: BSD-3-Clause
 * pcl_simplex - simplex-mesh surface reconstruction for the Point Cloud Library
 */
/** \file pcl_simplex_merge_scans.cpp
 * \brief Merges the registered PLY range scans of a Stanford .conf file into one cloud.
 */
#include "tool_io.h"
#include "tool_paths.h"

#include <pcl_simplex/io/atomic_save.h>
#include <pcl_simplex/io/io_errors.h>
#include <pcl_simplex/io/scan_merge.h>

#include <pcl/console/time.h>
#include <pcl/console/print.h>

#include <exception>
#include <string>
#include <vector>

using namespace pcl::console;

namespace {

using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;

/** Everything the command line sets. */
struct Settings
{
  pcl_simplex::io::ScanMergeOptions merge; // every, leaf_size, k_neighbours
  bool normals = false;
  bool ascii = false;
};

/** The one place where the options are bound to their fields: help, parsing and ranges. */
OptionTable
makeOptions(Settings& s)
{
  s.merge.every = 1;
  s.merge.leaf_size = 0.0;
  s.merge.k_neighbours = 20;
  OptionTable t("scans.conf output.{pcd,ply}",
                "scans.conf lists 'bmesh file tx ty tz qx qy qz qw' lines (paths relative to the\n"
                "  .conf folder); each PLY scan is posed as world = R(q)^T * p + t and the finite\n"
                "  points are concatenated in file order.");
  t.integer("-every", s.merge.every, Range::atLeast(1), "K", "keep every K-th point of the concatenated finite points")
    .real("-leaf", s.merge.leaf_size, Range::above(0), "S",
          "voxel-grid downsampling with leaf size S metres, instead of -every")
    .defaultText("0, off")
    .flag("-normals", s.normals, "estimate normals per scan, oriented toward that scan's sensor; output PointNormal")
    .integer("-k", s.merge.k_neighbours, Range::closed(3, 10000), "N", "neighbours for the normal estimation")
    .flag("-ascii", s.ascii, "write ASCII PCD / PLY instead of binary")
    .positionals(2, 2)
    .note("Exit codes: 0 written; 1 bad arguments, unreadable scans or unwritable output (nothing written).");
  return t;
}

template <typename PointT>
int
run(const std::vector<pcl_simplex::io::ScanPose>& poses,
    const pcl_simplex::io::ScanMergeOptions& options,
    const std::string& output,
    bool binary)
{
  pcl::PointCloud<PointT> merged;
  pcl::console::TicToc tt;
  tt.tic();
  print_highlight("Merging ");
  print_value("%zu", poses.size());
  print_info(" scans ");
  const pcl_simplex::io::ScanMergeReport report =
      pcl_simplex::io::mergeScans(poses, options, merged);
  print_info("[done, ");
  print_value("%g", tt.toc());
  print_info(" ms : ");
  print_value("%zu", report.total_finite);
  print_info(" finite points -> ");
  print_value("%zu", report.output_points);
  print_info(" points");
  if (report.dropped_normals > 0) {
    print_info(", ");
    print_value("%zu", report.dropped_normals);
    print_info(" dropped without a normal");
  }
  print_info("]\n");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    print_info("  ");
    print_value("%s", poses[i].file.c_str());
    print_info(": ");
    print_value("%zu", report.finite_per_scan[i]);
    print_info(" finite points\n");
  }
  if (merged.empty())
    throw pcl_simplex::io::ParameterError("the merged cloud is empty; nothing to write");

  tt.tic();
  print_highlight("Saving ");
  print_value("%s ", output.c_str());
  pcl_simplex::io::saveCloudAtomic(output, merged, binary);
  print_info("[done, ");
  print_value("%g", tt.toc());
  print_info(" ms : ");
  print_value("%zu", merged.size());
  print_info(" points]\n");
  return 0;
}

} // namespace

/* ---[ */
int
main(int argc, char** argv)
{
  Settings s;
  OptionTable table = makeOptions(s);
  std::vector<std::string> files;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, files); code >= 0)
    return code;
  print_info("Merge registered range scans of a Stanford .conf into one cloud. For more "
             "information, use: %s -h\n",
             argv[0]);
  const std::string& conf = files[0];
  const std::string& output = files[1];
  const pcl_simplex::io::ScanMergeOptions& options = s.merge;
  const bool normals = s.normals;
  const bool binary = !s.ascii;
  if (table.given("-k") && !normals)
    print_warn("-k has no effect without -normals\n");

  print_info("Setting every to: ");
  print_value("%d\n", options.every);
  print_info("Setting leaf to: ");
  print_value("%g\n", options.leaf_size);
  print_info("Setting normals to: ");
  print_value("%s\n", normals ? "on" : "off");
  if (normals) {
    print_info("Setting k to: ");
    print_value("%d\n", options.k_neighbours);
  }

  try {
    pcl_simplex::io::cloudFileFormat(output); // reject a bad extension before any work
    if (table.given("-every") && table.given("-leaf"))
      throw pcl_simplex::io::ParameterError("-every and -leaf are exclusive (expected one)");
    std::string error;
    if (!pcl_simplex::tools::checkOutputFile(output, {conf}, error))
      throw pcl_simplex::io::FileError(error);

    pcl::console::TicToc tt;
    tt.tic();
    print_highlight("Loading ");
    print_value("%s ", conf.c_str());
    const std::vector<pcl_simplex::io::ScanPose> poses = pcl_simplex::io::readScanConf(conf);
    print_info("[done, ");
    print_value("%g", tt.toc());
    print_info(" ms : ");
    print_value("%zu", poses.size());
    print_info(" scans]\n");
    for (const auto& pose : poses) // the output never replaces a scan
      if (!pcl_simplex::tools::checkNotAnOutput(pose.path, {output}, error))
        throw pcl_simplex::io::FileError(error);

    if (normals)
      return run<pcl::PointNormal>(poses, options, output, binary);
    return run<pcl::PointXYZ>(poses, options, output, binary);
  }
  catch (const std::exception& e) {
    print_info("\n");
    print_error("%s\n", e.what());
    return 1;
  }
}
