/** \file pcl_simplex_compare.cpp
 *  \brief Run the simplex-mesh reconstruction and PCL's classic reconstructions (Poisson, greedy
 *         projection, marching cubes Hoppe) on the same input and tabulate quality, time and
 *         peak memory; pcl_tools style.
 *
 * Each method runs in a forked child process: the child reconstructs, writes DIR/<method>.ply
 * atomically, reports its wall time through a pipe and exits; the parent reads the child's peak
 * resident set (ru_maxrss from wait4()), so the memory of each method is measured separately
 * (it includes the parent's resident pages at fork time, reported as the "baseline"). A method
 * that throws, crashes or returns an empty mesh is reported as failed; the tool continues.
 * All evaluation (OpenMP) happens in the parent after the last child, so no child is forked
 * from a process with a running OpenMP pool.
 *
 * Normals for the peers (Poisson, GP3, MC): the input's own normal_x/normal_y/normal_z when
 * present, else pcl::NormalEstimationOMP (k = 20) oriented by a heuristic: toward the sensor
 * origin of a .pcd input when it is not (0, 0, 0), else each normal is flipped to point away
 * from the centroid of the cloud. The centroid rule is only right for roughly star-shaped
 * objects (it is weaker than a minimum-spanning-tree propagation). The simplex method gets the
 * x, y, z only. Normal estimation and spacing are done inside each peer's child, so they are
 * included in that peer's time and memory.
 *
 * Pictures (when built with pcl_simplex_render, unless -no_png): DIR/<method>.png and
 * DIR/side_by_side.png, one camera for all, framing the reference's (else the input's) bounding
 * box. They are drawn by one more forked child, forked before the evaluation (so, like the
 * methods, not from a process with an OpenMP pool), which waits for the labels (method and
 * Chamfer) on a pipe. VTK aborts without an X display: the child checks first, and whatever
 * happens to it only costs the pictures ("PNG rendering skipped: ..."), never the results.
 */
#include "interrupt.h"
#include "tool_io.h"
#include "tool_paths.h"
#ifdef PCL_SIMPLEX_HAVE_RENDER
#include "render/mesh_render.h"
#endif

#include <pcl_simplex/eval/evaluate.h>
#include <pcl_simplex/eval/mesh_loading.h>
#include <pcl_simplex/eval/report.h>
#include <pcl_simplex/simplex_mesh_reconstruction.h>

#include <pcl/common/common.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/gp3.h>
#include <pcl/surface/marching_cubes_hoppe.h>
#include <pcl/surface/poisson.h>

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

using namespace pcl::console;
using pcl_simplex::tools::OptionTable;
using pcl_simplex::tools::Range;
namespace ev = pcl_simplex::eval;
namespace fs = std::filesystem;

