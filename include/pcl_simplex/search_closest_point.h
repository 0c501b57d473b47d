/**
 * \file search_closest_point.h
 * \brief Adapter: a pcl::search::Search (KdTreeFLANN by default) behind pcl_simplex::ClosestPointQuery.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>

#include <pcl/point_cloud.h>
#include <pcl/search/search.h>

namespace pcl_simplex {

/** \brief Nearest data points through a PCL search object whose input cloud is already set
  *  (queried point by point: PCL's interface has no batch). */
template <typename PointT>
class SearchClosestPoint : public ClosestPointQuery
{
public:
  using SearchPtr = typename pcl::search::Search<PointT>::Ptr;
  /** \param[in] search a search object with its input cloud (and indices) set
    * \param[in] cloud the cloud the search object indexes
    * \param[in] size number of indexed (finite) points */
  SearchClosestPoint(SearchPtr search, typename pcl::PointCloud<PointT>::ConstPtr cloud, std::size_t size)
  : search_(std::move(search)), cloud_(std::move(cloud)), size_(size)
  {}

  bool
  closest(const Vec3& query, double max_distance, Vec3& point) const override
  {
    return nearest(query, 1, max_distance, &point) == 1;
  }

  std::size_t
  nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const override
  {
    if (k == 0 || !isFinite(query))
      return 0;
    PointT q;
    q.x = static_cast<float>(query.x);
    q.y = static_cast<float>(query.y);
    q.z = static_cast<float>(query.z);
    pcl::Indices k_indices(k);
    std::vector<float> k_sqr(k);
    // A k nearest search is cheaper than a radius search followed by a scan; D is applied after.
    const int found = search_->nearestKSearch(q, static_cast<int>(k), k_indices, k_sqr);
    std::size_t count = 0;
    for (int j = 0; j < found; ++j) {
      if (static_cast<double>(k_sqr[j]) > max_distance * max_distance)
        continue;
      const PointT& p = (*cloud_)[k_indices[j]];
      points[count++] = {p.x, p.y, p.z};
    }
    return count;
  }

  std::size_t
  maxNeighbors() const override
  {
    return 64;
  }

  std::size_t
  size() const override
  {
    return size_;
  }

private:
  SearchPtr search_;
  typename pcl::PointCloud<PointT>::ConstPtr cloud_;
  std::size_t size_;
};

} // namespace pcl_simplex
