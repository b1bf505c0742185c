#include "core/rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void bm_rng_seed(bm_rng *r, uint64_t seed) {
  for (int i = 0; i < 4; ++i) r->s[i] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t bm_rng_next(bm_rng *r) {
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double bm_rng_uniform(bm_rng *r) { return (double)(bm_rng_next(r) >> 11) * 0x1.0p-53; }

void bm_rng_unit_vector(bm_rng *r, double out[3]) {
  /* Marsaglia: uniform on the sphere, no trigonometric round-off differences. */
  double a, b, s;
  do {
    a = 2.0 * bm_rng_uniform(r) - 1.0;
    b = 2.0 * bm_rng_uniform(r) - 1.0;
    s = a * a + b * b;
  } while (s >= 1.0 || s == 0.0);
  double f = 2.0 * sqrt(1.0 - s);
  out[0] = a * f;
  out[1] = b * f;
  out[2] = 1.0 - 2.0 * s;
}
