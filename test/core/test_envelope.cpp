#include "support/fixtures.h"

#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/envelope.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/geometry.h>
#include <pcl_simplex/core/missing_data.h>

#include <random>

using namespace pcl_simplex;

namespace {

/** n points uniformly in parameter on the torus of radii R, a around z. */
std::vector<Vec3>
torusPoints(int n, double R, double a, unsigned seed, const Vec3& centre = {0, 0, 0})
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 2 * kPi);
  std::vector<Vec3> p;
  while (static_cast<int>(p.size()) < n) {
    const double s = u(rng), t = u(rng);
    // Area element ~ (R + a cos t): rejection sampling makes the sample uniform on the surface.
    if (std::uniform_real_distribution<double>(0.0, R + a)(rng) > R + a * std::cos(t))
      continue;
    p.push_back(centre + Vec3{(R + a * std::cos(t)) * std::cos(s), (R + a * std::cos(t)) * std::sin(s), a * std::sin(t)});
  }
  return p;
}

std::vector<Vec3>
spherePoints(int n, double R, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i)
    p.push_back(R * normalized(Vec3{g(rng), g(rng), g(rng)}));
  return p;
}

/** Largest distance from a vertex of m to the nearest point (brute force). */
double
worstDistance(const SimplexMesh& m, const std::vector<Vec3>& pts)
{
  double worst = 0.0;
  for (VertexId v : m.vertices()) {
    double best = 1e300;
    for (const Vec3& p : pts)
      best = std::min(best, squaredNorm(p - m.position(v)));
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

} // namespace

TEST(Envelope, HasTheGenusOfTheSampledSurface)
{
  // A sphere (genus 0), a torus (1) and two disjoint tori (two components of genus 1).
  const std::vector<Vec3> sphere = spherePoints(20000, 1.0, 1);
  std::vector<Vec3> torus = torusPoints(20000, 1.0, 0.35, 2);
  std::vector<Vec3> two = torusPoints(15000, 1.0, 0.35, 3);
  const std::vector<Vec3> other = torusPoints(15000, 1.0, 0.35, 4, {3.0, 0.0, 0.0});
  two.insert(two.end(), other.begin(), other.end());
  struct Case
  {
    const std::vector<Vec3>* points;
    long genus;
    std::size_t components;
  };
  for (const Case& c : {Case{&sphere, 0, 1}, Case{&torus, 1, 1}, Case{&two, 2, 2}}) {
    const double spacing = medianPointSpacing(*c.points);
    const Envelope env = buildEnvelope(*c.points, spacing);
    ASSERT_TRUE(env.ok) << env.reason;
    EXPECT_VALID(env.mesh);
    EXPECT_TRUE(env.mesh.isClosed());
    EXPECT_EQ(env.genus, c.genus);
    EXPECT_EQ(env.components, c.components);
    EXPECT_LE(env.closing_radius, 2); // complete samples: at most a small closing of the sampling gaps
    EXPECT_LE(env.mesh.numVertices(), 2000u * c.components + 200u);
    // The envelope hugs the data: within a few voxels of it, and outward oriented.
    EXPECT_LT(worstDistance(env.mesh, *c.points), 4.0 * env.voxel);
    EXPECT_GT(signedVolume(env.mesh), 0.0);
  }
}

TEST(Envelope, ClosesAScanHoleAndFailsOnAnOpenSheet)
{
  // A sphere with a polar cap missing (a scan hole 0.5 R wide) closes at a larger radius; a flat
  // patch encloses nothing.
  std::vector<Vec3> open;
  for (const Vec3& p : spherePoints(30000, 1.0, 5))
    if (p.z < 0.97)
      open.push_back(p);
  const Envelope closed = buildEnvelope(open, medianPointSpacing(open));
  ASSERT_TRUE(closed.ok) << closed.reason;
  EXPECT_GT(closed.closing_radius, 1);
  EXPECT_EQ(closed.genus, 0);
  EXPECT_EQ(closed.components, 1u);
  std::vector<Vec3> sheet;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j)
      sheet.push_back({i * 0.01, j * 0.01, 0.0});
  const Envelope none = buildEnvelope(sheet, 0.01);
  EXPECT_FALSE(none.ok);
  EXPECT_FALSE(none.reason.empty());
  EnvelopeParams bad;
  bad.resolution = 4;
  EXPECT_THROW(buildEnvelope(open, 0.0, bad), InvalidInputError);
}

TEST(Envelope, DecimationKeepsTheTopology)
{
  SimplexMesh m = torus(2.0, 0.7, 48, 24);
  const long genus = validate(m).topology.genus;
  const std::size_t removed = decimate(m, 300);
  EXPECT_GT(removed, 0u);
  EXPECT_LE(m.numVertices(), 300u);
  EXPECT_VALID(m);
  EXPECT_EQ(validate(m).topology.genus, genus);
}

TEST(Envelope, KeepsPartsThreeVoxelsApartApart)
{
  // Two unit spheres 3 voxels apart (complete samples: the shell closes at 0.75 voxel, measured to
  // the points): two components. Distances to the centres of the voxels holding the points would
  // reach up to 1.87 voxels from each, and bridge the gap.
  const double gap = 0.15;
  std::vector<Vec3> pts;
  for (const Vec3& p : spherePoints(30000, 1.0, 8))
    pts.push_back(p + Vec3{-1.0 - gap / 2, 0.0, 0.0});
  for (const Vec3& p : spherePoints(30000, 1.0, 9))
    pts.push_back(p + Vec3{1.0 + gap / 2, 0.0, 0.0});
  EnvelopeParams params;
  params.resolution = 100;
  const Envelope env = buildEnvelope(pts, medianPointSpacing(pts), params);
  ASSERT_TRUE(env.ok) << env.reason;
  ASSERT_GT(env.voxel, 0.0);
  EXPECT_GE(gap / env.voxel, 2.9) << "the gap is 3 voxels";
  EXPECT_LE(env.closing_radius, 1.0);
  EXPECT_EQ(env.components, 2u);
  EXPECT_EQ(env.genus, 0);
}
