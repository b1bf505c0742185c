/* beadmill simulation: the opaque handle built from a definition
 * (definition.h), stepped, and read through const accessors: bead state,
 * energies, contact counts, the collision statistics of the run (their types
 * in statistics.h), the agitator, the walls, and the profile of the step's
 * phases. Units are SI (m, s, kg, N, J, rad). */
#ifndef BEADMILL_SIM_H
#define BEADMILL_SIM_H

#include "beadmill/export.h"

#include <stddef.h>
#include <stdint.h>

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "beadmill/statistics.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

typedef struct bm_sim bm_sim;

typedef enum bm_status {
  BM_STATUS_RUNNING = 0,
  BM_STATUS_FINISHED,
  BM_STATUS_INTERRUPTED,      /* bm_sim_interrupt() was called */
  BM_STATUS_BEAD_ESCAPED,     /* a bead crossed a wall */
  BM_STATUS_OVERLAP_TOO_LARGE,
  BM_STATUS_NON_FINITE,       /* a position or velocity is NaN or infinite */
  BM_STATUS_NO_MEMORY,        /* "out_of_memory": a neighbour list or a contact's state found no room */
  BM_STATUS_UNSTEADY,         /* a run (bm_run_case) with statistics.target_rel_error reached
                                 run.max_duration_s without a steady E_w that precise */
  BM_STATUS_OUTPUT_FAILED     /* a run (bm_run_case) went to its end but an output file could
                                 not be written (disk full...): the detail names it */
} bm_status;

const char *bm_status_name(bm_status status); /* "finished", "bead_escaped", ... */

/* Time-step check made at creation: the elastic durations of the contacts
 * that can happen (bead pairs when there are two beads or more, beads on
 * each wall) at the fastest expected impact: contact.impact_speed_m_s when
 * given, else twice the fastest bead (pairs) or the fastest bead plus the
 * wall's own speed (walls), or a fall across the beads, at least 0.1 m/s.
 * Fewer than BM_TIMESTEP_MIN_STEPS steps on the shortest is refused
 * (BM_ERR_TIMESTEP); fewer than steps_needed warns. */
#define BM_TIMESTEP_MIN_STEPS 5.0
typedef struct bm_timestep_report {
  double impact_speed_m_s;     /* speed used for the check */
  double contact_time_s;       /* shortest contact duration at that speed */
  double steps_per_contact;    /* contact_time_s / dt_s */
  double rayleigh_time_s;      /* Rayleigh wave time of the smallest bead */
  int warning;                 /* 1 when steps_per_contact < steps_needed */
  int auto_dt;                 /* 1: run.dt_s was auto, dt chosen by bm_sim_def_auto_dt */
  int steps_needed;            /* bm_auto_steps_per_contact of the model and the smallest e:
                                  the fewest that keep e within 0.01 */
  double advised_dt_s;         /* contact_time_s / steps_needed, two significant digits
                                  rounded down (> 0; NAN when no step resolves it) */
} bm_timestep_report;

/* The steps per contact that run.dt_s: auto takes for a contact law and
 * the case's smallest restitution e: the fewest, measured by
 * tests/test_timestep.c (which fails when they no longer hold), that keep
 * the rebound's restitution within 0.01 of e at the worst moment of touch
 * within a step, bead-bead and bead-wall, at 0.5 and 5 m/s. Hertz-Mindlin:
 * 8 at e >= 0.95, 10 at 0.9, 12 at 0.7, 25 at 0.5, 30 at 0.3, 40 below;
 * linear: 10, 20 (0.8), 30, 50, 70, 80. */
int bm_auto_steps_per_contact(bm_contact_model model, double restitution);

/* The step run.dt_s: auto takes: the shortest contact time of the smallest
 * bead of each material (against itself and every wall material) at the
 * fastest expected impact, over bm_auto_steps_per_contact (of the case's
 * model and smallest restitution), rounded down to two significant digits. The fastest expected impact is the faster of
 * contact.impact_speed_m_s and the agitator's tip speed (without either:
 * twice the fastest listed bead, or a fall across the chamber, at least
 * 0.1 m/s); it comes back in impact_speed_m_s (may be NULL). NaN with err
 * when the definition is refused. */
double bm_sim_def_auto_dt(const bm_sim_def *d, double *impact_speed_m_s, bm_error *err);

