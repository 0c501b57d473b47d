/**
 * \file thread_tuner.h
 * \brief The number of threads that runs a fit fastest on this machine, now.
 *
 * OpenMP threads that wait at the end of a parallel region spin before they sleep. On an idle
 * machine that makes short regions cheap; when another process keeps a core busy, the waiting
 * thread takes CPU from the working ones and every region waits for a thread the scheduler has
 * parked, so a fit on two threads can take longer than on one (measured on the 2-core machine of
 * the README: 2.6 times). The process-wide remedies (OMP_WAIT_POLICY=passive, fewer threads) are
 * the caller's settings, read once at start-up, and a library must not change them.
 *
 * The tuner times the deformation steps themselves: it tries one thread and all threads, keeps a
 * running mean of the time per vertex of each, runs the faster, and tries the other again now and
 * then (more rarely while the choice holds), so it follows a load that comes and goes. The fit's
 * other parallel parts use its current choice.
 */
#pragma once

#include <cstddef>

namespace pcl_simplex {

/** \brief Chooses between one thread and all threads by timing the steps (see the file doc). */
class ThreadTuner
{
public:
  /** \brief Steps between two tries of the choice not in use, at first; each try that confirms
    *  the choice doubles the interval, up to kMaxProbeEvery (a try of the slower choice costs up to
    *  a few steps when a core is busy: rare tries keep that under a few per cent). */
  static constexpr long kProbeEvery = 16;
  static constexpr long kMaxProbeEvery = 512;
  /** \param[in] max_threads the larger candidate (0: OpenMP's default) */
  explicit ThreadTuner(int max_threads = 0);
  /** \brief The threads of the next step (a probe of the other choice now and then). */
  int next();
  /** \brief Time of a step run with threads, over work units (e.g. vertices). */
  void record(int threads, double seconds, std::size_t work);
  /** \brief The faster choice so far: from the steps once both were timed, before that from
    *  calibrate() (the larger one without calibration). */
  int best() const;
  /** \brief Time a short parallel loop of fixed work (about a millisecond) on one thread and on
    *  all, three times each, for the parallel work that comes before the first steps. */
  void calibrate();

private:
  int many_ = 1;
  double cost_[2] = {-1.0, -1.0}; ///< running mean of seconds per work unit: one thread, many
  long steps_ = 0;
  long interval_ = kProbeEvery; ///< steps between tries of the other choice
  long next_probe_ = kProbeEvery;
  bool probing_ = false;        ///< the current step tries the other choice
  int chosen_ = 0;              ///< the choice before the try
  int calibrated_ = 0; ///< the faster choice of calibrate(), 0 = not calibrated
};

} // namespace pcl_simplex
