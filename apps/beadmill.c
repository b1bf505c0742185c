/* beadmill: the command-line tool. The library does the work; this file reads
 * the command line, decides what to print, and where files go. */
/* clock_gettime: POSIX, beyond C11 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <dirent.h>

#include "beadmill/beadmill.h"
#include "beadmill/case.h"
#include "beadmill/geometry.h"
#include "beadmill/report.h"
#include "beadmill/run.h"
#include "cli.h"

static const char usage[] =
    "beadmill %s: Discrete Element simulation of the grinding beads in a wet bead mill\n"
    "\n"
    "Usage:\n"
    "  beadmill run CASE.yaml [--out DIR] [--set KEY=VALUE]... [--threads N] [--force]\n"
    "               [--restart DIR|FILE] [--beds DIR] [--bed FILE] [--quiet]\n"
    "      Run a case. DIR (default: runs/CASE) receives config.yaml (the effective\n"
    "      configuration, every default filled in), summary.json (E_w, collision rates,\n"
    "      agitator torque and power over the measured window), timeseries.csv (one row\n"
    "      per output.interval_s), spectra.csv (collision-energy histograms),\n"
    "      probe_bottom.csv / probe_front.csv (bead speeds where the seed's cameras\n"
    "      looked), field.csv / field.vts (binned fields), probes.json (what the probe\n"
    "      files' positions are measured from), pictures (front_view, bottom_view,\n"
    "      side_section, profile_*, ew, power, spectra, field_map_*; PNG, and SVG or PDF\n"
    "      with output.picture_formats), report.html (one page with all of it, for any\n"
    "      browser), ParaView frames (beads.pvd, vtk/), checkpoint.bin, and\n"
    "      trajectory.csv / contacts.csv when the case asks for them.\n"
    "  beadmill check CASE.yaml [--set KEY=VALUE]...\n"
    "      Load and set up a case without running it: bead count, time-step check, the\n"
    "      mesh walls (triangles, surfaces, closed solids, open edges) and free volume.\n"
    "  beadmill geometry CASE.yaml [--out DIR] [--angle DEG] [--segments N]\n"
    "      The mill's chamber and agitator (agitator turned by DEG) as STL and VTK\n"
    "      surfaces for ParaView, in DIR (default geometry/), and its free volume.\n"
    "  beadmill flow CASE.yaml [--out FILE.csv] [--axial-mm T] [--radius-mm R] [--points N]\n"
    "               [--time S]\n"
    "      The slurry's circular and axial velocity along a radius at T mm from the front\n"
    "      lid and along the axis at radius R mm (defaults: mid-shaft, mid-annulus), at\n"
    "      simulated time S (default: full speed), as CSV (default flow.csv).\n"
    "  beadmill plot DIR [--format png,svg,pdf]\n"
    "      Remake the pictures of a finished run in DIR from its files: front and bottom\n"
    "      views and side section coloured by speed, probe profiles, E_w and power with\n"
    "      the window's mean, spectra, (axial, r) maps of speed and solid fraction; in\n"
    "      the formats given (default: the run's output.picture_formats); then its\n"
    "      report.html.\n";

/* After the kinetics commands (apps/kinetics.c). */
static const char usage_end[] =
    "  beadmill help case     Every case-file key with unit, default, range and meaning.\n"
    "  beadmill --version     Version and git hash.\n"
    "\n"
    "Options of run and check:\n"
    "  --set KEY=VALUE  Override any case key, e.g. --set run.duration_s=0.05\n"
    "                   --set run.dt_s=5e-7 --set run.seed=7 --set beads.count=800\n"
    "                   --set run.gravity_m_s2=[0,0,-9.81] (repeatable; VALUE is YAML)\n"
    "  --threads N      OpenMP threads (same as --set run.threads=N); results do not\n"
    "                   depend on it, only the speed does\n"
    "  --out DIR        Output folder; refused when it holds files, unless --force\n"
    "  --force          Reuse an existing run's output folder (the old run's files are\n"
    "                   removed first; a folder a run is running in is refused)\n"
    "  --restart P      Go on from P/checkpoint.bin (or the file P), written at the end of\n"
    "                   every run, on Ctrl-C, and every output.checkpoint_interval_s; the\n"
    "                   run continues bit for bit up to run.duration_s (raise it with --set);\n"
    "                   the keys that made its beads (beads.*, run.seed, densities) cannot\n"
    "                   change\n"
    "  --beds DIR       Where settled beds are kept (default: beside the output folder,\n"
    "                   e.g. runs/beds): a filled mill settles once with the agitator at\n"
    "                   rest, and every later run of the same geometry and fill (at any\n"
    "                   agitator speed) starts from that bed\n"
    "  --bed FILE       Start from this settled bed (runs/beds/bed-*.bin) of another set-up\n"
    "                   with the same beads, e.g. the analytic mill's bed for its meshed\n"
    "                   twin (examples/minizeta-mesh.yaml): a comparison from one bed\n"
    "  --quiet          No progress lines\n"
    "\n"
    "Examples:\n"
    "  beadmill run examples/minizeta.yaml --out runs/n1800 --set agitator.speed_rpm=1800\n"
    "  beadmill run examples/box.yaml --out runs/box\n"
    "  beadmill run examples/box.yaml --out runs/box2 --set run.duration_s=0.2 --threads 2\n"
    "  beadmill run examples/box.yaml --out runs/box3 --restart runs/box --set run.duration_s=0.6\n"
    "  beadmill check examples/minizeta.yaml --set beads.diameter_mm=3\n"
    "  beadmill geometry examples/minizeta.yaml --out runs/geometry --angle 30\n"
    "  beadmill flow examples/minizeta.yaml --out runs/flow.csv --axial-mm 40\n"
    "  beadmill plot runs/minizeta\n"
    "  beadmill study examples/minizeta-quick-study.yaml\n"
    "  beadmill study examples/minizeta-study.yaml --list\n"
    "  beadmill bench --dry --threads 1,2 --steps 3000\n"
    "  beadmill help case | less\n"
    "  beadmill fit examples/kinetics/sizes_synthetic.csv\n"
    "  beadmill correlate kinetics/fit/fits.json runs/n600 runs/n1200 runs/n2400\n"
    "  beadmill predict kinetics/model/model.json runs/n1800 --times 0:60:61\n"
    "\n"
    "Exit status: 0 finished, 1 the run stopped early or an output could not be written\n"
    "(see summary.json status), 2 bad input (nothing written), 130 interrupted (Ctrl-C;\n"
    "results so far are kept).\n";

