// Models from parts (parts_model.h): the contacts found in the data, and parts fitted apart,
// connected by T4 and refitted into one closed mesh of the object's genus.
#include "test_meshes.h"

#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/parts_model.h>
#include <pcl_simplex/core/validation.h>

#include <support/fixtures.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pcl_simplex;

namespace {

constexpr double kPi = 3.14159265358979323846;

/** A capsule along z: a cylinder of radius r from z = -h to h, closed by hemispheres. */
double
capsuleDistance(const Vec3& p, double r, double h)
{
  const Vec3 axis{0.0, 0.0, std::clamp(p.z, -h, h)};
  return std::fabs(norm(p - axis) - r);
}

/** n points uniform by area on the capsule (deterministic). */
std::vector<Vec3>
capsulePoints(std::size_t n, double r, double h, std::uint64_t seed)
{
  const double side = 2.0 * kPi * r * 2.0 * h, caps = 4.0 * kPi * r * r;
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = test::unitRandom(seed, 3 * i), v = test::unitRandom(seed, 3 * i + 1),
                 w = test::unitRandom(seed, 3 * i + 2);
    if (u * (side + caps) < side) {
      const double a = 2.0 * kPi * v;
      pts.push_back({r * std::cos(a), r * std::sin(a), -h + 2.0 * h * w});
    }
    else {
      const double z = 2.0 * v - 1.0, a = 2.0 * kPi * w, s = std::sqrt(std::max(0.0, 1.0 - z * z));
      pts.push_back({r * s * std::cos(a), r * s * std::sin(a), r * z + (z >= 0.0 ? h : -h)});
    }
  }
  return pts;
}

/** The indices of the points with z in [lo, hi). */
Part
slab(const std::vector<Vec3>& pts, double lo, double hi, const std::string& name)
{
  Part part;
  part.name = name;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].z >= lo && pts[i].z < hi)
      part.indices.push_back(static_cast<std::uint32_t>(i));
  return part;
}

PartsParams
smallParams()
{
  PartsParams p;
  p.whole.max_vertices = 2000;
  p.part.max_vertices = 2000;
  p.part.approach.initial_vertices = 180;
  return p;
}

} // namespace

TEST(PartContacts, FindsTheCutBetweenTwoHalvesOfACapsule)
{
  const std::vector<Vec3> pts = capsulePoints(20000, 1.0, 1.5, 3);
  std::vector<std::vector<Vec3>> parts(3);
  for (const Vec3& p : pts)
    parts[p.z < 0.0 ? 0 : 1].push_back(p);
  // A third part far away: it meets neither.
  for (const Vec3& p : capsulePoints(500, 1.0, 1.5, 4))
    parts[2].push_back(p + Vec3{10.0, 0.0, 0.0});
  std::vector<std::unique_ptr<ClosestPointQuery>> owned;
  std::vector<const ClosestPointQuery*> queries;
  std::vector<double> spacing;
  for (const auto& part : parts) {
    owned.push_back(makeRTreeClosestPoint(part));
    queries.push_back(owned.back().get());
    spacing.push_back(medianPointSpacing(part));
  }
  const std::vector<PartContact> contacts = partContacts(parts, queries, spacing, 2.0, 10);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].a, 0u);
  EXPECT_EQ(contacts[0].b, 1u);
  // The cut is the circle z = 0: its points lie within the reach of it, so their mean does; around
  // the circle it is the mean of n points on a unit circle, within a few 1 / sqrt(n) of its centre.
  const double reach = 2.0 * std::max(spacing[0], spacing[1]);
  const double n = static_cast<double>(contacts[0].points);
  EXPECT_LT(std::fabs(contacts[0].centre.z), reach);
  EXPECT_LT(std::hypot(contacts[0].centre.x, contacts[0].centre.y), 3.0 / std::sqrt(n));
  // Only points within reach of the plane can count: the band of width 2 reach around the circle
  // holds that share of the side's points (the side carries 2h / (2h + 2r) = 3/5 of the area, over a
  // length of 3). The nearest point across the cut is often farther than a point's depth, so
  // fewer count, but not a stray few.
  const double band = 20000.0 * 0.6 * (2.0 * reach) / 3.0;
  EXPECT_LT(n, 1.2 * band);
  EXPECT_GT(n, 0.25 * band);
}

