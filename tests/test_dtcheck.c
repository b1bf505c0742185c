/* The time-step check (issue 19): only the contacts that can happen, each at
 * its own fastest impact (a wall's: the bead's speed plus the wall's own, not
 * twice the bead's), a warning below the steps per contact measured to keep
 * the restitution within 0.01 (bm_auto_steps_per_contact, measured by
 * tests/test_timestep.c; 40 for Hertz at e = 0.1, not 10), and never an
 * advice of run.dt_s <= 0. Two impacts, Hertz bead-wall head-on at e = 0.1,
 * show why: at the old threshold of 10 steps the rebound misses 0.1 by more
 * than 0.01, at the new one it does not. */
#include <string.h>

#include "check.h"
#include "core/vec.h"
#include "engine/contact_law.h"
#include "scene.h"
#include "sim/sim.h"

static const double d_bead = 2e-3;

static bm_sim *try_create(const bm_sim_def *d, bm_error *err) {
  bm_sim *s = bm_sim_create(d, err);
  if (!s) printf("  refused: %s\n", err->message);
  return s;
}

/* The elastic duration of a contact of sim s between its bead 0's material
 * and wall w (w < 0: two of its beads) at speed v. */
static double duration(const bm_sim *s, int w, double v) {
  const double r = 0.5 * d_bead, m = bm_sim_bead_mass(s, 0);
  return w < 0 ? bm_contact_duration(&s->law, &s->mat.pair[0][0], 0.5 * r, 0.5 * m, v)
               : bm_contact_duration(&s->law, &s->mat.pair[0][s->walls[w].material], r, m, v);
}

/* e measured for one Hertz bead-wall impact at 1 m/s and n steps per contact */
static double rebound(double e, int n, double phase) {
  bm_sim_def d = scene_def(e, 0.0);
  d.impact_speed_m_s = 1.0;
  d.n_planes = 1;
  d.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
  bm_bead_def b = {.position_m = {0, 0, 0.5 * d_bead}, .velocity_m_s = {0, 0, -1}, .diameter_m = d_bead};
  d.beads = &b;
  d.n_beads = 1;
  d.dt_s = 1e-9;
  bm_sim *probe = scene_create(&d);
  const double tc = duration(probe, 0, 1.0);
  bm_sim_free(probe);
  d.dt_s = tc / n;
  b.position_m[2] += phase * d.dt_s; /* the touch within the first step */
  bm_sim *s = scene_create(&d);
  bm_sim_step(s, 3 * n + 5);
  const double got = bm_sim_velocities(s)[2];
  bm_sim_free(s);
  return got;
}

