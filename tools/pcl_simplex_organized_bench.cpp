/**
 * \file pcl_simplex_organized_bench.cpp
 * \brief Benchmark: O(1) organized closest point vs. pcl::search::KdTree (KdTreeFLANN) behind
 *        pcl_simplex::SearchClosestPoint, on the Cyberware echo scan fran_cut (cylindrical) and
 *        optionally on organized PCD/PLY clouds (pinhole fit, then the pinhole path).
 *
 * Queries: valid samples displaced along uniformly random directions by a uniformly random
 * length in [0, -displacement]. Timing: single thread, the whole query set after a warm-up pass,
 * best of -repeat runs. KdTreeFLANN's single-point query opens an OpenMP region per call; it is
 * measured as is (set OMP_NUM_THREADS to compare).
 */
#include "tool_io.h"

#include <pcl_simplex/io/cyberware_echo.h>
#include <pcl_simplex/io/cyberware_echo_cloud.h>
#include <pcl_simplex/io/organized_closest_point.h>
#include <pcl_simplex/io/organized_query_factory.h>
#include <pcl_simplex/search_closest_point.h>

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/organized.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

using pcl_simplex::ClosestPointQuery;
using pcl_simplex::Vec3;
using pcl_simplex::io::OrganizedGridClosestPoint;

namespace {

/** Everything the command line sets. */
struct Settings
{
  std::string echo = PCL_SIMPLEX_DEFAULT_ECHO;
  bool crop = false;
  std::vector<std::string> clouds;
  int queries = 100000;
  double displacement = 0.003;
  std::vector<double> max_distance{0.003, 0.01};
  std::vector<int> radius{3, 5};
  int repeat = 3;
  int seed = 1;
};

/** The one place where the options are bound to their fields: help, parsing and ranges. */
pcl_simplex::tools::OptionTable
makeOptions(Settings& s)
{
  using pcl_simplex::tools::Range;
  pcl_simplex::tools::OptionTable t("", "O(1) organized closest point against pcl::search::KdTree on a Cyberware "
                                        "echo scan\n  and on organized .pcd/.ply clouds.");
  t.text("-echo", s.echo, "file", "Cyberware echo file")
    .flag("-crop", s.crop, "keep only the LT/LG data window of the echo file")
    .texts("-cloud", s.clouds, "file", "also fit and benchmark an organized .pcd/.ply cloud")
    .integer("-queries", s.queries, Range::closed(1, 100000000), "n", "number of queries")
    .real("-displacement", s.displacement, Range::atLeast(0), "m", "largest query displacement in metres")
    .reals("-max_distance", s.max_distance, 0, Range::above(0), "m,...", "search radii D in metres")
    .integers("-radius", s.radius, 0, Range::closed(0, pcl_simplex::io::ORGANIZED_MAX_WINDOW_RADIUS_LIMIT), "r,...",
              "window radii of the organized path")
    .integer("-repeat", s.repeat, Range::closed(1, 1000), "n", "timing runs, best taken")
    .integer("-seed", s.seed, Range::closed(0, 2147483647), "n", "random seed")
    .note("Exit codes: 0 done; 1 bad arguments, an unreadable echo file or cloud.");
  return t;
}

std::vector<Vec3>
makeQueries(const std::vector<Vec3>& samples, double displacement, int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Vec3> q;
  q.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec3 dir = pcl_simplex::normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)});
    q.push_back(samples[pick(rng)] + (displacement * uni(rng)) * dir);
  }
  return q;
}

struct Answers
{
  std::vector<Vec3> points;
  std::vector<char> found;
};

/** Best-of-repeat microseconds per query; answers of the last run. */
double
timeQueries(const ClosestPointQuery& query, const std::vector<Vec3>& queries, double D,
            int repeat, Answers& out)
{
  out.points.assign(queries.size(), Vec3{0, 0, 0});
  out.found.assign(queries.size(), 0);
  const std::size_t warm = std::min<std::size_t>(queries.size(), 2000);
  for (std::size_t i = 0; i < warm; ++i)
    out.found[i] = query.closest(queries[i], D, out.points[i]);
  double best = 1e300;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < queries.size(); ++i)
      out.found[i] = query.closest(queries[i], D, out.points[i]);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return best / static_cast<double>(queries.size());
}

