/* Settling with progress (bm_sim_settle_reporting): the progress comes every
 * 500 steps with the simulated time, the steps and the speeds as they stand
 * (time = steps x the settling step, steps growing by 500, the last report
 * no later than the end's), and watching does not change the bed: the same
 * bits as bm_sim_settle without a callback. */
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

static bm_sim *small_mill(void) {
  bm_sim_def d = bm_sim_def_default();
  d.mill.enabled = 1;
  d.threads = 1;
  d.fill = (bm_fill_def){.count = 400, .diameter_m = 2e-3, .region = BM_FILL_MILL};
  bm_error err;
  bm_sim *s = bm_sim_create(&d, &err);
  if (!s) fprintf(stderr, "%s\n", err.message);
  return s;
}

int main(void) {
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
