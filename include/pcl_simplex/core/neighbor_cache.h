/**
 * \file neighbor_cache.h
 * \brief Exact k-nearest answers for positions near a vertex's last query, without the index.
 */
#pragma once

#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/types.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl_simplex {

/** \brief The K nearest data points of each vertex at its last index query (its anchor), from
  *  which the k < K nearest of a nearby position follow exactly without a new query.
  *
  *  Every point outside a vertex's K candidates lies at least rho (the K-th candidate's distance)
  *  from the anchor, so at least rho - |q - anchor| from a position q (triangle inequality). When
  *  the k-th nearest candidate of q is no farther than that, the k nearest candidates are the k
  *  nearest points of the data: answer() returns them (nearest first, as an index would) and their
  *  mean, and the caller asks the index only where the test fails. A vertex moving a fraction of
  *  the point spacing per step then queries the index once per several of its moves. */
class NeighborCache
{
public:
  /** \brief Make the cache serve `index` with `candidates` points per vertex and room for
    *  `vertices` vertices: entries are kept while index and count stay the same (they hold for
    *  any position: a vertex slot reused by another vertex only fails the test), new slots empty. */
  void prepare(const ClosestPointQuery* index, std::size_t vertices, std::size_t candidates);
  /** \brief Keep the first `count` points (nearest first; at most the prepared count) that the index
    *  gave for vertex v at anchor. `complete`: the index has no other point (count is its size). */
  void store(std::size_t v, const Vec3& anchor, const Vec3* points, std::size_t count, bool complete);
  /** \brief The mean of the (up to) k nearest data points of q within max_distance, when v's
    *  candidates prove them exact. \return false when they do not (ask the index). */
  bool answer(std::size_t v, const Vec3& q, std::size_t k, double max_distance, Vec3& mean, bool& found) const;

private:
  /** Room for `vertices` vertices of `candidates` points each; every entry empty. */
  void reset(std::size_t vertices, std::size_t candidates);

  const ClosestPointQuery* index_ = nullptr;
  std::size_t candidates_ = 0;
  std::vector<Vec3> points_;                 ///< candidates_ per vertex, nearest first
  std::vector<Vec3> anchor_;
  std::vector<double> rho_;                  ///< < 0: no entry; infinity: the whole data
  std::vector<std::uint8_t> count_;
};

/** \brief Candidates per vertex for targets of k points from `index`: kCandidatesPerNeighbor x k
  *  (at most what the index gives); 0 (no cache) for k below kMinCachedNeighbors or when that is
  *  not more than k. */
std::size_t cacheCandidates(const ClosestPointQuery& index, std::size_t k);

/** \brief Three times k candidates reach about 1.7 times as far as k on a surface (sqrt 3), so the
  *  k nearest of a vertex that moved by up to a third of the k-th distance still lie among them. */
inline constexpr std::size_t kCandidatesPerNeighbor = 3;
/** \brief The closest point alone (k = 1, clean samples) is looked up in the index: there the
  *  fitted vertices settle where two points are equally near (the target flips as a vertex crosses
  *  their bisector), and which of the two a cache and an index return differs; on the hand from
  *  parts with -max_vertices 40000 the cache's choice led the joined fit into 48,768 crossing
  *  triangles against 2,307 (scripts/figure3_hand.sh). A mean of several points moves little when
  *  one of them is swapped. */
inline constexpr std::size_t kMinCachedNeighbors = 2;

/** \brief Reused buffers of nearestMeanCached(). */
struct CachedQueryScratch
{
  NearestScratch nearest;
  std::vector<std::uint32_t> missed;
  std::vector<Vec3> positions, points;
  std::vector<std::uint32_t> counts;
  std::vector<std::uint8_t> answered;
};

/** \brief nearestMeanBatch() for the listed vertex slots (targets[v], found[v] at positions[v]):
  *  answered from the cache where it proves the answer, else by the index, whose answers (its
  *  cacheCandidates() nearest points at any distance) refill the cache. Without candidates
  *  (cacheCandidates() = 0) every listed vertex asks the index. Same answers as
  *  nearestMeanBatch() up to the order of points at equal distance. */
void nearestMeanCached(const ClosestPointQuery& index, NeighborCache& cache, std::size_t k, const Vec3* positions,
                       std::size_t capacity, const std::vector<std::uint32_t>& vertices, double max_distance,
                       Vec3* targets, std::uint8_t* found, int threads, CachedQueryScratch& scratch);

} // namespace pcl_simplex
