/* beadmill collision statistics (docs/model.md, "Collision statistics"): what a collision
 * event is (its kind, its record), the energy spectra, the time-series rows
 * of the sample intervals, the summary of the measured window, and the
 * batch-means error estimate. The plain data and the functions that need no
 * simulation; a simulation's own figures are read through the accessors in
 * sim.h (bm_sim_collision_summary, bm_sim_stats_rows, bm_sim_spectra,
 * bm_sim_take_contact_records, ...). */
#ifndef BEADMILL_STATISTICS_H
#define BEADMILL_STATISTICS_H

#include "beadmill/export.h"

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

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

/* The impact-energy thresholds of the E_w shares: bm_above_edge(k) =
 * 1e-8 J x 10^k, k < BM_N_ABOVE (1e-8 to 1e-4 J), the range of a
 * millimetre bead's impacts at 0.01 to 10 m/s. */
#define BM_N_ABOVE 5
double bm_above_edge(int k);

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
  double chamber_force_n[3];       /* mean force of the beads on the chamber wall and lids */
  double impact_above_j[BM_N_ABOVE]; /* sum of 1/2 m v^2 of the events with it >= bm_above_edge(k) */
} bm_stats_row;

/* The measured window and what was measured in it. With a fixed warm-up
 * the window is the whole intervals after it; with statistics.warmup_s: auto
 * its start is found from the run's own E_w series by MSER-5
 * (bm_mser_truncation), and the run is steady when that start lies in the
 * first half of the series, the window's batch means are uncorrelated and
 * the window shows no trend larger than the drift tolerance (bm_trend_test). */
typedef struct bm_collision_summary {
  double warmup_s;        /* the window starts here */
  int warmup_auto;        /* 1: warmup_s found by MSER-5; 0: given */
  int steady;             /* 1: warm-up found in the first half, batch means
                             uncorrelated and no trend left (bm_trend_test); 0: not (yet) */
  int steady_seen;        /* auto: a check at a block's end found the run steady; the
                             per-bead sums (and a run's probes) count from that check on */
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
  double batch_lag1;         /* lag-1 autocorrelation of the E_w batch means (NaN: < 3 batches) */
  int batches_uncorrelated;  /* 1: batch_lag1 <= 1 / sqrt(batches) */
  double e_w_rel_error;      /* e_w_stderr / e_w */
  double e_w_drift;          /* E_w's change across the window, relative (bm_trend_test) */
  double e_w_drift_t;        /* its t statistic */
  int e_w_trend;             /* 1: a significant drift larger than the drift tolerance */
  double drift_tolerance;    /* that tolerance: statistics.target_rel_error, or 0.03 without */
  double min_impact_energy_j;  /* events below this were not counted (0: all counted) */
  double e_w_share_above[BM_N_ABOVE]; /* share of E_w from events >= bm_above_edge(k) */
} bm_collision_summary;

/* Mean of x[0..n) and its standard error by batch means: the series is cut
 * into `batches` equal consecutive batches (the first n % batches values are
 * left out), and the error is the standard deviation of the batch means over
 * sqrt(batches). Needs batches >= 2 and n >= batches; else the error is NaN.
 * Returns the batches used. */
int bm_batch_means(const double *x, int n, int batches, double *mean, double *stderr_out);

/* Batch means with batches long enough to be uncorrelated: of 30, 20, 15
 * and 10 batches (as many as the series allows, n >= 2 per batch), the most
 * whose lag-1 autocorrelation r1 is at most 1 / sqrt(batches) (one
 * standard error of r1 for uncorrelated batches), else 10 (or fewer for a short series) with
 * *uncorrelated 0. *lag1 receives r1 (NaN with fewer than 3 batches).
 * Returns the batches used (0: n < 2, error NaN). */
int bm_batch_means_uncorrelated(const double *x, int n, double *mean, double *stderr_out,
                                double *lag1, int *uncorrelated);

/* The two-sided 95 % quantile of Student's t with dof degrees of freedom
 * (1 to 30 from the table; above 30, 1.96 + 2.4 / dof); NaN for dof < 1. */
double bm_student_t975(int dof);

/* A trend left in the window: the least-squares line through the means of
 * `batches` equal batches of x[0..n) (the first n % batches values left out,
 * as in bm_batch_means), its change across the window relative to the mean
 * (*drift; -0.1: E_w falls by 10 % from the window's start to its end) and
 * its t statistic (*t: the slope over its standard error from the residuals,
 * batches - 2 degrees of freedom). Returns 1 when the trend is both
 * significant (|t| > bm_student_t975(batches - 2)) and larger than
 * `tolerance` (|drift| > tolerance), else 0 (also with batches < 3, *drift
 * and *t NaN). MSER's truncation alone can end a slow decay's warm-up too
 * early in a short series (a window of 10 batches falling by 20 % passed it);
 * this test catches that. */
int bm_trend_test(const double *x, int n, int batches, double tolerance, double *drift, double *t);

/* The batch size of MSER-5, in sample intervals. */
#define BM_MSER_BATCH 5

/* MSER-m (White 1997, "An effective truncation heuristic for bias reduction
 * in simulation output"; m = batch, MSER-5 with 5): the series x[0..n) is
 * cut into batches of `batch` values (an incomplete last batch left out);
 * the truncation d (in batches) minimises the marginal standard error
 * sum_{j>=d} (y_j - mean_d)^2 / (k - d)^2 over the k batch means y_j, for
 * d from 0 to k - 5 (at least five batches kept). Returns d x batch, the
 * values to leave out; *steady (may be NULL) is 1 when k >= 10 and d <= k / 2
 * (a truncation in the second half says the series is still trending), else 0.
 * Returns 0 with *steady 0 when n < 10 batches. */
int bm_mser_truncation(const double *x, int n, int batch, int *steady);

/* One agitator part's wear over the window (docs/outputs.md, "Wear"):
 * impact energy at the onsets (as E_w counts it) and tangential work
 * -(F_t . v_t) dt of its contacts, as powers and per unit area. */
typedef struct bm_wear_part_summary {
  char name[32];             /* shaft, pin1.., disc1.. */
  const char *kind;          /* "shaft", "pin", "disc" */
  double area_m2;            /* its surface */
  double onsets_per_s;
  double impact_power_w, tangential_power_w;
  double impact_w_m2_mean, impact_w_m2_max;         /* over its bins, the mean = power / area */
  double tangential_w_m2_mean, tangential_w_m2_max;
} bm_wear_part_summary;

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
