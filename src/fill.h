/* Internal: random non-overlapping fill of a box (random sequential addition
 * on a hash grid), clear of the beads already placed and of the walls. */
#ifndef BM_FILL_H
#define BM_FILL_H

#include "beadmill/beadmill.h"
#include "beads.h"
#include "rng.h"
#include "walls.h"

/* Add fill->count beads of the given material and density. Returns BM_OK, or
 * BM_ERR_SETUP naming beads.count when they do not fit, or BM_ERR_MEMORY. */
bm_error_code bm_fill_box(bm_beads *b, const bm_fill_def *fill, int material, double density,
                          const bm_wall *walls, int n_walls, bm_rng *rng, bm_error *err);

#endif