int main(void) {
  bm_error err;
  /* one bead in a still slurry, no walls: no contact can happen; a step of
   * 1e-4 s (0.3 steps of a bead pair at 0.1 m/s) is no reason to refuse */
  {
    bm_sim_def d = scene_def(0.8, 0.2);
    d.slurry.enabled = 1;
    d.slurry.field = BM_FLOW_STILL;
    d.dt_s = 1e-4;
    bm_bead_def b = {.position_m = {0, 0, 0}, .diameter_m = d_bead};
    d.beads = &b;
    d.n_beads = 1;
    printf("one bead in a slurry, dt 1e-4 s:\n");
    bm_sim *s = try_create(&d, &err);
    CHECK(s != NULL);
    if (s) {
      const bm_timestep_report ts = bm_sim_timestep(s);
      printf("  contact time %g s, steps per contact %g, warning %d\n", ts.contact_time_s,
             ts.steps_per_contact, ts.warning);
      CHECK(isinf(ts.contact_time_s) && !ts.warning);
      bm_sim_free(s);
    }
  }
  /* one bead at 1 m/s over a still floor: the wall's impact is 1 m/s */
  {
    bm_sim_def d = scene_def(0.8, 0.2);
    d.dt_s = 1e-8;
    d.n_planes = 1;
    d.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
    bm_bead_def b = {.position_m = {0, 0, 0.01}, .velocity_m_s = {0, 0, -1}, .diameter_m = d_bead};
    d.beads = &b;
    d.n_beads = 1;
    bm_sim *s = scene_create(&d);
    const bm_timestep_report ts = bm_sim_timestep(s);
    printf("one bead at 1 m/s over a floor: impact %g m/s, contact %g s\n", ts.impact_speed_m_s,
           ts.contact_time_s);
    CHECK(ts.impact_speed_m_s == 1.0);
    CHECK_REL(ts.contact_time_s, duration(s, 0, 1.0), 1e-15);
    bm_sim_free(s);
  }
  /* a bead at rest in the mill (the MiniZeta's defaults, 1200 rpm): the pins
   * hit it at their tips' speed, omega x 37 mm, not at 0.1 m/s */
  {
    bm_sim_def d = scene_def(0.8, 0.2);
    d.mill.enabled = 1;
    d.dt_s = 1e-7;
    bm_bead_def b = {.position_m = {0.02, 0.0, 0.04}, .diameter_m = d_bead};
    d.beads = &b;
    d.n_beads = 1;
    bm_sim *s = scene_create(&d);
    const bm_timestep_report ts = bm_sim_timestep(s);
    const double tip = d.mill.speed_rpm * 2.0 * BM_PI / 60.0 * d.mill.pin_reach_m;
    printf("a bead at rest in the mill: impact %g m/s (pin tips %g m/s), contact %g s\n",
           ts.impact_speed_m_s, tip, ts.contact_time_s);
    CHECK_REL(ts.impact_speed_m_s, tip, 1e-12);
    bm_sim_free(s);
  }
  /* Hertz, e = 0.1: the check wants 40 steps; at 20 it warns */
  {
    bm_sim_def d = scene_def(0.1, 0.2);
    bm_bead_def b[2] = {{.position_m = {0, 0, 0}, .velocity_m_s = {1, 0, 0}, .diameter_m = d_bead},
                        {.position_m = {0.003, 0, 0}, .velocity_m_s = {-1, 0, 0}, .diameter_m = d_bead}};
    d.beads = b;
    d.n_beads = 2;
    d.dt_s = 1e-9;
    bm_sim *probe = scene_create(&d);
    const double tc = duration(probe, -1, 2.0);
    bm_sim_free(probe);
    const int needed = bm_auto_steps_per_contact(BM_CONTACT_HERTZ_MINDLIN, 0.1);
    printf("Hertz, e = 0.1: %d steps per contact needed\n", needed);
    CHECK(needed == 40);
    for (int k = 0; k < 2; ++k) {
      d.dt_s = tc / (k ? 41.0 : 20.0);
      bm_sim *s = scene_create(&d);
      const bm_timestep_report ts = bm_sim_timestep(s);
      printf("  at %.1f steps per contact: warning %d, advised run.dt_s <= %g (tc / 40 = %g)\n",
             ts.steps_per_contact, ts.warning, ts.advised_dt_s, tc / 40.0);
      CHECK(ts.steps_needed == 40);
      CHECK(ts.warning == (k == 0));
      CHECK(ts.advised_dt_s > 0.0 && ts.advised_dt_s <= tc / 40.0 && ts.advised_dt_s > 0.9 * tc / 40.0);
      bm_sim_free(s);
    }
  }
  /* why: the rebound at the old threshold (10) and at the new (40), the
   * worst of four touches within a step */
  {
    double worst10 = 0.0, worst40 = 0.0;
    for (int p = 0; p < 4; ++p) {
      worst10 = fmax(worst10, fabs(rebound(0.1, 10, (p + 0.5) / 4) - 0.1));
      worst40 = fmax(worst40, fabs(rebound(0.1, 40, (p + 0.5) / 4) - 0.1));
    }
    printf("Hertz bead-wall e = 0.1: |e_measured - e| at 10 steps %.4f, at 40 steps %.4f\n", worst10, worst40);
    CHECK(worst10 > 0.01);
    CHECK(worst40 <= 0.01);
  }
  /* an impact speed no step resolves (1e200 m/s: its square is infinite):
   * refused without advising run.dt_s <= 0 */
  {
    bm_sim_def d = scene_def(0.8, 0.2);
    d.dt_s = 1e-8;
    bm_bead_def b[2] = {{.position_m = {0, 0, 0}, .velocity_m_s = {1e200, 0, 0}, .diameter_m = d_bead},
                        {.position_m = {0.003, 0, 0}, .diameter_m = d_bead}};
    d.beads = b;
    d.n_beads = 2;
    printf("a bead at 1e200 m/s:\n");
    bm_sim *s = try_create(&d, &err);
    CHECK(s == NULL);
    CHECK(err.code == BM_ERR_TIMESTEP);
    CHECK(strstr(err.message, "<= 0") == NULL && strstr(err.message, "<= -") == NULL);
    CHECK(strstr(err.message, "no step resolves") != NULL);
    bm_sim_free(s);
    d.dt_s = BM_AUTO;
    printf("the same with run.dt_s: auto:\n");
    s = try_create(&d, &err);
    CHECK(s == NULL && err.message[0] != '\0' && strstr(err.message, "<= 0") == NULL);
    bm_sim_free(s);
  }
  return check_summary("test_dtcheck");
}
