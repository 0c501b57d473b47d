/**
 * \file cyberware_echo.h
 * \brief PCL-free reader for Cyberware "echo" range files (portable ASCII header).
 *
 * File layout:
 *  - first line `Cyberware Digitizer Data`, then `KEY=value` lines, then the line `DATA=`;
 *    the whole header (including `DATA=\n`) lies within the first 4096 bytes;
 *  - right after `DATA=\n`: NLG x NLT signed 16-bit **big-endian** values, longitude-major
 *    (`value(lt, lg) = table[lg * NLT + lt]`); radius in um = value << RSHIFT; -32768 = void.
 *
 * Coordinates (metres), as VTK computed `fran.g` from `fran_cut`:
 *  - cylindrical: theta = (lg - LGMIN) * LGINCR * 1e-6,
 *    y = (lt - LTMIN) * LTINCR * 1e-6 - (NLT / 2) * LTINCR * 1e-6, x = r sin(theta),
 *    z = -r cos(theta); the cylinder axis is the y axis;
 *  - Cartesian: x = (lg - LGMIN) * LGINCR * 1e-6 - (NLG / 2) * LGINCR * 1e-6 (LGINCR in um),
 *    y as above, z = r (the stored value is the depth). Same origin rule as the cylindrical y;
 *    VTK's Cartesian branch differs from this by a translation only.
 *
 * Not supported (rejected with a FormatError): the old binary-struct header, SPACE=BILATERAL.
 * THETA_RIGHTHAND and INSIDE_OUT are recorded in the header but, as in VTK, not applied.
 * Only -32768 marks a void; other negative values decode to negative radii.
 */
#pragma once

#include <pcl_simplex/io/io_errors.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pcl_simplex {
namespace io {

/** \brief First line of a portable echo file. */
constexpr const char* ECHO_MAGIC = "Cyberware Digitizer Data";
/** \brief The header, including the `DATA=` line, must end within this many bytes. */
constexpr std::size_t ECHO_MAX_HEADER_BYTES = 4096;
/** \brief Stored value that marks a cell without data. */
constexpr std::int16_t ECHO_VOID = -32768;
/** \brief Largest NLT or NLG (the format stores them as 16-bit shorts). */
constexpr int ECHO_MAX_DIMENSION = 32767;
/** \brief Largest RSHIFT accepted (32767 << 16 um is about 2.1 km). */
constexpr int ECHO_MAX_RSHIFT = 16;

/** \brief Coordinate space of the range table (`SPACE=` key). */
enum class EchoSpace
{
  CYLINDRICAL,
  CARTESIAN
};

/** \brief Values of the portable ASCII header. Missing window keys default to the full grid. */
struct EchoHeader
{
  std::string name;                              ///< NAME (optional)
  std::string date;                              ///< DATE (optional)
  EchoSpace space = EchoSpace::CYLINDRICAL;      ///< SPACE (default CYLINDRICAL)
  int nlt = 0;                                   ///< latitudes: rows along the axis
  int nlg = 0;                                   ///< longitudes: columns around the axis
  std::int64_t lt_incr = 0;                      ///< um between latitudes
  std::int64_t lg_incr = 0;                      ///< urad (cylindrical) or um (Cartesian)
  int lt_min = 0;                                ///< data window, inclusive
  int lt_max = 0;                                ///< data window, inclusive
  int lg_min = 0;                                ///< data window, inclusive
  int lg_max = 0;                                ///< data window, inclusive
  int rshift = 0;                                ///< radius in um = value << rshift
  int lgshift = 0;                               ///< LGSHIFT (mandatory, unused)
  std::int64_t rmin = 0;                         ///< RMIN (informative)
  std::int64_t rmax = 0;                         ///< RMAX (informative)
  double scale = 100.0;                          ///< SCALE (informative)
  double rprop = 100.0;                          ///< RPROP (informative)
  bool filled = false;                           ///< FILLED present
  bool smoothed = false;                         ///< SMOOTHED present
  bool inside_out = false;                       ///< INSIDE_OUT present (not applied)
  bool theta_righthand = false;                  ///< THETA_RIGHTHAND present (not applied)
  bool has_color = false;                        ///< COLOR present (separate colour file)
  std::vector<std::pair<std::string, std::string>> entries; ///< all KEY=value lines, in order
  std::size_t data_offset = 0;                   ///< byte offset of the table
  std::size_t trailing_bytes = 0;                ///< bytes after the table (ignored)
};

/** \brief Decoding options. */
struct EchoReadOptions
{
  /** \brief Keep only LTMIN..LTMAX x LGMIN..LGMAX instead of the whole NLT x NLG grid. */
  bool crop_to_window = false;
};

/** \brief One decoded cell; all values are NaN for a void. */
struct EchoSample
{
  double radius = std::numeric_limits<double>::quiet_NaN(); ///< metres (depth if Cartesian)
  double x = std::numeric_limits<double>::quiet_NaN();      ///< metres
  double y = std::numeric_limits<double>::quiet_NaN();      ///< metres
  double z = std::numeric_limits<double>::quiet_NaN();      ///< metres

  /** \brief True unless the cell is a void. */
  bool
  valid() const
  {
    return radius == radius;
  }
};

/** \brief Decoded grid: row = latitude, column = longitude, row-major. */
struct EchoRangeImage
{
  EchoHeader header;
  int first_lt = 0;                ///< latitude of row 0
  int first_lg = 0;                ///< longitude of column 0
  int rows = 0;                    ///< number of latitudes kept
  int cols = 0;                    ///< number of longitudes kept
  std::vector<EchoSample> samples; ///< samples[row * cols + col]
  std::size_t valid_count = 0;     ///< cells that are not voids

  /** \brief Cell at (row, col); no bounds check. */
  const EchoSample&
  at(int row, int col) const
  {
    return samples[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
                   static_cast<std::size_t>(col)];
  }
};

/** \brief Parses the portable ASCII header and checks the table fits in \a size bytes.
 * \param[in] data file contents
 * \param[in] size number of bytes in \a data
 * \throw FormatError naming the problem (bad magic, missing key, bad value, truncation)
 */
EchoHeader
parseEchoHeader(const std::uint8_t* data, std::size_t size);

/** \brief Decodes a whole echo file held in memory (header + table).
 * \throw FormatError as parseEchoHeader()
 */
EchoRangeImage
parseEcho(const std::uint8_t* data, std::size_t size, const EchoReadOptions& options = {});

/** \brief Reads and decodes an echo file.
 * \throw FileError if it cannot be read, FormatError (message prefixed with the path)
 */
EchoRangeImage
readEchoFile(const std::string& path, const EchoReadOptions& options = {});

/** \brief Converts a stored value at (lt, lg) to metres and coordinates (no void check). */
EchoSample
echoSampleAt(const EchoHeader& header, int lt, int lg, std::int16_t value);

/** \brief A point on the scanner axis at mid-height of the decoded rows (cylindrical), or
 * the centre of the decoded window in the z = 0 plane (Cartesian). */
std::array<double, 3>
echoSensorOrigin(const EchoRangeImage& image);

} // namespace io
} // namespace pcl_simplex
