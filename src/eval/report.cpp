#include <pcl_simplex/eval/report.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace pcl_simplex {
namespace eval {

namespace {

std::string
number(double v)
{
  if (!std::isfinite(v))
    return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

std::string
tauKey(const char* prefix, double tau)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s_%g", prefix, tau);
  return buf;
}

std::string
line(const char* label, const std::string& value)
{
  char buf[256];
  std::snprintf(buf, sizeof(buf), "  %-38s %s\n", label, value.c_str());
  return buf;
}

std::string
fmt(double v, const char* format = "%.6g")
{
  if (!std::isfinite(v))
    return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

std::string
count(std::size_t v)
{
  return std::to_string(v);
}

} // namespace

JsonObject&
JsonObject::addRaw(const std::string& key, const std::string& json)
{
  members_.emplace_back(key, json);
  return *this;
}

JsonObject&
JsonObject::add(const std::string& key, double value)
{
  return addRaw(key, number(value));
}

JsonObject&
JsonObject::add(const std::string& key, long long value)
{
  return addRaw(key, std::to_string(value));
}

JsonObject&
JsonObject::add(const std::string& key, long value)
{
  return addRaw(key, std::to_string(value));
}

JsonObject&
JsonObject::add(const std::string& key, std::size_t value)
{
  return addRaw(key, std::to_string(value));
}

JsonObject&
JsonObject::add(const std::string& key, int value)
{
  return addRaw(key, std::to_string(value));
}

JsonObject&
JsonObject::add(const std::string& key, bool value)
{
  return addRaw(key, value ? "true" : "false");
}

JsonObject&
JsonObject::add(const std::string& key, const std::string& value)
{
  return addRaw(key, quote(value));
}

JsonObject&
JsonObject::add(const std::string& key, const char* value)
{
  return addRaw(key, quote(value ? value : ""));
}

JsonObject&
JsonObject::add(const std::string& key, const JsonObject& value)
{
  return addRaw(key, value.str());
}

JsonObject&
JsonObject::merge(const JsonObject& other)
{
  members_.insert(members_.end(), other.members_.begin(), other.members_.end());
  return *this;
}

std::string
JsonObject::str() const
{
  std::string out = "{";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    if (i > 0)
      out += ", ";
    out += quote(members_[i].first);
    out += ": ";
    out += members_[i].second;
  }
  out += "}";
  return out;
}

std::string
JsonObject::quote(const std::string& s)
{
  std::string out = "\"";
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
    case '"':
      out += "\\\"";
      break;
    case '\\':
      out += "\\\\";
      break;
    case '\n':
      out += "\\n";
      break;
    case '\r':
      out += "\\r";
      break;
    case '\t':
      out += "\\t";
      break;
    default:
      if (c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof(buf), "\\u%04x", c);
        out += buf;
      }
      else
        out += ch;
    }
  }
  out += "\"";
  return out;
}

JsonObject
toJson(const DistanceStatistics& stats)
{
  JsonObject o;
  o.add("count", stats.count)
      .add("mean", stats.mean)
      .add("rms", stats.rms)
      .add("median", stats.median)
      .add("p95", stats.p95)
      .add("max", stats.max);
  return o;
}

JsonObject
toJson(const MeshComparison& c)
{
  JsonObject o;
  o.add("valid", c.valid);
  if (!c.valid)
    o.add("error", c.error);
  o.add("diagonal", c.diagonal)
      .add("accuracy", c.accuracy)
      .add("completeness", c.completeness)
      .add("chamfer_l1", c.chamfer_l1)
      .add("hausdorff", c.hausdorff)
      .add("hd95", c.hd95)
      .add("normal_consistency", c.normal_consistency);
  for (const FScore& f : c.fscores) {
    o.add(tauKey("precision", f.threshold), f.precision);
    o.add(tauKey("recall", f.threshold), f.recall);
    o.add(tauKey("fscore", f.threshold), f.fscore);
  }
  o.add("reconstruction_to_reference", toJson(c.reconstruction_to_reference));
  o.add("reference_to_reconstruction", toJson(c.reference_to_reconstruction));
  o.add("seconds", c.seconds);
  return o;
}

