// A sheet over a single pinhole view, fitted along the camera's rays: the motion, the refinement,
// the face points and the whole fit (ReconstructionInputs::pinhole_view).
#include "support/fixtures.h"

#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/bvh_intersection_finder.h>
#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/plane_start.h>
#include <pcl_simplex/core/reconstruction.h>
#include <pcl_simplex/core/triangulation.h>

#include <algorithm>
#include <cmath>

using namespace pcl_simplex;

namespace {

/** A patch of about 1 x 1 at depth z0 in front of a camera at the origin, with sides tilted so
  * that rays and normals differ. */
SimplexMesh
patchAt(double z0)
{
  SimplexMesh m = planePatch(1.0, 1.0, 16, 16);
  for (VertexId v : m.vertices()) {
    const Vec3 p = m.position(v);
    m.setPosition(v, {p.x, p.y, z0 + 0.2 * p.x});
  }
  return m;
}

/** Depth (z) of a table-and-wall scene seen along the ray (u, v, 1): a tilted wall z = 2 + 0.3 x and
  * a box 0.5 in front of it for u > 0.2 (a depth step). */
double
sceneDepth(double u)
{
  const double wall = 2.0 / (1.0 - 0.3 * u);
  return u > 0.2 ? wall - 0.5 : wall;
}

} // namespace

TEST(AlongRays, VerticesMoveOnTheirRaysOnlyAndReachTheData)
{
  // Data: the plane z = 1.3 + 0.2 x; the patch starts at depth 1 (the same tilt). Each vertex
  // stays on the ray from the origin through its start and reaches the plane along it.
  std::vector<Vec3> data;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 80; ++j) {
      const double x = -0.8 + 0.02 * i, y = -0.8 + 0.02 * j;
      data.push_back({x, y, 1.3 + 0.2 * x});
    }
  const auto query = makeRTreeClosestPoint(data);
  SimplexMesh mesh = patchAt(1.0);
  std::vector<Vec3> start;
  for (VertexId v : mesh.vertices())
    start.push_back(mesh.position(v));
  Deformer deformer(mesh);
  DeformationParams params;
  params.distance = 0.5;
  params.beta = 0.6;
  params.along_rays = true;
  params.ray_origin = {0, 0, 0};
  deformer.setParams(params);
  deformer.setData(query.get());
  for (int it = 0; it < 100; ++it)
    deformer.step();
  std::size_t k = 0, inner = 0;
  for (VertexId v : mesh.vertices()) {
    const Vec3 p = mesh.position(v), s = start[k++];
    EXPECT_LT(norm(cross(normalized(p), normalized(s))), 1e-9) << "left its ray";
    // Interior vertices reach the plane (the border ones are pulled in by their contour force).
    if (!mesh.isBoundaryVertex(v) && std::abs(s.x) < 0.35 && std::abs(s.y) < 0.35) {
      ++inner;
      EXPECT_NEAR(p.z, 1.3 + 0.2 * p.x, 5e-3);
    }
  }
  EXPECT_GT(inner, 50u);
}

TEST(AlongRays, ChordSplitsMoveNoVertexAndPutNewOnesOnTheEdges)
{
  SimplexMesh mesh = patchAt(1.0);
  std::vector<Vec3> before(mesh.vertexCapacity());
  for (VertexId v : mesh.vertices())
    before[v.idx()] = mesh.position(v);
  std::vector<double> criterion(mesh.faceCapacity(), 1.0);
  const RefineResult r = refine(mesh, criterion, 0.5, 100000, {}, SplitPlacement::Chord);
  ASSERT_GT(r.faces_split, 10u);
  EXPECT_EQ(r.exchanges, 0u);
  EXPECT_VALID(mesh);
  for (VertexId v : mesh.vertices()) {
    if (v.idx() < before.size() && std::find(r.new_vertices.begin(), r.new_vertices.end(), v) == r.new_vertices.end()) {
      EXPECT_EQ(norm(mesh.position(v) - before[v.idx()]), 0.0) << "an old vertex moved";
    }
  }
  // A new vertex is the midpoint of the edge it split: the mean of two of its neighbours, whose
  // segment it lies on (the third neighbour is its new partner across the face).
  for (VertexId v : r.new_vertices) {
    const Vec3 p = mesh.position(v);
    bool on_chord = false;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        on_chord = on_chord || norm(0.5 * (mesh.position(mesh.neighbor(v, i)) + mesh.position(mesh.neighbor(v, j))) - p) <
                                 0.5 * norm(mesh.position(mesh.neighbor(v, i)) - mesh.position(mesh.neighbor(v, j)));
    EXPECT_TRUE(on_chord);
    EXPECT_LT(std::abs(p.z - (1.0 + 0.2 * p.x)), 1e-12) << "off the flat patch";
  }
}

TEST(AlongRays, CentroidFacePointsAreTheMeansOfTheFacesVertices)
{
  SimplexMesh mesh = geodesicSphere(3, 1.0);
  const TriangleMesh t = toTriangleMesh(mesh, TriangulationMode::FaceFan, nullptr, {}, FacePoints::Centroid);
  std::size_t k = mesh.numVertices();
  for (FaceId f : mesh.faces()) {
    if (!mesh.isBoundary(f)) {
      EXPECT_LT(norm(t.points[k++] - faceCentroid(mesh, f)), 1e-12);
    }
  }
  EXPECT_EQ(k, t.points.size());
}

