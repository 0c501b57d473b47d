#pragma once

#include <pcl_simplex/core/errors.h>
#include <pcl_simplex/flann_closest_point.h>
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
  // Finite points among the user's indices (initCompute() has set indices_, to all points when
  // the user set none).
  pcl::IndicesPtr finite(new pcl::Indices);
  std::vector<pcl_simplex::Vec3> points;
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
  if (points.size() < pcl_simplex::kMinFitPoints) {
    PCL_ERROR("[pcl::%s::reconstruct] Only %zu finite input points; at least %zu are needed.\n", getClassName().c_str(),
              points.size(), pcl_simplex::kMinFitPoints);
    return false;
  }
  try {
    // The core runs the whole algorithm (isolated points, noise, k, stages); the adapter only
    // chooses the index: the user's closest-point query or search method if set (each indexes
    // every finite point), else FLANN's kd-tree (the index pcl::KdTreeFLANN wraps), queried in
    // batches, also for organized clouds.
    pcl_simplex::ReconstructionInputs inputs;
    inputs.initial = initial_.get();
    std::unique_ptr<pcl_simplex::ClosestPointQuery> search_query;
    if (query_) {
      if (query_->size() != points.size())
        PCL_WARN("[pcl::%s::reconstruct] The closest-point query indexes %zu points, the input has %zu finite ones.\n",
                 getClassName().c_str(), query_->size(), points.size());
      inputs.query = query_.get();
    }
    else if (tree_) {
      tree_->setInputCloud(input_, finite);
      search_query = std::make_unique<pcl_simplex::SearchClosestPoint<PointInT>>(tree_, input_, points.size());
      inputs.query = search_query.get();
    }
    else
      inputs.make_query = pcl_simplex::makeFlannClosestPoint;
    if (progress_)
      inputs.progress = [this](const pcl_simplex::ProgressInfo& info) {
        return progress_(info.iteration, info.stage, info.residual);
      };
    result_ = pcl_simplex::reconstructSurface(points, params_, inputs);
    if (result_.removed_outliers > 0)
      PCL_DEBUG("[pcl::%s::reconstruct] %zu isolated points ignored.\n", getClassName().c_str(),
                result_.removed_outliers);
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
  pcl_simplex::toPolygonMesh(result_.mesh, output_polygons_, output);
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::performReconstruction(pcl::PointCloud<PointInT>& points,
                                                           std::vector<pcl::Vertices>& polygons)
{
  pcl::PolygonMesh mesh;
  pcl_simplex::toPolygonMesh(result_.mesh, output_polygons_, mesh);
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