TEST(PartsModel, JoinsThreeSlabsOfACapsuleIntoOneClosedMesh)
{
  const double r = 1.0, h = 1.5;
  const std::vector<Vec3> pts = capsulePoints(8000, r, h, 11);
  const std::vector<Part> parts = {slab(pts, -10.0, -0.8, "bottom"), slab(pts, -0.8, 0.8, "middle"),
                                   slab(pts, 0.8, 10.0, "top")};
  const PartsResult res = reconstructFromParts(pts, parts, smallParams());
  ASSERT_FALSE(res.cancelled);
  // The parts apart: three closed components.
  EXPECT_VALID(res.parts);
  EXPECT_EQ(computeTopology(res.parts).components, 3u);
  EXPECT_TRUE(res.parts.isClosed());
  // Bottom-middle and middle-top meet; bottom and top do not: two junctions, both connected.
  ASSERT_EQ(res.junctions.size(), 2u);
  for (const Junction& j : res.junctions) {
    EXPECT_EQ(j.problem, "");
    EXPECT_GT(j.vertices, 0u);
    EXPECT_TRUE((j.contact.a == 0 && j.contact.b == 1) || (j.contact.a == 1 && j.contact.b == 2));
    EXPECT_NEAR(std::fabs(j.contact.centre.z), 0.8, 0.1);
  }
  // Joined: one closed component of genus 0 (the counts of T4 on two components), before and after
  // the last fit.
  EXPECT_VALID(res.joined);
  const TopologyStats joined = computeTopology(res.joined);
  EXPECT_EQ(joined.components, 1u);
  EXPECT_EQ(joined.boundaries, 0u);
  EXPECT_EQ(joined.genus, 0);
  const SimplexMesh& mesh = res.whole.mesh;
  EXPECT_VALID(mesh);
  const TopologyStats t = computeTopology(mesh);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.boundaries, 0u);
  EXPECT_EQ(t.genus, 0);
  // On the capsule everywhere, the junctions included: mean and largest distance to its surface
  // within a few point spacings (8000 points on 12 pi: spacing about 0.035).
  double mean = 0.0, worst = 0.0;
  for (VertexId v : mesh.vertices()) {
    const double d = capsuleDistance(mesh.position(v), r, h);
    mean += d;
    worst = std::max(worst, d);
  }
  mean /= static_cast<double>(mesh.numVertices());
  EXPECT_LT(mean, 0.01);
  EXPECT_LT(worst, 0.1);
  // Near the cuts too: no vertex within 0.2 of a cut plane is off the surface by more than 0.05.
  for (VertexId v : mesh.vertices()) {
    const Vec3& p = mesh.position(v);
    if (std::fabs(std::fabs(p.z) - 0.8) < 0.2) {
      EXPECT_LT(capsuleDistance(p, r, h), 0.05) << "vertex " << v.idx();
    }
  }
}

TEST(PartsModel, PartsFittedSideBySideGiveWhatTheyGiveInTurn)
{
  // With two threads the parts' fits run side by side, one thread each; in turn (one thread) they
  // give the same meshes, and a cancelled part stops them all.
  const std::vector<Vec3> pts = capsulePoints(6000, 1.0, 1.5, 12);
  const std::vector<Part> parts = {slab(pts, -10.0, -0.8, "bottom"), slab(pts, -0.8, 0.8, "middle"),
                                   slab(pts, 0.8, 10.0, "top")};
  PartsParams side_by_side = smallParams(), in_turn = smallParams();
  side_by_side.part.threads = 2;
  in_turn.part.threads = 1;
  const PartsResult a = reconstructFromParts(pts, parts, side_by_side);
  const PartsResult b = reconstructFromParts(pts, parts, in_turn);
  EXPECT_EQ(a.parts.positions(), b.parts.positions());
  EXPECT_EQ(a.part_vertices, b.part_vertices);
  ReconstructionInputs inputs;
  int reports = 0;
  inputs.progress = [&reports](const ProgressInfo&) { return ++reports < 5; };
  const PartsResult c = reconstructFromParts(pts, parts, side_by_side, inputs);
  EXPECT_TRUE(c.cancelled);
  EXPECT_EQ(reports, 5); // no report after the one that cancelled
}

TEST(PartsModel, OnePartIsAFitOfItsPoints)
{
  // A single part has no contact: no junction, the whole fit starts from that part's closed mesh.
  const std::vector<Vec3> pts = capsulePoints(4000, 1.0, 1.0, 5);
  const PartsResult res = reconstructFromParts(pts, {slab(pts, -10.0, 10.0, "all")}, smallParams());
  EXPECT_TRUE(res.junctions.empty());
  EXPECT_EQ(computeTopology(res.whole.mesh).components, 1u);
  EXPECT_TRUE(res.whole.mesh.isClosed());
}

TEST(PartsModel, RefusesBadParts)
{
  const std::vector<Vec3> pts = capsulePoints(1000, 1.0, 1.0, 6);
  EXPECT_THROW(reconstructFromParts(pts, {}, smallParams()), InvalidInputError);
  Part few;
  few.indices = {0, 1, 2};
  EXPECT_THROW(reconstructFromParts(pts, {few}, smallParams()), InvalidInputError);
  Part beyond = slab(pts, -10.0, 10.0, "beyond");
  beyond.indices.push_back(static_cast<std::uint32_t>(pts.size()));
  EXPECT_THROW(reconstructFromParts(pts, {beyond}, smallParams()), InvalidInputError);
  PartsParams bad = smallParams();
  bad.parts_budget = 0.0;
  EXPECT_THROW(reconstructFromParts(pts, {slab(pts, -10.0, 10.0, "all")}, bad), InvalidInputError);
  SimplexMesh initial = test::tetrahedron();
  ReconstructionInputs in;
  in.initial = &initial;
  EXPECT_THROW(reconstructFromParts(pts, {slab(pts, -10.0, 10.0, "all")}, smallParams(), in), InvalidInputError);
}
