/* Internal: velocity Verlet for translation and rotation of spheres (no
 * orientation is needed for spheres). */
#ifndef BM_INTEGRATE_H
#define BM_INTEGRATE_H

#include "engine/beads.h"

/* The threads take the beads of split (bm_bead_split). */

/* Half kick with the current forces, then drift by dt. Returns 1 when a
 * bead's squared displacement since the last neighbour build exceeds
 * limit2 (m^2), else 0. */
int bm_integrate_first_half(bm_beads *b, double dt, double limit2, int threads, bm_bead_split split);
/* Second half kick with the new forces. Returns the lowest index of a bead
 * with a non-finite position or velocity, or -1. */
int bm_integrate_second_half(bm_beads *b, double dt, int threads, bm_bead_split split);
/* bm_integrate_second_half of one step and bm_integrate_first_half of the
 * next in one pass over the beads (the same results; the beads' arrays read
 * once, not twice). Returns the lowest index of a bead with a non-finite
 * position or velocity after the second kick, or -1; where there is one, the
 * run is broken, and some beads may have had the next step's half too.
 * *over: the first half's result. */
int bm_integrate_between(bm_beads *b, double dt, double limit2, int threads, bm_bead_split split,
                         int *over);

/* For benchmarks and tests: each step's two half kicks in passes of their
 * own (1), not joined by bm_integrate_between, or the choice back to the
 * step (0); the same results. Not while a step runs. The step asks
 * bm_integrate_kicks_split. */
void bm_integrate_split_kicks(int split);
int bm_integrate_kicks_split(void);

#endif