namespace {

const char* const kAllMethods[] = {"simplex", "poisson", "gp3", "mc"};
const char* const kDefaultMethods = "simplex,poisson,gp3";
const char* const kDefaultOut = "out/compare";
constexpr int kDefaultDepth = 8;
constexpr long kDefaultSamples = 200000;
constexpr int kNormalK = 20;
constexpr double kGp3Mu = 2.5; // also in the help
constexpr int kMcResolution = 100;

/** Everything the command line sets. */
struct Settings
{
  std::string reference;
  std::string out_dir = kDefaultOut;
  std::string methods = kDefaultMethods;
  int depth = kDefaultDepth;
  long long samples = kDefaultSamples;
  int threads = 0;
  int runs = 1;
  bool no_png = false;
};

/** The one place where the options are bound to their fields: help, parsing and ranges. */
OptionTable
makeOptions(Settings& s)
{
  OptionTable t("input.{pcd,ply}",
                "Reconstructs the input with several methods and compares them (results.md, results.csv,\n"
                "  <method>.ply and the pictures <method>.png, side_by_side.png in the output folder).");
  t.text("-reference", s.reference, "ref.ply",
         "reference mesh; without it the distance input points -> mesh is reported")
    .text("-out", s.out_dir, "DIR", "output folder (created when missing)")
    .text("-methods", s.methods, "LIST", "comma-separated subset of simplex,poisson,gp3,mc")
    .integer("-depth", s.depth, Range::closed(1, 16), "D", "Poisson octree depth")
    .integer("-samples", s.samples, Range::closed(1, 1e9), "N", "surface samples per mesh for the metrics")
    .integer("-threads", s.threads, Range::closed(0, 1024), "T",
             "threads for every method and the metrics, 0 = all cores")
    .integer("-runs", s.runs, Range::closed(1, 1000), "N",
             "run every method N times: time = median of the runs, peak MB = the largest;\n"
             "the mesh of the last run is kept and evaluated")
#ifdef PCL_SIMPLEX_HAVE_RENDER
    .flag("-no_png", s.no_png,
          "do not draw DIR/<method>.png and DIR/side_by_side.png (drawing them\n"
          "needs an X display, headless: xvfb-run -a pcl_simplex_compare ...)")
#else
    .flag("-no_png", s.no_png, "accepted; this build has no PNG rendering (VTK rendering not found)")
#endif
    .positionals(1, 1)
    .note("Peers get the input's normals if it has normal_x/y/z, else NormalEstimationOMP (k = " +
          std::to_string(kNormalK) +
          ")\n  oriented toward the .pcd sensor origin when it is not (0,0,0), else away from the centroid.")
    .note("GP3: radius = 2.5 x mean NN spacing, mu = 2.5, max NN 100, angles as in PCL's tutorial.")
    .note("MC: MarchingCubesHoppe, grid " + std::to_string(kMcResolution) +
          "^3, iso 0, 5% grid extension, voxels farther than 2 cell\n"
          "      diagonals from the data ignored; near-duplicate output vertices welded.")
    .note("Each method runs in a child process; SIGINT/SIGTERM stop the children too and remove their\n"
          "  partial files (a mesh is written under a temporary name, then renamed).")
    .note("Exit codes: 0 compared (some methods may have failed, see the table); 1 bad arguments, unreadable\n"
          "  input or unwritable folder; 2 every method failed (the table is still written).");
  return t;
}

double
now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/** CPU time of this process (all its threads), in seconds. */
double
processCpuSeconds()
{
  struct timespec t;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0)
    return std::nan("");
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/** Everything a child needs (set up before the first fork). */
struct Setup
{
  pcl::PCLPointCloud2 blob;
  pcl::PointCloud<pcl::PointNormal> cloud; // x, y, z and normals (NaN without) of any numeric type
  bool has_normals = false;
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  int depth = kDefaultDepth;
  int threads = 0;
  std::string out_dir;
};

/** Message child -> parent. */
struct ChildReport
{
  double seconds = 0.0;
  double cpu_seconds = 0.0; ///< CPU time of the child's threads over the same span
  char note[240] = {0};
};

void
setNote(ChildReport& r, const std::string& s)
{
  std::snprintf(r.note, sizeof(r.note), "%s", s.c_str());
}

/** Mean distance to the nearest other point, queried for a subsample of at most 2000 points
 * against a kd-tree on the whole cloud. */
double
meanSpacing(const pcl::PointCloud<pcl::PointNormal>::ConstPtr& cloud)
{
  pcl::search::KdTree<pcl::PointNormal> tree;
  tree.setInputCloud(cloud);
  const std::size_t n = cloud->size();
  const std::size_t step = std::max<std::size_t>(1, n / 2000);
  std::vector<int> idx(2);
  std::vector<float> d2(2);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; i += step) {
    if (tree.nearestKSearch((*cloud)[i], 2, idx, d2) < 2)
      continue;
    sum += std::sqrt(static_cast<double>(d2[1]));
    ++count;
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

/** Finite points with finite (given or estimated + oriented) normals. */
pcl::PointCloud<pcl::PointNormal>::Ptr
peerCloud(const Setup& s, std::string& note)
{
  pcl::PointCloud<pcl::PointNormal>::Ptr out(new pcl::PointCloud<pcl::PointNormal>);
  if (s.has_normals) {
    for (const auto& p : s.cloud)
      if (pcl::isFinite(p) && std::isfinite(p.normal_x) && std::isfinite(p.normal_y) &&
          std::isfinite(p.normal_z) && (p.normal_x != 0.f || p.normal_y != 0.f || p.normal_z != 0.f))
        out->push_back(p);
    note = "input normals";
    return out;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : s.cloud)
    if (pcl::isFinite(p))
      xyz->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(xyz);
  ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setKSearch(kNormalK);
  ne.setNumberOfThreads(static_cast<unsigned>(s.threads));
  const bool use_origin = s.origin.squaredNorm() > 0.f;
  if (use_origin)
    ne.setViewPoint(s.origin.x(), s.origin.y(), s.origin.z());
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  Eigen::Vector4f c = Eigen::Vector4f::Zero();
  for (const auto& p : *xyz)
    c += Eigen::Vector4f(p.x, p.y, p.z, 1.f);
  if (c.w() > 0.f)
    c /= c.w();
  for (std::size_t i = 0; i < xyz->size(); ++i) {
    pcl::Normal n = normals[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z))
      continue;
    const pcl::PointXYZ& p = (*xyz)[i];
    if (!use_origin &&
        (p.x - c.x()) * n.normal_x + (p.y - c.y()) * n.normal_y + (p.z - c.z()) * n.normal_z < 0.f) {
      n.normal_x = -n.normal_x;
      n.normal_y = -n.normal_y;
      n.normal_z = -n.normal_z;
    }
    pcl::PointNormal q;
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    q.normal_x = n.normal_x;
    q.normal_y = n.normal_y;
    q.normal_z = n.normal_z;
    q.curvature = n.curvature;
    out->push_back(q);
  }
  note = use_origin ? "estimated normals, toward sensor origin" : "estimated normals, away from centroid";
  return out;
}

/** Marching cubes writes one vertex per triangle corner, and neighbouring cubes interpolate a shared
 * edge in opposite directions, so copies differ in the last bits: merge vertices closer than tol
 * (kd-tree radius search), drop the triangles that collapse. \return vertices removed. */
std::size_t
weldNearDuplicates(pcl::PolygonMesh& mesh, float tol)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr pts(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::fromPCLPointCloud2(mesh.cloud, *pts);
  if (pts->empty())
    return 0;
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(pts);
  std::vector<int> map(pts->size(), -1);
  pcl::PointCloud<pcl::PointXYZ> kept;
  pcl::Indices idx;
  std::vector<float> d2;
  for (std::size_t i = 0; i < pts->size(); ++i) {
    if (map[i] >= 0)
      continue;
    const int id = static_cast<int>(kept.size());
    kept.push_back((*pts)[i]);
    map[i] = id;
    if (!pcl::isFinite((*pts)[i]))
      continue;
    tree.radiusSearch((*pts)[i], tol, idx, d2);
    for (const auto j : idx)
      if (map[j] < 0)
        map[j] = id;
  }
  std::vector<pcl::Vertices> polygons;
  polygons.reserve(mesh.polygons.size());
  for (const auto& poly : mesh.polygons) {
    pcl::Vertices v;
    for (const auto k : poly.vertices) {
      const auto m = static_cast<std::uint32_t>(map[k]);
      if (std::find(v.vertices.begin(), v.vertices.end(), m) == v.vertices.end())
        v.vertices.push_back(m);
    }
    if (v.vertices.size() >= 3)
      polygons.push_back(v);
  }
  mesh.polygons.swap(polygons);
  pcl::toPCLPointCloud2(kept, mesh.cloud);
  return pts->size() - kept.size();
}

/** Resident set size now, in MB (from /proc/self/statm), or NaN. */
double
currentRssMb()
{
  std::ifstream f("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  if (!(f >> pages_total >> pages_resident))
    return std::nan("");
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/** Runs in the child. Returns the exit code (0 ok, 2 empty mesh, 3 write failed, 4 exception). */
int
runMethod(const std::string& method, const Setup& s, ChildReport& report)
{
  const double t0 = now();
  const double cpu0 = processCpuSeconds();
  pcl::PolygonMesh mesh;
  std::string note;
  try {
    if (method == "simplex") {
      pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
      pcl::copyPointCloud(s.cloud, *cloud);
      pcl::SimplexMeshReconstruction<pcl::PointXYZ> simplex;
      simplex.setNumberOfThreads(s.threads);
      simplex.setInputCloud(cloud);
      simplex.reconstruct(mesh);
      note = "xyz only, default parameters";
      // pcl_simplex_reconstruct exits 3 when its mesh still crosses itself; here the mesh is kept
      // and measured (the self-intersecting pairs of the table), and the note says so.
      const pcl_simplex::UntangleReport& u = simplex.getResult().untangled;
      if (u.initial_triangles > 0) {
        char buf[200];
        std::snprintf(buf, sizeof(buf), "; %zu self-intersecting triangles, %zu after %d untangle passes%s",
                      u.initial_triangles, u.final_triangles, u.passes,
                      u.final_triangles > 0 ? " (crosses itself: pcl_simplex_reconstruct would exit 3)" : "");
        note += buf;
      }
    }
    else {
      pcl::PointCloud<pcl::PointNormal>::Ptr cloud = peerCloud(s, note);
      if (cloud->size() < 3) {
        setNote(report, "fewer than 3 points with a normal");
        report.seconds = now() - t0;
        report.cpu_seconds = processCpuSeconds() - cpu0;
        return 2;
      }
      if (method == "poisson") {
        pcl::Poisson<pcl::PointNormal> poisson;
        poisson.setDepth(s.depth);
        poisson.setThreads(s.threads > 0 ? s.threads
                                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
        poisson.setInputCloud(cloud);
        poisson.reconstruct(mesh);
        note += ", depth " + std::to_string(s.depth);
      }
      else if (method == "gp3") {
        const double spacing = meanSpacing(cloud);
        pcl::search::KdTree<pcl::PointNormal>::Ptr tree(new pcl::search::KdTree<pcl::PointNormal>);
        tree->setInputCloud(cloud);
        pcl::GreedyProjectionTriangulation<pcl::PointNormal> gp3;
        gp3.setSearchRadius(kGp3Mu * spacing);
        gp3.setMu(kGp3Mu);
        gp3.setMaximumNearestNeighbors(100);
        gp3.setMaximumSurfaceAngle(M_PI / 4);
        gp3.setMinimumAngle(M_PI / 18);
        gp3.setMaximumAngle(2 * M_PI / 3);
        gp3.setNormalConsistency(false);
        gp3.setInputCloud(cloud);
        gp3.setSearchMethod(tree);
        gp3.reconstruct(mesh);
        char buf[96];
        std::snprintf(buf, sizeof(buf), ", radius %.4g (spacing %.4g)", kGp3Mu * spacing, spacing);
        note += buf;
      }
      else { // mc
        Eigen::Vector4f mn, mx;
        pcl::getMinMax3D(*cloud, mn, mx);
        const float cell = (mx - mn).head<3>().maxCoeff() / static_cast<float>(kMcResolution);
        pcl::MarchingCubesHoppe<pcl::PointNormal> mc;
        mc.setIsoLevel(0.0f);
        mc.setGridResolution(kMcResolution, kMcResolution, kMcResolution);
        mc.setPercentageExtendGrid(0.05f);
        // PCL 1.13 compares the *squared* nearest-point distance with dist_ignore: pass the square.
        const float ignore = 2.0f * std::sqrt(3.0f) * cell;
        mc.setDistanceIgnore(ignore * ignore);
        pcl::search::KdTree<pcl::PointNormal>::Ptr tree(new pcl::search::KdTree<pcl::PointNormal>);
        tree->setInputCloud(cloud);
        mc.setSearchMethod(tree);
        mc.setInputCloud(cloud);
        mc.reconstruct(mesh);
        const std::size_t merged = weldNearDuplicates(mesh, 1e-4f * cell);
        note += ", grid 100^3, " + std::to_string(merged) + " near-duplicate vertices welded";
      }
    }
  } catch (const std::exception& e) {
    report.seconds = now() - t0;
    report.cpu_seconds = processCpuSeconds() - cpu0;
    setNote(report, std::string("exception: ") + e.what());
    return 4;
  } catch (...) {
    report.seconds = now() - t0;
    report.cpu_seconds = processCpuSeconds() - cpu0;
    setNote(report, "unknown exception");
    return 4;
  }
  report.seconds = now() - t0;
  report.cpu_seconds = processCpuSeconds() - cpu0;
  if (mesh.polygons.empty() || mesh.cloud.width * mesh.cloud.height == 0) {
    setNote(report, note + "; empty mesh");
    return 2;
  }
  setNote(report, note);
  if (!pcl_simplex::tools::saveMeshAtomically(s.out_dir + "/" + method + ".ply", mesh))
    return 3;
  return 0;
}

struct Result
{
  std::string method;
  bool ok = false;
  std::string status;
  std::string note;
  double seconds = 0.0;
  double cpu_seconds = 0.0;   ///< CPU time of the method's threads (median of the runs)
  double peak_mb = 0.0;
  int runs = 1;               ///< runs measured (seconds: their median, peak_mb: their largest)
  double seconds_min = 0.0;   ///< fastest and slowest run
  double seconds_max = 0.0;
  bool evaluated = false;
  ev::EvaluationReport report; // with reference
  ev::CloudDistance cloud;     // without reference
  ev::TopologyReport topology;
};

void
forkAndRun(const std::string& method, const Setup& s, Result& r)
{
  r.method = method;
  int fds[2];
  if (pipe(fds) != 0) {
    r.status = "failed: pipe()";
    return;
  }
  std::fflush(nullptr);
  const double t0 = now();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    r.status = "failed: fork()";
    return;
  }
  if (pid == 0) {
    pcl_simplex::tools::interrupt::setUpChild(parent); // dies with the parent
    close(fds[0]);
    ChildReport report;
    const int code = runMethod(method, s, report);
    ssize_t w = write(fds[1], &report, sizeof(report));
    (void)w;
    close(fds[1]);
    std::fflush(nullptr);
    _exit(code);
  }
  close(fds[1]);
  // Interrupted, the parent stops the child and removes its temporary mesh (the child removes it
  // too, unless it is killed with SIGKILL).
  pcl_simplex::tools::interrupt::addChild(pid);
  const pcl_simplex::tools::interrupt::RegisteredFile child_tmp(
    pcl_simplex::tools::temporaryMeshPath(s.out_dir + "/" + method + ".ply", static_cast<long>(pid)));
  int status = 0;
  struct rusage usage;
  std::memset(&usage, 0, sizeof(usage));
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  pcl_simplex::tools::interrupt::forgetChild(pid);
  const double wall = now() - t0;
  ChildReport report;
  const ssize_t got = read(fds[0], &report, sizeof(report));
  close(fds[0]);
  r.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0; // kB on Linux
  const bool have_report = got == static_cast<ssize_t>(sizeof(report));
  r.seconds = have_report ? report.seconds : wall;
  r.cpu_seconds = have_report ? report.cpu_seconds
                              : static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                                  1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (have_report) {
    report.note[sizeof(report.note) - 1] = '\0';
    r.note = report.note;
  }
  if (WIFSIGNALED(status)) {
    r.status = std::string("failed: signal ") + std::to_string(WTERMSIG(status)) + " (" +
               strsignal(WTERMSIG(status)) + ")";
    return;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  switch (code) {
  case 0:
    r.ok = true;
    r.status = "ok";
    break;
  case 2:
    r.status = "failed: empty mesh";
    break;
  case 3:
    r.status = "failed: cannot write mesh";
    break;
  case 4:
    r.status = "failed: " + r.note;
    break;
  default:
    r.status = "failed: exit code " + std::to_string(code);
  }
}

std::string
fmt(double v, const char* f = "%.6g")
{
  if (!std::isfinite(v))
    return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

bool
writeAtomically(const std::string& path, const std::string& text)
{
  const std::string tmp = path + ".tmp";
  const pcl_simplex::tools::interrupt::RegisteredFile registered(tmp);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f)
      return false;
    f << text;
    if (!f.flush())
      return false;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  return !ec;
}

/** Cells of one row, in column order (empty strings for a failed method). */
std::vector<std::string>
rowCells(const Result& r, bool with_reference)
{
  std::vector<std::string> c;
  c.push_back(r.method);
  c.push_back(r.status);
  const bool e = r.ok && r.evaluated;
  const ev::TopologyReport& t = r.topology;
  c.push_back(e ? std::to_string(t.referenced_vertices) : "");
  c.push_back(e ? std::to_string(t.faces) : "");
  if (with_reference) {
    const bool v = e && r.report.distances.valid;
    c.push_back(v ? fmt(r.report.distances.chamfer_l1) : "");
    c.push_back(v ? fmt(r.report.distances.hd95) : "");
    c.push_back(v ? fmt(r.report.distances.normal_consistency, "%.4f") : "");
  }
  else {
    const bool v = e && r.cloud.valid;
    c.push_back(v ? fmt(r.cloud.distance.mean) : "");
    c.push_back(v ? fmt(r.cloud.distance.p95) : "");
    c.push_back("");
  }
  c.push_back(e ? (t.watertight ? "yes" : "no") : "");
  c.push_back(e ? std::to_string(t.boundary_edges) : "");
  c.push_back(e ? std::to_string(t.non_manifold_edges) : "");
  c.push_back(e ? std::to_string(t.components) : "");
  c.push_back(e ? (t.genus >= 0 ? std::to_string(t.genus) : std::string("undefined")) : "");
  c.push_back(e ? std::to_string(t.euler_characteristic) : "");
  c.push_back(e && t.self_intersections_computed ? std::to_string(t.self_intersections.pairs) : "");
  c.push_back(fmt(r.seconds, "%.2f"));
  c.push_back(fmt(r.cpu_seconds, "%.2f"));
  c.push_back(fmt(r.peak_mb, "%.1f"));
  c.push_back(std::to_string(r.runs));
  return c;
}

std::string
csvQuote(const std::string& s)
{
  if (s.find_first_of(",\"\n") == std::string::npos)
    return s;
  std::string q = "\"";
  for (char ch : s)
    q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

#ifdef PCL_SIMPLEX_HAVE_RENDER
namespace rd = pcl_simplex::tools::render;

/** Bounding box of the finite points, VTK order (xmin, xmax, ymin, ymax, zmin, zmax); false if none. */
bool
boxOf(const std::vector<pcl_simplex::Vec3>& points, std::array<double, 6>& box)
{
  bool any = false;
  for (const auto& p : points) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      continue;
    for (int k = 0; k < 3; ++k) {
      box[2 * k] = any ? std::min(box[2 * k], p[k]) : p[k];
      box[2 * k + 1] = any ? std::max(box[2 * k + 1], p[k]) : p[k];
    }
    any = true;
  }
  return any;
}


constexpr int kRenderTimeoutSeconds = 600;

/** The picture child: pid, the pipe the parent writes the labels to, the pipe it reports on. */
struct RenderChild
{
  pid_t pid = -1;
  int labels_fd = -1;
  int report_fd = -1;
};

std::string
readToEnd(int fd)
{
  std::string text;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

void
writeAll(int fd, const std::string& text)
{
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return;
    done += static_cast<std::size_t>(n);
  }
}

/** In the child: waits for one label per method (EOF ends them), then draws DIR/<method>.png for
 * every method with a mesh and DIR/side_by_side.png (failed methods give empty, labelled panels).
 * \return exit code: 0 all written, 2 no display, 1 some picture failed. */
int
renderPictures(int labels_fd, int report_fd, const std::vector<Result>& results, const std::string& out_dir,
               const rd::Box& frame)
{
  std::vector<std::string> labels;
  {
    std::stringstream ss(readToEnd(labels_fd));
    std::string line;
    while (std::getline(ss, line))
      labels.push_back(line);
  }
  close(labels_fd);
  for (std::size_t i = labels.size(); i < results.size(); ++i)
    labels.push_back(results[i].method);
  std::string why;
  if (!rd::displayAvailable(&why)) {
    writeAll(report_fd, why);
    return 2;
  }
  rd::RenderOptions options;
  options.frame = frame;
  std::vector<pcl::PolygonMesh> meshes(results.size());
  std::vector<bool> have(results.size(), false);
  std::string report;
  int code = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].ok)
      continue;
    const std::string base = out_dir + "/" + results[i].method;
    have[i] = pcl_simplex::tools::loadMesh(base + ".ply", meshes[i]);
    if (!have[i])
      continue;
    const rd::RenderResult r = rd::renderMeshToPng(meshes[i], labels[i], options, base + ".png");
    if (!r.ok) {
      report += results[i].method + ".png: " + r.message + "; ";
      code = 1;
    }
  }
  std::vector<rd::Panel> panels;
  for (std::size_t i = 0; i < results.size(); ++i)
    panels.push_back(rd::Panel{have[i] ? &meshes[i] : nullptr, labels[i]});
  const rd::RenderResult r = rd::renderPanelsToPng(panels, options, out_dir + "/side_by_side.png");
  if (!r.ok) {
    report += "side_by_side.png: " + r.message;
    code = 1;
  }
  writeAll(report_fd, report);
  return code;
}

/** Fork the picture child now (before the evaluation); it waits for finishPictures(). */
RenderChild
startPictures(const std::vector<Result>& results, const std::string& out_dir, const rd::Box& frame,
              std::string& error)
{
  RenderChild c;
  int labels[2], report[2];
  if (pipe(labels) != 0) {
    error = "pipe() failed";
    return c;
  }
  if (pipe(report) != 0) {
    close(labels[0]);
    close(labels[1]);
    error = "pipe() failed";
    return c;
  }
  std::fflush(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    for (int fd : {labels[0], labels[1], report[0], report[1]})
      close(fd);
    error = "fork() failed";
    return c;
  }
  if (pid == 0) {
    pcl_simplex::tools::interrupt::setUpChild(parent); // dies with the parent
    close(labels[1]);
    close(report[0]);
    int code = 1;
    try {
      code = renderPictures(labels[0], report[1], results, out_dir, frame);
    } catch (...) {
      writeAll(report[1], "unexpected exception");
    }
    close(report[1]);
    std::fflush(nullptr);
    _exit(code);
  }
  close(labels[0]);
  close(report[1]);
  pcl_simplex::tools::interrupt::addChild(pid);
  c.pid = pid;
  c.labels_fd = labels[1];
  c.report_fd = report[0];
  return c;
}

/** Send the labels, wait for the child (at most kRenderTimeoutSeconds, then it is killed).
 * \return true if every picture was written; message: the child's report or what went wrong. */
bool
finishPictures(RenderChild& c, const std::vector<std::string>& labels, std::string& message)
{
  std::string text;
  for (std::string l : labels) {
    std::replace(l.begin(), l.end(), '\n', ' ');
    text += l + "\n";
  }
  void (*previous)(int) = std::signal(SIGPIPE, SIG_IGN); // the child may be gone already
  writeAll(c.labels_fd, text);
  close(c.labels_fd);
  std::signal(SIGPIPE, previous);
  c.labels_fd = -1;

  const double deadline = now() + kRenderTimeoutSeconds;
  bool timed_out = false;
  std::string report;
  char buf[4096];
  for (;;) {
    const double left = deadline - now();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    struct pollfd p = {c.report_fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min(left, 1.0) * 1000) + 1);
    if (ready < 0 && errno == EINTR)
      continue;
    if (ready < 0)
      break;
    if (ready == 0)
      continue;
    const ssize_t n = read(c.report_fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      break;
    report.append(buf, static_cast<std::size_t>(n));
  }
  close(c.report_fd);
  c.report_fd = -1;
  if (timed_out)
    kill(c.pid, SIGKILL);
  int status = 0;
  while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  pcl_simplex::tools::interrupt::forgetChild(c.pid);
  c.pid = -1;
  if (timed_out) {
    message = "the renderer took more than " + std::to_string(kRenderTimeoutSeconds) + " s and was stopped";
    return false;
  }
  if (WIFSIGNALED(status)) {
    message = std::string("the renderer died from signal ") + std::to_string(WTERMSIG(status)) + " (" +
              strsignal(WTERMSIG(status)) + ")" + (report.empty() ? "" : ": " + report);
    return false;
  }
  message = report;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (message.empty())
      message = "the renderer failed (exit code " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    return false;
  }
  return true;
}
#endif // PCL_SIMPLEX_HAVE_RENDER

} // namespace

