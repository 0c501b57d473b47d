/**
 * \file flann_closest_point.h
 * \brief Closest data point through FLANN's single kd-tree (the index pcl::KdTreeFLANN wraps),
 *        queried in batches.
 *
 * Why not pcl::search::KdTree one point at a time: FLANN opens an OpenMP parallel region inside
 * every knnSearch call, and PCL's single-point API makes one call per query. Measured on the
 * bundled 36k-point scan sample: 3.0 us and 2 futex system calls per query, more than half of the fit's
 * time. One batched knnSearch per iteration pays that once and runs the queries on all cores.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>

#include <memory>
#include <vector>

namespace pcl_simplex {

/** \brief FLANN KDTreeSingleIndex over a fixed point set (float precision, like PCL's); any k up to 64.
  *  Safe to call from several threads (each batch uses its own buffers). */
class FlannClosestPoint : public ClosestPointQuery
{
public:
  /** \throw InvalidInputError when points is empty or has non-finite coordinates. */
  explicit FlannClosestPoint(const std::vector<Vec3>& points);
  ~FlannClosestPoint() override;
  bool closest(const Vec3& query, double max_distance, Vec3& point) const override;
  std::size_t nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const override;
  /** \brief One knnSearch for all queries, on `threads` cores (0 = OpenMP's default). */
  void nearestBatch(const Vec3* queries, std::size_t n, std::size_t k, double max_distance, Vec3* points,
                    std::uint32_t* counts, int threads = 0) const override;
  std::size_t maxNeighbors() const override { return 64; }
  std::size_t size() const override { return points_.size() / 3; }

private:
  struct Impl;
  std::vector<float> points_;
  std::unique_ptr<Impl> impl_;
};

/** \brief The fit's index factory for FLANN (ReconstructionInputs::make_query). */
std::unique_ptr<ClosestPointQuery> makeFlannClosestPoint(const std::vector<Vec3>& points);

} // namespace pcl_simplex
