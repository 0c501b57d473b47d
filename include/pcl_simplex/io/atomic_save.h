/**
 * \file atomic_save.h
 * \brief Writes a cloud as .pcd or .ply (chosen by extension) without ever leaving a
 *        partial output: the data goes to a temporary file in the destination folder,
 *        which is then renamed over the destination.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace pcl_simplex {
namespace io {

/** \brief Output file formats known to saveCloudAtomic(). */
enum class CloudFileFormat
{
  PCD,
  PLY
};

/** \brief Format from the (case-insensitive) extension of \a path.
 * \throw ParameterError if it is neither .pcd nor .ply
 */
CloudFileFormat
cloudFileFormat(const std::string& path);

/** \brief Saves \a cloud to \a path atomically (temporary file + rename).
 * \param[in] path destination, .pcd or .ply
 * \param[in] cloud points to write (organized clouds stay organized)
 * \param[in] binary binary PCD / binary little-endian PLY instead of ASCII
 * \throw ParameterError (bad extension), FileError (write or rename failed); on error the
 *        destination is untouched and no temporary file is left.
 */
void
saveCloudAtomic(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud, bool binary);

/** \brief As above, for points with normals. */
void
saveCloudAtomic(const std::string& path,
                const pcl::PointCloud<pcl::PointNormal>& cloud,
                bool binary);

} // namespace io
} // namespace pcl_simplex
