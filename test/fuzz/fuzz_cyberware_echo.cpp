/** \file fuzz_cyberware_echo.cpp
 * \brief libFuzzer target for the Cyberware echo header + table parser.
 *
 * Any input must either decode or throw pcl_simplex::io::FormatError; anything else
 * (crash, sanitizer report, other exception, broken invariant -> abort) is a finding.
 */
#include <pcl_simplex/io/cyberware_echo.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace {

void
require(bool condition, const char* what)
{
  if (!condition) {
    std::fprintf(stderr, "fuzz_cyberware_echo: invariant violated: %s\n", what);
    std::abort();
  }
}

void
checkImage(const pcl_simplex::io::EchoRangeImage& image, std::size_t size)
{
  const auto& h = image.header;
  require(h.nlt >= 1 && h.nlg >= 1, "positive grid size");
  require(h.data_offset <= size, "data offset inside input");
  require(h.data_offset + 2 * std::size_t(h.nlt) * std::size_t(h.nlg) + h.trailing_bytes == size,
          "offset + table + trailing bytes == input size");
  require(0 <= h.lt_min && h.lt_min <= h.lt_max && h.lt_max < h.nlt, "latitude window");
  require(0 <= h.lg_min && h.lg_min <= h.lg_max && h.lg_max < h.nlg, "longitude window");
  require(image.rows >= 1 && image.cols >= 1, "non-empty grid");
  require(image.first_lt + image.rows <= h.nlt && image.first_lg + image.cols <= h.nlg,
          "decoded grid inside the table");
  require(image.samples.size() == std::size_t(image.rows) * std::size_t(image.cols),
          "sample count == rows * cols");
  std::size_t valid = 0;
  for (const auto& s : image.samples) {
    if (!s.valid()) {
      require(std::isnan(s.x) && std::isnan(s.y) && std::isnan(s.z), "void is NaN");
      continue;
    }
    ++valid;
    require(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z), "finite sample");
  }
  require(valid == image.valid_count, "valid_count matches the samples");
  const auto origin = pcl_simplex::io::echoSensorOrigin(image);
  require(std::isfinite(origin[0]) && std::isfinite(origin[1]) && std::isfinite(origin[2]),
          "finite sensor origin");
}

} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  for (const bool crop : {false, true}) {
    try {
      pcl_simplex::io::EchoReadOptions options;
      options.crop_to_window = crop;
      checkImage(pcl_simplex::io::parseEcho(data, size, options), size);
    }
    catch (const pcl_simplex::io::FormatError&) {
      // Rejected input: the expected outcome for most mutations.
    }
  }
  return 0;
}