/* The statistics' defaults, resolved in one place: the warm-up (s) is
 * stats.warmup_s, or NaN for BM_AUTO (found from the run); the sample
 * interval (s) is stats.sample_interval_s, or duration_s / 100 when that is
 * 0; the longest run (s) is duration_s, or with stats.target_rel_error
 * max_duration_s (10 x the least when 0). The least a run goes (s) is
 * duration_s, or with min_revolutions and a turning agitator the ramp and
 * that many revolutions at speed_rpm when that is longer. */
double bm_sim_def_least_duration_s(const bm_sim_def *d);
double bm_stats_def_warmup_s(const bm_sim_def *d);
double bm_stats_def_sample_interval_s(const bm_sim_def *d);
double bm_sim_def_max_duration_s(const bm_sim_def *d);

/* The one consistency check of a definition (bm_sim_create makes it; the case
 * reader too, putting the key's file and line in front): BM_OK, or an error
 * whose message starts with the case key it is about
 * ("agitator.pin_rows.0.count: ..."): time step, overlap limit, plane
 * normals, the mill's geometry (bm_mill_check), the slurry, bead sizes. */
bm_error_code bm_sim_def_check(const bm_sim_def *d, bm_error *err);

/* Build a simulation. On failure returns NULL and fills err. Refuses a time
 * step with fewer than 5 steps per contact (BM_ERR_TIMESTEP). */
bm_sim *bm_sim_create(const bm_sim_def *def, bm_error *err);
void bm_sim_free(bm_sim *sim); /* releases everything; NULL is fine */

/* Advance by n steps, or fewer if the run stops; returns the status. */
bm_status bm_sim_step(bm_sim *sim, int64_t n);
/* Ask a running bm_sim_step to stop after the current step (signal-safe). */
void bm_sim_interrupt(bm_sim *sim);

bm_status bm_sim_status(const bm_sim *sim); /* RUNNING until the run stops */
/* The definition the simulation was made from (its beads pointer is NULL). */
const bm_sim_def *bm_sim_definition(const bm_sim *sim);
/* Human-readable detail of a stop ("bead 12 at (0.1, 0, 0) behind wall floor"). */
const char *bm_sim_status_detail(const bm_sim *sim);

double bm_sim_time(const bm_sim *sim);      /* simulated time, s */
int64_t bm_sim_steps(const bm_sim *sim);    /* steps taken */
double bm_sim_dt(const bm_sim *sim);        /* the time step, s */
int bm_sim_threads(const bm_sim *sim);      /* threads actually used */
/* Run on another number of threads, from 1 to the number it was made with
 * (the results do not change; `beadmill bench --threads 1,2` measures the
 * scaling this way). BM_OK; BM_ERR_CASE for a count out of range;
 * BM_ERR_MEMORY, and the run stops, when the contact states could not be
 * moved. */
bm_error_code bm_sim_set_threads(bm_sim *sim, int threads, bm_error *err);
bm_timestep_report bm_sim_timestep(const bm_sim *sim);

/* Bead state: arrays of bm_sim_bead_count() entries, xyz interleaved for the
 * vectors (3 per bead). Valid until the next step. The order is the engine's
 * (beads are sorted by space now and then, the same way for any thread
 * count); bm_sim_ids gives each entry's stable id, bm_sim_bead_index the
 * entry of an id. */
int bm_sim_bead_count(const bm_sim *sim);
const double *bm_sim_positions(const bm_sim *sim);         /* m */
const double *bm_sim_velocities(const bm_sim *sim);        /* m/s */
const double *bm_sim_angular_velocities(const bm_sim *sim);/* rad/s */
const double *bm_sim_radii(const bm_sim *sim);             /* m */
const int32_t *bm_sim_ids(const bm_sim *sim);              /* stable bead ids */
double bm_sim_bead_mass(const bm_sim *sim, int index);     /* kg */
int bm_sim_bead_index(const bm_sim *sim, int32_t id);      /* -1 if no such id */
/* The total force on each bead (3 per bead, N) from the last force pass:
 * contacts with beads and walls, gravity, the slurry's drag and buoyancy (what
 * the step's second half-kick used; at set-up, the forces of the start). */
const double *bm_sim_forces(const bm_sim *sim);
/* Each bead's material index (into bm_sim_definition(sim)->materials). */
const uint8_t *bm_sim_materials(const bm_sim *sim);
/* Each bead's coordination number into out (bm_sim_bead_count entries): the
 * contacts it has now (touching at the last force pass), with beads and
 * walls; a bead-bead contact counts for both beads. */