struct Comparison
{
  double found = 0, identical = 0, max_diff = 0;
  std::size_t found_mismatch = 0;
};

Comparison
compareTo(const Answers& ref, const Answers& a, const std::vector<Vec3>& queries)
{
  Comparison c;
  std::size_t found = 0, identical = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    found += a.found[i] ? 1 : 0;
    if (ref.found[i] != a.found[i]) {
      ++c.found_mismatch;
      continue;
    }
    if (!a.found[i]) {
      ++identical;
      continue;
    }
    if (ref.points[i] == a.points[i])
      ++identical;
    const double d = std::fabs(pcl_simplex::norm(ref.points[i] - queries[i]) -
                               pcl_simplex::norm(a.points[i] - queries[i]));
    c.max_diff = std::max(c.max_diff, d);
  }
  const double n = static_cast<double>(queries.size());
  c.found = static_cast<double>(found) / n;
  c.identical = static_cast<double>(identical) / n;
  return c;
}

double
exactFraction(const OrganizedGridClosestPoint& org, const std::vector<Vec3>& queries, double D,
              double& mean_cells)
{
  std::size_t exact = 0, cells = 0;
  for (const Vec3& q : queries) {
    Vec3 p{0, 0, 0};
    const pcl_simplex::io::OrganizedSearchResult r = org.search(q, D, p);
    exact += r.exact() ? 1 : 0;
    cells += static_cast<std::size_t>(r.cells);
  }
  mean_cells = static_cast<double>(cells) / static_cast<double>(queries.size());
  return static_cast<double>(exact) / static_cast<double>(queries.size());
}

void
printHeader()
{
  std::printf("  %-34s %9s %8s %10s %11s %8s %7s\n", "path", "us/query", "found", "identical",
              "max|dd| m", "exact", "cells");
}

void
printRow(const char* name, double us, const Comparison& c, double exact = -1, double cells = -1)
{
  std::printf("  %-34s %9.3f %7.3f%% %9.4f%% %11.3g", name, us, 100.0 * c.found,
              100.0 * c.identical, c.max_diff);
  if (exact >= 0)
    std::printf(" %7.3f%% %7.2f", 100.0 * exact, cells);
  else
    std::printf(" %8s %7s", "-", "-");
  if (c.found_mismatch)
    std::printf("  (%zu found/not-found mismatches)", c.found_mismatch);
  std::printf("\n");
}

