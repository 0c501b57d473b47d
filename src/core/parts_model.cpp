#include <pcl_simplex/core/builders.h>
#include <pcl_simplex/core/end_contours.h>
#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/missing_data.h>
#include <pcl_simplex/core/parts_model.h>
#include <pcl_simplex/core/topology_cut.h>

#include "union_find.h"

#include <algorithm>
#include <limits>
#include <numeric>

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
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double r = reach * std::max(spacing[a], spacing[b]);
      if (!(r > 0.0))
        continue;
      PartContact c;
      c.a = static_cast<std::uint32_t>(a);
      c.b = static_cast<std::uint32_t>(b);
      Vec3 sum{0, 0, 0}, near{0, 0, 0};
      for (const auto& [from, to] : {std::pair<std::size_t, std::size_t>{a, b}, {b, a}})
        for (const Vec3& p : part_points[from])
          if (queries[to]->closest(p, r, near)) {
            sum += p;
            ++c.points;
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
  double done_before = 0.0, share = 0.0;
  ReconstructionInputs fit_inputs = inputs;
  if (inputs.progress)
    fit_inputs.progress = [&](const ProgressInfo& info) {
      ProgressInfo scaled = info;
      scaled.fraction_done = done_before + share * info.fraction_done;
      return inputs.progress(scaled);
    };

  // 1. Each part on its own, closed, from a sphere.
  const int sphere = sphereVertexCount(params.part.approach.initial_vertices);
  std::vector<std::uint32_t> part_of_vertex; // part of each vertex slot of result.parts
  std::vector<double> spacing;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    ReconstructionParams p = params.part;
    p.approach.start = InitialShape::Sphere;
    p.cleanup.open_missing = 0.0;
    const double fraction = static_cast<double>(parts[i].indices.size()) / static_cast<double>(assigned);
    p.max_vertices = std::max(2 * sphere, static_cast<int>(fraction * params.parts_budget * params.whole.max_vertices));
    share = 0.5 * fraction;
    ReconstructionResult fit = reconstructSurface(part_points[i], p, fit_inputs);
    done_before += share;
    const std::vector<std::uint32_t> map = appendMesh(result.parts, fit.mesh);
    part_of_vertex.resize(result.parts.vertexCapacity(), kInvalidIndex);
    for (std::uint32_t m : map)
      if (m != kInvalidIndex)
        part_of_vertex[m] = static_cast<std::uint32_t>(i);
    result.part_vertices.push_back(fit.mesh.numVertices());
    spacing.push_back(fit.point_spacing);
    fit.mesh = SimplexMesh();
    const bool cancelled = fit.cancelled;
    result.part_fits.push_back(std::move(fit));
    if (cancelled) {
      result.cancelled = true;
      return result;
    }
  }

  // 2. The cut zones of each part, and where the parts meet.
  result.joined = result.parts;
  SimplexMesh& joined = result.joined;
  std::vector<std::unique_ptr<ClosestPointQuery>> owned;
  std::vector<const ClosestPointQuery*> queries;
  std::vector<CutZone> zones;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    owned.push_back(inputs.make_query ? inputs.make_query(part_points[i]) : makeRTreeClosestPoint(part_points[i]));
    queries.push_back(owned.back().get());
    const double away_distance = params.cut_distance * spacing[i];
    if (!(away_distance > 0.0))
      continue;
    std::vector<std::uint8_t> away = facesAwayFromData(joined, *queries.back(), away_distance,
                                                       static_cast<std::size_t>(params.part.cleanup.min_region),
                                                       params.part.cleanup.void_ratio * away_distance);
    for (FaceId f : joined.faces())
      if (away[f.idx()] && part_of_vertex[SimplexMesh::vertexOf(joined.faceDart(f)).idx()] != i)
        away[f.idx()] = 0;
    for (std::vector<FaceId>& faces : faceZones(joined, away))
      zones.push_back(cutZone(joined, std::move(faces), static_cast<std::uint32_t>(i)));
  }
  result.cut_zones = zones.size();
  const std::vector<PartContact> contacts =
    partContacts(part_points, queries, spacing, params.contact_distance, static_cast<std::size_t>(params.contact_points));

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
  openZones(joined, open);
  part_of_vertex.resize(joined.vertexCapacity(), kInvalidIndex);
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
      connect(joined, ha, hb, match);
      j.vertices = match.merged.vertices.size();
    }
  }
  // Holes of joints that failed are closed again: a part stays closed apart from its joints.
  for (FaceId h : joined.faces())
    if (joined.isBoundary(h))
      closeFace(joined, h);

  // 4. The whole, from the joined mesh.
  ReconstructionParams whole = params.whole;
  whole.max_vertices = std::max(whole.max_vertices, static_cast<int>(joined.numVertices()));
  ReconstructionInputs whole_inputs = fit_inputs;
  whole_inputs.initial = &joined;
  done_before = 0.5;
  share = 0.5;
  result.whole = reconstructSurface(points, whole, whole_inputs);
  result.cancelled = result.whole.cancelled;
  return result;
}

} // namespace pcl_simplex