void bm_sim_coordination(const bm_sim *sim, int32_t *out);

/* Energies, J. The elastic term is the normal spring energy stored in the
 * contacts that are active now. */
typedef struct bm_energy {
  double kinetic_translational;
  double kinetic_rotational;
  double elastic;
  double gravitational; /* -m g.x summed, relative to the origin */
} bm_energy;
bm_energy bm_sim_energy(const bm_sim *sim);

/* Beads lost from the domain: centre behind a wall, position not finite,
 * farther than 1e6 largest bead diameters from the origin on any axis, or
 * outside the box of a vessel mesh. A bead that leaves thus stops the run
 * (BM_STATUS_BEAD_ESCAPED or BM_STATUS_NON_FINITE, the detail naming it). */
int bm_sim_lost_beads(const bm_sim *sim);

/* Number of contacts touching now: bead-bead and bead-wall. */
void bm_sim_contact_counts(const bm_sim *sim, int64_t *bead_bead, int64_t *bead_wall);
/* Pairs in the neighbour lists now (touching or within the skin): bead-bead
 * pairs and bead-wall candidates. */
void bm_sim_pair_counts(const bm_sim *sim, int64_t *bead_pairs, int64_t *wall_pairs);

/* m: a charge whose finest bead is finer than this settles softer, with the
 * step of a bed of this size (bm_sim_settle, below) */
#define BM_SETTLE_FINE_DIAMETER_M 1.5e-3

/* Let the beads settle with the agitator held at rest, under gravity and a
 * viscous drag of rate 100/s (settling only), with the moduli divided by 100
 * and a step up to 10 times the run's (15 steps per contact at 0.3 m/s),
 * until they are still: the mean bead speed below still_speed_m_s at every
 * check (each 500 steps) over the last 5 ms, after at least 10 ms; or until
 * max_time_s has passed. Then the moduli come back in four steps of sqrt(10),
 * 500 steps each, so the overlaps shrink gently. A charge whose finest bead d
 * is below 1.5 mm settles with the moduli divided by 100 (1.5 mm / d)^2.5 and
 * a step up to 10 (1.5 mm / d) run steps: the 1.5 mm bed's step (a contact
 * lasts as d f^-0.4); its moduli come back through each power of sqrt(10)
 * above that factor, 500 steps each (docs/model.md). Then the clock starts again at
 * t = 0 with the agitator at its speed at t = 0; records made while settling
 * are dropped. Returns BM_OK, or BM_ERR_SETUP when a bead escapes or the
 * beads are not still by max_time_s (the message says how fast they were). */
typedef struct bm_settle_report {
  double settle_time_s;    /* simulated */
  int64_t steps;
  double max_speed_m_s;    /* at the end */
  double mean_speed_m_s;
  double dt_s;             /* the step used */
} bm_settle_report;
bm_error_code bm_sim_settle(bm_sim *sim, double max_time_s, double still_speed_m_s,
                            bm_settle_report *report, bm_error *err);

/* The same, calling progress (unless NULL) every 500 steps with where the
 * settling stands (simulated time so far, steps, the speeds now, the step),
 * for a progress line: a fine charge takes minutes. */
typedef void (*bm_settle_progress)(const bm_settle_report *now, void *user);
bm_error_code bm_sim_settle_reporting(bm_sim *sim, double max_time_s, double still_speed_m_s,
                                      bm_settle_progress progress, void *user,
                                      bm_settle_report *report, bm_error *err);

/* Work the slurry's drag has done on the beads since the start (or the
 * restart), J: positive when the slurry drives them, negative when it brakes. */
double bm_sim_drag_work(const bm_sim *sim);

/* Agitator state: angle (rad, right-handed about the axis) and speed (rad/s). */
double bm_sim_agitator_angle(const bm_sim *sim);
double bm_sim_agitator_omega(const bm_sim *sim);

/* ------------------------------------------------ the run's statistics */

/* Records finished since the last call, in a deterministic order; the pointer
 * is valid until the next step or call. */
const bm_contact_record *bm_sim_take_contact_records(bm_sim *sim, size_t *count);

