#include <pcl_simplex/io/cyberware_echo.h>
#include "number_parsing.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

namespace pcl_simplex {
namespace io {

using detail::parseReal;
using detail::parseInteger;

namespace {

const char* const REQUIRED_KEYS = "NLT, NLG, LTINCR, LGINCR, RSHIFT, LGSHIFT";

[[noreturn]] void
fail(const std::string& message)
{
  throw FormatError("Cyberware echo: " + message);
}

/** Printable excerpt of raw bytes for messages (non-printables as \xNN, at most 40 chars). */
std::string
excerpt(const char* begin, std::size_t length)
{
  static const char* const HEX = "0123456789abcdef";
  std::string out;
  const std::size_t shown = length < 40 ? length : 40;
  for (std::size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(begin[i]);
    if (c >= 0x20 && c < 0x7f)
      out += static_cast<char>(c);
    else {
      out += "\\x";
      out += HEX[c >> 4];
      out += HEX[c & 0xf];
    }
  }
  if (shown < length)
    out += "...";
  return out;
}

std::string
trim(const std::string& s)
{
  const char* ws = " \t\r\v\f";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos)
    return {};
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

class KeyTable
{
public:
  explicit KeyTable(const std::vector<std::pair<std::string, std::string>>& entries)
  : entries_(entries)
  {}

  /** First occurrence wins, as in Cyberware's getvalue(). */
  const std::string*
  find(const char* key) const
  {
    for (const auto& kv : entries_)
      if (kv.first == key)
        return &kv.second;
    return nullptr;
  }

  std::int64_t
  requiredInteger(const char* key, std::int64_t lo, std::int64_t hi) const
  {
    const std::string* v = find(key);
    if (!v)
      fail(std::string("missing required header key '") + key + "' (required: " +
           REQUIRED_KEYS + ")");
    return checkedInteger(key, *v, lo, hi);
  }

  std::int64_t
  optionalInteger(const char* key, std::int64_t fallback, std::int64_t lo, std::int64_t hi,
                  const std::string& range_text) const
  {
    const std::string* v = find(key);
    if (!v)
      return fallback;
    return checkedInteger(key, *v, lo, hi, range_text);
  }

