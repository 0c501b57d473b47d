#include <pcl_simplex/eval/mesh_loading.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/PolygonMesh.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/io/vtk_lib_io.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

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


} // namespace

double
readFieldNumber(const std::uint8_t* p, std::uint8_t type)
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
      points[i][k] = readFieldNumber(base + fields[k]->offset, fields[k]->datatype);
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

/** mesh = nv vertices read as "x y z" from in; false (with error) when the file ends before. */
bool
readAsciiVertices(std::istream& in, long long nv, TriangleMesh& mesh, std::string& error)
{
  mesh = TriangleMesh();
  mesh.points.resize(static_cast<std::size_t>(nv));
  for (auto& p : mesh.points)
    if (!(in >> p.x >> p.y >> p.z)) {
      error = "truncated: fewer than " + std::to_string(nv) + " vertices";
      return false;
    }
  return true;
}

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
  if (!readAsciiVertices(in, nv, mesh, error))
    return false;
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

/** How the data of a PLY file is stored. */
enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct PlyProperty
{
  std::string name;
  std::string type;       ///< scalar type, or the item type of a list
  std::string count_type; ///< empty for a scalar
};

struct PlyElement
{
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader
{
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::streampos data_start = 0;
};

/** Size in bytes of a PLY scalar type name (both spellings: "float" and "float32"), 0 if unknown. */
std::size_t
plyTypeSize(const std::string& t)
{
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8")
    return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16")
    return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64")
    return 8;
  return 0;
}

/** Reads the header of a PLY file (elements, their counts and properties, the data offset); false
 * (with error) if it is not a PLY header or names an unknown type. */
bool
readPlyHeader(std::istream& in, PlyHeader& header, std::string& error)
{
  std::string line;
  if (!std::getline(in, line) || line.substr(0, 3) != "ply") {
    error = "not a PLY file";
    return false;
  }
  bool have_format = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string f;
      words >> f;
      if (f == "ascii")
        header.format = PlyFormat::Ascii;
      else if (f == "binary_little_endian")
        header.format = PlyFormat::BinaryLittle;
      else if (f == "binary_big_endian")
        header.format = PlyFormat::BinaryBig;
      else {
        error = "unknown PLY format '" + f + "'";
        return false;
      }
      have_format = true;
    }
    else if (key == "element") {
      PlyElement e;
      long long count = -1;
      words >> e.name >> count;
      if (e.name.empty() || count < 0) {
        error = "bad element line '" + line + "'";
        return false;
      }
      e.count = static_cast<std::size_t>(count);
      header.elements.push_back(e);
    }
    else if (key == "property") {
      if (header.elements.empty()) {
        error = "property before any element";
        return false;
      }
      PlyProperty prop;
      std::string t;
      words >> t;
      if (t == "list")
        words >> prop.count_type >> prop.type >> prop.name;
      else {
        prop.type = t;
        words >> prop.name;
      }
      if (prop.name.empty() || plyTypeSize(prop.type) == 0 ||
          (!prop.count_type.empty() && plyTypeSize(prop.count_type) == 0)) {
        error = "bad property line '" + line + "'";
        return false;
      }
      header.elements.back().properties.push_back(prop);
    }
    else if (key == "end_header") {
      if (!have_format) {
        error = "no format line";
        return false;
      }
      header.data_start = in.tellg();
      return true;
    }
    // comment, obj_info and unknown lines are ignored
  }
  error = "no end_header";
  return false;
}

/** Reads one value of PLY type t (binary or ASCII); false at the end of the data. */
bool
readPlyValue(std::istream& in, PlyFormat format, const std::string& t, double& value)
{
  if (format == PlyFormat::Ascii) {
    std::string word;
    if (!(in >> word))
      return false;
    char* end = nullptr;
    value = std::strtod(word.c_str(), &end);
    return end != word.c_str() && *end == '\0';
  }
  const std::size_t n = plyTypeSize(t);
  std::uint8_t bytes[8];
  if (!in.read(reinterpret_cast<char*>(bytes), static_cast<std::streamsize>(n)))
    return false;
  if (format == PlyFormat::BinaryBig)
    std::reverse(bytes, bytes + n);
  std::uint8_t type = pcl::PCLPointField::FLOAT64;
  if (t == "char" || t == "int8")
    type = pcl::PCLPointField::INT8;
  else if (t == "uchar" || t == "uint8")
    type = pcl::PCLPointField::UINT8;
  else if (t == "short" || t == "int16")
    type = pcl::PCLPointField::INT16;
  else if (t == "ushort" || t == "uint16")
    type = pcl::PCLPointField::UINT16;
  else if (t == "int" || t == "int32")
    type = pcl::PCLPointField::INT32;
  else if (t == "uint" || t == "uint32")
    type = pcl::PCLPointField::UINT32;
  else if (t == "float" || t == "float32")
    type = pcl::PCLPointField::FLOAT32;
  value = readFieldNumber(bytes, type); // little-endian host (x86, arm64)
  return true;
}

