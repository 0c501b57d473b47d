/** \file byu_reader.h
 * \brief Test helper: vertices of a Movie.BYU file (VTK's fran.g).
 *
 * Layout: "nparts nverts npolys nedges", then nparts pairs "first last" (polygon ranges),
 * then 3 * nverts coordinates, then the connectivity (last index of a polygon negated).
 * Numbers are whitespace separated; only the vertices are read here.
 */
#pragma once

#include <array>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pcl_simplex {
namespace test {

/** \brief Reads the vertex block of a BYU file; throws std::runtime_error on a short file. */
inline std::vector<std::array<double, 3>>
readByuVertices(const std::string& path, long* polygons = nullptr)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot open BYU file " + path);
  long parts = 0, vertices = 0, polys = 0, edges = 0;
  if (!(in >> parts >> vertices >> polys >> edges) || parts < 1 || vertices < 1)
    throw std::runtime_error("bad BYU counts in " + path);
  for (long i = 0; i < 2 * parts; ++i) {
    long range = 0;
    if (!(in >> range))
      throw std::runtime_error("bad BYU part table in " + path);
  }
  std::vector<std::array<double, 3>> out(static_cast<std::size_t>(vertices));
  for (auto& v : out)
    if (!(in >> v[0] >> v[1] >> v[2]))
      throw std::runtime_error("short BYU vertex block in " + path);
  if (polygons)
    *polygons = polys;
  return out;
}

} // namespace test
} // namespace pcl_simplex
