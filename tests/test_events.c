/* Collision events and their statistics against what the set-up prescribes:
 * - a head-on collision is one event, with the prescribed relative speed;
 * - a set of prescribed collisions (beads of three sizes, and beads on a
 *   floor) sums to the analytic E_w = sum 1/2 m v^2 / (W t_s);
 * - the energy a contact dissipates equals the kinetic energy the beads lost
 *   (head-on and oblique with friction and spin, bead-bead and bead-wall);
 * - a bead resting on a pin gives the agitator the torque -m g z, and a bead
 *   resting on the chamber wall puts its weight on it;
 * - the energy balance of a turning agitator closes: the power it puts in
 *   equals the beads' gain of kinetic and potential energy plus what their
 *   contacts dissipated;
 * - W from the solids fraction is the powder in the slurry volume;
 * - the batch-means error of a steady correlated series is the true standard
 *   error, and shrinks like 1/sqrt(time);
 * - spectrum bins hold their edges;
 * - a step's events are counted in (bead, partner, end) order, whichever
 *   thread found them in whatever order (the sums are made so that another
 *   order gives other bits). */
#include "check.h"
#include "core/rng.h"
#include "scene.h"
#include "sim/sim.h"
#include "core/vec.h"

#include "beadmill/geometry.h"

static double bead_mass(double d) { return 6000.0 * BM_PI / 6.0 * d * d * d; }

/* Kinetic energy, translational and rotational, J. */
static double kinetic(const bm_sim *s) {
  bm_energy e = bm_sim_energy(s);
  return e.kinetic_translational + e.kinetic_rotational;
}

/* A definition for collisions prescribed in code: no gravity, W given, the
 * whole run measured. */
static bm_sim_def event_def(double e, double friction, double dt, int64_t steps) {
  bm_sim_def d = scene_def(e, friction);
  d.dt_s = dt;
  d.duration_s = (double)steps * dt;
  d.stats.warmup_s = 0.0;
  d.slurry.sample_mass_kg = 1e-3;
  d.record_contacts = 1;
  return d;
}

static void head_on(void) {
  printf("head-on collision of two 2 mm beads at 1 m/s, e = 0.5\n");
  const double d = 2e-3, v = 1.0;
  bm_sim_def def = event_def(0.5, 0.0, 2e-8, 3000);
  bm_bead_def beads[2] = {
      {.position_m = {0, 0, 0}, .velocity_m_s = {0.5 * v, 0, 0}, .diameter_m = d},
      {.position_m = {d + 1e-6, 0, 0}, .velocity_m_s = {-0.5 * v, 0, 0}, .diameter_m = d}};
  def.beads = beads;
  def.n_beads = 2;
  bm_sim *s = scene_create(&def);
  const double ke0 = kinetic(s);
  bm_sim_step(s, 3000);
  bm_collision_summary cs;
  bm_sim_collision_summary(s, &cs);
  const double m = bead_mass(d);
  printf("  events: %lld bead-bead, %lld others\n", (long long)cs.events[BM_EVENT_BEAD],
         (long long)(cs.events[BM_EVENT_PLANE] + cs.events[BM_EVENT_CHAMBER]));
  CHECK(cs.events[BM_EVENT_BEAD] == 1);
  for (int k = 1; k < BM_N_EVENT_KINDS; ++k) CHECK(cs.events[k] == 0);
  /* exact to rounding: measured 1.4e-16, 1.5e-15 and 1.5e-15 */
  CHECK_REL(cs.impact_j[BM_EVENT_BEAD], 0.5 * m * v * v, 1e-15);
  CHECK_REL(cs.impact_normal_j[BM_EVENT_BEAD], 0.5 * m * v * v, 1e-15);
  CHECK_REL(cs.measured_s, 3000 * 2e-8, 1e-14);
  CHECK_REL(cs.e_w, 0.5 * m * v * v / (1e-3 * 3000 * 2e-8), 1e-14);
  size_t n;
  const bm_contact_record *r = bm_sim_take_contact_records(s, &n);
  CHECK(n == 1);
  if (n == 1) {
    CHECK_REL(r[0].v_begin_m_s, v, 1e-15); /* measured 0 */
    CHECK_REL(r[0].vn_begin_m_s, v, 1e-15);
    CHECK(r[0].kind == BM_EVENT_BEAD);
    printf("  dissipated by the contact vs kinetic energy lost:\n");
    CHECK_REL(r[0].dissipated_j, ke0 - kinetic(s), 1e-13); /* measured 7.2e-16 */
    /* the analytic loss at e = 0.5: the measured rebound is e to 2.5e-5 (5.1e-5 here) */
    CHECK_REL(r[0].dissipated_j, 0.5 * (0.5 * m) * v * v * (1.0 - 0.25), 2e-4);
    CHECK_REL(cs.dissipated_j[BM_EVENT_BEAD], r[0].dissipated_j, 1e-12);
  }
  bm_sim_free(s);
}

