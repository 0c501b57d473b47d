#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/solver_state.h>
#include <pcl_simplex/core/topology_operators.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace pcl_simplex {

namespace {

constexpr double kCurvatureFloorOverEdge = 1e-9; // |H| floor = this / mean edge length
constexpr double kCutDegreePenalty = 0.1;         // splitFace(): weight of the far-face degrees
constexpr double kSharedFarFacePenalty = 0.5;     // splitFace(): both cut edges border the same face
constexpr std::size_t kSplitExchanges = 8;        // splitFace(): equalising exchanges per split

inline double
finiteOr(double x, double fallback)
{
  return std::isfinite(x) ? x : fallback;
}

inline int
degreeEnergy(int n)
{
  return (n - 6) * (n - 6);
}

/** Midpoint of the arc between P and Q of the circle through (P, Q, R); false when undefined. */
bool
arcMidpoint(const Vec3& P, const Vec3& Q, const Vec3& R, Vec3& out)
{
  Vec3 o;
  double rho;
  if (!circumcircle(P, Q, R, o, rho) || !(rho > 0.0))
    return false;
  const Vec3 m = 0.5 * (P + Q);
  const Vec3 dir = m - o;
  const double len = norm(dir);
  if (!(len > 1e-12 * rho))
    return false; // PQ is a diameter: the arc midpoint is ambiguous
  out = o + (rho / len) * dir;
  // Reject wild arcs (sharp contour turns): stay within half the chord of the midpoint.
  return isFinite(out) && norm(out - m) <= 0.5 * norm(Q - P);
}

/** Orthonormal basis (u, v) of the plane orthogonal to the unit vector n. */
void
planeBasis(const Vec3& n, Vec3& u, Vec3& v)
{
  const Vec3 a = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  u = normalized(cross(n, a));
  v = cross(n, u);
}

/** Height of the midpoint of a circular arc of curvature H over its chord of half-length r
  * (signed like H): L(r, 0, asin(r H)) = r tan(phi / 2). */
double
arcLift(double r, double H)
{
  if (!(r > 0.0) || !std::isfinite(H))
    return 0.0;
  const double lift = lFunction(r, 0.0, std::asin(std::clamp(r * H, -1.0, 1.0)));
  return std::isfinite(lift) ? lift : 0.0;
}

/** Robust local mean curvature of the edge u - w: the median of the signed H of u, w and their
  * other neighbours (6 vertices, degenerate ones skipped). The discrete H of a single vertex is
  * ill-conditioned where the vertex is nearly in its neighbour plane (e.g. a vertex recently
  * inserted on an edge: its height is the small arc sagitta), so one noisy value must not decide
  * the height of a new vertex. gu and gw are vertexGeometry() of u and w. */
double
localMeanCurvature(const SimplexMesh& mesh, VertexId u, VertexId w, const VertexGeometry& gu, const VertexGeometry& gw)
{
  std::array<VertexId, 6> ring{{u, w, VertexId(), VertexId(), VertexId(), VertexId()}};
  std::size_t count = 2;
  for (VertexId c : {u, w})
    for (VertexId nb : mesh.neighbors(c))
      if (std::find(ring.begin(), ring.begin() + static_cast<long>(count), nb) == ring.begin() + static_cast<long>(count) &&
          count < ring.size())
        ring[count++] = nb;
  std::array<double, 6> h{};
  std::size_t nh = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const VertexGeometry g = i == 0 ? gu : i == 1 ? gw : vertexGeometry(mesh, ring[i]);
    if ((g.flags & kDegenerateNeighbors) == 0 && std::isfinite(g.mean_curvature))
      h[nh++] = g.mean_curvature;
  }
  if (nh == 0)
    return 0.0;
  for (std::size_t i = 1; i < nh; ++i) // insertion sort of at most 6 values
    for (std::size_t k = i; k > 0 && h[k] < h[k - 1]; --k)
      std::swap(h[k], h[k - 1]);
  return nh % 2 == 1 ? h[nh / 2] : 0.5 * (h[nh / 2 - 1] + h[nh / 2]);
}

