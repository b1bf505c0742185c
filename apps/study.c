/* beadmill study: the command line of a study (the library runs it). */
/* clock_gettime: POSIX, beyond C11 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#ifdef BM_HAVE_MPI
#include <mpi.h>
#endif

#include "beadmill/study.h"
#include "cli.h"

const char bm_study_usage[] =
    "  beadmill study STUDY.yaml [--out DIR] [--set KEY=VALUE]... [--threads N] [--list]\n"
    "                 [--beds DIR] [--progress S] [--no-plots] [--quiet]\n"
    "      Run a study: a base case at every condition of its axes (their product) or\n"
    "      list, one run folder per condition in DIR (default: the study's out, or\n"
    "      runs/STUDY), named by its values, and the study table DIR/study.csv and\n"
    "      study.json (keys, E_w +- error, steady, power, torque, collision rates, bead\n"
    "      speeds at the camera lines, wall time) with ew_speed.png (the seed's Fig. 8),\n"
    "      power_speed.png, collisions_speed.png, view_speed_speed.png and\n"
    "      profiles_bottom_<size>.png (the bead speed along the bottom line per speed,\n"
    "      the seed's Fig. 4). Started again, it\n"
    "      skips finished conditions and goes on from the checkpoints of the others;\n"
    "      Ctrl-C (SIGINT, SIGTERM) checkpoints the running conditions and stops.\n"
    "      Under MPI (mpirun -n K beadmill study ..., or srun) the conditions go to the\n"
    "      ranks as they come free, costliest first; give each rank its threads with\n"
    "      --threads. --list prints the conditions and their state, and runs nothing.\n"
    "      Settled beds are kept in DIR/beds unless --beds gives another folder. Every\n"
    "      S s (default 60) each running condition tells its time, E_w and whether it\n"
    "      is steady yet.\n";

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

typedef struct study_view {
  const bm_study_def *s;
  int quiet, rank;
  int current;              /* the condition this process runs */
  int quiet_progress;       /* --quiet: no progress lines */
  double every_s;           /* --progress: seconds between them */
  double last_line, t_start; /* wall clock of the last progress line and of the run's start */
  double sim_start;         /* its simulated time then */
} study_view;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A line per running condition every minute: where it is, its E_w, whether
 * it is steady yet, and how fast it goes (an ETA needs the end, which a
 * target error decides: the line gives the time to the longest run). */
static void progress_line(study_view *v, const bm_run_event *e) {
  const double now = now_s();
  if (now - v->last_line < v->every_s) return;
  v->last_line = now;
  const bm_sim_def *d = bm_sim_definition(e->sim);
  const double t = bm_sim_time(e->sim), rate = (t - v->sim_start) / fmax(now - v->t_start, 1e-9);
  const bm_collision_summary *cs = e->summary;
  char ew[160] = "";
  if (cs && isfinite(cs->e_w))
    snprintf(ew, sizeof ew, ", E_w %.4g J/(kg s) +- %.1f %% after a warm-up of %.3g s, %s", cs->e_w,
             100.0 * cs->e_w_rel_error, cs->warmup_s, cs->steady ? "steady" : "not steady yet");
  fprintf(stderr, "beadmill: study: [rank %d] %s: t = %.4g s (at least %.3g, at most %.3g)%s; %.3g s "
          "simulated per hour, at most %.1f min to go\n", v->rank, v->s->conditions[v->current].name, t,
          bm_sim_def_least_duration_s(d), e->t_end_s, ew, 3600.0 * rate, rate > 0 ? (e->t_end_s - t) / rate / 60.0 : 0.0);
}

static void on_condition(const bm_study_event *e, void *user) {
  const study_view *v = user;
  const bm_study_condition *c = &v->s->conditions[e->condition];
  switch (e->stage) {
    case BM_STUDY_CONDITION_SKIP:
      if (!v->quiet) fprintf(stderr, "beadmill: study: %s: done already\n", c->name);
      break;
    case BM_STUDY_CONDITION_START:
      ((study_view *)user)->current = e->condition;
      if (!v->quiet)
        fprintf(stderr, "beadmill: study: [rank %d] %s: %s (%d beads)\n", e->rank, c->name,
                e->state == BM_CONDITION_PARTIAL ? "going on from its checkpoint" : "starting", c->beads);
      break;
    case BM_STUDY_CONDITION_END: {
      const bm_run_result *r = e->result;
      if (r->status == BM_STATUS_FINISHED || r->status == BM_STATUS_UNSTEADY)
        fprintf(stderr, "beadmill: study: [rank %d] %s: %s, E_w = %.4g +- %.2g J/(kg s)%s, %.0f s in all\n", e->rank,
                c->name, bm_status_name(r->status), r->summary.e_w, r->summary.e_w_stderr,
                r->summary.steady ? " steady" : " NOT steady", r->wall_time_total_s);
      else
        fprintf(stderr, "beadmill: study: [rank %d] %s: %s: %s\n", e->rank, c->name,
                r->status == BM_STATUS_RUNNING ? "failed" : bm_status_name(r->status), r->detail);
      break;
    }
    case BM_STUDY_TABLE:
      break;
  }
}

