#include <pcl_simplex/core/adaptation.h>
#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/end_contours.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/parts_model.h>
#include <pcl_simplex/core/topology_cut.h>
#include <pcl_simplex/core/validation.h>

#include "parallel.h"
#include "union_find.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

namespace pcl_simplex {

namespace {

/** A zone of a part's faces with no point of the part near them, with the disc of its rim. */
struct CutZone
{
  std::vector<FaceId> faces;
  Vec3 centre{0, 0, 0};
  double radius = 0; ///< mean distance of the rim's vertices to the centre
  std::uint32_t part = 0;
};

/** The zone and the disc of its rim: the vertices it shares with faces outside it (where the part's
  * surface meets its cut; the zone's own faces can cave in far from there). Empty faces when the
  * zone has no rim (it is a whole component). */
CutZone
cutZone(const SimplexMesh& mesh, std::vector<FaceId> faces, std::uint32_t part)
{
  CutZone z;
  z.part = part;
  std::vector<std::uint8_t> in(mesh.faceCapacity(), 0);
  for (FaceId f : faces)
    in[f.idx()] = 1;
  std::vector<VertexId> rim;
  for (FaceId f : faces)
    for (VertexId v : mesh.faceVertices(f))
      for (int k = 0; k < 3; ++k)
        if (!in[mesh.vertexFace(v, k).idx()]) {
          rim.push_back(v);
          break;
        }
  std::sort(rim.begin(), rim.end());
  rim.erase(std::unique(rim.begin(), rim.end()), rim.end());
  if (rim.empty())
    return z;
  for (VertexId v : rim)
    z.centre += mesh.position(v);
  z.centre = z.centre / static_cast<double>(rim.size());
  for (VertexId v : rim)
    z.radius += norm(mesh.position(v) - z.centre);
  z.radius /= static_cast<double>(rim.size());
  z.faces = std::move(faces);
  return z;
}

/** The unused zone of part nearest centre, within reach x its radius; zones.size() if none. */
std::size_t
nearestZone(const std::vector<CutZone>& zones, const std::vector<std::uint8_t>& used, std::uint32_t part,
            const Vec3& centre, double reach)
{
  std::size_t best = zones.size();
  double best_gap = std::numeric_limits<double>::infinity();
  for (std::size_t z = 0; z < zones.size(); ++z) {
    if (zones[z].part != part || used[z] || zones[z].faces.empty())
      continue;
    const double gap = norm(zones[z].centre - centre);
    if (gap < reach * zones[z].radius && gap < best_gap) {
      best_gap = gap;
      best = z;
    }
  }
  return best;
}

/** The hole of part (by part_of_vertex) whose cycle's centre is nearest centre; invalid if none. */
FaceId
nearestHole(const SimplexMesh& mesh, const std::vector<std::uint32_t>& part_of_vertex, std::uint32_t part,
            const Vec3& centre)
{
  FaceId best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (FaceId h : mesh.faces()) {
    if (!mesh.isBoundary(h))
      continue;
    const std::vector<VertexId> cycle = mesh.faceVertices(h);
    if (part_of_vertex[cycle.front().idx()] != part)
      continue;
    Vec3 c{0, 0, 0};
    for (VertexId v : cycle)
      c += mesh.position(v);
    const double gap = norm(c / static_cast<double>(cycle.size()) - centre);
    if (gap < best_gap) {
      best_gap = gap;
      best = h;
    }
  }
  return best;
}

/** Mean length of the edges along hole h's cycle. */
double
meanCycleEdge(const SimplexMesh& mesh, FaceId h)
{
  const std::vector<VertexId> c = mesh.faceVertices(h);
  double sum = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i)
    sum += norm(mesh.position(c[(i + 1) % c.size()]) - mesh.position(c[i]));
  return sum / static_cast<double>(c.size());
}

/** Split the faces along the tubes (faces with a vertex whose tube_edge is set) while they are
  * longer than kTubeFaceLength x their tube's rim edge: a tube joins two rims by one band of faces
  * as long as the gap between them, which the last fit could not bend. New vertices join the tube. */
void
refineTubes(SimplexMesh& mesh, std::vector<double>& tube_edge)
{
  constexpr double kTubeFaceLength = 3.0; // a regular hexagon is 2 edges across
  constexpr int kRounds = 16;            // each halves the long faces: gaps up to 2^16 rim edges
  for (int round = 0; round < kRounds; ++round) {
    std::vector<FaceId> long_faces;
    for (FaceId f : mesh.faces()) {
      if (mesh.isBoundary(f))
        continue;
      const std::vector<VertexId> vs = mesh.faceVertices(f);
      double edge = 0.0;
      for (VertexId v : vs)
        if (v.idx() < tube_edge.size() && tube_edge[v.idx()] > 0.0)
          edge = edge > 0.0 ? std::min(edge, tube_edge[v.idx()]) : tube_edge[v.idx()];
      if (!(edge > 0.0))
        continue;
      double diameter = 0.0;
      for (std::size_t a = 0; a < vs.size(); ++a)
        for (std::size_t b = a + 1; b < vs.size(); ++b)
          diameter = std::max(diameter, norm(mesh.position(vs[a]) - mesh.position(vs[b])));
      if (diameter > kTubeFaceLength * edge)
        long_faces.push_back(f);
    }
    if (long_faces.empty())
      return;
    for (FaceId f : long_faces) {
      if (!mesh.isAlive(f) || mesh.isBoundary(f))
        continue;
      double edge = 0.0;
      for (VertexId v : mesh.faceVertices(f))
        if (v.idx() < tube_edge.size() && tube_edge[v.idx()] > 0.0)
          edge = tube_edge[v.idx()];
      const std::vector<VertexId> added = splitFace(mesh, f, true);
      tube_edge.resize(mesh.vertexCapacity(), 0.0);
      for (VertexId v : added)
        tube_edge[v.idx()] = edge;
    }
  }
}

/** Move each tube vertex to the mean of its neighbours, kRelaxations times (Jacobi): the tube
  * then runs smoothly from rim to rim, untwisted, whatever the interleaving of the two rims. */
void
relaxTubes(SimplexMesh& mesh, const std::vector<double>& tube_edge)
{
  constexpr int kRelaxations = 20;
  std::vector<VertexId> tube;
  for (VertexId v : mesh.vertices())
    if (v.idx() < tube_edge.size() && tube_edge[v.idx()] > 0.0)
      tube.push_back(v);
  std::vector<Vec3> next(tube.size());
  for (int it = 0; it < kRelaxations; ++it) {
    for (std::size_t i = 0; i < tube.size(); ++i) {
      Vec3 sum{0, 0, 0};
      for (VertexId w : mesh.neighbors(tube[i]))
        sum += mesh.position(w);
      next[i] = sum / 3.0;
    }
    for (std::size_t i = 0; i < tube.size(); ++i)
      mesh.setPosition(tube[i], next[i]);
  }
}

} // namespace

