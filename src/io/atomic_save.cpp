#include <pcl_simplex/io/atomic_save.h>
#include <pcl_simplex/io/io_errors.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <system_error>

#include <unistd.h>

namespace pcl_simplex {
namespace io {

namespace fs = std::filesystem;

namespace {

std::string
temporaryPath(const fs::path& destination)
{
  static std::atomic<unsigned> counter{0};
  const fs::path folder = destination.has_parent_path() ? destination.parent_path() : fs::path(".");
  const std::string name = "." + destination.filename().string() + ".tmp-" +
                           std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return (folder / name).string();
}

template <typename PointT>
void
saveAtomicImpl(const std::string& path, const pcl::PointCloud<PointT>& cloud, bool binary)
{
  const CloudFileFormat format = cloudFileFormat(path);
  const fs::path destination(path);
  std::error_code ec;
  if (fs::is_directory(destination, ec))
    throw FileError("cannot write '" + path + "': it is a directory");
  const fs::path folder =
      destination.has_parent_path() ? destination.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec))
    throw FileError("cannot write '" + path + "': folder '" + folder.string() +
                    "' does not exist");
  if (cloud.empty())
    throw ParameterError("refusing to write '" + path + "': the cloud is empty");

  const std::string tmp = temporaryPath(destination);
  int result = -1;
  try {
    if (format == CloudFileFormat::PCD) {
      pcl::PCDWriter writer;
      result = binary ? writer.writeBinary(tmp, cloud) : writer.writeASCII(tmp, cloud, 8);
    }
    else {
      pcl::PLYWriter writer;
      // Organized clouds keep their grid (range_grid element); others get PCL's camera element.
      result = writer.write(tmp, cloud, binary, /*use_camera=*/!cloud.isOrganized());
    }
  }
  catch (const std::exception& e) {
    fs::remove(tmp, ec);
    throw FileError("cannot write '" + path + "': " + e.what());
  }
  if (result != 0) {
    fs::remove(tmp, ec);
    throw FileError("cannot write '" + path + "' (PCL writer returned " + std::to_string(result) +
                    ")");
  }
  fs::rename(tmp, destination, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw FileError("cannot rename the temporary file to '" + path + "': " + ec.message());
  }
}

} // namespace

CloudFileFormat
cloudFileFormat(const std::string& path)
{
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  if (ext == ".pcd")
    return CloudFileFormat::PCD;
  if (ext == ".ply")
    return CloudFileFormat::PLY;
  throw ParameterError("output '" + path + "' has extension '" + ext +
                       "' (expected .pcd or .ply)");
}

void
saveCloudAtomic(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud, bool binary)
{
  saveAtomicImpl(path, cloud, binary);
}

void
saveCloudAtomic(const std::string& path,
                const pcl::PointCloud<pcl::PointNormal>& cloud,
                bool binary)
{
  saveAtomicImpl(path, cloud, binary);
}

} // namespace io
} // namespace pcl_simplex