bool
hasElement(const PlyHeader& header, const std::string& name)
{
  return std::any_of(header.elements.begin(), header.elements.end(),
                     [&](const PlyElement& e) { return e.name == name; });
}

/** Triangles of a triangle strip (-1, or any negative index, restarts it): triangle k of a strip
 * is (s_k, s_k+1, s_k+2) for even k and (s_k+1, s_k, s_k+2) for odd k, so that every triangle has
 * the orientation of the first; triangles with a repeated index (the degenerate ones strips use
 * to turn) are dropped. */
void
appendStrip(const std::vector<long long>& strip, std::vector<std::array<std::uint32_t, 3>>& triangles)
{
  for (std::size_t k = 0; k + 2 < strip.size(); ++k) {
    const auto a = static_cast<std::uint32_t>(strip[k]), b = static_cast<std::uint32_t>(strip[k + 1]),
               c = static_cast<std::uint32_t>(strip[k + 2]);
    if (a == b || b == c || a == c)
      continue;
    triangles.push_back(k % 2 == 0 ? std::array<std::uint32_t, 3>{{a, b, c}} : std::array<std::uint32_t, 3>{{b, a, c}});
  }
}

/** A PLY file whose faces are (also) given as "element tristrips" with a "vertex_indices" list
 * (often one long strip for the whole mesh). PCL's and VTK's PLY readers ignore that
 * element. Reads vertex x, y, z, the triangles of "face" lists (fanned) and of the strips. */
bool
readPlyWithStrips(const std::string& path, TriangleMesh& mesh, std::string& error)
{
  std::ifstream in(path, std::ios::binary);
  PlyHeader header;
  if (!readPlyHeader(in, header, error))
    return false;
  in.seekg(header.data_start);
  mesh = TriangleMesh();
  std::size_t vertices = 0;
  for (const PlyElement& e : header.elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face", is_strip = e.name == "tristrips";
    int xyz[3] = {-1, -1, -1};
    int indices = -1;
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      for (int k = 0; k < 3; ++k)
        if (is_vertex && prop.count_type.empty() && prop.name == std::string(1, static_cast<char>('x' + k)))
          xyz[k] = static_cast<int>(p);
      if ((is_face || is_strip) && !prop.count_type.empty() &&
          (prop.name == "vertex_indices" || prop.name == "vertex_index"))
        indices = static_cast<int>(p);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)) {
      error = "the vertex element has no x, y, z";
      return false;
    }
    if (is_vertex) {
      vertices = e.count;
      mesh.points.resize(vertices);
    }
    std::vector<long long> list;
    for (std::size_t i = 0; i < e.count; ++i)
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        double v = 0.0;
        if (prop.count_type.empty()) {
          if (!readPlyValue(in, header.format, prop.type, v)) {
            error = "truncated " + e.name + " data";
            return false;
          }
          for (int k = 0; k < 3; ++k)
            if (is_vertex && static_cast<int>(p) == xyz[k])
              mesh.points[i][k] = v;
          continue;
        }
        double count = 0.0;
        if (!readPlyValue(in, header.format, prop.count_type, count) || !(count >= 0.0) || count > 1e10) {
          error = "truncated or bad list in the " + e.name + " data";
          return false;
        }
        const bool keep = static_cast<int>(p) == indices;
        list.clear();
        for (std::size_t j = 0; j < static_cast<std::size_t>(count); ++j) {
          if (!readPlyValue(in, header.format, prop.type, v)) {
            error = "truncated " + e.name + " data";
            return false;
          }
          if (!keep)
            continue;
          if (!(v < static_cast<double>(vertices)) || (is_face && v < 0.0)) {
            error = e.name + " " + std::to_string(i) + " has a vertex index out of range";
            return false;
          }
          list.push_back(static_cast<long long>(v));
        }
        if (!keep)
          continue;
        if (is_face)
          for (std::size_t k = 1; k + 1 < list.size(); ++k)
            mesh.triangles.push_back({{static_cast<std::uint32_t>(list[0]), static_cast<std::uint32_t>(list[k]),
                                       static_cast<std::uint32_t>(list[k + 1])}});
        else {
          std::vector<long long> strip;
          for (const long long idx : list) {
            if (idx < 0) {
              appendStrip(strip, mesh.triangles);
              strip.clear();
            }
            else
              strip.push_back(idx);
          }
          appendStrip(strip, mesh.triangles);
        }
      }
  }
  return true;
}

