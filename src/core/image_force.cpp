#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/image_force.h>

#include "parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pcl_simplex {

namespace {

/** The searched part of a normal line: voxel coordinates u0 + t du for t in [lo, hi] (world units). */
struct Line
{
  Vec3 u0, du;
  double lo = 0.0, hi = 0.0;
};

/** The line p + t n, |t| <= range, clipped to the box of the voxel centres; false when nothing is left
  * (or the input is not finite). n is normalised here. */
bool
clipLine(const VolumeImage& image, const Vec3& p, const Vec3& normal, double range, Line& line)
{
  const double length = norm(normal);
  if (!isFinite(p) || !(length > 0.0) || !std::isfinite(length) || !(range > 0.0))
    return false;
  range = std::min(range, image.bounds().diagonal()); // nothing lies farther inside the box
  const Vec3 n = normal / length;
  const Vec3& s = image.spacing();
  line.u0 = image.worldToVoxel(p);
  line.du = {n.x / s.x, n.y / s.y, n.z / s.z};
  line.lo = -range;
  line.hi = range;
  for (int a = 0; a < 3; ++a) {
    const double top = image.dims()[a] - 1.0;
    if (line.du[a] == 0.0) {
      if (line.u0[a] < 0.0 || line.u0[a] > top)
        return false;
      continue;
    }
    double t1 = -line.u0[a] / line.du[a], t2 = (top - line.u0[a]) / line.du[a];
    if (t1 > t2)
      std::swap(t1, t2);
    line.lo = std::max(line.lo, t1);
    line.hi = std::min(line.hi, t2);
  }
  return line.lo <= line.hi;
}

/** The crossing bracketed by [ta, tb] (crosses(sa, sb)), by the Illinois variant of regula falsi
  * (the bracket shrinks from both sides), down to tol. */
template <class Signal, class Crosses>
double
refine(double ta, double sa, double tb, double sb, double tol, const Signal& signal, const Crosses& crosses)
{
  double fa = sa, fb = sb; // interpolation weights (halved when an end is kept twice)
  int kept = 0;            // -1: a was kept last time, +1: b was
  double t = 0.5 * (ta + tb), previous = ta;
  for (int it = 0; it < 64 && tb - ta > tol; ++it) {
    t = fa != fb ? ta + (tb - ta) * fa / (fa - fb) : 0.5 * (ta + tb);
    if (!(t > ta && t < tb))
      t = 0.5 * (ta + tb);
    if (std::abs(t - previous) <= 0.5 * tol)
      break;
    previous = t;
    const double st = signal(t);
    if (st == 0.0)
      return t;
    if (crosses(sa, st)) {
      tb = t;
      sb = fb = st;
      if (kept == -1)
        fa *= 0.5;
      kept = -1;
    }
    else {
      ta = t;
      sa = fa = st;
      if (kept == 1)
        fb *= 0.5;
      kept = 1;
    }
  }
  return t;
}

/** What a crossing on the line is: the target, one to pass over (the search goes on), or the end of
  * the search in that direction (a surface of the other polarity: the line does not see through it). */
enum class Verdict
{
  Take,
  Pass,
  Stop
};

/** March the line from t0 (0 clamped into it) outward on both sides in steps h; the first crossing
  * (crosses(s(a), s(b)) on a segment a < b) that judge(t, s(a), s(b)) takes, of smallest |t|. */
template <class Signal, class Crosses, class Judge>
bool
marchLine(const Line& line, double h, double tol, const Signal& signal, const Crosses& crosses, const Judge& judge,
          double& t_found)
{
  const double t0 = std::clamp(0.0, line.lo, line.hi);
  const double s0 = signal(t0);
  double t_plus = t0, s_plus = s0, t_minus = t0, s_minus = s0;
  bool plus = t0 < line.hi, minus = t0 > line.lo;
  for (long k = 1; plus || minus; ++k) {
    double best = std::numeric_limits<double>::infinity();
    if (plus) {
      const double b = std::min(t0 + static_cast<double>(k) * h, line.hi);
      const double sb = signal(b);
      bool open = b < line.hi;
      if (crosses(s_plus, sb)) {
        const double t = refine(t_plus, s_plus, b, sb, tol, signal, crosses);
        const Verdict v = judge(t, s_plus, sb);
        if (v == Verdict::Take)
          best = t;
        open = open && v == Verdict::Pass;
      }
      t_plus = b;
      s_plus = sb;
      plus = open;
    }
    if (minus) {
      const double a = std::max(t0 - static_cast<double>(k) * h, line.lo);
      const double sa = signal(a);
      bool open = a > line.lo;
      if (crosses(sa, s_minus)) {
        const double t = refine(a, sa, t_minus, s_minus, tol, signal, crosses);
        const Verdict v = judge(t, sa, s_minus);
        if (v == Verdict::Take && std::abs(t) < std::abs(best))
          best = t;
        open = open && v == Verdict::Pass;
      }
      t_minus = a;
      s_minus = sa;
      minus = open;
    }
    if (std::isfinite(best)) {
      t_found = best;
      return true;
    }
  }
  return false;
}

/** The verdict on a crossing by the direction the image changes in along +t (falls: the object is
  * on the lower-t side), against the polarity sought. */
Verdict
byPolarity(Polarity polarity, bool falls)
{
  if (polarity == Polarity::Any)
    return Verdict::Take;
  return (polarity == Polarity::BrighterInside) == falls ? Verdict::Take : Verdict::Stop;
}

/** March step for a search range: a fraction of a voxel, or range / max_steps when that is longer. */
double
stepLength(const VolumeImage& image, const LineSearchParams& p, double range)
{
  return std::max(p.step * image.minSpacing(), std::min(range, image.bounds().diagonal()) / p.max_steps);
}

} // namespace