/** Runs the kd-tree and the organized path(s) over the same cloud and queries. */
void
benchmark(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
          const std::function<std::unique_ptr<OrganizedGridClosestPoint>()>& make_org,
          const char* org_name, const std::vector<double>& radii_d, const std::vector<int>& radii,
          int n_queries, double displacement, int repeat, unsigned seed,
          bool with_organized_neighbor = false)
{
  // kd-tree over the finite points (what SimplexMeshReconstruction does).
  pcl::IndicesPtr finite(new pcl::Indices);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const pcl::PointXYZ& p = (*cloud)[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      finite->push_back(static_cast<pcl::index_t>(i));
  }
  auto t0 = std::chrono::steady_clock::now();
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>(false));
  tree->setInputCloud(cloud, finite);
  auto kd = std::make_shared<pcl_simplex::SearchClosestPoint<pcl::PointXYZ>>(tree, cloud,
                                                                             finite->size());
  auto t1 = std::chrono::steady_clock::now();
  std::unique_ptr<OrganizedGridClosestPoint> org = make_org();
  auto t2 = std::chrono::steady_clock::now();
  std::printf("  build: kd-tree %.1f ms, %s %.1f ms (%zu points; deviation checks included)\n",
              std::chrono::duration<double, std::milli>(t1 - t0).count(), org_name,
              std::chrono::duration<double, std::milli>(t2 - t1).count(), org->size());

  const std::vector<Vec3> samples = org->validPoints();
  const std::vector<Vec3> queries = makeQueries(samples, displacement, n_queries, seed);
  std::printf("  %d queries: samples displaced by U[0, %.4g] m in uniform random directions\n",
              n_queries, displacement);
  for (const double D : radii_d) {
    std::printf("\n  D = max_distance = %.4g m\n", D);
    printHeader();
    Answers ref;
    const double us_kd = timeQueries(*kd, queries, D, repeat, ref);
    printRow("kd-tree (KdTreeFLANN adapter)", us_kd, compareTo(ref, ref, queries));
    if (with_organized_neighbor) {
      // PCL's own projective search (fits a 3x4 projection matrix, searches an image window).
      pcl::search::OrganizedNeighbor<pcl::PointXYZ>::Ptr on(
          new pcl::search::OrganizedNeighbor<pcl::PointXYZ>());
      on->setInputCloud(cloud);
      pcl_simplex::SearchClosestPoint<pcl::PointXYZ> onq(on, cloud, finite->size());
      // It is slow: time the first 2000 queries once, compare on those.
      const std::size_t m = std::min<std::size_t>(queries.size(), 2000);
      const std::vector<Vec3> sub(queries.begin(), queries.begin() + static_cast<std::ptrdiff_t>(m));
      Answers a, ref_sub;
      ref_sub.points.assign(ref.points.begin(), ref.points.begin() + static_cast<std::ptrdiff_t>(m));
      ref_sub.found.assign(ref.found.begin(), ref.found.begin() + static_cast<std::ptrdiff_t>(m));
      const double us = timeQueries(onq, sub, D, 1, a);
      printRow("pcl OrganizedNeighbor (2000 q.)", us, compareTo(ref_sub, a, sub));
    }
    for (const int R : radii) {
      org->setMaxWindowRadius(R);
      org->setFallback(nullptr);
      Answers a;
      const double us = timeQueries(*org, queries, D, repeat, a);
      double cells = 0;
      const double exact = exactFraction(*org, queries, D, cells);
      char name[96];
      std::snprintf(name, sizeof name, "%s R=%d (%dx%d)", org_name, R, 2 * R + 1, 2 * R + 1);
      printRow(name, us, compareTo(ref, a, queries), exact, cells);
      org->setFallback(kd);
      const double us_fb = timeQueries(*org, queries, D, repeat, a);
      std::snprintf(name, sizeof name, "%s R=%d + kd fallback", org_name, R);
      printRow(name, us_fb, compareTo(ref, a, queries), exact, cells);
      org->setFallback(nullptr);
    }
  }
}

void
reportFit(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud,
          const pcl_simplex::io::PinholeFit& fit)
{
  std::printf("\n== %s: %u x %u, organized %s\n", path.c_str(), cloud.width, cloud.height,
              cloud.isOrganized() ? "yes" : "no");
  if (fit.samples == 0 && !fit.ok) {
    std::printf("  pinhole fit: not attempted/failed: %s\n", fit.message.c_str());
    return;
  }
  std::printf("  pinhole fit over %zu valid pixels: fx %.4f fy %.4f cx %.4f cy %.4f\n", fit.samples,
              fit.intrinsics.fx, fit.intrinsics.fy, fit.intrinsics.cx, fit.intrinsics.cy);
  std::printf("  residuals: RMS u %.4g px, RMS v %.4g px, max %.4g px -> %s\n", fit.rms_u,
              fit.rms_v, fit.max_residual,
              fit.ok ? "accepted (pinhole path)" : ("rejected: " + fit.message).c_str());
}

