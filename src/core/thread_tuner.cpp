#include <pcl_simplex/core/thread_tuner.h>

#include "parallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace pcl_simplex {

namespace {
/** Weight of the newest step in the running mean: a load change shows within a few probes. */
constexpr double kNewest = 0.3;
/** All threads are chosen only when they take less than this share of one thread's time: two
  * threads on an idle machine take about 0.6 of it, and one thread is the safe choice when a
  * busy or stolen core makes the difference small (every wait for it can cost far more). */
constexpr double kManyMargin = 0.8;
} // namespace

ThreadTuner::ThreadTuner(int max_threads) : many_(detail::threadCount(max_threads)) {}

int
ThreadTuner::best() const
{
  if (many_ <= 1)
    return 1;
  if (cost_[0] < 0.0 || cost_[1] < 0.0)
    return calibrated_ > 0 ? calibrated_ : many_;
  return cost_[1] < kManyMargin * cost_[0] ? many_ : 1;
}

void
ThreadTuner::calibrate()
{
  if (many_ <= 1)
    return;
  constexpr long kWork = 1 << 18;
  std::vector<double> sink(static_cast<std::size_t>(many_), 0.0);
  auto run = [&](int threads) {
    const auto start = std::chrono::steady_clock::now();
    double total = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : total)
    for (long i = 0; i < kWork; ++i)
      total += std::sqrt(static_cast<double>(i) + 0.5);
    sink[0] += total;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double one[3], all[3];
  for (int rep = 0; rep < 3; ++rep) {
    one[rep] = run(1);
    all[rep] = run(many_);
  }
  std::sort(one, one + 3);
  std::sort(all, all + 3);
  calibrated_ = all[2] < kManyMargin * one[1] ? many_ : 1; // all threads win even in their slowest run
}

int
ThreadTuner::next()
{
  ++steps_;
  probing_ = false;
  if (many_ <= 1)
    return 1;
  // After a calibration that chose one thread, run one and try all at the first regular try;
  // otherwise time both first (skipping the very first step, which pays for the caches and the
  // thread team).
  if (calibrated_ == 1 && cost_[1] < 0.0) {
    if (steps_ < next_probe_)
      return 1;
    probing_ = true;
    chosen_ = 1;
    return many_;
  }
  if (steps_ <= 1 || cost_[1] < 0.0)
    return many_;
  if (cost_[0] < 0.0)
    return 1;
  const int b = best();
  if (steps_ >= next_probe_) {
    probing_ = true;
    chosen_ = b;
    return b == 1 ? many_ : 1;
  }
  return b;
}

void
ThreadTuner::record(int threads, double seconds, std::size_t work)
{
  if (steps_ <= 1 || work == 0 || !(seconds >= 0.0))
    return;
  const double c = seconds / static_cast<double>(work);
  double& m = cost_[threads == 1 ? 0 : 1];
  // A try after a long gap measures the machine as it is now: it replaces the old mean.
  m = (m < 0.0 || probing_) ? c : (1.0 - kNewest) * m + kNewest * c;
  if (probing_) {
    // The try confirmed the choice: try more rarely; it changed it: try soon again.
    interval_ = best() == chosen_ ? std::min(2 * interval_, kMaxProbeEvery) : kProbeEvery;
    next_probe_ = steps_ + interval_;
  }
}

} // namespace pcl_simplex
