// The tools' shared loaders (tools/tool_io): inputs that crashed PCL's PCD reader, coordinates of
// any numeric type, meshes with non-finite vertices, atomic writing.
#include "tool_io.h"
#include "tool_test_util.h"

#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

class ToolIo : public pcl_simplex::test::ToolDir
{
protected:
  std::string
  write(const std::string& name, const std::string& bytes)
  {
    std::ofstream(path(name), std::ios::binary) << bytes;
    return path(name);
  }
};

const char* const kHeader3 = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\n";

/** Binary PCD with fields x y z of one type (size bytes, PCL type letter), 3 points. */
template <typename T>
std::string
binaryPcd(char type, const std::vector<T>& xyz, unsigned width = 3, unsigned height = 1)
{
  const std::size_t n = xyz.size() / 3;
  std::string s = kHeader3;
  const std::string size = std::to_string(sizeof(T));
  s += "SIZE " + size + " " + size + " " + size + "\n";
  s += std::string("TYPE ") + type + " " + type + " " + type + "\nCOUNT 1 1 1\n";
  s += "WIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
       "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA binary\n";
  s.append(reinterpret_cast<const char*>(xyz.data()), xyz.size() * sizeof(T));
  return s;
}

} // namespace

TEST_F(ToolIo, UnreadableCloudsAreRefusedWithoutCrashing)
{
  pcl::PCLPointCloud2 blob;
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("empty.pcd", ""), blob)); // SIGSEGV in PCL before
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("blank.pcd", "\n"), blob)); // SIGSEGV in PCL before
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("spaces.pcd", "   \n\n  \n"), blob));
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("text.pcd", "hello world\n"), blob));
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("empty.ply", ""), blob));
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("none.pcd", std::string(kHeader3) +
                                                                 "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\n"
                                                                 "HEIGHT 1\nPOINTS 0\nDATA ascii\n"),
                                             blob));
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("short.pcd", std::string(kHeader3) +
                                                                  "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\n"
                                                                  "HEIGHT 1\nPOINTS 3\nDATA binary\n"),
                                             blob));
  EXPECT_FALSE(pcl_simplex::tools::loadCloud((dir_ / "missing.pcd").string(), blob));
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(write("cloud.xyz", "1 2 3\n"), blob));
  EXPECT_FALSE(pcl_simplex::tools::loadCloud(dir_.string(), blob)); // a folder
}

TEST_F(ToolIo, CoordinatesOfAnyNumericType)
{
  const std::vector<double> d = {1.25, -2.5, 3.0, 1e-3, 2e3, -7.0, 0.5, 0.25, 0.125};
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_TRUE(pcl_simplex::tools::loadPointXYZ(write("double.pcd", binaryPcd('F', d)), cloud));
  ASSERT_EQ(cloud.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(cloud[i].x, static_cast<float>(d[3 * i]));
    EXPECT_FLOAT_EQ(cloud[i].y, static_cast<float>(d[3 * i + 1]));
    EXPECT_FLOAT_EQ(cloud[i].z, static_cast<float>(d[3 * i + 2]));
  }
  const std::vector<std::int16_t> s = {1, -2, 3, 400, 500, -600, 7, 8, 9};
  ASSERT_TRUE(pcl_simplex::tools::loadPointXYZ(write("int16.pcd", binaryPcd('I', s)), cloud));
  EXPECT_EQ(cloud[1].z, -600.f);
  const std::vector<std::uint8_t> u = {1, 2, 3, 4, 5, 6, 250, 251, 252};
  ASSERT_TRUE(pcl_simplex::tools::loadPointXYZ(write("uint8.pcd", binaryPcd('U', u)), cloud));
  EXPECT_EQ(cloud[2].x, 250.f);
  // An organized double cloud keeps its grid.
  const std::vector<double> grid = {0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1, 2, 0, 1, 2, 1, 1};
  ASSERT_TRUE(pcl_simplex::tools::loadPointXYZ(write("grid.pcd", binaryPcd('F', grid, 3, 2)), cloud));
  EXPECT_EQ(cloud.width, 3u);
  EXPECT_EQ(cloud.height, 2u);
  EXPECT_TRUE(cloud.isOrganized());
  EXPECT_EQ(cloud.at(2, 1).x, 2.f);
  // No z field.
  EXPECT_FALSE(pcl_simplex::tools::loadPointXYZ(
    write("xy.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
                    "POINTS 1\nDATA ascii\n1 2\n"),
    cloud));
}

