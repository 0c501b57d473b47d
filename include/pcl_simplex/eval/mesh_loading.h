/**
 * \file mesh_loading.h
 * \brief Read meshes and point clouds with PCL's readers into the core's TriangleMesh and Vec3
 * (the only part of the evaluation library that needs PCL: target pcl_simplex_eval_io).
 */
#pragma once

#include <pcl_simplex/core/triangle_mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
struct PolygonMesh;
struct PCLPointCloud2;
} // namespace pcl

namespace pcl_simplex {
namespace eval {

/** \brief Counts gathered while converting a pcl::PolygonMesh. */
struct MeshLoadInfo
{
  std::size_t polygons = 0;             ///< polygons in the input
  std::size_t fan_triangulated = 0;     ///< polygons with more than 3 vertices (split as a fan)
  std::size_t skipped_polygons = 0;     ///< fewer than 3 vertices or an out-of-range index
  std::size_t merged_vertices = 0;      ///< duplicates merged by weldDuplicateVertices()
};

/** \brief The number at p of a PCLPointField datatype (INT8 ... FLOAT64; NaN for an unknown type). */
double readFieldNumber(const std::uint8_t* p, std::uint8_t datatype);

/** \brief x, y, z of every point of a PCLPointCloud2 (any numeric field type, exact for
 * float32/float64). \return false (with error) when a coordinate field is missing. */
bool
pointsFromCloud(const pcl::PCLPointCloud2& cloud, std::vector<Vec3>& points,
                std::string* error = nullptr);

/** \brief Convert a pcl::PolygonMesh, triangulating polygons with n > 3 vertices as a fan
 * (v0, v_i, v_i+1). Polygons with fewer than 3 vertices or bad indices are skipped. */
bool
fromPolygonMesh(const pcl::PolygonMesh& polygon_mesh, TriangleMesh& mesh,
                MeshLoadInfo* info = nullptr, std::string* error = nullptr);

/** \brief Load a .ply (PCL's PLY reader, VTK as fallback), .obj (PCL's reader, which keeps a
 * "nan" coordinate so that it is refused), .off (ASCII Object File Format, read here: neither PCL
 * nor VTK reads it), .vtk or .stl (VTK readers), .g or .byu (ASCII Movie.BYU, read here, the
 * format of some of VTK's example meshes) mesh; non-finite vertices are refused. A .ply whose header
 * declares a "tristrips" element (ASCII or binary), which PCL's and VTK's readers
 * ignore, is read here: strips restart at a negative index, every other triangle of a strip is
 * flipped to keep one orientation, triangles with a repeated index are dropped.
 * \param[in] weld merge vertices with identical coordinates (needed for unwelded formats such as
 * STL; changes nothing on a clean indexed mesh)
 * \return false (with error) when the file cannot be read or holds no triangle */
bool
loadMesh(const std::string& path, TriangleMesh& mesh, std::string* error = nullptr,
         bool weld = true, MeshLoadInfo* info = nullptr);

/** \brief Load the x, y, z of a .pcd or .ply point cloud (the vertices of a .ply mesh).
 * \return false (with error) when the file cannot be read or holds no point */
bool
loadPoints(const std::string& path, std::vector<Vec3>& points, std::string* error = nullptr);

} // namespace eval
} // namespace pcl_simplex
