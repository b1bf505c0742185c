/* beadmill run: the commands as library calls. A run takes a case into an
 * output folder the way `beadmill run` does (settled bed, output schedule,
 * warm-up, probes, checkpoints, ParaView frames, pictures, restart), and
 * reports through a callback; the CLI, the bench, the tests and any other
 * caller (a study runner, Python) use the same calls. The library prints
 * nothing: what a user should see comes back as events and results. */
#ifndef BEADMILL_RUN_H
#define BEADMILL_RUN_H

#include "beadmill/export.h"

#include <stdint.h>

#include "beadmill/case.h"
#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "beadmill/geometry.h"
#include "beadmill/sim.h"
#include "beadmill/statistics.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

#define BM_PATH_MAX 4200

/* ------------------------------------------------------------ settled beds */

/* What became of the settled bed of a run. A filled mill (a mill with a
 * fill and no bead list) settles once per set-up with the agitator at rest;
 * every later run of the same mill, fill, materials, contact law, gravity,
 * step and seed, at any agitator speed, starts from the saved bed. */
typedef struct bm_bed_report {
  int used;                     /* 1: the run starts from a settled bed */
  int reused;                   /* 1: read from path; 0: settled now */
  int saved;                    /* settled now and saved at path (0: could not save: the run
                                   goes on from the bed in memory) */
  char path[BM_PATH_MAX];       /* the bed's file: DIR/bed-<64-bit key>.bin */
  int beads;                    /* beads in the bed */
  bm_settle_report settle;      /* when settled now */
  double settle_wall_s;         /* wall-clock time of the settling, s */
  char warning[BM_MESSAGE_MAX]; /* a bed file was found but not read: why (settled anew); "" */
} bm_bed_report;

/* The folder for settled beds: beds_dir, or "beds" beside out_dir
 * (runs/x -> runs/beds). */
void bm_bed_dir(const char *beds_dir, const char *out_dir, char *dir, size_t size);

/* ------------------------------------------------------------------ events */

/* The stages a run reports, in order. */
typedef enum bm_run_stage {
  BM_RUN_SETTLING,  /* a filled mill starts settling (bed->beads beads; bed->warning may say why
                       a saved bed was not used) */
  BM_RUN_SETTLED,   /* the bed is ready: read (bed->reused) or settled (bed->settle, bed->saved) */
  BM_RUN_STARTED,   /* set up, first outputs written, before the first step; sim may be
                       interrupted (bm_sim_interrupt) from now until BM_RUN_ENDED */
  BM_RUN_PROGRESS,  /* every output.interval_s of simulated time, at most once per
                       bm_run_def.progress_wall_s of wall time */
  BM_RUN_WARNING,   /* message: an output that failed without stopping the run */
  BM_RUN_ENDED,     /* the stepping is over (finished or stopped); final outputs follow */
  BM_RUN_SETTLE_PROGRESS /* between SETTLING and SETTLED, at most every 2 s of wall time:
                            bed->settle holds where the settling stands, bed->settle_wall_s
                            the wall time so far */
} bm_run_stage;

typedef struct bm_run_event {
  bm_run_stage stage;
  bm_sim *sim;               /* the simulation (NULL at BM_RUN_SETTLING/SETTLED of the bed) */
  const bm_bed_report *bed;  /* BM_RUN_SETTLING, BM_RUN_SETTLED */
  double t_end_s;            /* the most the run goes: run.duration_s, or with
                                statistics.target_rel_error run.max_duration_s */
  const bm_collision_summary *summary; /* BM_RUN_PROGRESS of a run that checks its E_w
                                (auto warm-up or a target error): the last check's; else NULL */
  int64_t step0;             /* the step the stepping began at (a restart's checkpoint step) */
  int restarted;             /* 1: the run goes on from a checkpoint (restart_path) */
  const char *restart_path;
  const char *message;       /* BM_RUN_WARNING */
} bm_run_event;

typedef void (*bm_run_callback)(const bm_run_event *event, void *user);

/* ------------------------------------------------------------------- a run */

