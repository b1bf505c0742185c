/* The slurry's drag work, checked two ways.
 * - A bead shot through still slurry, with no gravity and nothing to touch:
 *   its speed follows m dv/dt = -F_d(v), integrated here (RK4) from the seed's
 *   drag law written out in this file (docs/model.md, "Slurry"; not the
 *   library's), and the drag work the run reports is the kinetic energy it
 *   lost, 1/2 m (v0^2 - v^2), and the integral of F_d . v of the law.
 * - A bead at rest in the Couette slurry: the drag work is the kinetic
 *   energy it gains.
 * - The energy balance of a wet mill: with the agitator turning, the work it
 *   puts in equals the beads' gain in kinetic, gravitational and buoyancy
 *   potential energy, plus what the contacts dissipated (ended and open), less
 *   the drag work (positive when the slurry drives the beads). */
#include "check.h"
#include "scene.h"
#include "sim/sim.h"

static const double rho_s = 1029.0, mu = 1.1e-3;

/* The seed's drag force magnitude at slip speed u (Eqs. 3-5), N. */
static double drag_seed(double d, double u) {
  if (u <= 0.0) return 0.0;
  const double re = rho_s * u * d / mu;
  const double cd = 23.5 / re + 4.6 / sqrt(re) + 0.3;
  return 0.5 * cd * (3.14159265358979 * d * d / 4.0) * rho_s * u * u;
}

