#include <pcl_simplex/core/thread_tuner.h>

#include <gtest/gtest.h>

using namespace pcl_simplex;

namespace {

/** Run steps with the given costs per thread choice (seconds per unit); returns how many steps ran
  * on more than one thread. */
int
simulate(ThreadTuner& t, int steps, double one, double many)
{
  int on_many = 0;
  for (int i = 0; i < steps; ++i) {
    const int threads = t.next();
    on_many += threads > 1;
    t.record(threads, threads == 1 ? one : many, 1);
  }
  return on_many;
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
  // The load goes: two threads become twice as fast, and the tuner follows within a try.
  simulate(t, 600, 1.0, 0.5);
  EXPECT_EQ(t.best(), 2);
  const int again = simulate(t, 1000, 1.0, 0.5);
  EXPECT_GT(again, 990);
  // One thread only: nothing to choose.
  ThreadTuner single(1);
  EXPECT_EQ(simulate(single, 100, 1.0, 0.1), 0);
  EXPECT_EQ(single.best(), 1);
}

TEST(ThreadTuner, AllThreadsOnlyWhenClearlyFaster)
{
  // All threads barely faster (0.9 of one thread's time: a core shared with another process)
  // keep one thread; clearly faster (0.6, an idle machine) take all.
  ThreadTuner close(2);
  simulate(close, 2000, 1.0, 0.9);
  EXPECT_EQ(close.best(), 1);
  ThreadTuner clear(2);
  simulate(clear, 2000, 1.0, 0.6);
  EXPECT_EQ(clear.best(), 2);
}