static bm_sim *volatile g_sim = NULL;

static void on_sigint(int sig) {
  (void)sig;
  if (g_sim) bm_sim_interrupt(g_sim);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Set-up errors found by the simulation name a key, not a file: add the file. */
static int fail_setup(const char *case_path, const bm_error *err) {
  fprintf(stderr, "beadmill: error: %s: %s\n", case_path, err->message);
  return 2;
}

typedef struct options {
  const char *case_path;
  const char *out_dir;
  const char *restart;
  const char *beds_dir;
  const char *bed;
  const char *overrides[256];
  int n_overrides;
  char threads_override[64];
  int force, quiet;
} options;

static int parse_options(int argc, char **argv, options *o) {
  memset(o, 0, sizeof *o);
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    if (!strcmp(a, "--set") || !strcmp(a, "--out") || !strcmp(a, "--threads") ||
        !strcmp(a, "--restart") || !strcmp(a, "--beds") || !strcmp(a, "--bed")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "beadmill: error: %s needs a value\n", a);
        return -1;
      }
      const char *v = argv[++i];
      if (!strcmp(a, "--out")) o->out_dir = v;
      else if (!strcmp(a, "--restart")) o->restart = v;
      else if (!strcmp(a, "--beds")) o->beds_dir = v;
      else if (!strcmp(a, "--bed")) o->bed = v;
      else if (!strcmp(a, "--threads")) {
        char *end;
        long t = strtol(v, &end, 10);
        if (*end || t < 1 || t > 1024) {
          fprintf(stderr, "beadmill: error: --threads: expected a whole number 1..1024 (got '%s')\n", v);
          return -1;
        }
        snprintf(o->threads_override, sizeof o->threads_override, "run.threads=%ld", t);
      } else if (o->n_overrides < 255) o->overrides[o->n_overrides++] = v;
    } else if (!strncmp(a, "--set=", 6)) {
      if (o->n_overrides < 255) o->overrides[o->n_overrides++] = a + 6;
    } else if (!strcmp(a, "--force")) o->force = 1;
    else if (!strcmp(a, "--quiet")) o->quiet = 1;
    else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "beadmill: error: unknown option %s (see beadmill --help)\n", a);
      return -1;
    } else if (!o->case_path) o->case_path = a;
    else {
      fprintf(stderr, "beadmill: error: unexpected argument '%s' (one case file only)\n", a);
      return -1;
    }
  }
  if (o->threads_override[0]) o->overrides[o->n_overrides++] = o->threads_override;
  if (!o->case_path) {
    fprintf(stderr, "beadmill: error: no case file given (see beadmill --help)\n");
    return -1;
  }
  return 0;
}

