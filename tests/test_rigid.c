/* A rigid wall (material "rigid"): infinitely stiff, so the bead's own
 * stiffness alone is in series. A 2 mm zirconia bead falls head-on onto a
 * rigid floor at 1 m/s without damping (e = 1) and at 2000 steps per contact:
 * its largest overlap and its contact time against Hertz's sphere on a rigid
 * flat, delta_max = (15 m v^2 / (16 Y* sqrt(R)))^(2/5) and t_c = 2.9432752
 * delta_max / v with Y* = E / (1 - nu^2) and R the bead's radius (a wall of
 * the bead's own material has half that Y*). The linear law: with k_n derived
 * from Hertz at the impact speed the same largest overlap; with a given k_n
 * the bead's spring alone, 2 k_n: t_c = pi sqrt(m / (2 k_n)). A rigid wall's
 * restitution is the interaction "A-rigid"'s. */
#include <string.h>

#include "check.h"
#include "core/vec.h"
#include "scene.h"

typedef struct impact {
  double max_overlap, contact_time, rebound; /* m, s, v_out / v_in */
} impact;

/* A bead touching the floor (material wall_material) at t = 0 with speed v;
 * dt = tc_guess / steps. The contact's start and end are where the overlap
 * crosses zero, found by linear interpolation between steps. */
static impact drop(bm_contact_model model, double kn, const char *wall_material, double e, double v,
                   double tc_guess, int steps) {
  bm_sim_def d = scene_def(e, 0.0);
  d.contact_model = model;
  d.linear_stiffness_n_m = kn;
  d.impact_speed_m_s = v;
  d.dt_s = tc_guess / steps;
  if (e < 1.0) { /* the wall's own pair, the default elsewhere */
    d.default_interaction.restitution = 0.9;
    d.n_interactions = 1;
    d.interactions[0] = (bm_interaction_def){.a = "zirconia", .b = "rigid", .restitution = e, .friction = 0.0};
  }
  d.n_planes = 1;
  d.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
  snprintf(d.planes[0].material, sizeof d.planes[0].material, "%s", wall_material);
  const double r = 1e-3;
  bm_bead_def bead = {.position_m = {0, 0, r}, .velocity_m_s = {0, 0, -v}, .diameter_m = 2 * r};
  d.beads = &bead;
  d.n_beads = 1;
  bm_sim *s = scene_create(&d);
  impact out = {0, 0, 0};
  double t_in = NAN, t_out = NAN, prev = 0.0;
  for (int k = 0; k < 3 * steps && isnan(t_out); ++k) {
    bm_sim_step(s, 1);
    const double overlap = r - bm_sim_positions(s)[2], t = bm_sim_time(s);
    if (overlap > out.max_overlap) out.max_overlap = overlap;
    if (k == 0) t_in = 0.0; /* it touches at t = 0 exactly */
    if (overlap <= 0.0 && prev > 0.0) t_out = t - d.dt_s * (-overlap) / (prev - overlap);
    prev = overlap;
  }
  for (int k = 0; k < 10; ++k) bm_sim_step(s, 1); /* clear of the floor */
  out.contact_time = t_out - t_in;
  out.rebound = bm_sim_velocities(s)[2] / v;
  CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
  bm_sim_free(s);
  return out;
}

int main(void) {
  const bm_material_def zr = bm_sim_def_default().materials[0];
  const double r = 1e-3, v = 1.0, m = zr.density_kg_m3 * 4.0 / 3.0 * BM_PI * r * r * r;
  const double y_rigid = zr.youngs_modulus_pa / (1.0 - zr.poisson_ratio * zr.poisson_ratio);
  double dmax, fmax, tc;
  hertz_analytic(y_rigid, r, m, v, &dmax, &fmax, &tc);
  /* t_c = 2 I delta_max / v, I = the integral of (1 - x^(5/2))^(-1/2) over
   * (0, 1) = (2/5) B(2/5, 1/2) = 1.4716376 (scene.h rounds 2 I to 2.94322) */
  tc = 2.0 * 0.4 * tgamma(0.4) * tgamma(0.5) / tgamma(0.9) * dmax / v;
  double dmax_same, fmax_same, tc_same;
  hertz_analytic(0.5 * y_rigid, r, m, v, &dmax_same, &fmax_same, &tc_same);
  printf("Hertz, sphere on a rigid flat: delta_max %.6g m, t_c %.6g s (a wall of the bead's own "
         "material: %.6g m, %.6g s)\n", dmax, tc, dmax_same, tc_same);
  const int steps = 2000;

  printf("hertz-mindlin, rigid floor:\n");
  impact h = drop(BM_CONTACT_HERTZ_MINDLIN, 0.0, "rigid", 1.0, v, tc, steps);
  CHECK_REL(h.max_overlap, dmax, 1e-6);
  CHECK_REL(h.contact_time, tc, 1e-6);
  CHECK_REL(h.rebound, 1.0, 1e-6);
  printf("hertz-mindlin, floor of the bead's material (not rigid: the check can fail):\n");
  impact hs = drop(BM_CONTACT_HERTZ_MINDLIN, 0.0, "zirconia", 1.0, v, tc_same, steps);
  CHECK_REL(hs.max_overlap, dmax_same, 1e-6);
  CHECK(fabs(hs.max_overlap / h.max_overlap - pow(2.0, 0.4)) < 1e-5);

  printf("linear, k_n from Hertz at the impact speed, rigid floor: Hertz's largest overlap\n");
  impact l = drop(BM_CONTACT_LINEAR, 0.0, "rigid", 1.0, v, tc, steps);
  CHECK_REL(l.max_overlap, dmax, 1e-6);
  const double kn_derived = m * v * v / (dmax * dmax);
  CHECK_REL(l.contact_time, BM_PI * sqrt(m / kn_derived), 1e-6);
  printf("linear, k_n = 1e5 N/m given: a rigid floor leaves the bead's spring, 2 k_n\n");
  const double kn = 1e5, tc_lin = BM_PI * sqrt(m / (2.0 * kn));
  impact lk = drop(BM_CONTACT_LINEAR, kn, "rigid", 1.0, v, tc_lin, steps);
  CHECK_REL(lk.contact_time, tc_lin, 1e-6);
  CHECK_REL(lk.max_overlap, v * sqrt(m / (2.0 * kn)), 1e-6);

  printf("hertz-mindlin, rigid floor, interaction zirconia-rigid e = 0.5:\n");
  impact he = drop(BM_CONTACT_HERTZ_MINDLIN, 0.0, "rigid", 0.5, v, tc, steps);
  CHECK(fabs(he.rebound - 0.5) < 1e-4); /* the step's error: 2.2e-5 measured */
  printf("  rebound %.6f (set 0.5)\n", he.rebound);
  return check_summary("test_rigid");
}
