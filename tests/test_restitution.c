/* The measured coefficient of restitution equals the input e (0.5 and 0.9),
 * bead-bead and bead-wall, for both contact models, at two impact speeds
 * (the damping must make e independent of speed). */
#include "check.h"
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

int main(void) {
  const double es[2] = {0.5, 0.9}, vs[2] = {0.5, 4.0};
  for (int m = 0; m < 2; ++m)
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l) {
        bm_contact_model model = m ? BM_CONTACT_LINEAR : BM_CONTACT_HERTZ_MINDLIN;
        printf("%s, e = %g, v = %g m/s\n", m ? "linear" : "hertz-mindlin", es[k], vs[l]);
        CHECK_REL(rebound(model, es[k], vs[l], 0), es[k], 0.01);
        CHECK_REL(rebound(model, es[k], vs[l], 1), es[k], 0.01);
      }
  /* the scaled equation: for the linear model without clamping, the known
   * closed form e = exp(-pi zeta / sqrt(1 - zeta^2)), A = 2 zeta, must hold
   * as long as the clamp does not act, i.e. only approximately; check the
   * inversion instead: forward(inverse(e)) = e */
  for (int k = 0; k < 2; ++k) {
    double a = bm_damping_for_restitution(es[k], 1.5, 0.25);
    CHECK_REL(bm_restitution_for_damping(a, 1.5, 0.25), es[k], 1e-9);
  }
  return check_summary("test_restitution");
}
