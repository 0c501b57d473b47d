#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/flann_closest_point.h>

#include <flann/flann.hpp>

#include <algorithm>
#include <cmath>
#include <string>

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

void
FlannClosestPoint::setNeighbors(int k)
{
  if (k < 1 || k > 64)
    throw InvalidInputError("FlannClosestPoint: neighbours = " + std::to_string(k) + ", expected 1 to 64");
  k_ = std::min<int>(k, static_cast<int>(size()));
}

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
  const std::size_t k = static_cast<std::size_t>(k_);
  impl_->indices.assign(n * k, -1);
  impl_->distances.assign(n * k, 0.0f);
  flann::Matrix<float> qm(q.data(), n, 3);
  flann::Matrix<int> im(impl_->indices.data(), n, k);
  flann::Matrix<float> dm(impl_->distances.data(), n, k);
  flann::SearchParams params(-1, 0.0f, false);
#ifdef _OPENMP
  params.cores = omp_get_max_threads();
#endif
  impl_->index->knnSearch(qm, im, dm, k, params);
  const double r2 = max_distance * max_distance;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 sum{0, 0, 0};
    int count = 0;
    for (std::size_t j = 0; j < k; ++j) {
      const int idx = impl_->indices[i * k + j];
      if (idx < 0 || static_cast<double>(impl_->distances[i * k + j]) > r2)
        continue;
      sum += Vec3{points_[3 * idx], points_[3 * idx + 1], points_[3 * idx + 2]};
      ++count;
    }
    const bool ok = count > 0 && isFinite(queries[i]);
    found[i] = ok ? 1 : 0;
    if (ok)
      points[i] = sum / static_cast<double>(count);
  }
}

} // namespace pcl_simplex
