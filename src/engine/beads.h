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

/* 0 on success, -1 when out of memory. */
int bm_beads_reserve(bm_beads *b, int cap);
/* Append one bead at rest state given; returns its index or -1 (no memory). */
int bm_beads_add(bm_beads *b, const double x[3], const double v[3], const double w[3],
                 double radius, double density, int material);
/* Reorder: the bead at index order[k] moves to index k, on threads. 0 or -1
 * (no memory). */
int bm_beads_permute(bm_beads *b, const int32_t *order, int threads);
void bm_beads_free(bm_beads *b);

#endif