/** Diagnostics for a grid that is not a pinhole image: is u affine in x, v in y/z or y? */
void
reportLinearModels(const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  // Least squares of col ~ a * f + b for several features f; prints RMS residual in pixels.
  auto fitFeature = [&](const char* name, int axis, const std::function<double(const pcl::PointXYZ&, int, int)>& f) {
    double n = 0, mf = 0, mt = 0;
    for (std::uint32_t r = 0; r < cloud.height; ++r)
      for (std::uint32_t c = 0; c < cloud.width; ++c) {
        const pcl::PointXYZ& p = cloud(c, r);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          continue;
        mf += f(p, static_cast<int>(r), static_cast<int>(c));
        mt += axis == 0 ? c : r;
        n += 1;
      }
    if (n < 3)
      return;
    mf /= n;
    mt /= n;
    double sff = 0, sft = 0;
    for (std::uint32_t r = 0; r < cloud.height; ++r)
      for (std::uint32_t c = 0; c < cloud.width; ++c) {
        const pcl::PointXYZ& p = cloud(c, r);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          continue;
        const double df = f(p, static_cast<int>(r), static_cast<int>(c)) - mf;
        sff += df * df;
        sft += df * ((axis == 0 ? c : r) - mt);
      }
    const double a = sft / sff, b = mt - a * mf;
    double se = 0, mx = 0;
    for (std::uint32_t r = 0; r < cloud.height; ++r)
      for (std::uint32_t c = 0; c < cloud.width; ++c) {
        const pcl::PointXYZ& p = cloud(c, r);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          continue;
        const double e = a * f(p, static_cast<int>(r), static_cast<int>(c)) + b - (axis == 0 ? c : r);
        se += e * e;
        mx = std::max(mx, std::fabs(e));
      }
    std::printf("    %-34s scale %12.6g offset %10.4f  RMS %.4g px, max %.4g px\n", name, a, b,
                std::sqrt(se / n), mx);
  };
  std::printf("  other linear models (diagnostic):\n");
  fitFeature("col ~ x/z (pinhole u)", 0, [](const pcl::PointXYZ& p, int, int) { return double(p.x) / p.z; });
  fitFeature("col ~ x (orthographic u)", 0, [](const pcl::PointXYZ& p, int, int) { return double(p.x); });
  fitFeature("col ~ x - half step on odd rows", 0, [](const pcl::PointXYZ& p, int r, int) {
    return double(p.x) - ((r & 1) ? 0.00025 : 0.0);
  });
  fitFeature("row ~ y/z (pinhole v)", 1, [](const pcl::PointXYZ& p, int, int) { return double(p.y) / p.z; });
  fitFeature("row ~ y (orthographic v)", 1, [](const pcl::PointXYZ& p, int, int) { return double(p.y); });
  fitFeature("row ~ z", 1, [](const pcl::PointXYZ& p, int, int) { return double(p.z); });

  // Sheet-of-light model: row = (a y + b z + c) / (d y + e z + 1), a 1-D perspective in the
  // y-z plane (camera centre off the origin). Linear (DLT) least squares, residual in pixels.
  double A[5][6] = {};
  std::size_t n = 0;
  for (std::uint32_t r = 0; r < cloud.height; ++r)
    for (std::uint32_t c = 0; c < cloud.width; ++c) {
      const pcl::PointXYZ& p = cloud(c, r);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        continue;
      const double v = r;
      const double row[5] = {p.y, p.z, 1.0, -v * p.y, -v * p.z};
      for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 5; ++j)
          A[i][j] += row[i] * row[j];
        A[i][5] += row[i] * v;
      }
      ++n;
    }
  for (int i = 0; i < 5; ++i) { // Gauss-Jordan with partial pivoting
    int piv = i;
    for (int k = i + 1; k < 5; ++k)
      if (std::fabs(A[k][i]) > std::fabs(A[piv][i]))
        piv = k;
    for (int j = 0; j < 6; ++j)
      std::swap(A[i][j], A[piv][j]);
    if (A[i][i] == 0.0)
      return;
    for (int k = 0; k < 5; ++k) {
      if (k == i)
        continue;
      const double f = A[k][i] / A[i][i];
      for (int j = i; j < 6; ++j)
        A[k][j] -= f * A[i][j];
    }
  }
  double x[5];
  for (int i = 0; i < 5; ++i)
    x[i] = A[i][5] / A[i][i];
  double se = 0, mx = 0;
  for (std::uint32_t r = 0; r < cloud.height; ++r)
    for (std::uint32_t c = 0; c < cloud.width; ++c) {
      const pcl::PointXYZ& p = cloud(c, r);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        continue;
      const double v = (x[0] * p.y + x[1] * p.z + x[2]) / (x[3] * p.y + x[4] * p.z + 1.0);
      se += (v - r) * (v - r);
      mx = std::max(mx, std::fabs(v - r));
    }
  std::printf("    %-34s RMS %.4g px, max %.4g px (%zu samples)\n",
              "row ~ 1-D perspective in (y, z)", std::sqrt(se / static_cast<double>(n)), mx, n);
}

} // namespace

