/* Internal: small inline 3-vector helpers on double[3]. */
#ifndef BM_VEC_H
#define BM_VEC_H

#include <math.h>

#define BM_PI 3.14159265358979323846

/* A loop function built also in an AVX-512 clone, picked at run time (GCC on
 * x86-64; not under the sanitizers). Its file is built with -O3
 * (CMakeLists.txt), the loop passes that vectorise. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define BM_VECTOR_CLONES __attribute__((target_clones("avx512f", "default")))
#else
#define BM_VECTOR_CLONES
#endif

static inline double bm_dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void bm_cross(const double a[3], const double b[3], double out[3]) {
  double x = a[1] * b[2] - a[2] * b[1];
  double y = a[2] * b[0] - a[0] * b[2];
  double z = a[0] * b[1] - a[1] * b[0];
  out[0] = x; out[1] = y; out[2] = z;
}
static inline double bm_norm(const double a[3]) { return sqrt(bm_dot(a, a)); }

#endif
