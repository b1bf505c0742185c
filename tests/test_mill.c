/* The mill's walls: distances to each primitive against brute-force sampling
 * of its surface; a bead at rest on the chamber bottom stays there; a pin
 * throws a bead off with (1 + e) times its surface speed; the rotating shaft
 * drags a resting bead by friction (v = mu g t, spin 5 mu g t / 2r); the fill
 * places the requested beads clear of every wall; a bead inside a pin stops
 * the run at once with bead_escaped. */
#include "check.h"
#include "core/rng.h"
#include "scene.h"
#include "sim/sim.h"

/* A point of a wall's surface by two parameters in [0, 1). */
static void surface_point(const bm_wall *w, const double u_pin[3], const bm_frame *f, int patch,
                          double a, double b, const double near[3], double out[3]) {
  const double *ax = w->kind == BM_WALL_SOLID_CYLINDER && w->swept ? u_pin : w->normal;
  double e1[3], e2[3];
  /* any orthonormal pair perpendicular to ax */
  double ref[3] = {fabs(ax[0]) < 0.9 ? 1.0 : 0.0, fabs(ax[0]) < 0.9 ? 0.0 : 1.0, 0.0};
  double ra = bm_dot(ref, ax);
  for (int k = 0; k < 3; ++k) e1[k] = ref[k] - ra * ax[k];
  double l = bm_norm(e1);
  for (int k = 0; k < 3; ++k) e1[k] /= l;
  bm_cross(ax, e1, e2);
  (void)f;
  if (w->kind == BM_WALL_PLANE) { /* a 40 mm square around the point's foot */
    double d[3] = {near[0] - w->point[0], near[1] - w->point[1], near[2] - w->point[2]};
    double t = bm_dot(d, w->normal);
    for (int k = 0; k < 3; ++k)
      out[k] = near[k] - t * w->normal[k] + 0.04 * (a - 0.5) * e1[k] + 0.04 * (b - 0.5) * e2[k];
    return;
  }
  const double th = 2.0 * BM_PI * a;
  const double c = cos(th), s = sin(th);
  double t0 = w->t0, t1 = w->t1;
  if (w->kind == BM_WALL_CYLINDER_INSIDE) { t0 = -0.01; t1 = 0.09; }
  /* the side by angle and height; the end faces as squares (no degenerate
   * centre), clipped to the disc of the face */
  double p = (2.0 * a - 1.0) * w->radius, q = (2.0 * b - 1.0) * w->radius;
  const double pq = sqrt(p * p + q * q);
  if (pq > w->radius) { p *= w->radius / pq; q *= w->radius / pq; }
  for (int k = 0; k < 3; ++k) {
    if (patch == 0)
      out[k] = w->point[k] + (t0 + (t1 - t0) * b) * ax[k] + w->radius * (c * e1[k] + s * e2[k]);
    else
      out[k] = w->point[k] + (patch == 1 ? t0 : t1) * ax[k] + p * e1[k] + q * e2[k];
  }
}

/* Distance from x to the sampled surface: a grid, then four zooms around the
 * best sample. */
static double sampled_distance(const bm_wall *w, const double u_pin[3], const bm_frame *f,
                               const double x[3]) {
  double best = INFINITY;
  const int patches = w->kind == BM_WALL_SOLID_CYLINDER ? 3 : 1;
  for (int patch = 0; patch < patches; ++patch) {
    double ca = 0.5, cb = 0.5, span = 1.0;
    double pbest = INFINITY;
    for (int zoom = 0; zoom < 6; ++zoom) {
      const int n = 60;
      double na = ca, nb = cb;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          double a = ca + span * ((double)i / n - 0.5), b = cb + span * ((double)j / n - 0.5);
          if (b < 0.0 || b > 1.0) continue;
          if (w->kind != BM_WALL_PLANE && patch == 0) a = a - floor(a);
          if (patch > 0 && (a < 0.0 || a > 1.0)) continue;
          double p[3];
          surface_point(w, u_pin, f, patch, a, b, x, p);
          double d = sqrt((p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) +
                          (p[2] - x[2]) * (p[2] - x[2]));
          if (d < pbest) { pbest = d; na = a; nb = b; }
        }
      ca = na;
      cb = nb;
      span *= 4.0 / 60.0;
    }
    if (pbest < best) best = pbest;
  }
  return best;
}