/* Options, then the case they name with their overrides; NULL after printing
 * why (the command then exits with 2). */
static bm_case *load_case(int argc, char **argv, options *o) {
  if (parse_options(argc, argv, o)) return NULL;
  bm_error err;
  bm_case *c = bm_case_load(o->case_path, o->overrides, o->n_overrides, &err);
  if (!c) bm_cli_fail(&err);
  return c;
}

static void print_setup(const bm_sim *sim) {
  bm_timestep_report ts = bm_sim_timestep(sim);
  fprintf(stderr, "beadmill: %d beads, %d walls, dt %.3g s, %d threads\n", bm_sim_bead_count(sim),
          bm_sim_wall_count(sim), bm_sim_dt(sim), bm_sim_threads(sim));
  if (isinf(ts.contact_time_s))
    fprintf(stderr, "beadmill: time step: no contact can happen (fewer than two beads, no walls)\n");
  else
    fprintf(stderr, "beadmill: time step: %.1f steps per contact at the fastest expected impact "
            "(%.3g m/s, contact %.3g s); Rayleigh time %.3g s\n", ts.steps_per_contact,
            ts.impact_speed_m_s, ts.contact_time_s, ts.rayleigh_time_s);
  if (ts.warning)
    fprintf(stderr, "beadmill: warning: fewer than %d steps per contact (measured to keep the "
            "restitution within 0.01 of the case's smallest, for this contact law): the rebounds "
            "are off by more; consider run.dt_s <= %.2g\n", ts.steps_needed, ts.advised_dt_s);
}

/* What check says of each mesh wall: its make-up, and what is wrong with it. */
static void print_meshes(const bm_sim *sim) {
  for (int k = 0; k < bm_sim_mesh_count(sim); ++k) {
    bm_mesh_info m;
    bm_error err;
    if (bm_sim_mesh_info(sim, k, &m, &err)) continue;
    fprintf(stderr, "beadmill: mesh %s (%s): %d triangles, %d surfaces, %d of %d pieces closed "
            "(solids %.3f cm3), %s, spans (%.4g, %.4g, %.4g) to (%.4g, %.4g, %.4g) mm\n",
            m.name, m.file, m.triangles, m.surfaces, m.closed_pieces, m.pieces, 1e6 * m.solid_volume_m3,
            m.turning ? "turning" : "still", 1e3 * m.lo_m[0], 1e3 * m.lo_m[1], 1e3 * m.lo_m[2], 1e3 * m.hi_m[0],
            1e3 * m.hi_m[1], 1e3 * m.hi_m[2]);
    if (m.open_edges || m.nonmanifold_edges || m.flipped_edges)
      fprintf(stderr, "beadmill: warning: mesh %s (%s): %d open, %d non-manifold and %d flipped edges "
              "(the worst: triangle %d of the file, counted from 0): the fill tells an open piece's inside "
              "by most of six rays (right for small holes), its volume is left out of the free volume, and "
              "its beads stay on the side its normals point to\n",
              m.name, m.file, m.open_edges, m.nonmanifold_edges, m.flipped_edges, m.first_bad_triangle);
    if (m.turned_pieces)
      fprintf(stderr, "beadmill: note: mesh %s (%s): %d closed pieces were inside out for side %s (the "
              "first from triangle %d of the file, counted from 0) and were turned\n", m.name, m.file,
              m.turned_pieces, m.inside ? "inside" : "outside", m.first_turned_triangle);
    if (m.degenerate)
      fprintf(stderr, "beadmill: note: mesh %s (%s): %d triangles without area left out\n", m.name, m.file,
              m.degenerate);
  }
}

/* A long fill's progress, as plain lines (bm_fill_set_progress). */
static void fill_progress(int placed, int count, long long attempts, long long max_attempts, void *user) {
  (void)user;
  fprintf(stderr, "beadmill: filling: %d of %d beads placed (%lld attempts of %lld allowed)\n", placed,
          count, attempts, max_attempts);
}

