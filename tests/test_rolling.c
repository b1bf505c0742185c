/* A sphere thrown sliding on a plane ends rolling at 5/7 of its speed
 * (angular momentum about the contact point is conserved); with rolling
 * resistance mu_r a rolling sphere decelerates at (5/7) mu_r g. */
#include "check.h"
#include "scene.h"

/* One bead resting on a floor at its static Hertz overlap, gravity -z. */
static bm_sim *bead_on_floor(double v0, double w0y, double mu, double mu_r) {
  const double d = 2e-3, r = 0.5 * d, g = 9.81, E = 21e9, nu = 0.3, rho = 6000.0;
  bm_sim_def def = scene_def(0.5, mu);
  def.gravity_m_s2[2] = -g;
  def.default_interaction.rolling_friction = mu_r;
  def.dt_s = 1e-6;
  def.n_planes = 1;
  def.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
  const double y_star = E / (2.0 * (1 - nu * nu));
  const double m = rho * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  const double delta = pow(m * g / (4.0 / 3.0 * y_star * sqrt(r)), 2.0 / 3.0);
  static bm_bead_def bead;
  bead = (bm_bead_def){.position_m = {0, 0, r - delta}, .velocity_m_s = {v0, 0, 0},
                       .angular_velocity_rad_s = {0, w0y, 0}, .diameter_m = d};
  def.beads = &bead;
  def.n_beads = 1;
  return scene_create(&def);
}

int main(void) {
  const double v0 = 1.0, mu = 0.25, g = 9.81, r = 1e-3;
  printf("sliding to rolling, v0 = %g m/s, mu = %g\n", v0, mu);
  {
    bm_sim *s = bead_on_floor(v0, 0.0, mu, 0.0);
    const double t_slide = 2.0 * v0 / (7.0 * mu * g);
    bm_sim_step(s, (int64_t)((t_slide + 0.05) / bm_sim_dt(s)));
    const double *v = bm_sim_velocities(s), *w = bm_sim_angular_velocities(s);
    CHECK_REL(v[0], 5.0 / 7.0 * v0, 2e-5); /* measured 3.6e-6 */
    /* rolling: the contact point is at rest, omega_y r = v_x */
    CHECK_REL(w[1] * r, v[0], 2e-5); /* measured 6.4e-6 */
    CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
    bm_sim_free(s);
  }
  const double mu_r = 0.05, t = 0.5;
  printf("rolling resistance mu_r = %g, rolling at %g m/s for %g s\n", mu_r, 0.5, t);
  {
    bm_sim *s = bead_on_floor(0.5, 0.5 / r, mu, mu_r);
    bm_sim_step(s, (int64_t)(t / bm_sim_dt(s)));
    const double *v = bm_sim_velocities(s);
    CHECK_REL(0.5 - v[0], 5.0 / 7.0 * mu_r * g * t, 2e-5); /* measured 7.9e-6 */
    bm_sim_free(s);
  }
  return check_summary("test_rolling");
}
