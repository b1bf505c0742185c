/* Contacts at the production time step: the step, materials and
 * interactions of examples/minizeta.yaml (read from the file: dt 1.1e-6 s,
 * zirconia beads of 2 mm on zirconia and on steel, e = 0.8) resolve a 5 m/s
 * bead-bead impact in about 9 steps, fewer than any other contact test uses.
 * Head-on impacts bead-bead and on a steel floor at 0.5, 2 and 5 m/s, the
 * touch at 16 points within a step:
 * - elastic (e set to 1): the contact duration (records' t_end - t_begin,
 *   their mean over the touch points) against Hertz's 2.94322 delta_max / v,
 *   the peak overlap and force against Hertz (sampled at the steps: below the
 *   true peak by up to about (pi / 2N)^2 / 2, N the steps per contact), the
 *   rebound speed;
 * - the case's e = 0.8: the measured restitution, worst and mean over the
 *   touch points, against 0.8.
 * Each tolerance is stated from what is measured (printed), so that a coarser
 * step or a change of the contact law shows. */
#include <string.h>

#include "check.h"
#include "core/vec.h"
#include "scene.h"

#define N_PHASE 16
static const double diameter = 2e-3;

typedef struct impact_result {
  double e_worst, e_mean;      /* |e_measured - e_set| */
  double tc_mean, tc_min, tc_max; /* s */
  double dmax_mean, fmax_mean; /* records' peaks, mean over phases */
  double dmax_low, fmax_low;   /* the lowest peak of the phases */
  int records;
} impact_result;

/* N_PHASE head-on impacts at v side by side, far apart; wall: on the floor. */
static impact_result impacts(const bm_sim_def *base, double v, int wall, double e_set) {
  impact_result res = {0.0, 0.0, 0.0, INFINITY, 0.0, 0.0, 0.0, INFINITY, INFINITY, 0};
  bm_sim_def def = *base;
  const double d = diameter, dt = def.dt_s;
  bm_bead_def beads[2 * N_PHASE];
  memset(beads, 0, sizeof beads);
  for (int p = 0; p < N_PHASE; ++p) {
    const double gap = (1.0 + (p + 0.5) / N_PHASE) * v * dt, y = 3.0 * d * p;
    if (wall) {
      beads[p] = (bm_bead_def){.position_m = {0, y, 0.5 * d + gap}, .velocity_m_s = {0, 0, -v},
                               .diameter_m = d};
    } else {
      beads[2 * p] = (bm_bead_def){.position_m = {0, y, 0.01}, .velocity_m_s = {0.5 * v, 0, 0},
                                   .diameter_m = d};
      beads[2 * p + 1] = (bm_bead_def){.position_m = {d + gap, y, 0.01},
                                       .velocity_m_s = {-0.5 * v, 0, 0}, .diameter_m = d};
    }
  }
  def.beads = beads;
  def.n_beads = wall ? N_PHASE : 2 * N_PHASE;
  def.record_contacts = 1;
  bm_sim *s = scene_create(&def);
  const int64_t steps = (int64_t)(3.0 * 12e-6 / dt) + 10; /* the touch, the contact, a margin */
  bm_sim_step(s, steps);
  CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
  const double *x = bm_sim_positions(s), *vel = bm_sim_velocities(s);
  for (int p = 0; p < N_PHASE; ++p) {
    double sep, got;
    if (wall) {
      const int i = bm_sim_bead_index(s, p);
      sep = x[3 * i + 2] - 0.5 * d;
      got = vel[3 * i + 2] / v;
    } else {
      const int i = bm_sim_bead_index(s, 2 * p), j = bm_sim_bead_index(s, 2 * p + 1);
      sep = x[3 * j] - x[3 * i] - d;
      got = (vel[3 * j] - vel[3 * i]) / v;
    }
    CHECK(sep > 0.0);
    const double err = fabs(got - e_set);
    if (err > res.e_worst) res.e_worst = err;
    res.e_mean += err / N_PHASE;
  }
  size_t n;
  const bm_contact_record *r = bm_sim_take_contact_records(s, &n);
  for (size_t k = 0; k < n; ++k) {
    const double tc = r[k].t_end_s - r[k].t_begin_s;
    res.tc_mean += tc / N_PHASE;
    if (tc < res.tc_min) res.tc_min = tc;
    if (tc > res.tc_max) res.tc_max = tc;
    res.dmax_mean += r[k].max_overlap_m / N_PHASE;
    res.fmax_mean += r[k].max_normal_force_n / N_PHASE;
    if (r[k].max_overlap_m < res.dmax_low) res.dmax_low = r[k].max_overlap_m;
    if (r[k].max_normal_force_n < res.fmax_low) res.fmax_low = r[k].max_normal_force_n;
  }
  res.records = (int)n;
  bm_sim_free(s);
  return res;
}

