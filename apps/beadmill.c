/* beadmill: the command-line tool. The library does the work; this file reads
 * the command line, decides what to print, and where files go. */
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

#include "beadmill/pictures.h"
#include "beadmill/probes.h"
#include "beadmill/vtk.h"
#include "beadmill/beadmill.h"
#include "beadmill/case.h"
#include "beadmill/geometry.h"
#include "cli.h"
#include "beadmill/output.h"

static const char usage[] =
    "beadmill %s: Discrete Element simulation of the grinding beads in a wet bead mill\n"
    "\n"
    "Usage:\n"
    "  beadmill run CASE.yaml [--out DIR] [--set KEY=VALUE]... [--threads N] [--force]\n"
    "               [--restart DIR|FILE] [--beds DIR] [--quiet]\n"
    "      Run a case. DIR (default: runs/CASE) receives config.yaml (the effective\n"
    "      configuration, every default filled in), summary.json (E_w, collision rates,\n"
    "      agitator torque and power over the measured window), timeseries.csv (one row\n"
    "      per output.interval_s), spectra.csv (collision-energy histograms),\n"
    "      probe_bottom.csv / probe_front.csv (bead speeds where the seed's cameras\n"
    "      looked), field.csv / field.vts (binned fields), PNG pictures (front_view.png,\n"
    "      bottom_view.png, profile_*.png, ew.png, power.png, spectra.png), ParaView\n"
    "      frames (beads.pvd, vtk/), checkpoint.bin, and trajectory.csv / contacts.csv\n"
    "      when the case asks for them (output.trajectory, output.contacts).\n"
    "  beadmill check CASE.yaml [--set KEY=VALUE]...\n"
    "      Load and set up a case without running it: bead count, time-step check.\n"
    "  beadmill geometry CASE.yaml [--out DIR] [--angle DEG] [--segments N]\n"
    "      The mill's chamber and agitator (agitator turned by DEG) as STL and VTK\n"
    "      surfaces for ParaView, in DIR (default geometry/), and its free volume.\n"
    "  beadmill flow CASE.yaml [--out FILE.csv] [--axial-mm T] [--radius-mm R] [--points N]\n"
    "               [--time S]\n"
    "      The slurry's circular and axial velocity along a radius at T mm from the front\n"
    "      lid and along the axis at radius R mm (defaults: mid-shaft, mid-annulus), at\n"
    "      simulated time S (default: full speed), as CSV (default flow.csv).\n"
    "  beadmill plot DIR\n"
    "      Remake the pictures of a finished run in DIR (front and bottom views coloured\n"
    "      by speed, probe profiles, E_w and power, spectra) from its files.\n";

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
    "  --force          Reuse an existing output folder (its files are replaced)\n"
    "  --restart P      Go on from P/checkpoint.bin (or the file P), written at the end of\n"
    "                   every run, on Ctrl-C, and every output.checkpoint_interval_s; the\n"
    "                   run continues bit for bit up to run.duration_s (raise it with --set)\n"
    "  --beds DIR       Where settled beds are kept (default: beside the output folder,\n"
    "                   e.g. runs/beds): a filled mill settles once with the agitator at\n"
    "                   rest, and every later run of the same geometry and fill (at any\n"
    "                   agitator speed) starts from that bed\n"
    "  --quiet          No progress lines\n"
    "\n"
    "Examples:\n"
    "  beadmill run examples/box.yaml --out runs/box\n"
    "  beadmill run examples/box.yaml --out runs/box2 --set run.duration_s=0.2 --threads 2\n"
    "  beadmill run examples/box.yaml --out runs/box3 --restart runs/box --set run.duration_s=0.6\n"
    "  beadmill help case | less\n"
    "  beadmill fit examples/kinetics/sizes_synthetic.csv\n"
    "  beadmill correlate kinetics/fit/fits.json runs/n600 runs/n1200 runs/n2400\n"
    "  beadmill predict kinetics/model/model.json runs/n1800 --times 0:60:61\n"
    "\n"
    "Exit status: 0 finished, 1 the run stopped early (see summary.json status),\n"
    "2 bad input (nothing written), 130 interrupted (Ctrl-C; results so far are kept).\n";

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
        !strcmp(a, "--restart") || !strcmp(a, "--beds")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "beadmill: error: %s needs a value\n", a);
        return -1;
      }
      const char *v = argv[++i];
      if (!strcmp(a, "--out")) o->out_dir = v;
      else if (!strcmp(a, "--restart")) o->restart = v;
      else if (!strcmp(a, "--beds")) o->beds_dir = v;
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
  fprintf(stderr, "beadmill: time step: %.1f steps per contact at the fastest expected impact "
          "(%.3g m/s, contact %.3g s); Rayleigh time %.3g s\n", ts.steps_per_contact,
          ts.impact_speed_m_s, ts.contact_time_s, ts.rayleigh_time_s);
  if (ts.warning)
    fprintf(stderr, "beadmill: warning: fewer than 10 steps per contact: forces and restitution "
            "are resolved coarsely; consider run.dt_s <= %.2g\n", ts.contact_time_s / 10.0);
}

