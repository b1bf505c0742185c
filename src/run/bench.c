/* The bench's measurement: a warm-up, then timed steps per thread count, in
 * turns when there are several, with the profile's phases of each. */
/* clock_gettime: POSIX, beyond C11 */
#define _POSIX_C_SOURCE 200809L
#include <string.h>
#include <time.h>

#include "beadmill/run.h"
#include "core/error.h"
#include "engine/contact.h"
#include "engine/integrate.h"
#include "engine/neighbor.h"

const char *const bm_bench_phase_names[BM_BENCH_PHASES] = {"body+slurry", "neighbour", "contact",
                                                           "walls", "integrate", "statistics"};

bm_bench_def bm_bench_def_default(void) {
  return (bm_bench_def){.warmup_steps = 2000, .steps = 10000, .block = 250};
}

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Seconds of each phase from p0 to p1, added to out. */
static void add_phases(const bm_profile *p0, const bm_profile *p1, double out[BM_BENCH_PHASES]) {
  out[0] += p1->body_s - p0->body_s;
  out[1] += p1->neighbor_s - p0->neighbor_s;
  out[2] += p1->contact_s - p0->contact_s;
  out[3] += p1->wall_s - p0->wall_s;
  out[4] += p1->integrate_s - p0->integrate_s;
  out[5] += p1->statistics_s - p0->statistics_s;
}

/* The older variant of def->against on (older) or off. */
static void set_against(int against, int older) {
  if (against == BM_BENCH_AGAINST_SCALAR_SCAN) bm_neighbor_scan_scalar(older);
  if (against == BM_BENCH_AGAINST_ANY_RADIUS) bm_contact_any_radius(older);
  if (against == BM_BENCH_AGAINST_SPLIT_KICKS) bm_integrate_split_kicks(older);
  if (against == BM_BENCH_AGAINST_NO_PREFETCH) bm_contact_no_prefetch(older);
}

bm_error_code bm_bench_run(bm_sim *sim, const bm_bench_def *def, bm_bench_result *res, bm_error *err) {
  memset(res, 0, sizeof *res);
  res->beads = bm_sim_bead_count(sim);
  const int one[1] = {bm_sim_threads(sim)};
  const int n_counts = def->n_counts > 0 ? def->n_counts : 1;
  const int *counts = def->n_counts > 0 ? def->counts : one;
  if (n_counts > BM_BENCH_MAX_COUNTS)
    return bm_error_set(err, BM_ERR_ARGUMENT, "bench: at most %d thread counts", BM_BENCH_MAX_COUNTS);
  bm_status st = def->warmup_steps > 0 ? bm_sim_step(sim, def->warmup_steps) : bm_sim_status(sim);
  const int64_t block = n_counts > 1 && def->block > 0 ? def->block : def->steps;
  const int64_t rebuilds0 = bm_sim_profile(sim).rebuilds, wall_rebuilds0 = bm_sim_profile(sim).wall_rebuilds;
  for (int64_t done = 0; done < def->steps && st == BM_STATUS_RUNNING; done += block) {
    const int64_t m = def->steps - done < block ? def->steps - done : block;
    for (int c = 0; c < n_counts && st == BM_STATUS_RUNNING; ++c) {
      if (n_counts > 1 && bm_sim_set_threads(sim, counts[c], err)) return err->code;
      if (n_counts > 1) set_against(def->against, c == 0);
      const bm_profile p0 = bm_sim_profile(sim);
      const double t0 = wall_s();
      st = bm_sim_step(sim, m);
      res->wall_s[c] += wall_s() - t0;
      const bm_profile p1 = bm_sim_profile(sim);
      add_phases(&p0, &p1, res->phase_s[c]);
    }
  }
  set_against(def->against, 0);
  res->rebuilds = bm_sim_profile(sim).rebuilds - rebuilds0;
  res->wall_rebuilds = bm_sim_profile(sim).wall_rebuilds - wall_rebuilds0;
  res->status = st;
  return BM_OK;
}
