/* beadmill bench: the speed of one case, measured the way bench/ compares
 * codes: from the settled bed, the agitator started from rest, a warm-up,
 * then a fixed number of timed steps with the full physics on. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "beadmill/case.h"
#include "beadmill/checkpoint.h"
#include "beadmill/run.h"
#include "cli.h"

const char bm_bench_usage[] =
    "  beadmill bench [CASE.yaml] [--dry|--wet] [--bead-mm D] [--threads N|N,M,...]\n"
    "                 [--block N] [--warmup N] [--steps N] [--set KEY=VALUE]... [--beds DIR]\n"
    "                 [--bed FILE] [--against VARIANT]\n"
    "      Speed of a case (default examples/minizeta.yaml): from its settled bed (made\n"
    "      once, kept in DIR, default runs/beds), the agitator started from rest, N warm-up\n"
    "      steps (default 2000), then N timed steps (default 10000). Prints bead-steps/s,\n"
    "      the time per phase, contacts and pairs per bead, and the peak memory per bead,\n"
    "      and a last line 'bench: key=value ...' for scripts (bench/run.sh).\n"
    "      --threads 1,2: thread scaling, measured in one run: the timed steps are run\n"
    "      for each count, in turns of --block steps (default 250), so that a machine\n"
    "      whose speed drifts slows every count alike; prints each count's speed and\n"
    "      its ratio to the first's ('bench: ... scaling=...'). --bead-mm D: the charge's\n"
    "      beads of D mm (the same volume of beads), the step scaled with D so that a\n"
    "      contact takes as many steps (unless --set run.dt_s=...); 1 mm is about 230,000\n"
    "      beads in the MiniZeta, 0.5 mm 1.8 million. --bed FILE: start from\n"
    "      that settled bed of another set-up with the same beads (a meshed mill timed\n"
    "      from its analytic twin's bed, bench/mesh_speed.sh).\n"
    "      --against VARIANT (for developers, with --threads N,N): the first count's\n"
    "      turns run an older variant of one pass, the second's the default, with the\n"
    "      same results; the second's ratio is the default's speed-up. VARIANT:\n"
    "      scalar-scan (the pair search without AVX-512), any-radius (the pair loop's\n"
    "      path for beads of several sizes, on beads of one), split-kicks (a step's\n"
    "      two half kicks in passes of their own, not joined to the next step's),\n"
    "      no-prefetch (the pair loop without its prefetch of the partners' motion).\n";

static void on_bed_event(const bm_run_event *e, void *quiet) {
  bm_cli_print_bed_event(e, *(const int *)quiet);
}

static int bench_error(const char *what) {
  fprintf(stderr, "beadmill: error: bench: %s (see beadmill --help)\n", what);
  return 2;
}

/* "1,2" into counts[]: how many, or -1. */
static int parse_thread_list(const char *s, int counts[8]) {
  int n = 0;
  while (*s) {
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || v < 1 || v > 4096 || n == 8) return -1;
    counts[n++] = (int)v;
    if (*end == ',') ++end;
    else if (*end) return -1;
    s = end;
  }
  return n;
}

