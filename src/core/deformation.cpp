#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/neighbor_cache.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/thread_tuner.h>

#include "parallel.h"
#include "point_grid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

namespace pcl_simplex {

namespace {

using detail::requireInRange;

constexpr std::uint8_t kNoContour = 255;
/** A step never moves a vertex farther than this many reference edge lengths times max_step: edges
  * that grow during a step cannot feed an exponential blow-up. */
constexpr double kMaxStepOverReferenceEdge = 2.0;
/** A vertex's target is looked up again once it moved by this fraction of the mean edge length
  * since its last lookup. */
constexpr double kRequeryFraction = 0.05;
/** A contour vertex is attracted fully by the data's border within this many edge lengths (the
  * holes were opened where no data lies within a few spacings: the border is near)... */
constexpr double kBorderReach = 2.0;
/** ... and not at all beyond this multiple of that (a border of another scan is no target). */
constexpr double kBorderCutoff = 1.5;
/** Cubes of the vertex grid of the data-to-mesh assignment per vertex, at most (memory: 4 bytes
  * each; the grid over a mesh is mostly empty space around a surface). */
constexpr std::size_t kGridCubesPerVertex = 16;

} // namespace

void
DeformationParams::validate() const
{
  requireInRange(alpha, 0.0, 1.0, true, "alpha");
  if (along_rays && !isFinite(ray_origin))
    throw InvalidInputError("the rays' origin is not finite");
  requireInRange(beta, 0.0, 1.0, false, "beta");
  // Below 0.1 the scheme keeps over 90 % of the velocity: oscillations no longer decay within
  // practical iteration counts and the mesh drifts (measured in the stability test).
  requireInRange(damping, 0.1, 1.0, false, "damping");
  requireInRange(distance, 0.0, 1e300, false, "distance D");
  requireInRange(cutoff, 1.0, 100.0, false, "cutoff");
  requireInRange(max_step, 0.0, 1.0, true, "max_step");
  requireInRange(data_attraction, 0.0, 10.0, false, "data attraction");
  requireInRange(attraction_tangential, 0.0, 1.0, false, "attraction tangential fraction");
  if (neighbors < 1 || neighbors > 64)
    throw InvalidInputError("neighbours = " + std::to_string(neighbors) + ", expected 1 to 64");
  if (attraction_smoothing < 0 || attraction_smoothing > 16)
    throw InvalidInputError("attraction smoothing = " + std::to_string(attraction_smoothing) + ", expected 0 to 16");
  if (reassign_every < 1)
    throw InvalidInputError("reassign every = " + std::to_string(reassign_every) + ", expected >= 1");
  if (rigidity < 1 || rigidity > 64)
    throw InvalidInputError("rigidity = " + std::to_string(rigidity) + ", expected an integer in [1, 64]");
  if (threads < 0 || threads > 1024)
    throw InvalidInputError("threads = " + std::to_string(threads) + ", expected 0 (default) to 1024");
}

double
stiffness(double x)
{
  if (x <= 1.0)
    return 1.0;
  const double t = x - 1.0;
  return std::exp(-8.0 * t * t);
}

Deformer::Deformer(SimplexMesh& mesh) : mesh_(mesh), state_(SolverState::of(mesh)) {}

void
Deformer::setParams(const DeformationParams& params)
{
  params.validate();
  params_ = params;
  threads_ = detail::threadCount(params_.threads);
  fixed_threads_ = threads_;
}

void
Deformer::setThreadTuner(ThreadTuner* tuner)
{
  tuner_ = tuner;
  // The work outside the steps (and before the first) runs on the tuner's current choice.
  if (tuner_ != nullptr && params_.threads == 0)
    threads_ = tuner_->best();
}

void
Deformer::refreshTopologyCaches()
{
  const bool topology_changed = topology_revision_ != mesh_.revision();
  const int rings = params_.constraint == ShapeConstraint::MeanCurvatureContinuity ? params_.rigidity : 0;
  if (topology_changed || rings != neighborhood_rings_) {
    neighborhoods_ = rings > 0 ? computeNeighborhoods(mesh_, rings) : Neighborhoods{};
    neighborhood_rings_ = rings;
  }
  if (!topology_changed)
    return;
  topology_revision_ = mesh_.revision();
  contour_slot_.assign(mesh_.vertexCapacity(), kNoContour);
  has_contour_ = false;
  for (VertexId v : mesh_.vertices())
    for (int i = 0; i < 3; ++i)
      if (mesh_.isBoundary(mesh_.vertexFace(v, i))) {
        contour_slot_[v.idx()] = static_cast<std::uint8_t>(i);
        has_contour_ = true;
      }
  reference_edge_ = meanEdgeLength(mesh_);
  // State from the old connectivity: targets and data-point assignment are recomputed.
  targets_revision_ = 0;
  assignment_revision_ = 0;
}

void
Deformer::computeTargetCurvature()
{
  const long n = static_cast<long>(mesh_.vertexCapacity());
  target_h_.resize(static_cast<std::size_t>(n));
  const auto& H = geometry_.mean_curvature;
  const auto& off = neighborhoods_.offsets;
  const auto& idx = neighborhoods_.indices;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (long i = 0; i < n; ++i) {
    const std::uint32_t b = off[i], e = off[i + 1];
    double sum = 0.0;
    for (std::uint32_t k = b; k < e; ++k)
      sum += H[idx[k]];
    target_h_[i] = e > b ? sum / (e - b) : H[i];
  }
}

void
Deformer::computeReverseAttraction()
{
  const std::size_t n = mesh_.vertexCapacity();
  const auto& pos = mesh_.positions();
  const auto& pts = *data_points_;
  const double radius = params_.cutoff * params_.distance;
  const long m = static_cast<long>(pts.size());
  reverse_.resize(n);
  reverse_count_.resize(n);
  if (assignment_revision_ != mesh_.revision() || steps_ - assigned_step_ >= params_.reassign_every ||
      assignment_.size() != pts.size()) {
    // Exact assignment through a grid of cubes about an edge wide over the live vertices: a
    // point near the mesh finds its vertex in the first shells of cubes around it.
    live_.clear();
    for (VertexId v : mesh_.vertices())
      live_.push_back(v.idx());
    const detail::PointGrid grid(pos, live_, reference_edge_, kGridCubesPerVertex * std::max<std::size_t>(live_.size(), 512));
    assignment_.resize(pts.size());
#pragma omp parallel for schedule(dynamic, 512) num_threads(threads_)
    for (long i = 0; i < m; ++i)
      assignment_[i] = grid.nearest(pts[i], radius);
    assigned_step_ = steps_;
    rebuilt_ = true;
    assignment_revision_ = mesh_.revision();
  }
  else {
    // Between full assignments: greedy descent on the mesh graph from the last nearest vertex
    // (the vertices move little per step, so this is O(1) per point).
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (long i = 0; i < m; ++i) {
      std::uint32_t v = assignment_[i];
      if (v == kInvalidIndex)
        continue;
      double best = squaredNorm(pos[v] - pts[i]);
      for (int guard = 0; guard < 64; ++guard) {
        std::uint32_t next = v;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t w = mesh_.neighbor(VertexId(v), k).idx();
          const double d2 = squaredNorm(pos[w] - pts[i]);
          if (d2 < best) {
            best = d2;
            next = w;
          }
        }
        if (next == v)
          break;
        v = next;
      }
      assignment_[i] = best <= radius * radius ? v : kInvalidIndex;
    }
  }
  std::fill(reverse_.begin(), reverse_.end(), Vec3{0, 0, 0});
  std::fill(reverse_count_.begin(), reverse_count_.end(), 0u);
  for (long i = 0; i < m; ++i) {
    const std::uint32_t v = assignment_[i];
    if (v == kInvalidIndex)
      continue;
    reverse_[v] += pts[i] - pos[v];
    ++reverse_count_[v];
  }
  const long vertices = static_cast<long>(n);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (long v = 0; v < vertices; ++v)
    if (reverse_count_[v] > 0)
      reverse_[v] = reverse_[v] / static_cast<double>(reverse_count_[v]);
  // Spread each pull over the 1-ring: a single vertex dragged alone toward far data folds the mesh.
  for (int pass = 0; pass < params_.attraction_smoothing; ++pass) {
    reverse_tmp_ = reverse_;
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (long i = 0; i < vertices; ++i) {
      const VertexId v(static_cast<std::uint32_t>(i));
      if (!mesh_.isAlive(v))
        continue;
      Vec3 sum = reverse_tmp_[v.idx()];
      for (int k = 0; k < 3; ++k)
        sum += reverse_tmp_[mesh_.neighbor(v, k).idx()];
      reverse_[v.idx()] = sum / 4.0;
      if (reverse_count_[v.idx()] == 0 && squaredNorm(reverse_[v.idx()]) > 0)
        reverse_count_[v.idx()] = 1;
    }
  }
}

