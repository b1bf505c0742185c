/* The integrator: velocity Verlet is exact for a constant force, so a bead
 * thrown under gravity follows the parabola x0 + v0 t + g t^2 / 2 to
 * round-off; and a bead whose position or velocity is not finite stops the
 * run with its id, the lowest index first, wherever it lies in the ranges
 * the loops split the beads into. A contact whose state found no room stops
 * the run as out of memory, not as a non-finite state, and no checkpoint is
 * written from it. */
#include <string.h>

#include "check.h"
#include "scene.h"
#include "sim/sim.h"

static void parabola(void) {
  printf("parabola: one bead under gravity, no walls\n");
  bm_sim_def d = scene_def(0.9, 0.0);
  d.gravity_m_s2[2] = -9.81;
  d.dt_s = 1e-6;
  const bm_bead_def bead = {.position_m = {0.0, 0.0, 0.0}, .velocity_m_s = {0.3, -0.2, 1.5}, .diameter_m = 2e-3};
  d.n_beads = 1;
  d.beads = &bead;
  bm_sim *s = scene_create(&d);
  bm_sim_step(s, 200000);
  const double t = bm_sim_time(s), *x = bm_sim_positions(s), *v = bm_sim_velocities(s);
  CHECK_REL(t, 0.2, 1e-12);
  CHECK_REL(x[0], 0.3 * t, 1e-11);
  CHECK_REL(x[1], -0.2 * t, 1e-11);
  CHECK_REL(x[2], 1.5 * t - 0.5 * 9.81 * t * t, 1e-11);
  CHECK_REL(v[2], 1.5 - 9.81 * t, 1e-11);
  bm_sim_free(s);
}

/* A box of beads; then the beads at the given indices get a NaN (velocity)
 * or an infinite position, and the next step must stop naming the first. */
static void not_finite(const int *bad, int n_bad, int threads) {
  bm_sim_def d = bm_sim_def_default();
  d.threads = threads;
  d.dt_s = 1e-6;
  const double L = 0.03;
  d.fill = (bm_fill_def){.count = 5000, .diameter_m = 1e-3, .box_min_m = {0, 0, 0},
                         .box_max_m = {L, L, L}};
  scene_box(&d, L, 1);
  bm_sim *s = scene_create(&d);
  bm_sim_step(s, 5);
  CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
  const int n = bm_sim_bead_count(s);
  int first = n;
  for (int k = 0; k < n_bad; ++k) {
    const int i = bad[k] < 0 ? n + bad[k] : bad[k];
    if (k % 2) s->beads.x[3 * i + 1] = INFINITY;
    else s->beads.v[3 * i + 2] = NAN;
    if (i < first) first = i;
  }
  char want[64];
  snprintf(want, sizeof want, "bead %d has a non-finite", bm_sim_ids(s)[first]);
  bm_sim_step(s, 3);
  printf("  %d threads, %d beads spoilt, first index %d: %s\n", threads, n_bad, first,
         bm_sim_status_detail(s));
  CHECK(bm_sim_status(s) == BM_STATUS_NON_FINITE);
  CHECK(strstr(bm_sim_status_detail(s), want) != NULL);
  bm_sim_free(s);
}

/* A bead-bead (walls = 0) or bead-wall (walls = 1) contact state that could
 * not grow: the flag its list raises stops the next step, named as memory. */
static void state_lost(int walls) {
  printf("out of memory: the %s list loses a contact state\n", walls ? "wall" : "bead");
  bm_sim_def d = bm_sim_def_default();
  d.threads = 1;
  d.dt_s = 1e-6;
  const double L = 0.01;
  d.fill = (bm_fill_def){.count = 200, .diameter_m = 1e-3, .box_min_m = {0, 0, 0},
                         .box_max_m = {L, L, L}};
  scene_box(&d, L, 1);
  bm_sim *s = scene_create(&d);
  bm_sim_step(s, 2);
  CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
  (walls ? &s->wpairs : &s->pairs)->state_lost = 1;
  const bm_status st = bm_sim_step(s, 3);
  printf("  %s: %s\n", bm_status_name(st), bm_sim_status_detail(s));
  CHECK(st == BM_STATUS_NO_MEMORY);
  CHECK(strcmp(bm_status_name(st), "out_of_memory") == 0);
  CHECK(strstr(bm_sim_status_detail(s), "out of memory") != NULL);
  CHECK(bm_sim_steps(s) == 3); /* stopped in the step that found it */
  bm_error err;
  CHECK(bm_sim_write_checkpoint(s, "test_integrate_lost.chk", &err) != 0);
  CHECK(err.code == BM_ERR_MEMORY);
  bm_sim_free(s);
}

int main(void) {
  parabola();
  printf("non-finite beads stop the run\n");
  const int last[] = {-1}, first[] = {0}, mid[] = {4000, 2047, 2048}, edge[] = {2049, -2};
  for (int threads = 1; threads <= 2; ++threads) {
    not_finite(last, 1, threads);
    not_finite(first, 1, threads);
    not_finite(mid, 3, threads);
    not_finite(edge, 2, threads);
  }
  state_lost(0);
  state_lost(1);
  return check_summary("test_integrate");
}