TEST(AlongRays, ASheetFittedAlongTheRaysKeepsTheBaseBudget)
{
  // A pinhole view of a sphere's cap, finely sampled (its ratio asks for more than the base
  // budget): fitted along the rays, the budget from the data is capped at kBaseVertices.
  std::vector<Vec3> pts;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) {
      const Vec3 ray = normalized(Vec3{-0.2 + 0.4 * i / 199.0, -0.2 + 0.4 * j / 199.0, 1.0});
      // The near side of the unit sphere centred 3 along z: |t ray - c| = 1.
      const double b = 3.0 * ray.z, t = b - std::sqrt(b * b - 8.0);
      pts.push_back(t * ray);
    }
  ReconstructionInputs in;
  in.pinhole_view = true;
  in.progress = [](const ProgressInfo& info) { return info.stage == 0; }; // the budget is set by the first step
  const ReconstructionResult r = reconstructSurface(pts, ReconstructionParams{}, in);
  ASSERT_TRUE(r.along_rays);
  ASSERT_EQ(r.neighbors, 1);
  EXPECT_GT(maxVerticesForData(r.noise_ratio, r.neighbors, pts.size()), kBaseVertices);
  EXPECT_EQ(r.vertex_budget, static_cast<std::size_t>(kBaseVertices));
}

TEST(AlongRays, APinholeViewWithADepthStepIsFittedWithoutCrossings)
{
  // A 160 x 160 range image of the scene (camera at the origin, looking along +z). As a pinhole
  // view the fit starts from the sheet over the camera's directions and moves along the rays: the
  // result is a height field over the image, cut open at the step, and cannot cross itself.
  std::vector<Vec3> pts;
  for (int i = 0; i < 160; ++i)
    for (int j = 0; j < 160; ++j) {
      const double u = -0.5 + i / 159.0, v = -0.4 + 0.8 * j / 159.0;
      const double z = sceneDepth(u);
      pts.push_back({u * z, v * z, z});
    }
  // Said to be a pinhole view, or found to be a single view (no point hidden behind another).
  EXPECT_LT(occludedShare(pts, {0, 0, 0}), kSingleViewOccludedShare);
  for (const bool pinhole : {true, false}) {
  SCOPED_TRACE(pinhole ? "pinhole view" : "found single view");
  ReconstructionParams p;
  p.max_vertices = 6000;
  ReconstructionInputs in;
  in.pinhole_view = pinhole;
  const ReconstructionResult r = reconstructSurface(pts, p, in);
  EXPECT_TRUE(r.along_rays);
  EXPECT_EQ(r.start, InitialShape::Sheet);
  EXPECT_EQ(r.sheet, SheetView::Sensor);
  EXPECT_EQ(r.facePoints(), FacePoints::Centroid);
  EXPECT_VALID(r.mesh);
  const TriangleMesh t = toTriangleMesh(r.mesh, TriangulationMode::FaceFan, nullptr, {}, r.facePoints());
  const std::vector<std::uint8_t> crossing = BvhIntersectionFinder(1).intersectingTriangles(t);
  EXPECT_EQ(std::count(crossing.begin(), crossing.end(), std::uint8_t(1)), 0);
  EXPECT_EQ(r.untangled.final_triangles, 0u);
  // Away from the step and the image border every vertex lies on the scene along its ray.
  std::size_t inner = 0;
  for (VertexId w : r.mesh.vertices()) {
    const Vec3 q = r.mesh.position(w);
    ASSERT_GT(q.z, 0.0);
    const double u = q.x / q.z, v = q.y / q.z;
    if (std::abs(u - 0.2) > 0.05 && std::abs(u) < 0.45 && std::abs(v) < 0.35) {
      ++inner;
      EXPECT_NEAR(q.z, sceneDepth(u), 5e-3 * q.z) << "u " << u << " v " << v;
    }
  }
  EXPECT_GT(inner, r.mesh.numVertices() / 2);
  }
}

TEST(AlongRays, OccludedShareTellsASingleViewFromAClosedObject)
{
  // A unit sphere at distance 4 from the viewpoint: the part facing it is a single view (nothing
  // hidden), the whole sphere hides its far side.
  std::vector<Vec3> whole, near_half;
  const Vec3 centre{0, 0, 4};
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 100; ++j) {
      const double phi = 2.0 * kPi * (i + 0.5) / 200.0, theta = kPi * (j + 0.5) / 100.0;
      const Vec3 p = centre + Vec3{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
      whole.push_back(p);
      if (dot(p - centre, p) < 0.0) // faces the viewpoint: the part it sees
        near_half.push_back(p);
    }
  EXPECT_LT(occludedShare(near_half, {0, 0, 0}), 0.05);
  EXPECT_GT(occludedShare(whole, {0, 0, 0}), 0.35);
  EXPECT_GT(occludedShare(whole, {0, 0, 0}), kSingleViewOccludedShare);
  // From its centre no cone holds the points: not a view.
  EXPECT_EQ(occludedShare(whole, centre), 1.0);
}