int
main(int argc, char** argv)
{
  Settings settings;
  OptionTable table = makeOptions(settings);
  std::vector<std::string> positional;
  if (const int code = pcl_simplex::tools::parseArguments(table, argc, argv, positional); code >= 0)
    return code;
  print_info("Compare surface reconstructions. For more information, use: %s -h\n", argv[0]);
  const std::string input = positional[0];
  const std::string& reference_path = settings.reference;
  const std::string& out_dir = settings.out_dir;
  const long long samples = settings.samples;
  const bool no_png = settings.no_png;
  std::vector<std::string> methods;
  {
    std::stringstream ss(settings.methods);
    std::string m;
    while (std::getline(ss, m, ',')) {
      if (m.empty())
        continue;
      bool known = false;
      for (const char* k : kAllMethods)
        known = known || m == k;
      if (!known) {
        print_error("Unknown method '%s' in -methods (expected simplex, poisson, gp3, mc)\n", m.c_str());
        return 1;
      }
      if (std::find(methods.begin(), methods.end(), m) == methods.end())
        methods.push_back(m);
    }
  }
  if (methods.empty()) {
    print_error("-methods lists no method\n");
    return 1;
  }

  std::string error;
  Setup s;
  s.depth = settings.depth;
  s.threads = settings.threads;
  s.out_dir = out_dir;
  print_highlight("Loading ");
  print_value("%s\n", input.c_str());
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  if (!pcl_simplex::tools::loadCloud(input, s.blob, &origin))
    return 1;
  if (!pcl_simplex::tools::toPointNormal(s.blob, s.cloud, s.has_normals, error)) {
    print_error("Cannot read the points of %s: %s\n", input.c_str(), error.c_str());
    return 1;
  }
  s.origin = origin.head<3>();
  print_info("  %zu points, %s\n", s.cloud.size(), s.has_normals ? "with normals" : "no normals (peers estimate them)");

  pcl_simplex::TriangleMesh reference;
  const bool with_reference = !reference_path.empty();
  if (with_reference && !pcl_simplex::tools::loadEvalMesh(reference_path, reference))
    return 1;
  std::vector<pcl_simplex::Vec3> input_points;
  if (!with_reference && !ev::pointsFromCloud(s.blob, input_points, &error)) {
    print_error("Cannot read the input points: %s\n", error.c_str());
    return 1;
  }

  // Before any work: the folder is writable and none of its outputs is an input (they are removed
  // below, so that no result of an earlier run stands beside this one's).
  if (!pcl_simplex::tools::prepareOutputFolder(out_dir, error)) {
    print_error("%s\n", error.c_str());
    return 1;
  }
  std::vector<std::string> outputs = {out_dir + "/results.md", out_dir + "/results.csv",
                                      out_dir + "/side_by_side.png"};
  for (const auto& m : methods)
    for (const char* ext : {".ply", ".json", ".png"})
      outputs.push_back(out_dir + "/" + m + ext);
  for (const std::string& in : {input, reference_path})
    if (!in.empty() && !pcl_simplex::tools::checkNotAnOutput(in, outputs, error)) {
      print_error("%s\n", error.c_str());
      return 1;
    }

  std::error_code ec;
  for (const std::string& o : outputs)
    fs::remove(o, ec);
  // From here, interrupted (SIGINT, SIGTERM, SIGHUP: parseArguments installed the handler), the
  // tool stops its children (registered in forkAndRun, startPictures) and removes the temporary files.

  double baseline_mb = 0.0; // largest resident set of the parent at a fork

  std::vector<Result> results(methods.size());
  for (std::size_t i = 0; i < methods.size(); ++i) {
    std::vector<double> times, cpu_times;
    double peak = 0.0;
    for (int run = 0; run < settings.runs; ++run) {
      print_highlight("Running ");
      print_value("%s", methods[i].c_str());
      print_info(settings.runs > 1 ? " (run %d of %d)\n" : "\n", run + 1, settings.runs);
      baseline_mb = std::max(baseline_mb, currentRssMb());
      Result r;
      forkAndRun(methods[i], s, r);
      print_info("  %s, %.2f s, peak %.1f MB%s%s\n", r.status.c_str(), r.seconds, r.peak_mb,
                 r.note.empty() ? "" : " - ", r.note.c_str());
      results[i] = r; // the last run's mesh is the one on disk
      if (!r.ok)
        break; // a failed run is the result (its status), not repeated
      times.push_back(r.seconds);
      cpu_times.push_back(r.cpu_seconds);
      peak = std::max(peak, r.peak_mb);
    }
    Result& r = results[i];
    r.runs = std::max<int>(1, static_cast<int>(times.size()));
    r.seconds_min = r.seconds_max = r.seconds;
    if (r.ok && !times.empty()) {
      const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
      };
      r.seconds = median(times);
      r.cpu_seconds = median(cpu_times);
      std::sort(times.begin(), times.end());
      r.seconds_min = times.front();
      r.seconds_max = times.back();
      r.peak_mb = peak;
    }
  }

  // Pictures: the child is forked now, before any OpenMP pool exists in this process.
  std::string pictures_skipped; // why there are no pictures ("" if drawn)
