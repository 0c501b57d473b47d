#include <pcl_simplex/eval/mesh_loading.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_lib_io.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>

namespace pcl_simplex {
namespace eval {

namespace {

void
setError(std::string* error, const std::string& message)
{
  if (error)
    *error = message;
}

std::string
lowerExtension(const std::string& path)
{
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return std::string();
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool
startsWithPlyMagic(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {0, 0, 0, 0};
  in.read(magic, 4);
  return in.gcount() == 4 && magic[0] == 'p' && magic[1] == 'l' && magic[2] == 'y' &&
         (magic[3] == '\n' || magic[3] == '\r');
}

bool
isEmptyFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  return in.good() && in.tellg() == std::streampos(0);
}

bool
readable(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return in.good();
}

double
readNumber(const std::uint8_t* p, std::uint8_t type)
{
  switch (type) {
  case pcl::PCLPointField::INT8: {
    std::int8_t v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  case pcl::PCLPointField::UINT8: {
    std::uint8_t v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  case pcl::PCLPointField::INT16: {
    std::int16_t v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  case pcl::PCLPointField::UINT16: {
    std::uint16_t v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  case pcl::PCLPointField::INT32: {
    std::int32_t v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  case pcl::PCLPointField::UINT32: {
    std::uint32_t v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  case pcl::PCLPointField::INT64: {
    std::int64_t v;
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  }
  case pcl::PCLPointField::UINT64: {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  }
  case pcl::PCLPointField::FLOAT32: {
    float v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  case pcl::PCLPointField::FLOAT64: {
    double v;
    std::memcpy(&v, p, sizeof(v));
    return v;
  }
  default:
    return std::numeric_limits<double>::quiet_NaN();
  }
}

} // namespace

bool
pointsFromCloud(const pcl::PCLPointCloud2& cloud, std::vector<Vec3>& points, std::string* error)
{
  const pcl::PCLPointField* fields[3] = {nullptr, nullptr, nullptr};
  const char* names[3] = {"x", "y", "z"};
  for (const auto& f : cloud.fields)
    for (int k = 0; k < 3; ++k)
      if (f.name == names[k])
        fields[k] = &f;
  for (int k = 0; k < 3; ++k) {
    if (!fields[k]) {
      setError(error, std::string("the point data has no '") + names[k] + "' field");
      return false;
    }
    const std::size_t size = pcl::getFieldSize(fields[k]->datatype);
    if (size == 0 || fields[k]->offset + size > cloud.point_step) {
      setError(error, std::string("the '") + names[k] + "' field does not fit in a point");
      return false;
    }
  }
  const std::size_t width = cloud.width, height = cloud.height;
  const std::size_t n = width * height;
  if (n > 0 && cloud.data.size() < (height - 1) * static_cast<std::size_t>(cloud.row_step) + width * cloud.point_step) {
    setError(error, "the point data is shorter than its rows");
    return false;
  }
  points.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* base = cloud.data.data() + (i / width) * cloud.row_step + (i % width) * cloud.point_step;
    for (int k = 0; k < 3; ++k)
      points[i][k] = readNumber(base + fields[k]->offset, fields[k]->datatype);
  }
  return true;
}

bool
fromPolygonMesh(const pcl::PolygonMesh& polygon_mesh, TriangleMesh& mesh, MeshLoadInfo* info,
                std::string* error)
{
  MeshLoadInfo local;
  mesh = TriangleMesh();
  if (!pointsFromCloud(polygon_mesh.cloud, mesh.points, error))
    return false;
  const std::size_t n = mesh.points.size();
  local.polygons = polygon_mesh.polygons.size();
  mesh.triangles.reserve(polygon_mesh.polygons.size());
  for (const auto& poly : polygon_mesh.polygons) {
    const auto& v = poly.vertices;
    bool ok = v.size() >= 3;
    for (std::size_t i = 0; ok && i < v.size(); ++i)
      ok = v[i] >= 0 && static_cast<std::size_t>(v[i]) < n;
    if (!ok) {
      ++local.skipped_polygons;
      continue;
    }
    if (v.size() > 3)
      ++local.fan_triangulated;
    for (std::size_t i = 1; i + 1 < v.size(); ++i)
      mesh.triangles.push_back({{static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[i]),
                                 static_cast<std::uint32_t>(v[i + 1])}});
  }
  if (info)
    *info = local;
  return true;
}

namespace {

/** Object File Format (ASCII "OFF", the format of the shared topology references; neither PCL nor
  * VTK reads it): header, counts, vertices, then faces as "n i0 .. i(n-1)", fanned into triangles. */
bool
readOff(const std::string& path, TriangleMesh& mesh, std::string& error)
{
  std::ifstream in(path);
  std::string magic;
  in >> magic;
  if (magic != "OFF") {
    error = "not an OFF file (first word '" + magic + "', expected OFF)";
    return false;
  }
  long nv = -1, nf = -1, ne = -1;
  in >> nv >> nf >> ne;
  if (!in || nv < 0 || nf < 0) {
    error = "unreadable vertex and face counts";
    return false;
  }
  mesh = TriangleMesh();
  mesh.points.resize(static_cast<std::size_t>(nv));
  for (auto& p : mesh.points)
    if (!(in >> p.x >> p.y >> p.z)) {
      error = "truncated: fewer than " + std::to_string(nv) + " vertices";
      return false;
    }
  for (long f = 0; f < nf; ++f) {
    long n = 0;
    if (!(in >> n) || n < 3) {
      error = "face " + std::to_string(f) + " is missing or has fewer than 3 vertices";
      return false;
    }
    std::vector<long> idx(static_cast<std::size_t>(n));
    for (long& i : idx)
      if (!(in >> i) || i < 0 || i >= nv) {
        error = "face " + std::to_string(f) + " has a missing or out-of-range vertex index";
        return false;
      }
    for (long k = 1; k + 1 < n; ++k)
      mesh.triangles.push_back({static_cast<std::uint32_t>(idx[0]), static_cast<std::uint32_t>(idx[static_cast<std::size_t>(k)]),
                                static_cast<std::uint32_t>(idx[static_cast<std::size_t>(k) + 1])});
    std::string rest;
    std::getline(in, rest); // optional colour values
  }
  return true;
}

} // namespace

bool
loadMesh(const std::string& path, TriangleMesh& mesh, std::string* error, bool weld,
         MeshLoadInfo* info)
{
  if (!readable(path)) {
    setError(error, "cannot open '" + path + "'");
    return false;
  }
  if (isEmptyFile(path)) {
    setError(error, "'" + path + "' is empty");
    return false;
  }
  const std::string ext = lowerExtension(path);
  pcl::PolygonMesh polygon_mesh;
  bool loaded = false;
  if (ext == ".ply") {
    loaded = pcl::io::loadPLYFile(path, polygon_mesh) >= 0;
    if (!loaded && startsWithPlyMagic(path)) {
      // A PLY variant PCL's reader rejects: try VTK's reader.
      polygon_mesh = pcl::PolygonMesh();
      loaded = pcl::io::loadPolygonFilePLY(path, polygon_mesh) > 0;
    }
  }
  else if (ext == ".obj")
    loaded = pcl::io::loadOBJFile(path, polygon_mesh) >= 0; // PCL's reader keeps "nan" (VTK's reads a number)
  else if (ext == ".off") {
    std::string off_error;
    if (!readOff(path, mesh, off_error)) {
      setError(error, "'" + path + "': " + off_error);
      return false;
    }
    MeshLoadInfo local;
    if (weld)
      local.merged_vertices = weldDuplicateVertices(mesh);
    if (info)
      *info = local;
    if (mesh.triangles.empty()) {
      setError(error, "'" + path + "' holds no triangle");
      return false;
    }
    if (!isValidMesh(mesh)) {
      setError(error, "'" + path + "' has non-finite vertex coordinates or indices out of range");
      return false;
    }
    return true;
  }
  else if (ext == ".vtk")
    loaded = pcl::io::loadPolygonFileVTK(path, polygon_mesh) > 0;
  else if (ext == ".stl")
    loaded = pcl::io::loadPolygonFileSTL(path, polygon_mesh) > 0;
  else {
    setError(error, "unsupported mesh format '" + ext + "' of '" + path +
                        "' (use .ply, .obj, .off, .vtk or .stl)");
    return false;
  }
  if (!loaded) {
    setError(error, "cannot read a mesh from '" + path + "'");
    return false;
  }
  MeshLoadInfo local;
  if (!fromPolygonMesh(polygon_mesh, mesh, &local, error)) {
    if (error)
      *error = "'" + path + "': " + *error;
    return false;
  }
  if (weld)
    local.merged_vertices = weldDuplicateVertices(mesh);
  if (info)
    *info = local;
  if (mesh.triangles.empty()) {
    setError(error, "'" + path + "' holds no triangle");
    return false;
  }
  if (!isValidMesh(mesh)) {
    setError(error, "'" + path + "' has non-finite vertex coordinates");
    return false;
  }
  return true;
}

bool
loadPoints(const std::string& path, std::vector<Vec3>& points, std::string* error)
{
  if (!readable(path)) {
    setError(error, "cannot open '" + path + "'");
    return false;
  }
  if (isEmptyFile(path)) {
    setError(error, "'" + path + "' is empty");
    return false;
  }
  const std::string ext = lowerExtension(path);
  pcl::PCLPointCloud2 cloud;
  int status = -1;
  if (ext == ".pcd")
    status = pcl::io::loadPCDFile(path, cloud);
  else if (ext == ".ply")
    status = pcl::io::loadPLYFile(path, cloud);
  else {
    setError(error, "unsupported point cloud format '" + ext + "' of '" + path +
                        "' (use .pcd or .ply)");
    return false;
  }
  if (status < 0) {
    setError(error, "cannot read a point cloud from '" + path + "'");
    return false;
  }
  if (!pointsFromCloud(cloud, points, error)) {
    if (error)
      *error = "'" + path + "': " + *error;
    return false;
  }
  if (points.empty()) {
    setError(error, "'" + path + "' holds no point");
    return false;
  }
  return true;
}

} // namespace eval
} // namespace pcl_simplex
