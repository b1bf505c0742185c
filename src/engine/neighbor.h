/* Internal: neighbour search. Linked cells give a half Verlet list (each pair
 * once, owner = the lower index) with a skin; it is rebuilt when a bead has
 * moved more than half the skin. The touching pairs carry their contact
 * state (tangential spring, last forces, event tracking), carried over to
 * the new list at every rebuild. The same list type holds bead-wall
 * candidates (other = wall index). */
#ifndef BM_NEIGHBOR_H
#define BM_NEIGHBOR_H

#include <stdint.h>

#include "engine/beads.h"

/* Onset data of a touching contact, for contact records: written at onset
 * (and the maxima while records are kept), in single precision. */
typedef struct bm_contact_track {
  double t_begin;     /* s, the onset step's time */
  float x_begin[3];   /* contact point at onset, m */
  float vn_begin, vt_begin, v_begin; /* m/s */
  float max_overlap;  /* m */
  float max_fn;       /* N */
} bm_contact_track;

/* The state a touching contact carries from step to step: its spring, and
 * the forces of the last step (the partner's share, and the contact's work
 * by the trapezoid rule, src/contact.h). 104 bytes; the partner's share
 * comes first, for the pass that sums the shares. */
typedef struct bm_contact_state {
  double fj[3];      /* force on the partner (bead or wall), N: minus the owner's */
  union {
    double tj[3];    /* bead-bead: torque on the partner, N m */
    double pw;       /* bead-wall: power of the wall's motion into the contact, W */
  };
  double ti[3];      /* torque on the owner, N m */
  double shear[3];   /* tangential spring, m */
  double work;       /* work of the contact forces on the relative motion since onset, J */
} bm_contact_state;

/* The states of the touching contacts of one part of the owners, in pair
 * order, so a step reads them and writes the next step's in one sweep. The
 * partners are apart from the states: the pass that sums the partners'
 * shares scans them, and reads only the states it needs (a state read by
 * another thread's core costs its writer a cache miss). */
typedef struct bm_state_stream {
  int32_t *other;          /* the partner: bead index (> owner) or wall index */
  bm_contact_state *cs;
  bm_contact_track *track; /* when tracking */
  int32_t n, cap;
  int32_t beyond;          /* written by a force pass: the first state whose partner
                              lies past the part's owners (where the later parts'
                              sums start reading), n if none */
} bm_state_stream;

/* A half list with a skin. Only the touching pairs (about one in eight)
 * have a state; it lives in per-part streams, not per pair, which keeps it
 * small and read in order. A part is a fixed range of owners, one thread's
 * share of the force loop: a thread only writes its own part's stream. */
typedef struct bm_pairlist {
  int n_owner;            /* beads */
  int owner_cap;          /* room in start */
  int32_t n, cap;         /* pairs */
  int32_t *start;         /* n_owner + 1 offsets: pairs of owner i are start[i]..start[i+1] */
  int32_t *other;         /* partner bead (> owner) or wall index, ascending per owner */
  uint8_t *touching;      /* 1 while in contact (overlap > 0): the pair has a state */
  int32_t *owner;         /* bead-bead lists: each pair's owner (the pair loop runs over
                             the pairs in one loop, not one per owner); the wall list
                             leaves it unset */
  int track;              /* the streams keep a bm_contact_track per contact */
  int n_parts;
  int32_t *part;          /* n_parts + 1 owner boundaries */
  bm_state_stream *cur;   /* per part: the state after the last force pass */
  bm_state_stream *next;  /* per part: written by the force pass, then swapped with cur */
  double *part_share;     /* per part: its share of the estimated work (the split's target) */
  double *part_time;      /* per part: seconds its force passes took since the split; the
                             next split moves work from the slower parts (bm_pairlist_set_parts) */
  int state_lost;         /* a stream could not grow (no memory): the physics is broken */
  double radius_all;      /* bead-bead lists: the radius of every bead when all have one
                             (the pair loop then needs no partner's radius), else 0; m */
  double inv_mass_all;    /* the same for the inverse mass, 1/kg */
} bm_pairlist;

/* Touching contacts by owner and then partner: what a rebuild carries over,
 * and what a checkpoint holds. Their states are either kept here (cs; a
 * checkpoint being read) or left where they lie, in the current streams of
 * the list they came from (src; a rebuild: no copy, and 8 bytes a contact). */
typedef struct bm_contact_set {
  int n_owner, owner_cap;
  int32_t n, cap;
  int32_t *start;         /* n_owner + 1 offsets */
  int32_t *other;         /* the partner, ascending per owner */
  int32_t *src;           /* without cs: the state's index in the concatenation of
                             from's current streams; ~index when the owner and the
                             partner were swapped (the state then turns) */
  const bm_pairlist *from;
  bm_contact_state *cs;   /* the states, when kept here, else NULL */
  bm_contact_track *track;/* with cs, when tracking */
} bm_contact_set;

typedef struct bm_cells {
  double lo[3];       /* grid origin, m */
  double size;        /* cell edge, m */
  int dim[3];
  int64_t n_cells, cap_cells;
  int32_t *cell_start; /* n_cells + 1 */
  int32_t *cell_beads; /* bead indices sorted by cell, ascending within a cell */
  double *cell_x, *cell_y, *cell_z, *cell_r; /* per entry of cell_beads: that bead's
                          x, y, z and radius, m (the scan reads them in order, a
                          vector of entries at a time) */
  int32_t *bead_cell;
  int n_beads_cap;
  int32_t *counts;     /* scratch: each thread's count of its beads per cell */
  int64_t counts_cap;
} bm_cells;