#ifdef PCL_SIMPLEX_HAVE_RENDER
  RenderChild pictures;
  std::array<double, 6> frame = {{-1, 1, -1, 1, -1, 1}};
  const char* frame_of = with_reference ? "the reference's bounding box" : "the input's bounding box";
  if (no_png)
    pictures_skipped = "-no_png";
  else if (!boxOf(with_reference ? reference.points : input_points, frame))
    pictures_skipped = "no finite point to frame";
  else
    pictures = startPictures(results, out_dir, frame, pictures_skipped);
#else
  pictures_skipped = no_png ? "-no_png" : "this build has no PNG rendering (VTK rendering not found)";
#endif

  ev::EvaluationOptions options;
  options.samples = static_cast<std::size_t>(samples);
  options.threads = s.threads;
  ev::TopologyOptions topology_options;
  topology_options.threads = s.threads;
  for (Result& r : results) {
    if (!r.ok)
      continue;
    const std::string mesh_path = out_dir + "/" + r.method + ".ply";
    pcl_simplex::TriangleMesh mesh;
    if (!ev::loadMesh(mesh_path, mesh, &error)) {
      r.ok = false;
      r.status = "failed: cannot read back mesh (" + error + ")";
      continue;
    }
    print_highlight("Evaluating ");
    print_value("%s\n", r.method.c_str());
    if (with_reference) {
      r.report = ev::evaluateReconstruction(mesh, reference, options, topology_options);
      r.topology = r.report.topology;
    }
    else {
      r.cloud = ev::cloudToMeshDistance(input_points, mesh, options);
      r.topology = ev::computeTopology(mesh, topology_options);
    }
    r.evaluated = true;
    ev::JsonObject json;
    json.add("method", r.method).add("seconds", r.seconds).add("peak_mb", r.peak_mb).add("runs", r.runs);
    json.add("seconds_min", r.seconds_min).add("seconds_max", r.seconds_max).add("cpu_seconds", r.cpu_seconds);
    json.add("note", r.note);
    if (with_reference)
      json.add("evaluation", ev::toJson(r.report));
    else
      json.add("cloud_to_mesh", ev::toJson(r.cloud)).add("topology", ev::toJson(r.topology));
    writeAtomically(out_dir + "/" + r.method + ".json", json.str() + "\n");
  }