void
addUnique(std::vector<FaceId>& list, FaceId f)
{
  if (std::find(list.begin(), list.end(), f) == list.end())
    list.push_back(f);
}

/** splitFace() that also reports the faces whose cycles changed. */
std::vector<VertexId>
splitFaceImpl(SimplexMesh& mesh, FaceId f, SplitPlacement placement, bool equalize, std::vector<FaceId>& touched,
              std::size_t& exchanges)
{
  if (!mesh.isAlive(f) || mesh.isBoundary(f))
    return {};
  const std::vector<DartId> darts = mesh.faceDarts(f);
  const std::size_t k = darts.size();
  const std::size_t j = k / 2;
  const std::size_t pairs = (k % 2 == 0) ? k / 2 : k;
  // Face plane, for the area balance of the two halves.
  const Vec3 c = faceCentroid(mesh, f);
  Vec3 area_vector{0, 0, 0};
  for (std::size_t i = 0; i < k; ++i)
    area_vector += cross(mesh.position(SimplexMesh::vertexOf(darts[i])) - c,
                         mesh.position(SimplexMesh::vertexOf(darts[(i + 1) % k])) - c);
  Vec3 u{1, 0, 0}, v{0, 1, 0};
  const Vec3 nrm = normalized(area_vector);
  if (squaredNorm(nrm) > 0.0)
    planeBasis(nrm, u, v);
  auto signedArea = [&](const std::vector<Vec3>& poly) {
    double a2 = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec3 p = poly[i] - c, q = poly[(i + 1) % poly.size()] - c;
      a2 += dot(p, u) * dot(q, v) - dot(q, u) * dot(p, v);
    }
    return 0.5 * a2;
  };
  std::size_t best = 0;
  double best_score = std::numeric_limits<double>::infinity();
  auto farDegree = [&](FaceId g) { return mesh.isBoundary(g) ? 6 : mesh.faceDegree(g); };
  std::vector<Vec3> half1, half2;
  for (std::size_t i = 0; i < pairs; ++i) {
    const DartId a = darts[i], b = darts[(i + j) % k];
    const Vec3 ma = 0.5 * (mesh.position(SimplexMesh::vertexOf(a)) + mesh.position(mesh.headOf(a)));
    const Vec3 mb = 0.5 * (mesh.position(SimplexMesh::vertexOf(b)) + mesh.position(mesh.headOf(b)));
    // Halves (x, a1 .. b0, y) and (y, b1 .. a0, x).
    half1.assign(1, ma);
    for (std::size_t s = 1; s <= j; ++s)
      half1.push_back(mesh.position(SimplexMesh::vertexOf(darts[(i + s) % k])));
    half1.push_back(mb);
    half2.assign(1, mb);
    for (std::size_t s = j + 1; s <= k; ++s)
      half2.push_back(mesh.position(SimplexMesh::vertexOf(darts[(i + s) % k])));
    half2.push_back(ma);
    const double a1 = std::max(0.0, signedArea(half1)), a2 = std::max(0.0, signedArea(half2));
    const double balance = (a1 + a2) > 0.0 ? std::min(a1, a2) / (a1 + a2) : 0.0; // in [0, 1/2]
    const FaceId ga = mesh.faceOf(mesh.twin(a)), gb = mesh.faceOf(mesh.twin(b));
    double penalty = 1.0 + kCutDegreePenalty * (farDegree(ga) + farDegree(gb) - 12);
    if (ga == gb)
      penalty += kSharedFarFacePenalty;
    penalty = std::max(penalty, 0.1);
    const double score = norm(ma - mb) * penalty / std::max(balance, 1e-9);
    if (score < best_score) {
      best_score = score;
      best = i;
    }
  }
  const DartId a = darts[best], b = darts[(best + j) % k];
  const FaceId ga = mesh.faceOf(mesh.twin(a)), gb = mesh.faceOf(mesh.twin(b));
  auto midpoint = [&](DartId d) {
    return placement == SplitPlacement::Chord ? 0.5 * (mesh.position(SimplexMesh::vertexOf(d)) + mesh.position(mesh.headOf(d)))
                                              : edgeMidpointOnSurface(mesh, d);
  };
  const Vec3 pa = midpoint(a);
  const Vec3 pb = midpoint(b);
  const DartId xy = insertEdge(mesh, a, b, pa, pb);
  PCL_SIMPLEX_CHECK(xy.isValid(), "splitFace: insertEdge refused a valid cut of face " + std::to_string(f.idx()));
  const VertexId x = SimplexMesh::vertexOf(xy), y = mesh.headOf(xy);
  const std::vector<FaceId> local = {f, mesh.faceOf(xy), ga, gb};
  for (FaceId g : local)
    touched.push_back(g);
  if (equalize)
    exchanges += equalizeFaceDegrees(mesh, local, kSplitExchanges, &touched);
  return {x, y};
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Reference metrics
// ---------------------------------------------------------------------------------------------