/* Beads of three sizes in pairs, and beads falling onto a floor, each
 * colliding once; the pairs' relative velocity has a part across the line
 * of centres, so the normal variant is smaller. */
static void prescribed_set(void) {
  printf("a set of prescribed collisions: 6 pairs of 1, 2 and 3 mm beads, 3 beads on a floor\n");
  bm_sim_def def = event_def(0.6, 0.0, 2e-8, 4000);
  def.n_planes = 1;
  def.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
  bm_bead_def beads[15];
  int n = 0;
  double want = 0.0, want_n = 0.0, want_bead = 0.0, want_floor = 0.0;
  const double sizes[6][2] = {{1e-3, 1e-3}, {2e-3, 2e-3}, {3e-3, 3e-3},
                              {1e-3, 3e-3}, {2e-3, 3e-3}, {1e-3, 2e-3}};
  for (int p = 0; p < 6; ++p) {
    const double da = sizes[p][0], db = sizes[p][1], va = 0.3 + 0.2 * p, vb = -0.4, vy = 0.1 * p;
    const double y = 0.01 * p, z = 0.01;
    beads[n++] = (bm_bead_def){.position_m = {0, y, z}, .velocity_m_s = {va, vy, 0}, .diameter_m = da};
    beads[n++] = (bm_bead_def){.position_m = {0.5 * (da + db) + 1e-6, y, z},
                               .velocity_m_s = {vb, 0, 0}, .diameter_m = db};
    const double ma = bead_mass(da), mb = bead_mass(db), me = 2.0 * ma * mb / (ma + mb);
    const double vr2 = (va - vb) * (va - vb) + vy * vy;
    want_bead += 0.5 * me * vr2;
    want_n += 0.5 * me * (va - vb) * (va - vb);
  }
  for (int k = 0; k < 3; ++k) {
    const double dd = 1e-3 * (k + 1), v = 0.5 + k;
    beads[n++] = (bm_bead_def){.position_m = {0.1, 0.01 * k, 0.5 * dd + 1e-6},
                               .velocity_m_s = {0.2, 0, -v}, .diameter_m = dd};
    want_floor += 0.5 * bead_mass(dd) * (v * v + 0.04);
    want_n += 0.5 * bead_mass(dd) * v * v;
  }
  want = want_bead + want_floor;
  def.beads = beads;
  def.n_beads = n;
  bm_sim *s = scene_create(&def);
  bm_sim_step(s, 4000);
  bm_collision_summary cs;
  bm_sim_collision_summary(s, &cs);
  const double wts = 1e-3 * 4000 * 2e-8;
  CHECK(cs.events[BM_EVENT_BEAD] == 6);
  CHECK(cs.events[BM_EVENT_PLANE] == 3);
  /* exact to rounding: measured 1.6e-15, 1.3e-15, 1.5e-15 */
  CHECK_REL(cs.e_w, want / wts, 1e-14);
  CHECK_REL(cs.e_w_kind[BM_EVENT_BEAD], want_bead / wts, 1e-14);
  CHECK_REL(cs.e_w_kind[BM_EVENT_PLANE], want_floor / wts, 1e-14);
  /* the line of centres turns a little before the first overlap */
  CHECK_REL(cs.e_w_normal, want_n / wts, 5e-5); /* measured 1.2e-5 */
  CHECK_REL(cs.impact_power_w, want / (4000 * 2e-8), 1e-14); /* measured 1.5e-15 */
  /* the spectra count every event once, in the bin of its energy */
  const int64_t *sp = bm_sim_spectra(s);
  int64_t total = 0;
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k)
    for (int b = 0; b < BM_SPECTRUM_BINS; ++b)
      total += sp[(k * BM_N_SPECTRA + BM_SPECTRUM_IMPACT) * BM_SPECTRUM_BINS + b];
  CHECK(total == 9);
  const double m1 = bead_mass(1e-3), e0 = 0.5 * m1 * (0.3 + 0.4) * (0.3 + 0.4);
  CHECK(sp[(BM_EVENT_BEAD * BM_N_SPECTRA + BM_SPECTRUM_IMPACT) * BM_SPECTRUM_BINS + bm_spectrum_bin(e0)] >= 1);
  bm_sim_free(s);
}

