/**
 * \file flann_closest_point.h
 * \brief Closest data point through FLANN's single kd-tree (the index pcl::KdTreeFLANN wraps),
 *        queried in batches.
 *
 * Why not pcl::search::KdTree one point at a time: FLANN opens an OpenMP parallel region inside
 * every knnSearch call, and PCL's single-point API makes one call per query. Measured on the
 * bundled 36k-point bunny: 3.0 us and 2 futex system calls per query, more than half of the fit's
 * time. One batched knnSearch per iteration pays that once and runs the queries on all cores.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>

#include <memory>
#include <vector>

namespace pcl_simplex {

/** \brief FLANN KDTreeSingleIndex over a fixed point set (float precision, like PCL's). */
class FlannClosestPoint : public ClosestPointQuery
{
public:
  /** \throw InvalidInputError when points is empty or has non-finite coordinates. */
  explicit FlannClosestPoint(const std::vector<Vec3>& points);
  /** \brief Answer batch queries with the mean of the k nearest points (within the distance bound)
    *  instead of the single nearest one, which averages out scanner noise and registration offsets
    *  between overlapping scans (default 1). */
  void setNeighbors(int k);
  ~FlannClosestPoint() override;
  bool closest(const Vec3& query, double max_distance, Vec3& point) const override;
  /** \brief Not reentrant (reuses internal buffers); call from one thread at a time. */
  void closestBatch(const Vec3* queries, std::size_t n, double max_distance, Vec3* points,
                    std::uint8_t* found) const override;
  std::size_t size() const override { return points_.size() / 3; }

private:
  struct Impl;
  std::vector<float> points_;
  int k_ = 1;
  std::unique_ptr<Impl> impl_;
};

} // namespace pcl_simplex