void
Deformer::updateTargets(double radius)
{
  const auto& pos = mesh_.positions();
  const std::size_t n = mesh_.vertexCapacity();
  if (normal_line_ != nullptr) {
    target_.resize(n);
    found_.assign(n, 0);
    normal_line_->targetsAlongNormals(pos.data(), geometry_.normal.data(), n, radius, target_.data(), found_.data(),
                                      threads_);
    for (std::size_t v = 0; v < n; ++v)
      if (!mesh_.isAlive(VertexId(static_cast<std::uint32_t>(v))))
        found_[v] = 0;
    return;
  }
  const std::size_t k = static_cast<std::size_t>(params_.neighbors);
  const bool fresh = targets_revision_ != mesh_.revision() || queried_at_.size() != n || radius != targets_radius_ ||
                     params_.neighbors != targets_k_;
  requery_.clear();
  if (fresh) {
    rebuilt_ = true;
    target_.assign(n, Vec3{0, 0, 0});
    found_.assign(n, 0);
    for (VertexId v : mesh_.vertices())
      requery_.push_back(v.idx());
  }
  else {
    const double tol = kRequeryFraction * reference_edge_;
    for (VertexId v : mesh_.vertices())
      if (squaredNorm(pos[v.idx()] - queried_at_[v.idx()]) > tol * tol)
        requery_.push_back(v.idx());
  }
  queried_at_.resize(n);
  targets_revision_ = mesh_.revision();
  targets_radius_ = radius;
  targets_k_ = params_.neighbors;
  if (requery_.empty())
    return;
  nearestMeanCached(*data_, neighbors(), k, pos.data(), n, requery_, radius, target_.data(), found_.data(), threads_,
                    scratch_);
  for (std::uint32_t v : requery_)
    queried_at_[v] = pos[v];
}

