/* Internal: the contact passes' inputs (bm_contact_pass) and the bead-bead
 * pair loop. The law is src/engine/contact_law.h, a contact's life
 * src/engine/contact_life.h; the wall pass is src/mill/walls.h. */
#ifndef BM_CONTACT_H
#define BM_CONTACT_H

#include "core/vec.h"
#include "engine/beads.h"
#include "engine/contact_law.h"
#include "engine/contact_life.h"
#include "engine/material.h"
#include "engine/neighbor.h"
#include "stats/events.h"

/* What a contact pass (bead pairs, or walls) reads and writes; the
 * simulation module fills it in before each pass. */
typedef struct bm_contact_pass {
  bm_beads *beads;             /* x, v, w, radius, inv_mass, material, id read; f and t
                                  summed into (the body forces preset them) */
  bm_pairlist *pairs;          /* the pass's list: its touching flags and state streams */
  const bm_materials *mat;     /* the contact constants of each pair of materials */
  const bm_contact_law *law;
  bm_events *events;           /* onset and end events, records (per thread) */
  double time;                 /* s, this step's */
  double dt;                   /* s, the step */
  double max_overlap_fraction; /* overlap, of the smaller radius, reported as too large */
  int threads;
  int stats;                   /* count collision events */
  int records;                 /* keep a bm_contact_record per ended contact */
  /* The report of the first too large overlap, unless one is set already
   * (*overlap_bead >= 0): the bead (lowest index), its partner with the
   * largest overlap (bead index, or -1 - wall) and that overlap, m. */
  int *overlap_bead, *overlap_other;
  double *overlap_value;
} bm_contact_pass;

/* The life context of one thread of a pass. */
static inline bm_contact_life bm_contact_pass_life(const bm_contact_pass *p, int thread) {
  return (bm_contact_life){.events = p->events, .thread = thread, .stats = p->stats,
                           .records = p->records, .time = p->time, .h = p->dt};
}

/* A touching bead-bead pair of the batch being computed: owner, partner,
 * pair index, and its state's index in the part's current stream (-1: new). */
typedef struct bm_contact_job {
  int32_t i, j, p, old;
} bm_contact_job;

/* A thread's batch scratch (grown by that thread only): the jobs, and the
 * kernel's columns (src/engine/contact_batch.h), cap values each. */
typedef struct bm_contact_batch {
  bm_contact_job *job;
  double *col;
  int32_t cap;
} bm_contact_batch;

#define BM_CONTACT_CHUNK 128 /* owners per batch */

/* Bead-bead forces of one step over pass->pairs (the bead list): every listed
 * pair, own sums into f and t (which the body forces have preset), the
 * partners' shares summed afterwards. batch: one scratch per thread
 * (pass->threads of them). */
void bm_contact_beads(const bm_contact_pass *pass, bm_contact_batch *batch);

/* For benchmarks and tests: bm_contact_beads' loop and kernel for beads of
 * several radii and masses even where every bead has one (1), or the choice
 * back to the list (0). Both give the same results. Not while a pass runs. */
void bm_contact_any_radius(int any);

/* For benchmarks and tests: the pair loop without its prefetch of the
 * partners' motion (1), or with it (0, the default). Same results. Not while
 * a pass runs. */
void bm_contact_no_prefetch(int none);

#endif
