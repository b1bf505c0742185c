/* Internal: collision events and their statistics (MODEL.md section 5).
 *
 * The force loops push the onsets and ends of contacts into per-thread
 * buffers; after the loops the buffers are merged and sorted by pair, and the
 * statistics are summed in that order (the threads share the spectra and the
 * beads, each sum keeps the order), so every figure is the same for any
 * thread count. Sums over time go into sample intervals (time-series
 * rows); the spectra count the events of the measured window. */
#ifndef BM_EVENTS_H
#define BM_EVENTS_H

#include <stddef.h>

#include "beadmill/statistics.h"

/* An onset or an end, as the force loop sees it. */
typedef struct bm_event_item {
  int32_t a, b;      /* bead index; partner bead index or -1 - wall (the sort key) */
  int32_t kind;      /* bm_event_kind */
  int32_t end;       /* 0: onset, 1: end */
  double mass;       /* onset: m of E = 1/2 m v^2, kg */
  double v, vn;      /* onset: relative speed of the centres, normal approach speed, m/s */
  double dissipated; /* end: J */
} bm_event_item;

/* A thread's buffers, each on cache lines of its own (64 bytes, the array
 * aligned to them): a push writes n, and two threads' counts on one line
 * made every push a cache miss on the other core. */
typedef struct bm_item_buffer {
  _Alignas(64) bm_event_item *e;
  size_t n, cap;
} bm_item_buffer;

typedef struct bm_record_buffer {
  _Alignas(64) bm_contact_record *r;
  size_t n, cap;
} bm_record_buffer;

/* The statistics of a run: fixed-size, so a checkpoint saves it whole (the
 * rows apart). */
typedef struct bm_stats {
  int64_t steps_per_row;   /* sample interval in steps */
  int64_t window_step;     /* events of later steps are in the window */
  double window_time;      /* s, the window's start */
  double drag_work_start;  /* J, total drag work at the interval's start */
  double sample_mass;      /* W, kg */
  bm_stats_row row;        /* the interval under way: sums, and integrals over time
                              in torque_nm, power_w (N m s, J) */
  double row_force[3];     /* integral of the chamber force over the interval, N s */
  double last_torque, last_power, last_force[3]; /* the last step's, for the trapezoid rule */
  int64_t row_steps;
  double window_force[3];  /* integral over the window's finished rows, N s */
  int64_t spectra[BM_N_EVENT_KINDS][BM_N_SPECTRA][BM_SPECTRUM_BINS];
  int64_t lost_items;      /* pushes that failed (no memory): figures are then short */
  double min_energy;       /* J: onsets below it are not counted (spectra apart) */
  int32_t auto_window;     /* 1: the window is found from the rows (MSER-5); the spectra
                              are kept per block of BM_MSER_BATCH rows */
  int32_t steady_seen;     /* auto: the per-bead sums count from the first steady check */
  int64_t last_step;       /* the step last counted */
} bm_stats;

/* The spectra of one block of BM_MSER_BATCH rows (auto window). */
typedef int32_t bm_spectra_block[BM_N_EVENT_KINDS][BM_N_SPECTRA][BM_SPECTRUM_BINS];

typedef struct bm_events {
  int n_threads;
  bm_item_buffer *items;        /* per thread, filled during a step */
  bm_record_buffer *records;    /* per thread, when records are kept */
  bm_item_buffer merged;        /* scratch */
  struct bm_item_key *keys;     /* scratch: 2 per merged item, for sorting them */
  size_t keys_cap;
  bm_record_buffer done;        /* merged records, waiting to be taken */
  bm_stats stats;
  bm_stats_row *rows;           /* finished intervals */
  int n_rows, cap_rows;
  /* per bead, in the beads' order (bm_events_permute_beads when they are
   * sorted; the events, counted in bead order, then add up in order in
   * memory), over the window: events (a bead-bead event counts half to each
   * bead) and impact energy (shared the same way), J */
  int n_beads;
  double *bead_events, *bead_energy;
  bm_spectra_block *blocks;     /* auto window: per block of rows, the block under way included */
  int n_blocks, cap_blocks;
  double drift_tolerance;       /* relative; a window's trend above it is not steady (from the
                                   definition, not checkpointed: bm_trend_test) */
  int64_t window_spectra[BM_N_EVENT_KINDS][BM_N_SPECTRA][BM_SPECTRUM_BINS]; /* scratch */
} bm_events;

int bm_events_init(bm_events *e, int n_threads);
void bm_events_free(bm_events *e);

/* From inside a force loop, by thread `thread`. A failed push loses the item,
 * never the run (counted in stats.lost_items). */
void bm_events_push(bm_events *e, int thread, const bm_event_item *item);
void bm_events_push_record(bm_events *e, int thread, const bm_contact_record *r);

/* Start the statistics afresh: intervals of steps_per_row, window after
 * window_step (auto_window: found from the rows instead), sample mass W,
 * onsets below min_energy J not counted. */
void bm_events_reset(bm_events *e, int64_t steps_per_row, int64_t window_step, double dt,
                     double sample_mass, int auto_window, double min_energy);

/* The blocks of spectra to hold n blocks (the checkpoint's reader). 0 or -1. */
int bm_events_reserve_blocks(bm_events *e, int n);

/* After a step's force loops: merge and count its events (step = the step
 * just taken) on threads (the same figures for any number), and add the
 * step's integrals of torque (N m), power (W) and chamber force (N) by the
 * trapezoid rule with the last step's values. */
int bm_events_step(bm_events *e, int64_t step, double dt, double torque, double power,
                   const double chamber_force[3], int threads);

/* Room for the per-bead sums of n beads (zeroed). 0 or -1. */
int bm_events_alloc_beads(bm_events *e, int n);

/* The beads were reordered (bead k is the old bead order[k]): the per-bead
 * sums follow. 0 or -1 (no memory). */
int bm_events_permute_beads(bm_events *e, const int32_t *order, int threads);

/* Whether the interval ends with this step; then close it with the state at
 * its end. */
int bm_events_row_due(const bm_events *e, int64_t step);
int bm_events_close_row(bm_events *e, double t_end, double kinetic, double drag_work);
/* The interval under way as such a row (means so far): 1, or 0 when none. */
int bm_events_partial_row(const bm_events *e, double t_end, double kinetic, double drag_work,
                          bm_stats_row *row);

/* The window's figures, with the interval under way counted in. */
void bm_events_summary(const bm_events *e, bm_collision_summary *out);

/* The window's spectra [kind][quantity][bin]: the fixed window's, or the
 * auto window's summed from its blocks into e->window_spectra. */
const int64_t *bm_events_spectra(bm_events *e);

/* The auto window's first block of rows (0 for a fixed window). */
int bm_events_window_block(const bm_events *e);

#endif
