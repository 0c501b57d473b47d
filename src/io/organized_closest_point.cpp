#include <pcl_simplex/io/organized_closest_point.h>

#include <pcl_simplex/core/errors.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace pcl_simplex {
namespace io {

namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string
num(double v)
{
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string
vec(const Vec3& v)
{
  return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}

std::size_t
checkGrid(const OrganizedGrid& grid, const char* who)
{
  if (grid.rows < 1 || grid.cols < 1)
    throw InvalidInputError(std::string(who) + ": grid is " + std::to_string(grid.rows) + " x " +
                            std::to_string(grid.cols) + ", expected at least 1 x 1");
  const std::size_t n = static_cast<std::size_t>(grid.rows) * static_cast<std::size_t>(grid.cols);
  if (grid.points.size() != n)
    throw InvalidInputError(std::string(who) + ": grid has " + std::to_string(grid.points.size()) +
                            " points, expected rows * cols = " + std::to_string(n));
  return n;
}

void
checkTolerance(double tolerance, const char* who)
{
  if (!(tolerance > 0.0 && tolerance <= 0.5))
    throw InvalidInputError(std::string(who) + ": tolerance = " + num(tolerance) +
                            " cells, expected in (0, 0.5]");
}

/** Smallest |phi| (mod 2 pi) over the interval between phi1 and phi2. */
double
minWrappedAngle(double phi1, double phi2)
{
  const double lo = std::min(phi1, phi2);
  const double hi = std::max(phi1, phi2);
  const double m = std::ceil(lo / kTwoPi);
  if (m * kTwoPi <= hi)
    return 0.0;
  return std::min(std::fabs(std::remainder(lo, kTwoPi)), std::fabs(std::remainder(hi, kTwoPi)));
}

/** Index rounded and clamped to [0, n - 1]; NaN goes to 0. */
int
clampIndex(double t, int n)
{
  if (!(t > 0.0))
    return 0;
  if (t >= static_cast<double>(n - 1))
    return n - 1;
  return std::min(n - 1, static_cast<int>(std::lround(t)));
}

/**
 * The ring search shared by both projections.
 * row_lb(kr): lower bound on the distance to the samples of the rows outside [r0 - kr, r0 + kr]
 * (infinity when there are none); col_lb(kc) likewise for columns. global_lb bounds every sample.
 */
/** The k nearest samples seen so far, nearest first (k <= ORGANIZED_MAX_NEIGHBORS). */
class NearestSamples
{
public:
  NearestSamples(std::size_t k, double max_distance, Vec3* out) : k_(k), max2_(max_distance * max_distance), out_(out) {}
  /** Squared distance a sample must not exceed to enter: max_distance^2 until k are held. */
  double bound2() const { return count_ < k_ ? max2_ : d2_[k_ - 1]; }
  bool full() const { return count_ == k_; }
  std::size_t count() const { return count_; }
  void offer(double d2, const Vec3& p) // d2 is NaN for a void: never <= bound2()
  {
    if (!(d2 <= bound2()))
      return;
    std::size_t i = count_ < k_ ? count_++ : k_ - 1;
    for (; i > 0 && d2_[i - 1] > d2; --i) {
      d2_[i] = d2_[i - 1];
      out_[i] = out_[i - 1];
    }
    d2_[i] = d2;
    out_[i] = p;
  }

private:
  std::size_t k_;
  double max2_;
  Vec3* out_;
  std::size_t count_ = 0;
  std::array<double, ORGANIZED_MAX_NEIGHBORS> d2_{};
};

template <class RowBound, class ColBound>
OrganizedSearchResult
ringSearch(const OrganizedGrid& g,
           bool wrap,
           int r0,
           int c0,
           int cap,
           const Vec3& q,
           double global_lb,
           const RowBound& row_lb,
           const ColBound& col_lb,
           double max_distance,
           NearestSamples& best)
{
  OrganizedSearchResult result;
  const int rows = g.rows;
  const int cols = g.cols;
  const Vec3* pts = g.points.data();

  auto visit = [&](int r, int c) {
    ++result.cells;
    const Vec3& p = pts[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) +
                        static_cast<std::size_t>(c)];
    const double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
    best.offer(dx * dx + dy * dy + dz * dz, p);
  };
  // Visits row r over the column window of half-width kc.
  auto visitRow = [&](int r, int kc) {
    if (wrap) {
      if (2 * kc + 1 >= cols) {
        for (int c = 0; c < cols; ++c)
          visit(r, c);
      }
      else {
        for (int k = -kc; k <= kc; ++k) {
          int c = c0 + k;
          c += (c < 0) ? cols : (c >= cols ? -cols : 0);
          visit(r, c);
        }
      }
    }
    else {
      const int c_lo = std::max(0, c0 - kc), c_hi = std::min(cols - 1, c0 + kc);
      for (int c = c_lo; c <= c_hi; ++c)
        visit(r, c);
    }
  };
  auto visitCol = [&](int c, int kr) {
    const int r_lo = std::max(0, r0 - kr), r_hi = std::min(rows - 1, r0 + kr);
    for (int r = r_lo; r <= r_hi; ++r)
      visit(r, c);
  };

  visit(r0, c0);
  int kr = 0, kc = 0;
  for (;;) {
    const double lr = row_lb(kr);
    const double lc = col_lb(kc);
    const double lb = std::max(std::min(lr, lc), global_lb);
    const bool found = best.count() > 0;
    if (best.full() && best.bound2() <= lb * lb) {
      result.status = OrganizedSearchStatus::EXACT_FOUND;
      return result;
    }
    if (lb > max_distance || (lr == kInf && lc == kInf)) {
      // Nothing left can be within max_distance (or the whole grid was scanned).
      result.status = found ? OrganizedSearchStatus::EXACT_FOUND : OrganizedSearchStatus::EXACT_NONE;
      return result;
    }
    // The tighter bound limits the proof: widen along that axis (its bound is finite, so it
    // still has cells outside the window).
    const bool grow_rows = lr <= lc;
    int& k = grow_rows ? kr : kc;
    if (k >= cap) {
      result.status = found ? OrganizedSearchStatus::APPROXIMATE_FOUND
                            : OrganizedSearchStatus::APPROXIMATE_NONE;
      return result;
    }
    ++k;
    if (grow_rows) {
      if (r0 - kr >= 0)
        visitRow(r0 - kr, kc);
      if (r0 + kr < rows)
        visitRow(r0 + kr, kc);
    }
    else if (wrap) {
      // With 2 kc + 1 > cols the two new columns coincide or were already visited: harmless.
      int ca = c0 + kc;
      while (ca >= cols)
        ca -= cols;
      int cb = c0 - kc;
      while (cb < 0)
        cb += cols;
      visitCol(ca, kr);
      if (cb != ca)
        visitCol(cb, kr);
    }
    else {
      if (c0 + kc < cols)
        visitCol(c0 + kc, kr);
      if (c0 - kc >= 0)
        visitCol(c0 - kc, kr);
    }
  }
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Grid helpers, base class
// ---------------------------------------------------------------------------------------------

OrganizedGrid
echoToGrid(const EchoRangeImage& image)
{
  OrganizedGrid grid;
  grid.rows = image.rows;
  grid.cols = image.cols;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  grid.points.resize(image.samples.size());
  for (std::size_t i = 0; i < image.samples.size(); ++i) {
    const EchoSample& s = image.samples[i];
    grid.points[i] = s.valid() ? Vec3{s.x, s.y, s.z} : Vec3{nan, nan, nan};
  }
  return grid;
}

OrganizedGridClosestPoint::OrganizedGridClosestPoint(OrganizedGrid grid, const char* class_name)
: grid_(std::move(grid))
{
  checkGrid(grid_, class_name);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Vec3& p : grid_.points) {
    if (OrganizedGrid::isValid(p))
      ++valid_count_;
    else
      p = {nan, nan, nan}; // one representation for voids (the search relies on NaN distances)
  }
  if (valid_count_ == 0)
    throw InvalidInputError(std::string(class_name) + ": the " + std::to_string(grid_.rows) +
                            " x " + std::to_string(grid_.cols) +
                            " grid has no valid sample (all voids)");
}

bool
OrganizedGridClosestPoint::closest(const Vec3& query, double max_distance, Vec3& point) const
{
  return nearest(query, 1, max_distance, &point) == 1;
}

std::size_t
OrganizedGridClosestPoint::nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const
{
  if (k == 0)
    return 0;
  if (k > ORGANIZED_MAX_NEIGHBORS)
    throw InvalidInputError("organized closest point: k = " + std::to_string(k) + ", expected at most " +
                            std::to_string(ORGANIZED_MAX_NEIGHBORS));
  std::size_t count = 0;
  const OrganizedSearchResult r = searchNearest(query, k, max_distance, points, count);
  if (!r.exact() && fallback_)
    return fallback_->nearest(query, k, max_distance, points);
  return count;
}

std::size_t
OrganizedGridClosestPoint::maxNeighbors() const
{
  return fallback_ ? std::min(ORGANIZED_MAX_NEIGHBORS, fallback_->maxNeighbors()) : ORGANIZED_MAX_NEIGHBORS;
}

OrganizedSearchResult
OrganizedGridClosestPoint::search(const Vec3& query, double max_distance, Vec3& point) const
{
  std::size_t count = 0;
  return searchNearest(query, 1, max_distance, &point, count);
}

void
OrganizedGridClosestPoint::setMaxWindowRadius(int radius)
{
  if (radius < 0 || radius > ORGANIZED_MAX_WINDOW_RADIUS_LIMIT)
    throw InvalidInputError("organized closest point: window radius = " + std::to_string(radius) +
                            ", expected 0.." + std::to_string(ORGANIZED_MAX_WINDOW_RADIUS_LIMIT));
  max_radius_ = radius;
}

std::vector<Vec3>
OrganizedGridClosestPoint::validPoints() const
{
  std::vector<Vec3> out;
  out.reserve(valid_count_);
  for (const Vec3& p : grid_.points)
    if (OrganizedGrid::isValid(p))
      out.push_back(p);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Cylindrical
// ---------------------------------------------------------------------------------------------

CylindricalProjection
echoCylindricalProjection(const EchoRangeImage& image)
{
  const EchoHeader& h = image.header;
  if (h.space != EchoSpace::CYLINDRICAL)
    throw InvalidInputError("echoCylindricalProjection: SPACE=CARTESIAN echo grid (orthographic), "
                            "expected SPACE=CYLINDRICAL");
  if (h.lg_incr == 0 || h.lt_incr == 0)
    throw InvalidInputError("echoCylindricalProjection: LGINCR = " + std::to_string(h.lg_incr) +
                            ", LTINCR = " + std::to_string(h.lt_incr) + ", expected non-zero");
  CylindricalProjection p;
  p.origin = {0.0, 0.0, 0.0};
  p.axis = {0.0, 1.0, 0.0};
  p.zero_direction = {0.0, 0.0, -1.0}; // x = r sin(theta), z = -r cos(theta)
  p.quarter_direction = {1.0, 0.0, 0.0};
  const double lg_step = static_cast<double>(h.lg_incr) * 1e-6;
  const double lt_step = static_cast<double>(h.lt_incr) * 1e-6;
  p.theta_step = lg_step;
  p.theta0 = static_cast<double>(image.first_lg - h.lg_min) * lg_step;
  p.height_step = lt_step;
  p.height0 = static_cast<double>(image.first_lt - h.lt_min) * lt_step -
              static_cast<double>(h.nlt / 2) * lt_step;
  p.wrap = image.cols == h.nlg &&
           std::fabs(static_cast<double>(h.nlg) * std::fabs(lg_step) - kTwoPi) <=
               0.5 * std::fabs(lg_step);
  return p;
}

CylindricalGridClosestPoint::CylindricalGridClosestPoint(OrganizedGrid grid,
                                                         const CylindricalProjection& projection,
                                                         double tolerance)
: OrganizedGridClosestPoint(std::move(grid), "CylindricalGridClosestPoint"), proj_(projection)
{
  const char* who = "CylindricalGridClosestPoint";
  checkTolerance(tolerance, who);
  const CylindricalProjection& p = proj_;
  if (!isFinite(p.origin) || !isFinite(p.axis) || !isFinite(p.zero_direction) ||
      !isFinite(p.quarter_direction))
    throw InvalidInputError(std::string(who) + ": non-finite origin or direction");
  for (const Vec3* d : {&p.axis, &p.zero_direction, &p.quarter_direction})
    if (std::fabs(norm(*d) - 1.0) > 1e-6)
      throw InvalidInputError(std::string(who) + ": direction " + vec(*d) + " has length " +
                              num(norm(*d)) + ", expected 1");
  if (std::fabs(dot(p.axis, p.zero_direction)) > 1e-6 ||
      std::fabs(dot(p.axis, p.quarter_direction)) > 1e-6 ||
      std::fabs(dot(p.zero_direction, p.quarter_direction)) > 1e-6)
    throw InvalidInputError(std::string(who) + ": axis " + vec(p.axis) + ", zero direction " +
                            vec(p.zero_direction) + " and quarter direction " +
                            vec(p.quarter_direction) + " are not orthogonal");
  if (!std::isfinite(p.theta0) || !std::isfinite(p.height0) || !std::isfinite(p.theta_step) ||
      !std::isfinite(p.height_step) || p.theta_step == 0.0 || p.height_step == 0.0)
    throw InvalidInputError(std::string(who) + ": theta_step = " + num(p.theta_step) +
                            ", height_step = " + num(p.height_step) +
                            ", expected finite non-zero steps (and finite theta0, height0)");
  const double span = static_cast<double>(grid_.cols) * std::fabs(p.theta_step);
  if (p.wrap && std::fabs(span - kTwoPi) > 0.5 * std::fabs(p.theta_step))
    throw InvalidInputError(std::string(who) + ": wrap set but cols * |theta_step| = " + num(span) +
                            " rad, expected 2 pi within half a step");
  if (!p.wrap && span - std::fabs(p.theta_step) >= kTwoPi)
    throw InvalidInputError(std::string(who) + ": (cols - 1) * |theta_step| = " +
                            num(span - std::fabs(p.theta_step)) +
                            " rad >= 2 pi without wrap: the columns overlap");

  // Pass 1: ranges. Pass 2: deviations from the cells.
  h_min_ = rho_min_ = kInf;
  h_max_ = rho_max_ = -kInf;
  for (const Vec3& s : grid_.points) {
    if (!OrganizedGrid::isValid(s))
      continue;
    const Vec3 d = s - p.origin;
    const double h = dot(d, p.axis);
    const double rho = std::hypot(dot(d, p.zero_direction), dot(d, p.quarter_direction));
    h_min_ = std::min(h_min_, h);
    h_max_ = std::max(h_max_, h);
    rho_min_ = std::min(rho_min_, rho);
    rho_max_ = std::max(rho_max_, rho);
  }
  const double extent = std::max({rho_max_, h_max_ - h_min_, std::fabs(h_min_), std::fabs(h_max_)});
  const double rho_exempt = 1e-9 * extent;
  for (int r = 0; r < grid_.rows; ++r) {
    const double hr = p.height0 + r * p.height_step;
    for (int c = 0; c < grid_.cols; ++c) {
      const Vec3& s = grid_.at(r, c);
      if (!OrganizedGrid::isValid(s))
        continue;
      const Vec3 d = s - p.origin;
      const double h = dot(d, p.axis);
      const double u = dot(d, p.zero_direction), v = dot(d, p.quarter_direction);
      const double rho = std::hypot(u, v);
      const double dh = std::fabs(h - hr);
      if (dh > tolerance * std::fabs(p.height_step))
        throw InvalidInputError(std::string(who) + ": sample (row " + std::to_string(r) + ", col " +
                                std::to_string(c) + ") = " + vec(s) + " has height " + num(h) +
                                ", its row is at " + num(hr) + " (step " + num(p.height_step) +
                                "): more than " + num(tolerance) +
                                " cells off; the projection does not describe this grid");
      dev_height_ = std::max(dev_height_, dh);
      const double theta_c = p.theta0 + c * p.theta_step;
      const double delta = std::fabs(std::remainder(std::atan2(v, u) - theta_c, kTwoPi));
      if (rho > rho_exempt && delta > tolerance * std::fabs(p.theta_step))
        throw InvalidInputError(std::string(who) + ": sample (row " + std::to_string(r) + ", col " +
                                std::to_string(c) + ") = " + vec(s) + " has angle " +
                                num(std::atan2(v, u)) + " rad, its column is at " + num(theta_c) +
                                " (step " + num(p.theta_step) + "): more than " + num(tolerance) +
                                " cells off (a negative radius?); the projection does not describe "
                                "this grid");
      // Distance of the sample from the half-plane of its column.
      const double e = delta <= 0.5 * kPi ? rho * std::sin(delta) : rho;
      dev_angle_ = std::max(dev_angle_, e);
    }
  }
}

OrganizedSearchResult
CylindricalGridClosestPoint::searchNearest(const Vec3& q, std::size_t k, double max_distance, Vec3* points,
                                           std::size_t& count) const
{
  count = 0;
  OrganizedSearchResult none;
  if (!(max_distance > 0.0) || !isFinite(q))
    return none;
  const CylindricalProjection& p = proj_;
  const Vec3 d = q - p.origin;
  const double h = dot(d, p.axis);
  const double u = dot(d, p.zero_direction), v = dot(d, p.quarter_direction);
  const double rho = std::hypot(u, v);
  const double theta = std::atan2(v, u);

  // Every sample: |height difference| >= distance to [h_min, h_max], horizontal >= |rho difference|.
  const double gh = std::max({h_min_ - h, h - h_max_, 0.0});
  const double gr = std::max({rho_min_ - rho, rho - rho_max_, 0.0});
  const double global_lb = std::sqrt(gh * gh + gr * gr);
  if (global_lb > max_distance)
    return none;

  const int rows = grid_.rows, cols = grid_.cols;
  const double t = (h - p.height0) / p.height_step; // fractional row
  const int r0 = clampIndex(t, rows);
  double s; // fractional column, consistent with c0
  int c0;
  if (p.wrap) {
    const double period = kTwoPi / std::fabs(p.theta_step); // ~ cols
    double sr = (theta - p.theta0) / p.theta_step;
    sr -= std::floor(sr / period) * period; // [0, period)
    s = sr;
    c0 = static_cast<int>(std::lround(sr));
    if (c0 >= cols)
      c0 -= cols;
  }
  else {
    const double centre = 0.5 * (cols - 1);
    const double pc = std::remainder(theta - (p.theta0 + centre * p.theta_step), kTwoPi);
    s = centre + pc / p.theta_step;
    c0 = clampIndex(s, cols);
  }
  const double abs_dh = std::fabs(p.height_step);

  auto row_lb = [&](int kr) {
    double lb = kInf;
    const int below = r0 - kr - 1, above = r0 + kr + 1;
    if (below >= 0)
      lb = std::min(lb, (t - below) * abs_dh);
    if (above < rows)
      lb = std::min(lb, (above - t) * abs_dh);
    return lb == kInf ? kInf : std::max(0.0, lb - dev_height_);
  };
  auto col_lb = [&](int kc) {
    double ang = kInf;
    if (p.wrap) {
      if (2 * kc + 1 >= cols)
        return kInf;
      int ca = (c0 + kc + 1) % cols;
      int cb = ((c0 - kc - 1) % cols + cols) % cols;
      // The unscanned columns form one arc ca -> cb that does not contain theta: the smallest
      // angular distance over it is at an end.
      ang = std::min(std::fabs(std::remainder(p.theta0 + ca * p.theta_step - theta, kTwoPi)),
                     std::fabs(std::remainder(p.theta0 + cb * p.theta_step - theta, kTwoPi)));
    }
    else {
      const int right = c0 + kc + 1, left = c0 - kc - 1;
      if (right < cols)
        ang = std::min(ang, minWrappedAngle((right - s) * p.theta_step,
                                            (cols - 1 - s) * p.theta_step));
      if (left >= 0)
        ang = std::min(ang, minWrappedAngle((0 - s) * p.theta_step, (left - s) * p.theta_step));
      if (ang == kInf)
        return kInf;
    }
    // Distance from the query to the half-plane at angular distance ang.
    const double lb = ang >= 0.5 * kPi ? rho : rho * std::sin(ang);
    return std::max(0.0, lb - dev_angle_);
  };
  NearestSamples best(k, max_distance, points);
  const OrganizedSearchResult r = ringSearch(grid_, p.wrap, r0, c0, max_radius_, q, global_lb, row_lb, col_lb,
                                             max_distance, best);
  count = best.count();
  return r;
}

std::unique_ptr<CylindricalGridClosestPoint>
makeEchoClosestPoint(const EchoRangeImage& image)
{
  return std::make_unique<CylindricalGridClosestPoint>(echoToGrid(image),
                                                       echoCylindricalProjection(image));
}

// ---------------------------------------------------------------------------------------------
// Pinhole
// ---------------------------------------------------------------------------------------------

PinholeFit
fitPinholeIntrinsics(const OrganizedGrid& grid)
{
  checkGrid(grid, "fitPinholeIntrinsics");
  PinholeFit fit;
  // Pass 1: means of a = x/z, b = y/z, u = col, v = row.
  double ma = 0, mb = 0, mu = 0, mv = 0;
  std::size_t n = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const Vec3& p = grid.at(r, c);
      if (!OrganizedGrid::isValid(p))
        continue;
      if (!(p.z > 0.0)) {
        fit.message = "sample (row " + std::to_string(r) + ", col " + std::to_string(c) + ") has z = " +
                      num(p.z) + " <= 0: not a range image in its camera frame";
        return fit;
      }
      ma += p.x / p.z;
      mb += p.y / p.z;
      mu += c;
      mv += r;
      ++n;
    }
  fit.samples = n;
  if (n < 3) {
    fit.message = std::to_string(n) + " valid samples, expected at least 3";
    return fit;
  }
  const double inv = 1.0 / static_cast<double>(n);
  ma *= inv, mb *= inv, mu *= inv, mv *= inv;
  // Pass 2: centred second moments.
  double saa = 0, sau = 0, sbb = 0, sbv = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const Vec3& p = grid.at(r, c);
      if (!OrganizedGrid::isValid(p))
        continue;
      const double a = p.x / p.z - ma, b = p.y / p.z - mb;
      saa += a * a;
      sau += a * (c - mu);
      sbb += b * b;
      sbv += b * (r - mv);
    }
  if (!(saa > 0.0) || !(sbb > 0.0)) {
    fit.message = "x/z or y/z is constant over the valid samples (degenerate image)";
    return fit;
  }
  PinholeIntrinsics& k = fit.intrinsics;
  k.fx = sau / saa;
  k.cx = mu - k.fx * ma;
  k.fy = sbv / sbb;
  k.cy = mv - k.fy * mb;
  if (!(std::fabs(k.fx) > 0.0) || !(std::fabs(k.fy) > 0.0) || !std::isfinite(k.fx) ||
      !std::isfinite(k.fy) || !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    fit.message = "the columns (rows) do not depend on x/z (y/z): fx = " + num(k.fx) +
                  ", fy = " + num(k.fy);
    return fit;
  }
  // Pass 3: residuals.
  double su = 0, sv = 0, mx = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const Vec3& p = grid.at(r, c);
      if (!OrganizedGrid::isValid(p))
        continue;
      const double eu = k.fx * p.x / p.z + k.cx - c;
      const double ev = k.fy * p.y / p.z + k.cy - r;
      su += eu * eu;
      sv += ev * ev;
      mx = std::max({mx, std::fabs(eu), std::fabs(ev)});
    }
  fit.rms_u = std::sqrt(su * inv);
  fit.rms_v = std::sqrt(sv * inv);
  fit.max_residual = mx;
  fit.ok = true;
  return fit;
}