std::array<double, 3>
projectReferenceMetrics(const std::array<double, 3>& eps)
{
  std::array<double, 3> x;
  for (int k = 0; k < 3; ++k)
    x[k] = finiteOr(eps[k], 1.0 / 3.0);
  const double lo = kMinReferenceEps, hi = kMaxReferenceEps;
  const double sum = x[0] + x[1] + x[2];
  bool inside = std::abs(sum - 1.0) <= 1e-15;
  for (int k = 0; k < 3; ++k)
    inside = inside && x[k] >= lo && x[k] <= hi;
  if (inside)
    return x;
  auto total = [&](double tau) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k)
      s += std::clamp(x[k] + tau, lo, hi);
    return s;
  };
  double t_lo = lo - std::max({x[0], x[1], x[2]}), t_hi = hi - std::min({x[0], x[1], x[2]});
  for (int it = 0; it < 200 && t_hi - t_lo > 0.0; ++it) {
    const double mid = 0.5 * (t_lo + t_hi);
    if (mid <= t_lo || mid >= t_hi)
      break;
    if (total(mid) < 1.0)
      t_lo = mid;
    else
      t_hi = mid;
  }
  double tau = 0.5 * (t_lo + t_hi);
  // Exact shift on the free (unclamped) set, so that the sum is 1 up to rounding.
  double clamped_sum = 0.0, free_sum = 0.0;
  int free_count = 0;
  for (int k = 0; k < 3; ++k) {
    const double y = x[k] + tau;
    if (y <= lo)
      clamped_sum += lo;
    else if (y >= hi)
      clamped_sum += hi;
    else {
      free_sum += x[k];
      ++free_count;
    }
  }
  if (free_count > 0)
    tau = (1.0 - clamped_sum - free_sum) / free_count;
  std::array<double, 3> out;
  for (int k = 0; k < 3; ++k)
    out[k] = std::clamp(x[k] + tau, lo, hi);
  return out;
}

