/* Head-on elastic impacts against Hertz's analytic solution: contact
 * duration, peak overlap and peak force, for two equal spheres and for a
 * sphere on a plane. */
#include "check.h"
#include "scene.h"

static void check_record(const bm_contact_record *r, double y_star, double r_star, double m_star,
                         double v) {
  double dmax, fmax, tc;
  hertz_analytic(y_star, r_star, m_star, v, &dmax, &fmax, &tc);
  /* measured: duration 1.7e-4 (the steps' grid), peaks 1.8e-7 and 3.2e-7,
   * the onset speed exactly */
  CHECK_REL(r->t_end_s - r->t_begin_s, tc, 5e-4);
  CHECK_REL(r->max_overlap_m, dmax, 1e-6);
  CHECK_REL(r->max_normal_force_n, fmax, 1e-6);
  CHECK_REL(r->vn_begin_m_s, v, 1e-15);
}

int main(void) {
  const double E = 21e9, nu = 0.3, d = 2e-3, rho = 6000.0, v = 2.0;
  const double y_star = 1.0 / (2.0 * (1 - nu * nu) / E);
  const double mass = rho * 4.0 / 3.0 * 3.14159265358979323846 * pow(0.5 * d, 3);
  double dmax, fmax, tc;
  hertz_analytic(y_star, 0.25 * d, 0.5 * mass, v, &dmax, &fmax, &tc);

  printf("two equal spheres head-on at %g m/s\n", v);
  {
    bm_sim_def def = scene_def(1.0, 0.0);
    def.dt_s = tc / 1733.7; /* not a divisor of t_c */
    def.record_contacts = 1;
    bm_bead_def beads[2] = {
        {.position_m = {0, 0, 0}, .velocity_m_s = {0.5 * v, 0, 0}, .diameter_m = d},
        {.position_m = {d + 1e-5, 0, 0}, .velocity_m_s = {-0.5 * v, 0, 0}, .diameter_m = d}};
    def.beads = beads;
    def.n_beads = 2;
    bm_sim *s = scene_create(&def);
    bm_sim_step(s, (int64_t)(3.0 * tc / def.dt_s));
    size_t n;
    const bm_contact_record *r = bm_sim_take_contact_records(s, &n);
    CHECK(n == 1);
    if (n == 1) check_record(r, y_star, 0.25 * d, 0.5 * mass, v);
    /* elastic: they leave with the speed they came */
    CHECK_REL(bm_sim_velocities(s)[3] - bm_sim_velocities(s)[0], v, 1e-8); /* measured 1.9e-9 */
    bm_sim_free(s);
  }
  printf("sphere on a plane at %g m/s\n", v);
  {
    bm_sim_def def = scene_def(1.0, 0.0);
    hertz_analytic(2.0 * y_star / 2.0, 0.5 * d, mass, v, &dmax, &fmax, &tc);
    def.dt_s = tc / 1733.7; /* not a divisor of t_c */
    def.record_contacts = 1;
    def.n_planes = 1;
    def.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
    bm_bead_def bead = {.position_m = {0, 0, 0.5 * d + 1e-5}, .velocity_m_s = {0, 0, -v},
                        .diameter_m = d};
    def.beads = &bead;
    def.n_beads = 1;
    bm_sim *s = scene_create(&def);
    bm_sim_step(s, (int64_t)(3.0 * tc / def.dt_s));
    size_t n;
    const bm_contact_record *r = bm_sim_take_contact_records(s, &n);
    CHECK(n == 1);
    /* bead and wall of the same material: E* is the same as bead-bead */
    if (n == 1) {
      check_record(r, y_star, 0.5 * d, mass, v);
      CHECK(r->b == -1);
    }
    CHECK_REL(bm_sim_velocities(s)[2], v, 1e-8); /* measured 2.9e-9 */
    bm_sim_free(s);
  }
  return check_summary("test_hertz");
}
