#include "engine/beads.h"

#include "core/threads.h"
#include "core/vec.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int grow(void **p, size_t elem, int cap) {
  void *q = realloc(*p, elem * (size_t)cap);
  if (!q) return -1;
  *p = q;
  return 0;
}

int bm_beads_reserve(bm_beads *b, int cap) {
  if (cap <= b->cap) return 0;
  if (grow((void **)&b->x, 3 * sizeof(double), cap) || grow((void **)&b->v, 3 * sizeof(double), cap) ||
      grow((void **)&b->w, 3 * sizeof(double), cap) || grow((void **)&b->f, 3 * sizeof(double), cap) ||
      grow((void **)&b->t, 3 * sizeof(double), cap) ||
      grow((void **)&b->x_build, 3 * sizeof(double), cap) ||
      grow((void **)&b->radius, sizeof(double), cap) ||
      grow((void **)&b->inv_mass, sizeof(double), cap) ||
      grow((void **)&b->inv_inertia, sizeof(double), cap) ||
      grow((void **)&b->id, sizeof(int32_t), cap) || grow((void **)&b->material, 1, cap))
    return -1;
  b->cap = cap;
  return 0;
}

int bm_beads_add(bm_beads *b, const double x[3], const double v[3], const double w[3],
                 double radius, double density, int material) {
  if (b->n == b->cap && bm_beads_reserve(b, b->cap ? 2 * b->cap : 64)) return -1;
  int i = b->n++;
  for (int k = 0; k < 3; ++k) {
    b->x[3 * i + k] = x[k];
    b->x_build[3 * i + k] = x[k];
    b->v[3 * i + k] = v[k];
    b->w[3 * i + k] = w[k];
    b->f[3 * i + k] = 0.0;
    b->t[3 * i + k] = 0.0;
  }
  double mass = density * 4.0 / 3.0 * BM_PI * radius * radius * radius;
  b->radius[i] = radius;
  b->inv_mass[i] = 1.0 / mass;
  b->inv_inertia[i] = 1.0 / (0.4 * mass * radius * radius);
  b->id[i] = i;
  b->material[i] = (uint8_t)material;
  return i;
}

int bm_beads_permute(bm_beads *b, const int32_t *order, int threads) {
  const long n = b->n;
  double *tmp = malloc(sizeof(double) * 3 * (size_t)(n ? n : 1));
  if (!tmp) return -1;
  double *vec[6] = {b->x, b->v, b->w, b->f, b->t, b->x_build};
  /* each array gathered into tmp by threads, then copied back */
  for (int a = 0; a < 6; ++a) {
    const double *src = vec[a];
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) tmp[3 * k + c] = src[3 * (size_t)order[k] + c];
    memcpy(vec[a], tmp, sizeof(double) * 3 * (size_t)n);
  }
  double *sc[3] = {b->radius, b->inv_mass, b->inv_inertia};
  for (int a = 0; a < 3; ++a) {
    const double *src = sc[a];
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long k = 0; k < n; ++k) tmp[k] = src[order[k]];
    memcpy(sc[a], tmp, sizeof(double) * (size_t)n);
  }
  int32_t *ti = (int32_t *)tmp;
  for (long k = 0; k < n; ++k) ti[k] = b->id[order[k]];
  memcpy(b->id, ti, sizeof(int32_t) * (size_t)n);
  uint8_t *tm = (uint8_t *)tmp;
  for (long k = 0; k < n; ++k) tm[k] = b->material[order[k]];
  memcpy(b->material, tm, (size_t)n);
  free(tmp);
  return 0;
}

void bm_beads_free(bm_beads *b) {
  free(b->x); free(b->v); free(b->w); free(b->f); free(b->t); free(b->x_build);
  free(b->radius); free(b->inv_mass); free(b->inv_inertia); free(b->id); free(b->material);
  memset(b, 0, sizeof *b);
}

double bm_beads_largest_radius(const bm_beads *b, int threads) {
  double rmax = 0.0;
  const int n = b->n;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : rmax)
  for (int i = 0; i < n; ++i) rmax = fmax(rmax, b->radius[i]);
  return rmax;
}