void
adaptReferenceMetrics(SimplexMesh& mesh, const SimplexGeometry& geometry, double gamma)
{
  if (!std::isfinite(gamma) || gamma < 0.0 || gamma > 1.0)
    throw InvalidInputError("adaptReferenceMetrics: gamma = " + std::to_string(gamma) + ", expected a value in [0, 1]");
  const std::size_t n = mesh.vertexCapacity();
  if (geometry.mean_curvature.size() < n || geometry.flags.size() < n)
    throw InvalidInputError("adaptReferenceMetrics: geometry has " + std::to_string(geometry.mean_curvature.size()) +
                            " slots, expected at least " + std::to_string(n) + " (call computeGeometry first)");
  if (gamma == 0.0)
    return;
  const VertexProperty<std::array<double, 3>> reference_eps = SolverState::of(mesh).reference_eps;
  const double edge = meanEdgeLength(mesh);
  const double floor_h = (edge > 0.0 && std::isfinite(edge)) ? kCurvatureFloorOverEdge / edge
                                                             : std::numeric_limits<double>::min();
  const auto& H = geometry.mean_curvature;
  for (VertexId v : mesh.vertices()) {
    const std::size_t i = v.idx();
    if ((geometry.flags[i] & kDegenerateNeighbors) != 0 || mesh.isBoundaryVertex(v))
      continue;
    std::array<double, 3> hk;
    for (int k = 0; k < 3; ++k)
      hk[k] = std::abs(finiteOr(H[mesh.neighbor(v, k).idx()], 0.0));
    const double hi = std::abs(finiteOr(H[i], 0.0));
    const double hbar = (hk[0] + hk[1] + hk[2]) / 3.0;
    const double denom = std::max(hi, floor_h);
    std::array<double, 3> next;
    auto& ref = reference_eps[v];
    for (int k = 0; k < 3; ++k) {
      const double delta = (hk[k] - hbar) / denom;
      const double target = 1.0 / 3.0 + gamma * delta;
      const double r = finiteOr(ref[k], 1.0 / 3.0);
      next[k] = r + 0.5 * (target - r);
    }
    ref = projectReferenceMetrics(next);
  }
}

// ---------------------------------------------------------------------------------------------
// Criterion
// ---------------------------------------------------------------------------------------------

double
faceElongation(const SimplexMesh& mesh, FaceId f, double max_elongation)
{
  const double cap = std::max(1.0, max_elongation);
  const std::vector<VertexId> vs = mesh.faceVertices(f);
  const Vec3 c = faceCentroid(mesh, f);
  const Vec3 nrm = faceNormal(mesh, f);
  if (squaredNorm(nrm) == 0.0)
    return cap;
  Vec3 u, v;
  planeBasis(nrm, u, v);
  double a = 0.0, b = 0.0, d = 0.0;
  for (VertexId w : vs) {
    const Vec3 r = mesh.position(w) - c;
    const double x = dot(r, u), y = dot(r, v);
    a += x * x;
    b += x * y;
    d += y * y;
  }
  const double mean = 0.5 * (a + d);
  const double rad = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double lmax = mean + rad, lmin = mean - rad;
  if (!(lmax > 0.0) || !std::isfinite(lmax))
    return cap;
  if (!(lmin > 0.0) || lmin * cap * cap <= lmax)
    return cap;
  return std::clamp(std::sqrt(lmax / lmin), 1.0, cap);
}

double
faceRefinementCriterion(const SimplexMesh& mesh, const SimplexGeometry& geometry, FaceId f,
                        const std::vector<double>& vertex_distance, double D, const RefinementWeights& w)
{
  if (!mesh.isAlive(f) || mesh.isBoundary(f))
    return 0.0;
  const double area = faceArea(mesh, f);
  const double curvature = std::abs(finiteOr(faceGaussCurvature(mesh, geometry, f), 0.0));
  double dist_ratio = 0.0;
  if (D > 0.0 && std::isfinite(D) && !vertex_distance.empty()) {
    double dmax = -1.0;
    for (DartId dv : mesh.faceCycle(f))
      if (const VertexId v = SimplexMesh::vertexOf(dv); v.idx() < vertex_distance.size() && std::isfinite(vertex_distance[v.idx()]) && vertex_distance[v.idx()] >= 0.0)
        dmax = std::max(dmax, vertex_distance[v.idx()]);
    if (dmax >= 0.0)
      dist_ratio = std::min(dmax / D, w.max_distance_ratio);
  }
  const double elong = faceElongation(mesh, f, w.max_elongation);
  const double product =
      (1.0 + w.curvature * curvature) * (1.0 + w.distance * dist_ratio) * (1.0 + w.elongation * (elong - 1.0));
  const double c = area * (product - 1.0);
  return std::isfinite(c) ? std::max(c, 0.0) : 0.0;
}