/* Whether the pair scan of bm_neighbor_build_beads runs its AVX-512 variant
 * (on x86-64 where the machine has AVX-512F and VL): 1 or 0. Both find the
 * same pairs. */
int bm_neighbor_scan_vector(void);

/* For tests: the scalar scan even where the vector one would run (1), or
 * the choice back to the machine (0). Not while a build runs. Returns
 * bm_neighbor_scan_vector() after. */
int bm_neighbor_scan_scalar(int scalar_only);

/* Build a new bead-bead list into out for cutoff r_i + r_j + skin, with
 * threads parts, carrying the state of the contacts in old (may be NULL).
 * Uses cells as scratch. track: keep bm_contact_track. 0, or -1 when out of
 * memory. */
int bm_neighbor_build_beads(const bm_beads *b, double skin, bm_cells *cells,
                            const bm_contact_set *old, bm_pairlist *out, int track, int threads);

/* Split the owners of l (built: start is set) into n_parts ranges of about
 * equal work, in multiples of block owners (the last takes the rest); the
 * streams are kept (n_parts cannot change while they hold states). The work
 * of an owner is estimated as BM_PART_COST_BEAD + its pairs +
 * BM_PART_COST_CONTACT x its contacts in old (may be NULL). The estimate is
 * not exact, and cores differ in speed, so the parts' shares of it follow
 * the measured times (part_time): a part that took longer than the mean
 * gets less, by at most BM_PART_SHARE_STEP a split. The results do not depend
 * on the split. 0 or -1. */
int bm_pairlist_set_parts(bm_pairlist *l, int n_parts, int block, int track,
                          const bm_contact_set *old);
#define BM_PART_COST_BEAD 2     /* in units of a pair's distance test */
#define BM_PART_COST_CONTACT 60 /* a contact's force evaluation */
#define BM_PART_SHARE_STEP 1.25 /* the most a share grows or shrinks a split */

/* Split l's owners into n_parts parts, its states moved into their streams
 * (as set_parts would split them, the touching pairs counted as contacts),
 * for another thread count. 0, or -1 when out of memory (the states are
 * then lost: state_lost is set). */
int bm_pairlist_resplit(bm_pairlist *l, int n_parts, int block);

/* Room for n states in a stream, tracks too when track. 0 or -1. */
int bm_stream_reserve(bm_state_stream *st, int32_t n, int track);

/* A force pass is done: the streams it wrote become the current ones. */
void bm_pairlist_swap_streams(bm_pairlist *l);

/* Give the pairs of out (just built) the state of the matching (owner,
 * other) contacts of old, and only those: they become the current streams.
 * old's states may lie in out's own current streams (old->from == out).
 * Returns how many matched, or -1 when out of memory. */
int64_t bm_pairlist_carry(const bm_contact_set *old, bm_pairlist *out, int threads);

/* Linked cells over the beads with cells no smaller than cutoff (also the
 * bead order by cell: cell_beads, ascending within a cell), on threads: the
 * same cells for any number. 0 or -1 (no memory). */
int bm_cells_build(const bm_beads *b, double cutoff, bm_cells *c, int threads);

/* The touching contacts of l, in pair order (what a rebuild carries), their
 * states left in l's streams (src), in parallel. 0 or -1. */
int bm_pairlist_compact(const bm_pairlist *l, bm_contact_set *out, int threads);

/* The contacts of old (states by src), renumbered for beads moved from
 * index i to new_index[i]: owners and (bead_partners) partners renumbered,
 * owner the lower index again (the state turned when the two swap),
 * partners ascending; on threads (the same set for any number). 0 or -1. */
int bm_contact_set_remap(const bm_contact_set *old, const int32_t *new_index, int bead_partners,
                         bm_contact_set *out, int threads);

/* Room for n contacts of n_owner owners: with their states when states
 * (and tracking when track), else with src. 0 or -1. */
int bm_contact_set_reserve(bm_contact_set *c, int n_owner, int32_t n, int states, int track);
void bm_contact_set_free(bm_contact_set *c);

/* Room for n pairs and n_owner owners. 0 or -1. */
int bm_pairlist_reserve(bm_pairlist *l, int n_owner, int32_t n);

/* A list built in chunks of BM_BUILD_CHUNK owners, in parallel: each chunk
 * collects its owners' entries in a buffer of its own (bm_chunk_room grows
 * it) and their counts in l->start[i + 1]; bm_pairlist_gather then sums the
 * counts and copies the chunks into place in owner order, so the list is the
 * same for any number of threads, and frees the buffers (buf too). failed: a
 * chunk ran out of memory. 0 or -1. */
#define BM_BUILD_CHUNK 1024
int bm_pairlist_gather(bm_pairlist *l, int n_owner, int32_t **buf, int failed, int threads);
/* Room for need more entries after used in *mine (capacity *cap); frees it
 * and returns NULL when out of memory. */
int32_t *bm_chunk_room(int32_t *mine, int32_t *cap, int32_t used, int32_t need);
void bm_pairlist_free(bm_pairlist *l);
void bm_cells_free(bm_cells *c);

/* Reference O(N^2) search: all pairs i < j with d_ij < r_i + r_j + extra, as
 * (i, j) in ascending order. Returns the count; *pairs is malloc'ed (2 per pair). */
int64_t bm_neighbor_brute_force(const bm_beads *b, double extra, int32_t **pairs);

#endif
