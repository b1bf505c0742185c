/* Internal: random non-overlapping fill of a box (random sequential addition
 * on a hash grid), clear of the beads already placed and of the walls. */
#ifndef BM_FILL_H
#define BM_FILL_H

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "engine/beads.h"
#include "core/rng.h"
#include "mill/walls.h"

/* Add fill->count beads of the given material and density. Returns BM_OK, or
 * BM_ERR_SETUP naming beads.count when they do not fit, or BM_ERR_MEMORY. */
bm_error_code bm_fill_box(bm_beads *b, const bm_fill_def *fill, int material, double density,
                          const bm_wall *walls, int n_walls, bm_rng *rng, bm_error *err);

/* Fill the mill's free volume: the sites of a face-centred cubic lattice
 * (nearest-neighbour distance 1.02 d of the largest bead, each site jittered by
 * up to 0.005 d; sizes mixed at random over the sites) that
 * are clear of every wall, lowest first along gravity, count of them (from
 * fill->count or the bulk volume). BM_ERR_SETUP naming the key when they do
 * not fit. *count_out: the beads placed. */
bm_error_code bm_fill_mill(bm_beads *b, const bm_fill_def *fill, int material, double density,
                           const bm_wall *walls, int n_walls, const bm_frame *frame,
                           const bm_mill_def *mill, const double gravity[3], bm_rng *rng,
                           bm_error *err);

/* The most beads one fill places (100 million: tens of GB); a bulk volume
 * that gives more is refused by the fills, and the counts below stop at one
 * more, so that they and their sum stay ints. */
#define BM_FILL_MAX_BEADS 100000000

/* The size classes of a fill: diameters and bead counts (one class without
 * sizes: fill->count, or round(V_bulk phi / V_bead); with sizes, the volume
 * shares split the bulk volume, or the count by number). Returns the number
 * of classes. */
int bm_fill_classes(const bm_fill_def *fill, double diameter[BM_MAX_SIZES], int count[BM_MAX_SIZES]);
/* All beads of a fill. */
int bm_fill_count(const bm_fill_def *fill);

#endif