void
LineSearchParams::validate() const
{
  detail::requireInRange(step, 0.0, 1.0, true, "line search step");
  if (max_steps < 4 || max_steps > 100000)
    throw InvalidInputError("line search max steps = " + std::to_string(max_steps) + ", expected 4 to 100000");
  detail::requireInRange(tolerance, 0.0, 0.5, true, "line search tolerance");
  detail::requireInRange(near_ratio, 1.0, 1e6, false, "line search near ratio");
  detail::requireInRange(near_slack, 0.0, 100.0, false, "line search near slack");
}

NormalLineSearch::NormalLineSearch(const VolumeImage& image, const LineSearchParams& line,
                                   const SurfaceDistanceMap* near, double object_iso, const char* what)
: image_(image), line_(line), near_(near), object_iso_(object_iso)
{
  if (image.empty())
    throw InvalidInputError(std::string(what) + ": the volume image is empty");
  line.validate();
}

bool
NormalLineSearch::target(const Vec3& position, const Vec3& normal, double max_distance, Vec3& target) const
{
  if (near_ == nullptr)
    return alongLine(position, normal, max_distance, target);
  // Bounded by the distance to the nearest surface point, which is the target where the line finds nothing.
  Vec3 closest;
  if (!(max_distance > 0.0) || !near_->nearest(position, closest))
    return false;
  const double d = norm(closest - position);
  const Vec3& s = image_.spacing();
  const double slack = line_.near_slack * std::max({s.x, s.y, s.z});
  if (alongLine(position, normal, std::min(max_distance, line_.near_ratio * d + slack), target))
    return true;
  if (d > max_distance)
    return false;
  if (std::isfinite(object_iso_) && line_.polarity != Polarity::Any &&
      image_.insideVoxel(image_.worldToVoxel(position))) {
    const double value = image_.sample(position);
    if (line_.polarity == Polarity::BrighterInside ? value >= object_iso_ : value <= object_iso_)
      return false; // inside the object: its nearest iso point is an inner surface
  }
  target = closest;
  return true;
}

void
NormalLineSearch::targetsAlongNormals(const Vec3* positions, const Vec3* normals, std::size_t n, double max_distance,
                                      Vec3* targets, std::uint8_t* found, int threads) const
{
  const long count = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 256) num_threads(detail::threadCount(threads))
  for (long i = 0; i < count; ++i)
    found[i] = target(positions[i], normals[i], max_distance, targets[i]) ? 1 : 0;
}

IsoCrossingQuery::IsoCrossingQuery(const VolumeImage& image, double iso, const LineSearchParams& line,
                                   const SurfaceDistanceMap* near)
: NormalLineSearch(image, line, near, iso, "iso-crossing query"), iso_(iso)
{
  if (!std::isfinite(iso))
    throw InvalidInputError("iso-crossing query: the iso-value is not finite");
}

