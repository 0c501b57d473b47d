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
  return nearest(query, 1, max_distance, &point) == 1;
}

std::size_t
FlannClosestPoint::nearest(const Vec3& query, std::size_t k, double max_distance, Vec3* points) const
{
  std::uint32_t count = 0;
  nearestBatch(&query, 1, k, max_distance, points, &count, 1);
  return count;
}

void
FlannClosestPoint::nearestBatch(const Vec3* queries, std::size_t n, std::size_t k, double max_distance, Vec3* points,
                                std::uint32_t* counts, int threads) const
{
  if (n == 0 || k == 0) {
    std::fill(counts, counts + n, 0u);
    return;
  }
  if (k > maxNeighbors())
    throw InvalidInputError("FlannClosestPoint: k = " + std::to_string(k) + ", expected at most 64");
  const std::size_t kk = std::min(k, size());
  // Buffers of the calling thread, reused between calls (grow only): several threads may query at once.
  thread_local std::vector<float> q, distances;
  thread_local std::vector<int> indices;
  if (q.size() < 3 * n)
    q.resize(3 * n);
  if (indices.size() < n * kk) {
    indices.resize(n * kk);
    distances.resize(n * kk);
  }
  for (std::size_t i = 0; i < n; ++i) {
    q[3 * i] = static_cast<float>(queries[i].x);
    q[3 * i + 1] = static_cast<float>(queries[i].y);
    q[3 * i + 2] = static_cast<float>(queries[i].z);
    if (!std::isfinite(q[3 * i]) || !std::isfinite(q[3 * i + 1]) || !std::isfinite(q[3 * i + 2]))
      q[3 * i] = q[3 * i + 1] = q[3 * i + 2] = 0.0f; // answered, then rejected below
  }
  flann::Matrix<float> qm(q.data(), n, 3);
  flann::Matrix<int> im(indices.data(), n, kk);
  flann::Matrix<float> dm(distances.data(), n, kk);
  flann::SearchParams params(-1, 0.0f, true); // sorted: nearest first
#ifdef _OPENMP
  params.cores = threads > 0 ? threads : omp_get_max_threads();
#else
  params.cores = 1;
  (void)threads;
#endif
  impl_->index->knnSearch(qm, im, dm, kk, params);
  const double r2 = max_distance * max_distance;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    if (isFinite(queries[i]))
      for (std::size_t j = 0; j < kk; ++j) {
        const int idx = indices[i * kk + j];
        if (idx < 0 || static_cast<double>(distances[i * kk + j]) > r2)
          continue;
        points[i * k + c++] = Vec3{points_[3 * idx], points_[3 * idx + 1], points_[3 * idx + 2]};
      }
    counts[i] = c;
  }
}

std::unique_ptr<ClosestPointQuery>
makeFlannClosestPoint(const std::vector<Vec3>& points)
{
  return std::make_unique<FlannClosestPoint>(points);
}

} // namespace pcl_simplex