/* An oblique impact with friction and spin: the contact's dissipated energy
 * against the kinetic energy lost, translational and rotational. */
static void oblique(int wall) {
  printf("oblique impact with friction 0.3 and spin, e = 0.7, %s\n", wall ? "on a floor" : "two beads");
  const double d = 2e-3;
  bm_sim_def def = event_def(0.7, 0.3, 1e-8, 6000);
  bm_bead_def beads[2] = {
      {.position_m = {0, 0, 0}, .velocity_m_s = {0.8, 0.3, 0.1}, .angular_velocity_rad_s = {50, -120, 300},
       .diameter_m = d},
      {.position_m = {d * 0.95, d * 0.3, 0}, .velocity_m_s = {-0.4, 0, 0}, .diameter_m = 1.5e-3}};
  beads[1].position_m[0] = sqrt(pow(0.5 * (d + 1.5e-3) + 1e-6, 2) - pow(d * 0.3, 2));
  if (wall) {
    def.n_planes = 1;
    def.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
    beads[0] = (bm_bead_def){.position_m = {0, 0, 0.5 * d + 1e-6}, .velocity_m_s = {0.6, -0.2, -1.0},
                             .angular_velocity_rad_s = {100, 40, -200}, .diameter_m = d};
  }
  def.beads = beads;
  def.n_beads = wall ? 1 : 2;
  bm_sim *s = scene_create(&def);
  const double ke0 = kinetic(s);
  bm_sim_step(s, 6000);
  size_t n;
  const bm_contact_record *r = bm_sim_take_contact_records(s, &n);
  CHECK(n == 1);
  if (n == 1) {
    printf("  %s contact of %.3g s, slip at onset %.3g m/s\n", bm_event_kind_name((bm_event_kind)r[0].kind),
           r[0].t_end_s - r[0].t_begin_s, r[0].vt_begin_m_s);
    CHECK(r[0].vt_begin_m_s > 0.1);
    CHECK_REL(r[0].dissipated_j, ke0 - kinetic(s), 1e-13); /* measured at most 2.3e-14 */
  }
  bm_sim_free(s);
}

/* The default mill with one pin pointing up (+z) at 30 mm and the agitator
 * at rest; gravity along -y holds one bead against the pin's side at height
 * z0 and another against the chamber wall. */
static void torque_and_wall_force(void) {
  printf("a bead resting on a pin, another on the chamber wall (gravity -y)\n");
  bm_sim_def def = bm_sim_def_default();
  def.threads = 1;
  def.gravity_m_s2[1] = -9.81;
  def.gravity_m_s2[2] = 0.0;
  def.default_interaction.restitution = 0.3;
  def.default_interaction.friction = 0.5;
  def.dt_s = 1e-6;
  def.duration_s = 0.03;
  def.stats.warmup_s = 0.015;
  def.mill.enabled = 1;
  def.mill.speed_rpm = 0.0;
  def.mill.n_pin_rows = 1;
  def.mill.pin_rows[0] = (bm_pin_row_def){.axial_m = 30e-3, .count = 1, .angle_deg = 90.0};
  const double d = 2e-3, z0 = 31e-3, r_pin = 3e-3, r_ch = 42.5e-3;
  bm_bead_def beads[2] = {
      {.position_m = {30e-3, r_pin + 0.5 * d + 1e-7, z0}, .diameter_m = d},
      {.position_m = {60e-3, -(r_ch - 0.5 * d - 1e-7), 0}, .diameter_m = d}};
  def.beads = beads;
  def.n_beads = 2;
  bm_sim *s = scene_create(&def);
  bm_sim_step(s, 30000);
  bm_collision_summary cs;
  bm_sim_collision_summary(s, &cs);
  const double m = bead_mass(d), g = 9.81;
  const int i = bm_sim_bead_index(s, 0);
  const double z = bm_sim_positions(s)[3 * i + 2];
  printf("  bead on the pin at z = %.6g m\n", z);
  CHECK_REL(z, z0, 1e-15);
  CHECK_REL(cs.torque_nm, -m * g * z, 1e-13); /* measured 2.9e-15 */
  CHECK(fabs(cs.power_w) == 0.0);
  CHECK_REL(cs.chamber_force_n[1], -m * g, 1e-13); /* measured 1.1e-14 */
  CHECK(fabs(cs.chamber_force_n[0]) < 1e-6 * m * g && fabs(cs.chamber_force_n[2]) < 1e-6 * m * g);
  CHECK(cs.torque_stderr_nm < 1e-4 * m * g * z);
  bm_sim_free(s);
}