typedef struct bm_run_def {
  const char *out_dir;      /* required: the output folder (created with its parents) */
  const char *restart;      /* NULL: from the start; else a checkpoint file, or a run folder
                               whose checkpoint.bin (and probes.bin) the run goes on from */
  const char *beds_dir;     /* where settled beds are kept; NULL: bm_bed_dir's default */
  const char *bed;          /* NULL: this set-up's own settled bed; else a bed file (bed-*.bin)
                               of another set-up of the same beads to start from (the same
                               beads in other walls: meshes against analytic walls), its wall
                               contacts dropped (bm_sim_create_from_bed) */
  int force;                /* 1: reuse a run's output folder that holds files, clearing the old
                               run's files before the first is written (a folder holding files
                               but no run is refused); 0: refuse a folder that holds files */
  int resume;               /* with restart: a checkpoint where the run had ended (at its
                               longest, or at its target error) writes the results without a
                               step, instead of being refused (a study going on after a kill
                               between the last checkpoint and summary.json) */
  bm_run_callback callback; /* NULL: no events */
  void *user;               /* passed to callback */
  double progress_wall_s;   /* least wall time between BM_RUN_PROGRESS events, s; default 1 */
} bm_run_def;

/* bm_run_def with every default (out_dir NULL: to be given). */
bm_run_def bm_run_def_default(void);

/* sizeof(bm_run_result), bytes: for bindings (python/beadmill) that hold one
 * without its declaration. */
size_t bm_run_result_size(void);

/* What a run did. */
typedef struct bm_run_result {
  bm_status status;           /* BM_STATUS_FINISHED, or why it stopped early */
  char detail[256];           /* bm_sim_status_detail of a stop */
  double wall_time_s;         /* wall-clock time of the stepping, s */
  double wall_time_total_s;   /* the same with the runs it went on from: a restart reads the
                                 time so far from checkpoint.json beside its checkpoint */
  int64_t steps_run;          /* steps taken by this run (after a restart: since it) */
  double time_s;              /* simulated time at the end, s */
  bm_bed_report bed;          /* the settled bed, when bed.used */
  int restarted;              /* 1: went on from restart_path */
  char restart_path[BM_PATH_MAX];
  bm_collision_summary summary; /* E_w, power, rates over the measured window */
  const char *stop;           /* why the stepping ended: "duration", "target_rel_error",
                                 "max_duration" (status BM_STATUS_UNSTEADY when E_w is not steady
                                 at the target then), or NULL for a stop of the simulation */
  int probes;                 /* 1: probe_*.csv and field.* written */
} bm_run_result;

/* Run case c into def->out_dir: config.yaml (the effective configuration),
 * timeseries.csv, spectra.csv, summary.json, checkpoint.bin (every
 * output.checkpoint_interval_s and at the end; probes.bin beside it, and
 * checkpoint.json: its step and the run's wall time so far), and as
 * the case's output section asks: trajectory.csv, contacts.csv, probes
 * (probe_*.csv, field.csv, field.vts), ParaView frames (beads.pvd, vtk/) and
 * pictures (PNG). The folder is locked for the run's life (beadmill.lock,
 * an fcntl lock holding the pid). Input errors (a folder that holds files
 * without def->force, a folder another run holds, a bad restart or one
 * that changes a key that made the checkpoint's beads, a checkpoint at or
 * past run.duration_s, a set-up the simulation refuses) come back before
 * anything is written. A restart's trajectory.csv and contacts.csv begin
 * with the rows of the run restarted from up to its checkpoint. An output
 * that cannot be written after the stepping does not stop the others:
 * res->status is then BM_STATUS_OUTPUT_FAILED, res->detail names it.
 * BM_OK when the run went to its end or stopped on its own (res->status
 * says which: a stop is a result, not an error); an error code with err
 * otherwise. */
bm_error_code bm_run_case(const bm_case *c, const bm_run_def *def, bm_run_result *res,
                          bm_error *err);

/* The simulation a run of def starts from: with a filled mill, the settled
 * bed of its set-up in beds_dir (read when saved before, else settled now
 * and saved), else simply created; bed says which, and callback (may be
 * NULL) hears BM_RUN_SETTLING and BM_RUN_SETTLED, and BM_RUN_WARNING (sim
 * NULL) when it waits for another process settling the bed or takes a dead
 * one's lock. A saved bed of another set-up (its key in the file differs)
 * or a damaged one is settled anew, bed->warning saying why. NULL with err. */
bm_sim *bm_bed_create_settled(const bm_sim_def *def, const char *beds_dir, bm_run_callback callback,
                              void *user, bm_bed_report *bed, bm_error *err);

