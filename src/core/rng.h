/* Internal: a small deterministic random generator (xoshiro256** seeded by
 * splitmix64), so a seed gives the same fill on every machine. */
#ifndef BM_RNG_H
#define BM_RNG_H

#include <stdint.h>

typedef struct bm_rng {
  uint64_t s[4];
} bm_rng;

void bm_rng_seed(bm_rng *r, uint64_t seed);
uint64_t bm_rng_next(bm_rng *r);
/* Uniform in [0, 1). */
double bm_rng_uniform(bm_rng *r);
/* A uniformly distributed unit vector. */
void bm_rng_unit_vector(bm_rng *r, double out[3]);

#endif
