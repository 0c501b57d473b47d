#include <pcl_simplex/core/closest_point.h>
#include <pcl_simplex/core/neighbor_cache.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <random>

using namespace pcl_simplex;

namespace {

/** The same points summed in the same order, up to the order of points at equal distance. */
constexpr double kSame = 1e-12;

/** A brute-force index that counts the positions it was asked about. */
class CountingIndex : public BruteForceClosestPoint
{
public:
  using BruteForceClosestPoint::BruteForceClosestPoint;
  void nearestBatch(const Vec3* queries, std::size_t n, std::size_t k, double max_distance, Vec3* points,
                    std::uint32_t* counts, int threads) const override
  {
    asked += n;
    BruteForceClosestPoint::nearestBatch(queries, n, k, max_distance, points, counts, threads);
  }
  mutable std::atomic<std::size_t> asked{0};
};

std::vector<Vec3>
spherePoints(std::size_t n, std::mt19937& rng)
{
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> p;
  for (std::size_t i = 0; i < n; ++i)
    p.push_back(normalized(Vec3{g(rng), g(rng), g(rng)}));
  return p;
}

/** Positions near the unit sphere, moved each round by up to `step` in every coordinate. */
struct Walkers
{
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> slots;
};

Walkers
walkers(std::size_t n, std::mt19937& rng)
{
  Walkers w;
  std::uniform_real_distribution<double> u(0.9, 1.1);
  for (const Vec3& p : spherePoints(n, rng)) {
    w.slots.push_back(static_cast<std::uint32_t>(w.positions.size()));
    w.positions.push_back(u(rng) * p);
  }
  return w;
}

} // namespace

TEST(NeighborCache, AnswersAreTheIndexsWhereverThePositionsMove)
{
  std::mt19937 rng(7);
  const std::vector<Vec3> data = spherePoints(3000, rng);
  const CountingIndex index(data);
  const double spacing = std::sqrt(4.0 * 3.14159265358979 / 3000.0);
  for (std::size_t k : {1u, 4u, 8u}) {
    for (double radius : {0.5 * spacing, 10.0 * spacing}) {
      Walkers w = walkers(300, rng);
      NeighborCache cache;
      CachedQueryScratch scratch;
      std::uniform_real_distribution<double> move(-1.0, 1.0);
      for (int round = 0; round < 20; ++round) {
        // Moves from a hundredth of a spacing to two spacings: some answers come from the cache,
        // some need the index; every one must be the index's.
        const double step = spacing * std::pow(200.0, round / 19.0) / 100.0;
        for (Vec3& p : w.positions)
          p += step * Vec3{move(rng), move(rng), move(rng)};
        std::vector<Vec3> cached(w.positions.size()), direct(w.positions.size());
        std::vector<std::uint8_t> found_cached(w.positions.size(), 2), found_direct(w.positions.size(), 0);
        nearestMeanCached(index, cache, k, w.positions.data(), w.positions.size(), w.slots, radius, cached.data(),
                          found_cached.data(), 1, scratch);
        nearestMeanBatch(index, w.positions.data(), w.positions.size(), k, radius, direct.data(), found_direct.data(),
                         1);
        for (std::size_t i = 0; i < w.positions.size(); ++i) {
          ASSERT_EQ(found_cached[i], found_direct[i]) << "k " << k << " round " << round << " vertex " << i;
          if (found_direct[i]) {
            EXPECT_LT(norm(cached[i] - direct[i]), kSame) << "k " << k << " round " << round;
          }
        }
      }
    }
  }
}

TEST(NeighborCache, UnmovedPositionsAreAnsweredWithoutTheIndex)
{
  std::mt19937 rng(11);
  const std::vector<Vec3> data = spherePoints(2000, rng);
  const CountingIndex index(data);
  Walkers w = walkers(200, rng);
  NeighborCache cache;
  CachedQueryScratch scratch;
  std::vector<Vec3> target(w.positions.size());
  std::vector<std::uint8_t> found(w.positions.size(), 0);
  nearestMeanCached(index, cache, 4, w.positions.data(), w.positions.size(), w.slots, 1.0, target.data(), found.data(),
                    1, scratch);
  EXPECT_EQ(index.asked.load(), w.positions.size());
  // The 4th nearest is nearer than the 12th (no ties on random data): the test holds at distance 0.
  nearestMeanCached(index, cache, 4, w.positions.data(), w.positions.size(), w.slots, 1.0, target.data(), found.data(),
                    1, scratch);
  EXPECT_EQ(index.asked.load(), w.positions.size());
  // A slot given to a vertex far away (a reused slot) fails the test and asks the index.
  w.positions[0] = -w.positions[0];
  nearestMeanCached(index, cache, 4, w.positions.data(), w.positions.size(), w.slots, 1.0, target.data(), found.data(),
                    1, scratch);
  EXPECT_EQ(index.asked.load(), w.positions.size() + 1);
  // The closest point alone is always the index's (kMinCachedNeighbors).
  const std::size_t before = index.asked.load();
  nearestMeanCached(index, cache, 1, w.positions.data(), w.positions.size(), w.slots, 1.0, target.data(), found.data(),
                    1, scratch);
  EXPECT_EQ(cacheCandidates(index, 1), 0u);
  EXPECT_EQ(index.asked.load(), before + w.positions.size());
  // Another index: every entry is dropped.
  const CountingIndex other(data);
  nearestMeanCached(other, cache, 4, w.positions.data(), w.positions.size(), w.slots, 1.0, target.data(), found.data(),
                    1, scratch);
  EXPECT_EQ(other.asked.load(), w.positions.size());
}

TEST(NeighborCache, DataSmallerThanTheCandidatesAnswersEverything)
{
  std::mt19937 rng(3);
  const std::vector<Vec3> data = spherePoints(10, rng); // fewer than 3 k = 12 candidates
  const CountingIndex index(data);
  Walkers w = walkers(50, rng);
  NeighborCache cache;
  CachedQueryScratch scratch;
  std::vector<Vec3> target(w.positions.size()), direct(w.positions.size());
  std::vector<std::uint8_t> found(w.positions.size(), 0), found_direct(w.positions.size(), 0);
  nearestMeanCached(index, cache, 4, w.positions.data(), w.positions.size(), w.slots, 0.8, target.data(), found.data(),
                    1, scratch);
  for (Vec3& p : w.positions)
    p = -p; // anywhere: all points are candidates
  nearestMeanCached(index, cache, 4, w.positions.data(), w.positions.size(), w.slots, 0.8, target.data(), found.data(),
                    1, scratch);
  EXPECT_EQ(index.asked.load(), w.positions.size());
  nearestMeanBatch(index, w.positions.data(), w.positions.size(), 4, 0.8, direct.data(), found_direct.data(), 1);
  for (std::size_t i = 0; i < w.positions.size(); ++i) {
    ASSERT_EQ(found[i], found_direct[i]);
    if (found[i]) {
      EXPECT_LT(norm(target[i] - direct[i]), kSame);
    }
  }
}
