#include <pcl_simplex/io/cyberware_echo_cloud.h>

#include <limits>

namespace pcl_simplex {
namespace io {

void
echoToPointCloud(const EchoRangeImage& image, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.clear();
  cloud.resize(static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.cols));
  cloud.width = static_cast<std::uint32_t>(image.cols);
  cloud.height = static_cast<std::uint32_t>(image.rows);
  cloud.is_dense = false;
  for (std::size_t i = 0; i < image.samples.size(); ++i) {
    const EchoSample& s = image.samples[i];
    pcl::PointXYZ& p = cloud[i];
    if (s.valid()) {
      p.x = static_cast<float>(s.x);
      p.y = static_cast<float>(s.y);
      p.z = static_cast<float>(s.z);
    }
    else
      p.x = p.y = p.z = nan;
  }
  const std::array<double, 3> origin = echoSensorOrigin(image);
  cloud.sensor_origin_ = Eigen::Vector4f(static_cast<float>(origin[0]),
                                         static_cast<float>(origin[1]),
                                         static_cast<float>(origin[2]),
                                         0.0f);
  cloud.sensor_orientation_ = Eigen::Quaternionf::Identity();
}

void
loadCyberwareEchoFile(const std::string& path,
                      pcl::PointCloud<pcl::PointXYZ>& cloud,
                      const EchoReadOptions& options)
{
  echoToPointCloud(readEchoFile(path, options), cloud);
}

} // namespace io
} // namespace pcl_simplex
