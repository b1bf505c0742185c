/* beadmill collision statistics (MODEL.md section 5): what a collision
 * event is (its kind, its record), the energy spectra, the time-series rows
 * of the sample intervals, the summary of the measured window, and the
 * batch-means error estimate. The plain data and the functions that need no
 * simulation; a simulation's own figures are read through the accessors in
 * sim.h (bm_sim_collision_summary, bm_sim_stats_rows, bm_sim_spectra,
 * bm_sim_take_contact_records, ...). */
#ifndef BEADMILL_STATISTICS_H
#define BEADMILL_STATISTICS_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------- collision events */

/* What a bead touches in a collision event. */
typedef enum bm_event_kind {
  BM_EVENT_BEAD = 0, /* another bead */
  BM_EVENT_CHAMBER,  /* the chamber's cylindrical wall */
  BM_EVENT_LID,      /* the front or the back lid */
  BM_EVENT_SHAFT,
  BM_EVENT_PIN,
  BM_EVENT_DISC,
  BM_EVENT_PLANE,    /* a plane wall of the scene */
  BM_N_EVENT_KINDS
} bm_event_kind;

/* "bead", "chamber", "lid", "shaft", "pin", "disc", "plane". */
const char *bm_event_kind_name(bm_event_kind kind);

/* One finished contact (kept when bm_sim_def.record_contacts is set): a
 * collision event from its onset (the first step with an overlap) to its end.
 * Speeds are of bead a relative to b (or to the wall's moving surface): the
 * normal part at the contact point (positive approaching), the tangential
 * slip at the contact point, and the whole relative velocity of the centres
 * (v_begin, for the impact energy). */
typedef struct bm_contact_record {
  int32_t a;            /* bead id */
  int32_t b;            /* bead id, or -1 - wall index for a wall */
  int32_t kind;         /* bm_event_kind */
  double t_begin_s, t_end_s;
  double x_begin_m[3];  /* contact point at onset */
  double mass_a_kg, mass_b_kg;  /* mass_b 0 for a wall */
  double max_overlap_m;
  double max_normal_force_n;
  double vn_begin_m_s, vt_begin_m_s, v_begin_m_s;
  double vn_end_m_s, vt_end_m_s;
  double dissipated_j;  /* mechanical energy the contact took out of the beads */
} bm_contact_record;

/* ------------------------------------------------- collision statistics */

/* Kept in every run (not while settling), whether or not records are. An
 * event is a new contact; its impact energy is E = 1/2 m v^2 (seed Eq. 9) with
 * v the relative speed of the centres at onset (or its normal part, for the
 * "normal" variant) and m the bead's mass against a wall, 2 m1 m2 / (m1 + m2)
 * against a bead (the bead's mass for equal beads). The stress energy of
 * Kwade's model is SE = d^3 rho v^2 = (6 / pi) m v^2. The dissipated energy
 * of a contact is the work its forces did on the relative motion, counted
 * when it ends. */

#define BM_SPECTRUM_BINS 80        /* 5 log bins per decade, */
#define BM_SPECTRUM_MIN_J 1e-16    /* from 1e-16 J to 1 J; the end bins take
                                      everything beyond */
#define BM_SPECTRUM_PER_DECADE 5

typedef enum bm_spectrum_quantity {
  BM_SPECTRUM_IMPACT = 0,   /* 1/2 m v^2, J */
  BM_SPECTRUM_IMPACT_NORMAL,/* 1/2 m vn^2, J */
  BM_SPECTRUM_STRESS,       /* SE = (6 / pi) m v^2, J */
  BM_SPECTRUM_DISSIPATED,   /* per finished contact, J */
  BM_N_SPECTRA
} bm_spectrum_quantity;

/* Lower edge of spectrum bin k (bin k holds [edge(k), edge(k + 1))), J. */
double bm_spectrum_edge(int k);
/* The bin of energy e (the end bins for e beyond the range or <= 0). */
int bm_spectrum_bin(double e);

/* One sample interval of the run. Sums are over the events of the interval;
 * means are over its steps. */
typedef struct bm_stats_row {
  double t_end_s, duration_s;                /* the interval's end and length, s */
  double kinetic_j;                          /* translational + rotational, at t_end */
  int64_t events[BM_N_EVENT_KINDS];          /* onsets */
  double impact_j[BM_N_EVENT_KINDS];         /* sum of 1/2 m v^2 */
  double impact_normal_j[BM_N_EVENT_KINDS];  /* sum of 1/2 m vn^2 */
  double dissipated_j[BM_N_EVENT_KINDS];     /* contacts that ended */
  double torque_nm;      /* mean torque the agitator needs (against the beads) */
  double power_w;        /* mean of torque x omega */
  double drag_power_w;   /* mean power of the slurry's drag on the beads */
} bm_stats_row;

/* The measured window and what was measured in it. */
typedef struct bm_collision_summary {
  double warmup_s;        /* the window starts here */
  double measured_s;      /* its length t_s (0: the run ended in the warm-up) */
  int rows;               /* sample intervals in it */
  double sample_mass_kg;  /* W */
  int64_t events[BM_N_EVENT_KINDS];
  double impact_j[BM_N_EVENT_KINDS], impact_normal_j[BM_N_EVENT_KINDS];
  double dissipated_j[BM_N_EVENT_KINDS];
  /* E_w = sum E / (W t_s), J/(kg s), with the standard error of batch means;
   * NaN without a window or with W = 0 */
  double e_w, e_w_stderr, e_w_normal, e_w_normal_stderr;
  double e_w_kind[BM_N_EVENT_KINDS];
  /* E_w over the first and the second half of the window's full intervals:
   * in a steady run their difference has a standard deviation of about
   * 2 e_w_stderr; a larger drift says the run is not steady yet */
  double e_w_first_half, e_w_second_half;
  double impact_power_w;  /* sum E / t_s, the same without W */
  double torque_nm, torque_stderr_nm;
  double power_w, power_stderr_w;
  double drag_power_w;
  double chamber_force_n[3]; /* mean force of the beads on the chamber wall and lids */
  int batches;               /* batches of the error estimates */
} bm_collision_summary;

/* Mean of x[0..n) and its standard error by batch means: the series is cut
 * into `batches` equal consecutive batches (the first n % batches values are
 * left out), and the error is the standard deviation of the batch means over
 * sqrt(batches). Needs batches >= 2 and n >= batches; else the error is NaN.
 * Returns the batches used. */
int bm_batch_means(const double *x, int n, int batches, double *mean, double *stderr_out);

#ifdef __cplusplus
}
#endif
#endif
