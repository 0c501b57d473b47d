/** \file echo_test_file.h
 * \brief Test helper: builds small Cyberware echo files (portable header, big-endian table).
 */
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace pcl_simplex {
namespace test {

/** \brief An echo file under construction; table is longitude-major (lg * nlt + lt). */
struct EchoFileBuilder
{
  std::vector<std::pair<std::string, std::string>> keys;
  int nlt = 0;
  int nlg = 0;
  std::vector<std::int16_t> table;
  std::string magic = "Cyberware Digitizer Data";
  std::string data_line = "DATA=";

  EchoFileBuilder&
  set(const std::string& key, const std::string& value)
  {
    for (auto& kv : keys)
      if (kv.first == key) {
        kv.second = value;
        return *this;
      }
    keys.emplace_back(key, value);
    return *this;
  }

  EchoFileBuilder&
  erase(const std::string& key)
  {
    for (auto it = keys.begin(); it != keys.end(); ++it)
      if (it->first == key) {
        keys.erase(it);
        break;
      }
    return *this;
  }

  std::int16_t&
  value(int lt, int lg)
  {
    return table[static_cast<std::size_t>(lg) * static_cast<std::size_t>(nlt) +
                 static_cast<std::size_t>(lt)];
  }

  std::string
  header() const
  {
    std::string out = magic + "\n";
    for (const auto& kv : keys)
      out += kv.first + "=" + kv.second + "\n";
    out += data_line + "\n";
    return out;
  }

  std::string
  bytes() const
  {
    std::string out = header();
    for (const std::int16_t v : table) {
      const auto u = static_cast<std::uint16_t>(v);
      out += static_cast<char>(u >> 8);
      out += static_cast<char>(u & 0xff);
    }
    return out;
  }
};

/** \brief A 6 x 8 cylindrical grid: value(lt, lg) = 0x1000 + 16 lg + lt, RSHIFT 2, window
 * LT 1..4 x LG 2..6, voids at (lt 2, lg 3) inside the window and (lt 0, lg 0) outside. */
inline EchoFileBuilder
smallCylindricalEcho()
{
  EchoFileBuilder b;
  b.nlt = 6;
  b.nlg = 8;
  b.set("NAME", "synthetic")
      .set("DATE", "today")
      .set("SPACE", "CYLINDRICAL")
      .set("NLG", "8")
      .set("LGINCR", "785398")
      .set("LGMIN", "2")
      .set("LGMAX", "6")
      .set("NLT", "6")
      .set("LTINCR", "1000")
      .set("LTMIN", "1")
      .set("LTMAX", "4")
      .set("RSHIFT", "2")
      .set("LGSHIFT", "0")
      .set("FILLED", "1");
  b.table.assign(48, 0);
  for (int lg = 0; lg < 8; ++lg)
    for (int lt = 0; lt < 6; ++lt)
      b.value(lt, lg) = static_cast<std::int16_t>(0x1000 + 16 * lg + lt);
  b.value(2, 3) = -32768;
  b.value(0, 0) = -32768;
  return b;
}

/** \brief Writes \a bytes to \a path (binary). */
inline void
writeFile(const std::string& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

} // namespace test
} // namespace pcl_simplex