std::vector<PartContact>
partContacts(const std::vector<std::vector<Vec3>>& part_points, const std::vector<const ClosestPointQuery*>& queries,
             const std::vector<double>& spacing, double reach, std::size_t min_points)
{
  const std::size_t n = part_points.size();
  if (queries.size() != n || spacing.size() != n)
    throw InvalidInputError("partContacts: one index and one spacing per part are needed");
  detail::requireInRange(reach, 0.0, 1e6, true, "contact reach");
  std::vector<PartContact> out;
  std::vector<Bounds> box(n);
  for (std::size_t i = 0; i < n; ++i)
    box[i] = boundingBox(part_points[i]);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double r = reach * std::max(spacing[a], spacing[b]);
      if (!(r > 0.0))
        continue;
      PartContact c;
      c.a = static_cast<std::uint32_t>(a);
      c.b = static_cast<std::uint32_t>(b);
      Vec3 sum{0, 0, 0}, near{0, 0, 0};
      for (const auto& [from, to] : {std::pair<std::size_t, std::size_t>{a, b}, {b, a}}) {
        // Only a point within r of the other part's box can be within r of one of its points.
        const Vec3 lo = box[to].min - Vec3{r, r, r}, hi = box[to].max + Vec3{r, r, r};
        for (const Vec3& p : part_points[from])
          if (p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z &&
              queries[to]->closest(p, r, near)) {
            sum += p;
            ++c.points;
          }
      }
      if (c.points < std::max<std::size_t>(1, min_points))
        continue;
      c.centre = sum / static_cast<double>(c.points);
      out.push_back(c);
    }
  std::stable_sort(out.begin(), out.end(), [](const PartContact& x, const PartContact& y) { return x.points > y.points; });
  return out;
}

