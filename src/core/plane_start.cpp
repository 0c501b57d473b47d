#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/plane_start.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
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

namespace {

/** Cells of a width x height triangle-grid patch of about `vertices` vertices (nx x ny cells have
 *  about 2 nx ny vertices), the cells about square. */
void
patchCells(double width, double height, int vertices, int& nx, int& ny)
{
  const double cells = std::max(1.0, vertices / 2.0);
  nx = std::max(1, static_cast<int>(std::lround(std::sqrt(cells * width / height))));
  ny = std::max(1, static_cast<int>(std::lround(cells / nx)));
}

} // namespace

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
  int nx = 1, ny = 1;
  patchCells(width, height, vertices, nx, ny);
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

namespace {

/** Parametrisation of a sheet: point -> (u, v, height) and back. */
struct SheetFrame
{
  bool sensor = false;
  Vec3 origin{0, 0, 0}; ///< the viewpoint (Sensor) or the points' centre (Plane)
  Vec3 e1{1, 0, 0}, e2{0, 1, 0}, axis{0, 0, 1}; ///< axis: optical axis (Sensor) or normal toward the viewpoint (Plane)

  /** (u, v, height): image-plane coordinates and depth along axis (Sensor), or plane coordinates and
   *  height along the normal (Plane). */
  Vec3 coordinates(const Vec3& p) const
  {
    const Vec3 d = p - origin;
    const double h = dot(d, axis);
    if (sensor)
      return {dot(d, e1) / h, dot(d, e2) / h, h};
    return {dot(d, e1), dot(d, e2), h};
  }
  Vec3 point(double u, double v, double h) const
  {
    if (sensor)
      return origin + h * (axis + u * e1 + v * e2);
    return origin + u * e1 + v * e2 + h * axis;
  }
};

/** The frame of points seen from viewpoint (see sheetOverPoints), with e1 x e2 toward the viewer. */
SheetFrame
sheetFrame(const std::vector<Vec3>& points, const PrincipalExtent& pe, const Vec3& viewpoint)
{
  SheetFrame f;
  Vec3 mean{0, 0, 0};
  bool seen = true;
  for (const Vec3& p : points) {
    const double l = norm(p - viewpoint);
    if (!(l > 0.0)) {
      seen = false;
      break;
    }
    mean = mean + (1.0 / l) * (p - viewpoint);
  }
  const double ml = norm(mean);
  if (seen && ml > 0.0) {
    const Vec3 m = (1.0 / ml) * mean;
    const double min_cos = std::cos(kMaxViewAngle);
    for (const Vec3& p : points)
      if (dot(p - viewpoint, m) < min_cos * norm(p - viewpoint)) {
        seen = false;
        break;
      }
    if (seen) {
      f.sensor = true;
      f.origin = viewpoint;
      f.axis = m;
      // e1 along the points' widest spread across the axis, e2 completing e1 x e2 = -axis.
      Vec3 a = pe.axis[0] - dot(pe.axis[0], m) * m;
      if (norm(a) < 1e-6)
        a = pe.axis[1] - dot(pe.axis[1], m) * m;
      f.e1 = (1.0 / norm(a)) * a;
      f.e2 = cross(f.e1, m); // e1 x (e1 x m) = -m: the sheet faces the viewpoint
      return f;
    }
  }
  f.origin = pe.centre;
  f.e1 = pe.axis[0];
  f.e2 = pe.axis[1];
  f.axis = cross(f.e1, f.e2);
  if (dot(f.axis, viewpoint - f.origin) < 0.0) {
    f.e2 = -f.e2;
    f.axis = -f.axis;
  }
  return f;
}

} // namespace

double
occludedShare(const std::vector<Vec3>& points, const Vec3& viewpoint)
{
  const PrincipalExtent pe = principalExtent(points);
  const SheetFrame f = sheetFrame(points, pe, viewpoint);
  if (!f.sensor)
    return 1.0;
  const std::size_t n = points.size();
  std::vector<double> u(n), v(n), depth(n);
  double u0 = std::numeric_limits<double>::max(), u1 = -u0, v0 = u0, v1 = -u0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = points[i] - f.origin;
    const double z = dot(d, f.axis); // > 0: within the cone
    u[i] = dot(d, f.e1) / z;
    v[i] = dot(d, f.e2) / z;
    depth[i] = z;
    u0 = std::min(u0, u[i]);
    u1 = std::max(u1, u[i]);
    v0 = std::min(v0, v[i]);
    v1 = std::max(v1, v[i]);
  }
  // Square cells holding about 16 points each on average over the image's bounding box.
  const double area = std::max((u1 - u0) * (v1 - v0), 1e-300);
  const double cell = std::max(std::sqrt(area * 16.0 / static_cast<double>(n)), 1e-12);
  const std::size_t nu = std::min<std::size_t>(4096, static_cast<std::size_t>((u1 - u0) / cell) + 1);
  const std::size_t nv = std::min<std::size_t>(4096, static_cast<std::size_t>((v1 - v0) / cell) + 1);
  const double cu = (u1 - u0) / static_cast<double>(nu) + 1e-300, cv = (v1 - v0) / static_cast<double>(nv) + 1e-300;
  auto index = [&](std::size_t i) {
    const std::size_t a = std::min(nu - 1, static_cast<std::size_t>((u[i] - u0) / cu));
    const std::size_t b = std::min(nv - 1, static_cast<std::size_t>((v[i] - v0) / cv));
    return b * nu + a;
  };
  std::vector<double> nearest(nu * nv, std::numeric_limits<double>::max());
  for (std::size_t i = 0; i < n; ++i)
    nearest[index(i)] = std::min(nearest[index(i)], depth[i]);
  std::size_t hidden = 0;
  const double width = std::max(cu, cv);
  for (std::size_t i = 0; i < n; ++i)
    hidden += depth[i] > nearest[index(i)] + 3.0 * width * depth[i];
  return static_cast<double>(hidden) / static_cast<double>(n);
}

