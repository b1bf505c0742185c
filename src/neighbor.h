/* Internal: neighbour search. Linked cells give a half Verlet list (each pair
 * once, owner = the lower index) with a skin; it is rebuilt when a bead has
 * moved more than half the skin. Each listed pair carries its contact state
 * (tangential spring, touching flag, event tracking), carried over from the
 * previous list at every rebuild. The same list type holds bead-wall
 * candidates (other = wall index). */
#ifndef BM_NEIGHBOR_H
#define BM_NEIGHBOR_H

#include <stdint.h>

#include "beads.h"

/* Onset data of a touching contact, for contact records: written at onset
 * (and the maxima while records are kept), in single precision. */
typedef struct bm_contact_track {
  double t_begin;     /* s, the onset step's time */
  float x_begin[3];   /* contact point at onset, m */
  float vn_begin, vt_begin, v_begin; /* m/s */
  float max_overlap;  /* m */
  float max_fn;       /* N */
} bm_contact_track;

/* The state a listed pair carries: its spring, and the forces of the last
 * step it touched (the partner's share, and the contact's work by the
 * trapezoid rule, src/contact.h). One block per pair, 104 bytes, so a
 * contact's evaluation reads two cache lines, not five arrays. */
typedef struct bm_contact_state {
  double shear[3];   /* tangential spring, m (0 while not touching) */
  double fj[3];      /* force on the partner (bead or wall), N: minus the owner's */
  double ti[3];      /* torque on the owner, N m */
  union {
    double tj[3];    /* bead-bead: torque on the partner, N m */
    double pw;       /* bead-wall: power of the wall's motion into the contact, W */
  };
  double work;       /* work of the contact forces on the relative motion since onset, J */
} bm_contact_state;

typedef struct bm_pairlist {
  int n_owner;            /* beads */
  int owner_cap;          /* room in start (and rstart) */
  int32_t n, cap;         /* pairs */
  int32_t *start;         /* n_owner + 1 offsets: pairs of owner i are start[i]..start[i+1] */
  int32_t *other;         /* partner bead (> owner) or wall index, ascending per owner */
  uint8_t *touching;      /* 1 while in contact (overlap > 0) */
  bm_contact_state *cs;   /* per pair: its contact state (one block, read together) */
  bm_contact_track *track;/* per pair when tracking, else NULL */
} bm_pairlist;

typedef struct bm_cells {
  double lo[3];       /* grid origin, m */
  double size;        /* cell edge, m */
  int dim[3];
  int64_t n_cells, cap_cells;
  int32_t *cell_start; /* n_cells + 1 */
  int32_t *cell_beads; /* bead indices sorted by cell, ascending within a cell */
  int32_t *bead_cell;
  int n_beads_cap;
} bm_cells;

/* Build a new bead-bead list into out for cutoff r_i + r_j + skin, keeping
 * contact state from old (may be empty). Uses cells as scratch. track: keep
 * bm_contact_track. Returns 0, or -1 when out of memory. */
int bm_neighbor_build_beads(const bm_beads *b, double skin, bm_cells *cells,
                            const bm_pairlist *old, bm_pairlist *out, int track, int threads);

/* Carry the contact state of matching (owner, other) pairs from old to out. */
void bm_pairlist_carry(const bm_pairlist *old, bm_pairlist *out, int threads);

/* Linked cells over the beads with cells no smaller than cutoff (also the
 * bead order by cell: cell_beads). 0 or -1 (no memory). */
int bm_cells_build(const bm_beads *b, double cutoff, bm_cells *c);

/* The touching contacts of old, renumbered for beads moved from index i to
 * new_index[i]: owners and (bead_partners) partners renumbered, owner the
 * lower index again (the spring turned when the two swap), partners
 * ascending. out serves as `old` for the next build. 0 or -1. */
int bm_pairlist_remap(const bm_pairlist *old, const int32_t *new_index, int bead_partners,
                      bm_pairlist *out);

/* The touching pairs of old, in the same order (what a rebuild carries), in
 * parallel; the same as bm_pairlist_remap with the identity. 0 or -1. */
int bm_pairlist_compact(const bm_pairlist *old, bm_pairlist *out, int threads);

/* Reserve room for n pairs and n_owner owners (and their tracking when
 * track). 0 or -1. */
int bm_pairlist_reserve(bm_pairlist *l, int n_owner, int32_t n, int track);
void bm_pairlist_free(bm_pairlist *l);
void bm_cells_free(bm_cells *c);

/* Reference O(N^2) search: all pairs i < j with d_ij < r_i + r_j + extra, as
 * (i, j) in ascending order. Returns the count; *pairs is malloc'ed (2 per pair). */
int64_t bm_neighbor_brute_force(const bm_beads *b, double extra, int32_t **pairs);

#endif