int main(void) {
  bm_error err;
  bm_case *c = bm_case_load(BM_SOURCE_DIR "/examples/minizeta.yaml", NULL, 0, &err);
  if (!c) {
    fprintf(stderr, "%s\n", err.message);
    return 1;
  }
  /* the case's step, materials and interactions; its walls, beads, slurry
   * and gravity left out (head-on impacts in free space and on a floor) */
  bm_sim_def base = *bm_case_sim_def(c);
  bm_case_free(c);
  base.mill.enabled = 0;
  base.slurry.enabled = 0;
  base.fill = (bm_fill_def){0};
  base.n_meshes = 0;
  base.n_planes = 1;
  base.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1},
                                  .material = "steel"};
  for (int k = 0; k < 3; ++k) base.gravity_m_s2[k] = 0.0;
  base.threads = 1;
  printf("examples/minizeta.yaml: dt %.3g s, e bead-bead %.2f\n", base.dt_s, base.default_interaction.restitution);
  CHECK(base.dt_s > 0.0 && base.n_materials == 2 && strcmp(base.materials[1].name, "steel") == 0);
  const bm_material_def *zr = &base.materials[0], *st = &base.materials[1];
  const double r = 0.5 * diameter, m = zr->density_kg_m3 * 4.0 / 3.0 * BM_PI * r * r * r;
  const double e_case = base.default_interaction.restitution;
  CHECK(base.n_interactions == 1 && base.interactions[0].restitution == e_case);
  bm_sim_def elastic = base;
  elastic.default_interaction.restitution = 1.0;
  elastic.interactions[0].restitution = 1.0;

  /* tolerances: [wall][speed]; from the measured values (printed) */
  static const double vs[3] = {0.5, 2.0, 5.0};
  int worst_steps_checked = 0;
  for (int wall = 0; wall < 2; ++wall)
    for (int l = 0; l < 3; ++l) {
      const double v = vs[l];
      const double ys = 1.0 / ((1 - zr->poisson_ratio * zr->poisson_ratio) / zr->youngs_modulus_pa +
                               (1 - (wall ? st : zr)->poisson_ratio * (wall ? st : zr)->poisson_ratio) /
                                   (wall ? st : zr)->youngs_modulus_pa);
      double dmax, fmax, tc;
      hertz_analytic(ys, wall ? r : 0.5 * r, wall ? m : 0.5 * m, v, &dmax, &fmax, &tc);
      const double n_steps = tc / base.dt_s;
      printf("%s at %.1f m/s: Hertz t_c %.4g s = %.2f steps, delta_max %.4g m, F_max %.4g N\n",
             wall ? "bead on the steel floor" : "bead on bead", v, tc, n_steps, dmax, fmax);
      const impact_result el = impacts(&elastic, v, wall, 1.0);
      const impact_result dm = impacts(&base, v, wall, e_case);
      CHECK(el.records == N_PHASE && dm.records == N_PHASE);
      printf("  elastic: t_c mean %.5g s (%.3g off; %.4g to %.4g), delta_max mean %.3g low (lowest %.3g), "
             "F_max mean %.3g low (lowest %.3g), |e - 1| worst %.2g\n",
             el.tc_mean, el.tc_mean / tc - 1.0, el.tc_min, el.tc_max, 1.0 - el.dmax_mean / dmax,
             1.0 - el.dmax_low / dmax, 1.0 - el.fmax_mean / fmax, 1.0 - el.fmax_low / fmax, el.e_worst);
      printf("  e = %.2f: |e_measured - e| worst %.4f, mean %.4f\n", e_case, dm.e_worst, dm.e_mean);
      /* the mean duration of the touch points is Hertz's (each is a whole
       * number of steps, within one step of it) */
      CHECK(el.tc_min >= tc - 1.0001 * base.dt_s && el.tc_max <= tc + 1.0001 * base.dt_s);
      CHECK_REL(el.tc_mean, tc, 0.01); /* measured at most 7.5e-3 (bead-bead, 5 m/s, 8.9 steps) */
      /* sampled peaks: below the true peak, by at most the sampling bound
       * (pi / 2N)^2 / 2 of a sine, 3/2 of it for the force */
      const double bound = 0.5 * pow(BM_PI / (2.0 * n_steps), 2.0);
      CHECK(el.dmax_low <= dmax * (1.0 + 1e-3) && 1.0 - el.dmax_low / dmax <= bound);
      CHECK(1.0 - el.fmax_low / fmax <= 1.5 * bound);
      CHECK(el.e_worst <= 0.006); /* measured at most 0.0039 */
      /* the case's restitution at its own step: measured at most 0.0123
       * worst and 0.0063 mean (bead-bead, 5 m/s): above the 0.01 that
       * run.dt_s: auto keeps (it takes 12 steps there, 8.1e-7 s) */
      CHECK(dm.e_worst <= 0.015);
      CHECK(dm.e_mean <= 0.008);
      if (l == 2 && !wall) worst_steps_checked = n_steps < 15.0;
    }
  /* the test is about the coarse end: the fastest bead-bead impact takes
   * few steps (8.9 at the case's 1.1e-6 s) */
  CHECK(worst_steps_checked);
  return check_summary("test_production_dt");
}
