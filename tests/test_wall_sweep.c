/* The pins' wall candidates (bm_wall_candidate): a pin is a candidate of
 * the beads near it where it is, not of every bead on the ring it sweeps, and
 * the wall list is found anew when the pins have turned by their share of
 * the skin (sim.c: walls_moved). Checked here:
 *   - no turned pin point moves farther than bm_wall_sweep_radius x angle;
 *   - every bead that touches a pin after the pin turned by up to its share
 *     of the skin and the bead moved by up to the skin is a candidate of the
 *     list built before (random points near the pins, 200,000 trials);
 *   - the candidates are a small part of the ring's (the point of it);
 *   - a mill run gives the same bits whatever the pins' share of the skin:
 *     a wall list found anew almost every step, the default, and the whole
 *     ring (a share of 1 m, as before the change). */
#include <stdlib.h>

#include "check.h"
#include "core/rng.h"
#include "scene.h"
#include "sim/sim.h"

static bm_sim_def mill_def(void) {
  bm_sim_def d = bm_sim_def_default();
  d.mill.enabled = 1;
  d.mill.speed_rpm = 1200.0;
  d.threads = 1;
  return d;
}

/* A uniform random point in a ball of radius r. */
static void ball_point(bm_rng *g, double r, double out[3]) {
  double q;
  do {
    for (int k = 0; k < 3; ++k) out[k] = (2.0 * bm_rng_uniform(g) - 1.0) * r;
    q = bm_dot(out, out);
  } while (q > r * r);
}

static void test_criterion(void) {
  bm_sim_def d = mill_def();
  bm_bead_def bead = {.position_m = {0.006, 0, -0.03}, .diameter_m = 2e-3};
  d.beads = &bead;
  d.n_beads = 1;
  bm_error err;
  bm_sim *s = bm_sim_create(&d, &err);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "%s\n", err.message);
    return;
  }
  const double r = 1e-3, skin = s->skin, sweep = s->wall_sweep, R = s->wall_sweep_radius;
  printf("  skin %g m, the pins' share %g m, sweep radius %g m\n", skin, sweep, R);
  CHECK(R > 0.037 && R < 0.05); /* the tips at 37 mm, 3 mm pins */
  bm_rng g;
  bm_rng_seed(&g, 11);
  /* 1. turned pins: no point moves farther than R x angle */
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int w = 4 + (int)(bm_rng_uniform(&g) * 9.0); /* walls 4..12: the 9 pins */
    const bm_wall *pin = &s->walls[w];
    CHECK(pin->swept);
    const double a0 = 2.0 * BM_PI * bm_rng_uniform(&g), da = 0.02 * (bm_rng_uniform(&g) - 0.5);
    double u0[3], u1[3];
    bm_wall_state(pin, &s->frame, a0, u0);
    bm_wall_state(pin, &s->frame, a0 + da, u1);
    /* a point of the pin by its distance t along the axis and an offset of
     * up to its radius across it, turned with the pin: on the same circle */
    const double t = pin->t0 + (pin->t1 - pin->t0) * bm_rng_uniform(&g);
    const double h = (2.0 * bm_rng_uniform(&g) - 1.0) * pin->radius; /* along the mill axis */
    double p0[3], p1[3];
    for (int k = 0; k < 3; ++k) {
      p0[k] = pin->point[k] + t * u0[k] + h * s->frame.axis[k];
      p1[k] = pin->point[k] + t * u1[k] + h * s->frame.axis[k];
    }
    const double moved = sqrt((p1[0] - p0[0]) * (p1[0] - p0[0]) + (p1[1] - p0[1]) * (p1[1] - p0[1]) +
                              (p1[2] - p0[2]) * (p1[2] - p0[2]));
    if (fabs(da) > 0.0 && moved / (R * fabs(da)) > worst_ratio) worst_ratio = moved / (R * fabs(da));
  }
  printf("  largest move / (sweep radius x angle): %.4f\n", worst_ratio);
  CHECK(worst_ratio <= 1.0);
  /* 2. a bead that touches a pin after both moved is a candidate of the list
   * built before; 3. the candidates against the ring's */
  int touching = 0, missed = 0;
  long candidates = 0, ring = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const int w = 4 + (int)(bm_rng_uniform(&g) * 9.0);
    const bm_wall *pin = &s->walls[w];
    const double a_build = 2.0 * BM_PI * bm_rng_uniform(&g);
    const double a_now = a_build + (2.0 * bm_rng_uniform(&g) - 1.0) * sweep / R;
    double u_build[3], u_now[3], nrm[3];
    bm_wall_state(pin, &s->frame, a_build, u_build);
    bm_wall_state(pin, &s->frame, a_now, u_now);
    /* the bead now, near the pin now; the bead at the build, up to a skin away */
    double x_now[3], x_build[3], off[3], moved[3];
    const double tt = pin->t0 + (pin->t1 + 2e-3 - pin->t0) * bm_rng_uniform(&g);
    ball_point(&g, pin->radius + r + 1e-3, off);
    ball_point(&g, skin, moved);
    for (int k = 0; k < 3; ++k) {
      x_now[k] = pin->point[k] + tt * u_now[k] + off[k];
      x_build[k] = x_now[k] - moved[k];
    }
    const int cand = bm_wall_candidate(pin, &s->frame, u_build, x_build, r + skin, sweep);
    candidates += cand;
    ring += bm_wall_candidate(pin, &s->frame, u_build, x_build, r + skin, 1.0);
    if (bm_wall_distance_at(pin, u_now, x_now, nrm) < r) {
      ++touching;
      missed += !cand;
    }
  }
  printf("  %d touching after the moves, %d of them not candidates\n", touching, missed);
  CHECK(touching > 50000);
  CHECK(missed == 0);
  /* the same points, beads all over the ring: a sweep of 1 m is the ring */
  long near_ring = 0, near_pin = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const bm_wall *pin = &s->walls[4];
    double u[3], x[3];
    bm_wall_state(pin, &s->frame, 0.3, u);
    const double phi = 2.0 * BM_PI * bm_rng_uniform(&g), rho = 0.025 + 0.02 * bm_rng_uniform(&g);
    double along = bm_dot((const double[3]){pin->point[0] - s->frame.origin[0], pin->point[1] - s->frame.origin[1],
                                            pin->point[2] - s->frame.origin[2]},
                          s->frame.axis) +
                   (2.0 * bm_rng_uniform(&g) - 1.0) * 6e-3;
    for (int k = 0; k < 3; ++k)
      x[k] = s->frame.origin[k] + along * s->frame.axis[k] +
             rho * (cos(phi) * s->frame.e1[k] + sin(phi) * s->frame.e2[k]);
    near_ring += bm_wall_candidate(pin, &s->frame, u, x, r + skin, 1.0);
    near_pin += bm_wall_candidate(pin, &s->frame, u, x, r + skin, sweep);
  }
  printf("  beads over a pin's ring: %ld candidates of the ring, %ld of the pin (%.3f)\n", near_ring,
         near_pin, (double)near_pin / (double)near_ring);
  CHECK(near_ring > 50000);
  CHECK(near_pin > 0 && (double)near_pin < 0.15 * (double)near_ring);
  (void)candidates, (void)ring;
  bm_sim_free(s);
}