std::vector<double>
refinementCriterion(const SimplexMesh& mesh, const SimplexGeometry& geometry, const std::vector<double>& vertex_distance,
                    double D, const RefinementWeights& weights)
{
  if (geometry.normal.size() < mesh.vertexCapacity())
    throw InvalidInputError("refinementCriterion: geometry has " + std::to_string(geometry.normal.size()) +
                            " slots, expected at least " + std::to_string(mesh.vertexCapacity()) +
                            " (call computeGeometry after topology changes)");
  std::vector<double> out(mesh.faceCapacity(), 0.0);
  for (FaceId f : mesh.faces())
    out[f.idx()] = faceRefinementCriterion(mesh, geometry, f, vertex_distance, D, weights);
  return out;
}

bool
RefinementRegion::contains(const SimplexMesh& mesh, FaceId f) const
{
  if (face_mask && face_mask[f] == 0)
    return false;
  if (use_box) {
    const Vec3 c = faceCentroid(mesh, f);
    if (c.x < box_min.x || c.y < box_min.y || c.z < box_min.z || c.x > box_max.x || c.y > box_max.y || c.z > box_max.z)
      return false;
  }
  return true;
}

std::size_t
countFacesAbove(const SimplexMesh& mesh, const std::vector<double>& criterion, double threshold,
                const RefinementRegion& region)
{
  std::size_t count = 0;
  for (FaceId f : mesh.faces())
    if (!mesh.isBoundary(f) && f.idx() < criterion.size() && criterion[f.idx()] > threshold && region.contains(mesh, f))
      ++count;
  return count;
}

// ---------------------------------------------------------------------------------------------
// Placement, split, exchanges
// ---------------------------------------------------------------------------------------------

Vec3
edgeMidpointOnSurface(const SimplexMesh& mesh, DartId d)
{
  const VertexId u = SimplexMesh::vertexOf(d), w = mesh.headOf(d);
  const Vec3 pu = mesh.position(u), pw = mesh.position(w);
  const Vec3 m = 0.5 * (pu + pw);
  // Contour edge: follow the contour's own curvature.
  DartId c = DartId();
  if (mesh.isBoundary(mesh.faceOf(d)))
    c = d;
  else if (mesh.isBoundary(mesh.faceOf(mesh.twin(d))))
    c = mesh.twin(d);
  if (c.isValid()) {
    const Vec3 p0 = mesh.position(SimplexMesh::vertexOf(c)), p1 = mesh.position(mesh.headOf(c));
    const Vec3 before = mesh.position(SimplexMesh::vertexOf(mesh.facePrev(c)));
    const Vec3 after = mesh.position(mesh.headOf(mesh.faceNext(c)));
    Vec3 sum{0, 0, 0}, q;
    int count = 0;
    if (arcMidpoint(p0, p1, before, q)) {
      sum += q;
      ++count;
    }
    if (arcMidpoint(p0, p1, after, q)) {
      sum += q;
      ++count;
    }
    return count > 0 ? sum / static_cast<double>(count) : m;
  }
  const VertexGeometry gu = vertexGeometry(mesh, u), gw = vertexGeometry(mesh, w);
  const Vec3 n = normalized(gu.normal + gw.normal);
  if (squaredNorm(n) == 0.0)
    return m;
  const double H = localMeanCurvature(mesh, u, w, gu, gw);
  const Vec3 out = m + arcLift(0.5 * norm(pw - pu), H) * n;
  return isFinite(out) ? out : m;
}

std::vector<VertexId>
splitFace(SimplexMesh& mesh, FaceId f, bool equalize)
{
  std::vector<FaceId> touched;
  std::size_t exchanges = 0;
  return splitFaceImpl(mesh, f, SplitPlacement::Surface, equalize, touched, exchanges);
}