void
Deformer::updateBorderTargets(double radius)
{
  const auto& pos = mesh_.positions();
  const std::size_t n = mesh_.vertexCapacity();
  border_target_.resize(n);
  border_found_.assign(n, 0);
  requery_.clear();
  for (VertexId v : mesh_.vertices())
    if (contour_slot_[v.idx()] != kNoContour)
      requery_.push_back(v.idx());
  const std::size_t m = requery_.size();
  if (requery_pos_.size() < m) {
    requery_pos_.resize(m);
    requery_target_.resize(m);
    requery_found_.resize(m);
  }
  for (std::size_t j = 0; j < m; ++j)
    requery_pos_[j] = pos[requery_[j]];
  nearestMeanBatch(*border_, requery_pos_.data(), m, 1, radius, requery_target_.data(), requery_found_.data(), threads_,
                   &border_scratch_);
  for (std::size_t j = 0; j < m; ++j) {
    border_found_[requery_[j]] = requery_found_[j];
    if (requery_found_[j])
      border_target_[requery_[j]] = requery_target_[j];
  }
}

StepReport
Deformer::step()
{
  const bool tuned = tuner_ != nullptr && params_.threads == 0;
  if (!tuned)
    return stepWith(fixed_threads_);
  const int threads = tuner_->next();
  const auto start = std::chrono::steady_clock::now();
  rebuilt_ = false;
  const StepReport r = stepWith(threads);
  if (!rebuilt_)
    tuner_->record(threads, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                   mesh_.numVertices());
  return r;
}