/* A MiniZeta of 1500 beads among the pins, the agitator at 1200 rpm, steps
 * steps with the pins' share of the skin sweep (< 0: the default). */
static bm_sim *run_mill(double sweep, int64_t steps, bm_sim_def *d, int *pin_steps) {
  bm_error err;
  bm_sim *s = bm_sim_create(d, &err);
  if (!s) {
    fprintf(stderr, "%s\n", err.message);
    return NULL;
  }
  if (sweep >= 0.0) s->wall_sweep = sweep;
  *pin_steps = 0; /* steps in which the agitator pushed a bead */
  for (int64_t k = 0; k < steps; ++k) {
    bm_sim_step(s, 1);
    *pin_steps += bm_sim_agitator_torque(s) != 0.0;
  }
  return s;
}

static void test_same_bits(void) {
  bm_sim_def d = mill_def();
  d.fill = (bm_fill_def){.count = 1500, .diameter_m = 2e-3, .region = BM_FILL_BOX,
                         .box_min_m = {0.02, -0.0425, -0.0425}, .box_max_m = {0.078, 0.0425, 0.0425},
                         .speed_m_s = 0.5};
  const int64_t steps = 2000;
  const double sweeps[3] = {1e-7, -1.0, 1.0};
  bm_sim *s[3];
  int pin_steps[3];
  for (int k = 0; k < 3; ++k) s[k] = run_mill(sweeps[k], steps, &d, &pin_steps[k]);
  CHECK(s[0] && s[1] && s[2]);
  if (!s[0] || !s[1] || !s[2]) return;
  const int n = bm_sim_bead_count(s[0]);
  int64_t wb[3], ww[3], cb, cw;
  for (int k = 0; k < 3; ++k) {
    bm_sim_pair_counts(s[k], &wb[k], &ww[k]);
    printf("  pins' share %-8g: %lld wall candidates, %lld rebuilds of the wall list alone, status %s\n",
           sweeps[k] < 0.0 ? s[k]->wall_sweep : sweeps[k], (long long)ww[k],
           (long long)bm_sim_profile(s[k]).wall_rebuilds, bm_status_name(bm_sim_status(s[k])));
    CHECK(bm_sim_status(s[k]) == BM_STATUS_RUNNING);
  }
  bm_sim_contact_counts(s[0], &cb, &cw);
  printf("  %lld bead-wall contacts now; the agitator touched beads in %d of %lld steps\n", (long long)cw,
         pin_steps[0], (long long)steps);
  CHECK(cw > 0);
  CHECK(pin_steps[0] > steps / 4);
  CHECK(pin_steps[1] == pin_steps[0] && pin_steps[2] == pin_steps[0]);
  CHECK(bm_sim_profile(s[0]).wall_rebuilds > steps / 2); /* almost every step */
  CHECK(ww[2] > 2 * ww[1]); /* the ring holds more candidates than the pins' reach */
  for (int k = 1; k < 3; ++k) {
    CHECK(bm_sim_bead_count(s[k]) == n);
    const size_t b = sizeof(double) * 3 * (size_t)n;
    CHECK(memcmp(bm_sim_positions(s[0]), bm_sim_positions(s[k]), b) == 0);
    CHECK(memcmp(bm_sim_velocities(s[0]), bm_sim_velocities(s[k]), b) == 0);
    CHECK(memcmp(bm_sim_angular_velocities(s[0]), bm_sim_angular_velocities(s[k]), b) == 0);
    CHECK(memcmp(bm_sim_forces(s[0]), bm_sim_forces(s[k]), b) == 0);
    const double t0 = bm_sim_agitator_torque(s[0]), tk = bm_sim_agitator_torque(s[k]);
    CHECK(memcmp(&t0, &tk, sizeof t0) == 0);
  }
  for (int k = 0; k < 3; ++k) bm_sim_free(s[k]);
}

int main(void) {
  printf("the pins' candidates\n");
  test_criterion();
  printf("the same bits whatever the pins' share of the skin\n");
  test_same_bits();
  return check_summary("test_wall_sweep");
}