/* Scaling: a line per count and the 'bench:' line. */
static void print_scaling(const bm_bench_result *r, const char *case_path, const bm_sim_def *def,
                          const int *counts, int n_counts, long long steps, long long block,
                          const char *against) {
  const int n = r->beads;
  const double rate0 = (double)n * (double)steps / r->wall_s[0];
  for (int c = 0; c < n_counts; ++c) {
    const double rate = (double)n * (double)steps / r->wall_s[c];
    if (against)
      printf("%d thread%s, %s: %.4g bead-steps/s, %.3f times the %s; phases (s):", counts[c],
             counts[c] == 1 ? "" : "s", c == 0 ? against : "default", rate, rate / rate0, against);
    else
      printf("%d thread%s: %.4g bead-steps/s, %.3f times %d thread%s; phases (s):", counts[c],
             counts[c] == 1 ? " " : "s", rate, rate / rate0, counts[0], counts[0] == 1 ? "" : "s");
    for (int k = 0; k < BM_BENCH_PHASES; ++k) printf(" %s %.3f", bm_bench_phase_names[k], r->phase_s[c][k]);
    printf("\n");
  }
  printf("bench: case=%s beads=%d diameter_mm=%g wet=%d steps=%lld block=%lld", case_path, n,
         def->fill.diameter_m * 1e3, def->slurry.enabled, steps, block);
  if (against) printf(" against=%s", against);
  for (int c = 0; c < n_counts; ++c)
    printf(" threads=%d wall_s=%.4f bead_steps_per_s=%.6g scaling=%.4f", counts[c], r->wall_s[c],
           (double)n * (double)steps / r->wall_s[c], (double)n * (double)steps / r->wall_s[c] / rate0);
  printf("\n");
}

static int parse_count(const char *s, long long *out) {
  char *end;
  long long v = strtoll(s, &end, 10);
  if (!*s || *end || v < 0) return -1;
  *out = v;
  return 0;
}

