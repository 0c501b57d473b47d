#include <pcl_simplex/core/bounds.h>
#include <pcl_simplex/core/errors.h>

namespace pcl_simplex {

Bounds
boundingBox(const std::vector<Vec3>& points)
{
  Bounds b;
  for (const Vec3& p : points)
    b.extend(p);
  return b;
}

Bounds
computeBounds(const std::vector<Vec3>& points)
{
  if (points.empty())
    throw InvalidInputError("no data points");
  Bounds b;
  for (const Vec3& p : points) {
    if (!isFinite(p))
      throw InvalidInputError("data point is not finite");
    b.extend(p);
  }
  return b;
}

} // namespace pcl_simplex
