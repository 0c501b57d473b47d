/** \file fixtures.h \brief Shared helpers for the core tests (meshes generated in code). */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>
#include <pcl_simplex/core/validation.h>

#include <gtest/gtest.h>

/** \brief EXPECT that validate(mesh) passes, printing the whole report otherwise. */
#define EXPECT_VALID(mesh)                                                                 \
  do {                                                                                     \
    const auto report_ = ::pcl_simplex::validate(mesh);                                    \
    EXPECT_TRUE(report_.ok()) << report_.str();                                            \
  } while (0)

namespace pcl_simplex::test {

/** \brief Regular tetrahedron A=(0,0,1) on top, B, C, D below at azimuths 0, 120, 240 degrees,
  *  with the hand-checked CCW orders A:(B,C,D), B:(A,D,C), C:(A,B,D), D:(A,C,B). */
inline SimplexMesh
tetrahedron()
{
  const double s = std::sqrt(8.0) / 3.0, z = -1.0 / 3.0;
  const std::vector<Vec3> p = {{0, 0, 1},
                               {s, 0, z},
                               {s * std::cos(2 * kPi / 3), s * std::sin(2 * kPi / 3), z},
                               {s * std::cos(4 * kPi / 3), s * std::sin(4 * kPi / 3), z}};
  return SimplexMesh::fromNeighbors(p, {{{1, 2, 3}}, {{0, 3, 2}}, {{0, 1, 3}}, {{0, 2, 1}}});
}

} // namespace pcl_simplex::test