static bm_sim_def mill_def(double rpm) {
  bm_sim_def d = bm_sim_def_default();
  d.mill.enabled = 1;
  d.mill.speed_rpm = rpm;
  d.threads = 1;
  d.impact_speed_m_s = 5.0;
  return d;
}

static void test_distances(void) {
  bm_sim_def d = mill_def(0.0);
  d.mill.n_discs = 1;
  d.mill.discs[0] = (bm_disc_def){.axial_m = 0.04, .diameter_m = 0.07, .thickness_m = 0.004};
  d.mill.pin_rows[1].axial_m = 0.055; /* keep the pins clear of the disc */
  d.mill.pin_rows[0].axial_m = 0.025;
  d.n_beads = 1;
  bm_bead_def bead = {.position_m = {0.006, 0, -0.03}, .diameter_m = 2e-3};
  d.beads = &bead;
  bm_error err;
  bm_sim *s = bm_sim_create(&d, &err);
  CHECK(s != NULL);
  if (!s) { fprintf(stderr, "%s\n", err.message); return; }
  s->agitator_angle = 0.7; /* pins away from their start */
  bm_sim_update_walls(s);
  bm_rng rng;
  bm_rng_seed(&rng, 5);
  double worst = 0.0;
  int checked = 0;
  for (int w = 0; w < s->n_walls; ++w) {
    const bm_wall *wall = &s->walls[w];
    for (int k = 0; k < 12; ++k) {
      /* points in and around the chamber, some inside the solids */
      double x[3] = {0.09 * bm_rng_uniform(&rng) - 0.005, 0.09 * bm_rng_uniform(&rng) - 0.045,
                     0.09 * bm_rng_uniform(&rng) - 0.045};
      if (wall->part == BM_PART_PIN || wall->part == BM_PART_DISC) {
        /* near the part, where its distance is the one that matters */
        double base[3];
        const double *u = wall->swept ? s->wall_axis[w] : wall->normal;
        double t = wall->part == BM_PART_PIN ? 0.03 + 0.01 * bm_rng_uniform(&rng) : wall->t0;
        for (int c = 0; c < 3; ++c) base[c] = wall->point[c] + t * u[c];
        for (int c = 0; c < 3; ++c) x[c] = base[c] + 0.012 * (bm_rng_uniform(&rng) - 0.5);
      }
      double nrm[3];
      double dist = bm_wall_distance_at(wall, s->wall_axis[w], x, nrm);
      double ref = sampled_distance(wall, s->wall_axis[w], &s->frame, x);
      double err_abs = fabs(fabs(dist) - ref);
      if (err_abs > worst) worst = err_abs;
      if (err_abs > 1e-11)
        fprintf(stderr, "  %s: x (%g %g %g) distance %.9g sampled %.9g\n", wall->name, x[0], x[1],
                x[2], dist, ref);
      ++checked;
      /* the normal points from the surface foot to x */
      double foot[3];
      for (int c = 0; c < 3; ++c) foot[c] = x[c] - dist * nrm[c];
      double back = bm_wall_distance_at(wall, s->wall_axis[w], foot, nrm);
      CHECK(fabs(back) < 1e-12);
    }
  }
  printf("  %d points on %d walls: largest |distance - sampled| %.3g m\n", checked, s->n_walls, worst);
  CHECK(worst < 1e-11); /* measured 4.5e-13: the sampling's own resolution */
  bm_sim_free(s);
}

/* A single bead, gravity on or off, in the MiniZeta at rpm. */
static bm_sim *one_bead(double rpm, const double x[3], const double v[3], int gravity, double dt) {
  bm_sim_def d = mill_def(rpm);
  d.dt_s = dt;
  if (!gravity) d.gravity_m_s2[2] = 0.0;
  static bm_bead_def bead;
  bead = (bm_bead_def){.diameter_m = 2e-3};
  for (int k = 0; k < 3; ++k) {
    bead.position_m[k] = x[k];
    bead.velocity_m_s[k] = v[k];
  }
  d.beads = &bead;
  d.n_beads = 1;
  return scene_create(&d);
}

