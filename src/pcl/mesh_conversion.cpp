#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/mesh_conversion.h>

#include <pcl/conversions.h>
#include <pcl/point_types.h>

namespace pcl_simplex {

void
toPolygonMesh(const SimplexMesh& mesh, bool polygons, pcl::PolygonMesh& output, FaceProperty<std::uint8_t> omit_faces,
              FacePoints face_points)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  output.polygons.clear();
  if (polygons) {
    const std::vector<std::uint8_t> used = outputVertices(mesh, omit_faces);
    std::vector<std::uint32_t> index(mesh.vertexCapacity(), kInvalidIndex);
    cloud.reserve(mesh.numVertices());
    for (VertexId v : mesh.vertices()) {
      if (!used[v.idx()])
        continue;
      index[v.idx()] = static_cast<std::uint32_t>(cloud.size());
      const Vec3& p = mesh.position(v);
      cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)));
    }
    output.polygons.reserve(mesh.numSurfaceFaces());
    for (FaceId f : mesh.faces()) {
      if (!isOutputFace(mesh, f, omit_faces))
        continue;
      pcl::Vertices poly;
      for (VertexId v : mesh.faceVertices(f))
        poly.vertices.push_back(static_cast<pcl::index_t>(index[v.idx()]));
      output.polygons.push_back(std::move(poly));
    }
  }
  else {
    const TriangleMesh t = toTriangleMesh(mesh, TriangulationMode::FaceFan, nullptr, omit_faces, face_points);
    cloud.reserve(t.points.size());
    for (const Vec3& p : t.points)
      cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)));
    output.polygons.resize(t.triangles.size());
    for (std::size_t i = 0; i < t.triangles.size(); ++i)
      output.polygons[i].vertices = {static_cast<pcl::index_t>(t.triangles[i][0]),
                                     static_cast<pcl::index_t>(t.triangles[i][1]),
                                     static_cast<pcl::index_t>(t.triangles[i][2])};
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  pcl::toPCLPointCloud2(cloud, output.cloud);
}

TriangleMesh
toTriangleMesh(const pcl::PolygonMesh& mesh)
{
  bool has_xyz[3] = {false, false, false};
  for (const auto& f : mesh.cloud.fields) {
    if (f.name == "x")
      has_xyz[0] = true;
    if (f.name == "y")
      has_xyz[1] = true;
    if (f.name == "z")
      has_xyz[2] = true;
  }
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2])
    throw InvalidInputError("polygon mesh cloud has no x, y, z fields");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(mesh.cloud, cloud);
  TriangleMesh t;
  t.points.reserve(cloud.size());
  for (const auto& p : cloud)
    t.points.push_back({p.x, p.y, p.z});
  for (std::size_t k = 0; k < mesh.polygons.size(); ++k) {
    const auto& v = mesh.polygons[k].vertices;
    if (v.size() < 3)
      throw InvalidInputError("polygon " + std::to_string(k) + " has " + std::to_string(v.size()) +
                              " vertices, expected at least 3");
    for (auto i : v) {
      if (i < 0 || static_cast<std::size_t>(i) >= t.points.size())
        throw InvalidInputError("polygon " + std::to_string(k) + " uses vertex " + std::to_string(i) +
                                ", expected < " + std::to_string(t.points.size()));
      if (!isFinite(t.points[static_cast<std::size_t>(i)]))
        throw InvalidInputError("polygon " + std::to_string(k) + " uses non-finite vertex " + std::to_string(i));
    }
    for (std::size_t j = 1; j + 1 < v.size(); ++j)
      t.triangles.push_back({static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[j]),
                             static_cast<std::uint32_t>(v[j + 1])});
  }
  return t;
}

SimplexMesh
simplexMeshFromPolygonMesh(const pcl::PolygonMesh& mesh)
{
  TriangleMesh t = toTriangleMesh(mesh);
  // Drop unreferenced (possibly NaN) vertices' influence: dualOfTriangles only checks finiteness,
  // so compact the points to the referenced ones first.
  std::vector<std::uint32_t> remap(t.points.size(), kInvalidIndex);
  TriangleMesh c;
  for (auto& tri : t.triangles)
    for (auto& i : tri) {
      if (remap[i] == kInvalidIndex) {
        remap[i] = static_cast<std::uint32_t>(c.points.size());
        c.points.push_back(t.points[i]);
      }
      i = remap[i];
    }
  c.triangles = std::move(t.triangles);
  return dualOfTriangles(c);
}

} // namespace pcl_simplex
