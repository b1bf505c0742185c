/* Internal: velocity Verlet for translation and rotation of spheres (no
 * orientation is needed for spheres). */
#ifndef BM_INTEGRATE_H
#define BM_INTEGRATE_H

#include "engine/beads.h"

/* The threads take the beads of split (bm_bead_split). */

/* Half kick with the current forces, then drift by dt. Returns the largest
 * squared displacement since the last neighbour build, m^2. */
double bm_integrate_first_half(bm_beads *b, double dt, int threads, bm_bead_split split);
/* Second half kick with the new forces. Returns the lowest index of a bead
 * with a non-finite position or velocity, or -1. */
int bm_integrate_second_half(bm_beads *b, double dt, int threads, bm_bead_split split);

#endif
