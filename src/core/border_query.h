// Internal to the core: the border points of the data (border_points.h) as a closest-point index
// that tests the points only where it is asked. Not installed.
#pragma once

#include <pcl_simplex/core/closest_point.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace pcl_simplex {
namespace detail {

/** \brief Nearest border points of the data (the points findBorderPoints() flags), each point tested
  *  the first time a query comes near it.
  *
  * The end contours are the only users of the border, and they lie near a few holes: testing every
  * point (32 nearest neighbours each) cost more than the contours' whole fit on dense data. Here
  * the points are binned in a grid of cubes (PointGrid) half as wide as the first query's radius;
  * a query tests the untested cubes within its radius, then answers from their border points. The answers are
  * those of an index over all border points. The k nearest neighbours of the test come from the
  * data's own index (any ClosestPointQuery with maxNeighbors() > k; an R-tree otherwise).
  *
  * Thread safety: queries may come from several threads; the tests they trigger run under a lock. */
class BorderPointQuery final : public ClosestPointQuery
{
public:
  /** \param[in] points the data (finite) \param[in] data an index over the same points, or null
    * \param[in] k, ratio the border test's parameters (findBorderPoints()) */
  BorderPointQuery(const std::vector<Vec3>& points, const ClosestPointQuery* data, int k, double ratio,
                   int threads);
  ~BorderPointQuery() override;

  bool closest(const Vec3& query, double max_distance, Vec3& point) const override;
  std::size_t nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const override;
  void nearestBatch(const Vec3* queries, std::size_t n, std::size_t k, double max_distance, Vec3* points,
                    std::uint32_t* counts, int threads = 0) const override;
  std::size_t maxNeighbors() const override { return 64; }
  /** \brief Number of data points (border or not). */
  std::size_t size() const override { return points_.size(); }
  /** \brief Points tested so far. */
  std::size_t testedPoints() const;

private:
  struct Grid;
  /** Builds the grid (first call) and tests the cubes within max_distance of the queries. */
  void prepare(const Vec3* queries, std::size_t n, double max_distance) const;
  std::size_t answer(const Vec3& query, std::size_t k, double max_distance, Vec3* out) const;

  const std::vector<Vec3>& points_;
  const ClosestPointQuery* data_;
  std::unique_ptr<ClosestPointQuery> owned_; ///< the R-tree when data cannot give k + 1 neighbours
  int k_;
  double ratio_;
  int threads_;
  mutable std::mutex mutex_;
  mutable std::unique_ptr<Grid> grid_;
};

} // namespace detail
} // namespace pcl_simplex
