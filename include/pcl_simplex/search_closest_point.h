/**
 * \file search_closest_point.h
 * \brief Adapter: a pcl::search::Search (KdTreeFLANN by default) behind pcl_simplex::ClosestPointQuery.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>

#include <pcl/point_cloud.h>
#include <pcl/search/search.h>

namespace pcl_simplex {

/** \brief Nearest data point through a PCL search object whose input cloud is already set. */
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
    PointT q;
    q.x = static_cast<float>(query.x);
    q.y = static_cast<float>(query.y);
    q.z = static_cast<float>(query.z);
    pcl::Indices k_indices(1);
    std::vector<float> k_sqr(1);
    // k = 1 nearest search is cheaper than a radius search followed by a scan; D is applied after.
    if (search_->nearestKSearch(q, 1, k_indices, k_sqr) < 1)
      return false;
    if (static_cast<double>(k_sqr[0]) > max_distance * max_distance)
      return false;
    const PointT& p = (*cloud_)[k_indices[0]];
    point = {p.x, p.y, p.z};
    return true;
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