std::size_t
equalizeFaceDegrees(SimplexMesh& mesh, const std::vector<FaceId>& faces, std::size_t max_exchanges,
                    std::vector<FaceId>* touched)
{
  std::vector<FaceId> set;
  for (FaceId f : faces)
    if (mesh.isAlive(f))
      addUnique(set, f);
  std::size_t done = 0;
  while (done < max_exchanges) {
    DartId best;
    int best_gain = 0;
    for (FaceId f : set) {
      if (!mesh.isAlive(f) || mesh.isBoundary(f))
        continue;
      for (DartId d : mesh.faceCycle(f)) {
        if (mesh.isBoundary(mesh.faceOf(mesh.twin(d))))
          continue;
        const int gain = exchangeDegreeGain(mesh, d);
        if (gain < best_gain && canExchangeEdge(mesh, d)) {
          best_gain = gain;
          best = d;
        }
      }
    }
    if (!best.isValid())
      break;
    const DartId d = best, e = mesh.twin(d);
    const VertexId p = SimplexMesh::vertexOf(d), q = SimplexMesh::vertexOf(e);
    const Vec3 p1 = mesh.position(mesh.headOf(SimplexMesh::rotCcw(d)));
    const Vec3 p2 = mesh.position(mesh.headOf(SimplexMesh::rotCw(d)));
    const Vec3 q1 = mesh.position(mesh.headOf(SimplexMesh::rotCcw(e)));
    const Vec3 q2 = mesh.position(mesh.headOf(SimplexMesh::rotCw(e)));
    const VertexGeometry gp = vertexGeometry(mesh, p), gq = vertexGeometry(mesh, q);
    const Vec3 n = normalized(gp.normal + gq.normal);
    const double H = localMeanCurvature(mesh, p, q, gp, gq);
    // Midpoint of the arc of curvature H between X and Y (flat midpoint when H = 0).
    auto arcMid = [&](const Vec3& X, const Vec3& Y) { return 0.5 * (X + Y) + arcLift(0.5 * norm(Y - X), H) * n; };
    const FaceId changed[4] = {mesh.faceOf(d), mesh.faceOf(e), mesh.faceOf(SimplexMesh::rotCcw(d)),
                               mesh.faceOf(SimplexMesh::rotCcw(e))};
    const Vec3 top = arcMid(mesh.position(p), mesh.position(q));
    const DartId r = exchangeEdge(mesh, d, EdgeTurn::CounterClockwise);
    PCL_SIMPLEX_CHECK(r.isValid(), "equalizeFaceDegrees: exchange refused after canExchangeEdge()");
    // Counter-clockwise turn: p is now adjacent to p1 and q2, q to p2 and q1.
    mesh.setPosition(p, arcMid(top, arcMid(p1, q2)));
    mesh.setPosition(q, arcMid(top, arcMid(p2, q1)));
    ++done;
    for (FaceId g : changed) {
      addUnique(set, g);
      if (touched)
        touched->push_back(g);
    }
  }
  return done;
}

// ---------------------------------------------------------------------------------------------
// Passes
// ---------------------------------------------------------------------------------------------

