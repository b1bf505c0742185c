/* beadmill bench: the speed of one case, measured the way bench/ compares
 * codes: from the settled bed, the agitator started from rest, a warm-up,
 * then a fixed number of timed steps with the full physics on. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "beadmill/case.h"
#include "cli.h"

const char bm_bench_usage[] =
    "  beadmill bench [CASE.yaml] [--dry|--wet] [--bead-mm D] [--threads N] [--warmup N]\n"
    "                 [--steps N] [--set KEY=VALUE]... [--beds DIR]\n"
    "      Speed of a case (default examples/minizeta.yaml): from its settled bed (made\n"
    "      once, kept in DIR, default runs/beds), the agitator started from rest, N warm-up\n"
    "      steps (default 2000), then N timed steps (default 10000). Prints bead-steps/s,\n"
    "      the time per phase, contacts and pairs per bead, and the peak memory per bead,\n"
    "      and a last line 'bench: key=value ...' for scripts (bench/run.sh).\n";

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_error(const char *what) {
  fprintf(stderr, "beadmill: error: bench: %s (see beadmill --help)\n", what);
  return 2;
}

static int parse_count(const char *s, long long *out) {
  char *end;
  long long v = strtoll(s, &end, 10);
  if (!*s || *end || v < 0) return -1;
  *out = v;
  return 0;
}

int bm_cmd_bench(int argc, char **argv) {
  const char *case_path = "examples/minizeta.yaml", *beds = "runs/beds";
  const char *overrides[256 + 8]; /* --set, plus the bench's own */
  int n_over = 0, quiet = 0;
  long long warmup = 2000, steps = 10000;
  char bead_set[64] = "", thread_set[64] = "";
  const char *wet_set = NULL;
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    int has = i + 1 < argc;
    if (!strcmp(a, "--dry")) wet_set = "slurry.enabled=false";
    else if (!strcmp(a, "--wet")) wet_set = "slurry.enabled=true";
    else if (!strcmp(a, "--quiet")) quiet = 1;
    else if (!strcmp(a, "--bead-mm") && has) snprintf(bead_set, sizeof bead_set, "beads.diameter_mm=%s", argv[++i]);
    else if (!strcmp(a, "--threads") && has) snprintf(thread_set, sizeof thread_set, "run.threads=%s", argv[++i]);
    else if (!strcmp(a, "--warmup") && has) {
      if (parse_count(argv[++i], &warmup)) return bench_error("--warmup: a count of steps >= 0");
    } else if (!strcmp(a, "--steps") && has) {
      if (parse_count(argv[++i], &steps) || steps < 1) return bench_error("--steps: a count of steps >= 1");
    } else if (!strcmp(a, "--set") && has) {
      if (n_over == 256) return bench_error("too many --set");
      overrides[n_over++] = argv[++i];
    } else if (!strcmp(a, "--beds") && has) beds = argv[++i];
    else if (a[0] == '-') {
      char msg[300];
      snprintf(msg, sizeof msg, "unknown option or missing value: %s", a);
      return bench_error(msg);
    } else case_path = a;
  }
  if (wet_set) overrides[n_over++] = wet_set;
  if (bead_set[0]) overrides[n_over++] = bead_set;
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
  snprintf(dur, sizeof dur, "run.duration_s=%.17g", dt * (double)(warmup + steps + 1));
  snprintf(warm, sizeof warm, "statistics.warmup_s=%.17g", dt * (double)warmup);
  overrides[n_over++] = dur;
  overrides[n_over++] = warm;
  c = bm_case_load(case_path, overrides, n_over, &err);
  if (!c) return bm_cli_fail(&err);
  const bm_sim_def *def = bm_case_sim_def(c);
  char bed_path[4200];
  bm_cli_bed bed = {0};
  bm_sim *sim = bm_cli_create_settled(beds, quiet, def, bed_path, sizeof bed_path, &bed, &err);
  if (!sim) {
    bm_case_free(c);
    return bm_cli_fail(&err);
  }
  const int n = bm_sim_bead_count(sim);
  if (!quiet)
    fprintf(stderr, "beadmill: bench: %s, %d beads of %g mm, %s, %d thread%s: %lld warm-up and "
            "%lld timed steps\n", case_path, n, def->fill.diameter_m * 1e3,
            def->slurry.enabled ? "wet" : "dry", bm_sim_threads(sim),
            bm_sim_threads(sim) == 1 ? "" : "s", warmup, steps);
  int rc = 0;
  bm_status st = warmup > 0 ? bm_sim_step(sim, warmup) : BM_STATUS_RUNNING;
  bm_profile p0 = bm_sim_profile(sim);
  double t0 = wall_s();
  if (st == BM_STATUS_RUNNING) st = bm_sim_step(sim, steps);
  double wall = wall_s() - t0;
  bm_profile p1 = bm_sim_profile(sim);
  if (st != BM_STATUS_RUNNING) {
    fprintf(stderr, "beadmill: error: bench: the run stopped: %s\n", bm_status_name(st));
    rc = 1;
  }
  int64_t bb, bw, pb, pw;
  bm_sim_contact_counts(sim, &bb, &bw);
  bm_sim_pair_counts(sim, &pb, &pw);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  const double peak = (double)ru.ru_maxrss * 1024.0; /* Linux: KiB */
  const double rate = (double)n * (double)steps / wall;
  const double ph[6] = {p1.body_s - p0.body_s, p1.neighbor_s - p0.neighbor_s, p1.contact_s - p0.contact_s,
                        p1.wall_s - p0.wall_s, p1.integrate_s - p0.integrate_s,
                        p1.statistics_s - p0.statistics_s};
  static const char *const names[6] = {"body+slurry", "neighbour", "contact", "walls", "integrate",
                                       "statistics"};
  double other = wall;
  for (int k = 0; k < 6; ++k) other -= ph[k];
  const long long rebuilds = (long long)(p1.rebuilds - p0.rebuilds);
  if (rc == 0) {
    printf("%.4g bead-steps/s: %d beads x %lld steps in %.2f s (%.1f ns per bead-step per thread)\n",
           rate, n, steps, wall, 1e9 * wall * bm_sim_threads(sim) / ((double)n * (double)steps));
    printf("phases:");
    for (int k = 0; k < 6; ++k) printf(" %s %.1f%%", names[k], 100.0 * ph[k] / wall);
    printf(" other %.1f%%; %lld rebuilds (every %.1f steps)\n", 100.0 * other / wall, rebuilds,
           rebuilds ? (double)steps / (double)rebuilds : INFINITY);
    printf("per bead: %.3g bead-bead and %.3g bead-wall contacts, %.3g bead-bead pairs and %.3g "
           "wall candidates listed\n", 2.0 * (double)bb / n, (double)bw / n, 2.0 * (double)pb / n,
           (double)pw / n);
    printf("peak memory %.1f MB, %.0f bytes per bead\n", peak / 1e6, peak / n);
    printf("bench: case=%s beads=%d diameter_mm=%g wet=%d threads=%d steps=%lld wall_s=%.4f "
           "bead_steps_per_s=%.6g body_s=%.4f neighbour_s=%.4f contact_s=%.4f walls_s=%.4f integrate_s=%.4f "
           "statistics_s=%.4f other_s=%.4f rebuilds=%lld contacts_per_bead=%.4g pairs_per_bead=%.4g "
           "peak_bytes_per_bead=%.0f\n",
           case_path, n, def->fill.diameter_m * 1e3, def->slurry.enabled, bm_sim_threads(sim), steps,
           wall, rate, ph[0], ph[1], ph[2], ph[3], ph[4], ph[5], other, rebuilds,
           (2.0 * (double)bb + (double)bw) / n, 2.0 * (double)pb / n, peak / n);
  }
  bm_sim_free(sim);
  bm_case_free(c);
  return rc;
}