PinholeGridClosestPoint::PinholeGridClosestPoint(OrganizedGrid grid,
                                                 const PinholeIntrinsics& intrinsics,
                                                 double tolerance)
: OrganizedGridClosestPoint(std::move(grid), "PinholeGridClosestPoint"), k_(intrinsics)
{
  const char* who = "PinholeGridClosestPoint";
  checkTolerance(tolerance, who);
  if (!std::isfinite(k_.fx) || !std::isfinite(k_.fy) || !std::isfinite(k_.cx) ||
      !std::isfinite(k_.cy) || k_.fx == 0.0 || k_.fy == 0.0)
    throw InvalidInputError(std::string(who) + ": intrinsics fx = " + num(k_.fx) + ", fy = " +
                            num(k_.fy) + ", cx = " + num(k_.cx) + ", cy = " + num(k_.cy) +
                            ", expected finite values and non-zero focal lengths");
  box_min_ = {kInf, kInf, kInf};
  box_max_ = {-kInf, -kInf, -kInf};
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      const Vec3& s = grid_.at(r, c);
      if (!OrganizedGrid::isValid(s))
        continue;
      auto where = [&] {
        return "sample (row " + std::to_string(r) + ", col " + std::to_string(c) + ") = " + vec(s);
      };
      if (!(s.z > 0.0))
        throw InvalidInputError(std::string(who) + ": " + where() +
                                " has z <= 0, expected every sample in front of the camera");
      const double u = k_.fx * s.x / s.z + k_.cx, v = k_.fy * s.y / s.z + k_.cy;
      const double du = std::fabs(u - c), dv = std::fabs(v - r);
      if (du > tolerance || dv > tolerance)
        throw InvalidInputError(std::string(who) + ": " + where() + " reprojects to (col " + num(u) +
                                ", row " + num(v) + "), more than " + num(tolerance) +
                                " px from its pixel: the intrinsics (fx = " + num(k_.fx) +
                                ", fy = " + num(k_.fy) + ", cx = " + num(k_.cx) + ", cy = " +
                                num(k_.cy) + ") do not describe this grid");
      dev_u_ = std::max(dev_u_, du);
      dev_v_ = std::max(dev_v_, dv);
      box_min_ = {std::min(box_min_.x, s.x), std::min(box_min_.y, s.y), std::min(box_min_.z, s.z)};
      box_max_ = {std::max(box_max_.x, s.x), std::max(box_max_.y, s.y), std::max(box_max_.z, s.z)};
    }
}