static void on_run(const bm_run_event *e, void *user) {
  study_view *v = user;
  if (e->stage == BM_RUN_STARTED) {
    v->t_start = v->last_line = now_s();
    v->sim_start = bm_sim_time(e->sim);
  }
  if (e->stage == BM_RUN_PROGRESS && !v->quiet_progress) progress_line(v, e);
  if (e->stage == BM_RUN_WARNING) fprintf(stderr, "beadmill: warning: %s\n", e->message);
  if ((e->stage == BM_RUN_SETTLING || e->stage == BM_RUN_SETTLE_PROGRESS || e->stage == BM_RUN_SETTLED) && !v->quiet)
    bm_cli_print_bed_event(e, 0);
}

static int under_mpi(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK") || getenv("SLURM_PROCID");
}

int bm_cmd_study(int argc, char **argv) {
  const char *path = NULL, *out = NULL, *beds = NULL, *sets[64];
  int n_sets = 0, threads = 0, list = 0, quiet = 0, no_plots = 0;
  double every = 60.0;
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    if (!strcmp(a, "--out") && i + 1 < argc) out = argv[++i];
    else if (!strcmp(a, "--set") && i + 1 < argc && n_sets < 63) sets[n_sets++] = argv[++i];
    else if (!strcmp(a, "--threads") && i + 1 < argc) threads = atoi(argv[++i]);
    else if (!strcmp(a, "--beds") && i + 1 < argc) beds = argv[++i];
    else if (!strcmp(a, "--list")) list = 1;
    else if (!strcmp(a, "--progress") && i + 1 < argc) every = atof(argv[++i]);
    else if (!strcmp(a, "--quiet")) quiet = 1;
    else if (!strcmp(a, "--no-plots")) no_plots = 1;
    else if (a[0] != '-' && !path) path = a;
    else {
      fprintf(stderr, "beadmill: error: study: unknown or incomplete option '%s'\n%s", a, bm_study_usage);
      return 2;
    }
  }
  if (!path) {
    fprintf(stderr, "beadmill: error: study: no study file given\n%s", bm_study_usage);
    return 2;
  }
    bm_error err;
  bm_study_def *s = bm_study_load(path, sets, n_sets, out, &err);
  if (!s) return bm_cli_fail(&err);
  if (list) {
    int order[4096], n = s->n_conditions < 4096 ? s->n_conditions : 4096;
    bm_study_order(s, order);
    printf("%d conditions of %s in %s/, costliest first:\n", s->n_conditions, s->case_path, s->out_dir);
    static const char *const names[] = {"new", "partial", "done"};
    for (int i = 0; i < n; ++i) {
      const bm_study_condition *c = &s->conditions[order[i]];
      printf("  %-40s %-8s %8d beads  %.3g bead-steps\n", c->name, names[bm_study_condition_state(s, order[i])],
             c->beads, c->cost);
    }
    bm_study_free(s);
    return 0;
  }
  study_view v = {.s = s, .quiet = quiet, .quiet_progress = quiet, .every_s = every > 0 ? every : 60.0};
  bm_study_run_def def = {.beds_dir = beds, .threads = threads, .on_condition = on_condition, .on_run = on_run, .user = &v,
                          .stop = &g_stop, .no_plots = no_plots};
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  bm_study_result res;
  bm_error_code rc;
  int ranks = 1;
#ifdef BM_HAVE_MPI
  if (under_mpi()) {
    MPI_Init(NULL, NULL);
    MPI_Comm_rank(MPI_COMM_WORLD, &v.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    if (v.rank != 0) v.quiet = 1; /* the condition lines say which rank ran them */
    rc = bm_study_run_mpi(s, &def, &res, &err);
  } else {
    rc = bm_study_run(s, &def, &res, &err);
  }
#else
  if (under_mpi())
    fprintf(stderr, "beadmill: warning: study: started under MPI, but this build has no MPI "
            "(install libopenmpi-dev and rebuild): each rank runs the whole study in turn\n");
  rc = bm_study_run(s, &def, &res, &err);
#endif
  int code = 0;
  if (rc) {
    code = bm_cli_fail(&err);
  } else if (v.rank == 0) {
    fprintf(stderr, "beadmill: study: %d conditions run, %d done before, %d failed%s, %.0f s on %d rank%s; "
            "table in %s/study.csv\n", res.ran, res.skipped, res.failed,
            res.stopped ? ", stopped (start it again to go on)" : "", res.wall_time_s, ranks,
            ranks > 1 ? "s" : "", s->out_dir);
    code = res.stopped ? 130 : res.failed ? 1 : 0;
  } else {
    code = res.stopped ? 130 : res.failed ? 1 : 0;
  }
#ifdef BM_HAVE_MPI
  if (ranks > 1 || under_mpi()) MPI_Finalize();
#endif
  bm_study_free(s);
  return code;
}