void
PartsParams::validate() const
{
  part.validate();
  whole.validate();
  detail::requireInRange(contact_distance, 0.0, 100.0, true, "contact distance");
  if (contact_points < 1)
    throw InvalidInputError("contact points = " + std::to_string(contact_points) + ": expected at least 1");
  detail::requireInRange(cut_distance, 0.0, 1000.0, true, "cut distance");
  detail::requireInRange(zone_reach, 0.0, 100.0, true, "zone reach");
  detail::requireInRange(parts_budget, 0.0, 1.0, true, "parts budget");
}

PartsResult
reconstructFromParts(const std::vector<Vec3>& points, const std::vector<Part>& parts, const PartsParams& params,
                     const ReconstructionInputs& inputs)
{
  params.validate();
  if (parts.empty())
    throw InvalidInputError("a model from parts needs at least one part");
  if (inputs.initial != nullptr || inputs.query != nullptr || inputs.normal_line != nullptr)
    throw InvalidInputError("a model from parts takes no initial mesh, fixed closest-point query or normal-line query");
  std::size_t assigned = 0;
  std::vector<std::vector<Vec3>> part_points(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Part& part = parts[i];
    const std::string name = "part " + std::to_string(i + 1) + (part.name.empty() ? "" : " (" + part.name + ")");
    if (part.indices.size() < kMinFitPoints)
      throw InvalidInputError(name + " has " + std::to_string(part.indices.size()) + " points, expected at least " +
                              std::to_string(kMinFitPoints));
    for (std::uint32_t k : part.indices) {
      if (k >= points.size())
        throw InvalidInputError(name + " has the point index " + std::to_string(k) + ", beyond the " +
                                std::to_string(points.size()) + " points");
      part_points[i].push_back(points[k]);
    }
    assigned += part.indices.size();
  }

  // Progress: the parts share the first half of the work by their points, the whole fit the second.
  PartsResult result;
  std::vector<double> share(parts.size()); // of the points
  for (std::size_t i = 0; i < parts.size(); ++i)
    share[i] = static_cast<double>(parts[i].indices.size()) / static_cast<double>(assigned);

  // 1. Each part on its own, closed, from a sphere; with several threads, the parts' fits run side
  //    by side, one thread each, the largest first (a fit on one thread gives what it gives on more).
  const int sphere = sphereVertexCount(params.part.approach.initial_vertices);
  const int whole_max = params.whole.max_vertices > 0 ? params.whole.max_vertices : kBaseVertices;
  const int workers =
      static_cast<int>(std::min<std::size_t>(parts.size(), static_cast<std::size_t>(detail::threadCount(params.part.threads))));
  std::vector<ReconstructionResult> fits(parts.size());
  {
    std::vector<std::size_t> order(parts.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return parts[a].indices.size() > parts[b].indices.size(); });
    std::mutex mutex;                          // the caller's callback, one report at a time
    std::vector<double> fraction(parts.size(), 0.0);
    std::atomic<bool> cancel{false};
    std::atomic<std::size_t> next{0};
    std::vector<std::exception_ptr> failed(parts.size());
    const auto fitPart = [&](std::size_t i) {
      ReconstructionParams p = params.part;
      p.approach.start = InitialShape::Sphere;
      p.cleanup.open_missing = 0.0;
      if (workers > 1)
        p.threads = 1;
      p.max_vertices = std::max(2 * sphere, static_cast<int>(share[i] * params.parts_budget * whole_max));
      ReconstructionInputs in = inputs;
      // Every fit stops at its next report once one is cancelled or has failed.
      in.progress = [&, i](const ProgressInfo& info) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (cancel)
          return false;
        if (!inputs.progress)
          return true;
        fraction[i] = info.fraction_done;
        ProgressInfo scaled = info;
        scaled.fraction_done = 0.0;
        for (std::size_t j = 0; j < parts.size(); ++j)
          scaled.fraction_done += 0.5 * share[j] * fraction[j];
        if (!inputs.progress(scaled))
          cancel = true;
        return !cancel;
      };
      fits[i] = reconstructSurface(part_points[i], p, in);
    };
    const auto work = [&]() {
      for (std::size_t k; (k = next++) < order.size();) {
        try {
          fitPart(order[k]);
        } catch (...) {
          failed[order[k]] = std::current_exception();
          cancel = true;
        }
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w)
      pool.emplace_back(work);
    work();
    for (std::thread& t : pool)
      t.join();
    for (const std::exception_ptr& e : failed)
      if (e)
        std::rethrow_exception(e);
  }
  std::vector<std::uint32_t> part_of_vertex; // part of each vertex slot of result.parts
  std::vector<double> spacing;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    ReconstructionResult& fit = fits[i];
    const std::vector<std::uint32_t> map = appendMesh(result.parts, fit.mesh);
    part_of_vertex.resize(result.parts.vertexCapacity(), kInvalidIndex);
    for (std::uint32_t m : map)
      if (m != kInvalidIndex)
        part_of_vertex[m] = static_cast<std::uint32_t>(i);
    result.part_vertices.push_back(fit.mesh.numVertices());
    spacing.push_back(fit.point_spacing);
    fit.mesh = SimplexMesh();
    result.cancelled = result.cancelled || fit.cancelled;
    result.part_fits.push_back(std::move(fit));
  }
  if (result.cancelled)
    return result;

  // 2. Where the parts meet, and the cut zones of each part: its faces with no point of its own
  //    near them.
  result.joined = result.parts;
  SimplexMesh& joined = result.joined;
  std::vector<std::unique_ptr<ClosestPointQuery>> owned;
  std::vector<const ClosestPointQuery*> queries;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    owned.push_back(inputs.make_query ? inputs.make_query(part_points[i]) : makeRTreeClosestPoint(part_points[i]));
    queries.push_back(owned.back().get());
  }
  const std::vector<PartContact> contacts =
    partContacts(part_points, queries, spacing, params.contact_distance, static_cast<std::size_t>(params.contact_points));
  const auto partOfFace = [&](FaceId f) { return part_of_vertex[SimplexMesh::vertexOf(joined.faceDart(f)).idx()]; };
  std::vector<CutZone> zones;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const double away_distance = params.cut_distance * spacing[i];
    if (!(away_distance > 0.0))
      continue;
    std::vector<std::uint8_t> away = facesAwayFromData(joined, *queries[i], away_distance,
                                                       static_cast<std::size_t>(params.part.cleanup.min_region),
                                                       params.part.cleanup.void_ratio * away_distance);
    for (FaceId f : joined.faces())
      if (away[f.idx()] && partOfFace(f) != i)
        away[f.idx()] = 0;
    for (std::vector<FaceId>& faces : faceZones(joined, away))
      zones.push_back(cutZone(joined, std::move(faces), static_cast<std::uint32_t>(i)));
  }
  result.cut_zones = zones.size();

  // 3. A spanning forest of the contacts, most points first; each joint's two zones opened, then
  //    connected (openZones() keeps the ids of everything outside the zones it opens).
  detail::UnionFind joined_parts(parts.size());
  std::vector<std::uint8_t> used(zones.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> zone_of_junction;
  for (const PartContact& c : contacts) {
    if (joined_parts.find(c.a) == joined_parts.find(c.b))
      continue;
    Junction j;
    j.contact = c;
    const std::size_t za = nearestZone(zones, used, c.a, c.centre, params.zone_reach);
    const std::size_t zb = nearestZone(zones, used, c.b, c.centre, params.zone_reach);
    if (za == zones.size() || zb == zones.size()) {
      j.problem = "no cut zone of part " + std::to_string((za == zones.size() ? c.a : c.b) + 1) + " near the contact";
      result.junctions.push_back(j);
      continue;
    }
    used[za] = used[zb] = 1;
    joined_parts.unite(c.a, c.b);
    zone_of_junction.emplace_back(za, zb);
    result.junctions.push_back(j);
  }
  std::vector<std::uint8_t> open(joined.faceCapacity(), 0);
  for (const auto& [za, zb] : zone_of_junction)
    for (std::size_t z : {za, zb})
      for (FaceId f : zones[z].faces)
        open[f.idx()] = 1;
  // What the zones enclose goes with them: each part keeps its largest piece outside them (a
  // zone around an island would cut it off as a piece of its own).
  std::vector<std::uint8_t> outside(joined.faceCapacity(), 0);
  for (FaceId f : joined.faces())
    outside[f.idx()] = !open[f.idx()];
  std::vector<std::size_t> largest(parts.size(), 0);
  const std::vector<std::vector<FaceId>> pieces = faceZones(joined, outside);
  for (const std::vector<FaceId>& piece : pieces)
    largest[partOfFace(piece.front())] = std::max(largest[partOfFace(piece.front())], piece.size());
  for (const std::vector<FaceId>& piece : pieces)
    if (piece.size() < largest[partOfFace(piece.front())])
      for (FaceId f : piece)
        open[f.idx()] = 1;
  openZones(joined, open);
  part_of_vertex.resize(joined.vertexCapacity(), kInvalidIndex);
  std::vector<double> tube_edge; // per vertex slot: the mean rim edge of its tube, 0 off the tubes
  std::size_t k = 0;
  for (Junction& j : result.junctions) {
    if (!j.problem.empty())
      continue;
    const auto [za, zb] = zone_of_junction[k++];
    const FaceId ha = nearestHole(joined, part_of_vertex, j.contact.a, zones[za].centre);
    const FaceId hb = nearestHole(joined, part_of_vertex, j.contact.b, zones[zb].centre);
    if (!ha.isValid() || !hb.isValid()) {
      j.problem = "the cut zone could not be opened";
      continue;
    }
    const ConnectMatch match = matchHoles(joined, ha, hb);
    j.problem = connectProblem(joined, ha, hb, match);
    if (j.problem.empty()) {
      const double edge = 0.5 * (meanCycleEdge(joined, ha) + meanCycleEdge(joined, hb));
      connect(joined, ha, hb, match);
      j.vertices = match.merged.vertices.size();
      tube_edge.resize(joined.vertexCapacity(), 0.0);
      for (VertexId v : match.merged.vertices)
        tube_edge[v.idx()] = edge;
    }
  }
  refineTubes(joined, tube_edge);
  relaxTubes(joined, tube_edge);
  // Holes of joints that failed are closed again: a part stays closed apart from its joints.
  for (FaceId h : joined.faces())
    if (joined.isBoundary(h))
      closeFace(joined, h);
  // Pieces the openings cut off (far smaller than any part) are dropped.
  const std::size_t smallest = *std::min_element(result.part_vertices.begin(), result.part_vertices.end());
  std::size_t count = 0;
  const std::vector<std::uint32_t> label = componentLabels(joined, &count);
  std::vector<std::size_t> size(count, 0);
  std::vector<FaceId> face_of(count);
  for (VertexId v : joined.vertices()) {
    ++size[label[v.idx()]];
    face_of[label[v.idx()]] = joined.vertexFace(v, 0);
  }
  for (std::size_t c = 0; c < count; ++c)
    if (10 * size[c] < smallest) {
      removeComponent(joined, face_of[c]);
      ++result.pieces_dropped;
    }

  // 4. The whole, from the joined mesh.
  ReconstructionParams whole = params.whole;
  if (whole.max_vertices > 0) // 0: from the data, and at least the joined mesh
    whole.max_vertices = std::max(whole.max_vertices, static_cast<int>(joined.numVertices()));
  ReconstructionInputs whole_inputs = inputs;
  whole_inputs.initial = &joined;
  if (inputs.progress)
    whole_inputs.progress = [&inputs](const ProgressInfo& info) {
      ProgressInfo scaled = info;
      scaled.fraction_done = 0.5 + 0.5 * info.fraction_done;
      return inputs.progress(scaled);
    };
  result.whole = reconstructSurface(points, whole, whole_inputs);
  result.cancelled = result.whole.cancelled;
  return result;
}

} // namespace pcl_simplex
