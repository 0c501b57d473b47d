/**
 * \file cyberware_echo_cloud.h
 * \brief Cyberware echo range image -> organized pcl::PointCloud<pcl::PointXYZ>.
 */
#pragma once

#include <pcl_simplex/io/cyberware_echo.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace pcl_simplex {
namespace io {

/** \brief Builds an organized cloud: one row per latitude, one column per longitude.
 *
 * Voids become NaN points, `is_dense` is false, `sensor_origin_` is echoSensorOrigin()
 * (on the cylinder axis for cylindrical data), `sensor_orientation_` is the identity.
 * \param[in] image decoded echo grid
 * \param[out] cloud width = image.cols, height = image.rows
 */
void
echoToPointCloud(const EchoRangeImage& image, pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief readEchoFile() followed by echoToPointCloud().
 * \throw FileError, FormatError
 */
void
loadCyberwareEchoFile(const std::string& path,
                      pcl::PointCloud<pcl::PointXYZ>& cloud,
                      const EchoReadOptions& options = {});

} // namespace io
} // namespace pcl_simplex
