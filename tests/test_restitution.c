/* The measured coefficient of restitution equals the input e (0.5 and 0.9),
 * bead-bead and bead-wall, for every contact model of the table, at two
 * impact speeds (the damping must make e independent of speed). */
#include <string.h>

#include "check.h"
#include "engine/contact_law.h"
#include "engine/material.h"
#include "scene.h"

/* Rebound speed over approach speed of a head-on impact at v: two equal beads
 * (wall = 0) or a bead on a floor (wall = 1). */
static double rebound(bm_contact_model model, double e, double v, int wall) {
  bm_sim_def def = scene_def(e, 0.0);
  def.contact_model = model;
  def.impact_speed_m_s = v;
  def.dt_s = 2e-8;
  const double d = 2e-3;
  bm_bead_def beads[2] = {
      {.position_m = {0, 0, 0}, .velocity_m_s = {0.5 * v, 0, 0}, .diameter_m = d},
      {.position_m = {d + 1e-6, 0, 0}, .velocity_m_s = {-0.5 * v, 0, 0}, .diameter_m = d}};
  if (wall) {
    def.n_planes = 1;
    def.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
    beads[0] = (bm_bead_def){.position_m = {0, 0, 0.5 * d + 1e-6}, .velocity_m_s = {0, 0, -v},
                             .diameter_m = d};
  }
  def.beads = beads;
  def.n_beads = wall ? 1 : 2;
  bm_sim *s = scene_create(&def);
  bm_sim_step(s, 3000);
  const double *vel = bm_sim_velocities(s);
  double out = wall ? vel[2] / v : (vel[3] - vel[0]) / v;
  bm_sim_free(s);
  return out;
}

/* The scaled normal equation x'' = -x^p - A x^q x', x(0) = 0, x'(0) = 1,
 * the force clamped at >= 0 (docs/model.md), integrated by RK4 with h = 1e-5
 * until x returns to 0: the rebound speed. */
static double scaled_accel(double x, double v, double a, double p, double q) {
  if (x < 0.0 || (x == 0.0 && v <= 0.0)) return 0.0; /* at the start, moving in: touching */
  const double f = pow(x, p) + a * pow(x, q) * v;
  return f > 0.0 ? -f : 0.0;
}

static double scaled_rebound(double a, double p, double q) {
  const double h = 1e-5;
  double x = 0.0, v = 1.0;
  for (int i = 0; i < 100000000 && (i == 0 || x > 0.0); ++i) {
    const double k1x = v, k1v = scaled_accel(x, v, a, p, q);
    const double k2x = v + 0.5 * h * k1v, k2v = scaled_accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v, a, p, q);
    const double k3x = v + 0.5 * h * k2v, k3v = scaled_accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v, a, p, q);
    const double k4x = v + h * k3v, k4v = scaled_accel(x + h * k3x, v + h * k3v, a, p, q);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (xn <= 0.0) return -(v + (vn - v) * x / (x - xn)); /* at the crossing, linearly */
    x = xn;
    v = vn;
  }
  return NAN;
}

/* The linear dashpot x'' = -x - A x' with the clamp: beta = A/2, omega =
 * sqrt(1 - beta^2); e = exp(-beta/omega (pi - atan(2 beta omega / (omega^2 -
 * beta^2)))) for beta < 1/sqrt(2) (Schwager and Poeschel, Phys. Rev. E 78,
 * 2008, Eq. 12). */
static double linear_clamped_restitution(double a) {
  const double beta = 0.5 * a, omega = sqrt(1.0 - beta * beta);
  return exp(-beta / omega * (BM_PI - atan(2.0 * beta * omega / (omega * omega - beta * beta))));
}

int main(void) {
  const double es[2] = {0.5, 0.9}, vs[2] = {0.5, 4.0};
  /* the table: rows in enum order, names found back, an unknown name refused */
  for (int m = 0; m < BM_CONTACT_MODEL_COUNT; ++m) {
    const bm_contact_model_info *row = &bm_contact_models[m];
    bm_contact_model found = (bm_contact_model)-1;
    CHECK((int)row->model == m && bm_contact_model_get(row->model) == row);
    CHECK(bm_contact_model_name(row->model) == bm_contact_model_names[m]);
    CHECK(bm_contact_model_find(row->name, &found, NULL) == BM_OK && found == row->model);
    CHECK(row->elastic_energy && row->duration && row->doc && row->doc[0]);
  }
  {
    bm_contact_model found = BM_CONTACT_LINEAR;
    bm_error err;
    CHECK(bm_contact_model_find("hooke", &found, &err) == BM_ERR_CASE && found == BM_CONTACT_LINEAR);
    CHECK(strstr(err.message, "contact.model") && strstr(err.message, "hertz-mindlin"));
    CHECK(bm_contact_model_get((bm_contact_model)BM_CONTACT_MODEL_COUNT) == NULL);
  }
  for (int m = 0; m < BM_CONTACT_MODEL_COUNT; ++m)
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l) {
        bm_contact_model model = bm_contact_models[m].model;
        printf("%s, e = %g, v = %g m/s\n", bm_contact_models[m].name, es[k], vs[l]);
        /* measured at most 6.6e-4 */
        CHECK_REL(rebound(model, es[k], vs[l], 0), es[k], 1e-3);
        CHECK_REL(rebound(model, es[k], vs[l], 1), es[k], 1e-3);
      }
  /* the damping a restitution takes, against answers found without the
   * library (forward(inverse(e)) = e would hold for any forward function):
   * the linear dashpot with the no-tension clamp in closed form (Schwager and
   * Poeschel 2007: the contact ends when the force, not the overlap, falls to
   * 0), and the Hertz equation integrated here */
  for (int m = 0; m < BM_CONTACT_MODEL_COUNT; ++m)
    for (int k = 0; k < 2; ++k) {
      const double p = bm_contact_models[m].damping_p, q = bm_contact_models[m].damping_q;
      const double a = bm_damping_for_restitution(es[k], p, q);
      const double want = p == 1.0 && q == 0.0 ? linear_clamped_restitution(a) : scaled_rebound(a, p, q);
      printf("%s: damping A %.9g for e = %g\n", bm_contact_models[m].name, a, es[k]);
      CHECK(a > 0.0);
      /* measured 2.7e-9 (linear, against the closed form; 1.7e-5 before the
       * dashpot acted from the first instant) and 9.7e-7 (Hertz: the library's
       * RK4 at h = 2e-4 meets the x^(1/4) of the damping at the start; h =
       * 1e-5 here agrees with 1e-6 to 1e-8) */
      CHECK_REL(want, es[k], p == 1.0 ? 1e-8 : 2e-6);
    }
  CHECK_REL(linear_clamped_restitution(0.0), 1.0, 1e-15);
  return check_summary("test_restitution");
}
