#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/plane_start.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pcl_simplex {

PrincipalExtent
principalExtent(const std::vector<Vec3>& points)
{
  if (points.empty())
    throw InvalidInputError("principal axes: no points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Vec3& p : points) {
    if (!isFinite(p))
      throw InvalidInputError("principal axes: a point is not finite");
    mean += Eigen::Vector3d(p.x, p.y, p.z);
  }
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov); // eigenvalues ascending
  PrincipalExtent out;
  out.centre = {mean.x(), mean.y(), mean.z()};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = eig.eigenvectors().col(2 - k);
    out.axis[k] = {a.x(), a.y(), a.z()};
    double lo = 1e300, hi = -1e300;
    for (const Vec3& p : points) {
      const double t = dot(p - out.centre, out.axis[k]);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    out.extent[k] = hi - lo;
  }
  return out;
}

SimplexMesh
planeOverPoints(const std::vector<Vec3>& points, int vertices)
{
  const PrincipalExtent pe = principalExtent(points);
  if (!(pe.extent[1] > 1e-9 * pe.extent[0]))
    throw InvalidInputError("the points are collinear: they span no surface");
  // Centre of the extent rectangle in the plane (the mean is not centred on skewed data).
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const Vec3& p : points)
    for (int k = 0; k < 2; ++k) {
      const double t = dot(p - pe.centre, pe.axis[k]);
      lo[k] = std::min(lo[k], t);
      hi[k] = std::max(hi[k], t);
    }
  const double width = 1.05 * pe.extent[0], height = 1.05 * pe.extent[1];
  // A patch of nx x ny triangle-grid cells has about 2 nx ny vertices; cells about square.
  const double cells = std::max(1.0, vertices / 2.0);
  const int nx = std::max(1, static_cast<int>(std::lround(std::sqrt(cells * width / height))));
  const int ny = std::max(1, static_cast<int>(std::lround(cells / nx)));
  SimplexMesh patch = planePatch(width, height, nx, ny);
  const Vec3 origin = pe.centre + 0.5 * (lo[0] + hi[0]) * pe.axis[0] + 0.5 * (lo[1] + hi[1]) * pe.axis[1];
  // The patch's normal is +z: map x, y, z to the first axis, the second and their cross product,
  // flipped (with the second axis, keeping the orientation) to face the origin.
  Vec3 u = pe.axis[0], v = pe.axis[1];
  Vec3 n = cross(u, v);
  if (dot(n, Vec3{0, 0, 0} - origin) < 0.0) {
    v = -v;
    n = -n;
  }
  for (VertexId w : patch.vertices()) {
    const Vec3 q = patch.position(w);
    patch.setPosition(w, origin + q.x * u + q.y * v + q.z * n);
  }
  return patch;
}

} // namespace pcl_simplex
