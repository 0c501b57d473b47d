#include <pcl_simplex/eval/mesh.h>

#include "vec_math.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pcl_simplex {
namespace eval {

double
BoundingBox::diagonal() const
{
  if (empty())
    return 0.0;
  return detail::norm(detail::sub(max, min));
}

void
BoundingBox::extend(const Point3& p)
{
  if (empty()) {
    min = p;
    max = p;
    return;
  }
  for (int k = 0; k < 3; ++k) {
    min[k] = std::min(min[k], p[k]);
    max[k] = std::max(max[k], p[k]);
  }
}

BoundingBox
boundingBox(const std::vector<Point3>& points)
{
  BoundingBox box;
  for (const Point3& p : points)
    box.extend(p);
  return box;
}

BoundingBox
boundingBox(const Mesh& mesh)
{
  BoundingBox box;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      box.extend(mesh.points[t[k]]);
  return box;
}

bool
isValidMesh(const Mesh& mesh)
{
  for (const Point3& p : mesh.points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return false;
  const std::size_t n = mesh.points.size();
  for (const auto& t : mesh.triangles)
    if (t[0] >= n || t[1] >= n || t[2] >= n)
      return false;
  return true;
}

std::size_t
weldDuplicateVertices(Mesh& mesh)
{
  const std::size_t n = mesh.points.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Lexicographic order on the coordinates; ties broken by index so the result is deterministic.
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Point3& pa = mesh.points[a];
    const Point3& pb = mesh.points[b];
    if (pa != pb)
      return pa < pb;
    return a < b;
  });
  std::vector<std::uint32_t> representative(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = order[i];
    if (i > 0 && mesh.points[order[i - 1]] == mesh.points[v])
      representative[v] = representative[order[i - 1]];
    else
      representative[v] = v;
  }
  // Keep the first occurrence of each position, in the original order.
  std::vector<std::uint32_t> new_index(n, 0);
  std::vector<Point3> points;
  points.reserve(n);
  for (std::size_t v = 0; v < n; ++v)
    if (representative[v] == v) {
      new_index[v] = static_cast<std::uint32_t>(points.size());
      points.push_back(mesh.points[v]);
    }
  for (auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      t[k] = new_index[representative[t[k]]];
  const std::size_t removed = n - points.size();
  mesh.points.swap(points);
  return removed;
}

double
doubleArea(const Mesh& mesh, std::size_t t)
{
  const auto& tri = mesh.triangles[t];
  const Point3& a = mesh.points[tri[0]];
  return detail::norm(
      detail::cross(detail::sub(mesh.points[tri[1]], a), detail::sub(mesh.points[tri[2]], a)));
}

Point3
faceNormal(const Mesh& mesh, std::size_t t)
{
  const auto& tri = mesh.triangles[t];
  const Point3& a = mesh.points[tri[0]];
  return detail::normalized(
      detail::cross(detail::sub(mesh.points[tri[1]], a), detail::sub(mesh.points[tri[2]], a)));
}

double
surfaceArea(const Mesh& mesh)
{
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    sum += doubleArea(mesh, t);
  return 0.5 * sum;
}

} // namespace eval
} // namespace pcl_simplex
