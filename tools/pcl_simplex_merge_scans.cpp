/* SPDX-License-Identifier: BSD-3-Clause
 * pcl_simplex - simplex-mesh surface reconstruction for the Point Cloud Library
 */
/** \file pcl_simplex_merge_scans.cpp
 * \brief Merges the registered PLY range scans of a Stanford .conf file into one cloud.
 */
#include "io_tool_args.h"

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

const int default_every = 1;
const double default_leaf = 0.0;
const bool default_normals = false;
const int default_k = 20;
const bool default_ascii = false;

void
printHelp(char** argv)
{
  print_error("Syntax is: %s scans.conf output.{pcd,ply} <options>\n", argv[0]);
  print_info("  scans.conf lists 'bmesh file tx ty tz qx qy qz qw' lines (paths relative to the\n");
  print_info("  .conf folder); each PLY scan is posed as world = R(q)^T * p + t and the finite\n");
  print_info("  points are concatenated in file order.\n");
  print_info("  where options are:\n");
  print_info("                     -every K  = keep every K-th point of the concatenated finite "
             "points (default: ");
  print_value("%d", default_every);
  print_info(", all points)\n");
  print_info("                     -leaf S   = voxel-grid downsampling with leaf size S metres, "
             "instead of -every (default: ");
  print_value("%g", default_leaf);
  print_info(", off)\n");
  print_info("                     -normals  = estimate normals per scan, oriented toward that "
             "scan's sensor; output PointNormal (default: ");
  print_value("%s", default_normals ? "on" : "off");
  print_info(")\n");
  print_info("                     -k N      = neighbours for the normal estimation, >= 3 "
             "(default: ");
  print_value("%d", default_k);
  print_info(")\n");
  print_info("                     -ascii    = write ASCII PCD / PLY instead of binary (default: ");
  print_value("%s", default_ascii ? "ascii" : "binary");
  print_info(")\n");
  print_info("                     -h        = print this help and exit\n");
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
  print_info("Merge registered range scans of a Stanford .conf into one cloud. For more "
             "information, use: %s -h\n",
             argv[0]);

  if (find_switch(argc, argv, "-h") || find_switch(argc, argv, "--help")) {
    printHelp(argv);
    return 0;
  }
  std::vector<std::string> files;
  std::string error;
  if (!pcl_simplex::tools::splitArguments(argc,
                                          argv,
                                          {"-normals", "-ascii"},
                                          {"-every", "-leaf", "-k"},
                                          files,
                                          error)) {
    print_error("%s\n", error.c_str());
    return -1;
  }
  if (files.size() != 2) {
    printHelp(argv);
    print_error("Need one input .conf file and one output .pcd or .ply file (got %zu file "
                "arguments).\n",
                files.size());
    return -1;
  }
  const std::string& conf = files[0];
  const std::string& output = files[1];

  pcl_simplex::io::ScanMergeOptions options;
  options.every = default_every;
  options.leaf_size = default_leaf;
  options.k_neighbours = default_k;
  if (!pcl_simplex::tools::optionValue(argc, argv, "-every", options.every, error) ||
      !pcl_simplex::tools::optionValue(argc, argv, "-leaf", options.leaf_size, error) ||
      !pcl_simplex::tools::optionValue(argc, argv, "-k", options.k_neighbours, error)) {
    print_error("%s\n", error.c_str());
    return -1;
  }
  const bool normals = find_switch(argc, argv, "-normals") || default_normals;
  const bool binary = !(find_switch(argc, argv, "-ascii") || default_ascii);
  if (find_switch(argc, argv, "-k") && !normals)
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
    // Same checks mergeScans() does, before the (slow) scan loading.
    if (options.every < 1)
      throw pcl_simplex::io::ParameterError("-every " + std::to_string(options.every) +
                                            " (expected an integer >= 1)");
    if (find_switch(argc, argv, "-leaf") && !(options.leaf_size > 0.0))
      throw pcl_simplex::io::ParameterError("-leaf " + std::to_string(options.leaf_size) +
                                            " (expected a size > 0 metres)");
    if (options.leaf_size > 0.0 && find_switch(argc, argv, "-every"))
      throw pcl_simplex::io::ParameterError("-every and -leaf are exclusive (expected one)");
    if (normals && options.k_neighbours < 3)
      throw pcl_simplex::io::ParameterError("-k " + std::to_string(options.k_neighbours) +
                                            " (expected an integer >= 3)");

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

    if (normals)
      return run<pcl::PointNormal>(poses, options, output, binary);
    return run<pcl::PointXYZ>(poses, options, output, binary);
  }
  catch (const std::exception& e) {
    print_info("\n");
    print_error("%s\n", e.what());
    return -1;
  }
}
