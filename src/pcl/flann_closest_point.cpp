#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/flann_closest_point.h>

#include <flann/flann.hpp>

#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl_simplex {

struct FlannClosestPoint::Impl
{
  using Index = flann::Index<flann::L2_Simple<float>>;
  std::unique_ptr<Index> index;
  mutable std::vector<float> queries;
  mutable std::vector<int> indices;
  mutable std::vector<float> distances;
};

FlannClosestPoint::FlannClosestPoint(const std::vector<Vec3>& points) : impl_(std::make_unique<Impl>())
{
  if (points.empty())
    throw InvalidInputError("FlannClosestPoint: no data points");
  points_.reserve(3 * points.size());
  for (const Vec3& p : points) {
    if (!isFinite(p))
      throw InvalidInputError("FlannClosestPoint: non-finite data point");
    points_.push_back(static_cast<float>(p.x));
    points_.push_back(static_cast<float>(p.y));
    points_.push_back(static_cast<float>(p.z));
  }
  flann::Matrix<float> data(points_.data(), points.size(), 3);
  impl_->index = std::make_unique<Impl::Index>(data, flann::KDTreeSingleIndexParams(15)); // PCL's leaf size
  impl_->index->buildIndex();
}

FlannClosestPoint::~FlannClosestPoint() = default;

bool
FlannClosestPoint::closest(const Vec3& query, double max_distance, Vec3& point) const
{
  float q[3] = {static_cast<float>(query.x), static_cast<float>(query.y), static_cast<float>(query.z)};
  if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
    return false;
  int index = -1;
  float dist = 0.0f;
  flann::Matrix<float> qm(q, 1, 3);
  flann::Matrix<int> im(&index, 1, 1);
  flann::Matrix<float> dm(&dist, 1, 1);
  flann::SearchParams params(-1, 0.0f, false);
  impl_->index->knnSearch(qm, im, dm, 1, params);
  if (index < 0 || static_cast<double>(dist) > max_distance * max_distance)
    return false;
  point = {points_[3 * index], points_[3 * index + 1], points_[3 * index + 2]};
  return true;
}

void
FlannClosestPoint::closestBatch(const Vec3* queries, std::size_t n, double max_distance, Vec3* points,
                                std::uint8_t* found) const
{
  if (n == 0)
    return;
  auto& q = impl_->queries;
  q.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    q[3 * i] = static_cast<float>(queries[i].x);
    q[3 * i + 1] = static_cast<float>(queries[i].y);
    q[3 * i + 2] = static_cast<float>(queries[i].z);
    if (!std::isfinite(q[3 * i]) || !std::isfinite(q[3 * i + 1]) || !std::isfinite(q[3 * i + 2]))
      q[3 * i] = q[3 * i + 1] = q[3 * i + 2] = 0.0f; // answered, then rejected below
  }
  impl_->indices.assign(n, -1);
  impl_->distances.assign(n, 0.0f);
  flann::Matrix<float> qm(q.data(), n, 3);
  flann::Matrix<int> im(impl_->indices.data(), n, 1);
  flann::Matrix<float> dm(impl_->distances.data(), n, 1);
  flann::SearchParams params(-1, 0.0f, false);
#ifdef _OPENMP
  params.cores = omp_get_max_threads();
#endif
  impl_->index->knnSearch(qm, im, dm, 1, params);
  const double r2 = max_distance * max_distance;
  for (std::size_t i = 0; i < n; ++i) {
    const int k = impl_->indices[i];
    const bool ok = k >= 0 && isFinite(queries[i]) && static_cast<double>(impl_->distances[i]) <= r2;
    found[i] = ok ? 1 : 0;
    if (ok)
      points[i] = {points_[3 * k], points_[3 * k + 1], points_[3 * k + 2]};
  }
}

} // namespace pcl_simplex
