#include <pcl_simplex/eval/evaluate.h>
#include <pcl_simplex/eval/mesh_loading.h>
#include <pcl_simplex/eval/metrics.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

using namespace pcl_simplex::eval;
using pcl_simplex::TriangleMesh;
using pcl_simplex::Vec3;
namespace test = pcl_simplex::test;

namespace {

std::string
tempPath(const std::string& name)
{
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/pcl_simplex_eval_" + name;
}

void
writeFile(const std::string& path, const std::string& text)
{
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A unit square as one quad plus a triangle on top of one of its edges (apex (0.5, 1.5)).
const char* kPly = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                   "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n4 0 1 2 3\n3 3 2 4\n";

const char* kObj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf 1 2 3 4\nf 4 3 5\n";

const char* kOff = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n4 0 1 2 3\n3 3 2 4\n";

const char* kVtk = "# vtk DataFile Version 3.0\nsquare\nASCII\nDATASET POLYDATA\n"
                   "POINTS 5 float\n0 0 0 1 0 0 1 1 0 0 1 0 0.5 1.5 0\n"
                   "POLYGONS 2 9\n4 0 1 2 3\n3 3 2 4\n";

void
expectSquareWithRoof(const TriangleMesh& m, const MeshLoadInfo& info)
{
  EXPECT_EQ(m.points.size(), 5u);
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(info.polygons, 2u);
  EXPECT_EQ(info.fan_triangulated, 1u);
  EXPECT_NEAR(surfaceArea(m), 1.25, 1e-7);
}

std::string
sharedData(const std::string& relative)
{
  return std::string(PCL_SIMPLEX_SHARED_DATA_DIR) + "/" + relative;
}

bool
exists(const std::string& path)
{
  return std::ifstream(path).good();
}

} // namespace

TEST(MeshLoading, PlyObjVtkWithFanTriangulation)
{
  const std::pair<const char*, const char*> files[] = {
      {"square.ply", kPly}, {"square.obj", kObj}, {"square.off", kOff}, {"square.vtk", kVtk}};
  for (const auto& f : files) {
    const std::string path = tempPath(f.first);
    writeFile(path, f.second);
    TriangleMesh m;
    std::string error;
    MeshLoadInfo info;
    ASSERT_TRUE(loadMesh(path, m, &error, true, &info)) << f.first << ": " << error;
    SCOPED_TRACE(f.first);
    if (std::string(f.first) == "square.off") { // the OFF reader fans the quad itself
      EXPECT_EQ(m.points.size(), 5u);
      ASSERT_EQ(m.triangles.size(), 3u);
      EXPECT_NEAR(surfaceArea(m), 1.25, 1e-7);
    }
    else
      expectSquareWithRoof(m, info);
    std::remove(path.c_str());
  }
}

namespace {

// Two strips over the 2 x 3 grid of points (x, y) = (i, j): a 4-triangle strip of the bottom row
// of quads, a restart, and one triangle; plus one repeated index (a degenerate turn) to drop.
const char* kStripPlyAscii = "ply\nformat ascii 1.0\ncomment strips\nelement vertex 6\nproperty float x\n"
                             "property float y\nproperty float z\nelement tristrips 1\n"
                             "property list int int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n"
                             "10 0 3 1 4 4 2 -1 2 4 5\n";

std::string
binaryStripPly(bool big_endian)
{
  // The same vertices as doubles (plus an unused uchar property), the strip as uchar count + ints.
  std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 6\nproperty double x\nproperty double y\nproperty double z\n"
                  "property uchar quality\nelement tristrips 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, std::size_t n) {
    std::string bytes(static_cast<const char*>(p), n);
    if (big_endian)
      std::reverse(bytes.begin(), bytes.end());
    s += bytes;
  };
  const double xy[6][2] = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}};
  for (const auto& v : xy) {
    const double c[3] = {v[0], v[1], 0.0};
    for (double d : c)
      put(&d, sizeof(d));
    const unsigned char q = 7;
    put(&q, 1);
  }
  const int idx[10] = {0, 3, 1, 4, 4, 2, -1, 2, 4, 5};
  const unsigned char n = 10;
  put(&n, 1);
  for (int i : idx)
    put(&i, sizeof(i));
  return s;
}

void
expectStripGrid(const TriangleMesh& m)
{
  ASSERT_EQ(m.points.size(), 6u);
  // k = 0..3 of the strip 0 3 1 4 4 2 give (0,3,1), (1,3,4) [odd k: flipped], (1,4,4) and (4,4,2)
  // [repeated index: dropped]; after the restart, (2,4,5).
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_NEAR(surfaceArea(m), 1.5, 1e-12);
  // One orientation: every triangle has its normal along -z here (0, 3, 1 is clockwise seen from +z).
  for (const auto& t : m.triangles) {
    const Vec3 a = m.points[t[0]], b = m.points[t[1]], c = m.points[t[2]];
    const double nz = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    EXPECT_LT(nz, 0.0) << t[0] << " " << t[1] << " " << t[2];
  }
}

} // namespace