StepReport
Deformer::stepWith(int threads)
{
  threads_ = threads;
  refreshTopologyCaches();
  const long n = static_cast<long>(mesh_.vertexCapacity());
  const std::size_t un = static_cast<std::size_t>(n);
  computeGeometry(mesh_, geometry_, threads_);
  if (params_.constraint == ShapeConstraint::MeanCurvatureContinuity)
    computeTargetCurvature();
  const auto& pos = mesh_.positions();
  const double keep = 1.0 - params_.damping;
  const bool use_data = (data_ != nullptr || normal_line_ != nullptr) && params_.beta > 0.0 && params_.distance > 0.0;
  const double D = params_.distance;
  const double search_radius = params_.cutoff * D;
  std::size_t requeried = 0;
  if (use_data) {
    updateTargets(search_radius);
    requeried = normal_line_ != nullptr ? mesh_.numVertices() : requery_.size();
  }
  const bool use_reverse = use_data && data_points_ != nullptr && !data_points_->empty() && params_.data_attraction > 0.0;
  if (use_reverse)
    computeReverseAttraction();
  const bool use_border = border_ != nullptr && params_.beta > 0.0 && has_contour_;
  if (use_border)
    updateBorderTargets(kBorderCutoff * kBorderReach * reference_edge_);
  ++steps_;
  internal_.resize(un);
  external_.resize(un);
  next_.resize(un);
  data_distance_.assign(un, -1.0);
  Vec3* velocity = state_.velocity.data();
  const double* alpha_weight = state_.alpha_weight.data();
  const double* beta_weight = state_.beta_weight.data();
  const std::array<double, 3>* reference_eps = state_.reference_eps.data();
  const double* reference_phi = state_.reference_phi.data();
  const bool memory = params_.constraint == ShapeConstraint::ShapeMemory;
  double sum_disp = 0, max_disp = 0, sum_edge = 0, sum_dist = 0, max_dist = 0;
  long found = 0, clamped = 0, live = 0, non_finite = 0;

#pragma omp parallel for schedule(static) num_threads(threads_) \
    reduction(+ : sum_disp, sum_edge, sum_dist, found, clamped, live, non_finite) reduction(max : max_disp, max_dist)
  for (long i = 0; i < n; ++i) {
    const std::size_t v = static_cast<std::size_t>(i);
    const VertexId vid(static_cast<std::uint32_t>(v));
    if (!mesh_.isAlive(vid))
      continue;
    ++live;
    const Vec3& p = pos[v];
    const Vec3& p1 = pos[mesh_.neighbor(vid, 0).idx()];
    const Vec3& p2 = pos[mesh_.neighbor(vid, 1).idx()];
    const Vec3& p3 = pos[mesh_.neighbor(vid, 2).idx()];
    const double edge = (norm(p1 - p) + norm(p2 - p) + norm(p3 - p)) / 3.0;
    sum_edge += edge;
    const Vec3& nrm = geometry_.normal[v];
    const bool degenerate = (geometry_.flags[v] & kDegenerateNeighbors) != 0;
    const std::uint8_t contour = contour_slot_[v];

    // Internal force: tangential (reference metrics) + normal (reference simplex angle).
    Vec3 f_int{0, 0, 0};
    if (!degenerate) {
      const auto& eps = geometry_.eps[v];
      std::array<double, 3> ref = reference_eps[v];
      if (contour != kNoContour && !memory) {
        // A contour vertex is a vertex of a 1-simplex mesh (the contour): centred between its two
        // contour neighbours (slots `contour` and `contour + 1`) with the mean curvature of theirs,
        // i.e. its offset from the chord's midpoint (the sagitta) tends to the mean of their
        // offsets (curvature continuity along the curve, rigidity 1).
        const VertexId a = mesh_.neighbor(vid, contour), b = mesh_.neighbor(vid, (contour + 1) % 3);
        auto sagitta = [&](VertexId w) {
          const std::uint8_t cw = contour_slot_[w.idx()];
          if (cw == kNoContour)
            return Vec3{0, 0, 0};
          return pos[w.idx()] - 0.5 * (pos[mesh_.neighbor(w, cw).idx()] + pos[mesh_.neighbor(w, (cw + 1) % 3).idx()]);
        };
        const Vec3 chord_mid = 0.5 * (pos[a.idx()] + pos[b.idx()]);
        f_int = chord_mid + 0.5 * (sagitta(a) + sagitta(b)) - p;
        ref = eps; // no second tangential term
      }
      else
        f_int = (ref[0] - eps[0]) * p1 + (ref[1] - eps[1]) * p2 + (ref[2] - eps[2]) * p3;
      const double r = geometry_.circle_radius[v];
      const double d = geometry_.foot_distance[v];
      const double phi = geometry_.phi[v];
      const double h = geometry_.height[v];
      double phi_star = phi;
      bool constrained = true;
      bool big_cap = false;
      switch (params_.constraint) {
      case ShapeConstraint::NormalDiscontinuity:
        constrained = false;
        break;
      case ShapeConstraint::NormalContinuity:
        phi_star = 0.0;
        break;
      case ShapeConstraint::ShapeMemory:
        phi_star = reference_phi[v];
        break;
      case ShapeConstraint::MeanCurvatureContinuity: {
        // sin phi* = r H*, on the cap branch of phi (paper §3.2; |phi| > pi/2 on the big cap).
        const double s = std::clamp(r * target_h_[v], -1.0, 1.0);
        phi_star = std::asin(s);
        big_cap = std::abs(phi) > kPi / 2;
        if (big_cap)
          phi_star = (phi > 0 ? kPi : -kPi) - phi_star;
        break;
      }
      }
      if (contour != kNoContour && !memory)
        constrained = false; // contour vertices: no surface-normal constraint across the hole
      if (constrained) {
        // Normal force (L(r, d, phi*) - L(r, d, phi)) n, with L(r, d, phi) = h: evaluated on the
        // root the vertex is on, so phi* = phi gives exactly zero.
        double target = lFunction(r, d, phi_star, isNearRoot(r, d, h));
        // One guard: on the big cap, a target flatter than the vertex lies higher (the big cap of a
        // larger sphere), and following it would lift the vertex without bound (a sphere shrinking
        // onto an ellipsoid, or onto a one-sided scan, grew spikes and spindles); the vertex is never
        // pushed outward there, only pulled in when its neighbours are more curved. Zero force where
        // the constraint holds, continuous across it.
        if (big_cap && (target - h) * h > 0.0)
          target = h;
        f_int += (target - h) * nrm;
      }
    }

    // External force: toward the target, projected on the normal (eq. 7); a contour vertex is also
    // pulled within the surface, across the contour, to the nearest point of the data's border.
    Vec3 f_ext{0, 0, 0};
    double dist = -1.0;
    if (use_data && !degenerate && found_[v]) {
      const Vec3 pm = target_[v] - p;
      dist = norm(pm);
      f_ext = (stiffness(dist / D) * dot(pm, nrm)) * nrm;
      ++found;
      sum_dist += dist;
      max_dist = std::max(max_dist, dist);
    }
    if (use_border && contour != kNoContour && border_found_[v] && !degenerate) {
      const Vec3 a = pos[mesh_.neighbor(vid, contour).idx()], b = pos[mesh_.neighbor(vid, (contour + 1) % 3).idx()];
      const Vec3 t = normalized(b - a);
      Vec3 pm = border_target_[v] - p;
      pm -= dot(pm, t) * t;
      pm -= dot(pm, nrm) * nrm;
      f_ext += stiffness(norm(pm) / (kBorderReach * reference_edge_)) * pm;
    }
    if (use_reverse && reverse_count_[v] > 0) {
      const Vec3& rv = reverse_[v];
      const Vec3 rvn = dot(rv, nrm) * nrm;
      f_ext += (params_.data_attraction * stiffness(norm(rv) / D)) * (rvn + params_.attraction_tangential * (rv - rvn));
    }
    data_distance_[v] = dist;
    internal_[v] = f_int;
    external_[v] = f_ext;

    Vec3 disp = keep * velocity[v] + (params_.alpha * alpha_weight[v]) * f_int + (params_.beta * beta_weight[v]) * f_ext;
    if (params_.along_rays) {
      // The normal part of the displacement, projected on the ray: the tangential part, which
      // would slide a steep face along the rays without end, is dropped, and a face seen edge-on
      // barely moves. Never past half the way to the ray's origin: a vertex behind the viewpoint
      // would turn its faces inside out.
      const Vec3 out = p - params_.ray_origin;
      const double depth = norm(out);
      if (depth > 0.0 && !degenerate) {
        const Vec3 ray = out / depth;
        disp = std::max(dot(disp, nrm) * dot(nrm, ray), -0.5 * depth) * ray;
      }
      else
        disp = Vec3{0, 0, 0};
    }
    const double len = norm(disp);
    const double bound = params_.max_step * std::min(edge, kMaxStepOverReferenceEdge * reference_edge_);
    if (len > bound) {
      disp = disp * (bound / len);
      ++clamped;
    }
    next_[v] = disp;
    if (!isFinite(p + disp))
      ++non_finite;
    const double moved = std::min(len, bound);
    sum_disp += moved;
    max_disp = std::max(max_disp, moved);
  }
  if (non_finite > 0)
    throw NumericalError("deformation step produced " + std::to_string(non_finite) +
                         " non-finite vertex positions (check the input data and parameters)");
  auto& positions = mesh_.positions();
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (long i = 0; i < n; ++i) {
    const std::size_t v = static_cast<std::size_t>(i);
    if (!mesh_.isAlive(VertexId(static_cast<std::uint32_t>(v))))
      continue;
    positions[v] += next_[v];
    velocity[v] = next_[v];
  }
  StepReport r;
  const double count = live > 0 ? static_cast<double>(live) : 1.0;
  r.mean_displacement = sum_disp / count;
  r.max_displacement = max_disp;
  r.mean_edge_length = sum_edge / count;
  r.data_found = static_cast<std::size_t>(found);
  r.mean_data_distance = found > 0 ? sum_dist / static_cast<double>(found) : 0.0;
  r.max_data_distance = max_dist;
  r.clamped = static_cast<std::size_t>(clamped);
  r.requeried = requeried;
  return r;
}

} // namespace pcl_simplex