static int cmd_check(int argc, char **argv) {
  options o;
  bm_case *c = load_case(argc, argv, &o);
  if (!c) return 2;
  bm_error err;
  if (!o.quiet) bm_fill_set_progress(fill_progress, NULL, 1.0);
  bm_sim *sim = bm_sim_create(bm_case_sim_def(c), &err);
  if (!sim) {
    bm_case_free(c);
    return fail_setup(o.case_path, &err);
  }
  print_setup(sim);
  print_meshes(sim);
  double overlap;
  const double free_m3 = bm_sim_free_volume(sim, &overlap);
  if (bm_case_sim_def(c)->mill.enabled)
    fprintf(stderr, "beadmill: mill free volume %.2f cm3%s, agitator %g rpm\n", 1e6 * free_m3,
            bm_sim_mesh_count(sim) ? " (with the meshes)" : "", bm_case_sim_def(c)->mill.speed_rpm);
  else if (isfinite(free_m3))
    fprintf(stderr, "beadmill: free volume %.2f cm3 (inside the meshes)\n", 1e6 * free_m3);
  fprintf(stderr, "beadmill: %s is ready to run\n", o.case_path);
  bm_sim_free(sim);
  bm_case_free(c);
  return 0;
}

/* Progress: a bar redrawn in place on a terminal, plain lines otherwise (a
 * log file). The rate over the last interval gives the ETA (a settling bed
 * gets slower as contacts form); the final line gives the mean. */
typedef struct progress_state {
  int quiet;
  double t_wall0, last_wall;
  int64_t step0, last_step;
} progress_state;

static void progress(const bm_sim *sim, double t_end, progress_state *p, int final) {
  double now = now_s(), t = bm_sim_time(sim);
  int64_t step = bm_sim_steps(sim);
  double rate = final ? (double)(step - p->step0) / fmax(now - p->t_wall0, 1e-9)
                      : (double)(step - p->last_step) / fmax(now - p->last_wall, 1e-9);
  double frac = t_end > 0 ? t / t_end : 1.0;
  double remaining = (t_end - t) / bm_sim_dt(sim);
  bm_collision_summary cs;
  bm_sim_collision_summary(sim, &cs);
  char ew[96];
  if (cs.measured_s > 0 && isfinite(cs.e_w))
    snprintf(ew, sizeof ew, ", E_w %.4g J/(kg s), %.3g W", cs.e_w, cs.power_w);
  else if (cs.measured_s > 0 && bm_sim_definition(sim)->mill.enabled)
    snprintf(ew, sizeof ew, ", %.3g W", cs.power_w);
  else if (cs.measured_s > 0)
    ew[0] = '\0';
  else
    snprintf(ew, sizeof ew, ", warm-up to %.4g s", cs.warmup_s);
  const double eta = rate > 0 ? remaining / rate : 0.0;
  if (isatty(STDERR_FILENO) && !final) {
    /* on a terminal: one bar, redrawn in place */
    const int width = 30, done = (int)fmin(width, fmax(0.0, frac * width));
    char bar[64];
    for (int k = 0; k < width; ++k) bar[k] = k < done ? '#' : '.';
    bar[width] = '\0';
    fprintf(stderr, "\r[%s] %5.1f%%  t = %.5g s  %.0f steps/s  ETA %.0f s%s\033[K", bar, 100.0 * frac,
            t, rate, eta, ew);
    fflush(stderr);
  } else {
    if (isatty(STDERR_FILENO)) fputs("\r\033[K", stderr);
    fprintf(stderr, "beadmill: t = %.6g s (%5.1f%%), %.0f steps/s, %.3g bead-steps/s, %s %.0f s%s\n",
            t, 100.0 * frac, rate, rate * bm_sim_bead_count(sim), final ? "took" : "ETA",
            final ? now - p->t_wall0 : eta, ew);
  }
  p->last_wall = now;
  p->last_step = step;
}

