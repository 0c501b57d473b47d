/**
 * \file closest_point.h
 * \brief The closest-data-point interface used by the external force, and a brute-force version.
 *
 * The core never sees a search structure: the PCL adapter wraps pcl::search::Search (KdTreeFLANN)
 * behind this interface, organised data can answer in O(1), and tests use BruteForceClosestPoint.
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Closest data point queries; implementations must be safe to call from several threads. */
class ClosestPointQuery
{
public:
  virtual ~ClosestPointQuery() = default;
  /** \brief Closest data point to query within max_distance.
    * \param[in] query the query position
    * \param[in] max_distance search radius (> 0)
    * \param[out] point the closest data point, when found
    * \return false when no data point lies within max_distance */
  virtual bool closest(const Vec3& query, double max_distance, Vec3& point) const = 0;
  /** \brief Closest points of n queries at once (the solver's hot path; called from one thread,
    *  implementations may parallelise inside). Default: closest() in an OpenMP loop.
    * \param[out] points n results \param[out] found n flags (1 = found within max_distance) */
  virtual void closestBatch(const Vec3* queries, std::size_t n, double max_distance, Vec3* points,
                            std::uint8_t* found) const;
  /** \brief Number of data points. */
  virtual std::size_t size() const = 0;
};

/** \brief O(n) reference implementation over a point list (tests, tiny inputs). */
class BruteForceClosestPoint : public ClosestPointQuery
{
public:
  explicit BruteForceClosestPoint(std::vector<Vec3> points) : points_(std::move(points)) {}
  bool closest(const Vec3& query, double max_distance, Vec3& point) const override;
  std::size_t size() const override { return points_.size(); }

private:
  std::vector<Vec3> points_;
};

} // namespace pcl_simplex
