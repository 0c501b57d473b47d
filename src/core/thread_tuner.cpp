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
} // namespace

ThreadTuner::ThreadTuner(int max_threads) : many_(detail::threadCount(max_threads)) {}

int
ThreadTuner::best() const
{
  if (many_ <= 1)
    return 1;
  if (cost_[0] < 0.0 || cost_[1] < 0.0)
    return calibrated_ > 0 ? calibrated_ : many_;
  return cost_[0] <= cost_[1] ? 1 : many_;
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
  calibrated_ = one[1] <= all[1] ? 1 : many_; // medians: a persistent load shows in most runs
}

int
ThreadTuner::next()
{
  ++steps_;
  probing_ = false;
  if (many_ <= 1)
    return 1;
  // Time both first (skipping the very first step, which pays for the caches and the thread team).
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