/* Work of the contacts under way (internal: their running work), J. */
static double open_contact_work(const bm_sim *s) {
  double w = 0.0;
  for (int k = 0; k < 2; ++k) {
    const bm_pairlist *l = k ? &s->wpairs : &s->pairs;
    for (int part = 0; part < l->n_parts; ++part)
      for (int32_t q = 0; q < l->cur[part].n; ++q) w += l->cur[part].cs[q].work;
  }
  return w;
}

static void energy_balance(void) {
  printf("energy balance: 4000 beads of 2 mm in the mill, agitator at 1200 rpm from the start, dry\n");
  bm_sim_def def = bm_sim_def_default();
  def.threads = 2;
  def.mill.enabled = 1;
  def.fill = (bm_fill_def){.count = 4000, .diameter_m = 2e-3, .packing_fraction = 0.6,
                           .region = BM_FILL_MILL};
  def.duration_s = 0.005;
  def.stats.warmup_s = 0.0;
  def.stats.sample_interval_s = 0.0005;
  bm_sim *s = scene_create(&def);
  const bm_energy e0 = bm_sim_energy(s);
  bm_sim_step(s, (int64_t)llround(def.duration_s / def.dt_s));
  const bm_energy e1 = bm_sim_energy(s);
  int n;
  const bm_stats_row *rows = bm_sim_stats_rows(s, &n);
  double input = 0.0, dissipated = 0.0;
  int64_t events = 0;
  bm_stats_row last;
  const int partial = bm_sim_stats_partial_row(s, &last);
  for (int r = 0; r < n + partial; ++r) {
    const bm_stats_row *row = r < n ? &rows[r] : &last;
    input += row->power_w * row->duration_s;
    for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
      dissipated += row->dissipated_j[k];
      events += row->events[k];
    }
  }
  const double gain = (e1.kinetic_translational + e1.kinetic_rotational + e1.gravitational) -
                      (e0.kinetic_translational + e0.kinetic_rotational + e0.gravitational);
  printf("  %d rows, %lld events; in %.6g J = gain %.6g J + dissipated %.6g J + open contacts %.6g J\n",
         n, (long long)events, input, gain, dissipated, -open_contact_work(s));
  CHECK(n == 9 && partial && events > 1000);
  CHECK(input > 0.0 && dissipated > 0.1 * input);
  /* the trapezoid sums are the integrator's own balance (measured 7.9e-6) */
  CHECK_REL(gain + dissipated - open_contact_work(s), input, 3e-5);
  bm_sim_free(s);
}

static void sample_mass_from_fraction(void) {
  printf("sample mass W from the solids fraction\n");
  bm_sim_def def = bm_sim_def_default();
  def.threads = 1;
  def.mill.enabled = 1;
  def.fill = (bm_fill_def){.count = 200, .diameter_m = 2e-3, .packing_fraction = 0.6,
                           .region = BM_FILL_MILL};
  def.slurry.solids_mass_fraction = 0.05;
  bm_sim *s = scene_create(&def);
  const double vb = 200 * BM_PI / 6.0 * 8e-9;
  CHECK_REL(bm_sim_sample_mass(s), 0.05 * 1029.0 * (bm_mill_free_volume(&def.mill) - vb), 1e-12);
  bm_sim_free(s);
}

static double gauss(bm_rng *r) {
  double u = bm_rng_uniform(r), v = bm_rng_uniform(r);
  return sqrt(-2.0 * log(1.0 - u)) * cos(2.0 * BM_PI * v);
}

/* AR(1), x_t = phi x_(t-1) + eps: the standard error of the mean of n
 * values is 1 / ((1 - phi) sqrt(n)) for large n. Compared in root mean
 * square over the series: the mean of a standard deviation from 10 values
 * is 2.7% low by itself (c4), its square is not; what is left is the
 * finite-batch bias, about 1% at 100 values a batch. */