/** Movie.BYU: "nparts nverts npolys nedges", nparts "first last" pairs, 3 x nverts
 * coordinates, then the polygons as 1-based vertex indices, the last one of each negated; fanned. */
bool
readByu(const std::string& path, TriangleMesh& mesh, std::string& error)
{
  std::ifstream in(path);
  long long parts = -1, nv = -1, np = -1, ne = -1;
  if (!(in >> parts >> nv >> np >> ne) || parts < 1 || nv < 1 || np < 0 || ne < 0) {
    error = "not a BYU file (bad counts 'nparts nverts npolys nedges')";
    return false;
  }
  for (long long i = 0; i < 2 * parts; ++i) {
    long long range = 0;
    if (!(in >> range)) {
      error = "truncated part table";
      return false;
    }
  }
  if (!readAsciiVertices(in, nv, mesh, error))
    return false;
  std::vector<long long> poly;
  long long polygons = 0;
  long long idx = 0;
  while (polygons < np && in >> idx) {
    const long long v = idx < 0 ? -idx : idx;
    if (v < 1 || v > nv) {
      error = "polygon " + std::to_string(polygons) + " has a vertex index out of range";
      return false;
    }
    poly.push_back(v - 1);
    if (idx < 0) {
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        mesh.triangles.push_back({{static_cast<std::uint32_t>(poly[0]), static_cast<std::uint32_t>(poly[k]),
                                   static_cast<std::uint32_t>(poly[k + 1])}});
      poly.clear();
      ++polygons;
    }
  }
  if (polygons < np) {
    error = "truncated: " + std::to_string(polygons) + " of " + std::to_string(np) + " polygons";
    return false;
  }
  return true;
}

/** Whether a PLY header declares a "tristrips" element (read by readPlyWithStrips). */
bool
plyHasStrips(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  PlyHeader header;
  std::string error;
  return readPlyHeader(in, header, error) && hasElement(header, "tristrips");
}

/** What every reader does last: weld, count, refuse an empty or invalid mesh. */
bool
finishMesh(const std::string& path, TriangleMesh& mesh, bool weld, MeshLoadInfo local, MeshLoadInfo* info,
           std::string* error)
{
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
  // The formats read here (PCL and VTK do not read them).
  bool (*own_reader)(const std::string&, TriangleMesh&, std::string&) = nullptr;
  if (ext == ".ply" && plyHasStrips(path))
    own_reader = readPlyWithStrips;
  else if (ext == ".off")
    own_reader = readOff;
  else if (ext == ".g" || ext == ".byu")
    own_reader = readByu;
  if (own_reader) {
    std::string own_error;
    if (!own_reader(path, mesh, own_error)) {
      setError(error, "'" + path + "': " + own_error);
      return false;
    }
    return finishMesh(path, mesh, weld, MeshLoadInfo(), info, error);
  }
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
  else if (ext == ".vtk")
    loaded = pcl::io::loadPolygonFileVTK(path, polygon_mesh) > 0;
  else if (ext == ".stl")
    loaded = pcl::io::loadPolygonFileSTL(path, polygon_mesh) > 0;
  else {
    setError(error, "unsupported mesh format '" + ext + "' of '" + path +
                        "' (use .ply, .obj, .off, .vtk, .stl or .g/.byu)");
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
  return finishMesh(path, mesh, weld, local, info, error);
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