/* What the run tells, as the user reads it. */
static void on_run_event(const bm_run_event *e, void *user) {
  progress_state *p = user;
  switch (e->stage) {
    case BM_RUN_SETTLING:
    case BM_RUN_SETTLED:
    case BM_RUN_SETTLE_PROGRESS:
      bm_cli_print_bed_event(e, p->quiet);
      break;
    case BM_RUN_STARTED:
      if (!p->quiet) print_setup(e->sim);
      if (e->restarted && !p->quiet)
        fprintf(stderr, "beadmill: restarting from %s at t = %.9g s (step %lld)\n", e->restart_path,
                bm_sim_time(e->sim), (long long)bm_sim_steps(e->sim));
      p->t_wall0 = p->last_wall = now_s();
      p->step0 = p->last_step = bm_sim_steps(e->sim);
      g_sim = e->sim;
      signal(SIGINT, on_sigint);
      signal(SIGTERM, on_sigint);
      break;
    case BM_RUN_PROGRESS:
      if (!p->quiet) progress(e->sim, e->t_end_s, p, 0);
      break;
    case BM_RUN_WARNING:
      fprintf(stderr, "beadmill: warning: %s\n", e->message);
      break;
    case BM_RUN_ENDED:
      signal(SIGINT, SIG_DFL);
      signal(SIGTERM, SIG_DFL);
      g_sim = NULL;
      if (!p->quiet) progress(e->sim, e->t_end_s, p, 1);
      break;
  }
}

static int cmd_run(int argc, char **argv) {
  options o;
  bm_case *c = load_case(argc, argv, &o);
  if (!c) return 2;
  char out_default[4096];
  if (!o.out_dir) {
    const char *base = strrchr(o.case_path, '/');
    base = base ? base + 1 : o.case_path;
    snprintf(out_default, sizeof out_default, "runs/%.*s", (int)strcspn(base, "."), base);
    o.out_dir = out_default;
  }
  progress_state ps = {.quiet = o.quiet};
  if (!o.quiet) bm_fill_set_progress(fill_progress, NULL, 1.0);
  bm_run_def rd = bm_run_def_default();
  rd.out_dir = o.out_dir;
  rd.restart = o.restart;
  rd.beds_dir = o.beds_dir;
  rd.bed = o.bed;
  rd.force = o.force;
  rd.callback = on_run_event;
  rd.user = &ps;
  bm_run_result res;
  bm_error err;
  const bm_output_def *out = bm_case_output(c);
  if (bm_run_case(c, &rd, &res, &err)) {
    bm_case_free(c);
    return bm_cli_fail(&err);
  }
  int rc = 0;
  const bm_collision_summary *cs = &res.summary;
  if (!o.quiet && isfinite(cs->e_w)) {
    fprintf(stderr, "beadmill: E_w = %.4g +- %.2g J/(kg s) (%.1f %%) over %.4g s after a warm-up of %.4g s "
            "(%s); power %.4g +- %.2g W; %s\n", cs->e_w, cs->e_w_stderr, 100.0 * cs->e_w_rel_error,
            cs->measured_s, cs->warmup_s, cs->warmup_auto ? "found by MSER-5" : "given", cs->power_w,
            cs->power_stderr_w, cs->steady ? "steady" : "NOT steady");
    if (cs->e_w_trend)
      fprintf(stderr, "beadmill: note: E_w drifts by %+.0f%% across the window (t = %.1f), more than the "
              "%.0f%% a steady window may: the mill is not steady yet; a longer warm-up "
              "(statistics.warmup_s) or run would tell\n", 100.0 * cs->e_w_drift, cs->e_w_drift_t,
              100.0 * cs->drift_tolerance);
  }
  if (res.status == BM_STATUS_UNSTEADY)
    fprintf(stderr, "beadmill: note: run.max_duration_s reached before E_w was steady within "
            "statistics.target_rel_error = %g (status \"unsteady\"); a longer run.max_duration_s "
            "would tell\n", bm_case_sim_def(c)->stats.target_rel_error);
  else if (res.stop && strcmp(res.stop, "target_rel_error") == 0)
    fprintf(stderr, "beadmill: E_w steady within statistics.target_rel_error = %g at t = %.4g s\n",
            bm_case_sim_def(c)->stats.target_rel_error, res.time_s);
  if (res.status == BM_STATUS_FINISHED || res.status == BM_STATUS_UNSTEADY) {
    fprintf(stderr, "beadmill: finished; results in %s/ (summary.json, timeseries.csv, spectra.csv, "
            "config.yaml, checkpoint.bin%s%s%s%s%s)\n", o.out_dir, res.probes ? ", probe_*.csv, probes.json, field.*" : "",
            out->pictures && bm_plot_available() ? ", *.png" : "", out->vtk ? ", beads.pvd + vtk/" : "",
            out->trajectory ? ", trajectory.csv" : "", out->contacts ? ", contacts.csv" : "");
  } else if (res.status == BM_STATUS_OUTPUT_FAILED) {
    fprintf(stderr, "beadmill: error: the run went to its end, but %s; summary.json says \"output_failed\" "
            "(if it could be written); what was written is in %s/\n", res.detail, o.out_dir);
    rc = 1;
  } else {
    fprintf(stderr, "beadmill: stopped: %s: %s\nbeadmill: results so far in %s/\n",
            bm_status_name(res.status), res.detail, o.out_dir);
    rc = res.status == BM_STATUS_INTERRUPTED ? 130 : 1;
  }
  bm_case_free(c);
  return rc;
}