int bm_cmd_bench(int argc, char **argv) {
  const char *case_path = "examples/minizeta.yaml", *beds = "runs/beds", *bed_file = NULL;
  const char *overrides[256 + 8]; /* --set, plus the bench's own */
  int n_over = 0, quiet = 0;
  long long warmup = 2000, steps = 10000, block = 250;
  char bead_set[64] = "", thread_set[64] = "";
  int counts[8], n_counts = 0;
  const char *thread_list = "";
  const char *wet_set = NULL;
  int against = BM_BENCH_AGAINST_NONE;
  const char *against_name = NULL;
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    int has = i + 1 < argc;
    if (!strcmp(a, "--dry")) wet_set = "slurry.enabled=false";
    else if (!strcmp(a, "--wet")) wet_set = "slurry.enabled=true";
    else if (!strcmp(a, "--quiet")) quiet = 1;
    else if (!strcmp(a, "--bead-mm") && has) snprintf(bead_set, sizeof bead_set, "beads.diameter_mm=%s", argv[++i]);
    else if (!strcmp(a, "--threads") && has) {
      thread_list = argv[++i];
      n_counts = parse_thread_list(thread_list, counts);
      if (n_counts < 1) return bench_error("--threads: a count, or counts separated by commas (1,2)");
      int most = 0;
      for (int c = 0; c < n_counts; ++c) most = counts[c] > most ? counts[c] : most;
      snprintf(thread_set, sizeof thread_set, "run.threads=%d", most); /* made for the most */
    } else if (!strcmp(a, "--block") && has) {
      if (parse_count(argv[++i], &block) || block < 1) return bench_error("--block: a count of steps >= 1");
    }
    else if (!strcmp(a, "--warmup") && has) {
      if (parse_count(argv[++i], &warmup)) return bench_error("--warmup: a count of steps >= 0");
    } else if (!strcmp(a, "--steps") && has) {
      if (parse_count(argv[++i], &steps) || steps < 1) return bench_error("--steps: a count of steps >= 1");
    } else if (!strcmp(a, "--set") && has) {
      if (n_over == 256) return bench_error("too many --set");
      overrides[n_over++] = argv[++i];
    } else if (!strcmp(a, "--beds") && has) beds = argv[++i];
    else if (!strcmp(a, "--bed") && has) bed_file = argv[++i];
    else if (!strcmp(a, "--against") && has) {
      const char *v = argv[++i];
      against_name = v;
      if (!strcmp(v, "scalar-scan")) against = BM_BENCH_AGAINST_SCALAR_SCAN;
      else if (!strcmp(v, "any-radius")) against = BM_BENCH_AGAINST_ANY_RADIUS;
      else if (!strcmp(v, "split-kicks")) against = BM_BENCH_AGAINST_SPLIT_KICKS;
      else if (!strcmp(v, "no-prefetch")) against = BM_BENCH_AGAINST_NO_PREFETCH;
      else return bench_error("--against: scalar-scan, any-radius, split-kicks or no-prefetch");
    } else if (a[0] == '-') {
      char msg[300];
      snprintf(msg, sizeof msg, "unknown option or missing value: %s", a);
      return bench_error(msg);
    } else case_path = a;
  }
  if (against && n_counts != 2)
    return bench_error("--against: with two thread counts (--threads 2,2): the first runs the older variant");
  if (wet_set) overrides[n_over++] = wet_set;
  /* --bead-mm: the step scaled with the diameter, so that a contact takes as
   * many steps as in the case (a Hertz contact lasts in proportion to the
   * diameter), unless run.dt_s is set */
  char dt_set[64] = "";
  int dt_given = 0;
  for (int k = 0; k < n_over; ++k) dt_given |= !strncmp(overrides[k], "run.dt_s=", 9);
  if (bead_set[0] && !dt_given) {
    bm_error e0;
    bm_case *c0 = bm_case_load(case_path, overrides, n_over, &e0);
    if (!c0) return bm_cli_fail(&e0);
    const double dt0 = bm_case_sim_def(c0)->dt_s, d0 = bm_case_sim_def(c0)->fill.diameter_m;
    bm_case_free(c0);
    const double d = atof(bead_set + strlen("beads.diameter_mm=")) * 1e-3;
    if (dt0 > 0.0 && d0 > 0.0 && d > 0.0) snprintf(dt_set, sizeof dt_set, "run.dt_s=%.6g", dt0 * d / d0);
  }
  if (bead_set[0]) overrides[n_over++] = bead_set;
  if (dt_set[0]) overrides[n_over++] = dt_set;
  if (thread_set[0]) overrides[n_over++] = thread_set;
  /* No ramp, as in the LIGGGHTS deck; the run lasts the steps asked for, and
   * its statistics window is the timed part. */
  overrides[n_over++] = "agitator.ramp_s=0";
  bm_error err;
  bm_case *c = bm_case_load(case_path, overrides, n_over, &err);
  if (!c) return bm_cli_fail(&err);
  const double dt = bm_case_sim_def(c)->dt_s;
  bm_case_free(c);
  char dur[64], warm[64];
  const long long timed = steps * (n_counts > 1 ? n_counts : 1);
  snprintf(dur, sizeof dur, "run.duration_s=%.17g", dt * (double)(warmup + timed + 1));
  snprintf(warm, sizeof warm, "statistics.warmup_s=%.17g", dt * (double)warmup);
  overrides[n_over++] = dur;
  overrides[n_over++] = warm;
  c = bm_case_load(case_path, overrides, n_over, &err);
  if (!c) return bm_cli_fail(&err);
  const bm_sim_def *def = bm_case_sim_def(c);
  bm_bed_report bed;
  bm_sim *sim = bed_file ? bm_sim_create_from_bed(def, bed_file, &err)
                         : bm_bed_create_settled(def, beds, on_bed_event, &quiet, &bed, &err);
  if (!sim) {
    bm_case_free(c);
    return bm_cli_fail(&err);
  }
  const int n = bm_sim_bead_count(sim);
  if (!quiet && n_counts > 1)
    fprintf(stderr, "beadmill: bench: %s, %d beads of %g mm, %s: %lld warm-up steps on %d threads, "
            "then %lld timed steps on each of %s threads, in turns of %lld\n", case_path, n,
            def->fill.diameter_m * 1e3, def->slurry.enabled ? "wet" : "dry", warmup, bm_sim_threads(sim),
            steps, thread_list, block);
  else if (!quiet)
    fprintf(stderr, "beadmill: bench: %s, %d beads of %g mm, %s, %d thread%s: %lld warm-up and "
            "%lld timed steps\n", case_path, n, def->fill.diameter_m * 1e3,
            def->slurry.enabled ? "wet" : "dry", bm_sim_threads(sim),
            bm_sim_threads(sim) == 1 ? "" : "s", warmup, steps);
  bm_bench_def bd = bm_bench_def_default();
  bd.warmup_steps = warmup;
  bd.steps = steps;
  bd.block = block;
  bd.against = against;
  bd.n_counts = n_counts > 1 ? n_counts : 0;
  for (int k = 0; k < n_counts && k < BM_BENCH_MAX_COUNTS; ++k) bd.counts[k] = counts[k];
  bm_bench_result br;
  int rc = 0;
  if (bm_bench_run(sim, &bd, &br, &err)) {
    fprintf(stderr, "beadmill: error: bench: %s\n", err.message);
    rc = 1;
  } else if (br.status != BM_STATUS_RUNNING) {
    fprintf(stderr, "beadmill: error: bench: the run stopped: %s\n", bm_status_name(br.status));
    rc = 1;
  }
  if (n_counts > 1) {
    if (rc == 0) print_scaling(&br, case_path, def, counts, n_counts, steps, block, against_name);
    bm_sim_free(sim);
    bm_case_free(c);
    return rc;
  }
  const double wall = br.wall_s[0];
  int64_t bb, bw, pb, pw;
  bm_sim_contact_counts(sim, &bb, &bw);
  bm_sim_pair_counts(sim, &pb, &pw);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  const double peak = (double)ru.ru_maxrss * 1024.0; /* Linux: KiB */
  const double rate = (double)n * (double)steps / wall;
  const double *ph = br.phase_s[0];
  double other = wall;
  for (int k = 0; k < BM_BENCH_PHASES; ++k) other -= ph[k];
  const long long rebuilds = (long long)br.rebuilds;
  if (rc == 0) {
    printf("%.4g bead-steps/s: %d beads x %lld steps in %.2f s (%.1f ns per bead-step per thread)\n",
           rate, n, steps, wall, 1e9 * wall * bm_sim_threads(sim) / ((double)n * (double)steps));
    printf("phases:");
    for (int k = 0; k < BM_BENCH_PHASES; ++k) printf(" %s %.1f%%", bm_bench_phase_names[k], 100.0 * ph[k] / wall);
    printf(" other %.1f%%; %lld rebuilds (every %.1f steps) and %lld of the wall list alone\n",
           100.0 * other / wall, rebuilds, rebuilds ? (double)steps / (double)rebuilds : INFINITY,
           (long long)br.wall_rebuilds);
    printf("per bead: %.3g bead-bead and %.3g bead-wall contacts, %.3g bead-bead pairs and %.3g "
           "wall candidates listed\n", 2.0 * (double)bb / n, (double)bw / n, 2.0 * (double)pb / n,
           (double)pw / n);
    printf("peak memory %.1f MB, %.0f bytes per bead\n", peak / 1e6, peak / n);
    printf("bench: case=%s beads=%d diameter_mm=%g wet=%d threads=%d steps=%lld wall_s=%.4f "
           "bead_steps_per_s=%.6g body_s=%.4f neighbour_s=%.4f contact_s=%.4f walls_s=%.4f integrate_s=%.4f "
           "statistics_s=%.4f other_s=%.4f rebuilds=%lld wall_rebuilds=%lld contacts_per_bead=%.4g pairs_per_bead=%.4g "
           "bead_contacts_per_bead=%.4g wall_contacts_per_bead=%.4g wall_candidates_per_bead=%.4g "
           "peak_bytes_per_bead=%.0f\n",
           case_path, n, def->fill.diameter_m * 1e3, def->slurry.enabled, bm_sim_threads(sim), steps,
           wall, rate, ph[0], ph[1], ph[2], ph[3], ph[4], ph[5], other, rebuilds, (long long)br.wall_rebuilds,
           (2.0 * (double)bb + (double)bw) / n, 2.0 * (double)pb / n, 2.0 * (double)bb / n, (double)bw / n,
           (double)pw / n, peak / n);
  }
  bm_sim_free(sim);
  bm_case_free(c);
  return rc;
}
