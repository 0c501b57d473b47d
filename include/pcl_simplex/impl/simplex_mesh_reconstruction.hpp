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
#include <type_traits>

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
  finite_.reset(new pcl::Indices);
  parts_result_ = {};
  pcl::Indices& finite = *finite_;
  std::vector<pcl_simplex::Vec3> points;
  const std::size_t n = indices_->size();
  finite.reserve(n);
  points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const pcl::index_t i = (*indices_)[k];
    if (i < 0 || static_cast<std::size_t>(i) >= input_->size())
      continue;
    const PointInT& p = (*input_)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      continue;
    finite.push_back(i);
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
    if (progress_info_)
      inputs.progress = progress_info_;
    else if (progress_)
      inputs.progress = [this](const pcl_simplex::ProgressInfo& info) {
        return info.stage == 0 || progress_(info.iteration, info.stage, info.residual); // iterations only
      };
    if (!parts_.empty())
      return fitParts(points, inputs);
    inputs.initial = initial_.get();
    inputs.viewpoint = {input_->sensor_origin_[0], input_->sensor_origin_[1], input_->sensor_origin_[2]};
    inputs.pinhole_view = pinhole_view_;
    std::unique_ptr<pcl_simplex::ClosestPointQuery> search_query;
    if (query_) {
      if (query_->size() != points.size())
        PCL_WARN("[pcl::%s::reconstruct] The closest-point query indexes %zu points, the input has %zu finite ones.\n",
                 getClassName().c_str(), query_->size(), points.size());
      inputs.query = query_.get();
    }
    else if (tree_) {
      tree_->setInputCloud(input_, finite_);
      search_query = std::make_unique<pcl_simplex::SearchClosestPoint<PointInT>>(tree_, input_, points.size());
      inputs.query = search_query.get();
    }
    else
      inputs.make_query = pcl_simplex::makeFlannClosestPoint;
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
SimplexMeshReconstruction<PointInT>::fitParts(const std::vector<pcl_simplex::Vec3>& points,
                                              pcl_simplex::ReconstructionInputs inputs)
{
  // Input index -> index among the finite points the fit is given.
  const pcl::Indices& finite = *finite_;
  std::vector<std::uint32_t> slot(input_->size(), pcl_simplex::kInvalidIndex);
  for (std::size_t k = 0; k < finite.size(); ++k)
    slot[static_cast<std::size_t>(finite[k])] = static_cast<std::uint32_t>(k);
  std::vector<pcl_simplex::Part> parts(parts_.size());
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    parts[i].name = std::to_string(i + 1);
    for (const pcl::index_t j : parts_[i]) {
      if (j < 0 || static_cast<std::size_t>(j) >= input_->size()) {
        PCL_ERROR("[pcl::%s::reconstruct] Part %zu has the index %lld, outside the %zu input points.\n",
                  getClassName().c_str(), i + 1, static_cast<long long>(j), input_->size());
        result_ = {};
        return false;
      }
      if (slot[static_cast<std::size_t>(j)] != pcl_simplex::kInvalidIndex)
        parts[i].indices.push_back(slot[static_cast<std::size_t>(j)]);
    }
  }
  if (initial_ || query_ || tree_)
    PCL_WARN("[pcl::%s::reconstruct] A model from parts starts from spheres and indexes each part with FLANN: "
             "the initial mesh, search method or closest-point query set is not used.\n", getClassName().c_str());
  inputs.make_query = pcl_simplex::makeFlannClosestPoint;
  pcl_simplex::PartsParams pp;
  pp.part = params_;
  pp.whole = params_;
  parts_result_ = pcl_simplex::reconstructFromParts(points, parts, pp, inputs);
  result_ = std::move(parts_result_.whole);
  parts_result_.whole = {};
  return true;
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::reconstruct(pcl::PolygonMesh& output)
{
  output = pcl::PolygonMesh();
  // PCL 1.13's SurfaceReconstruction::reconstruct() reads input_->header before any check.
  if (!input_) {
    PCL_ERROR("[pcl::%s::reconstruct] No input cloud given (setInputCloud).\n", getClassName().c_str());
    return;
  }
  SurfaceReconstruction<PointInT>::reconstruct(output);
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::reconstruct(pcl::PointCloud<PointInT>& points, std::vector<pcl::Vertices>& polygons)
{
  points.clear();
  polygons.clear();
  if (!input_) {
    PCL_ERROR("[pcl::%s::reconstruct] No input cloud given (setInputCloud).\n", getClassName().c_str());
    return;
  }
  SurfaceReconstruction<PointInT>::reconstruct(points, polygons);
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::performReconstruction(pcl::PolygonMesh& output)
{
  // The base has copied the input cloud into output.cloud; the output is the mesh's or nothing.
  output.cloud = pcl::PCLPointCloud2();
  output.polygons.clear();
  if (!fit())
    return;
  pcl::PolygonMesh mesh;
  pcl_simplex::toPolygonMesh(result_.mesh, output_polygons_, mesh, {}, result_.facePoints());
  pcl::PointCloud<PointInT> vertices;
  outputVertices(mesh, vertices);
  pcl::toPCLPointCloud2(vertices, output.cloud);
  output.polygons = std::move(mesh.polygons);
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::performReconstruction(pcl::PointCloud<PointInT>& points,
                                                           std::vector<pcl::Vertices>& polygons)
{
  points.clear();
  polygons.clear();
  if (!fit())
    return;
  pcl::PolygonMesh mesh;
  pcl_simplex::toPolygonMesh(result_.mesh, output_polygons_, mesh, {}, result_.facePoints());
  outputVertices(mesh, points);
  polygons = std::move(mesh.polygons);
}

template <typename PointInT>
void
SimplexMeshReconstruction<PointInT>::outputVertices(const pcl::PolygonMesh& mesh,
                                                    pcl::PointCloud<PointInT>& vertices) const
{
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(mesh.cloud, xyz);
  const std::size_t n = xyz.size();
  vertices.resize(n);
  if constexpr (std::is_same<PointInT, pcl::PointXYZ>::value) {
    for (std::size_t i = 0; i < n; ++i)
      vertices[i] = xyz[i];
  }
  else {
    // Every field but the position from the nearest finite input point.
    pcl::search::KdTree<PointInT> nearest(false);
    nearest.setInputCloud(input_, finite_);
    pcl::Indices index(1);
    std::vector<float> sq(1);
    for (std::size_t i = 0; i < n; ++i) {
      PointInT q;
      q.x = xyz[i].x;
      q.y = xyz[i].y;
      q.z = xyz[i].z;
      vertices[i] = nearest.nearestKSearch(q, 1, index, sq) == 1 ? (*input_)[index[0]] : PointInT();
      vertices[i].x = q.x;
      vertices[i].y = q.y;
      vertices[i].z = q.z;
    }
    if constexpr (pcl::traits::has_normal_v<PointInT>) {
      // Area-weighted normals of the (consistently outward-oriented) faces, by Newell's formula
      // so that simplex polygons count as well as triangles.
      std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
      for (const pcl::Vertices& poly : mesh.polygons) {
        Eigen::Vector3d area = Eigen::Vector3d::Zero();
        const std::size_t m = poly.vertices.size();
        for (std::size_t k = 0; k < m; ++k) {
          const Eigen::Vector3d a = xyz[poly.vertices[k]].getVector3fMap().template cast<double>();
          const Eigen::Vector3d b = xyz[poly.vertices[(k + 1) % m]].getVector3fMap().template cast<double>();
          area += a.cross(b);
        }
        for (const pcl::index_t v : poly.vertices)
          normal[v] += area;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const double len = normal[i].norm();
        const Eigen::Vector3d u = len > 0.0 ? Eigen::Vector3d(normal[i] / len) : Eigen::Vector3d::Zero();
        vertices[i].normal_x = static_cast<float>(u.x());
        vertices[i].normal_y = static_cast<float>(u.y());
        vertices[i].normal_z = static_cast<float>(u.z());
      }
    }
  }
  vertices.width = static_cast<std::uint32_t>(n);
  vertices.height = 1;
  vertices.is_dense = true;
}

} // namespace pcl
