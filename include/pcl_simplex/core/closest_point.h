/**
 * \file closest_point.h
 * \brief The nearest-data-point interface used by the external force, and a brute-force version.
 *
 * A ClosestPointQuery answers one question: which data points lie nearest to a position, within
 * a radius. What the force does with them (the closest one, or the mean of the k nearest as the
 * Deformer's target estimate) is not the index's business, so every index (FLANN's kd-tree in the
 * PCL adapter, the O(1) projection on organized range images, the core's R-tree, the brute-force
 * one of the tests) gives the same force model. The core never sees a search structure.
 */
#pragma once

#include <pcl_simplex/core/types.h>

#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief Nearest data points within a radius. All methods are const and safe to call from
  *  several threads at once (implementations keep no mutable state). */
class ClosestPointQuery
{
public:
  virtual ~ClosestPointQuery() = default;
  /** \brief Closest data point to query within max_distance.
    * \return false when no data point lies within max_distance */
  virtual bool closest(const Vec3& query, double max_distance, Vec3& point) const = 0;
  /** \brief Up to k data points nearest to query within max_distance, nearest first.
    * \param[out] points room for k points \return how many were found (0 to k).
    * The default answers k = 1 through closest() and throws InvalidInputError for k > 1:
    * indices that can do more override it (and maxNeighbors()). */
  virtual std::size_t nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const;
  /** \brief nearest() for n queries: points[i k ...] and counts[i] for query i (the solver's hot
    *  path). Default: nearest() in an OpenMP loop of `threads` threads (0 = OpenMP's default). */
  virtual void nearestBatch(const Vec3* queries, std::size_t n, std::size_t k, double max_distance, Vec3* points,
                            std::uint32_t* counts, int threads = 0) const;
  /** \brief Largest k that nearest() accepts. */
  virtual std::size_t maxNeighbors() const { return 1; }
  /** \brief Number of data points. */
  virtual std::size_t size() const = 0;

  /** \brief The closest point of n queries (nearestBatch() with k = 1; found[i] = 1 when found). */
  void closestBatch(const Vec3* queries, std::size_t n, double max_distance, Vec3* points, std::uint8_t* found,
                    int threads = 0) const;
};

/** \brief External-force targets searched along each vertex's normal line (images: the nearest
  *  iso-value crossing or edge along the normal, in O(1) per vertex on a voxel grid), used by the
  *  Deformer instead of the nearest data points when set. Implementations are const and
  *  thread-safe. */
class NormalLineQuery
{
public:
  virtual ~NormalLineQuery() = default;
  /** \brief For n vertices at positions with unit normals: the target on the line
    *  position + t normal, |t| <= max_distance (found[i] = 1), or found[i] = 0.
    * \param[in] threads OpenMP threads, 0 = OpenMP's default */
  virtual void targetsAlongNormals(const Vec3* positions, const Vec3* normals, std::size_t n, double max_distance,
                                   Vec3* targets, std::uint8_t* found, int threads = 0) const = 0;
};

/** \brief Scratch storage of nearestMeanBatch() (reused between calls to avoid allocations). */
struct NearestScratch
{
  std::vector<Vec3> points;
  std::vector<std::uint32_t> counts;
};

/** \brief The external force's target of n positions: the mean of the (up to) k nearest data points
  *  within max_distance (the closest point when k = 1). found[i] = 0 when none lies within it.
  *  One definition for every user (the Deformer, the refinement criterion), whatever the index. */
void nearestMeanBatch(const ClosestPointQuery& query, const Vec3* positions, std::size_t n, std::size_t k,
                      double max_distance, Vec3* targets, std::uint8_t* found, int threads = 0,
                      NearestScratch* scratch = nullptr);

/** \brief O(n) reference implementation over a point list (tests, tiny inputs); any k. */
class BruteForceClosestPoint : public ClosestPointQuery
{
public:
  explicit BruteForceClosestPoint(std::vector<Vec3> points) : points_(std::move(points)) {}
  bool closest(const Vec3& query, double max_distance, Vec3& point) const override;
  std::size_t nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const override;
  std::size_t maxNeighbors() const override { return points_.size(); }
  std::size_t size() const override { return points_.size(); }

private:
  std::vector<Vec3> points_;
};

} // namespace pcl_simplex
