#include "tool_io.h"

#include <pcl/console/print.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_io.h>
#include <pcl/io/vtk_lib_io.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <unistd.h>

namespace pcl_simplex::tools {

std::string
extension(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return "";
  std::string e = path.substr(dot);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

namespace {
bool
readable(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return f.good();
}
} // namespace

bool
loadCloud(const std::string& path, pcl::PCLPointCloud2& cloud)
{
  if (!readable(path)) {
    pcl::console::print_error("Cannot open input file %s\n", path.c_str());
    return false;
  }
  const std::string ext = extension(path);
  int rc = -1;
  if (ext == ".pcd")
    rc = pcl::io::loadPCDFile(path, cloud);
  else if (ext == ".ply")
    rc = pcl::io::loadPLYFile(path, cloud);
  else {
    pcl::console::print_error("Unsupported input format '%s' (expected .pcd or .ply)\n", ext.c_str());
    return false;
  }
  if (rc < 0) {
    pcl::console::print_error("Failed to read %s (truncated or malformed file?)\n", path.c_str());
    return false;
  }
  return true;
}

bool
loadMesh(const std::string& path, pcl::PolygonMesh& mesh)
{
  if (!readable(path)) {
    pcl::console::print_error("Cannot open mesh file %s\n", path.c_str());
    return false;
  }
  const std::string ext = extension(path);
  int rc = -1;
  if (ext == ".ply")
    rc = pcl::io::loadPLYFile(path, mesh);
  else if (ext == ".obj")
    rc = pcl::io::loadOBJFile(path, mesh);
  else if (ext == ".vtk")
    rc = pcl::io::loadPolygonFileVTK(path, mesh);
  else {
    pcl::console::print_error("Unsupported mesh format '%s' (expected .ply, .vtk or .obj)\n", ext.c_str());
    return false;
  }
  if (rc < 0 || mesh.polygons.empty()) {
    pcl::console::print_error("Failed to read a polygon mesh from %s\n", path.c_str());
    return false;
  }
  return true;
}

bool
saveMeshAtomically(const std::string& path, const pcl::PolygonMesh& mesh)
{
  const std::string ext = extension(path);
  if (ext != ".ply" && ext != ".vtk" && ext != ".obj") {
    pcl::console::print_error("Unsupported output format '%s' (expected .ply, .vtk or .obj)\n", ext.c_str());
    return false;
  }
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::string tmp = dir + "." + base + ".tmp" + std::to_string(::getpid()) + ext;
  int rc = -1;
  if (ext == ".ply")
    rc = pcl::io::savePLYFileBinary(tmp, mesh);
  else if (ext == ".vtk")
    rc = pcl::io::saveVTKFile(tmp, mesh, 9);
  else
    rc = pcl::io::saveOBJFile(tmp, mesh, 9);
  if (rc < 0) {
    std::remove(tmp.c_str());
    // OBJ also writes a .mtl beside it
    pcl::console::print_error("Failed to write %s\n", path.c_str());
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    pcl::console::print_error("Failed to move the output into place at %s\n", path.c_str());
    return false;
  }
  return true;
}

} // namespace pcl_simplex::tools