/* Take the numeric options names[k] ("--angle 30") out of argv into
 * values[k] (left as they are when absent); the other arguments go to rest.
 * -1 (with a message) for a value that is not a number >= 0. */
static int take_number_options(int argc, char **argv, const char *const *names, int n_names,
                               double *values, char **rest, int *n_rest) {
  *n_rest = 0;
  for (int i = 0; i < argc && *n_rest < 250; ++i) {
    int k = 0;
    while (k < n_names && strcmp(argv[i], names[k])) ++k;
    if (k == n_names || i + 1 >= argc) {
      rest[(*n_rest)++] = argv[i];
      continue;
    }
    char *end;
    double v = strtod(argv[i + 1], &end);
    if (*end || !(v >= 0.0) || !isfinite(v)) {
      fprintf(stderr, "beadmill: error: %s: expected a number >= 0 (got '%s')\n", argv[i], argv[i + 1]);
      return -1;
    }
    values[k] = v;
    ++i;
  }
  return 0;
}

/* beadmill flow: the slurry field along a radius and along the axis, CSV. */
static int cmd_flow(int argc, char **argv) {
  static const char *const names[4] = {"--axial-mm", "--radius-mm", "--time", "--points"};
  double val[4] = {NAN, NAN, INFINITY, 201};
  char *args[256];
  int k;
  if (take_number_options(argc, argv, names, 4, val, args, &k)) return 2;
  const long points = (long)val[3];
  if (points < 2 || points > 1000000) {
    fprintf(stderr, "beadmill: error: --points: 2 to 1000000\n");
    return 2;
  }
  options o;
  bm_case *c = load_case(k, args, &o);
  if (!c) return 2;
  bm_error err;
  const char *path = o.out_dir ? o.out_dir : "flow.csv";
  double t_ax, r_ax;
  int rc = 0;
  if (bm_flow_write_csv(bm_case_sim_def(c), 1e-3 * val[0], 1e-3 * val[1], val[2], (int)points, path, &t_ax,
                        &r_ax, &err))
    rc = err.code == BM_ERR_IO ? bm_cli_fail(&err) : fail_setup(o.case_path, &err);
  else
    fprintf(stderr, "beadmill: wrote %s: %ld points along a radius at %.4g mm from the front lid "
            "and %ld along the axis at radius %.4g mm\n", path, points, 1e3 * t_ax, points, 1e3 * r_ax);
  bm_case_free(c);
  return rc;
}

/* beadmill geometry: the chamber and agitator as STL and VTK surfaces. */
/* beadmill plot DIR: the pictures of a finished run again, from its
 * config.yaml and checkpoint.bin (the views) and its CSV files (the plots). */
/* "png,svg" as BM_PLOT_* bits; 0 for a word that is none of them. */
static int parse_formats(const char *s) {
  static const char *const names[3] = {"png", "svg", "pdf"};
  int bits = 0;
  char buf[256];
  snprintf(buf, sizeof buf, "%s", s);
  for (char *w = strtok(buf, ","); w; w = strtok(NULL, ",")) {
    int k = 0;
    while (k < 3 && strcmp(w, names[k])) ++k;
    if (k == 3) return 0;
    bits |= 1 << k;
  }
  return bits;
}