JsonObject
toJson(const TopologyReport& t)
{
  JsonObject o;
  o.add("vertices", t.vertices)
      .add("referenced_vertices", t.referenced_vertices)
      .add("unreferenced_vertices", t.unreferenced_vertices)
      .add("faces", t.faces)
      .add("degenerate_faces", t.degenerate_faces)
      .add("zero_area_faces", t.zero_area_faces)
      .add("duplicate_faces", t.duplicate_faces)
      .add("edges", t.edges)
      .add("components", t.components)
      .add("boundary_edges", t.boundary_edges)
      .add("boundary_loops", t.boundary_loops)
      .add("nonmanifold_edges", t.non_manifold_edges)
      .add("nonmanifold_vertices", t.non_manifold_vertices)
      .add("inconsistent_edges", t.inconsistent_edges)
      .add("orientable", t.orientable)
      .add("manifold", t.manifold)
      .add("euler", t.euler_characteristic);
  if (t.genus >= 0)
    o.add("genus", t.genus);
  else
    o.add("genus", std::numeric_limits<double>::quiet_NaN());
  o.add("watertight", t.watertight);
  if (t.self_intersections_computed) {
    o.add("self_intersecting", t.self_intersections.pairs > 0)
        .add("self_intersecting_pairs", t.self_intersections.pairs)
        .add("self_intersecting_faces", t.self_intersections.triangles)
        .add("self_intersecting_pairs_disjoint", t.self_intersections.pairs_by_shared_vertices[0])
        .add("self_intersecting_pairs_vertex", t.self_intersections.pairs_by_shared_vertices[1])
        .add("self_intersecting_pairs_edge", t.self_intersections.pairs_by_shared_vertices[2])
        .add("self_intersecting_pairs_duplicate", t.self_intersections.pairs_by_shared_vertices[3]);
  }
  else {
    o.add("self_intersecting", std::numeric_limits<double>::quiet_NaN());
  }
  o.add("seconds", t.seconds);
  return o;
}

JsonObject
toJson(const CloudDistance& d)
{
  JsonObject o;
  o.add("valid", d.valid);
  if (!d.valid)
    o.add("error", d.error);
  o.add("diagonal", d.diagonal)
      .add("count", d.distance.count)
      .add("mean", d.distance.mean)
      .add("rms", d.distance.rms)
      .add("median", d.distance.median)
      .add("p95", d.distance.p95)
      .add("max", d.distance.max)
      .add("seconds", d.seconds);
  return o;
}

JsonObject
toJson(const EvaluationReport& report)
{
  JsonObject o = toJson(report.distances);
  if (report.topology_computed)
    o.add("topology", toJson(report.topology));
  return o;
}

std::string
formatTable(const MeshComparison& c)
{
  std::string s = "Distances (fraction of the reference bounding-box diagonal ";
  s += fmt(c.diagonal) + ")\n";
  if (!c.valid)
    return s + line("error", c.error);
  s += line("accuracy (recon -> ref, mean)", fmt(c.accuracy));
  s += line("completeness (ref -> recon, mean)", fmt(c.completeness));
  s += line("chamfer-L1", fmt(c.chamfer_l1));
  s += line("hausdorff", fmt(c.hausdorff));
  s += line("hd95", fmt(c.hd95));
  s += line("normal consistency", fmt(c.normal_consistency));
  for (const FScore& f : c.fscores) {
    char label[96];
    std::snprintf(label, sizeof(label), "F-score @ %g%% (P / R)", 100.0 * f.threshold);
    s += line(label, fmt(f.fscore) + "  (" + fmt(f.precision) + " / " + fmt(f.recall) + ")");
  }
  const DistanceStatistics& a = c.reconstruction_to_reference;
  const DistanceStatistics& b = c.reference_to_reconstruction;
  s += line("recon -> ref  median / p95 / max",
            fmt(a.median) + " / " + fmt(a.p95) + " / " + fmt(a.max));
  s += line("ref -> recon  median / p95 / max",
            fmt(b.median) + " / " + fmt(b.p95) + " / " + fmt(b.max));
  s += line("samples per side", count(a.count) + " / " + count(b.count));
  return s;
}