/* ------------------------------------------------------------------ bench */

#define BM_BENCH_PHASES 6 /* body+slurry, neighbour, contact, walls, integrate, statistics */
#define BM_BENCH_MAX_COUNTS 8

/* The profile's phases, in the order of bm_bench_result.phase_s. */
extern const char *const bm_bench_phase_names[BM_BENCH_PHASES];

/* What `beadmill bench` measures: warmup_steps untimed, then steps timed on
 * each thread count of counts[0..n_counts) (1 to the count sim was made
 * with); with more than one count, in turns of block steps, so that a
 * machine whose speed drifts slows every count alike. */
typedef struct bm_bench_def {
  int64_t warmup_steps; /* default 2000 */
  int64_t steps;        /* default 10000 */
  int n_counts;         /* default 1: counts[0] = the sim's thread count */
  int counts[BM_BENCH_MAX_COUNTS];
  int64_t block;        /* default 250 */
  /* For developers: with two counts, the first's turns run an older variant
   * of one pass, the second's the default (the same results), so that the
   * second's ratio is the variant's speed-up, measured in one run. */
  int against;          /* BM_BENCH_AGAINST_*; default none */
} bm_bench_def;

enum {
  BM_BENCH_AGAINST_NONE = 0,
  BM_BENCH_AGAINST_SCALAR_SCAN, /* the pair search's scalar scan, not its AVX-512 one */
  BM_BENCH_AGAINST_ANY_RADIUS,  /* the pair loop's path for beads of several radii */
  BM_BENCH_AGAINST_SPLIT_KICKS, /* the two half kicks of a step in passes of their own */
  BM_BENCH_AGAINST_NO_PREFETCH  /* the pair loop without its prefetch of the partners' motion */
};

/* bm_bench_def with every default (n_counts 0: the sim's own thread count). */
bm_bench_def bm_bench_def_default(void);

typedef struct bm_bench_result {
  int beads;
  double wall_s[BM_BENCH_MAX_COUNTS];                  /* timed wall-clock time per count, s */
  double phase_s[BM_BENCH_MAX_COUNTS][BM_BENCH_PHASES]; /* the profile's phases per count, s */
  int64_t rebuilds;                                     /* neighbour-list rebuilds while timed */
  int64_t wall_rebuilds;                                /* of the wall list alone (bm_profile) */
  bm_status status;   /* BM_STATUS_RUNNING when every step ran */
} bm_bench_result;

/* Run def on sim (from its settled bed, say) and time it. BM_OK (a run that
 * stopped is res->status, not an error), or an error with err (a thread
 * count the sim cannot take). */
bm_error_code bm_bench_run(bm_sim *sim, const bm_bench_def *def, bm_bench_result *res, bm_error *err);

/* -------------------------------------------------------- the other commands */

/* The slurry's circular and axial velocity along a radius at axial_m from
 * the front lid and along the axis at radius_m (NaN: mid-shaft, mid-annulus),
 * points each, at simulated time time_s (INFINITY: full speed), as CSV
 * (line, r_m, axial_m, v_theta_m_s, u_axial_m_s) at path. The positions used
 * come back in axial_used_m and radius_used_m. */
bm_error_code bm_flow_write_csv(const bm_sim_def *def, double axial_m, double radius_m, double time_s,
                                int points, const char *path, double *axial_used_m,
                                double *radius_used_m, bm_error *err);

/* The mill's chamber and agitator (agitator turned by angle_rad) as surfaces
 * in dir (created): chamber.stl, agitator.stl, and chamber.vtp, agitator.vtp,
 * mill.vtp (both), with segments around each circle. triangles[3] receives
 * the triangle counts of chamber, agitator and mill. */
bm_error_code bm_geometry_write(const bm_mill_def *m, double angle_rad, int segments, const char *dir,
                                int triangles[3], bm_error *err);

/* The pictures of a finished run in dir again, from its config.yaml and
 * checkpoint.bin (the views) and its CSV files (the plots). */
bm_error_code bm_run_remake_pictures(const char *dir, bm_error *err);
/* The same in formats (BM_PLOT_* bits of plot.h; 0 = the run's own,
 * output.picture_formats of its config.yaml). */
bm_error_code bm_run_remake_pictures_as(const char *dir, int formats, bm_error *err);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
