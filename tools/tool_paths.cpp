#include "tool_paths.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace pcl_simplex {
namespace tools {

namespace fs = std::filesystem;

namespace {

/** Creates and removes a file in folder; false with the reason when that is not possible. */
bool
probeFolder(const fs::path& folder, std::string& reason)
{
  static std::atomic<unsigned> counter{0};
  const fs::path probe =
    folder / (".pcl_simplex_probe-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const int fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0600);
  if (fd < 0) {
    reason = std::strerror(errno);
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

/** True (with error set) when output names the file input. */
bool
replacesInput(const std::string& output, const std::string& input, const std::string& what, std::string& error)
{
  if (input.empty() || !samePath(input, output))
    return false;
  error = "the " + what + " '" + output + "' is the input '" + input +
          "': refusing to replace an input (choose another output name)";
  return true;
}

} // namespace

bool
samePath(const std::string& a, const std::string& b)
{
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec)
      return same;
  }
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return !ec && ca == cb;
}

bool
checkNotAnOutput(const std::string& input, const std::vector<std::string>& outputs, std::string& error)
{
  for (const std::string& output : outputs)
    if (replacesInput(output, input, "output", error))
      return false;
  return true;
}

bool
checkOutputFile(const std::string& output, const std::vector<std::string>& inputs, std::string& error,
                const std::string& what)
{
  for (const std::string& input : inputs)
    if (replacesInput(output, input, what, error))
      return false;
  std::error_code ec;
  const fs::path path(output);
  if (fs::is_directory(path, ec)) {
    error = "the " + what + " '" + output + "' is a folder, expected a file name";
    return false;
  }
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec)) {
    error = "cannot write the " + what + " '" + output + "': folder '" + folder.string() + "' does not exist";
    return false;
  }
  std::string reason;
  if (!probeFolder(folder, reason)) {
    error = "cannot write the " + what + " '" + output + "': cannot create a file in '" + folder.string() +
            "' (" + reason + ")";
    return false;
  }
  return true;
}

bool
prepareOutputFolder(const std::string& folder, std::string& error)
{
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder)) {
    error = "cannot create the output folder '" + folder + "'" + (ec ? " (" + ec.message() + ")" : "");
    return false;
  }
  std::string reason;
  if (!probeFolder(folder, reason)) {
    error = "cannot write in the output folder '" + folder + "' (" + reason + ")";
    return false;
  }
  return true;
}

} // namespace tools
} // namespace pcl_simplex
