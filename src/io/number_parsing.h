/** \file number_parsing.h
 *  \brief Private to src/io: strict whole-string number parsing for the range-data readers. */
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <system_error>

namespace pcl_simplex {
namespace io {
namespace detail {

/** \brief The whole of text (an optional leading '+' allowed) as a number of type T. */
template <typename T>
bool
parseWhole(const std::string& text, T& value)
{
  const char* b = text.data();
  const char* e = text.data() + text.size();
  if (b != e && *b == '+')
    ++b;
  if (b == e)
    return false;
  const auto result = std::from_chars(b, e, value);
  return result.ec == std::errc() && result.ptr == e;
}

/** \brief A whole-string integer. */
inline bool
parseInteger(const std::string& text, std::int64_t& value)
{
  return parseWhole(text, value);
}

/** \brief A whole-string finite real. */
inline bool
parseReal(const std::string& text, double& value)
{
  return parseWhole(text, value) && std::isfinite(value);
}

} // namespace detail
} // namespace io
} // namespace pcl_simplex
