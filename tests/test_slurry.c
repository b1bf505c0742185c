/* The slurry: terminal settling velocities against the force balance solved
 * here; drag exactly zero at zero slip and Stokes-like near it; the Couette
 * field's boundary values and Eq. 6 by finite differences; a neutrally
 * buoyant bead carried round by the pressure gradient keeps radius and speed;
 * a heavy bead at rest is driven as the drag law says. */
#include "check.h"
#include "scene.h"
#include "sim/sim.h"

static const double rho_s = 1029.0, mu = 1.1e-3, rho_b = 6000.0, g = 9.81;

/* the seed's drag, written here from Eqs. 3-5 (not from the library) */
static double drag_seed(double d, double v) {
  const double re = d * v * rho_s / mu;
  const double cd = 23.5 / re + 4.6 / sqrt(re) + 0.3;
  return 0.5 * cd * (3.14159265358979 * d * d / 4.0) * rho_s * v * v;
}

static double terminal_velocity(double d) {
  const double vol = 3.14159265358979 / 6.0 * d * d * d, net = (rho_b - rho_s) * vol * g;
  double lo = 1e-6, hi = 10.0;
  for (int it = 0; it < 200; ++it) {
    double mid = 0.5 * (lo + hi);
    if (drag_seed(d, mid) < net) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

static bm_sim_def wet_def(void) {
  bm_sim_def d = bm_sim_def_default();
  d.slurry.enabled = 1;
  d.slurry.field = BM_FLOW_STILL;
  d.threads = 1;
  d.impact_speed_m_s = 0.5;
  return d;
}

int main(void) {
  printf("terminal settling velocity in still slurry (seed drag, buoyancy)\n");
  const double ds[3] = {1.5e-3, 2e-3, 3e-3};
  for (int k = 0; k < 3; ++k) {
    bm_sim_def def = wet_def();
    def.dt_s = 2e-6;
    bm_bead_def bead = {.diameter_m = ds[k]};
    def.beads = &bead;
    def.n_beads = 1;
    bm_sim *s = scene_create(&def);
    bm_sim_step(s, 200000); /* 0.4 s: many relaxation times */
    printf("  d = %g mm\n", 1e3 * ds[k]);
    CHECK_REL(-bm_sim_velocities(s)[2], terminal_velocity(ds[k]), 5e-4); /* measured at most 2.5e-4 (3 mm) */
    bm_sim_free(s);
  }

  printf("drag at zero slip\n");
  {
    bm_sim_def def = wet_def();
    bm_slurry sl;
    bm_error err;
    bm_frame frame = {{0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    CHECK(bm_slurry_init(&sl, &def, &frame, &err) == BM_OK);
    const double zero[3] = {0, 0, 0}, tiny[3] = {1e-12, 0, 0};
    double f[3];
    bm_slurry_drag(&sl, 2e-3, zero, f);
    CHECK(f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0);
    bm_slurry_drag(&sl, 2e-3, tiny, f);
    CHECK(isfinite(f[0]));
    CHECK_REL(f[0] / 1e-12, 23.5 / 8.0 * 3.14159265358979 * mu * 2e-3, 1e-5);
    sl.drag_law = BM_DRAG_SCHILLER_NAUMANN;
    bm_slurry_drag(&sl, 2e-3, zero, f);
    CHECK(f[0] == 0.0);
    bm_slurry_drag(&sl, 2e-3, tiny, f);
    CHECK_REL(f[0] / 1e-12, 3.0 * 3.14159265358979 * mu * 2e-3, 1e-5);
  }

  printf("the Couette field: boundary values and Eq. 6\n");
  {
    bm_sim_def def = wet_def();
    def.mill.enabled = 1;
    def.slurry.field = BM_FLOW_COUETTE;
    bm_error err;
    bm_sim *s = bm_sim_create(&def, &err);
    CHECK(s != NULL);
    if (s) {
      const bm_slurry *sl = &s->slurry;
      const double w = 125.0, t = 0.04, ri = 0.025, ro = 0.0425;
      CHECK_REL(bm_slurry_vtheta(sl, ri, t, w), w * ri, 1e-12);
      CHECK(fabs(bm_slurry_vtheta(sl, ro, t, w)) <= 1e-12 * w * ri);
      double worst = 0.0;
      const double h = 1e-4;
      for (double r = 0.027; r < 0.041; r += 0.001) {
        /* G(r) = (1/r) d(r v)/dr; Eq. 6 says dG/dr = 0 */
#define G(x) ((((x) + h) * bm_slurry_vtheta(sl, (x) + h, t, w) - ((x) - h) * bm_slurry_vtheta(sl, (x) - h, t, w)) / (2 * h * (x)))
        double dg = (G(r + h) - G(r - h)) / (2 * h);
        double scale = fabs(G(r)) / r;
        if (fabs(dg) / scale > worst) worst = fabs(dg) / scale;
#undef G
      }
      printf("  largest |dG/dr| / (|G|/r) = %.3g\n", worst);
      CHECK(worst < 5e-11); /* measured 1.1e-11: the differences' rounding */
      /* near the lids and in the front gap */
      CHECK(bm_slurry_vtheta(sl, 0.03, 0.08, w) == 0.0);
      CHECK(bm_slurry_vtheta(sl, 0.01, 0.0, w) == 0.0);
      CHECK_REL(bm_slurry_vtheta(sl, 0.01, 0.013, w), w * 0.01, 1e-12);
      CHECK_REL(bm_slurry_vtheta(sl, 0.03, 0.0775, w), 0.5 * bm_slurry_vtheta(sl, 0.03, 0.04, w), 1e-14);
      bm_sim_free(s);
    }
  }

  printf("a neutrally buoyant bead goes round with the slurry (pressure gradient on, no gravity)\n");
  {
    bm_sim_def def = wet_def();
    def.mill.enabled = 1;
    def.mill.n_pin_rows = 0;
    def.mill.speed_rpm = 1200.0;
    def.slurry.field = BM_FLOW_COUETTE;
    def.slurry.pressure_gradient = 1;
    def.gravity_m_s2[2] = 0.0;
    def.materials[0].density_kg_m3 = rho_s;
    def.dt_s = 1e-6;
    bm_error err;
    bm_sim *probe = bm_sim_create(&def, &err);
    const double w = 1200.0 * 2 * 3.14159265358979 / 60, r0 = 0.03375;
    const double v0 = bm_slurry_vtheta(&probe->slurry, r0, 0.04, w);
    bm_sim_free(probe);
    bm_bead_def bead = {.position_m = {0.04, r0, 0}, .velocity_m_s = {0, 0, v0}, .diameter_m = 2e-3};
    def.beads = &bead;
    def.n_beads = 1;
    bm_sim *s = scene_create(&def);
    /* one agitator revolution. (Longer, the orbit drifts: this Couette flow, with
     * r v_theta falling outward, is Rayleigh-unstable, and the integration error
     * seeds the instability, which the weak drag of a co-moving bead cannot hold.) */
    const double period = 2 * 3.14159265358979 / w;
    bm_sim_step(s, (int64_t)(period / def.dt_s));
    const double *x = bm_sim_positions(s), *v = bm_sim_velocities(s);
    printf("  one agitator revolution, %.4g s (the bead turns %.2f times)\n", period,
           period * v0 / (2 * 3.14159265358979 * r0));
    CHECK_REL(sqrt(x[1] * x[1] + x[2] * x[2]), r0, 1e-4); /* measured 2.5e-5 */
    CHECK_REL(bm_norm(v), v0, 1e-4);                      /* measured 2.9e-5 */
    bm_sim_free(s);
  }

  printf("a heavy bead at rest is driven by the drag of its slip\n");
  {
    bm_sim_def def = wet_def();
    def.mill.enabled = 1;
    def.mill.n_pin_rows = 0;
    def.slurry.field = BM_FLOW_COUETTE;
    def.gravity_m_s2[2] = 0.0;
    def.slurry.buoyancy = 0;
    def.dt_s = 1e-6;
    const double r0 = 0.03375, d = 2e-3, T = 3e-3;
    bm_bead_def bead = {.position_m = {0.04, r0, 0}, .diameter_m = d};
    def.beads = &bead;
    def.n_beads = 1;
    bm_sim *s = scene_create(&def);
    const double w = 1200.0 * 2 * 3.14159265358979 / 60;
    const double u = bm_slurry_vtheta(&s->slurry, r0, 0.04, w);
    bm_sim_step(s, (int64_t)(T / def.dt_s));
    /* m dv/dt = F(u - v), solved here with RK4 (the bead moves 0.3 mm: u barely changes) */
    const double m = rho_b * 3.14159265358979 / 6 * d * d * d;
    double vv = 0.0;
    const int n = 30000;
    const double h = T / n;
    for (int k = 0; k < n; ++k) {
      double k1 = drag_seed(d, u - vv) / m, k2 = drag_seed(d, u - vv - 0.5 * h * k1) / m;
      double k3 = drag_seed(d, u - vv - 0.5 * h * k2) / m, k4 = drag_seed(d, u - vv - h * k3) / m;
      vv += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    printf("  slurry %.4g m/s at the bead\n", u);
    CHECK_REL(bm_norm(bm_sim_velocities(s)), vv, 5e-5); /* measured 9.1e-6 */
    CHECK(bm_sim_drag_work(s) > 0.0); /* the slurry drove it */
    bm_sim_free(s);
  }
  return check_summary("test_slurry");
}