#ifdef PCL_SIMPLEX_HAVE_RENDER
  if (pictures.pid > 0) {
    std::vector<std::string> labels;
    for (const Result& r : results) {
      std::string label = r.method;
      if (!r.ok)
        label += ": " + r.status.substr(0, 40);
      else if (with_reference && r.evaluated && r.report.distances.valid)
        label += "   Chamfer-L1 " + fmt(r.report.distances.chamfer_l1, "%.3g");
      else if (!with_reference && r.evaluated && r.cloud.valid)
        label += "   input-to-mesh mean " + fmt(r.cloud.distance.mean, "%.3g");
      labels.push_back(label);
    }
    print_highlight("Rendering ");
    print_value("%s/<method>.png, side_by_side.png\n", out_dir.c_str());
    std::string message;
    if (!finishPictures(pictures, labels, message))
      pictures_skipped = message;
  }
#endif
  std::vector<std::string> pictures_written;
  if (pictures_skipped.empty()) {
    for (const Result& r : results)
      if (fs::exists(out_dir + "/" + r.method + ".png"))
        pictures_written.push_back(r.method);
    if (!fs::exists(out_dir + "/side_by_side.png"))
      pictures_skipped = "side_by_side.png was not written";
  }
  if (!pictures_skipped.empty() && !no_png)
    print_warn("PNG rendering skipped: %s\n", pictures_skipped.c_str());

  const std::vector<std::string> headers =
    with_reference
      ? std::vector<std::string>{"method", "status", "vertices", "faces", "Chamfer-L1", "HD95",
                                 "normal consistency", "watertight", "boundary edges", "non-manifold edges",
                                 "components", "genus", "Euler characteristic", "self-intersecting pairs",
                                 "time s", "CPU s", "peak MB", "runs"}
      : std::vector<std::string>{"method", "status", "vertices", "faces", "input-to-mesh mean",
                                 "input-to-mesh p95", "normal consistency", "watertight", "boundary edges",
                                 "non-manifold edges", "components", "genus", "Euler characteristic",
                                 "self-intersecting pairs", "time s", "CPU s", "peak MB", "runs"};
  const std::vector<std::string> csv_headers =
    with_reference
      ? std::vector<std::string>{"method", "status", "vertices", "faces", "chamfer_l1", "hd95",
                                 "normal_consistency", "watertight", "boundary_edges", "nonmanifold_edges",
                                 "components", "genus", "euler", "self_intersecting_pairs", "time_s", "cpu_s",
                                 "peak_mb", "runs"}
      : std::vector<std::string>{"method", "status", "vertices", "faces", "cloud_to_mesh_mean",
                                 "cloud_to_mesh_p95", "normal_consistency", "watertight", "boundary_edges",
                                 "nonmanifold_edges", "components", "genus", "euler", "self_intersecting_pairs",
                                 "time_s", "cpu_s", "peak_mb", "runs"};
  std::ostringstream md, csv;
  md << "# Reconstruction comparison\n\n";
  md << "Input: `" << input << "` (" << s.cloud.size() << " points, "
     << (s.has_normals ? "normals from the input" : "no normals: peers use NormalEstimationOMP k=20, oriented heuristically")
     << ")\n\n";
  if (with_reference)
    md << "Reference: `" << reference_path << "`; " << samples
       << " samples per surface; distances are fractions of the reference bounding-box diagonal.\n\n";
  else
    md << "No reference: distance from every input point to each mesh, as a fraction of the input's "
          "bounding-box diagonal.\n\n";
  for (std::size_t i = 0; i < headers.size(); ++i)
    md << "| " << headers[i] << " ";
  md << "|\n";
  for (std::size_t i = 0; i < headers.size(); ++i)
    md << (i < 2 ? "|---" : "|--:");
  md << "|\n";
  for (std::size_t i = 0; i < csv_headers.size(); ++i)
    csv << (i ? "," : "") << csv_headers[i];
  csv << "\n";
  for (const Result& r : results) {
    const std::vector<std::string> cells = rowCells(r, with_reference);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      std::string cell = cells[i];
      std::replace(cell.begin(), cell.end(), '|', '/');
      md << "| " << (cell.empty() ? "-" : cell) << " ";
      csv << (i ? "," : "") << csvQuote(cells[i]);
    }
    md << "|\n";
    csv << "\n";
  }
  md << "\nNotes:\n";
  for (const Result& r : results)
    md << "- " << r.method << ": " << (r.note.empty() ? "-" : r.note) << "\n";
  md << "- Vertices/faces are counted after welding identical coordinates by the evaluation; "
        "vertices are the referenced ones.\n";
  md << "- Time: wall time of the reconstruction in its child process (peers include normal "
        "estimation when the input has none), without writing the mesh"
     << (settings.runs > 1 ? "; median of the runs (peak MB: the largest of the runs)" : "")
     << ". CPU s: CPU time of all the method's threads over the same span (less sensitive to other load on "
        "the machine than the wall time).\n";
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "- Peak MB: ru_maxrss of the method's forked child: the parent's anonymous pages it "
                "inherits plus what the method touches (the parent had %.1f MB resident at fork, "
                "mostly shared libraries).\n",
                baseline_mb);
  md << buf;
  if (pictures_skipped.empty()) {
#ifdef PCL_SIMPLEX_HAVE_RENDER
    md << "\nPictures (one camera for every method, framing " << frame_of << "):\n\n";
#endif
    md << "![all methods side by side](side_by_side.png)\n\n";
    for (std::size_t i = 0; i < pictures_written.size(); ++i)
      md << (i ? " " : "") << "![" << pictures_written[i] << "](" << pictures_written[i] << ".png)";
    md << (pictures_written.empty() ? "" : "\n");
  }
  else if (!no_png)
    md << "\nNo pictures: " << pictures_skipped << "\n";
  if (!writeAtomically(out_dir + "/results.md", md.str()) || !writeAtomically(out_dir + "/results.csv", csv.str())) {
    print_error("Cannot write the results in %s\n", out_dir.c_str());
    return 1;
  }
  std::printf("\n%s", md.str().c_str());
  print_info("Wrote %s/results.md, %s/results.csv%s\n", out_dir.c_str(), out_dir.c_str(),
             pictures_skipped.empty() ? ", the pictures side_by_side.png and <method>.png" : "");
  if (std::none_of(results.begin(), results.end(), [](const Result& r) { return r.ok; })) {
    print_error("Every method failed (see %s/results.md); exit code 2\n", out_dir.c_str());
    return 2;
  }
  return 0;
}
