#include <pcl_simplex/core/thread_tuner.h>

#include "parallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace pcl_simplex {

namespace {
/** Weight of the newest pair in the running mean of the log ratio: a load change shows within a
  * try or two, one noisy pair (a step's time varies by 10-20 %) does not decide alone. */
constexpr double kNewest = 0.5;
/** The work per step changed by more than this factor since the last pair: try again soon. */
constexpr double kWorkChange = 1.25;
/** Tries of each choice in calibrate(), each about 0.3 ms on one thread: on a busy core only some
  * tries of all threads wait a time slice for their parked thread, and fewer tries (8) often saw
  * none of those and started the fit on all threads (scripts/bench_threads.sh). */
constexpr int kCalibrationTries = 32;
} // namespace

ThreadTuner::ThreadTuner(int max_threads) : many_(detail::threadCount(max_threads)) {}

double
ThreadTuner::ratio() const
{
  return pairs_ > 0 ? std::exp(log_ratio_) : -1.0;
}

int
ThreadTuner::best() const
{
  if (many_ <= 1)
    return 1;
  if (pairs_ == 0)
    return calibrated_ > 0 ? calibrated_ : many_;
  const double bound = current_ == many_ ? kStayMany : kToMany;
  return log_ratio_ < std::log(bound) ? many_ : 1;
}

void
ThreadTuner::calibrate()
{
  if (many_ <= 1)
    return;
  constexpr long kWork = 1 << 17;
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
  run(many_); // starts the thread team, which the later parallel work finds running
  // Sums over several tries: on a busy core most tries of all threads run free and one in a few
  // waits a whole time slice for the parked thread; a median or a single try misses that.
  double one = 0.0, all = 0.0;
  for (int rep = 0; rep < kCalibrationTries; ++rep) {
    one += run(1);
    all += run(many_);
    // All threads already lost, whatever the remaining tries of one thread take (about as long).
    if (all >= kToMany * one * kCalibrationTries / (rep + 1))
      break;
  }
  calibrated_ = all < kToMany * one ? many_ : 1;
  // The time all threads lost here tells what a try of them may cost: the first waits for it.
  if (calibrated_ == 1)
    try_after_ = (all - one) / kTryShare;
}

int
ThreadTuner::next()
{
  ++steps_;
  if (many_ <= 1)
    return 1;
  if (current_ == 0)
    current_ = best();
  // A try runs the other choice for one step; the step after it is back on the choice in use.
  if (steps_ >= next_probe_ && spent_ >= try_after_ && timed_[2].step == steps_ - 1 &&
      timed_[2].threads == current_) {
    next_probe_ = steps_ + interval_; // also when this try goes unrecorded
    return current_ == 1 ? many_ : 1;
  }
  return current_;
}

void
ThreadTuner::pair(const Timed& before, const Timed& odd, const Timed& after)
{
  const double around = 0.5 * (before.cost + after.cost);
  if (!(around > 0.0) || !(odd.cost > 0.0))
    return;
  const double r = odd.threads == 1 ? around / odd.cost : odd.cost / around;
  log_ratio_ = pairs_ == 0 ? std::log(r) : (1.0 - kNewest) * log_ratio_ + kNewest * std::log(r);
  ++pairs_;
  paired_work_ = odd.work;
  timed_[0] = timed_[1] = timed_[2] = Timed{}; // the odd step is in no second pair
  const int chosen = current_;
  current_ = best();
  // The pair confirmed the choice: try more rarely; it spoke for the other one (whether or not the
  // running mean followed): try soon again.
  const bool agrees = (chosen == many_) == (r < (chosen == many_ ? kStayMany : kToMany));
  // A clear verdict (one choice at least twice as fast) is tried again four times later.
  const long growth = (r > 2.0 || r < 0.5) ? 4 : 2;
  interval_ = current_ == chosen && agrees ? std::min(growth * interval_, kMaxProbeEvery) : kProbeEvery;
  next_probe_ = steps_ + interval_;
}

void
ThreadTuner::record(int threads, double seconds, std::size_t work)
{
  if (many_ <= 1)
    return;
  // The first step pays for the caches and the thread team: not comparable with the others.
  if (steps_ <= 1 || work == 0 || !(seconds >= 0.0))
    return;
  spent_ += seconds;
  // A try of the other choice right after a step on the one in use: the time it lost (if any)
  // delays the next try until the steps have taken 1 / kTryShare times as long.
  if (threads != current_ && timed_[2].step == steps_ - 1 && timed_[2].threads == current_) {
    const double lost = seconds - timed_[2].cost * static_cast<double>(work);
    if (lost > 0.0)
      try_after_ = spent_ + lost / kTryShare;
  }
  timed_[0] = timed_[1];
  timed_[1] = timed_[2];
  timed_[2] = {steps_, threads, seconds / static_cast<double>(work), work};
  const Timed& a = timed_[0];
  const Timed& b = timed_[1];
  const Timed& c = timed_[2];
  if (a.step >= 0 && b.step == a.step + 1 && c.step == b.step + 1 && a.threads == c.threads && b.threads != a.threads)
    pair(a, b, c);
  // A refinement changed the work per step: the ratio may have changed with it. Only a fit on all
  // threads tries the other choice soon: one thread's try costs it under a step, while a try of all
  // threads on a busy core can cost several.
  if (paired_work_ > 0 && current_ == many_ && (static_cast<double>(work) > kWorkChange * static_cast<double>(paired_work_) ||
                           kWorkChange * static_cast<double>(work) < static_cast<double>(paired_work_))) {
    interval_ = kProbeEvery;
    next_probe_ = std::min(next_probe_, steps_ + 2);
    paired_work_ = work;
  }
}

} // namespace pcl_simplex
