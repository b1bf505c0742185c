/* Minimal test harness: CHECK* record failures and go on; finish with
 * return check_summary("name"). Each check prints what it compared. */
#ifndef BM_TEST_CHECK_H
#define BM_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failures = 0;
static int check_count = 0;

#define CHECK(cond)                                                             \
  do {                                                                          \
    ++check_count;                                                              \
    if (!(cond)) {                                                              \
      ++check_failures;                                                         \
      fprintf(stderr, "%s:%d: FAILED: %s\n", __FILE__, __LINE__, #cond);        \
    }                                                                           \
  } while (0)

/* |got - want| <= rel * |want| */
#define CHECK_REL(got, want, rel)                                               \
  do {                                                                          \
    double g_ = (got), w_ = (want), r_ = fabs(g_ - w_) / fabs(w_);              \
    ++check_count;                                                              \
    printf("  %-40s got %.9g want %.9g rel.err %.2e (tol %.1e)\n", #got, g_, w_, \
           r_, (double)(rel));                                                  \
    if (!(r_ <= (rel))) {                                                       \
      ++check_failures;                                                         \
      fprintf(stderr, "%s:%d: FAILED: %s = %.12g, want %.12g within %.1e\n",    \
              __FILE__, __LINE__, #got, g_, w_, (double)(rel));                 \
    }                                                                           \
  } while (0)

static inline int check_summary(const char *name) {
  printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
  return check_failures ? 1 : 0;
}

#endif