/* RK4 of m dv/dt = -F_d(v) and dW/dt = -F_d(v) v over t in n steps. */
static void drag_decay(double d, double m, double v0, double t, int n, double *v_end, double *work) {
  double v = v0, w = 0.0;
  const double h = t / n;
  for (int i = 0; i < n; ++i) {
    const double k1 = -drag_seed(d, v) / m;
    const double k2 = -drag_seed(d, v + 0.5 * h * k1) / m;
    const double k3 = -drag_seed(d, v + 0.5 * h * k2) / m;
    const double k4 = -drag_seed(d, v + h * k3) / m;
    const double p1 = k1 * v, p2 = k2 * (v + 0.5 * h * k1), p3 = k3 * (v + 0.5 * h * k2),
                 p4 = k4 * (v + h * k3);
    w += m * h / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
    v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  *v_end = v;
  *work = w;
}

/* The step's own scheme (kick, drift, force at the half-step velocity, kick;
 * the drag work of a step F_d . v dt at that velocity), written here for one
 * bead on a line: the run must give the same numbers to rounding. */
static void kdk_decay(double d, double m, double v0, double dt, int64_t n, double *v_end, double *work) {
  double v = v0, f = -drag_seed(d, v0), w = 0.0; /* the set-up's force pass is no step: no work */
  for (int64_t i = 0; i < n; ++i) {
    v += 0.5 * dt * f / m;
    f = -drag_seed(d, v);
    w += f * v * dt;
    v += 0.5 * dt * f / m;
  }
  *v_end = v;
  *work = w;
}

static void single_bead(void) {
  printf("a 2 mm bead shot at 1 m/s through still slurry, no gravity\n");
  bm_sim_def def = bm_sim_def_default();
  def.slurry.enabled = 1;
  def.slurry.field = BM_FLOW_STILL;
  def.gravity_m_s2[2] = 0.0;
  def.threads = 1;
  def.impact_speed_m_s = 1.0;
  def.dt_s = 1e-6;
  const double d = 2e-3, v0 = 1.0, t = 0.02; /* 0.4 of the time v/a at the start */
  const int64_t n = (int64_t)llround(t / def.dt_s);
  bm_bead_def bead = {.diameter_m = d, .velocity_m_s = {0.6 * v0, 0.0, -0.8 * v0}};
  def.beads = &bead;
  def.n_beads = 1;
  bm_sim *s = scene_create(&def);
  const double m = bm_sim_bead_mass(s, 0);
  /* no step taken, no work done (the set-up's force pass added one step's
   * F_d.v dt before this was fixed) */
  printf("  drag work at creation %.3g J\n", bm_sim_drag_work(s));
  CHECK(bm_sim_drag_work(s) == 0.0);
  bm_sim_step(s, n);
  const double *v = bm_sim_velocities(s);
  const double speed = bm_norm(v);
  double v_ref, w_ref, v_kdk, w_kdk;
  drag_decay(d, m, v0, t, 20000, &v_ref, &w_ref);
  kdk_decay(d, m, v0, def.dt_s, n, &v_kdk, &w_kdk);
  const double lost = 0.5 * m * (v0 * v0 - speed * speed);
  printf("  speed %.12g m/s: the scheme here %.12g, RK4 of the law %.12g\n", speed, v_kdk, v_ref);
  printf("  drag work %.12g J: the scheme here %.12g, kinetic energy lost %.12g, RK4 integral of F_d.v %.12g\n",
         bm_sim_drag_work(s), w_kdk, -lost, w_ref);
  printf("  off the straight line: %.3g m/s across, %.3g along y\n", v[0] * 0.8 + v[2] * 0.6, v[1]);
  CHECK(speed < 0.8 * v0); /* the drag did something */
  /* still straight: the drag is along -v */
  CHECK(v[1] == 0.0 && fabs(v[0] * 0.8 + v[2] * 0.6) < 1e-14); /* measured 2.3e-15 */
  /* the run is the scheme with the law of docs/model.md (measured 8.1e-15 and 3.5e-15) */
  CHECK_REL(speed, v_kdk, 1e-13);
  CHECK_REL(bm_sim_drag_work(s), w_kdk, 1e-13);
  /* the scheme against the exact solution: the force at the half-step
   * velocity, a lag of O(dt) (measured 7.6e-6 in the speed; 1.1e-5 and 2.1e-5
   * in the work: the work's first and last half steps) */
  CHECK_REL(speed, v_ref, 2e-5);
  CHECK_REL(bm_sim_drag_work(s), w_ref, 4e-5);
  CHECK_REL(bm_sim_drag_work(s), -lost, 5e-5);
  /* the force on the bead is the law's drag at its half-step speed */
  const double *f = bm_sim_forces(s);
  const double v_half = speed + 0.5 * def.dt_s * bm_norm(f) / m;
  CHECK_REL(bm_norm(f), drag_seed(d, v_half), 1e-13); /* measured 7e-16 */
  bm_sim_free(s);
}

/* A bead at rest between shaft and wall, no gravity, no pins: the Couette
 * slurry drives it; the only force is the drag, so its work is the kinetic
 * energy gained, and at the start the power is F_d . v = 0 (v = 0). */
static void couette_bead(void) {
  printf("a 2 mm bead at rest in the Couette slurry at 1200 rpm, no gravity\n");
  bm_sim_def def = bm_sim_def_default();
  def.mill.enabled = 1;
  def.mill.n_pin_rows = 0;
  def.slurry.enabled = 1;
  def.slurry.buoyancy = 0;
  def.gravity_m_s2[2] = 0.0;
  def.threads = 1;
  def.dt_s = 1e-6;
  bm_bead_def bead = {.position_m = {0.04, 0.03375, 0}, .diameter_m = 2e-3};
  def.beads = &bead;
  def.n_beads = 1;
  bm_sim *s = scene_create(&def);
  CHECK(bm_sim_drag_work(s) == 0.0);
  bm_sim_step(s, 3000);
  const double *v = bm_sim_velocities(s);
  const double ke = 0.5 * bm_sim_bead_mass(s, 0) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  printf("  speed %.6g m/s: drag work %.9g J, kinetic energy gained %.9g J\n", bm_norm(v),
         bm_sim_drag_work(s), ke);
  CHECK(bm_norm(v) > 0.05); /* driven */
  /* measured 3.0e-5: the work's half steps at the ends, where the speed
   * changes fastest (the scheme's O(dt) lag, as for the bead above) */
  CHECK_REL(bm_sim_drag_work(s), ke, 1e-4);
  bm_sim_free(s);
}

static double open_contact_work(const bm_sim *s) {
  double w = 0.0;
  for (int k = 0; k < 2; ++k) {
    const bm_pairlist *l = k ? &s->wpairs : &s->pairs;
    for (int part = 0; part < l->n_parts; ++part)
      for (int32_t q = 0; q < l->cur[part].n; ++q) w += l->cur[part].cs[q].work;
  }
  return w;
}

/* Gravitational and buoyancy potential, J: -m g.x + rho_s V g.x over the beads. */
static double potential(const bm_sim *s, const double g[3], int buoyancy) {
  const double *x = bm_sim_positions(s), *r = bm_sim_radii(s);
  double u = 0.0;
  for (int i = 0; i < bm_sim_bead_count(s); ++i) {
    const double gx = g[0] * x[3 * i] + g[1] * x[3 * i + 1] + g[2] * x[3 * i + 2];
    const double vb = 4.0 / 3.0 * 3.14159265358979 * r[i] * r[i] * r[i];
    u += -bm_sim_bead_mass(s, i) * gx + (buoyancy ? rho_s * vb * gx : 0.0);
  }
  return u;
}

static void mill_balance(void) {
  printf("energy balance of a wet mill: 1500 beads among the pins, Couette slurry, 1200 rpm\n");
  bm_sim_def def = bm_sim_def_default();
  def.threads = 1;
  def.mill.enabled = 1;
  def.slurry.enabled = 1;
  def.fill = (bm_fill_def){.count = 1500, .diameter_m = 2e-3, .region = BM_FILL_BOX,
                           .box_min_m = {0.02, -0.0425, -0.0425}, .box_max_m = {0.078, 0.0425, 0.0425},
                           .speed_m_s = 1.0};
  def.duration_s = 0.004;
  def.stats.warmup_s = 0.0;
  def.stats.sample_interval_s = 0.0005;
  bm_sim *s = scene_create(&def);
  const bm_energy e0 = bm_sim_energy(s);
  const double u0 = potential(s, def.gravity_m_s2, 1);
  CHECK(bm_sim_drag_work(s) == 0.0);
  bm_sim_step(s, (int64_t)llround(def.duration_s / def.dt_s));
  const bm_energy e1 = bm_sim_energy(s);
  const double u1 = potential(s, def.gravity_m_s2, 1);
  int n;
  const bm_stats_row *rows = bm_sim_stats_rows(s, &n);
  bm_stats_row last;
  const int partial = bm_sim_stats_partial_row(s, &last);
  double input = 0.0, dissipated = 0.0, drag_rows = 0.0;
  int64_t walls = 0;
  for (int r = 0; r < n + partial; ++r) {
    const bm_stats_row *row = r < n ? &rows[r] : &last;
    input += row->power_w * row->duration_s;
    drag_rows += row->drag_power_w * row->duration_s;
    for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
      dissipated += row->dissipated_j[k];
      if (k != BM_EVENT_BEAD) walls += row->events[k];
    }
  }
  const double drag = bm_sim_drag_work(s), open = -open_contact_work(s);
  const double gain = (e1.kinetic_translational + e1.kinetic_rotational + u1) -
                      (e0.kinetic_translational + e0.kinetic_rotational + u0);
  printf("  in %.9g J = gain %.9g J + dissipated %.9g J + open contacts %.9g J - drag work %.9g J "
         "(%lld wall events)\n", input, gain, dissipated, open, drag, (long long)walls);
  const double closure = gain + dissipated + open - drag;
  printf("  gain + dissipated + open - drag = %.9g J: off by %.3g of the input, %.3g of the drag work\n",
         closure, fabs(closure - input) / input, fabs(closure - input) / fabs(drag));
  /* the balance means something only when the drag is a large term */
  CHECK(input > 0.0 && fabs(drag) > 0.2 * input && walls > 100);
  /* the rows' drag power is the drag work (the same sums, in intervals) */
  CHECK_REL(drag_rows, drag, 1e-12);
  /* measured 4.0e-5 of the input (1.5e-4 of the drag work): the drag work's
   * O(dt) lag of the single bead above, with the contacts' own trapezoid
   * balance (1.7e-5 dry, test_events) */
  CHECK_REL(closure, input, 1e-4);
  bm_sim_free(s);
}

int main(void) {
  single_bead();
  couette_bead();
  mill_balance();
  return check_summary("test_drag_energy");
}
