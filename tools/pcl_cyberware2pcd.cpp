/* SPDX-License-Identifier: BSD-3-Clause
 * pcl_simplex - simplex-mesh surface reconstruction for the Point Cloud Library
 */
/** \file pcl_cyberware2pcd.cpp
 * \brief Converts a Cyberware echo range file to an organized PointXYZ .pcd or .ply.
 */
#include "io_tool_args.h"

#include <pcl_simplex/io/atomic_save.h>
#include <pcl_simplex/io/cyberware_echo_cloud.h>

#include <pcl/console/time.h>
#include <pcl/console/print.h>

#include <exception>
#include <string>
#include <vector>

using namespace pcl::console;

namespace {

const bool default_window = false;
const bool default_binary = false;

void
printHelp(char** argv)
{
  print_error("Syntax is: %s input_echo output.{pcd,ply} <options>\n", argv[0]);
  print_info("  input_echo is a Cyberware echo file with the portable ASCII header\n");
  print_info("  ('Cyberware Digitizer Data', KEY=value lines, DATA=, big-endian int16 radii).\n");
  print_info("  The output is organized: one row per latitude, one column per longitude,\n");
  print_info("  NaN for voids, sensor origin on the cylinder axis.\n");
  print_info("  where options are:\n");
  print_info("                     -window = keep only the data window LTMIN..LTMAX x LGMIN..LGMAX"
             " instead of the whole NLT x NLG grid (default: ");
  print_value("%s", default_window ? "on" : "off");
  print_info(")\n");
  print_info("                     -binary = write binary PCD / binary PLY instead of ASCII (default: ");
  print_value("%s", default_binary ? "binary" : "ascii");
  print_info(")\n");
  print_info("                     -h      = print this help and exit\n");
}

} // namespace

/* ---[ */
int
main(int argc, char** argv)
{
  print_info("Convert a Cyberware echo range file to an organized point cloud. For more "
             "information, use: %s -h\n",
             argv[0]);

  if (find_switch(argc, argv, "-h") || find_switch(argc, argv, "--help")) {
    printHelp(argv);
    return 0;
  }
  std::vector<std::string> files;
  std::string error;
  if (!pcl_simplex::tools::splitArguments(
          argc, argv, {"-window", "-binary"}, {}, files, error)) {
    print_error("%s\n", error.c_str());
    return -1;
  }
  if (files.size() != 2) {
    printHelp(argv);
    print_error("Need one input echo file and one output .pcd or .ply file (got %zu file "
                "arguments).\n",
                files.size());
    return -1;
  }
  const std::string& input = files[0];
  const std::string& output = files[1];

  pcl_simplex::io::EchoReadOptions options;
  options.crop_to_window = find_switch(argc, argv, "-window") || default_window;
  const bool binary = find_switch(argc, argv, "-binary") || default_binary;
  print_info("Setting window to: ");
  print_value("%s\n", options.crop_to_window ? "on" : "off");
  print_info("Setting output format to: ");
  print_value("%s\n", binary ? "binary" : "ascii");

  try {
    pcl_simplex::io::cloudFileFormat(output); // reject a bad extension before any work

    pcl::console::TicToc tt;
    tt.tic();
    print_highlight("Loading ");
    print_value("%s ", input.c_str());
    const pcl_simplex::io::EchoRangeImage image = pcl_simplex::io::readEchoFile(input, options);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl_simplex::io::echoToPointCloud(image, cloud);
    print_info("[done, ");
    print_value("%g", tt.toc());
    print_info(" ms : ");
    print_value("%d", image.cols);
    print_info(" x ");
    print_value("%d", image.rows);
    print_info(" grid, ");
    print_value("%zu", image.valid_count);
    print_info(" valid points, ");
    print_value("%s", image.header.space == pcl_simplex::io::EchoSpace::CYLINDRICAL ? "cylindrical"
                                                                                    : "cartesian");
    print_info("]\n");
    if (image.valid_count == 0)
      throw pcl_simplex::io::FormatError("'" + input + "' has no valid sample in the " +
                                         (options.crop_to_window ? "data window" : "grid"));

    tt.tic();
    print_highlight("Saving ");
    print_value("%s ", output.c_str());
    pcl_simplex::io::saveCloudAtomic(output, cloud, binary);
    print_info("[done, ");
    print_value("%g", tt.toc());
    print_info(" ms : ");
    print_value("%u x %u", cloud.width, cloud.height);
    print_info(" points]\n");
  }
  catch (const std::exception& e) {
    print_info("\n");
    print_error("%s\n", e.what());
    return -1;
  }
  return 0;
}