RefineResult
refine(SimplexMesh& mesh, const std::vector<double>& criterion, double threshold, std::size_t max_vertices,
       const RefinementRegion& region, SplitPlacement placement)
{
  if (std::isnan(threshold))
    throw InvalidInputError("refine: threshold is NaN");
  RefineResult result;
  std::vector<std::pair<double, FaceId>> candidates;
  for (FaceId f : mesh.faces()) {
    if (mesh.isBoundary(f) || f.idx() >= criterion.size())
      continue;
    const double c = criterion[f.idx()];
    if (std::isfinite(c) && c > threshold && region.contains(mesh, f))
      candidates.emplace_back(c, f);
  }
  result.faces_above = candidates.size();
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& l, const auto& r) { return l.first > r.first; });
  std::vector<std::uint8_t> dirty(mesh.faceCapacity(), 0);
  std::vector<FaceId> touched;
  for (const auto& cand : candidates) {
    const FaceId f = cand.second;
    if (f.idx() < dirty.size() && dirty[f.idx()])
      continue;
    if (!mesh.isAlive(f) || mesh.isBoundary(f))
      continue;
    if (mesh.numVertices() + 2 > max_vertices) {
      result.vertex_limit_reached = true;
      break;
    }
    touched.clear();
    const std::vector<VertexId> added =
      splitFaceImpl(mesh, f, placement, placement == SplitPlacement::Surface, touched, result.exchanges);
    if (added.empty())
      continue;
    ++result.faces_split;
    result.new_vertices.insert(result.new_vertices.end(), added.begin(), added.end());
    if (dirty.size() < mesh.faceCapacity())
      dirty.resize(mesh.faceCapacity(), 0);
    for (FaceId g : touched)
      dirty[g.idx()] = 1;
  }
  return result;
}

std::size_t
coarsen(SimplexMesh& mesh, const std::vector<double>& criterion, double threshold, std::size_t min_vertices,
        const RefinementRegion& region)
{
  auto crit = [&](FaceId f) {
    return f.idx() < criterion.size() && std::isfinite(criterion[f.idx()]) ? criterion[f.idx()]
                                                                           : std::numeric_limits<double>::infinity();
  };
  std::vector<std::pair<double, DartId>> candidates;
  for (VertexId v : mesh.vertices())
    for (int i = 0; i < 3; ++i) {
      const DartId d = SimplexMesh::dart(v, i), e = mesh.twin(d);
      if (d.idx() > e.idx())
        continue;
      const FaceId f2 = mesh.faceOf(d), f = mesh.faceOf(e);
      if (mesh.isBoundary(f) || mesh.isBoundary(f2))
        continue;
      const double c = crit(f) + crit(f2);
      if (!(c < threshold) || !region.contains(mesh, f) || !region.contains(mesh, f2))
        continue;
      candidates.emplace_back(c, d);
    }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  std::vector<std::uint8_t> dirty(mesh.faceCapacity(), 0);
  std::size_t removed = 0;
  for (const auto& cand : candidates) {
    const DartId d = cand.second;
    if (mesh.numVertices() < min_vertices + 2)
      break;
    if (!mesh.isAlive(SimplexMesh::vertexOf(d)))
      continue;
    const DartId e = mesh.twin(d);
    const FaceId f2 = mesh.faceOf(d), f = mesh.faceOf(e);
    const FaceId ga = mesh.faceOf(SimplexMesh::rotCcw(d)), gb = mesh.faceOf(SimplexMesh::rotCcw(e));
    if (dirty[f.idx()] || dirty[f2.idx()] || dirty[ga.idx()] || dirty[gb.idx()])
      continue;
    if (mesh.isBoundary(ga) || mesh.isBoundary(gb) || !canRemoveEdge(mesh, d))
      continue;
    const int n1 = mesh.faceDegree(f), n2 = mesh.faceDegree(f2), n3 = mesh.faceDegree(ga), n4 = mesh.faceDegree(gb);
    int delta = degreeEnergy(n1 + n2 - 4) - degreeEnergy(n1) - degreeEnergy(n2);
    if (ga == gb)
      delta += degreeEnergy(n3 - 2) - degreeEnergy(n3);
    else
      delta += degreeEnergy(n3 - 1) - degreeEnergy(n3) + degreeEnergy(n4 - 1) - degreeEnergy(n4);
    if (delta > 0)
      continue;
    const FaceId merged = removeEdge(mesh, d);
    PCL_SIMPLEX_CHECK(merged.isValid(), "coarsen: removeEdge refused after canRemoveEdge()");
    ++removed;
    dirty[f.idx()] = dirty[f2.idx()] = dirty[ga.idx()] = dirty[gb.idx()] = 1;
  }
  return removed;
}

} // namespace pcl_simplex
