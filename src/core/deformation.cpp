#include <pcl_simplex/core/deformation.h>
#include <pcl_simplex/core/errors.h>

#include "point_rtree.h"

#include <algorithm>
#include <iterator>
#include <cmath>
#include <string>

namespace pcl_simplex {

namespace {

using detail::requireInRange;

constexpr std::uint8_t kNoContour = 255;
constexpr double kMaxFootRatio = 0.95; // d / r used in the reference height
constexpr double kMaxStepOverReferenceEdge = 2.0;
/** A vertex's closest data point is looked up again once it moved by this fraction of the mean
  * edge length since its last lookup. */
constexpr double kRequeryFraction = 0.05;

} // namespace

void
DeformationParams::validate() const
{
  requireInRange(alpha, 0.0, 1.0, false, "alpha");
  requireInRange(beta, 0.0, 1.0, false, "beta");
  // Below 0.1 the scheme keeps over 90 % of the velocity: oscillations no longer decay within
  // practical iteration counts and the mesh drifts (measured in the stability test).
  requireInRange(damping, 0.1, 1.0, false, "damping");
  requireInRange(distance, 0.0, 1e300, false, "distance D");
  requireInRange(cutoff, 1.0, 100.0, false, "cutoff");
  requireInRange(max_step, 0.0, 1.0, true, "max_step");
  requireInRange(data_attraction, 0.0, 10.0, false, "data attraction");
  requireInRange(attraction_tangential, 0.0, 1.0, false, "attraction tangential fraction");
  if (attraction_smoothing < 0 || attraction_smoothing > 16)
    throw InvalidInputError("attraction smoothing = " + std::to_string(attraction_smoothing) + ", expected 0 to 16");
  if (reassign_every < 1)
    throw InvalidInputError("reassign every = " + std::to_string(reassign_every) + ", expected >= 1");
  if (rigidity < 1 || rigidity > 64)
    throw InvalidInputError("rigidity = " + std::to_string(rigidity) + ", expected an integer in [1, 64]");
}

double
stiffness(double x)
{
  if (x <= 1.0)
    return 1.0;
  const double t = x - 1.0;
  return std::exp(-8.0 * t * t);
}

namespace {

/** Default reference metrics of v: 1/3 each; a contour vertex (two neighbours on the contour, one
  * inside) spaces along the contour only, so the contour does not shrink toward the interior
  * (1-simplex normal continuity). */
std::array<double, 3>
defaultReferenceEps(const SimplexMesh& mesh, VertexId v)
{
  for (int i = 0; i < 3; ++i)
    if (mesh.isBoundary(mesh.vertexFace(v, i))) {
      std::array<double, 3> e{};
      e[i] = 0.5;
      e[(i + 1) % 3] = 0.5;
      return e;
    }
  return {{1.0 / 3, 1.0 / 3, 1.0 / 3}};
}

} // namespace

void
DeformationState::reset(const SimplexMesh& mesh)
{
  const std::size_t n = mesh.vertexCapacity();
  previous = mesh.positions();
  alpha_weight.assign(n, 1.0);
  beta_weight.assign(n, 1.0);
  reference_eps.assign(n, {{1.0 / 3, 1.0 / 3, 1.0 / 3}});
  reference_phi.assign(n, 0.0);
  for (VertexId v : mesh.vertices())
    reference_eps[v.idx()] = defaultReferenceEps(mesh, v);
}

void
DeformationState::refresh(const SimplexMesh& mesh, const std::vector<VertexId>& changed)
{
  const std::size_t n = mesh.vertexCapacity();
  const std::size_t old = previous.size();
  alpha_weight.resize(n, 1.0);
  beta_weight.resize(n, 1.0);
  reference_eps.resize(n, {{1.0 / 3, 1.0 / 3, 1.0 / 3}});
  reference_phi.resize(n, 0.0);
  auto defaults = [&](VertexId v) {
    alpha_weight[v.idx()] = 1.0;
    beta_weight[v.idx()] = 1.0;
    reference_phi[v.idx()] = 0.0;
    reference_eps[v.idx()] = defaultReferenceEps(mesh, v);
  };
  for (std::size_t v = old; v < n; ++v)
    if (mesh.isAlive(VertexId(static_cast<std::uint32_t>(v))))
      defaults(VertexId(static_cast<std::uint32_t>(v)));
  for (VertexId v : changed)
    if (mesh.isAlive(v))
      defaults(v);
  previous = mesh.positions();
}

void
DeformationState::captureReferenceShape(const SimplexMesh& mesh)
{
  SimplexGeometry g;
  computeGeometry(mesh, g);
  reference_phi = g.phi;
}

Deformer::Deformer(SimplexMesh& mesh, DeformationState& state) : mesh_(mesh), state_(state)
{
  meshChanged();
}

void
Deformer::setParams(const DeformationParams& params)
{
  params.validate();
  const bool rings_changed = params.rigidity != params_.rigidity || neighborhoods_.offsets.empty();
  params_ = params;
  if (rings_changed && params_.constraint == ShapeConstraint::MeanCurvatureContinuity)
    neighborhoods_ = computeNeighborhoods(mesh_, params_.rigidity);
}

void
Deformer::meshChanged()
{
  const std::size_t n = mesh_.vertexCapacity();
  if (state_.previous.size() != n)
    state_.reset(mesh_);
  geometry_.resize(n);
  target_h_.assign(n, 0.0);
  internal_.assign(n, Vec3{0, 0, 0});
  external_.assign(n, Vec3{0, 0, 0});
  next_.assign(n, Vec3{0, 0, 0});
  data_distance_.assign(n, -1.0);
  reverse_.assign(n, Vec3{0, 0, 0});
  reverse_tmp_.assign(n, Vec3{0, 0, 0});
  reverse_count_.assign(n, 0);
  target_.assign(n, Vec3{0, 0, 0});
  found_.assign(n, 0);
  closest_valid_ = false;
  assigned_step_ = -1;
  contour_slot_.assign(n, kNoContour);
  for (VertexId v : mesh_.vertices())
    for (int i = 0; i < 3; ++i)
      if (mesh_.isBoundary(mesh_.vertexFace(v, i)))
        contour_slot_[v.idx()] = static_cast<std::uint8_t>(i);
  reference_edge_ = meanEdgeLength(mesh_);
  neighborhoods_ = {};
  if (params_.constraint == ShapeConstraint::MeanCurvatureContinuity)
    neighborhoods_ = computeNeighborhoods(mesh_, params_.rigidity);
}

void
Deformer::computeTargetCurvature()
{
  const long n = static_cast<long>(mesh_.vertexCapacity());
  const auto& H = geometry_.mean_curvature;
  const auto& off = neighborhoods_.offsets;
  const auto& idx = neighborhoods_.indices;
#pragma omp parallel for schedule(static)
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
  const auto& twin = mesh_.rawTwin();
  const long m = static_cast<long>(pts.size());
  if (assigned_step_ < 0 || steps_ - assigned_step_ >= params_.reassign_every || assignment_.size() != pts.size()) {
    // Exact assignment through an R-tree over the live vertices (Boost.Geometry, bulk-loaded);
    // its nearest query costs O(log V) however far the data point is.
    namespace bgi = boost::geometry::index;
    live_.clear();
    for (VertexId v : mesh_.vertices())
      live_.push_back(v.idx());
    const detail::PointRTree tree = detail::buildPointRTree(pos, &live_);
    assignment_.resize(pts.size());
    const double r2 = radius * radius;
#pragma omp parallel
    {
      std::vector<detail::RTreeEntry> hit;
#pragma omp for schedule(dynamic, 512)
      for (long i = 0; i < m; ++i) {
        hit.clear();
        tree.query(bgi::nearest(detail::toRTreePoint(pts[i]), 1), std::back_inserter(hit));
        assignment_[i] = (!hit.empty() && squaredNorm(pos[hit[0].second] - pts[i]) <= r2) ? hit[0].second : kInvalidIndex;
      }
    }
    assigned_step_ = steps_;
  }
  else {
    // Between full assignments: greedy descent on the mesh graph from the last nearest vertex
    // (the vertices move little per step, so this is O(1) per point).
#pragma omp parallel for schedule(static)
    for (long i = 0; i < m; ++i) {
      std::uint32_t v = assignment_[i];
      if (v == kInvalidIndex)
        continue;
      double best = squaredNorm(pos[v] - pts[i]);
      for (int guard = 0; guard < 64; ++guard) {
        std::uint32_t next = v;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t w = twin[3 * v + k] / 3;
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
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::uint32_t v = assignment_[i];
    if (v == kInvalidIndex)
      continue;
    reverse_[v] += pts[i] - pos[v];
    ++reverse_count_[v];
  }
  for (std::size_t v = 0; v < n; ++v)
    if (reverse_count_[v] > 0)
      reverse_[v] = reverse_[v] / static_cast<double>(reverse_count_[v]);
  // Spread each pull over the 1-ring: a single vertex dragged alone toward far data folds the mesh.
  for (int pass = 0; pass < params_.attraction_smoothing; ++pass) {
    reverse_tmp_ = reverse_;
    for (std::size_t v = 0; v < n; ++v) {
      if (!mesh_.isAlive(VertexId(static_cast<std::uint32_t>(v))))
        continue;
      Vec3 sum = reverse_tmp_[v];
      for (int i = 0; i < 3; ++i)
        sum += reverse_tmp_[twin[3 * v + i] / 3];
      reverse_[v] = sum / 4.0;
      if (reverse_count_[v] == 0 && squaredNorm(reverse_[v]) > 0)
        reverse_count_[v] = 1;
    }
  }
}

void
Deformer::updateClosestPoints(double radius)
{
  const auto& pos = mesh_.positions();
  const std::size_t n = mesh_.vertexCapacity();
  if (!closest_valid_ || queried_at_.size() != n || radius != closest_radius_) {
    data_->closestBatch(pos.data(), n, radius, target_.data(), found_.data());
    queried_at_ = pos;
    closest_valid_ = true;
    closest_radius_ = radius;
    return;
  }
  const double tol = kRequeryFraction * reference_edge_;
  requery_.clear();
  for (std::size_t v = 0; v < n; ++v)
    if (mesh_.isAlive(VertexId(static_cast<std::uint32_t>(v))) && squaredNorm(pos[v] - queried_at_[v]) > tol * tol)
      requery_.push_back(static_cast<std::uint32_t>(v));
  if (requery_.empty())
    return;
  const std::size_t m = requery_.size();
  requery_pos_.resize(m);
  requery_target_.resize(m);
  requery_found_.resize(m);
  for (std::size_t k = 0; k < m; ++k)
    requery_pos_[k] = pos[requery_[k]];
  data_->closestBatch(requery_pos_.data(), m, radius, requery_target_.data(), requery_found_.data());
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t v = requery_[k];
    target_[v] = requery_target_[k];
    found_[v] = requery_found_[k];
    queried_at_[v] = requery_pos_[k];
  }
}

StepReport
Deformer::step()
{
  const long n = static_cast<long>(mesh_.vertexCapacity());
  computeGeometry(mesh_, geometry_);
  if (params_.constraint == ShapeConstraint::MeanCurvatureContinuity)
    computeTargetCurvature();
  const auto& pos = mesh_.positions();
  const auto& twin = mesh_.rawTwin();
  const double keep = 1.0 - params_.damping;
  const bool use_data = data_ != nullptr && params_.beta > 0.0 && params_.distance > 0.0;
  const double D = params_.distance;
  const double search_radius = params_.cutoff * D;
  if (use_data)
    updateClosestPoints(search_radius);
  const bool use_reverse = use_data && data_points_ != nullptr && params_.data_attraction > 0.0;
  if (use_reverse)
    computeReverseAttraction();
  ++steps_;
  double sum_disp = 0, max_disp = 0, sum_edge = 0, sum_dist = 0, max_dist = 0;
  long found = 0, clamped = 0, live = 0, non_finite = 0;

#pragma omp parallel for schedule(static) reduction(+ : sum_disp, sum_edge, sum_dist, found, clamped, live, non_finite) \
    reduction(max : max_disp, max_dist)
  for (long i = 0; i < n; ++i) {
    const std::size_t v = static_cast<std::size_t>(i);
    if (!mesh_.isAlive(VertexId(static_cast<std::uint32_t>(v))))
      continue;
    ++live;
    const Vec3& p = pos[v];
    const Vec3& p1 = pos[twin[3 * v] / 3];
    const Vec3& p2 = pos[twin[3 * v + 1] / 3];
    const Vec3& p3 = pos[twin[3 * v + 2] / 3];
    const double edge = (norm(p1 - p) + norm(p2 - p) + norm(p3 - p)) / 3.0;
    sum_edge += edge;
    const Vec3& nrm = geometry_.normal[v];
    const bool degenerate = (geometry_.flags[v] & kDegenerateNeighbors) != 0;

    // Internal force: tangential (reference metrics) + normal (reference simplex angle).
    Vec3 f_int{0, 0, 0};
    if (!degenerate) {
      const auto& eps = geometry_.eps[v];
      const auto& ref = state_.reference_eps[v];
      f_int = (ref[0] - eps[0]) * p1 + (ref[1] - eps[1]) * p2 + (ref[2] - eps[2]) * p3;
      const double r = geometry_.circle_radius[v];
      const double d = geometry_.foot_distance[v];
      const double phi = geometry_.phi[v];
      const double h = geometry_.height[v];
      // A vertex is on the big cap of its circumsphere only when |phi| > pi/2 with the foot inside
      // the circumcircle; with d >= r, phi passes pi/2 for tiny heights, and the reference angle
      // must then stay on the small-cap branch (else L jumps to its far root).
      // Also, a vertex higher than r above its neighbours is a spike, not a protrusion grown past
      // a hemisphere (that has h <= 2R with R ~ r): its circumsphere curvature (~2/h) would let the
      // big-cap branch keep it; the small-cap branch pulls it back onto the surface.
      const bool big_cap = std::abs(phi) > kPi / 2 && d < r && std::abs(h) < r;
      double phi_star = phi;
      bool constrained = true;
      switch (params_.constraint) {
      case ShapeConstraint::NormalDiscontinuity:
        constrained = false;
        break;
      case ShapeConstraint::NormalContinuity:
        phi_star = 0.0;
        break;
      case ShapeConstraint::ShapeMemory:
        phi_star = state_.reference_phi[v];
        break;
      case ShapeConstraint::MeanCurvatureContinuity: {
        const double s = std::clamp(r * target_h_[v], -1.0, 1.0);
        phi_star = std::asin(s);
        if (big_cap)
          phi_star = (phi > 0 ? kPi : -kPi) - phi_star; // keep the big-cap branch of phi
        break;
      }
      }
      if (contour_slot_[v] != kNoContour && params_.constraint != ShapeConstraint::ShapeMemory)
        constrained = false; // contour vertices: no surface-normal constraint across the hole
      if (constrained) {
        // Normal force (L(r, d, phi*) - h) n; h = L(r, d, phi) whenever d < r. d is kept inside
        // the circumcircle so that L stays on its near root.
        const double target = lFunction(r, std::min(d, kMaxFootRatio * r), phi_star);
        f_int += (target - h) * nrm;
      }
    }

    // External force: closest data point, projected on the normal (eq. 7).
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
    if (use_reverse && reverse_count_[v] > 0) {
      const Vec3& rv = reverse_[v];
      const Vec3 rvn = dot(rv, nrm) * nrm;
      f_ext += (params_.data_attraction * stiffness(norm(rv) / D)) * (rvn + params_.attraction_tangential * (rv - rvn));
    }
    data_distance_[v] = dist;
    internal_[v] = f_int;
    external_[v] = f_ext;

    Vec3 disp = keep * (p - state_.previous[v]) + (params_.alpha * state_.alpha_weight[v]) * f_int +
                (params_.beta * state_.beta_weight[v]) * f_ext;
    const double len = norm(disp);
    // Bounded by the local edge length, and by the mesh's reference edge length so that growing
    // edges cannot feed an exponential blow-up.
    const double bound = params_.max_step * std::min(edge, kMaxStepOverReferenceEdge * reference_edge_);
    if (len > bound) {
      disp = disp * (bound / len);
      ++clamped;
    }
    next_[v] = p + disp;
    if (!isFinite(next_[v]))
      ++non_finite;
    const double moved = std::min(len, bound);
    sum_disp += moved;
    max_disp = std::max(max_disp, moved);
  }
  if (non_finite > 0)
    throw NumericalError("deformation step produced " + std::to_string(non_finite) +
                         " non-finite vertex positions (check the input data and parameters)");
  auto& positions = mesh_.positions();
  for (long i = 0; i < n; ++i) {
    if (!mesh_.isAlive(VertexId(static_cast<std::uint32_t>(i))))
      continue;
    state_.previous[i] = positions[i];
    positions[i] = next_[i];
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
  return r;
}

} // namespace pcl_simplex
