/* OpenMP's calls that the library makes, or their one-thread stand-ins in a
 * build without OpenMP (cmake -DBM_OPENMP=OFF: the pragmas are ignored and
 * every loop runs on the calling thread, with the same results, as results
 * do not depend on the thread count). */
#ifndef BM_CORE_THREADS_H
#define BM_CORE_THREADS_H

#ifdef _OPENMP
#include <omp.h>
#else
#include <time.h>
static inline int omp_get_thread_num(void) { return 0; }
static inline int omp_get_num_threads(void) { return 1; }
static inline int omp_get_max_threads(void) { return 1; }
/* wall-clock seconds (C11's timespec_get), for the phase timers */
static inline double omp_get_wtime(void) {
  struct timespec t;
  timespec_get(&t, TIME_UTC);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
#endif

/* The threads that run when asked threads: without OpenMP, one. */
static inline int bm_threads_running(int asked) {
#ifdef _OPENMP
  return asked;
#else
  (void)asked;
  return 1;
#endif
}

#endif