static int cmd_plot(int argc, char **argv) {
  const char *dir = NULL;
  int formats = 0; /* the run's own */
  for (int i = 0; i < argc; ++i) {
    if (!strcmp(argv[i], "--format") && i + 1 < argc) {
      formats = parse_formats(argv[++i]);
      if (!formats) {
        fprintf(stderr, "beadmill: error: --format: a list of png, svg, pdf, e.g. png,svg (got '%s')\n", argv[i]);
        return 2;
      }
    } else if (argv[i][0] != '-' && !dir) {
      dir = argv[i];
    } else {
      dir = NULL;
      break;
    }
  }
  if (!dir) {
    fprintf(stderr, "beadmill: error: usage: beadmill plot DIR [--format png,svg,pdf] (a folder written by beadmill run)\n");
    return 2;
  }
  if (!bm_plot_available()) {
    fprintf(stderr, "beadmill: error: %s\n", BM_PLOT_UNAVAILABLE);
    return 2;
  }
  bm_error err;
  if (bm_run_remake_pictures_as(dir, formats, &err)) return bm_cli_fail(&err);
  /* the page lists the pictures: remade after them */
  if (bm_report_folder(dir, &err)) return bm_cli_fail(&err);
  fprintf(stderr, "beadmill: pictures and report.html remade in %s/\n", dir);
  return 0;
}

static int cmd_geometry(int argc, char **argv) {
  static const char *const names[2] = {"--angle", "--segments"};
  double val[2] = {0.0, 72};
  char *args[256];
  int k;
  if (take_number_options(argc, argv, names, 2, val, args, &k)) return 2;
  const double angle_deg = val[0];
  const long segments = (long)val[1];
  if (segments < 8 || segments > 100000) {
    fprintf(stderr, "beadmill: error: --segments: 8 to 100000 (got %ld)\n", segments);
    return 2;
  }
  options o;
  bm_case *c = load_case(k, args, &o);
  if (!c) return 2;
  bm_error err;
  const bm_mill_def *m = &bm_case_sim_def(c)->mill;
  const char *dir = o.out_dir ? o.out_dir : "geometry";
  int tri[3], rc = 0;
  if (bm_geometry_write(m, angle_deg * 3.14159265358979323846 / 180.0, (int)segments, dir, tri, &err)) {
    rc = err.code == BM_ERR_IO ? bm_cli_fail(&err) : fail_setup(o.case_path, &err);
  } else {
    static const char *const part[3] = {"chamber", "agitator", "mill"};
    for (int p = 0; p < 3; ++p) fprintf(stderr, "beadmill: %s: %d triangles\n", part[p], tri[p]);
    fprintf(stderr, "beadmill: wrote %s/chamber.stl, agitator.stl and chamber/agitator/mill.vtp at "
            "agitator angle %g deg; free volume %.2f cm3\n", dir, angle_deg, 1e6 * bm_mill_free_volume(m));
    if (bm_case_sim_def(c)->n_meshes > 0) {
      double overlap;
      const double v = bm_sim_def_free_volume(bm_case_sim_def(c), &overlap, &err);
      if (isnan(v) && err.code) rc = fail_setup(o.case_path, &err);
      else
        fprintf(stderr, "beadmill: free volume with the case's walls (its %d meshes and the analytic parts "
                "it keeps): %.2f cm3 (overlapping solids counted once: %.3f cm3)\n",
                bm_case_sim_def(c)->n_meshes, 1e6 * v, 1e6 * overlap);
    }
  }
  bm_case_free(c);
  return rc;
}

/* The whole help text, every command's block in order. */
static void format_usage(char *buf, size_t size) {
  snprintf(buf, size, usage, bm_version());
  size_t n = strlen(buf);
  snprintf(buf + n, size - n, "%s%s%s%s", bm_study_usage, bm_kinetics_usage, bm_bench_usage, usage_end);
}

/* From the line of text starting at p, print lines while keep(line) holds;
 * returns where it stopped. */
static const char *print_lines_from(const char *p, int (*keep)(const char *line, const char *first)) {
  const char *first = p;
  while (*p && keep(p, first)) {
    const char *end = strchr(p, '\n');
    size_t len = end ? (size_t)(end - p + 1) : strlen(p);
    fwrite(p, 1, len, stdout);
    p += len;
  }
  return p;
}

/* A command's block: its first line, then its indented lines up to the next
 * command or a blank line. */
static int in_command_block(const char *line, const char *first) {
  return line == first || (line[0] != '\n' && strncmp(line, "  beadmill ", 11));
}
static int in_section(const char *line, const char *first) {
  (void)first;
  return line[0] != '\n';
}

/* beadmill CMD --help: the command's block of the help text, the options of
 * run and check where CMD takes them, its examples and the exit status; 0 when
 * CMD is not a command. */
