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
 * The tuner times the deformation steps themselves. The time of a step per vertex changes much
 * more during a fit than between the thread choices (a level's first steps re-query most targets
 * and cost three times its last ones), so the two choices are compared in pairs of neighbouring
 * steps: now and then one step runs on the choice not in use, between two steps on the one in use,
 * and the ratio of its time to their mean updates a running estimate of the time on all threads
 * over that on one. The tuner runs the faster choice and tries the other more rarely while the
 * choice holds, and again soon after the work per step changes (a refinement), so it follows a load
 * that comes and goes and a fit that grows. The fit's other parallel parts use its current choice.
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
  /** \brief The one-thread choice moves to all threads when their time is below this share of
    *  one thread's; all threads stay while below kStayMany. Two threads on an idle machine take
    *  0.5-0.7 of one thread's time on a fit's steps, and 1.3-2.6 with another process on a core;
    *  the gap between the two bounds keeps noise from flipping a choice that barely wins. */
  static constexpr double kToMany = 0.8;
  static constexpr double kStayMany = 0.95;
  /** \brief Tries of the choice not in use cost at most this share of the steps' time: after a
    *  try (or a calibration) that lost t seconds, the next waits until the steps took t / kTryShare.
    *  On a busy core a step's try of all threads loses a few scheduler time slices (about 35 ms on
    *  the README's machine, whatever the mesh size), so a short fit there tries them once or never. */
  static constexpr double kTryShare = 0.005;
  /** \param[in] max_threads the larger candidate (0: OpenMP's default) */
  explicit ThreadTuner(int max_threads = 0);
  /** \brief The threads of the next step (a try of the other choice now and then). */
  int next();
  /** \brief Time of the step last given by next(), run with threads, over work units (e.g.
    *  vertices). A step not recorded (its time not comparable) breaks the pairing around it. */
  void record(int threads, double seconds, std::size_t work);
  /** \brief The faster choice so far: from the paired steps once one pair was timed, before that
    *  from calibrate() (the larger one without calibration). */
  int best() const;
  /** \brief Time a short parallel loop of fixed work (about 0.3 ms on one thread) on one thread
    *  and on all, up to eight times each after one untimed run that starts the thread team, for
    *  the parallel work that comes before the first steps; all threads win if their summed time
    *  is below kToMany of one thread's. */
  void calibrate();
  /** \brief The running estimate of all threads' time over one thread's (negative: none yet). */
  double ratio() const;

private:
  struct Timed
  {
    long step = -1;       ///< next() count of the step, -1: none
    int threads = 0;
    double cost = 0.0;    ///< seconds per work unit
    std::size_t work = 0;
  };
  void pair(const Timed& before, const Timed& odd, const Timed& after);

  int many_ = 1;
  int current_ = 0;     ///< the choice in use, 0 = not yet known
  double log_ratio_ = 0.0; ///< running mean of log(time on all / time on one) over the pairs
  long pairs_ = 0;
  Timed timed_[3];      ///< the last three recorded steps, oldest first
  long steps_ = 0;
  long interval_ = kProbeEvery; ///< steps between tries of the other choice
  long next_probe_ = 3;         ///< the first try comes early: step 1 warms up, 2 and 4 surround it
  double spent_ = 0.0;     ///< seconds of the recorded steps
  double try_after_ = 0.0; ///< spent_ a try waits for
  std::size_t paired_work_ = 0; ///< work of the last pair: a change by a quarter brings a try soon
  int calibrated_ = 0; ///< the faster choice of calibrate(), 0 = not calibrated
};

} // namespace pcl_simplex