static int cmd_check(int argc, char **argv) {
  options o;
  bm_case *c = load_case(argc, argv, &o);
  if (!c) return 2;
  bm_error err;
  bm_sim *sim = bm_sim_create(bm_case_sim_def(c), &err);
  if (!sim) {
    bm_case_free(c);
    return fail_setup(o.case_path, &err);
  }
  print_setup(sim);
  if (bm_case_sim_def(c)->mill.enabled)
    fprintf(stderr, "beadmill: mill free volume %.2f cm3, agitator %g rpm\n",
            1e6 * bm_mill_free_volume(&bm_case_sim_def(c)->mill), bm_case_sim_def(c)->mill.speed_rpm);
  fprintf(stderr, "beadmill: %s is ready to run\n", o.case_path);
  bm_sim_free(sim);
  bm_case_free(c);
  return 0;
}

/* Progress: a bar redrawn in place on a terminal, plain lines otherwise (a
 * log file). The rate over the last interval gives the ETA (a settling bed
 * gets slower as contacts form); the final line gives the mean. */
typedef struct progress_state {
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

/* The first multiple of every after s, or limit if that comes first. */
static int64_t next_multiple(int64_t s, int64_t every, int64_t limit) {
  int64_t n = (s / every + 1) * every;
  return n < limit ? n : limit;
}

/* ParaView frames: vtk/beads_NNNN.vtp and vtk/agitator_NNNN.vtp, listed in
 * beads.pvd (rewritten whole at every frame, so it is always complete). */
typedef struct vtk_frames {
  int n, cap;
  double *times;
  int *parts;
  char (*files)[64];
} vtk_frames;

static int vtk_add(vtk_frames *v, double t, int part, const char *file) {
  if (v->n == v->cap) {
    int cap = v->cap ? 2 * v->cap : 32;
    double *tt = realloc(v->times, sizeof(double) * cap);
    if (tt) v->times = tt;
    int *pp = realloc(v->parts, sizeof(int) * cap);
    if (pp) v->parts = pp;
    char(*ff)[64] = realloc(v->files, sizeof *ff * cap);
    if (ff) v->files = ff;
    if (!tt || !pp || !ff) return -1;
    v->cap = cap;
  }
  v->times[v->n] = t;
  v->parts[v->n] = part;
  snprintf(v->files[v->n], 64, "%s", file);
  v->n++;
  return 0;
}

static int vtk_frame(const bm_sim *sim, const char *out_dir, vtk_frames *v, bm_error *err) {
  char path[4200], file[64];
  const int k = v->n / 2;
  const double *ev, *en;
  bm_sim_bead_impacts(sim, &ev, &en);
  const int n = bm_sim_bead_count(sim);
  double *energy = malloc(sizeof(double) * (n ? n : 1));
  if (!energy) {
    err->code = BM_ERR_MEMORY;
    snprintf(err->message, sizeof err->message, "out of memory writing a ParaView frame");
    return -1;
  }
  const int32_t *id = bm_sim_ids(sim);
  for (int i = 0; i < n; ++i) energy[i] = en ? en[i] : 0.0;
  bm_vtk_beads b = {.n = n, .x = bm_sim_positions(sim), .v = bm_sim_velocities(sim),
                    .w = bm_sim_angular_velocities(sim), .radius = bm_sim_radii(sim), .id = id,
                    .impact_energy = energy};
  snprintf(file, sizeof file, "vtk/beads_%04d.vtp", k);
  snprintf(path, sizeof path, "%s/%s", out_dir, file);
  int rc = bm_vtk_write_beads(path, &b, err);
  free(energy);
  if (rc || vtk_add(v, bm_sim_time(sim), 0, file)) return -1;
  const bm_mill_def *m = &bm_sim_definition(sim)->mill;
  if (m->enabled) {
    bm_surface surf = {0};
    snprintf(file, sizeof file, "vtk/agitator_%04d.vtp", k);
    snprintf(path, sizeof path, "%s/%s", out_dir, file);
    if (bm_mill_surface(m, bm_sim_agitator_angle(sim), 48, BM_SURFACE_AGITATOR, &surf, err) ||
        bm_vtk_write_surface(path, &surf, err)) {
      bm_surface_free(&surf);
      return -1;
    }
    bm_surface_free(&surf);
    if (vtk_add(v, bm_sim_time(sim), 1, file)) return -1;
  }
  const char *files[4096];
  const int nf = v->n < 4096 ? v->n : 4096;
  for (int i = 0; i < nf; ++i) files[i] = v->files[i];
  snprintf(path, sizeof path, "%s/beads.pvd", out_dir);
  return bm_vtk_write_pvd(path, nf, v->times, v->parts, files, err) ? -1 : 0;
}

/* The chamber as one surface (it does not move). */
static int vtk_chamber(const bm_sim *sim, const char *out_dir, bm_error *err) {
  const bm_mill_def *m = &bm_sim_definition(sim)->mill;
  if (!m->enabled) return 0;
  char path[4200];
  snprintf(path, sizeof path, "%s/vtk/chamber.vtp", out_dir);
  bm_surface surf = {0};
  int rc = bm_mill_surface(m, 0.0, 48, BM_SURFACE_CHAMBER, &surf, err) || bm_vtk_write_surface(path, &surf, err);
  bm_surface_free(&surf);
  return rc ? -1 : 0;
}

static int cmd_run(int argc, char **argv) {
  options o;
  bm_case *c = load_case(argc, argv, &o);
  if (!c) return 2;
  bm_error err;
  char out_default[4096];
  if (!o.out_dir) {
    const char *base = strrchr(o.case_path, '/');
    base = base ? base + 1 : o.case_path;
    snprintf(out_default, sizeof out_default, "runs/%.*s", (int)strcspn(base, "."), base);
    o.out_dir = out_default;
  }
  /* everything that can fail on input fails before anything is written */
  if (bm_cli_dir_has_files(o.out_dir) && !o.force) {
    fprintf(stderr, "beadmill: error: %s already holds files; use --force to reuse it or --out "
            "to choose another folder (nothing was written)\n", o.out_dir);
    bm_case_free(c);
    return 2;
  }
  char restart_path[4200], bed_path[4200];
  bm_cli_bed bed = {0};
  bm_sim *sim;
  if (o.restart) {
    struct stat st;
    if (!stat(o.restart, &st) && S_ISDIR(st.st_mode))
      snprintf(restart_path, sizeof restart_path, "%s/checkpoint.bin", o.restart);
    else
      snprintf(restart_path, sizeof restart_path, "%s", o.restart);
    sim = bm_sim_create_from_checkpoint(bm_case_sim_def(c), restart_path, &err);
  } else {
    char beds[4000];
    bm_cli_beds_dir(o.beds_dir, o.out_dir, beds, sizeof beds);
    sim = bm_cli_create_settled(beds, o.quiet, bm_case_sim_def(c), bed_path, sizeof bed_path, &bed, &err);
  }
  if (!sim) {
    bm_case_free(c);
    return fail_setup(o.case_path, &err);
  }
  if (bm_sim_time(sim) >= bm_case_sim_def(c)->duration_s - 0.5 * bm_sim_dt(sim)) {
    fprintf(stderr, "beadmill: error: the checkpoint is at t = %.9g s, at or past run.duration_s = "
            "%g s: raise it to go on, e.g. --set run.duration_s=%g (nothing was written)\n",
            bm_sim_time(sim), bm_case_sim_def(c)->duration_s, 2.0 * bm_sim_time(sim));
    bm_sim_free(sim);
    bm_case_free(c);
    return 2;
  }
  int rc = 0;
  char path[4200];
  bm_stream traj = {0}, cont = {0};
  bm_probes *probes = NULL;
  vtk_frames frames = {0};
  const bm_output_def *out = bm_case_output(c);
  const bm_sim_def *def = bm_case_sim_def(c);
  if (bm_cli_make_dirs(o.out_dir)) {
    fprintf(stderr, "beadmill: error: cannot create %s: %s\n", o.out_dir, strerror(errno));
    rc = 2;
    goto done;
  }
  snprintf(path, sizeof path, "%s/config.yaml", o.out_dir);
  if (bm_case_write_effective(c, path, &err)) { rc = bm_cli_fail(&err); goto done; }
  if (out->trajectory) {
    snprintf(path, sizeof path, "%s/trajectory.csv", o.out_dir);
    if (bm_stream_open(&traj, path, &err)) { rc = bm_cli_fail(&err); goto done; }
    bm_output_trajectory_header(traj.f);
  }
  if (out->contacts) {
    snprintf(path, sizeof path, "%s/contacts.csv", o.out_dir);
    if (bm_stream_open(&cont, path, &err)) { rc = bm_cli_fail(&err); goto done; }
    bm_output_contacts_header(cont.f);
  }
  if (!o.quiet) print_setup(sim);
  if (out->probes) {
    probes = bm_probes_create(&bm_case_sim_def(c)->probes, sim, &err);
    if (!probes) fprintf(stderr, "beadmill: warning: no probes: %s\n", err.message);
    if (probes && o.restart) { /* go on with the probes of the run restarted from */
      char pp[4300];
      const char *slash = strrchr(restart_path, '/');
      snprintf(pp, sizeof pp, "%.*s%sprobes.bin", slash ? (int)(slash - restart_path) : 0, restart_path,
               slash ? "/" : "");
      struct stat pst;
      if (!stat(pp, &pst) && bm_probes_load(probes, pp, &err))
        fprintf(stderr, "beadmill: warning: %s; the probes start afresh\n", err.message);
    }
  }
  if (out->vtk) {
    snprintf(path, sizeof path, "%s/vtk", o.out_dir);
    if (bm_cli_make_dirs(path) || vtk_chamber(sim, o.out_dir, &err)) { rc = bm_cli_fail(&err); goto done; }
  }

  const double dt = bm_sim_dt(sim);
  const int64_t step0 = bm_sim_steps(sim);
  const int64_t total = step0 + (int64_t)ceil((def->duration_s - bm_sim_time(sim)) / dt - 1e-9);
  const int64_t every_progress = out->interval_s > 0 ? (int64_t)fmax(1.0, round(out->interval_s / dt)) : total;
  const int64_t every_frame = (int64_t)fmax(1.0, round(out->trajectory_interval_s / dt));
  const int64_t every_ckpt = out->checkpoint_interval_s > 0
                                 ? (int64_t)fmax(1.0, round(out->checkpoint_interval_s / dt)) : 0;
  const int64_t every_probe = (int64_t)fmax(1.0, round(out->interval_s / 10.0 / dt));
  const int64_t every_vtk = (int64_t)fmax(1.0, round(out->vtk_interval_s / dt));
  bm_collision_summary cs0;
  bm_sim_collision_summary(sim, &cs0);
  const double warmup = cs0.warmup_s;
  char ckpt_path[4200], probes_path[4200];
  snprintf(ckpt_path, sizeof ckpt_path, "%s/checkpoint.bin", o.out_dir);
  snprintf(probes_path, sizeof probes_path, "%s/probes.bin", o.out_dir);
  if (o.restart && !o.quiet)
    fprintf(stderr, "beadmill: restarting from %s at t = %.9g s (step %lld)\n", restart_path,
            bm_sim_time(sim), (long long)step0);
  g_sim = sim;
  signal(SIGINT, on_sigint);
  signal(SIGTERM, on_sigint);
  const double t0 = now_s();
  progress_state ps = {t0, t0, step0, step0};
  if (traj.f) bm_output_trajectory_frame(traj.f, sim);
  if (out->vtk && vtk_frame(sim, o.out_dir, &frames, &err)) { rc = bm_cli_fail(&err); goto done; }
  while (bm_sim_steps(sim) < total && bm_sim_status(sim) == BM_STATUS_RUNNING) {
    int64_t s = bm_sim_steps(sim);
    int64_t next = total;
    if (traj.f) next = next_multiple(s, every_frame, next);
    if (probes && bm_sim_time(sim) + every_probe * dt > warmup) next = next_multiple(s, every_probe, next);
    if (out->vtk) next = next_multiple(s, every_vtk, next);
    next = next_multiple(s, every_progress, next);
    if (every_ckpt) next = next_multiple(s, every_ckpt, next);
    bm_sim_step(sim, next - s);
    s = bm_sim_steps(sim);
    if (cont.f) {
      size_t n;
      const bm_contact_record *r = bm_sim_take_contact_records(sim, &n);
      bm_output_contacts(cont.f, sim, r, n);
    }
    if (traj.f && s % every_frame == 0) bm_output_trajectory_frame(traj.f, sim);
    if (probes && s % every_probe == 0 && bm_sim_time(sim) > warmup + 0.5 * dt)
      bm_probes_sample(probes, sim, every_probe * dt);
    if (out->vtk && s % every_vtk == 0 && s < total && vtk_frame(sim, o.out_dir, &frames, &err))
      fprintf(stderr, "beadmill: warning: %s\n", err.message);
    if (every_ckpt && s % every_ckpt == 0 && s < total &&
        (bm_sim_write_checkpoint(sim, ckpt_path, &err) || (probes && bm_probes_save(probes, probes_path, &err))))
      fprintf(stderr, "beadmill: warning: %s\n", err.message);
    if (!o.quiet && s % every_progress == 0 && s < total && now_s() - ps.last_wall > 1.0)
      progress(sim, def->duration_s, &ps, 0);
  }
  const double wall = now_s() - t0;
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  g_sim = NULL;
  if (!o.quiet) progress(sim, def->duration_s, &ps, 1);
  if (bm_stream_close(&traj, &err) || bm_stream_close(&cont, &err)) { rc = bm_cli_fail(&err); goto done; }
  if (bm_sim_write_checkpoint(sim, ckpt_path, &err) || (probes && bm_probes_save(probes, probes_path, &err))) {
    rc = bm_cli_fail(&err);
    goto done;
  }
  bm_run_info info = {.case_path = o.case_path, .wall_time_s = wall,
                      .steps_run = bm_sim_steps(sim) - step0, .requested_s = def->duration_s,
                      .bed_path = bed.used ? bed_path : NULL, .bed_reused = bed.reused,
                      .settle_s = bed.settle_s, .settle_wall_s = bed.settle_wall_s};
  snprintf(path, sizeof path, "%s/timeseries.csv", o.out_dir);
  if (bm_output_write_timeseries(sim, path, &err)) { rc = bm_cli_fail(&err); goto done; }
  snprintf(path, sizeof path, "%s/spectra.csv", o.out_dir);
  if (bm_output_write_spectra(sim, path, &err)) { rc = bm_cli_fail(&err); goto done; }
  snprintf(path, sizeof path, "%s/summary.json", o.out_dir);
  if (bm_output_write_summary(sim, &info, path, &err)) { rc = bm_cli_fail(&err); goto done; }
  if (out->vtk && vtk_frame(sim, o.out_dir, &frames, &err)) { rc = bm_cli_fail(&err); goto done; }
  if (probes && bm_probes_write(probes, o.out_dir, &err)) { rc = bm_cli_fail(&err); goto done; }
  if (out->pictures && (bm_pictures_views(sim, o.out_dir, &err) || bm_pictures_plots(o.out_dir, &err))) {
    rc = bm_cli_fail(&err);
    goto done;
  }
  bm_status st = bm_sim_status(sim);
  bm_collision_summary cs;
  bm_sim_collision_summary(sim, &cs);
  if (!o.quiet && isfinite(cs.e_w)) {
    fprintf(stderr, "beadmill: E_w = %.4g +- %.2g J/(kg s) over %.4g s after a warm-up of %.4g s; "
            "power %.4g +- %.2g W\n", cs.e_w, cs.e_w_stderr, cs.measured_s, cs.warmup_s, cs.power_w,
            cs.power_stderr_w);
    /* each half has sqrt(2) times the error, their difference 2 times: a
     * steady run keeps it within twice that */
    const double change = cs.e_w_second_half - cs.e_w_first_half;
    if (isfinite(change) && isfinite(cs.e_w_stderr) && fabs(change) > 4.0 * cs.e_w_stderr)
      fprintf(stderr, "beadmill: note: E_w changed by %+.0f%% from the first to the second half of the "
              "window, more than its error allows: the mill is not steady yet; a longer warm-up "
              "(statistics.warmup_s) or run would tell\n", 100.0 * change / cs.e_w);
  }
  if (st == BM_STATUS_RUNNING || st == BM_STATUS_FINISHED) {
    fprintf(stderr, "beadmill: finished; results in %s/ (summary.json, timeseries.csv, spectra.csv, "
            "config.yaml, checkpoint.bin%s%s%s%s%s)\n", o.out_dir, probes ? ", probe_*.csv, field.*" : "",
            out->pictures ? ", *.png" : "", out->vtk ? ", beads.pvd + vtk/" : "",
            out->trajectory ? ", trajectory.csv" : "", out->contacts ? ", contacts.csv" : "");
  } else {
    fprintf(stderr, "beadmill: stopped: %s: %s\nbeadmill: results so far in %s/\n",
            bm_status_name(st), bm_sim_status_detail(sim), o.out_dir);
    rc = st == BM_STATUS_INTERRUPTED ? 130 : 1;
  }
done:
  if (traj.f) bm_stream_close(&traj, NULL);
  if (cont.f) bm_stream_close(&cont, NULL);
  bm_probes_free(probes);
  free(frames.times);
  free(frames.parts);
  free(frames.files);
  bm_sim_free(sim);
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
  const double axial_mm = val[0], radius_mm = val[1], time_s = val[2];
  const long points = (long)val[3];
  if (points < 2 || points > 1000000) {
    fprintf(stderr, "beadmill: error: --points: 2 to 1000000\n");
    return 2;
  }
  options o;
  bm_case *c = load_case(k, args, &o);
  if (!c) return 2;
  bm_error err;
  const bm_sim_def *def = bm_case_sim_def(c);
  const bm_mill_def *m = &def->mill;
  if (!m->enabled || !def->slurry.enabled) {
    fprintf(stderr, "beadmill: error: %s: the flow needs a mill and a slurry (chamber and slurry "
            "sections)\n", o.case_path);
    bm_case_free(c);
    return 2;
  }
  const double ro = 0.5 * m->chamber_diameter_m, ri = 0.5 * m->shaft_diameter_m;
  const double t_ax = isnan(axial_mm) ? 0.5 * (m->shaft_start_m + m->chamber_length_m) : 1e-3 * axial_mm;
  const double r_ax = isnan(radius_mm) ? 0.5 * (ri + ro) : 1e-3 * radius_mm;
  double ax[3], e1[3], e2[3];
  bm_mill_frame(m, ax, e1, e2);
  const int n = (int)points;
  double *x = malloc(sizeof(double) * 6 * (size_t)n), *u = malloc(sizeof(double) * 6 * (size_t)n);
  if (!x || !u) { free(x); free(u); bm_case_free(c); return 2; }
  for (int i = 0; i < n; ++i) {
    const double f = (double)i / (n - 1);
    for (int j = 0; j < 3; ++j) {
      /* the radial line along e1 at axial t_ax; the axial line at radius r_ax along e1 */
      x[3 * i + j] = m->origin_m[j] + t_ax * ax[j] + f * ro * e1[j];
      x[3 * (n + i) + j] = m->origin_m[j] + f * m->chamber_length_m * ax[j] + r_ax * e1[j];
    }
  }
  int rc = 0;
  if (bm_slurry_field(def, time_s, 2 * n, x, u, &err)) rc = fail_setup(o.case_path, &err);
  const char *path = o.out_dir ? o.out_dir : "flow.csv";
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = rc ? NULL : fopen(tmp, "w");
  if (!rc && !f) {
    fprintf(stderr, "beadmill: error: %s: cannot write: %s\n", tmp, strerror(errno));
    rc = 2;
  }
  if (f) {
    fprintf(f, "line,r_m,axial_m,v_theta_m_s,u_axial_m_s\n");
    for (int i = 0; i < 2 * n; ++i) {
      const double *ui = &u[3 * i];
      double d[3], th[3], rv[3];
      for (int j = 0; j < 3; ++j) d[j] = x[3 * i + j] - m->origin_m[j];
      const double t = d[0] * ax[0] + d[1] * ax[1] + d[2] * ax[2];
      for (int j = 0; j < 3; ++j) rv[j] = d[j] - t * ax[j];
      const double r = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
      /* theta direction = axis x e1 = e2 on these lines */
      for (int j = 0; j < 3; ++j) th[j] = e2[j];
      fprintf(f, "%s,%.9g,%.9g,%.9g,%.9g\n", i < n ? "radial" : "axial", r, t,
              ui[0] * th[0] + ui[1] * th[1] + ui[2] * th[2], ui[0] * ax[0] + ui[1] * ax[1] + ui[2] * ax[2]);
    }
    if (ferror(f) | fclose(f) || rename(tmp, path)) {
      fprintf(stderr, "beadmill: error: %s: write failed\n", path);
      rc = 2;
    } else {
      fprintf(stderr, "beadmill: wrote %s: %d points along a radius at %.4g mm from the front lid "
              "and %d along the axis at radius %.4g mm\n", path, n, 1e3 * t_ax, n, 1e3 * r_ax);
    }
  }
  free(x);
  free(u);
  bm_case_free(c);
  return rc;
}

/* beadmill geometry: the chamber and agitator as STL and VTK surfaces. */
/* beadmill plot DIR: the pictures of a finished run again, from its
 * config.yaml and checkpoint.bin (the views) and its CSV files (the plots). */
static int cmd_plot(int argc, char **argv) {
  if (argc != 1 || argv[0][0] == '-') {
    fprintf(stderr, "beadmill: error: usage: beadmill plot DIR (a folder written by beadmill run)\n");
    return 2;
  }
  const char *dir = argv[0];
  char cfg[4200], ckpt[4200];
  snprintf(cfg, sizeof cfg, "%s/config.yaml", dir);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint.bin", dir);
  bm_error err;
  bm_case *c = bm_case_load(cfg, NULL, 0, &err);
  if (!c) return bm_cli_fail(&err);
  int rc = 0;
  bm_sim *sim = bm_sim_create_from_checkpoint(bm_case_sim_def(c), ckpt, &err);
  if (!sim || bm_pictures_views(sim, dir, &err) || bm_pictures_plots(dir, &err)) rc = bm_cli_fail(&err);
  else fprintf(stderr, "beadmill: pictures remade in %s/\n", dir);
  bm_sim_free(sim);
  bm_case_free(c);
  return rc;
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
  if (!m->enabled) {
    fprintf(stderr, "beadmill: error: %s has no mill (no chamber section)\n", o.case_path);
    bm_case_free(c);
    return 2;
  }
  if (bm_mill_check(m, &err)) {
    bm_case_free(c);
    return fail_setup(o.case_path, &err);
  }
  const char *dir = o.out_dir ? o.out_dir : "geometry";
  if (bm_cli_make_dirs(dir)) {
    fprintf(stderr, "beadmill: error: cannot create %s: %s\n", dir, strerror(errno));
    bm_case_free(c);
    return 2;
  }
  const double angle = angle_deg * 3.14159265358979323846 / 180.0;
  const struct { int which; const char *name; } parts[3] = {
      {BM_SURFACE_CHAMBER, "chamber"}, {BM_SURFACE_AGITATOR, "agitator"},
      {BM_SURFACE_CHAMBER | BM_SURFACE_AGITATOR, "mill"}};
  int rc = 0;
  for (int p = 0; p < 3 && !rc; ++p) {
    bm_surface surf;
    char path[4200];
    if (bm_mill_surface(m, angle, (int)segments, parts[p].which, &surf, &err)) { rc = bm_cli_fail(&err); break; }
    snprintf(path, sizeof path, "%s/%s.stl", dir, parts[p].name);
    if (p < 2 && bm_surface_write_stl(&surf, path, parts[p].name, &err)) rc = bm_cli_fail(&err);
    snprintf(path, sizeof path, "%s/%s.vtp", dir, parts[p].name);
    if (!rc && bm_surface_write_vtp(&surf, path, &err)) rc = bm_cli_fail(&err);
    if (!rc)
      fprintf(stderr, "beadmill: %s: %d triangles\n", parts[p].name, surf.n_triangles);
    bm_surface_free(&surf);
  }
  if (!rc)
    fprintf(stderr, "beadmill: wrote %s/chamber.stl, agitator.stl and chamber/agitator/mill.vtp at "
            "agitator angle %g deg; free volume %.2f cm3\n", dir, angle_deg,
            1e6 * bm_mill_free_volume(m));
  bm_case_free(c);
  return rc;
}

int main(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    if (argc >= 3 && !strcmp(argv[1], "help") && !strcmp(argv[2], "case")) {
      bm_case_print_help(stdout);
      return 0;
    }
    printf(usage, bm_version());
    fputs(bm_kinetics_usage, stdout);
    fputs(bm_bench_usage, stdout);
    fputs(usage_end, stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("beadmill %s (git %s)\n", bm_version(), bm_git_hash());
    return 0;
  }
  if (!strcmp(argv[1], "run")) return cmd_run(argc - 2, argv + 2);
  if (!strcmp(argv[1], "check")) return cmd_check(argc - 2, argv + 2);
  if (!strcmp(argv[1], "geometry")) return cmd_geometry(argc - 2, argv + 2);
  if (!strcmp(argv[1], "flow")) return cmd_flow(argc - 2, argv + 2);
  if (!strcmp(argv[1], "plot")) return cmd_plot(argc - 2, argv + 2);
  if (!strcmp(argv[1], "bench")) return bm_cmd_bench(argc - 2, argv + 2);
  if (!strcmp(argv[1], "fit")) return bm_cmd_fit(argc - 2, argv + 2);
  if (!strcmp(argv[1], "correlate")) return bm_cmd_correlate(argc - 2, argv + 2);
  if (!strcmp(argv[1], "predict")) return bm_cmd_predict(argc - 2, argv + 2);
  fprintf(stderr, "beadmill: error: unknown command '%s' (see beadmill --help)\n", argv[1]);
  return 2;
}
