/** \file mesh_snapshot.h \brief Test helpers for topology edits: raw-array snapshots and face cycles. */
#pragma once

#include <pcl_simplex/core/simplex_mesh.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <vector>

namespace pcl_simplex::test {

/** \brief Every raw array and count of a mesh, for "nothing changed" checks. */
struct MeshSnapshot
{
  std::vector<std::uint32_t> twin, dart_face, face_dart;
  std::vector<Vec3> positions;
  std::size_t vertices = 0, faces = 0, boundaries = 0;

  explicit MeshSnapshot(const SimplexMesh& m)
    : twin(m.rawTwin()), dart_face(m.rawDartFace()), face_dart(m.rawFaceDart()), positions(m.positions()),
      vertices(m.numVertices()), faces(m.numFaces()), boundaries(m.numBoundaryFaces())
  {}

  bool operator==(const MeshSnapshot& o) const
  {
    return twin == o.twin && dart_face == o.dart_face && face_dart == o.face_dart && positions == o.positions &&
           vertices == o.vertices && faces == o.faces && boundaries == o.boundaries;
  }
};

/** \brief The cyclic vertex sequence of f, rotated to start at its smallest vertex id. */
inline std::vector<std::uint32_t>
canonicalCycle(const SimplexMesh& m, FaceId f)
{
  std::vector<std::uint32_t> c;
  for (VertexId v : m.faceVertices(f))
    c.push_back(v.idx());
  std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
  return c;
}

/** \brief Face id -> canonical cycle (and boundary flag as a trailing marker) of every live face. */
inline std::map<std::uint32_t, std::vector<std::uint32_t>>
faceCycles(const SimplexMesh& m)
{
  std::map<std::uint32_t, std::vector<std::uint32_t>> out;
  for (FaceId f : m.faces()) {
    auto c = canonicalCycle(m, f);
    c.push_back(m.isBoundary(f) ? 1u : 0u);
    out[f.idx()] = c;
  }
  return out;
}

/** \brief Sorted list of the faces' cycles written with vertex positions (ids may be renumbered). */
inline std::vector<std::vector<std::array<double, 4>>>
positionCycles(const SimplexMesh& m)
{
  std::vector<std::vector<std::array<double, 4>>> out;
  for (FaceId f : m.faces()) {
    std::vector<std::array<double, 4>> c;
    for (VertexId v : m.faceVertices(f)) {
      const Vec3& p = m.position(v);
      c.push_back({{p.x, p.y, p.z, m.isBoundary(f) ? 1.0 : 0.0}});
    }
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace pcl_simplex::test
