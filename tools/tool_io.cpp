#include "tool_io.h"

#include "interrupt.h"

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_io.h>
#include <pcl/io/vtk_lib_io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <unistd.h>

namespace pcl_simplex {
namespace tools {

int
parseArguments(OptionTable& table, int argc, char** argv, std::vector<std::string>& positional)
{
  std::string error;
  switch (table.parse(argc, argv, positional, error)) {
  case OptionTable::Status::Help:
    pcl::console::print_info("%s", table.help(argv[0]).c_str());
    return 0;
  case OptionTable::Status::Error:
    pcl::console::print_error("%s\n", error.c_str());
    return 1;
  case OptionTable::Status::Ok:
    break;
  }
  interrupt::install(); // interrupted, the tool removes the temporary file it is writing
  return -1;
}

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

/** A readable, non-empty regular file; false with a printed error naming what it is. */
bool
readableNonEmpty(const std::string& path, const char* what)
{
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f.good()) {
    pcl::console::print_error("Cannot open %s %s\n", what, path.c_str());
    return false;
  }
  if (f.tellg() <= std::streampos(0)) {
    pcl::console::print_error("The %s %s is empty (0 bytes)\n", what, path.c_str());
    return false;
  }
  return true;
}

/** x, y, z of blob, or of the fields named by `names` (renamed to x, y, z for eval::pointsFromCloud). */
bool
readTriple(const pcl::PCLPointCloud2& blob, const char* const names[3], std::vector<Vec3>& out,
           std::string& error)
{
  if (names == nullptr)
    return eval::pointsFromCloud(blob, out, &error);
  pcl::PCLPointCloud2 renamed = blob;
  renamed.fields.clear();
  for (const auto& f : blob.fields)
    for (int k = 0; k < 3; ++k)
      if (f.name == names[k]) {
        pcl::PCLPointField g = f;
        g.name = std::string(1, static_cast<char>('x' + k));
        renamed.fields.push_back(g);
      }
  return eval::pointsFromCloud(renamed, out, &error);
}

bool
hasFields(const pcl::PCLPointCloud2& blob, const char* const names[3])
{
  for (int k = 0; k < 3; ++k)
    if (pcl::getFieldIndex(blob, names[k]) < 0)
      return false;
  return true;
}

} // namespace

bool
loadCloud(const std::string& path, pcl::PCLPointCloud2& cloud, Eigen::Vector4f* origin)
{
  if (!readableNonEmpty(path, "input file"))
    return false;
  const std::string ext = extension(path);
  Eigen::Vector4f o = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int rc = -1;
  if (ext == ".pcd") {
    // PCL 1.13's PCDReader::read dereferences a field that a header without FIELDS does not have
    // (a 0-byte or blank file: SIGSEGV); its readHeader tells such a file apart first.
    pcl::PCDReader reader;
    pcl::PCLPointCloud2 header;
    int version = 0, type = 0;
    unsigned int offset = 0;
    if (reader.readHeader(path, header, o, orientation, version, type, offset) < 0 || header.fields.empty()) {
      pcl::console::print_error("%s is not a PCD file: no readable header with FIELDS\n", path.c_str());
      return false;
    }
    rc = reader.read(path, cloud, o, orientation, version);
  }
  else if (ext == ".ply")
    rc = pcl::io::loadPLYFile(path, cloud, o, orientation);
  else {
    pcl::console::print_error("Unsupported input format '%s' of %s (expected .pcd or .ply)\n", ext.c_str(),
                              path.c_str());
    return false;
  }
  if (rc < 0) {
    pcl::console::print_error("Failed to read %s (truncated or malformed file?)\n", path.c_str());
    return false;
  }
  if (static_cast<std::size_t>(cloud.width) * cloud.height == 0) {
    pcl::console::print_error("%s holds no points\n", path.c_str());
    return false;
  }
  if (origin)
    *origin = o;
  return true;
}

