/**
 * \file parallel.h
 * \brief Private OpenMP helpers of the core and the evaluation library (compile without OpenMP too).
 */
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl_simplex {
namespace detail {

/** \brief Threads to use for a request of `threads` (0 = OpenMP default, 1 without OpenMP). */
inline int
threadCount(int threads)
{
#ifdef _OPENMP
  return threads > 0 ? threads : omp_get_max_threads();
#else
  (void)threads;
  return 1;
#endif
}

} // namespace detail
} // namespace pcl_simplex
