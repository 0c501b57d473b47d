/** \file union_find.h
 *  \brief Private to the core: disjoint sets over 0 .. n-1 (path halving), for components. */
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace pcl_simplex {
namespace detail {

class UnionFind
{
public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }

  /** \brief The representative of x's set. */
  std::uint32_t find(std::uint32_t x)
  {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }

  /** \brief Merge the sets of a and b; false when they were one already. */
  bool unite(std::uint32_t a, std::uint32_t b)
  {
    a = find(a);
    b = find(b);
    if (a == b)
      return false;
    parent_[std::max(a, b)] = std::min(a, b);
    return true;
  }

private:
  std::vector<std::uint32_t> parent_;
};

} // namespace detail
} // namespace pcl_simplex
