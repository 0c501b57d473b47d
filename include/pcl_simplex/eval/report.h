/**
 * \file report.h
 * \brief JSON and plain-text rendering of evaluation results.
 *
 * JSON keys of a MeshComparison (flat, as in shared/tools/meshmetrics.py where both exist):
 * valid, error, diagonal, accuracy, completeness, chamfer_l1, hausdorff, hd95,
 * normal_consistency, precision_<tau>, recall_<tau>, fscore_<tau> (tau printed with %g, e.g.
 * fscore_0.005), seconds, and the objects reconstruction_to_reference and
 * reference_to_reconstruction (count, mean, rms, median, p95, max). Non-finite numbers are null.
 */
#pragma once

#include <pcl_simplex/eval/evaluate.h>
#include <pcl_simplex/eval/metrics.h>
#include <pcl_simplex/eval/topology.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace eval {

/** \brief Minimal ordered JSON object builder (keys kept in insertion order). */
class JsonObject
{
public:
  JsonObject&
  add(const std::string& key, double value);
  JsonObject&
  add(const std::string& key, long long value);
  JsonObject&
  add(const std::string& key, long value);
  JsonObject&
  add(const std::string& key, std::size_t value);
  JsonObject&
  add(const std::string& key, int value);
  JsonObject&
  add(const std::string& key, bool value);
  JsonObject&
  add(const std::string& key, const std::string& value);
  JsonObject&
  add(const std::string& key, const char* value);
  JsonObject&
  add(const std::string& key, const JsonObject& value);
  /** \brief Append all members of other. */
  JsonObject&
  merge(const JsonObject& other);

  /** \brief Serialise on one line. */
  std::string
  str() const;

  /** \brief JSON string literal of s (with quotes and escapes). */
  static std::string
  quote(const std::string& s);

private:
  JsonObject&
  addRaw(const std::string& key, const std::string& json);

  std::vector<std::pair<std::string, std::string>> members_;
};

/** \brief JSON of a distance statistics block. */
JsonObject
toJson(const DistanceStatistics& stats);

/** \brief JSON of a mesh comparison (flat keys, see file comment). */
JsonObject
toJson(const MeshComparison& comparison);

/** \brief JSON of a topology report. */
JsonObject
toJson(const TopologyReport& topology);

/** \brief JSON of a cloud-to-mesh distance (diagonal, mean, rms, median, p95, max, count). */
JsonObject
toJson(const CloudDistance& distance);

/** \brief JSON of a BorderDistance. */
JsonObject
toJson(const BorderDistance& border);

/** \brief Comparison fields plus "topology": {...} when computed. */
JsonObject
toJson(const EvaluationReport& report);

/** \brief Human-readable table of a comparison. */
std::string
formatTable(const MeshComparison& comparison);

/** \brief Human-readable table of a topology report. */
std::string
formatTable(const TopologyReport& topology);

/** \brief Human-readable table of a cloud-to-mesh distance. */
std::string
formatTable(const CloudDistance& distance);

/** \brief Text table of a BorderDistance. */
std::string
formatTable(const BorderDistance& border);

} // namespace eval
} // namespace pcl_simplex