SimplexMesh
sheetOverPoints(const std::vector<Vec3>& points, int vertices, const Vec3& viewpoint, SheetView* view)
{
  const PrincipalExtent pe = principalExtent(points);
  if (!(pe.extent[1] > 1e-9 * pe.extent[0]))
    throw InvalidInputError("the points are collinear: they span no surface");
  const SheetFrame frame = sheetFrame(points, pe, viewpoint);
  if (view)
    *view = frame.sensor ? SheetView::Sensor : SheetView::Plane;
  std::vector<Vec3> uvh(points.size());
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (std::size_t i = 0; i < points.size(); ++i) {
    uvh[i] = frame.coordinates(points[i]);
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], uvh[i][k]);
      hi[k] = std::max(hi[k], uvh[i][k]);
    }
  }
  const double width = 1.05 * (hi[0] - lo[0]), height = 1.05 * (hi[1] - lo[1]);
  if (!(height > 1e-9 * width))
    throw InvalidInputError("the points are collinear as seen from the viewpoint: they span no surface");
  int nx = 1, ny = 1;
  patchCells(width, height, vertices, nx, ny);
  SimplexMesh sheet = planePatch(width, height, nx, ny);
  const double cu = 0.5 * (lo[0] + hi[0]), cv = 0.5 * (lo[1] + hi[1]);

  // Points binned on a grid of the patch's cell size; a vertex's height is the median of the points
  // within one cell of it (exact on a plane, and on a depth step it keeps one side instead of
  // averaging across).
  const double pitch = std::max(width / nx, height / ny);
  const int bx = std::max(1, static_cast<int>(std::ceil(width / pitch))) + 1;
  const int by = std::max(1, static_cast<int>(std::ceil(height / pitch))) + 1;
  const double u0 = cu - 0.5 * width, v0 = cv - 0.5 * height;
  auto binOf = [&](double u, double v, int& i, int& j) {
    i = std::clamp(static_cast<int>(std::floor((u - u0) / pitch)), 0, bx - 1);
    j = std::clamp(static_cast<int>(std::floor((v - v0) / pitch)), 0, by - 1);
  };
  std::vector<std::uint32_t> start(static_cast<std::size_t>(bx) * by + 1, 0), order(points.size());
  std::vector<std::uint32_t> bin(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    int i, j;
    binOf(uvh[k].x, uvh[k].y, i, j);
    bin[k] = static_cast<std::uint32_t>(j * bx + i);
    ++start[bin[k] + 1];
  }
  for (std::size_t b = 1; b < start.size(); ++b)
    start[b] += start[b - 1];
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < points.size(); ++k)
      order[next[bin[k]]++] = static_cast<std::uint32_t>(k);
  }
  VertexProperty<double> depth = sheet.addVertexProperty<double>("v:sheet_height", 0.0);
  VertexProperty<std::uint8_t> known = sheet.addVertexProperty<std::uint8_t>("v:sheet_known", 0);
  std::vector<double> near;
  for (VertexId w : sheet.vertices()) {
    const Vec3 q = sheet.position(w);
    const double u = cu + q.x, v = cv + q.y;
    int i, j;
    binOf(u, v, i, j);
    near.clear();
    for (int jj = std::max(0, j - 1); jj <= std::min(by - 1, j + 1); ++jj)
      for (int ii = std::max(0, i - 1); ii <= std::min(bx - 1, i + 1); ++ii) {
        const std::size_t b = static_cast<std::size_t>(jj) * bx + ii;
        for (std::uint32_t k = start[b]; k < start[b + 1]; ++k) {
          const Vec3& c = uvh[order[k]];
          if ((c.x - u) * (c.x - u) + (c.y - v) * (c.y - v) <= pitch * pitch)
            near.push_back(c.z);
        }
      }
    if (near.empty())
      continue;
    std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
    depth[w] = near[near.size() / 2];
    known[w] = 1;
  }
  // Vertices without points: the mean of their known neighbours, front by front.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::pair<VertexId, double>> filled;
    for (VertexId w : sheet.vertices()) {
      if (known[w])
        continue;
      double sum = 0.0;
      int n = 0;
      for (VertexId x : sheet.neighbors(w))
        if (known[x]) {
          sum += depth[x];
          ++n;
        }
      if (n > 0)
        filled.emplace_back(w, sum / n);
    }
    for (const auto& [w, d] : filled) {
      depth[w] = d;
      known[w] = 1;
      changed = true;
    }
  }
  for (VertexId w : sheet.vertices()) {
    const Vec3 q = sheet.position(w);
    sheet.setPosition(w, frame.point(cu + q.x, cv + q.y, depth[w]));
  }
  sheet.removeVertexProperty(depth);
  sheet.removeVertexProperty(known);
  return sheet;
}

double
layeredShare(const std::vector<Vec3>& points)
{
  const PrincipalExtent pe = principalExtent(points);
  if (!(pe.extent[1] > 1e-9 * pe.extent[0]))
    throw InvalidInputError("layered share: the points are collinear");
  return occludedShare(points, pe.centre + (1000.0 * pe.extent[0]) * pe.axis[2]);
}

} // namespace pcl_simplex