int
main(int argc, char** argv)
{
  Settings s;
  pcl_simplex::tools::OptionTable table = makeOptions(s);
  std::vector<std::string> files;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, files); code >= 0)
    return code;
  // Every cloud is read before the (long) echo benchmark: an unreadable one is reported first.
  std::vector<pcl::PointCloud<pcl::PointXYZ>::Ptr> clouds;
  for (const std::string& path : s.clouds) {
    clouds.emplace_back(new pcl::PointCloud<pcl::PointXYZ>);
    if (!pcl_simplex::tools::loadPointXYZ(path, *clouds.back()))
      return 1;
  }
  const std::string& echo_path = s.echo;
  const bool crop = s.crop;
  const int n_queries = s.queries, repeat = s.repeat, seed = s.seed;
  const double displacement = s.displacement;
  const std::vector<double>& radii_d = s.max_distance;
  const std::vector<int>& radii = s.radius;
  const char* omp = std::getenv("OMP_NUM_THREADS");
  std::printf("pcl_simplex_organized_bench: single-threaded queries, OMP_NUM_THREADS=%s\n",
              omp ? omp : "(unset)");

  try {
    // ---------------------------------------------------------------- echo, cylindrical path
    pcl_simplex::io::EchoReadOptions options;
    options.crop_to_window = crop;
    const pcl_simplex::io::EchoRangeImage image = pcl_simplex::io::readEchoFile(echo_path, options);
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    pcl_simplex::io::echoToPointCloud(image, *cloud);
    const pcl_simplex::io::CylindricalProjection proj = pcl_simplex::io::echoCylindricalProjection(image);
    std::printf("\n== %s (%s): %d x %d grid, %zu valid samples\n", echo_path.c_str(),
                crop ? "data window" : "whole grid", image.rows, image.cols, image.valid_count);
    std::printf("  cylinder: axis +y, dtheta %.6g rad, dh %.6g m, wrap %s\n", proj.theta_step,
                proj.height_step, proj.wrap ? "yes" : "no");
    {
      auto probe = pcl_simplex::io::makeCylindricalClosestPoint(*cloud, image);
      std::printf("  sample deviation from its cell: height %.3g m, angle half-plane %.3g m\n",
                  probe->heightDeviation(), probe->angleDeviation());
    }
    benchmark(
        cloud,
        [&] {
          return std::unique_ptr<OrganizedGridClosestPoint>(
              pcl_simplex::io::makeCylindricalClosestPoint(*cloud, image));
        },
        "cylindrical", radii_d, radii, n_queries, displacement, repeat,
        static_cast<unsigned>(seed));

    // ---------------------------------------------------------------- organized clouds
    for (std::size_t k = 0; k < clouds.size(); ++k) {
      const std::string& path = s.clouds[k];
      const pcl::PointCloud<pcl::PointXYZ>::Ptr& c = clouds[k];
      pcl_simplex::io::PinholeFit fit;
      std::unique_ptr<pcl_simplex::io::PinholeGridClosestPoint> org;
      if (c->isOrganized())
        org = pcl_simplex::io::makePinholeClosestPoint(*c, {}, &fit);
      else
        fit.message = "not organized";
      reportFit(path, *c, fit);
      if (!org) {
        if (c->isOrganized())
          reportLinearModels(*c);
        continue;
      }
      std::printf("  reprojection deviation: %.3g px (u), %.3g px (v)\n", org->columnDeviation(),
                  org->rowDeviation());
      org.reset();
      benchmark(
          c,
          [&] {
            return std::unique_ptr<OrganizedGridClosestPoint>(
                pcl_simplex::io::makePinholeClosestPoint(*c));
          },
          "pinhole", radii_d, radii, n_queries, displacement, repeat,
          static_cast<unsigned>(seed), true);
    }
  }
  catch (const std::exception& e) {
    pcl::console::print_error("%s\n", e.what());
    return 1;
  }
  return 0;
}