static double static_overlap(void) {
  const double r = 1e-3, E = 21e9, nu = 0.3, g = 9.81;
  const double y_star = E / (2.0 * (1 - nu * nu)), m = 6000.0 * 4.0 / 3.0 * BM_PI * r * r * r;
  return pow(m * g / (4.0 / 3.0 * y_star * sqrt(r)), 2.0 / 3.0);
}

int main(void) {
  printf("distances to the primitives\n");
  test_distances();

  printf("a bead at rest on the chamber bottom (front gap) stays there\n");
  {
    const double x0[3] = {0.006, 0.0, -(0.0425 - 1e-3 + static_overlap())}, v0[3] = {0, 0, 0};
    bm_sim *s = one_bead(0.0, x0, v0, 1, 1e-6);
    bm_sim_step(s, 50000);
    const double *x = bm_sim_positions(s), *v = bm_sim_velocities(s);
    double moved = sqrt(pow(x[0] - x0[0], 2) + pow(x[1] - x0[1], 2) + pow(x[2] - x0[2], 2));
    printf("  after 0.05 s: moved %.3g m, speed %.3g m/s\n", moved, bm_norm(v));
    CHECK(moved < 1e-12); /* measured 0 and 9.6e-13 m/s */
    CHECK(bm_norm(v) < 1e-11);
    CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
    bm_sim_free(s);
  }

  printf("a pin throws a resting bead off with (1 + e) times its surface speed\n");
  {
    /* pin 1 of row 1 (axial 30 mm) points along e1 = +y at angle 0; at 1200 rpm
     * it sweeps towards +z. A bead at radius 32 mm just ahead of its side. */
    const double rho = 0.032, rp = 3e-3, r = 1e-3, gap = 2e-6;
    const double half = asin((rp + r + gap) / rho);
    const double x0[3] = {0.03, rho * cos(half), rho * sin(half)}, v0[3] = {0, 0, 0};
    bm_sim *s = one_bead(1200.0, x0, v0, 0, 2e-8);
    const double omega = 1200.0 * 2.0 * BM_PI / 60.0;
    bm_sim_step(s, 2500); /* 50 us: one contact, then free flight */
    const double *v = bm_sim_velocities(s);
    /* the contact point is at radius sqrt(rho^2 - (rp + r)^2) on the pin's side */
    const double rc = sqrt(rho * rho - (r + rp) * (r + rp));
    const double want = (1.0 + 0.8) * omega * rc;
    printf("  pin surface speed %.4g m/s at the contact\n", omega * rc);
    CHECK_REL(bm_norm(v), want, 5e-4); /* measured 1.2e-4 */
    bm_sim_free(s);
  }

  printf("the rotating shaft drags a bead resting on it by friction\n");
  {
    const double rs = 0.025, r = 1e-3, mu = 0.2, g = 9.81, t = 4e-3;
    const double x0[3] = {0.04, 0.0, rs + r - static_overlap()}, v0[3] = {0, 0, 0}; /* between pin rows */
    bm_sim *s = one_bead(1200.0, x0, v0, 1, 1e-7);
    bm_sim_step(s, (int64_t)(t / 1e-7));
    const double *v = bm_sim_velocities(s), *w = bm_sim_angular_velocities(s);
    /* the surface at the top moves along -y (right-handed about +x): the bead
     * slides, is pushed along -y and spun about -x */
    CHECK_REL(-v[1], mu * g * t, 2e-3);         /* measured 9.3e-4 */
    CHECK_REL(-w[0], 2.5 * mu * g * t / r, 3e-4); /* measured 8.7e-5 */
    bm_sim_free(s);
  }

  printf("the mill fill places the beads asked for, clear of every wall\n");
  {
    bm_sim_def d = mill_def(1200.0);
    d.fill.region = BM_FILL_MILL;
    d.fill.bulk_volume_m3 = 200e-6;
    bm_error err;
    bm_sim *s = bm_sim_create(&d, &err);
    CHECK(s != NULL);
    if (s) {
      const int want = (int)floor(200e-6 * 0.6 / (4.0 / 3.0 * BM_PI * 1e-9) + 0.5);
      printf("  %d beads (want %d for 200 cm3 at 0.6)\n", bm_sim_bead_count(s), want);
      CHECK(bm_sim_bead_count(s) == want);
      int inside = 0;
      for (int i = 0; i < bm_sim_bead_count(s); ++i)
        for (int w = 0; w < s->n_walls; ++w) {
          double nrm[3];
          if (bm_wall_distance_at(&s->walls[w], s->wall_axis[w], &s->beads.x[3 * i], nrm) <
              s->beads.radius[i])
            ++inside;
        }
      CHECK(inside == 0);
      CHECK(bm_sim_lost_beads(s) == 0);
      bm_sim_free(s);
    } else {
      fprintf(stderr, "%s\n", err.message);
    }
    d.fill.bulk_volume_m3 = 0.0;
    d.fill.count = 1234;
    s = bm_sim_create(&d, &err);
    CHECK(s && bm_sim_bead_count(s) == 1234);
    bm_sim_free(s);
    d.fill.count = 200000; /* more than fit */
    s = bm_sim_create(&d, &err);
    CHECK(s == NULL && err.code == BM_ERR_SETUP && strstr(err.message, "beads.") != NULL);
    printf("  too many: %s\n", err.message);
  }

  printf("a mixture of sizes fills by volume share, mixed, clear of walls and of each other\n");
  {
    bm_sim_def d = mill_def(1200.0);
    d.fill.region = BM_FILL_MILL;
    d.fill.bulk_volume_m3 = 100e-6;
    d.fill.n_sizes = 2;
    d.fill.sizes[0] = (bm_size_def){.diameter_m = 2e-3, .fraction = 1.0};
    d.fill.sizes[1] = (bm_size_def){.diameter_m = 3e-3, .fraction = 3.0};
    bm_error err;
    bm_sim *s = bm_sim_create(&d, &err);
    CHECK(s != NULL);
    if (s) {
      const double v2 = BM_PI / 6 * 8e-9, v3 = BM_PI / 6 * 27e-9;
      const int want2 = (int)floor(100e-6 * 0.6 * 0.25 / v2 + 0.5);
      const int want3 = (int)floor(100e-6 * 0.6 * 0.75 / v3 + 0.5);
      int n2 = 0, n3 = 0;
      double z2 = 0.0, z3 = 0.0;
      for (int i = 0; i < bm_sim_bead_count(s); ++i) {
        if (s->beads.radius[i] < 1.25e-3) { ++n2; z2 += s->beads.x[3 * i + 2]; }
        else { ++n3; z3 += s->beads.x[3 * i + 2]; }
      }
      printf("  %d of 2 mm (want %d), %d of 3 mm (want %d); mean heights %.4f and %.4f m\n", n2,
             want2, n3, want3, z2 / n2, z3 / n3);
      CHECK(n2 == want2 && n3 == want3);
      CHECK(fabs(z2 / n2 - z3 / n3) < 1.5e-3); /* mixed, not layered */
      int32_t *pairs = NULL;
      int64_t overlapping = bm_neighbor_brute_force(&s->beads, 0.0, &pairs);
      free(pairs);
      CHECK(overlapping == 0);
      CHECK(bm_sim_lost_beads(s) == 0);
      bm_sim_free(s);
    } else {
      fprintf(stderr, "%s\n", err.message);
    }
  }

  printf("a bead inside a pin stops the run at once\n");
  {
    const double x0[3] = {0.006, 0.0, -0.03}, v0[3] = {0, 0, 0};
    bm_sim *s = one_bead(1200.0, x0, v0, 1, 1e-6);
    /* put it into pin 1 (row at 30 mm, along +y at angle 0) */
    s->beads.x[0] = 0.03;
    s->beads.x[1] = 0.034;
    s->beads.x[2] = 0.0;
    memcpy(s->beads.x_build, s->beads.x, sizeof(double) * 3);
    bm_sim_rebuild(s);
    bm_status st = bm_sim_step(s, 10);
    printf("  %s: %s\n", bm_status_name(st), bm_sim_status_detail(s));
    CHECK(st == BM_STATUS_BEAD_ESCAPED);
    CHECK(bm_sim_steps(s) == 1);
    CHECK(strstr(bm_sim_status_detail(s), "pin1") != NULL);
    bm_sim_free(s);
  }
  return check_summary("test_mill");
}
