/* Internal: a count of steps from a double (a time over the step), without
 * the undefined behaviour of casting a double beyond int64's range. */
#ifndef BM_CORE_STEPS_H
#define BM_CORE_STEPS_H

#include <stdint.h>

/* x (already rounded as wanted) as a step count, bounded to +-2^53: 2^53
 * steps outlast any run (run.max_duration_s is at most 1e6 s), and products
 * of such counts with small factors stay within int64. NaN gives 0. */
static inline int64_t bm_steps_bounded(double x) {
  const double most = 9007199254740992.0; /* 2^53 */
  if (!(x == x)) return 0;
  return (int64_t)(x > most ? most : x < -most ? -most : x);
}

#endif