static int print_command_help(const char *cmd) {
  static char text[16384];
  format_usage(text, sizeof text);
  char head[64];
  snprintf(head, sizeof head, "\n  beadmill %s", cmd);
  size_t hl = strlen(head);
  const char *p = text;
  const char *blocks_end = strstr(text, "\nOptions of run and check:"); /* then options and examples */
  int found = 0;
  while ((p = strstr(p, head)) != NULL && p < blocks_end) {
    if (p[hl] == ' ' || p[hl] == '\n') {
      if (!found++) printf("Usage:\n");
      p = print_lines_from(p + 1, in_command_block);
    } else {
      p += hl;
    }
  }
  if (!found) return 0;
  if (!strcmp(cmd, "run") || !strcmp(cmd, "check")) {
    printf("\n");
    print_lines_from(blocks_end + 1, in_section);
  }
  const char *ex = strstr(text, "\nExamples:\n");
  int n_ex = 0;
  for (const char *line = ex ? ex + 11 : NULL; line && *line && *line != '\n';) {
    const char *end = strchr(line, '\n');
    size_t len = end ? (size_t)(end - line + 1) : strlen(line);
    if (!strncmp(line + 2, head + 3, hl - 3) && (line[hl - 1] == ' ' || line[hl - 1] == '\n')) {
      if (!n_ex++) printf("\nExamples:\n");
      fwrite(line, 1, len, stdout);
    }
    line += len;
  }
  const char *status = strstr(text, "\nExit status:");
  if (status && (!strcmp(cmd, "run") || !strcmp(cmd, "study"))) fputs(status, stdout);
  printf("\nEvery command: beadmill --help. Every case key: beadmill help case.\n");
  return 1;
}

static int asks_help(int argc, char **argv) {
  for (int i = 2; i < argc; i++)
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) return 1;
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    if (argc >= 3 && !strcmp(argv[1], "help") && !strcmp(argv[2], "case")) {
      bm_case_print_help(stdout);
      return 0;
    }
    if (argc >= 3 && !strcmp(argv[1], "help")) {
      if (print_command_help(argv[2])) return 0;
      fprintf(stderr, "beadmill: error: help: no command '%s' (see beadmill --help)\n", argv[2]);
      return 2;
    }
    static char text[16384];
    format_usage(text, sizeof text);
    fputs(text, stdout);
    return argc < 2 ? 2 : 0;
  }
  if (asks_help(argc, argv) && print_command_help(argv[1])) return 0;
  if (!strcmp(argv[1], "--version")) {
    printf("beadmill %s (git %s)\n", bm_version(), bm_git_hash());
#ifdef BM_HAVE_MPI
    const char *mpi = "across MPI ranks";
#else
    const char *mpi = "one condition after another (no MPI)";
#endif
    printf("pictures: %s\nthreads: %s\nstudies: %s\n", bm_plot_available() ? "PNG (cairo)" : "none (built without cairo)",
           bm_threads_available() ? "OpenMP" : "one (built without OpenMP)", mpi);
    return 0;
  }
  if (!bm_plot_available() && (!strcmp(argv[1], "study") || !strcmp(argv[1], "fit") ||
                               !strcmp(argv[1], "correlate") || !strcmp(argv[1], "predict")))
    fprintf(stderr, "beadmill: note: %s\n", BM_PLOT_UNAVAILABLE);
  if (!strcmp(argv[1], "run")) return cmd_run(argc - 2, argv + 2);
  if (!strcmp(argv[1], "check")) return cmd_check(argc - 2, argv + 2);
  if (!strcmp(argv[1], "geometry")) return cmd_geometry(argc - 2, argv + 2);
  if (!strcmp(argv[1], "flow")) return cmd_flow(argc - 2, argv + 2);
  if (!strcmp(argv[1], "plot")) return cmd_plot(argc - 2, argv + 2);
  if (!strcmp(argv[1], "bench")) return bm_cmd_bench(argc - 2, argv + 2);
  if (!strcmp(argv[1], "study")) return bm_cmd_study(argc - 2, argv + 2);
  if (!strcmp(argv[1], "fit")) return bm_cmd_fit(argc - 2, argv + 2);
  if (!strcmp(argv[1], "correlate")) return bm_cmd_correlate(argc - 2, argv + 2);
  if (!strcmp(argv[1], "predict")) return bm_cmd_predict(argc - 2, argv + 2);
  fprintf(stderr, "beadmill: error: unknown command '%s' (see beadmill --help)\n", argv[1]);
  return 2;
}
