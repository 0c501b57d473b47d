#include <pcl_simplex/core/closest_point.h>

namespace pcl_simplex {

void
ClosestPointQuery::closestBatch(const Vec3* queries, std::size_t n, double max_distance, Vec3* points,
                                std::uint8_t* found) const
{
  const long count = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < count; ++i)
    found[i] = closest(queries[i], max_distance, points[i]) ? 1 : 0;
}

bool
BruteForceClosestPoint::closest(const Vec3& query, double max_distance, Vec3& point) const
{
  double best = max_distance * max_distance;
  bool found = false;
  for (const Vec3& p : points_) {
    const double d2 = squaredNorm(p - query);
    if (d2 <= best) {
      best = d2;
      point = p;
      found = true;
    }
  }
  return found;
}

} // namespace pcl_simplex
