#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/face_residual.h>
#include <pcl_simplex/core/geometry.h>

#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pcl_simplex;

namespace {

/** Each surface face's point moved by offset along the face's normal. */
std::vector<Vec3>
shiftedFacePoints(const SimplexMesh& mesh, double offset)
{
  std::vector<Vec3> pts;
  for (FaceId f : mesh.faces())
    if (!mesh.isBoundary(f))
      pts.push_back(facePoint(mesh, f) + offset * faceNormal(mesh, f));
  return pts;
}

} // namespace

TEST(FaceResidual, FaceNormalIsTheUnitAreaDirection)
{
  const SimplexMesh sphere = geodesicSphere(4, 2.0);
  for (FaceId f : sphere.faces()) {
    const Vec3 n = faceNormal(sphere, f);
    EXPECT_NEAR(norm(n), 1.0, 1e-12);
    // Outward on a sphere about the origin: along the centroid, nearly.
    EXPECT_GT(dot(n, normalized(faceCentroid(sphere, f))), 0.99);
  }
}

TEST(FaceResidual, IsTheDistanceAlongTheNormalToTheData)
{
  const SimplexMesh sphere = geodesicSphere(4, 1.0);
  // Data through the face points: residual 0; the same data moved by t along each normal: t,
  // whichever side, and the RMS is t too.
  for (double t : {0.0, 0.01, -0.02}) {
    const BruteForceClosestPoint data(shiftedFacePoints(sphere, t));
    const FaceResiduals r = faceResiduals(sphere, data, 1, 1.0);
    EXPECT_EQ(r.measured, sphere.numSurfaceFaces());
    for (FaceId f : sphere.faces())
      EXPECT_NEAR(r.by_face[f.idx()], std::abs(t), 1e-12);
    EXPECT_NEAR(r.rms, std::abs(t), 1e-12);
    // Every n-th face: at most max_faces measured, the same residual, the others none.
    const FaceResiduals some = faceResiduals(sphere, data, 1, 1.0, FacePoints::OnSurface, {}, 0, 10);
    EXPECT_LE(some.measured, 10u);
    EXPECT_GE(some.measured, 5u);
    std::size_t with = 0;
    for (FaceId f : sphere.faces())
      if (some.by_face[f.idx()] >= 0.0) {
        EXPECT_NEAR(some.by_face[f.idx()], std::abs(t), 1e-12);
        ++with;
      }
    EXPECT_EQ(with, some.measured);
    EXPECT_NEAR(some.rms, std::abs(t), 1e-12);
  }
  // Sideways offsets do not count: four points around each face point, in the face's plane, whose
  // mean is the face point (k = 4) or one of which is the target (k = 1).
  std::vector<Vec3> around;
  for (FaceId f : sphere.faces()) {
    const Vec3 n = faceNormal(sphere, f), p = facePoint(sphere, f);
    const Vec3 u = normalized(cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0})), v = cross(n, u);
    for (const Vec3& d : {u, -1.0 * u, v, -1.0 * v})
      around.push_back(p + 1e-3 * d);
  }
  const BruteForceClosestPoint ring(around);
  EXPECT_LT(faceResiduals(sphere, ring, 4, 1.0).rms, 1e-12);
  EXPECT_LT(faceResiduals(sphere, ring, 1, 1.0).rms, 1e-12);
}

TEST(FaceResidual, FacesWithoutDataAndBoundaryFacesHaveNone)
{
  const SimplexMesh patch = planePatch(1.0, 1.0, 8, 8);
  ASSERT_FALSE(patch.isClosed());
  const std::vector<Vec3> pts = shiftedFacePoints(patch, 0.05);
  // Data only over half the patch, searched within 0.1: the other faces have no residual.
  double lo = 1e300, hi = -1e300;
  for (const Vec3& p : pts) {
    lo = std::min(lo, p.x);
    hi = std::max(hi, p.x);
  }
  const double mid = 0.5 * (lo + hi);
  std::vector<Vec3> half;
  for (const Vec3& p : pts)
    if (p.x < mid)
      half.push_back(p);
  const BruteForceClosestPoint data(half);
  const FaceResiduals r = faceResiduals(patch, data, 1, 0.1);
  std::size_t measured = 0;
  for (FaceId f : patch.faces()) {
    const double h = r.by_face[f.idx()];
    if (patch.isBoundary(f)) {
      EXPECT_EQ(h, -1.0);
    }
    else if (faceCentroid(patch, f).x < mid - 0.15) {
      EXPECT_NEAR(h, 0.05, 1e-12);
    }
    else if (faceCentroid(patch, f).x > mid + 0.15) {
      EXPECT_EQ(h, -1.0);
    }
    measured += h >= 0.0;
  }
  EXPECT_EQ(measured, r.measured);
  EXPECT_GT(r.measured, 0u);
  EXPECT_LT(r.measured, patch.numSurfaceFaces());
  EXPECT_THROW(faceResiduals(patch, data, 0, 0.1), InvalidInputError);
  EXPECT_THROW(faceResiduals(patch, data, 1, 0.0), InvalidInputError);
  EXPECT_THROW(faceResiduals(patch, data, 1, std::nan("")), InvalidInputError);
}
