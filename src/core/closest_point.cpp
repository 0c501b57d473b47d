#include <pcl_simplex/core/closest_point.h>

namespace pcl_simplex {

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
