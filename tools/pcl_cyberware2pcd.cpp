/* SPDX-License-Identifier: BSD-3-Clause
 * pcl_simplex - simplex-mesh surface reconstruction for the Point Cloud Library
 */
/** \file pcl_cyberware2pcd.cpp
 * \brief Converts a Cyberware echo range file to an organized PointXYZ .pcd or .ply.
 */
#include "tool_io.h"
#include "tool_paths.h"

#include <pcl_simplex/io/atomic_save.h>
#include <pcl_simplex/io/cyberware_echo_cloud.h>

#include <pcl/console/time.h>
#include <pcl/console/print.h>

#include <exception>
#include <string>
#include <vector>

using namespace pcl::console;

using pcl_simplex::tools::OptionTable;

/* ---[ */
int
main(int argc, char** argv)
{
  pcl_simplex::io::EchoReadOptions options;
  bool binary = false;
  OptionTable table("input_echo output.{pcd,ply}",
                    "input_echo is a Cyberware echo file with the portable ASCII header\n"
                    "  ('Cyberware Digitizer Data', KEY=value lines, DATA=, big-endian int16 radii).\n"
                    "  The output is organized: one row per latitude, one column per longitude,\n"
                    "  NaN for voids, sensor origin on the cylinder axis.");
  table
    .flag("-window", options.crop_to_window,
          "keep only the data window LTMIN..LTMAX x LGMIN..LGMAX instead of the whole NLT x NLG grid")
    .flag("-binary", binary, "write binary PCD / binary PLY instead of ASCII")
    .positionals(2, 2)
    .note("Exit codes: 0 written; 1 bad arguments, unreadable echo file or unwritable output (nothing written).");
  std::vector<std::string> files;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, files); code >= 0)
    return code;
  print_info("Convert a Cyberware echo range file to an organized point cloud. For more "
             "information, use: %s -h\n",
             argv[0]);
  const std::string& input = files[0];
  const std::string& output = files[1];
  print_info("Setting window to: ");
  print_value("%s\n", options.crop_to_window ? "on" : "off");
  print_info("Setting output format to: ");
  print_value("%s\n", binary ? "binary" : "ascii");

  try {
    pcl_simplex::io::cloudFileFormat(output); // reject a bad extension before any work
    std::string error;
    if (!pcl_simplex::tools::checkOutputFile(output, {input}, error))
      throw pcl_simplex::io::FileError(error);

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
    return 1;
  }
  return 0;
}
