/* Oblique impacts: the Mindlin tangential spring and the Coulomb slider of
 * docs/model.md against solutions worked out here.
 * - Gross sliding (v_t = 3 v_n, mu = 0.2, e = 0.8: the contact point slides
 *   throughout, since v_t > 7/2 mu (1 + e) v_n): the tangential impulse is
 *   mu times the normal one, so a bead on a floor leaves with
 *   v_t' = v_t - mu (1 + e) v_n and spin 5 mu (1 + e) v_n / (2 r); two equal
 *   beads each change v_t by mu (1 + e) v_n / 2 and spin by 5/4 of that over r.
 *   e is the rebound measured in the same impact.
 * - Sticking (e = 1, v_t = 0.2 v_n, mu = 1): the tangential spring of
 *   stiffness 8 G* sqrt(R* delta) on the contact point's displacement, whose
 *   mass is 2m/7 (the bead's 1/m + r^2/I = 7/(2m)), beside the Hertz normal
 *   motion, with the slider |F_t| <= mu F_n (it acts near the end, where F_n
 *   falls faster than the spring): integrated here with 200,000 steps of a
 *   contact. The rebound's tangential speed and spin (the tangential motion
 *   reverses: its period is shorter than the contact's) against the run at
 *   2,000 steps per contact (the end of the contact, where the slider acts,
 *   is resolved coarsely at fewer: at 200 the touch point within a step moves
 *   the spin by 0.6 %). The tangential motion nearly completes a period
 *   (v_t' = 0.987 v_t); half the spring's stiffness would give 0.55 v_t. */
#include <string.h>

#include "check.h"
#include "core/vec.h"
#include "scene.h"

static const double d = 2e-3, r = 1e-3;

static bm_sim_def oblique_def(double e, double mu, double dt) {
  bm_sim_def def = scene_def(e, mu);
  def.dt_s = dt;
  def.impact_speed_m_s = 3.2;
  return def;
}

static void gross_sliding(void) {
  const double vn = 1.0, vt = 3.0, mu = 0.2, e = 0.8;
  printf("gross sliding: v_n %g, v_t %g m/s, mu %g, e %g\n", vn, vt, mu, e);
  {
    bm_sim_def def = oblique_def(e, mu, 1e-8);
    def.n_planes = 1;
    def.planes[0] = (bm_plane_def){.name = "floor", .normal = {0, 0, 1}};
    bm_bead_def bead = {.position_m = {0, 0, r + 2e-8}, .velocity_m_s = {vt, 0, -vn}, .diameter_m = d};
    def.beads = &bead;
    def.n_beads = 1;
    bm_sim *s = scene_create(&def);
    bm_sim_step(s, 4000); /* 40 us: the contact (about 20) and free flight */
    const double *v = bm_sim_velocities(s), *w = bm_sim_angular_velocities(s);
    const double e_m = v[2] / vn;
    printf("  bead on a floor: rebound e %.6f\n", e_m);
    CHECK(bm_sim_positions(s)[2] > r && fabs(e_m - e) < 0.01);
    CHECK_REL(v[0], vt - mu * (1.0 + e_m) * vn, 1e-9);
    /* the spin: the impulse times the lever r - delta (docs/model.md), between
     * r - delta_max and r */
    const double m = bm_sim_bead_mass(s, 0), ys = def.materials[0].youngs_modulus_pa /
                                                  (2.0 * (1.0 - pow(def.materials[0].poisson_ratio, 2.0)));
    double dmax, fmax, tc;
    hertz_analytic(ys, r, m, vn, &dmax, &fmax, &tc);
    const double w_r = 5.0 * mu * (1.0 + e_m) * vn / (2.0 * r);
    printf("  spin %.9g rad/s, impulse x r / I %.9g, x (r - delta_max) / I %.9g\n", w[1], w_r,
           w_r * (r - dmax) / r);
    CHECK(w[1] <= w_r && w[1] >= w_r * (r - dmax) / r);
    CHECK(w[1] > 0.99 * w_r);
    CHECK(v[1] == 0.0 && w[0] == 0.0 && w[2] == 0.0);
    bm_sim_free(s);
  }
}

/* The sticking impact integrated here: normal Hertz, tangential Mindlin
 * spring with the slider, for a bead of mass m on a floor of the same
 * material; the rebound's tangential speed of the centre and spin. */