std::string
formatTable(const TopologyReport& t)
{
  std::string s = "Topology of the reconstruction\n";
  s += line("vertices (referenced / unreferenced)",
            count(t.vertices) + " (" + count(t.referenced_vertices) + " / " +
                count(t.unreferenced_vertices) + ")");
  s += line("faces (degenerate / zero-area / dup.)",
            count(t.faces) + " (" + count(t.degenerate_faces) + " / " + count(t.zero_area_faces) +
                " / " + count(t.duplicate_faces) + ")");
  s += line("edges", count(t.edges));
  s += line("connected components", count(t.components));
  s += line("boundary edges / loops", count(t.boundary_edges) + " / " + count(t.boundary_loops));
  s += line("non-manifold edges / vertices",
            count(t.non_manifold_edges) + " / " + count(t.non_manifold_vertices));
  s += line("inconsistently oriented edges", count(t.inconsistent_edges));
  s += line("orientable", t.orientable ? "yes" : "no");
  s += line("euler characteristic", std::to_string(t.euler_characteristic));
  s += line("genus", t.genus >= 0 ? std::to_string(t.genus) : std::string("undefined"));
  s += line("watertight", t.watertight ? "yes" : "no");
  if (t.self_intersections_computed) {
    const auto& by = t.self_intersections.pairs_by_shared_vertices;
    s += line("self-intersecting pairs / faces",
              count(t.self_intersections.pairs) + " / " + count(t.self_intersections.triangles));
    s += line("  pairs sharing 0 / 1 / 2 / 3 vertices", count(by[0]) + " / " + count(by[1]) +
                                                         " / " + count(by[2]) + " / " +
                                                         count(by[3]));
  }
  else {
    s += line("self-intersecting pairs", "not computed");
  }
  return s;
}

std::string
formatTable(const CloudDistance& d)
{
  std::string s = "Cloud -> mesh distance (fraction of the cloud bounding-box diagonal ";
  s += fmt(d.diagonal) + ")\n";
  if (!d.valid)
    return s + line("error", d.error);
  s += line("points", count(d.distance.count));
  s += line("mean", fmt(d.distance.mean));
  s += line("rms", fmt(d.distance.rms));
  s += line("median", fmt(d.distance.median));
  s += line("p95", fmt(d.distance.p95));
  s += line("max", fmt(d.distance.max));
  return s;
}

JsonObject
toJson(const BorderDistance& b)
{
  JsonObject o;
  o.add("valid", b.valid);
  if (!b.valid)
    o.add("error", b.error);
  o.add("diagonal", b.diagonal)
      .add("spacing", b.spacing)
      .add("boundary_vertices", b.boundary_vertices)
      .add("border_points", b.border_points);
  if (b.valid)
    o.add("boundary_to_border", toJson(b.boundary_to_border)).add("border_to_boundary", toJson(b.border_to_boundary));
  return o;
}

std::string
formatTable(const BorderDistance& b)
{
  std::string s = "Mesh boundary <-> data border (fraction of the cloud bounding-box diagonal ";
  s += fmt(b.diagonal) + ")\n";
  s += line("boundary vertices", count(b.boundary_vertices));
  s += line("border points", count(b.border_points));
  s += line("point spacing", fmt(b.spacing));
  if (!b.valid)
    return s + line("error", b.error);
  s += line("boundary -> border mean", fmt(b.boundary_to_border.mean));
  s += line("boundary -> border p95", fmt(b.boundary_to_border.p95));
  s += line("border -> boundary mean", fmt(b.border_to_boundary.mean));
  s += line("border -> boundary p95", fmt(b.border_to_boundary.p95));
  return s;
}

} // namespace eval
} // namespace pcl_simplex