static void batch_means(void) {
  printf("batch means of a steady AR(1) series, phi = 0.5, 10 batches, 400 series\n");
  const double phi = 0.5;
  const int n1 = 1000, n4 = 4000, seeds = 400;
  double *x = malloc(sizeof(double) * n4);
  double s1 = 0.0, s4 = 0.0;
  for (int k = 0; k < seeds; ++k) {
    bm_rng r;
    bm_rng_seed(&r, 1000 + k);
    double y = gauss(&r) / sqrt(1.0 - phi * phi);
    for (int t = 0; t < n4; ++t) {
      x[t] = y;
      y = phi * y + gauss(&r);
    }
    double mean, e1, e4;
    CHECK(bm_batch_means(x, n1, 10, &mean, &e1) == 10);
    bm_batch_means(x, n4, 10, &mean, &e4);
    s1 += e1 * e1 / seeds;
    s4 += e4 * e4 / seeds;
  }
  free(x);
  s1 = sqrt(s1);
  s4 = sqrt(s4);
  CHECK_REL(s1, 1.0 / ((1.0 - phi) * sqrt(n1)), 0.05);
  CHECK_REL(s4, 1.0 / ((1.0 - phi) * sqrt(n4)), 0.05);
  CHECK_REL(s1 / s4, 2.0, 0.05);
  double mean, e;
  CHECK(bm_batch_means((const double[3]){1, 2, 3}, 3, 10, &mean, &e) == 0 && isnan(e));
  CHECK_REL(mean, 2.0, 1e-15);
}

static void spectrum_bins(void) {
  printf("spectrum bins\n");
  int ok = 1;
  for (int k = 0; k < BM_SPECTRUM_BINS; ++k) {
    ok &= bm_spectrum_bin(bm_spectrum_edge(k)) == k;
    if (k + 1 < BM_SPECTRUM_BINS) ok &= bm_spectrum_bin(0.999999 * bm_spectrum_edge(k + 1)) == k;
  }
  CHECK(ok);
  /* against a linear search, at and beside every edge and over 24 decades */
  double edge[BM_SPECTRUM_BINS];
  for (int k = 0; k < BM_SPECTRUM_BINS; ++k) edge[k] = bm_spectrum_edge(k);
  int same = 1;
  for (int m = 0; m <= 240000; ++m) {
    const int k = m % BM_SPECTRUM_BINS;
    const double e = m < BM_SPECTRUM_BINS       ? nextafter(edge[k], 0.0)
                     : m < 2 * BM_SPECTRUM_BINS ? nextafter(edge[k], INFINITY)
                                                : 1e-19 * pow(10.0, 24.0 * m / 240000.0);
    int want = 0;
    while (want + 1 < BM_SPECTRUM_BINS && edge[want + 1] <= e) ++want;
    same &= bm_spectrum_bin(e) == want;
  }
  CHECK(same);
  CHECK(bm_spectrum_bin(0.0) == 0 && bm_spectrum_bin(1e-30) == 0);
  CHECK(bm_spectrum_bin(1e9) == BM_SPECTRUM_BINS - 1 && bm_spectrum_bin(INFINITY) == BM_SPECTRUM_BINS - 1);
  CHECK(bm_spectrum_bin(NAN) == 0 && bm_spectrum_bin(-1.0) == 0);
  CHECK_REL(bm_spectrum_edge(BM_SPECTRUM_BINS), 1.0, 1e-12);
}

static int key_order(const void *pa, const void *pb) {
  const bm_event_item *a = pa, *b = pb;
  if (a->a != b->a) return a->a < b->a ? -1 : 1;
  if (a->b != b->b) return a->b < b->b ? -1 : 1;
  return a->end - b->end;
}