/* The window's statistics so far. */
void bm_sim_collision_summary(const bm_sim *sim, bm_collision_summary *out);
/* Time-series rows so far (every finished interval, warm-up included). */
const bm_stats_row *bm_sim_stats_rows(const bm_sim *sim, int *count);
/* The interval under way (means so far, t_end_s = now): 1, or 0 when none. */
int bm_sim_stats_partial_row(const bm_sim *sim, bm_stats_row *row);
/* Per bead, in the order of bm_sim_positions (entry i is bead
 * bm_sim_ids()[i]), over the window so far: collision events (a bead-bead
 * event counts half to each of its beads) and impact energy (J, shared the
 * same way). Arrays of bm_sim_bead_count() entries. */
void bm_sim_bead_impacts(const bm_sim *sim, const double **events, const double **energy);
/* Histogram counts of the window: [kind][quantity][bin] (with an auto
 * warm-up summed anew at each call: valid until the next step or call). */
const int64_t *bm_sim_spectra(const bm_sim *sim);
/* The agitator parts' wear over the window (docs/outputs.md, "Wear"): up to
 * max of them into out; returns how many parts there are. */
int bm_sim_wear_parts(const bm_sim *sim, bm_wear_part_summary *out, int max);
/* wear.csv, wear_parts.csv and spectra_parts.csv into folder dir (nothing
 * without an analytic agitator). */
bm_error_code bm_sim_write_wear(const bm_sim *sim, const char *dir, bm_error *err);
/* Torque the agitator needs now (N m, positive against the beads' drag on it
 * when it turns forward) and the sample mass W. */
double bm_sim_agitator_torque(const bm_sim *sim);
double bm_sim_sample_mass(const bm_sim *sim);

/* ----------------------------------------------------------------- walls */

/* Name of wall index w ("floor"). */
const char *bm_sim_wall_name(const bm_sim *sim, int w);
int bm_sim_wall_count(const bm_sim *sim);

/* A mesh wall (walls.meshes item k) as set up: what its file held and what
 * became of it. */
typedef struct bm_mesh_info {
  char name[BM_NAME_MAX];
  const char *file;         /* the absolute path read */
  int triangles;            /* used: the file's less the degenerate */
  int degenerate;           /* left out: no area */
  int surfaces;             /* each a wall, one contact per bead */
  int pieces, closed_pieces;
  int turned_pieces;        /* closed pieces whose normals were reversed to face the beads */
  int first_turned_triangle; /* 0-based in the file: the first of them; -1 none */
  int open_edges, nonmanifold_edges, flipped_edges;
  int first_bad_triangle;   /* 0-based in the file: the one with the most such edges; -1 none */
  double solid_volume_m3;   /* the closed pieces' volumes summed */
  double lo_m[3], hi_m[3];  /* bounding box as placed (a turning mesh at angle 0) */
  int turning, inside;
} bm_mesh_info;

int bm_sim_mesh_count(const bm_sim *sim);
/* BM_OK, or BM_ERR_ARGUMENT for k out of range. */
bm_error_code bm_sim_mesh_info(const bm_sim *sim, int k, bm_mesh_info *info, bm_error *err);

/* The bead space's volume, m3, from the walls as set up: the analytic mill's
 * (bm_mill_free_volume) or with mesh walls the chamber (analytic, or the
 * closed meshes the beads are inside) less the solids (the analytic
 * agitator, the closed meshes the beads are outside), overlapping solids
 * counted once (*overlap_m3, sampled); NaN when nothing bounds the beads. */
double bm_sim_free_volume(const bm_sim *sim, double *overlap_m3);
/* The same from a definition (its walls set up, no beads placed); NaN with
 * err set when the set-up fails. */
double bm_sim_def_free_volume(const bm_sim_def *def, double *overlap_m3, bm_error *err);

/* -------------------------------------------------------------- profile */

/* Wall-clock seconds spent in each phase of the step since creation. */
typedef struct bm_profile {
  double body_s;       /* gravity, slurry (drag, buoyancy, pressure gradient), settling damping */
  double neighbor_s;
  double contact_s;
  double wall_s;
  double integrate_s;
  double statistics_s;
  int64_t rebuilds;      /* of every list (the beads' and the walls') */
  int64_t wall_rebuilds; /* of the wall list alone: the pins turned farther than the beads moved */
} bm_profile;
bm_profile bm_sim_profile(const bm_sim *sim);

/* 1 when this build runs the step on OpenMP threads; 0 when it was built
 * without OpenMP (cmake -DBM_OPENMP=OFF): every run then takes one thread,
 * whatever run.threads asks, with the same results. */
int bm_threads_available(void);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