bool
IsoCrossingQuery::alongLine(const Vec3& position, const Vec3& normal, double max_distance, Vec3& target) const
{
  Line line;
  if (!clipLine(image_, position, normal, max_distance, line))
    return false;
  const float* values = image_.values().data();
  const auto signal = [&](double t) { return image_.interpolate(values, line.u0 + t * line.du) - iso_; };
  const auto crosses = [](double a, double b) { return (a < 0.0) != (b < 0.0); };
  const auto judge = [&](double, double sa, double sb) { return byPolarity(line_.polarity, sa >= 0.0 && sb < 0.0); };
  double t = 0.0;
  const bool found = marchLine(line, stepLength(image_, line_, max_distance), line_.tolerance * image_.minSpacing(),
                               signal, crosses, judge, t);
  if (!found)
    return false;
  target = position + t * (normal / norm(normal));
  return true;
}

GradientEdgeQuery::GradientEdgeQuery(const VolumeImage& image, double min_gradient, const LineSearchParams& line,
                                     int threads, const SurfaceDistanceMap* near, double object_iso)
: NormalLineSearch(image, line, near, object_iso, "gradient-edge query"), min_gradient_(min_gradient)
{
  if (!(std::isfinite(min_gradient) && min_gradient >= 0.0))
    throw InvalidInputError("gradient-edge query: min gradient = " + std::to_string(min_gradient) +
                            ", expected a finite value >= 0");
  magnitude_ = image.gradientMagnitude(threads);
  // log |grad I|: its derivative along the line has the zeros of that of |grad I| (the maxima), and
  // is linear across a Gaussian-blurred edge (|grad I| a Gaussian), so the trilinear interpolant
  // puts its zero on the edge instead of at a cubic's chord (3 times closer on a one-voxel blur).
  float top = 0.0f;
  for (float g : magnitude_)
    top = std::max(top, g);
  const double floor = top > 0.0f ? 1e-6 * top : 1.0;
  log_magnitude_.resize(magnitude_.size());
  const long n = static_cast<long>(magnitude_.size());
#pragma omp parallel for schedule(static) num_threads(detail::threadCount(threads))
  for (long i = 0; i < n; ++i)
    log_magnitude_[static_cast<std::size_t>(i)] = static_cast<float>(std::log(magnitude_[static_cast<std::size_t>(i)] + floor));
}

double
GradientEdgeQuery::gradientMagnitude(const Vec3& world) const
{
  return image_.interpolate(magnitude_.data(), image_.worldToVoxel(world));
}

bool
GradientEdgeQuery::alongLine(const Vec3& position, const Vec3& normal, double max_distance, Vec3& target) const
{
  Line line;
  if (!clipLine(image_, position, normal, max_distance, line))
    return false;
  const Vec3 n = normal / norm(normal);
  const float* g = magnitude_.data();
  const float* log_g = log_magnitude_.data();
  // d log|grad I| / dt: the voxels' central differences of log |grad I| projected on n, interpolated
  // trilinearly (linear within a cell along an axis, so its zero lies inside the cell, not on a voxel).
  const auto signal = [&](double t) {
    const VoxelCell c = image_.cell(line.u0 + t * line.du);
    double s = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
      const double w = c.weight(di, dj, dk);
      if (w == 0.0)
        continue;
      const int i = c.i + di, j = c.j + dj, k = c.k + dk;
      s += w * (n.x * image_.difference(log_g, 0, i, j, k) + n.y * image_.difference(log_g, 1, i, j, k) +
                n.z * image_.difference(log_g, 2, i, j, k));
    }
    return s;
  };
  const auto maximum = [](double a, double b) { return a > 0.0 && b <= 0.0; }; // rising, then falling
  const auto judge = [&](double t, double, double) {
    const Vec3 u = line.u0 + t * line.du;
    if (image_.interpolate(g, u) < min_gradient_)
      return Verdict::Pass; // a weak edge (noise): look on
    return byPolarity(line_.polarity, dot(image_.gradient(image_.voxelToWorld(u)), n) < 0.0);
  };
  double t = 0.0;
  if (!marchLine(line, stepLength(image_, line_, max_distance), line_.tolerance * image_.minSpacing(), signal, maximum,
                 judge, t))
    return false;
  target = position + t * n;
  return true;
}

} // namespace pcl_simplex