static void count_order(void) {
  printf("count order\n");
  /* ends (dissipated, any sign) and onsets of bead-bead and bead-wall
   * contacts, some of one bead; big and small values, so that a sum in
   * another order rounds otherwise */
  enum { N = 1200 }; /* above the count that the threads share */
  static bm_event_item it[N];
  bm_rng rng;
  bm_rng_seed(&rng, 7);
  for (int k = 0; k < N; ++k) {
    const int wall = k % 3 == 0;
    /* owners over all the beads (each thread sorts a range of them), several
     * items each */
    it[k] = (bm_event_item){.a = (int32_t)(bm_rng_uniform(&rng) * 300) * 8,
                            .kind = wall ? BM_EVENT_PIN : BM_EVENT_BEAD, .end = k % 2};
    it[k].b = wall ? -1 - k : 6 + k; /* keys are unique */
    const double big = (k % 4 < 2 ? 1.0 : -1.0) * 9007199254740992.0; /* 2^53 */
    it[k].dissipated = k % 5 == 0 ? big : 1.0 + bm_rng_uniform(&rng);
    it[k].mass = 2.0;
    it[k].v = k % 5 == 0 ? 1e8 : 1.0 + bm_rng_uniform(&rng);
    it[k].vn = 0.5 * it[k].v;
  }
  /* the sums in key order, as the test makes them */
  static bm_event_item sorted[N];
  memcpy(sorted, it, sizeof it);
  qsort(sorted, N, sizeof *sorted, key_order);
  double want_diss[BM_N_EVENT_KINDS] = {0}, want_imp[BM_N_EVENT_KINDS] = {0}, back_diss = 0.0;
  static double want_bead[6 + 2 * N]; /* impact energy per bead: both kinds in one sum */
  for (int k = 0; k < N; ++k) {
    const bm_event_item *s = &sorted[k];
    if (s->end) {
      want_diss[s->kind] += s->dissipated;
      continue;
    }
    const double e = 0.5 * s->mass * s->v * s->v, share = s->b >= 0 ? 0.5 : 1.0;
    want_imp[s->kind] += e;
    want_bead[s->a] += share * e;
    if (s->b >= 0) want_bead[s->b] += share * e;
  }
  for (int k = N - 1; k >= 0; --k)
    if (sorted[k].end && sorted[k].kind == BM_EVENT_BEAD) back_diss += sorted[k].dissipated;
  CHECK(back_diss != want_diss[BM_EVENT_BEAD]); /* the order shows in the bits */
  /* pushed in three orders, by one thread and by two, counted on 1 to 3 */
  static int64_t spectra[BM_N_EVENT_KINDS][BM_N_SPECTRA][BM_SPECTRUM_BINS];
  int64_t counted = 0;
  for (int trial = 0; trial < 9; ++trial) {
    const int order = trial / 3, threads = 1 + trial % 3;
    bm_events ev;
    CHECK(bm_events_init(&ev, 2) == 0);
    CHECK(bm_events_alloc_beads(&ev, 6 + 2 * N) == 0);
    bm_events_reset(&ev, 100, 0, 1e-6, 1e-3, 0, 0.0);
    for (int k = 0; k < N; ++k) {
      const int q = order == 0 ? k : order == 1 ? N - 1 - k : (7 * k) % N; /* 7 is prime to N */
      bm_events_push(&ev, order == 0 ? 0 : q % 2, &it[q]);
    }
    CHECK(bm_events_step(&ev, 1, 1e-6, 0.0, 0.0, (double[3]){0, 0, 0}, threads) == 0);
    int same = 1;
    for (int k = 0; k < BM_N_EVENT_KINDS; ++k)
      same &= ev.stats.row.dissipated_j[k] == want_diss[k] && ev.stats.row.impact_j[k] == want_imp[k];
    for (int k = 0; k < 6 + 2 * N; ++k) same &= ev.bead_energy[k] == want_bead[k];
    if (trial == 0) {
      memcpy(spectra, ev.stats.spectra, sizeof spectra);
      for (int k = 0; k < BM_N_EVENT_KINDS; ++k)
        for (int q = 0; q < BM_N_SPECTRA; ++q)
          for (int c = 0; c < BM_SPECTRUM_BINS; ++c) counted += spectra[k][q][c];
    }
    const int same_spectra = memcmp(spectra, ev.stats.spectra, sizeof spectra) == 0;
    printf("  pushed in order %d, counted on %d thread(s): sums %s those in key order, spectra %s\n", order,
           threads, same ? "equal" : "DIFFER FROM", same_spectra ? "the same" : "DIFFERENT");
    CHECK(same);
    CHECK(same_spectra);
    bm_events_free(&ev);
  }
  /* every onset in three spectra, every end in one */
  CHECK(counted == 3 * (N / 2) + N / 2);
}

int main(void) {
  head_on();
  prescribed_set();
  oblique(0);
  oblique(1);
  torque_and_wall_force();
  energy_balance();
  sample_mass_from_fraction();
  batch_means();
  spectrum_bins();
  count_order();
  return check_summary("test_events");
}
