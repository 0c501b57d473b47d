/**
 * \file organized_query_factory.h
 * \brief pcl::PointCloud -> organized closest-point queries (the PCL side of
 *        organized_closest_point.h).
 *
 * Typical use, choosing the O(1) path when the cloud is a pinhole range image:
 * \code
 * pcl_simplex::io::PinholeFit fit;
 * auto organized = pcl_simplex::io::makePinholeClosestPoint(*cloud, {}, &fit);
 * if (organized) {   // fitted with sub-pixel residuals
 *   organized->setFallback(kdtree_query);   // optional: exact answers for every query
 *   auto result = pcl_simplex::reconstructSurface(organized->validPoints(), *organized, params);
 * }
 * \endcode
 */
#pragma once

#include <pcl_simplex/io/organized_closest_point.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include <memory>

namespace pcl_simplex {
namespace io {

/** \brief Copies an organized cloud into a grid (float -> double, non-finite points = voids).
 * \param[in] cloud organized cloud (height > 1)
 * \param[in] indices optional: only these points are kept, every other cell becomes a void (so
 *            the grid holds the same points as a search restricted to these indices)
 * \throw InvalidInputError if the cloud is not organized or an index is out of range */
OrganizedGrid
organizedGridFromCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                       const pcl::Indices* indices = nullptr);

/** \brief Acceptance thresholds of makePinholeClosestPoint(). */
struct PinholeFactoryOptions
{
  double max_rms_residual = 0.05; ///< largest accepted RMS reprojection residual (px), > 0
  double max_residual = 0.25;     ///< largest accepted residual of any sample (px), (0, 0.5]
  int max_window_radius = ORGANIZED_DEFAULT_WINDOW_RADIUS; ///< window cap of the query
};

/** \brief Fits the pinhole model to an organized cloud (fitPinholeIntrinsics()) and returns the
 * O(1) query when the residuals are within the options, else nullptr (also for an unorganized
 * cloud). The cloud must be in its camera frame (camera at the origin looking along +z), as
 * OpenNI/Kinect frames are.
 * \param[in] cloud the cloud
 * \param[in] options thresholds
 * \param[out] fit optional: the fit (ok = false and a message when rejected)
 * \param[in] indices optional restriction, see organizedGridFromCloud()
 * \throw InvalidInputError for invalid options or indices */
std::unique_ptr<PinholeGridClosestPoint>
makePinholeClosestPoint(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                        const PinholeFactoryOptions& options = {},
                        PinholeFit* fit = nullptr,
                        const pcl::Indices* indices = nullptr);

/** \brief The cylindrical query over the (float) points of the cloud echoToPointCloud() made
 * from \a image, with the projection of the echo header (answers then match a kd-tree built on
 * that cloud bit for bit).
 * \throw InvalidInputError if the cloud is not image.rows x image.cols, the echo is Cartesian,
 *        or a sample does not fit its cell */
std::unique_ptr<CylindricalGridClosestPoint>
makeCylindricalClosestPoint(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                            const EchoRangeImage& image);

} // namespace io
} // namespace pcl_simplex
