#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/reconstruction.h>

#include "point_rtree.h"

#include <algorithm>
#include <iterator>
#include <utility>

namespace pcl_simplex {

namespace {

/** Nearest points through a bulk-loaded Boost.Geometry R-tree (the core's default index). */
class RTreeClosestPoint final : public ClosestPointQuery
{
public:
  explicit RTreeClosestPoint(const std::vector<Vec3>& points) : points_(points), tree_(detail::buildPointRTree(points_))
  {
  }

  bool closest(const Vec3& query, double max_distance, Vec3& point) const override
  {
    return nearest(query, 1, max_distance, &point) == 1;
  }

  std::size_t nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* out) const override
  {
    namespace bgi = boost::geometry::index;
    if (k == 0 || !isFinite(query))
      return 0;
    std::vector<detail::RTreeEntry> hits;
    hits.reserve(k);
    tree_.query(bgi::nearest(detail::toRTreePoint(query), static_cast<unsigned>(k)), std::back_inserter(hits));
    std::vector<std::pair<double, std::uint32_t>> within;
    within.reserve(hits.size());
    const double r2 = max_distance * max_distance;
    for (const auto& h : hits) {
      const double d2 = squaredNorm(points_[h.second] - query);
      if (d2 <= r2)
        within.emplace_back(d2, h.second);
    }
    std::sort(within.begin(), within.end());
    for (std::size_t j = 0; j < within.size(); ++j)
      out[j] = points_[within[j].second];
    return within.size();
  }

  std::size_t maxNeighbors() const override { return 64; }
  std::size_t size() const override { return points_.size(); }

private:
  std::vector<Vec3> points_;
  detail::PointRTree tree_;
};

} // namespace

std::unique_ptr<ClosestPointQuery>
makeRTreeClosestPoint(const std::vector<Vec3>& points)
{
  if (points.empty())
    throw InvalidInputError("makeRTreeClosestPoint: no data points");
  for (const Vec3& p : points)
    if (!isFinite(p))
      throw InvalidInputError("makeRTreeClosestPoint: non-finite data point");
  return std::make_unique<RTreeClosestPoint>(points);
}

} // namespace pcl_simplex
