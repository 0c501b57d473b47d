/** \file tool_io.h
 *  \brief Shared helpers of the pcl_simplex tools: argument parsing with pcl::console output,
 *         cloud and mesh loading (one guarded loader for every tool), atomic mesh writing. */
#pragma once

#include "options.h"

#include <pcl_simplex/eval/mesh_loading.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl_simplex {
namespace tools {

/** \brief Parse argv with table, printing the help (-h) or the error with pcl::console; when the
 *  tool goes on, install the interruption handler (interrupt::install).
 * \return -1 when the tool goes on, else the exit code: 0 after -h, 1 on bad arguments */
int parseArguments(OptionTable& table, int argc, char** argv, std::vector<std::string>& positional);

/** \brief Lower-case extension of path, with the dot (".pcd"), or "". */
std::string extension(const std::string& path);

/** \brief Load a .pcd or .ply point cloud with pcl::io. Refused with a printed error (never a crash
 *  inside PCL's reader): an unreadable or empty (0-byte) file, a .pcd without a readable header
 *  declaring FIELDS, a malformed or truncated body, a cloud without points.
 * \param[out] origin the sensor origin of the file (optional) */
bool loadCloud(const std::string& path, pcl::PCLPointCloud2& cloud, Eigen::Vector4f* origin = nullptr);

/** \brief x, y, z of a cloud whose coordinate fields have any numeric type (float32/float64, signed
 *  or unsigned integers: PCD `SIZE 8 TYPE F`, `TYPE I/U`), read by eval::pointsFromCloud, as
 *  PointXYZ; width and height (organized clouds) are kept.
 * \return false (error set) when a coordinate field is missing or the data is short */
bool toPointXYZ(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error);

/** \brief As toPointXYZ, plus normal_x, normal_y, normal_z of any numeric type (NaN where the
 *  cloud has no normal fields). \param[out] has_normals whether the three normal fields exist */
bool toPointNormal(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointNormal>& cloud, bool& has_normals,
                   std::string& error);

/** \brief loadCloud() then toPointXYZ(); false (with a printed error) on failure. */
bool loadPointXYZ(const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief Load a .ply, .vtk or .obj polygon mesh; false (with a printed error) on failure: an
 *  unreadable or empty file, no polygon, a vertex index out of range, or a vertex with a
 *  non-finite coordinate (an OBJ "v nan nan nan" line). */
bool loadMesh(const std::string& path, pcl::PolygonMesh& mesh);

/** \brief eval::loadMesh (the evaluation's loader: PLY, OBJ, VTK, STL), except that an .obj must also
 *  pass loadMesh() above: VTK's OBJ reader, which eval::loadMesh uses, reads "v nan nan nan" as a
 *  finite vertex. false with a printed error. */
bool loadEvalMesh(const std::string& path, TriangleMesh& mesh, bool weld = true, eval::MeshLoadInfo* info = nullptr);

/** \brief Write mesh as .ply (binary), .vtk or .obj to a temporary file beside path, then rename it
  *  into place, so an interrupted run never leaves a half-written output (the temporary file is
  *  registered with interrupt::addFile while it exists). */
bool saveMeshAtomically(const std::string& path, const pcl::PolygonMesh& mesh);

/** \brief Name of the temporary file saveMeshAtomically(path) uses in process pid. */
std::string temporaryMeshPath(const std::string& path, long pid);

} // namespace tools
} // namespace pcl_simplex