  static std::int64_t
  checkedInteger(const char* key, const std::string& text, std::int64_t lo, std::int64_t hi,
                 const std::string& range_text = {})
  {
    std::int64_t value = 0;
    if (!parseInteger(text, value))
      fail(std::string(key) + "='" + excerpt(text.data(), text.size()) +
           "' is not an integer");
    if (value < lo || value > hi) {
      std::ostringstream s;
      s << key << "=" << value << " out of range (expected ";
      if (range_text.empty())
        s << lo << ".." << hi;
      else
        s << range_text;
      s << ")";
      fail(s.str());
    }
    return value;
  }

private:
  const std::vector<std::pair<std::string, std::string>>& entries_;
};

bool
validKeyName(const std::string& key)
{
  if (key.empty())
    return false;
  for (const char c : key) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                    (c >= '0' && c <= '9') || c == '_';
    if (!ok)
      return false;
  }
  return true;
}

inline std::int16_t
bigEndianInt16(const std::uint8_t* p)
{
  const int u = (static_cast<int>(p[0]) << 8) | static_cast<int>(p[1]);
  return static_cast<std::int16_t>(u >= 0x8000 ? u - 0x10000 : u);
}

/** Reads the 6-key and optional values of a collected header. */
void
interpretKeys(EchoHeader& h)
{
  const KeyTable keys(h.entries);
  const std::int64_t i32 = std::numeric_limits<std::int32_t>::max();

  h.nlt = static_cast<int>(keys.requiredInteger("NLT", 1, ECHO_MAX_DIMENSION));
  h.nlg = static_cast<int>(keys.requiredInteger("NLG", 1, ECHO_MAX_DIMENSION));
  h.lt_incr = keys.requiredInteger("LTINCR", 1, i32);
  h.lg_incr = keys.requiredInteger("LGINCR", 1, i32);
  h.rshift = static_cast<int>(keys.requiredInteger("RSHIFT", 0, ECHO_MAX_RSHIFT));
  h.lgshift = static_cast<int>(keys.requiredInteger("LGSHIFT", -32768, 32767));

  const std::string lt_range = "0..NLT-1=" + std::to_string(h.nlt - 1);
  const std::string lg_range = "0..NLG-1=" + std::to_string(h.nlg - 1);
  h.lt_min = static_cast<int>(keys.optionalInteger("LTMIN", 0, 0, h.nlt - 1, lt_range));
  h.lt_max = static_cast<int>(keys.optionalInteger("LTMAX", h.nlt - 1, 0, h.nlt - 1, lt_range));
  h.lg_min = static_cast<int>(keys.optionalInteger("LGMIN", 0, 0, h.nlg - 1, lg_range));
  h.lg_max = static_cast<int>(keys.optionalInteger("LGMAX", h.nlg - 1, 0, h.nlg - 1, lg_range));
  if (h.lt_min > h.lt_max)
    fail("empty data window: LTMIN=" + std::to_string(h.lt_min) + " > LTMAX=" +
         std::to_string(h.lt_max) + " (expected LTMIN <= LTMAX)");
  if (h.lg_min > h.lg_max)
    fail("empty data window: LGMIN=" + std::to_string(h.lg_min) + " > LGMAX=" +
         std::to_string(h.lg_max) + " (expected LGMIN <= LGMAX)");

  if (const std::string* v = keys.find("SPACE")) {
    if (*v == "CYLINDRICAL")
      h.space = EchoSpace::CYLINDRICAL;
    else if (*v == "CARTESIAN")
      h.space = EchoSpace::CARTESIAN;
    else if (*v == "BILATERAL")
      fail("SPACE=BILATERAL is not supported (expected CYLINDRICAL or CARTESIAN)");
    else
      fail("SPACE='" + excerpt(v->data(), v->size()) +
           "' is unknown (expected CYLINDRICAL or CARTESIAN)");
  }

  // Informative keys: kept if they parse, never fatal.
  if (const std::string* v = keys.find("NAME"))
    h.name = *v;
  if (const std::string* v = keys.find("DATE"))
    h.date = *v;
  std::int64_t iv = 0;
  double dv = 0.0;
  if (const std::string* v = keys.find("RMIN"); v && parseInteger(*v, iv))
    h.rmin = iv;
  if (const std::string* v = keys.find("RMAX"); v && parseInteger(*v, iv))
    h.rmax = iv;
  if (const std::string* v = keys.find("SCALE"); v && parseReal(*v, dv))
    h.scale = dv;
  if (const std::string* v = keys.find("RPROP"); v && parseReal(*v, dv))
    h.rprop = dv;
  h.filled = keys.find("FILLED") != nullptr;
  h.smoothed = keys.find("SMOOTHED") != nullptr;
  h.inside_out = keys.find("INSIDE_OUT") != nullptr;
  h.theta_righthand = keys.find("THETA_RIGHTHAND") != nullptr;
  h.has_color = keys.find("COLOR") != nullptr;
}

} // namespace

EchoHeader
parseEchoHeader(const std::uint8_t* data, std::size_t size)
{
  if (data == nullptr && size != 0)
    fail("null buffer");
  const char* bytes = reinterpret_cast<const char*>(data);
  const std::size_t magic_length = std::strlen(ECHO_MAGIC);
  const std::size_t limit = size < ECHO_MAX_HEADER_BYTES ? size : ECHO_MAX_HEADER_BYTES;

  // --- magic line -------------------------------------------------------------------------
  const void* first_nl = limit ? std::memchr(bytes, '\n', limit) : nullptr;
  const std::size_t first_line_length =
      first_nl ? static_cast<std::size_t>(static_cast<const char*>(first_nl) - bytes) : limit;
  std::size_t magic_line_length = first_line_length;
  if (magic_line_length > 0 && bytes[magic_line_length - 1] == '\r')
    --magic_line_length;
  const bool magic_ok = first_nl && magic_line_length == magic_length &&
                        std::memcmp(bytes, ECHO_MAGIC, magic_length) == 0;
  if (!magic_ok) {
    if (size >= 8) {
      const std::uint32_t offset = (std::uint32_t(data[4]) << 24) |
                                   (std::uint32_t(data[5]) << 16) |
                                   (std::uint32_t(data[6]) << 8) | std::uint32_t(data[7]);
      if (offset == 122 || offset == 114 || offset == 128)
        fail("old binary-struct header (data offset " + std::to_string(offset) +
             ") is not supported (expected the portable header starting with '" +
             ECHO_MAGIC + "')");
    }
    if (size == 0)
      fail(std::string("empty input (expected a first line '") + ECHO_MAGIC + "')");
    const bool starts_with_magic =
        magic_line_length >= magic_length && std::memcmp(bytes, ECHO_MAGIC, magic_length) == 0;
    // The right first line, but the input ends there: quoting it as the wrong line would read
    // "first line is 'X' (expected 'X')".
    if (starts_with_magic && magic_line_length == magic_length && !first_nl)
      fail(std::string("the first line '") + ECHO_MAGIC + "' is not followed by a newline: the input ends after " +
           std::to_string(size) + " bytes (expected the KEY=value header lines and 'DATA=')");
    bool trailing_space = starts_with_magic && magic_line_length > magic_length;
    for (std::size_t i = magic_length; trailing_space && i < magic_line_length; ++i)
      trailing_space = bytes[i] == ' ' || bytes[i] == '\t';
    fail("not a Cyberware echo file: first line is '" + excerpt(bytes, first_line_length) + "'" +
         (trailing_space ? " (trailing white space)" : "") + " (expected '" + ECHO_MAGIC + "')");
  }

  // --- KEY=value lines up to DATA= --------------------------------------------------------
  EchoHeader header;
  std::size_t pos = first_line_length + 1;
  int line_number = 1;
  bool found_data = false;
  while (!found_data) {
    ++line_number;
    const void* nl = pos < limit ? std::memchr(bytes + pos, '\n', limit - pos) : nullptr;
    if (!nl) {
      if (limit < size)
        fail("no 'DATA=' line within the first " + std::to_string(ECHO_MAX_HEADER_BYTES) +
             " bytes (expected the header to end with 'DATA=' and a newline)");
      fail("header ends at byte " + std::to_string(size) +
           " without a 'DATA=' line (expected 'DATA=' and a newline before the table)");
    }
    const std::size_t end = static_cast<std::size_t>(static_cast<const char*>(nl) - bytes);
    std::string line(bytes + pos, end - pos);
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    pos = end + 1;

    if (trim(line).empty())
      continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      fail("header line " + std::to_string(line_number) + " '" +
           excerpt(line.data(), line.size()) + "' is not KEY=value");
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (!validKeyName(key))
      fail("header line " + std::to_string(line_number) + " has an invalid key '" +
           excerpt(key.data(), key.size()) + "' (expected letters, digits and '_')");
    if (key == "DATA") {
      if (!value.empty())
        fail("header line " + std::to_string(line_number) + " 'DATA=" +
             excerpt(value.data(), value.size()) +
             "' (expected 'DATA=' followed directly by a newline)");
      found_data = true;
      break;
    }
    header.entries.emplace_back(key, value);
  }
  header.data_offset = pos;

  interpretKeys(header);

  // --- table size against the real input size (before any allocation) -------------------
  const std::size_t needed =
      std::size_t(2) * static_cast<std::size_t>(header.nlt) * static_cast<std::size_t>(header.nlg);
  const std::size_t available = size - header.data_offset;
  if (available < needed) {
    std::ostringstream s;
    s << "truncated table: NLT x NLG = " << header.nlt << " x " << header.nlg << " needs "
      << needed << " bytes after DATA=, but only " << available << " follow";
    fail(s.str());
  }
  header.trailing_bytes = available - needed;
  return header;
}

EchoSample
echoSampleAt(const EchoHeader& h, int lt, int lg, std::int16_t value)
{
  EchoSample s;
  const double r_um = static_cast<double>(static_cast<std::int64_t>(value) *
                                          (std::int64_t(1) << h.rshift));
  s.radius = r_um * 1e-6;
  const double lt_step = static_cast<double>(h.lt_incr) * 1e-6;
  const double lg_step = static_cast<double>(h.lg_incr) * 1e-6;
  s.y = static_cast<double>(lt - h.lt_min) * lt_step - static_cast<double>(h.nlt / 2) * lt_step;
  if (h.space == EchoSpace::CYLINDRICAL) {
    const double theta = static_cast<double>(lg - h.lg_min) * lg_step;
    s.x = s.radius * std::sin(theta);
    s.z = -s.radius * std::cos(theta);
  }
  else {
    s.x = static_cast<double>(lg - h.lg_min) * lg_step - static_cast<double>(h.nlg / 2) * lg_step;
    s.z = s.radius;
  }
  return s;
}

EchoRangeImage
parseEcho(const std::uint8_t* data, std::size_t size, const EchoReadOptions& options)
{
  EchoRangeImage image;
  image.header = parseEchoHeader(data, size);
  const EchoHeader& h = image.header;
  if (options.crop_to_window) {
    image.first_lt = h.lt_min;
    image.first_lg = h.lg_min;
    image.rows = h.lt_max - h.lt_min + 1;
    image.cols = h.lg_max - h.lg_min + 1;
  }
  else {
    image.rows = h.nlt;
    image.cols = h.nlg;
  }
  // Bounded by the checked table size: rows * cols <= NLT * NLG <= (size - offset) / 2.
  image.samples.resize(static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.cols));

