/** \file tool_io.h
 *  \brief Shared helpers of the pcl_simplex tools: cloud loading and atomic mesh writing. */
#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>

#include <string>

namespace pcl_simplex::tools {

/** \brief Lower-case extension of path, with the dot (".pcd"), or "". */
std::string extension(const std::string& path);

/** \brief Load a .pcd or .ply point cloud; false (with a printed error) on failure. */
bool loadCloud(const std::string& path, pcl::PCLPointCloud2& cloud);

/** \brief Load a .ply, .vtk or .obj polygon mesh; false (with a printed error) on failure. */
bool loadMesh(const std::string& path, pcl::PolygonMesh& mesh);

/** \brief Write mesh as .ply (binary), .vtk or .obj to a temporary file beside path, then rename it
  *  into place, so an interrupted run never leaves a half-written output. */
bool saveMeshAtomically(const std::string& path, const pcl::PolygonMesh& mesh);

} // namespace pcl_simplex::tools
