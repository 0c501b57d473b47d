#include "support/fixtures.h"

#include <pcl_simplex/core/builders.h>

using namespace pcl_simplex;

namespace {
bool
mentions(const ValidationReport& r, const std::string& what)
{
  for (const auto& p : r.problems)
    if (p.find(what) != std::string::npos)
      return true;
  return false;
}
} // namespace

TEST(Validation, BuildersPass)
{
  EXPECT_VALID(test::tetrahedron());
  EXPECT_VALID(geodesicSphere(3));
  EXPECT_VALID(torus(2.0, 0.7, 12, 8));
  EXPECT_VALID(cylinder(1.0, 2.0, 10, 4));
  EXPECT_VALID(planePatch(2.0, 2.0, 5, 4));
}

TEST(Validation, ReportsBrokenTwinSymmetry)
{
  SimplexMesh m = geodesicSphere(2);
  auto& twin = m.rawTwinForTesting();
  twin[0] = twin[5]; // dart 0 now claims another vertex's edge
  const ValidationReport r = validate(m);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(mentions(r, "dart 0")) << r.str();
  EXPECT_TRUE(mentions(r, "symmetry")) << r.str();
}

TEST(Validation, ReportsFaceCacheMismatch)
{
  SimplexMesh m = geodesicSphere(2);
  auto& dart_face = m.rawDartFaceForTesting();
  const std::uint32_t wrong = (dart_face[7] + 1) % static_cast<std::uint32_t>(m.numFaces());
  dart_face[7] = wrong;
  const ValidationReport r = validate(m);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(mentions(r, "dart 7")) << r.str();
}

TEST(Validation, ReportsRepeatedNeighbour)
{
  SimplexMesh m = geodesicSphere(2);
  auto& twin = m.rawTwinForTesting();
  // Make vertex 0's slot 1 point to the same vertex as slot 0 (a multi-edge), keeping twin an
  // involution by swapping partners: 0.1 <-> twin(0.0)'s sibling dart.
  const std::uint32_t t0 = twin[0];
  const std::uint32_t sibling = 3 * (t0 / 3) + (t0 % 3 + 1) % 3;
  const std::uint32_t old1 = twin[1], old_sib = twin[sibling];
  twin[1] = sibling;
  twin[sibling] = 1;
  twin[old1] = old_sib;
  twin[old_sib] = old1;
  const ValidationReport r = validate(m);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(mentions(r, "vertex 0") || mentions(r, "dart 1")) << r.str();
}

TEST(Validation, ReportsTwoBoundaryFacesAtAVertex)
{
  SimplexMesh m = geodesicSphere(2);
  const VertexId v(0);
  m.setBoundary(m.vertexFace(v, 0), true);
  m.setBoundary(m.vertexFace(v, 1), true);
  const ValidationReport r = validate(m);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(mentions(r, "boundary faces")) << r.str();
}

TEST(Validation, TopologyOfPrimitives)
{
  const TopologyStats s = validate(geodesicSphere(3)).topology;
  EXPECT_EQ(s.euler_characteristic, 2);
  EXPECT_EQ(s.genus, 0);
  EXPECT_EQ(s.components, 1u);
  const TopologyStats t = validate(torus(2.0, 0.7, 12, 8)).topology;
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.genus, 1);
  const TopologyStats c = validate(cylinder(1.0, 2.0, 10, 4)).topology;
  EXPECT_EQ(c.boundaries, 2u);
  EXPECT_EQ(c.euler_characteristic, 0);
  EXPECT_EQ(c.genus, 0);
  const TopologyStats p = validate(planePatch(2.0, 2.0, 5, 4)).topology;
  EXPECT_EQ(p.boundaries, 1u);
  EXPECT_EQ(p.euler_characteristic, 1);
  EXPECT_EQ(p.genus, 0);
}