  const std::uint8_t* table = data + h.data_offset;
  for (int row = 0; row < image.rows; ++row) {
    const int lt = image.first_lt + row;
    for (int col = 0; col < image.cols; ++col) {
      const int lg = image.first_lg + col;
      const std::size_t index =
          static_cast<std::size_t>(lg) * static_cast<std::size_t>(h.nlt) + static_cast<std::size_t>(lt);
      const std::int16_t value = bigEndianInt16(table + 2 * index);
      if (value == ECHO_VOID)
        continue; // stays NaN
      image.samples[static_cast<std::size_t>(row) * static_cast<std::size_t>(image.cols) +
                    static_cast<std::size_t>(col)] = echoSampleAt(h, lt, lg, value);
      ++image.valid_count;
    }
  }
  return image;
}

EchoRangeImage
readEchoFile(const std::string& path, const EchoReadOptions& options)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw FileError("Cyberware echo: '" + path + "' is not a readable regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError("Cyberware echo: cannot open '" + path + "' for reading");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad())
    throw FileError("Cyberware echo: read error on '" + path + "'");
  try {
    return parseEcho(bytes.data(), bytes.size(), options);
  }
  catch (const FormatError& e) {
    std::string message = e.what();
    const std::string prefix = "Cyberware echo: ";
    if (message.compare(0, prefix.size(), prefix) == 0)
      message.erase(0, prefix.size());
    throw FormatError("Cyberware echo '" + path + "': " + message);
  }
}

std::array<double, 3>
echoSensorOrigin(const EchoRangeImage& image)
{
  const EchoHeader& h = image.header;
  const double mid_lt = image.first_lt + 0.5 * (image.rows > 0 ? image.rows - 1 : 0);
  const double lt_step = static_cast<double>(h.lt_incr) * 1e-6;
  const double y = (mid_lt - h.lt_min) * lt_step - static_cast<double>(h.nlt / 2) * lt_step;
  if (h.space == EchoSpace::CYLINDRICAL)
    return {0.0, y, 0.0};
  const double mid_lg = image.first_lg + 0.5 * (image.cols > 0 ? image.cols - 1 : 0);
  const double lg_step = static_cast<double>(h.lg_incr) * 1e-6;
  const double x = (mid_lg - h.lg_min) * lg_step - static_cast<double>(h.nlg / 2) * lg_step;
  return {x, y, 0.0};
}

} // namespace io
} // namespace pcl_simplex