static void sticking_reference(double E, double nu, double m, double vn, double vt, double mu,
                               double *vt_end, double *wy_end, double *slid_fraction) {
  const double ys = E / (2.0 * (1.0 - nu * nu)), gs = E / (4.0 * (2.0 - nu) * (1.0 + nu));
  double dmax, fmax, tc;
  hertz_analytic(ys, r, m, vn, &dmax, &fmax, &tc);
  const int n = 200000;
  const double h = tc / n, inertia = 0.4 * m * r * r;
  double delta = 0.0, vdel = vn, xi = 0.0, v = vt, w = 0.0;
  int steps = 0, slid = 0;
  /* the same kick-drift-kick, h a thousandth of the run's step */
  double fn = 0.0, ft = 0.0;
  for (;;) {
    vdel -= 0.5 * h * fn / m;
    v += 0.5 * h * ft / m;
    w -= 0.5 * h * (r - delta) * ft / inertia;
    delta += h * vdel;
    if (delta <= 0.0) break;
    xi += h * (v - (r - delta) * w); /* the contact point at r - delta */
    fn = 4.0 / 3.0 * ys * sqrt(r) * pow(delta, 1.5);
    const double kt = 8.0 * gs * sqrt(r * delta);
    ft = -kt * xi;
    if (fabs(ft) > mu * fn) {
      ft = ft > 0.0 ? mu * fn : -mu * fn;
      xi = -ft / kt;
      ++slid;
    }
    vdel -= 0.5 * h * fn / m;
    v += 0.5 * h * ft / m;
    w -= 0.5 * h * (r - delta) * ft / inertia;
    ++steps;
  }
  *vt_end = v;
  *wy_end = w;
  *slid_fraction = (double)slid / steps;
}

static void sticking(void) {
  const double vn = 1.0, vt = 0.2, mu = 1.0;
  printf("sticking: v_n %g, v_t %g m/s, mu %g, e 1\n", vn, vt, mu);
  bm_sim_def def = oblique_def(1.0, mu, 1.0);
  const double E = def.materials[0].youngs_modulus_pa, nu = def.materials[0].poisson_ratio;
  const double m = def.materials[0].density_kg_m3 * 4.0 / 3.0 * BM_PI * r * r * r;
  double dmax, fmax, tc;
  hertz_analytic(E / (2.0 * (1.0 - nu * nu)), r, m, vn, &dmax, &fmax, &tc);
  def.dt_s = tc / 2000.0;
  def.n_planes = 1;
  def.planes[0] = (bm_plane_def){.name = "floor", .normal = {0, 0, 1}};
  bm_bead_def bead = {.position_m = {0, 0, r + 0.5 * vn * def.dt_s}, .velocity_m_s = {vt, 0, -vn},
                      .diameter_m = d};
  def.beads = &bead;
  def.n_beads = 1;
  bm_sim *s = scene_create(&def);
  bm_sim_step(s, 4000);
  const double *v = bm_sim_velocities(s), *w = bm_sim_angular_velocities(s);
  double v_ref, w_ref, slid;
  sticking_reference(E, nu, m, vn, vt, mu, &v_ref, &w_ref, &slid);
  printf("  rebound: v_t %.6g m/s (reference %.6g), spin %.6g rad/s (reference %.6g); the slider "
         "acts over %.2g of the contact; v_n' %.6g\n", v[0], v_ref, w[1], w_ref, slid, v[2]);
  /* the slider acts, but little: the spring decides */
  CHECK(v_ref < 0.99 * vt && slid > 0.0 && slid < 0.05);
  CHECK(fabs(v[2] - vn) < 1e-3);
  CHECK(fabs(v[0] - v_ref) <= 5e-4 * vt);   /* measured 2.5e-4 */
  CHECK(fabs(w[1] - w_ref) * r <= 1.2e-3 * vt); /* measured 6.2e-4 */
  printf("  |v_t' - ref| %.3g of v_t, |spin - ref| r %.3g of v_t\n", fabs(v[0] - v_ref) / vt,
         fabs(w[1] - w_ref) * r / vt);
  bm_sim_free(s);
}

int main(void) {
  gross_sliding();
  sticking();
  return check_summary("test_oblique");
}
