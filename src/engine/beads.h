/* Internal: the bead store, structure of arrays. Hot arrays (touched every
 * step) are separate from cold ones (id, material). Vectors are xyz
 * interleaved, 3 doubles per bead. */
#ifndef BM_BEADS_H
#define BM_BEADS_H

#include <stdint.h>

typedef struct bm_beads {
  int n, cap;
  /* hot */
  double *x;           /* position, m */
  double *v;           /* velocity, m/s */
  double *w;           /* angular velocity, rad/s */
  double *f;           /* force, N */
  double *t;           /* torque, N m */
  double *radius;      /* m */
  double *inv_mass;    /* 1/kg */
  double *inv_inertia; /* 1/(kg m^2), solid sphere I = 2/5 m r^2 */
  double *x_build;     /* position at the last neighbour build, m */
  /* cold */
  int32_t *id;         /* stable id, the order of creation */
  uint8_t *material;   /* index into the material table */
} bm_beads;

/* Which beads each thread of a pass takes: thread t the ranges
 * part[k]..part[k + 1] for k = t, t + threads, ... (n_parts of them, covering
 * every bead): the contact pass's split, so that a thread moves the beads
 * whose forces it summed and their cache lines stay on its core. A split
 * that does not cover the beads (part NULL, or lists not built for them)
 * stands for ranges of chunk beads. */
typedef struct bm_bead_split {
  const int32_t *part;
  int n_parts;
} bm_bead_split;

static inline int bm_bead_split_covers(const bm_beads *b, bm_bead_split s) {
  return s.part && s.n_parts > 0 && s.part[s.n_parts] == b->n;
}
/* How many ranges, and range k: *i0..*i1. */
static inline int bm_bead_split_count(const bm_beads *b, bm_bead_split s, int chunk) {
  return bm_bead_split_covers(b, s) ? s.n_parts : (b->n + chunk - 1) / chunk;
}
static inline void bm_bead_split_range(const bm_beads *b, bm_bead_split s, int chunk, int k, int *i0,
                                       int *i1) {
  if (bm_bead_split_covers(b, s)) {
    *i0 = s.part[k], *i1 = s.part[k + 1];
  } else {
    *i0 = k * chunk;
    *i1 = (k + 1) * chunk < b->n ? (k + 1) * chunk : b->n;
  }
}

/* 0 on success, -1 when out of memory. */
int bm_beads_reserve(bm_beads *b, int cap);
/* Append one bead at rest state given; returns its index or -1 (no memory). */
int bm_beads_add(bm_beads *b, const double x[3], const double v[3], const double w[3],
                 double radius, double density, int material);
/* Reorder: the bead at index order[k] moves to index k, on threads. 0 or -1
 * (no memory). */
int bm_beads_permute(bm_beads *b, const int32_t *order, int threads);
/* The largest radius of the beads (0 for none), m, on threads. */
double bm_beads_largest_radius(const bm_beads *b, int threads);
void bm_beads_free(bm_beads *b);

#endif
