// Internal to the core: the thread count of a parallel region. Every parallel loop of the core
// names its team size with num_threads(threadCount(requested)) instead of changing the process's
// OpenMP settings, so a fit's thread count belongs to the fit, not to the caller's program.
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl_simplex {
namespace detail {

/** Team size for a request: requested when > 0, else OpenMP's default (1 without OpenMP). */
inline int
threadCount(int requested)
{
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

} // namespace detail
} // namespace pcl_simplex
