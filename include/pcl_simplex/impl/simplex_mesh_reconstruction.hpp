#pragma once

#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/core/noise.h>
#include <pcl_simplex/core/outliers.h>
#include <pcl_simplex/flann_closest_point.h>
#include <pcl_simplex/intersection_finder.h>
#include <pcl_simplex/mesh_conversion.h>
#include <pcl_simplex/search_closest_point.h>
#include <pcl_simplex/simplex_mesh_reconstruction.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/search/kdtree.h>

#include <cmath>

namespace pcl {

template <typename PointInT>
bool
SimplexMeshReconstruction<PointInT>::setInitialMesh(const pcl::PolygonMesh& mesh)
{
  try {
    initial_ = std::make_shared<pcl_simplex::SimplexMesh>(pcl_simplex::simplexMeshFromPolygonMesh(mesh));
    return true;
  } catch (const std::exception& e) {
    PCL_ERROR("[pcl::%s::setInitialMesh] %s\n", getClassName().c_str(), e.what());
    initial_.reset();
    return false;
  }
}

template <typename PointInT>
bool
SimplexMeshReconstruction<PointInT>::fit()
{
  if (input_->empty()) {
    PCL_ERROR("[pcl::%s::reconstruct] The input cloud is empty.\n", getClassName().c_str());
    return false;
  }
  try {
    params_.validate();
  } catch (const std::exception& e) {
    PCL_ERROR("[pcl::%s::reconstruct] Invalid parameter: %s\n", getClassName().c_str(), e.what());
    return false;
  }
  // Finite points among the user's indices (all points when none were set).
  pcl::IndicesPtr finite(new pcl::Indices);
  std::vector<pcl_simplex::Vec3> points;
  // initCompute() has set indices_ (to all points when the user set none).
  const std::size_t n = indices_->size();
  finite->reserve(n);
  points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const pcl::index_t i = (*indices_)[k];
    if (i < 0 || static_cast<std::size_t>(i) >= input_->size())
      continue;
    const PointInT& p = (*input_)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      continue;
    finite->push_back(i);
    points.push_back({p.x, p.y, p.z});
  }
  if (points.size() < 4) {
    PCL_ERROR("[pcl::%s::reconstruct] Only %zu finite input points; at least 4 are needed.\n", getClassName().c_str(),
              points.size());
    return false;
  }
  try {
    // Isolated points (a user's closest-point query indexes all finite points: keep them all then,
    // so that both agree).
    removed_outliers_ = 0;
    used_neighbors_ = 0;
    noise_ratio_ = 0.0;
    if (outlier_factor_ != 0.0) {
      pcl_simplex::checkIsolatedPointParameters(kOutlierNeighbors, outlier_factor_);
      if (!query_) {
        const std::vector<std::uint8_t> isolated =
          pcl_simplex::findIsolatedPoints(points, kOutlierNeighbors, outlier_factor_);
        std::size_t kept = 0;
        for (std::size_t k = 0; k < points.size(); ++k)
          if (!isolated[k]) {
            points[kept] = points[k];
            (*finite)[kept] = (*finite)[k];
            ++kept;
          }
        removed_outliers_ = points.size() - kept;
        points.resize(kept);
        finite->resize(kept);
        if (removed_outliers_ > 0)
          PCL_DEBUG("[pcl::%s::reconstruct] %zu isolated points ignored.\n", getClassName().c_str(), removed_outliers_);
      }
    }
    if (points.size() < 4)
      throw pcl_simplex::InvalidInputError("only " + std::to_string(points.size()) +
                                           " finite input points are left, at least 4 are needed");
    // The user's search method if set (queried point by point); otherwise FLANN's kd-tree (the
    // index pcl::KdTreeFLANN wraps), queried in batches, also for organized clouds.
    std::unique_ptr<pcl_simplex::ClosestPointQuery> query;
    if (query_) {
      if (query_->size() != points.size())
        PCL_WARN("[pcl::%s::reconstruct] The closest-point query indexes %zu points, the input has %zu finite ones.\n",
                 getClassName().c_str(), query_->size(), points.size());
    }
    else if (tree_) {
      tree_->setInputCloud(input_, finite);
      query = std::make_unique<pcl_simplex::SearchClosestPoint<PointInT>>(tree_, input_, points.size());
    }
    else {
      if (neighbors_ < 0 || neighbors_ > 64)
        throw pcl_simplex::InvalidInputError("neighbours = " + std::to_string(neighbors_) +
                                             ", expected 0 (from the noise ratio) to 64");
      int k = neighbors_;
      if (k == 0) {
        noise_ratio_ = pcl_simplex::estimateNoiseRatio(points);
        k = pcl_simplex::neighborsForNoise(noise_ratio_);
      }
      auto flann = std::make_unique<pcl_simplex::FlannClosestPoint>(points);
      flann->setNeighbors(k);
      used_neighbors_ = k;
      query = std::move(flann);
    }
    const pcl_simplex::ClosestPointQuery& active = query_ ? *query_ : *query;
    pcl_simplex::ProgressCallback cb;
    if (progress_)
      cb = [this](const pcl_simplex::ProgressInfo& info) { return progress_(info.iteration, info.stage, info.residual); };
    const std::unique_ptr<pcl_simplex::IntersectionFinder> finder = pcl_simplex::makeIntersectionFinder(params_.threads);
    result_ = pcl_simplex::reconstructSurface(points, active, params_, initial_.get(), cb, finder.get());
  } catch (const std::exception& e) {
    PCL_ERROR("[pcl::%s::reconstruct] %s\n", getClassName().c_str(), e.what());
    result_ = {};
    return false;
  }
  return true;
}

template <typename PointInT>
bool
SimplexMeshReconstruction<PointInT>::guardedFit()
{
  // PCL 1.13's base reconstruct() dereferences input_ before any check; guard it here.
  if (!input_) {
    PCL_ERROR("[pcl::%s::reconstruct] No input cloud given (setInputCloud).\n", getClassName().c_str());
    return false;
  }
  if (!this->initCompute()) {
    PCL_ERROR("[pcl::%s::reconstruct] Invalid input cloud or indices.\n", getClassName().c_str());
    return false;
  }
  const bool ok = fit();
  this->deinitCompute();
  return ok;
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::reconstruct(pcl::PolygonMesh& output)
{
  output.polygons.clear();
  output.cloud = pcl::PCLPointCloud2();
  if (input_)
    output.header = input_->header;
  if (guardedFit())
    performReconstruction(output);
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::reconstruct(pcl::PointCloud<PointInT>& points, std::vector<pcl::Vertices>& polygons)
{
  points.clear();
  polygons.clear();
  if (input_)
    points.header = input_->header;
  if (guardedFit())
    performReconstruction(points, polygons);
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::performReconstruction(pcl::PolygonMesh& output)
{
  pcl_simplex::toPolygonMesh(result_.mesh, output_polygons_, output, omittedFaces());
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::performReconstruction(pcl::PointCloud<PointInT>& points,
                                                           std::vector<pcl::Vertices>& polygons)
{
  pcl::PolygonMesh mesh;
  pcl_simplex::toPolygonMesh(result_.mesh, output_polygons_, mesh, omittedFaces());
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(mesh.cloud, xyz);
  points.resize(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    points[i] = PointInT();
    points[i].x = xyz[i].x;
    points[i].y = xyz[i].y;
    points[i].z = xyz[i].z;
  }
  points.width = static_cast<std::uint32_t>(xyz.size());
  points.height = 1;
  points.is_dense = true;
  polygons = std::move(mesh.polygons);
}

} // namespace pcl
