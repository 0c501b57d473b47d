#include <pcl_simplex/core/thread_tuner.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace pcl_simplex;

namespace {

/** Run steps whose time per unit is cost(step, threads); returns how many ran on more than one
  * thread. */
int
simulate(ThreadTuner& t, int steps, const std::function<double(int, int)>& cost)
{
  int on_many = 0;
  for (int i = 0; i < steps; ++i) {
    const int threads = t.next();
    on_many += threads > 1;
    t.record(threads, cost(i, threads), 1);
  }
  return on_many;
}

int
simulate(ThreadTuner& t, int steps, double one, double many)
{
  return simulate(t, steps, [&](int, int threads) { return threads == 1 ? one : many; });
}

/** A fit's steps: each level of 60 steps starts at four times the cost of its last steps (targets
  * re-queried) and decays; all threads take `share` of one thread's time at every step. */
std::function<double(int, int)>
levels(double share)
{
  return [share](int step, int threads) {
    const double base = 1.0 + 3.0 * std::exp(-static_cast<double>(step % 60) / 8.0);
    return threads == 1 ? base : share * base;
  };
}

} // namespace

TEST(ThreadTuner, RunsTheFasterChoiceAndTriesTheOtherRarely)
{
  ThreadTuner t(2);
  // All threads three times slower (a core busy elsewhere): one thread is chosen, the other tried
  // with growing intervals (16, 32, ... 512 steps).
  const int many = simulate(t, 4000, 1.0, 3.0);
  EXPECT_EQ(t.best(), 1);
  EXPECT_LT(many, 20) << "tries of the slower choice";
  EXPECT_NEAR(t.ratio(), 3.0, 1e-9);
  // The load goes: two threads become twice as fast, and the tuner follows within two tries.
  simulate(t, 1100, 1.0, 0.5);
  EXPECT_EQ(t.best(), 2);
  const int again = simulate(t, 1000, 1.0, 0.5);
  EXPECT_GT(again, 990);
  // One thread only: nothing to choose.
  ThreadTuner single(1);
  EXPECT_EQ(simulate(single, 100, 1.0, 0.1), 0);
  EXPECT_EQ(single.best(), 1);
}

TEST(ThreadTuner, MovesOnlyForAClearGainAndStaysWhileTheChoiceHolds)
{
  // On one thread (all threads were slower), all threads at 0.9 of one thread's time (a core
  // shared with another process) are not worth the move; at 0.6 (an idle machine) they are.
  ThreadTuner t(2);
  simulate(t, 1000, 1.0, 2.0);
  ASSERT_EQ(t.best(), 1);
  simulate(t, 2000, 1.0, 0.9);
  EXPECT_EQ(t.best(), 1);
  simulate(t, 2000, 1.0, 0.6);
  EXPECT_EQ(t.best(), 2);
  // On all threads, 0.9 keeps them (below kStayMany); 1.1 goes back to one.
  simulate(t, 2000, 1.0, 0.9);
  EXPECT_EQ(t.best(), 2);
  simulate(t, 2000, 1.0, 1.1);
  EXPECT_EQ(t.best(), 1);
}

TEST(ThreadTuner, ComparesNeighbouringStepsWhenTheCostOfAStepDrifts)
{
  // The cost per step varies fourfold within each level, far more than between the choices; a
  // comparison of times taken at different moments would pick either. Paired steps find the ratio.
  for (const double share : {0.6, 1.5}) {
    ThreadTuner t(2);
    const int many = simulate(t, 3000, levels(share));
    EXPECT_NEAR(t.ratio(), share, 0.15 * share) << "share " << share;
    if (share < 1.0)
      EXPECT_GT(many, 2900) << "share " << share;
    else
      EXPECT_LT(many, 30) << "share " << share;
  }
}

TEST(ThreadTuner, StepsLeftUnrecordedAreNotPaired)
{
  // Every other step is not recorded (it rebuilt its targets): no pair of neighbours exists, so
  // the choice stays the calibrated default and no ratio is estimated.
  ThreadTuner t(2);
  for (int i = 0; i < 200; ++i) {
    const int threads = t.next();
    if (i % 2 == 0)
      t.record(threads, threads == 1 ? 1.0 : 3.0, 1);
  }
  EXPECT_LT(t.ratio(), 0.0);
  EXPECT_EQ(t.best(), 2);
}

TEST(ThreadTuner, TriesOfTheSlowerChoiceCostAtMostTheirShareOfTheTime)
{
  // A busy core: a step on all threads takes 30 times one thread's (it waits for time slices).
  // Tries are spaced by the time they lose, not only by steps: over 20,000 steps the tries add at
  // most kTryShare of the time plus one try's loss, beyond the three steps on all threads (the
  // choice without calibration) before the first pair.
  ThreadTuner t(2);
  double total = 0.0;
  const int on_many = simulate(t, 20000, [&](int, int threads) {
    const double c = threads == 1 ? 1.0 : 30.0;
    total += c;
    return c;
  });
  EXPECT_EQ(t.best(), 1);
  EXPECT_GE(on_many, 2) << "all threads are still tried now and then";
  const double loss = 29.0;
  EXPECT_LE(total, 20000.0 * (1.0 + ThreadTuner::kTryShare) + 3 * loss + loss);
}
