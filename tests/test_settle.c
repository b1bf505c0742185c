/* Settling with progress (bm_sim_settle_reporting): the progress comes every
 * 500 steps with the simulated time, the steps and the speeds as they stand
 * (time = steps x the settling step, steps growing by 500, the last report
 * no later than the end's), and watching does not change the bed: the same
 * bits as bm_sim_settle without a callback. Beads finer than 1.5 mm settle
 * with moduli softer by (d / 1.5 mm)^2.5, which keeps the Hertz contact's
 * duration (d f^-0.4) and so the settling step at the 1.5 mm bed's; coarser
 * ones keep the step that grows with d. */
#include <stdlib.h>

#include "check.h"
#include "scene.h"

typedef struct seen {
  int calls, bad_order;
  bm_settle_report last;
} seen;

static void on_progress(const bm_settle_report *now, void *user) {
  seen *s = user;
  if (s->calls > 0 && now->steps != s->last.steps + 500) s->bad_order++;
  s->last = *now;
  s->calls++;
}

/* (the step scaled with the diameter, as bench --bead-mm does) */
static bm_sim *mill_of(int count, double diameter_m) {
  bm_sim_def d = bm_sim_def_default();
  d.dt_s = 1.1e-6 * diameter_m / 2e-3;
  d.mill.enabled = 1;
  d.threads = 1;
  d.fill = (bm_fill_def){.count = count, .diameter_m = diameter_m, .region = BM_FILL_MILL};
  bm_error err;
  bm_sim *s = bm_sim_create(&d, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  return s;
}

static bm_sim *small_mill(void) { return mill_of(400, 2e-3); }

/* The settling step of a bed of beads of diameter d (its settling report),
 * and whether the bed came out still with the run's step back. */
static double settle_step(double d, int *still) {
  bm_sim *s = mill_of(300, d);
  bm_settle_report r = {0};
  bm_error err;
  *still = s && bm_sim_settle(s, 0.5, 0.005, &r, &err) == BM_OK &&
           bm_sim_dt(s) == 1.1e-6 * d / 2e-3;
  printf("  %.2f mm: settled in %lld steps of %.4g s (%.4g s), mean speed %.3g m/s\n", 1e3 * d,
         (long long)r.steps, r.dt_s, r.settle_time_s, r.mean_speed_m_s);
  bm_sim_free(s);
  return r.dt_s;
}

int main(void) {
  {
    int still[4];
    const double d050 = settle_step(0.5e-3, &still[0]), d075 = settle_step(0.75e-3, &still[1]);
    const double d150 = settle_step(1.5e-3, &still[2]), d300 = settle_step(3e-3, &still[3]);
    for (int k = 0; k < 4; ++k) CHECK(still[k]);
    CHECK(fabs(d050 / d150 - 1.0) < 1e-9);
    CHECK(fabs(d075 / d150 - 1.0) < 1e-9);
    CHECK(fabs(d300 / d150 - 2.0) < 1e-9);
  }
  bm_sim *a = small_mill(), *b = small_mill();
  CHECK(a && b);
  if (!a || !b) return check_summary("test_settle");
  seen w = {0};
  bm_settle_report ra, rb;
  bm_error err;
  CHECK(bm_sim_settle_reporting(a, 0.5, 0.005, on_progress, &w, &ra, &err) == BM_OK);
  CHECK(bm_sim_settle(b, 0.5, 0.005, &rb, &err) == BM_OK);
  printf("  settled in %lld steps of %.3g s (%.4g s); %d progress reports, the last at %lld steps, %.4g s, "
         "mean speed %.3g m/s\n", (long long)ra.steps, ra.dt_s, ra.settle_time_s, w.calls,
         (long long)w.last.steps, w.last.settle_time_s, w.last.mean_speed_m_s);
  CHECK(w.calls >= 2);
  CHECK(w.bad_order == 0);
  CHECK(w.last.steps <= ra.steps);
  CHECK(fabs(w.last.settle_time_s - (double)w.last.steps * w.last.dt_s) <= 1e-12 * w.last.settle_time_s);
  CHECK(w.last.dt_s == ra.dt_s);
  CHECK(isfinite(w.last.mean_speed_m_s) && w.last.mean_speed_m_s >= 0.0 &&
        w.last.max_speed_m_s >= w.last.mean_speed_m_s);
  CHECK(ra.steps == rb.steps);
  const int n = bm_sim_bead_count(a);
  CHECK(n == 400 && bm_sim_bead_count(b) == n);
  const size_t bytes = sizeof(double) * 3 * (size_t)n;
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(b), bytes) == 0);
  CHECK(memcmp(bm_sim_velocities(a), bm_sim_velocities(b), bytes) == 0);
  bm_sim_free(a);
  bm_sim_free(b);
  return check_summary("test_settle");
}