TEST(MeshLoading, PlyTriangleStrips)
{
  const std::string ascii = tempPath("strips_ascii.ply"), little = tempPath("strips_le.ply"),
                    big = tempPath("strips_be.ply");
  writeFile(ascii, kStripPlyAscii);
  writeFile(little, binaryStripPly(false));
  writeFile(big, binaryStripPly(true));
  for (const auto& path : {ascii, little, big}) {
    SCOPED_TRACE(path);
    TriangleMesh m;
    std::string error;
    ASSERT_TRUE(loadMesh(path, m, &error)) << error;
    expectStripGrid(m);
  }
  // An index past the vertices and a truncated strip are refused, with the reason.
  const std::string bad = tempPath("strips_bad.ply"), shortened = tempPath("strips_short.ply");
  std::string text = kStripPlyAscii;
  writeFile(bad, text.replace(text.find("2 4 5"), 5, "2 4 9"));
  std::string bin = binaryStripPly(false);
  writeFile(shortened, bin.substr(0, bin.size() - 6));
  TriangleMesh m;
  std::string error;
  EXPECT_FALSE(loadMesh(bad, m, &error));
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  EXPECT_FALSE(loadMesh(shortened, m, &error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  for (const auto& p : {ascii, little, big, bad, shortened})
    std::remove(p.c_str());
}

TEST(MeshLoading, ByuPolygons)
{
  // Movie.BYU: one part, the unit square as a quad (1-based, last index negated) and a triangle.
  const std::string path = tempPath("square.g");
  writeFile(path, "  1  5  2  7\n  1  2\n 0 0 0 1 0 0\n 1 1 0 0 1 0\n 0.5 1.5 0\n 1 2 3 -4 4 3 -5\n");
  TriangleMesh m;
  std::string error;
  ASSERT_TRUE(loadMesh(path, m, &error)) << error;
  EXPECT_EQ(m.points.size(), 5u);
  ASSERT_EQ(m.triangles.size(), 3u);
  EXPECT_NEAR(surfaceArea(m), 1.25, 1e-12);
  writeFile(path, "  1  5  2  7\n  1  2\n 0 0 0 1 0 0\n 1 1 0 0 1 0\n 0.5 1.5 0\n 1 2 3 -4 4 3\n");
  EXPECT_FALSE(loadMesh(path, m, &error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  writeFile(path, "  1  5  2  7\n  1  2\n 0 0 0 1 0 0\n 1 1 0 0 1 0\n 0.5 1.5 0\n 1 2 3 -4 4 3 -6\n");
  EXPECT_FALSE(loadMesh(path, m, &error));
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  std::remove(path.c_str());
}

TEST(MeshLoading, ErrorsAreReported)
{
  TriangleMesh m;
  std::string error;
  EXPECT_FALSE(loadMesh(tempPath("does_not_exist.ply"), m, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);

  const std::string no_faces = tempPath("no_faces.ply");
  writeFile(no_faces, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                      "y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_FALSE(loadMesh(no_faces, m, &error));
  EXPECT_FALSE(error.empty());

  const std::string garbage = tempPath("garbage.ply");
  writeFile(garbage, "this is not a mesh\n");
  EXPECT_FALSE(loadMesh(garbage, m, &error));

  const std::string wrong_ext = tempPath("mesh.xyz");
  writeFile(wrong_ext, "0 0 0\n");
  EXPECT_FALSE(loadMesh(wrong_ext, m, &error));
  EXPECT_NE(error.find("unsupported"), std::string::npos);

  // A "nan" coordinate in an OBJ is refused (VTK's reader would read it as a number).
  const std::string nan_obj = tempPath("nan.obj");
  writeFile(nan_obj, "v 0 0 0\nv 1 0 0\nv nan nan nan\nf 1 2 3\n");
  EXPECT_FALSE(loadMesh(nan_obj, m, &error));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  // Broken OFF files name what is wrong.
  const std::string short_off = tempPath("short.off");
  writeFile(short_off, "OFF\n4 1 0\n0 0 0\n1 0 0\n");
  EXPECT_FALSE(loadMesh(short_off, m, &error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  const std::string bad_index = tempPath("index.off");
  writeFile(bad_index, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_FALSE(loadMesh(bad_index, m, &error));
  EXPECT_NE(error.find("out-of-range"), std::string::npos) << error;
  for (const auto& p : {nan_obj, short_off, bad_index})
    std::remove(p.c_str());

  // The PLY without faces is still a valid point cloud.
  std::vector<Vec3> points;
  EXPECT_TRUE(loadPoints(no_faces, points, &error)) << error;
  EXPECT_EQ(points.size(), 3u);
  for (const auto& p : {no_faces, garbage, wrong_ext})
    std::remove(p.c_str());
}

TEST(MeshLoading, PcdPoints)
{
  const std::string path = tempPath("points.pcd");
  writeFile(path, "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 8\nTYPE F F F\nCOUNT 1 1 1\n"
                  "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                  "1 2 3.25\n-1 0.5 0.125\n");
  std::vector<Vec3> points;
  std::string error;
  ASSERT_TRUE(loadPoints(path, points, &error)) << error;
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0], (Vec3{1, 2, 3.25}));
  EXPECT_EQ(points[1], (Vec3{-1, 0.5, 0.125}));
  std::remove(path.c_str());
}

TEST(SharedData, TopologyReferencesLoadFromOff)
{
  // The genus-3 and genus-4 references are OFF files: counts as in their headers, closed manifolds.
  const std::string holes = sharedData("topology/3holes.off"), fertility = sharedData("topology/fertility.off");
  if (!exists(holes) || !exists(fertility))
    GTEST_SKIP() << "shared data not found under " << PCL_SIMPLEX_SHARED_DATA_DIR;
  for (const auto& [path, genus] : {std::make_pair(holes, 3L), std::make_pair(fertility, 4L)}) {
    TriangleMesh m;
    std::string error;
    ASSERT_TRUE(loadMesh(path, m, &error)) << error;
    const auto topo = pcl_simplex::checkTriangleMesh(m);
    EXPECT_EQ(topo.boundary_edges, 0u) << path;
    EXPECT_EQ(topo.genus, genus) << path;
  }
}

TEST(SharedData, IgeaStripsAndFranByuLoad)
{
  // igea.ply: one tristrips list that decodes to 268,686 non-degenerate triangles, closed
  // (shared/data/README.md); fran.g: VTK's triangulation of fran_cut, 26,460 vertices, 52,260
  // triangles (its header), an open single-view surface.
  const std::string igea = sharedData("igea/igea.ply"), fran = sharedData("cyberware_fran/fran.g");
  if (!exists(igea) || !exists(fran))
    GTEST_SKIP() << "shared data not found under " << PCL_SIMPLEX_SHARED_DATA_DIR;
  TriangleMesh m;
  std::string error;
  ASSERT_TRUE(loadMesh(igea, m, &error)) << error;
  EXPECT_EQ(m.points.size(), 134345u);
  EXPECT_EQ(m.triangles.size(), 268686u);
  const auto igea_topology = pcl_simplex::checkTriangleMesh(m);
  EXPECT_EQ(igea_topology.boundary_edges, 0u);
  EXPECT_EQ(igea_topology.non_manifold_edges, 0u);
  EXPECT_EQ(igea_topology.inconsistent_edges, 0u); // the alternating flip keeps one orientation
  ASSERT_TRUE(loadMesh(fran, m, &error)) << error;
  EXPECT_EQ(m.points.size(), 26460u);
  EXPECT_EQ(m.triangles.size(), 52260u);
  const auto fran_topology = pcl_simplex::checkTriangleMesh(m);
  EXPECT_GT(fran_topology.boundary_edges, 0u);
  EXPECT_EQ(fran_topology.non_manifold_edges, 0u);
}

TEST(SharedData, BunnyDecimationIsCloseToTheFullBunny)
{
  const std::string full = sharedData("stanford_bunny/reconstruction/bun_zipper.ply");
  const std::string res2 = sharedData("stanford_bunny/reconstruction/bun_zipper_res2.ply");
  if (!exists(full) || !exists(res2))
    GTEST_SKIP() << "shared data not found under " << PCL_SIMPLEX_SHARED_DATA_DIR;
  TriangleMesh reference, decimated;
  std::string error;
  ASSERT_TRUE(loadMesh(full, reference, &error)) << error;
  ASSERT_TRUE(loadMesh(res2, decimated, &error)) << error;
  // Counts from the file headers (shared/data/README.md).
  EXPECT_EQ(reference.triangles.size(), 69451u);
  EXPECT_EQ(decimated.triangles.size(), 16301u);

  const EvaluationReport r = evaluateReconstruction(decimated, reference);
  ASSERT_TRUE(r.distances.valid) << r.distances.error;
  const MeshComparison& c = r.distances;
  // res2 is a ~4x decimation of the same surface: the distances are positive (the vertex sets
  // differ) but small. Its mean edge is ~3.0 mm, 1.2 % of the 0.25 m diagonal; a chordal
  // approximation deviates from a smooth surface by a fraction of its edge length (~k h^2 / 8), so
  // we require the mean distance to stay below a quarter of the mean edge (3e-3) and the worst
  // case below a few edges (5e-2).
  EXPECT_GT(c.chamfer_l1, 1e-5);
  EXPECT_LT(c.chamfer_l1, 3e-3);
  EXPECT_LT(c.hausdorff, 0.05);
  EXPECT_GT(c.normal_consistency, 0.9);
  EXPECT_GT(c.fscores[1].fscore, 0.9);
  EXPECT_NEAR(c.diagonal, 0.2502, 0.001); // bounding box 0.1557 x 0.1543 x 0.1207 m

  // The bunny mesh is open at its base (README): boundary loops, not watertight.
  const TopologyReport ref_topology = computeTopology(reference);
  EXPECT_GT(ref_topology.boundary_loops, 0u);
  EXPECT_FALSE(ref_topology.watertight);

  // Against itself: zero.
  EvaluationOptions options;
  options.samples = 50000;
  const MeshComparison self = compareMeshes(reference, reference, options);
  EXPECT_LT(self.chamfer_l1, 1e-12);
}
