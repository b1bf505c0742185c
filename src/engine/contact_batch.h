/* Internal: the bead-bead contact kernel over a batch of touching pairs, in
 * columns (one array per quantity), so that the compiler turns it into
 * vector code (AVX-512: 8 contacts at once). Same arithmetic, in the same
 * order, as one contact at a time: results are bit for bit those of the
 * scalar kernel (src/engine/contact_law.h). */
#ifndef BM_CONTACT_BATCH_H
#define BM_CONTACT_BATCH_H

#include <stdint.h>

#include "engine/contact_law.h"
#include "engine/contact_life.h"

/* Columns of a batch: what the scan fills in (the pair's geometry, the two
 * beads' motion, the old state, the pair's material), then what the kernel
 * gives back. Each column holds cap values. */
enum {
  BM_BC_D0, BM_BC_D1, BM_BC_D2,        /* centre of j minus centre of i, m */
  BM_BC_RI, BM_BC_RJ,                   /* radii, m */
  BM_BC_IMI, BM_BC_IMJ,                 /* inverse masses, 1/kg */
  BM_BC_DV0, BM_BC_DV1, BM_BC_DV2,     /* velocity of i minus j's, m/s */
  BM_BC_WI0, BM_BC_WI1, BM_BC_WI2, BM_BC_WJ0, BM_BC_WJ1, BM_BC_WJ2, /* rad/s */
  BM_BC_WAS,                            /* 1: touching last step too, 0: new */
  BM_BC_S0, BM_BC_S1, BM_BC_S2,         /* spring: in old, out new, m */
  BM_BC_FJ0, BM_BC_FJ1, BM_BC_FJ2,      /* partner's force: in old, out new, N */
  BM_BC_TI0, BM_BC_TI1, BM_BC_TI2,      /* owner's torque: in old, out new, N m */
  BM_BC_TJ0, BM_BC_TJ1, BM_BC_TJ2,      /* partner's torque: in old, out new, N m */
  BM_BC_WORK,                           /* work since onset: in old, out new, J */
  BM_BC_YSTAR, BM_BC_GSTAR, BM_BC_GN, BM_BC_GT, BM_BC_DAMP, BM_BC_MU, BM_BC_MUR, /* bm_pair_props,
                                           unless one pair's props hold for all */
  BM_BC_NN0, BM_BC_NN1, BM_BC_NN2,      /* out: unit normal i to j */
  BM_BC_FN, BM_BC_VN, BM_BC_VT2,        /* out: bm_contact_out's */
  BM_BC_DELTA, BM_BC_LA, BM_BC_MSTAR,   /* out: overlap, owner's lever arm, m* */
  BM_BC_COLUMNS
};

/* The kernel on contacts 0..n-1 of columns col (column c at col + c cap),
 * the pair props of every contact *uniform, or (NULL) each its own columns';
 * with uniform, same: NULL, or every bead's radius (m) and inverse mass
 * (1/kg), whose columns are then not read.
 * Hidden by name: GCC 12 gives a target_clones function's dispatcher default
 * visibility whatever the shared library's preset. */
#if defined(__GNUC__)
__attribute__((visibility("hidden")))
#endif
void bm_contact_batch_eval(const bm_contact_law *law, const bm_pair_props *uniform, const double same[2],
                           int n, int32_t cap, double *col);

#endif