bool
toPointXYZ(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error)
{
  std::vector<Vec3> xyz;
  if (!readTriple(blob, nullptr, xyz, error))
    return false;
  cloud.resize(xyz.size());
  bool dense = true;
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    cloud[i] = pcl::PointXYZ(static_cast<float>(xyz[i][0]), static_cast<float>(xyz[i][1]),
                             static_cast<float>(xyz[i][2]));
    dense = dense && pcl::isFinite(cloud[i]);
  }
  cloud.width = blob.width;
  cloud.height = blob.height;
  cloud.is_dense = dense;
  return true;
}

bool
toPointNormal(const pcl::PCLPointCloud2& blob, pcl::PointCloud<pcl::PointNormal>& cloud, bool& has_normals,
              std::string& error)
{
  static const char* const kNormals[3] = {"normal_x", "normal_y", "normal_z"};
  pcl::PointCloud<pcl::PointXYZ> xyz;
  if (!toPointXYZ(blob, xyz, error))
    return false;
  has_normals = hasFields(blob, kNormals);
  std::vector<Vec3> normals;
  if (has_normals && !readTriple(blob, kNormals, normals, error))
    return false;
  const Eigen::Vector3f none = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  cloud.resize(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    cloud[i].getVector3fMap() = xyz[i].getVector3fMap();
    cloud[i].getNormalVector3fMap() =
      has_normals ? Eigen::Vector3d(normals[i][0], normals[i][1], normals[i][2]).cast<float>() : none;
    cloud[i].curvature = 0.f;
  }
  cloud.width = xyz.width;
  cloud.height = xyz.height;
  cloud.is_dense = false;
  return true;
}

bool
loadPointXYZ(const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  pcl::PCLPointCloud2 blob;
  if (!loadCloud(path, blob))
    return false;
  std::string error;
  if (!toPointXYZ(blob, cloud, error)) {
    pcl::console::print_error("Cannot read the points of %s: %s\n", path.c_str(), error.c_str());
    return false;
  }
  return true;
}

bool
loadMesh(const std::string& path, pcl::PolygonMesh& mesh)
{
  if (!readableNonEmpty(path, "mesh file"))
    return false;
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
  TriangleMesh checked;
  eval::MeshLoadInfo info;
  std::string error;
  if (!eval::fromPolygonMesh(mesh, checked, &info, &error)) {
    pcl::console::print_error("Cannot read the vertices of %s: %s\n", path.c_str(), error.c_str());
    return false;
  }
  if (info.skipped_polygons > 0) {
    pcl::console::print_error("%s: %zu polygons have fewer than 3 vertices or a vertex index out of range\n",
                              path.c_str(), info.skipped_polygons);
    return false;
  }
  if (!isValidMesh(checked)) {
    pcl::console::print_error("%s: a vertex has a non-finite coordinate (nan or inf)\n", path.c_str());
    return false;
  }
  return true;
}

bool
loadEvalMesh(const std::string& path, TriangleMesh& mesh, bool weld, eval::MeshLoadInfo* info)
{
  std::string error;
  if (!eval::loadMesh(path, mesh, &error, weld, info)) {
    pcl::console::print_error("Cannot load the mesh %s: %s\n", path.c_str(), error.c_str());
    return false;
  }
  return true;
}

std::string
temporaryMeshPath(const std::string& path, long pid)
{
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + base + ".tmp" + std::to_string(pid) + extension(path);
}

bool
saveMeshAtomically(const std::string& path, const pcl::PolygonMesh& mesh)
{
  const std::string ext = extension(path);
  if (ext != ".ply" && ext != ".vtk" && ext != ".obj") {
    pcl::console::print_error("Unsupported output format '%s' (expected .ply, .vtk or .obj)\n", ext.c_str());
    return false;
  }
  const std::string tmp = temporaryMeshPath(path, static_cast<long>(::getpid()));
  const interrupt::RegisteredFile registered(tmp);
  int rc = -1;
  if (ext == ".ply")
    rc = pcl::io::savePLYFileBinary(tmp, mesh);
  else if (ext == ".vtk")
    rc = pcl::io::saveVTKFile(tmp, mesh, 9);
  else
    rc = pcl::io::saveOBJFile(tmp, mesh, 9);
  if (rc < 0) {
    std::remove(tmp.c_str());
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

} // namespace tools
} // namespace pcl_simplex