TEST_F(ToolIo, NormalsOfAnyNumericType)
{
  const std::string pcd = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\n"
                          "SIZE 8 8 8 8 8 8\nTYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
                          "DATA ascii\n1 2 3 0 0 1\n4 5 6 1 0 0\n";
  pcl::PCLPointCloud2 blob;
  ASSERT_TRUE(pcl_simplex::tools::loadCloud(write("normals.pcd", pcd), blob));
  pcl::PointCloud<pcl::PointNormal> cloud;
  bool has_normals = false;
  std::string error;
  ASSERT_TRUE(pcl_simplex::tools::toPointNormal(blob, cloud, has_normals, error)) << error;
  ASSERT_TRUE(has_normals);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud[1].x, 4.f);
  EXPECT_EQ(cloud[0].normal_z, 1.f);
  EXPECT_EQ(cloud[1].normal_x, 1.f);
  ASSERT_TRUE(pcl_simplex::tools::loadCloud(write("plain.pcd", binaryPcd('F', std::vector<double>(9, 1.0))), blob));
  ASSERT_TRUE(pcl_simplex::tools::toPointNormal(blob, cloud, has_normals, error)) << error;
  EXPECT_FALSE(has_normals);
  EXPECT_TRUE(std::isnan(cloud[0].normal_x));
}

TEST_F(ToolIo, MeshesWithNonFiniteVerticesAreRefused)
{
  const std::string tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  pcl::PolygonMesh mesh;
  ASSERT_TRUE(pcl_simplex::tools::loadMesh(write("tetra.obj", tetra), mesh));
  EXPECT_EQ(mesh.polygons.size(), 4u);
  EXPECT_FALSE(pcl_simplex::tools::loadMesh(write("nan.obj", "v nan nan nan\n" + tetra.substr(8)), mesh));
  EXPECT_FALSE(pcl_simplex::tools::loadMesh(write("inf.obj", "v 0 inf 0\n" + tetra.substr(8)), mesh));
  const std::string ply_nan = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                              "end_header\n0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n";
  EXPECT_FALSE(pcl_simplex::tools::loadMesh(write("nan.ply", ply_nan), mesh));
  EXPECT_FALSE(pcl_simplex::tools::loadMesh(write("empty.obj", ""), mesh));
  EXPECT_FALSE(pcl_simplex::tools::loadMesh(write("tetra.stl", tetra), mesh));
}

TEST_F(ToolIo, MeshesAreWrittenAtomically)
{
  pcl::PolygonMesh mesh;
  ASSERT_TRUE(pcl_simplex::tools::loadMesh(
    write("tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n"), mesh));
  for (const char* name : {"out.ply", "out.vtk", "out.obj"}) {
    ASSERT_TRUE(pcl_simplex::tools::saveMeshAtomically((dir_ / name).string(), mesh)) << name;
    pcl::PolygonMesh back;
    ASSERT_TRUE(pcl_simplex::tools::loadMesh((dir_ / name).string(), back)) << name;
    EXPECT_EQ(back.polygons.size(), 4u) << name;
  }
  EXPECT_FALSE(pcl_simplex::tools::saveMeshAtomically((dir_ / "missing" / "out.ply").string(), mesh));
  EXPECT_FALSE(pcl_simplex::tools::saveMeshAtomically((dir_ / "out.stl").string(), mesh));
  EXPECT_TRUE(leftovers({"tetra.obj", "out.ply", "out.vtk", "out.obj"}).empty()); // no temporary file
}