OrganizedSearchResult
PinholeGridClosestPoint::searchNearest(const Vec3& q, std::size_t k, double max_distance, Vec3* points,
                                       std::size_t& count) const
{
  count = 0;
  OrganizedSearchResult none;
  if (!(max_distance > 0.0) || !isFinite(q))
    return none;
  const double gx = std::max({box_min_.x - q.x, q.x - box_max_.x, 0.0});
  const double gy = std::max({box_min_.y - q.y, q.y - box_max_.y, 0.0});
  const double gz = std::max({box_min_.z - q.z, q.z - box_max_.z, 0.0});
  const double global_lb = std::sqrt(gx * gx + gy * gy + gz * gz);
  if (global_lb > max_distance)
    return none;

  const int rows = grid_.rows, cols = grid_.cols;
  // Start cell: the projection (a query at or behind the camera plane is projected from a tiny
  // positive depth, which lands it on the border; the bounds below stay valid for any query).
  const double z = std::max(q.z, 1e-9 * box_min_.z);
  const int c0 = clampIndex(k_.fx * q.x / z + k_.cx, cols);
  const int r0 = clampIndex(k_.fy * q.y / z + k_.cy, rows);

  // Samples of the columns >= ca satisfy u >= ca - dev, i.e. sgn(fx) (x - a z) >= 0 with
  // a = (ca - dev - cx) / fx (z > 0): a half-space through the camera centre.
  auto plane_lb = [&q](double f, double centre, double dev, int first_out, bool high_side,
                       double q_coord) {
    const double sgn = f > 0.0 ? 1.0 : -1.0;
    if (high_side) { // rows/columns >= first_out: sgn (coord - a z) >= 0
      const double a = (first_out - dev - centre) / f;
      return std::max(0.0, -sgn * (q_coord - a * q.z)) / std::sqrt(1.0 + a * a);
    }
    // rows/columns <= first_out: sgn (coord - b z) <= 0
    const double b = (first_out + dev - centre) / f;
    return std::max(0.0, sgn * (q_coord - b * q.z)) / std::sqrt(1.0 + b * b);
  };
  auto row_lb = [&](int kr) {
    double lb = kInf;
    if (r0 + kr + 1 < rows)
      lb = std::min(lb, plane_lb(k_.fy, k_.cy, dev_v_, r0 + kr + 1, true, q.y));
    if (r0 - kr - 1 >= 0)
      lb = std::min(lb, plane_lb(k_.fy, k_.cy, dev_v_, r0 - kr - 1, false, q.y));
    return lb;
  };
  auto col_lb = [&](int kc) {
    double lb = kInf;
    if (c0 + kc + 1 < cols)
      lb = std::min(lb, plane_lb(k_.fx, k_.cx, dev_u_, c0 + kc + 1, true, q.x));
    if (c0 - kc - 1 >= 0)
      lb = std::min(lb, plane_lb(k_.fx, k_.cx, dev_u_, c0 - kc - 1, false, q.x));
    return lb;
  };
  NearestSamples best(k, max_distance, points);
  const OrganizedSearchResult r = ringSearch(grid_, false, r0, c0, max_radius_, q, global_lb, row_lb, col_lb,
                                             max_distance, best);
  count = best.count();
  return r;
}

} // namespace io
} // namespace pcl_simplex
