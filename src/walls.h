/* Internal: analytic walls. Each wall part is a primitive with a signed
 * distance (positive on the beads' side) and an outward normal; contact with a
 * bead uses the same kernel as bead-bead contact with R* = r, m* = m. */
#ifndef BM_WALLS_H
#define BM_WALLS_H

#include "beadmill/beadmill.h"
#include "neighbor.h"
#include "vec.h"

struct bm_sim;

typedef enum bm_wall_kind { BM_WALL_PLANE = 0 } bm_wall_kind;

typedef struct bm_wall {
  bm_wall_kind kind;
  char name[BM_NAME_MAX];
  int material;
  double point[3];  /* plane: a point on it, m */
  double normal[3]; /* plane: unit normal towards the beads */
} bm_wall;

/* Signed distance from x to the wall surface, m, and the unit normal pointing
 * from the surface towards x. */
static inline double bm_wall_distance(const bm_wall *w, const double x[3], double nrm[3]) {
  /* only planes so far */
  double d[3] = {x[0] - w->point[0], x[1] - w->point[1], x[2] - w->point[2]};
  nrm[0] = w->normal[0];
  nrm[1] = w->normal[1];
  nrm[2] = w->normal[2];
  return bm_dot(d, w->normal);
}

/* Candidate walls of each bead: distance < r + skin. Contact state carried
 * from old. 0 or -1 (no memory). */
int bm_walls_build_candidates(const bm_wall *walls, int n_walls, const bm_beads *b,
                              double skin, const bm_pairlist *old, bm_pairlist *out,
                              int track, int threads);

/* Bead-wall forces of one step, added to f and t; flags escaped beads. */
void bm_walls_forces(struct bm_sim *s);

#endif
