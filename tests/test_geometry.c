/* Mill geometry: frame, check, free volume (against closed-form pieces and
 * against a stratified Monte Carlo count of bm_mill_point_free), the
 * triangle surface (closed, on the analytic surfaces, oriented into the bead
 * space, enclosing the right volume, turning with the agitator) and its STL
 * and VTP files read back. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "beadmill/beadmill.h"
#include "beadmill/geometry.h"
#include "check.h"
#include "core/wholefile.h"
#include "mill/geometry.h"

#define PI 3.14159265358979323846

static double now_s(void) { return (double)clock() / CLOCKS_PER_SEC; }

static bm_mill_def default_mill(void) {
  bm_sim_def d = bm_sim_def_default();
  return d.mill;
}

/* Shaft not reaching the back lid (so it has a back face), one row of four
 * pins and two discs. */
static bm_mill_def disc_mill(void) {
  bm_mill_def m = default_mill();
  m.shaft_end_m = 75e-3;
  m.n_pin_rows = 1;
  m.pin_rows[0] = (bm_pin_row_def){.axial_m = 50e-3, .count = 4, .angle_deg = 45.0};
  m.n_discs = 2;
  m.discs[0] = (bm_disc_def){.axial_m = 25e-3, .diameter_m = 70e-3, .thickness_m = 6e-3};
  m.discs[1] = (bm_disc_def){.axial_m = 65e-3, .diameter_m = 60e-3, .thickness_m = 8e-3};
  return m;
}

/* The default layout on a tilted axis away from the origin. */
static bm_mill_def oblique_mill(void) {
  bm_mill_def m = default_mill();
  m.origin_m[0] = 0.01;
  m.origin_m[1] = -0.02;
  m.origin_m[2] = 0.03;
  m.axis[0] = 1.0;
  m.axis[1] = 2.0;
  m.axis[2] = -0.5;
  return m;
}

static void sub3(const double a[3], const double b[3], double o[3]) {
  for (int k = 0; k < 3; ++k) o[k] = a[k] - b[k];
}
static double dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static void cross3(const double a[3], const double b[3], double o[3]) {
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Test's own local coordinates: z along the axis, (p, q) along (e1, e2). */
static void local(const bm_mill_def *m, const double x[3], double *z, double *p, double *q) {
  double ax[3], e1[3], e2[3], d[3];
  bm_mill_frame(m, ax, e1, e2);
  sub3(x, m->origin_m, d);
  *z = dot3(d, ax);
  *p = dot3(d, e1);
  *q = dot3(d, e2);
}

/* The pin angle as the brief states it, computed here independently. */
static double pin_phi(const bm_mill_def *m, int k, double angle, double *axial) {
  *axial = NAN;
  for (int i = 0; i < m->n_pin_rows; ++i) {
    if (k < m->pin_rows[i].count) {
      *axial = m->pin_rows[i].axial_m;
      return (m->pin_rows[i].angle_deg + 360.0 * k / m->pin_rows[i].count) * PI / 180.0 + angle;
    }
    k -= m->pin_rows[i].count;
  }
  return NAN;
}

/* --------------------------------------------------------------- frame */

static void test_frame(void) {
  printf("frame\n");
  double ax[3], e1[3], e2[3];
  bm_mill_def m = default_mill();
  bm_mill_frame(&m, ax, e1, e2);
  CHECK(ax[0] == 1.0 && ax[1] == 0.0 && ax[2] == 0.0);
  CHECK(e1[0] == 0.0 && e1[1] == 1.0 && e1[2] == 0.0);
  CHECK(e2[0] == 0.0 && e2[1] == 0.0 && e2[2] == 1.0);
  /* axis along -y: e1 = +z, e2 = (-y) x z = -x */
  m.axis[0] = 0.0;
  m.axis[1] = -3.0;
  bm_mill_frame(&m, ax, e1, e2);
  printf("  axis -y: e1 = (%g %g %g), e2 = (%g %g %g)\n", e1[0], e1[1], e1[2], e2[0], e2[1],
         e2[2]);
  CHECK(fabs(e1[2] - 1.0) < 1e-15 && fabs(e1[0]) < 1e-15 && fabs(e1[1]) < 1e-15);
  CHECK(fabs(e2[0] + 1.0) < 1e-15 && fabs(e2[1]) < 1e-15 && fabs(e2[2]) < 1e-15);
  /* oblique: orthonormal, right-handed, e1 in the plane of y and the axis */
  m = oblique_mill();
  bm_mill_frame(&m, ax, e1, e2);
  double c[3], y[3] = {0, 1, 0}, yp[3];
  cross3(ax, e1, c);
  double ya = dot3(y, ax);
  for (int k = 0; k < 3; ++k) yp[k] = y[k] - ya * ax[k];
  double ypn = sqrt(dot3(yp, yp));
  printf("  oblique: |a| %.17g |e1| %.17g a.e1 %.2e e1.y_perp/|y_perp| %.17g\n",
         sqrt(dot3(ax, ax)), sqrt(dot3(e1, e1)), dot3(ax, e1), dot3(e1, yp) / ypn);
  CHECK(fabs(dot3(ax, ax) - 1.0) < 1e-15 && fabs(dot3(e1, e1) - 1.0) < 1e-15);
  CHECK(fabs(dot3(ax, e1)) < 1e-15);
  CHECK(fabs(dot3(e1, yp) / ypn - 1.0) < 1e-15);
  CHECK(fabs(c[0] - e2[0]) + fabs(c[1] - e2[1]) + fabs(c[2] - e2[2]) < 1e-15);
  CHECK(fabs(ax[0] * 2.0 - ax[1]) < 1e-15); /* along (1, 2, -0.5) */
}

/* --------------------------------------------------------------- check */

/* want: the start of the message, NULL for any (each starts with the case key) */
static void expect_bad_msg(bm_mill_def m, const char *what, const char *want) {
  bm_error err = {0};
  int rc = bm_mill_check(&m, &err);
  printf("  %-34s rc %d: %s\n", what, rc, err.message);
  CHECK(rc == BM_ERR_SETUP && err.code == BM_ERR_SETUP);
  CHECK(strncmp(err.message, "agitator.", 9) == 0 || strncmp(err.message, "chamber", 7) == 0);
  if (want) CHECK(strncmp(err.message, want, strlen(want)) == 0);
  CHECK(isnan(bm_mill_free_volume(&m)));
}

static void expect_bad(bm_mill_def m, const char *what) { expect_bad_msg(m, what, NULL); }

static void test_check(void) {
  printf("bm_mill_check\n");
  bm_mill_def m = default_mill();
  bm_error err = {0};
  CHECK(bm_mill_check(&m, &err) == 0);
  m = disc_mill();
  CHECK(bm_mill_check(&m, &err) == 0);
  CHECK(bm_mill_pin_count(&m) == 4);
  m = default_mill();
  CHECK(bm_mill_pin_count(&m) == 9);
  m.pin_reach_m = 42.4e-3;
  expect_bad(m, "pin tips reach the wall");
  m = default_mill();
  m.pin_rows[0].count = 30; /* 3 mm pins need sin(pi/n) >= 3/25 */
  expect_bad(m, "30 pins in a row touch");
  m = default_mill();
  m.pin_rows[0].count = 26; /* sin(pi/26) = 0.1205 > 0.12: just fits */
  CHECK(bm_mill_check(&m, NULL) == 0);
  m = default_mill();
  m.pin_rows[1].axial_m = 34e-3; /* 4 mm from row 0, pins at 60 vs 0/120: fine */
  CHECK(bm_mill_check(&m, NULL) == 0);
  m.pin_rows[1].angle_deg = 5.0; /* 5 deg from pin 0 of row 0 */
  expect_bad(m, "rows 4 mm apart, pins 5 deg apart");
  m = default_mill();
  m.pin_rows[0].axial_m = 15e-3;
  expect_bad(m, "pin beyond the shaft's front face");
  m = default_mill();
  m.shaft_end_m = 81e-3;
  expect_bad_msg(m, "shaft beyond the back lid", /* the keys, with their values in mm */
                 "agitator.shaft_end_mm: 81 mm must be at most chamber.length_mm (80 mm)");
  m = default_mill();
  m.shaft_diameter_m = 90e-3;
  expect_bad_msg(m, "shaft as wide as the chamber",
                 "agitator.shaft_diameter_mm: 90 mm must be below chamber.diameter_mm (85 mm)");
  m = default_mill();
  m.n_discs = 1;
  m.discs[0] = (bm_disc_def){.axial_m = 32e-3, .diameter_m = 70e-3, .thickness_m = 4e-3};
  expect_bad(m, "disc through a pin row");
  m = disc_mill();
  m.discs[1].axial_m = 28e-3;
  expect_bad(m, "discs overlapping");
  m = default_mill();
  m.axis[0] = 0.0;
  expect_bad(m, "zero axis");
  m = default_mill();
  m.pin_diameter_m = 0.0;
  expect_bad(m, "pins of zero diameter");
}

/* ----------------------------------------------------------- volumes */

/* Complete elliptic integrals K(k), E(k) by the arithmetic-geometric mean. */
static void elliptic_ke(double k, double *K, double *E) {
  double a = 1.0, b = sqrt(1.0 - k * k), c = k, sum = 0.5 * c * c, w = 0.5;
  for (int it = 0; it < 40 && fabs(c) > 1e-300; ++it) {
    c = 0.5 * (a - b);
    double an = 0.5 * (a + b);
    b = sqrt(a * b);
    a = an;
    w *= 2.0;
    sum += w * c * c;
  }
  *K = PI / (2.0 * a);
  *E = *K * (1.0 - sum);
}

/* The pin core in closed form: 2 int sqrt(a^2-w^2) sqrt(R^2-w^2) dw =
 * 4 a^2 R ((1+k^2) E - (1-k^2) K) / (3 k^2), k = a / R. */
static double core_closed_form(double a, double R) {
  double k = a / R, K, E;
  elliptic_ke(k, &K, &E);
  return 4.0 * a * a * R * ((1.0 + k * k) * E - (1.0 - k * k) * K) / (3.0 * k * k);
}

/* Free volume from closed-form pieces (no numerical integral). */
static double free_volume_closed_form(const bm_mill_def *m, double *pins_out) {
  double Rc = 0.5 * m->chamber_diameter_m, R = 0.5 * m->shaft_diameter_m;
  double a = 0.5 * m->pin_diameter_m;
  double v = PI * Rc * Rc * m->chamber_length_m - PI * R * R * (m->shaft_end_m - m->shaft_start_m);
  double pins = bm_mill_pin_count(m) * (PI * a * a * m->pin_reach_m - core_closed_form(a, R));
  for (int k = 0; k < m->n_discs; ++k) {
    double Rd = 0.5 * m->discs[k].diameter_m;
    v -= PI * (Rd * Rd - R * R) * m->discs[k].thickness_m;
  }
  if (pins_out) *pins_out = pins;
  return v - pins;
}

static void test_core_volume(void) {
  printf("pin core volume: trapezoid vs elliptic closed form\n");
  const double cases[][2] = {{3e-3, 25e-3}, {10e-3, 25e-3}, {20e-3, 25e-3}, {24.9e-3, 25e-3}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i)
    CHECK_REL(bm_mill_pin_core_volume(cases[i][0], cases[i][1]),
              core_closed_form(cases[i][0], cases[i][1]), 1e-12);
  /* small pin: nearly pi a^2 R (the crude LIGGGHTS-deck estimate) */
  CHECK_REL(bm_mill_pin_core_volume(1e-6, 25e-3), PI * 1e-12 * 25e-3, 1e-9);
}

static void test_free_volume_analytic(void) {
  printf("free volume: closed-form pieces\n");
  bm_mill_def m = default_mill();
  double pins, want = free_volume_closed_form(&m, &pins);
  double got = bm_mill_free_volume(&m);
  double Rc = 42.5e-3, R = 25e-3;
  printf("  default: chamber %.4f - shaft %.4f - pins %.4f = %.4f cm3 (seed 350)\n",
         1e6 * PI * Rc * Rc * 80e-3, 1e6 * PI * R * R * 67e-3, 1e6 * pins, 1e6 * got);
  /* the library's pieces as docs/model.md writes them, the pin core here in
   * closed form (elliptic integrals, not the library's quadrature): equal to
   * rounding (measured 0). The chamber's and the shaft's volumes printed above
   * are this test's own arithmetic, so they are not checks; what checks the
   * whole free volume independently is the Monte Carlo of bm_mill_point_free
   * below. */
  CHECK_REL(got, want, 1e-14);
  CHECK(fabs(1e6 * got - 319.35) <= 0.01); /* the figure the docs quote (measured 0.0092) */
  printf("  |V - 319.35 cm3| = %.4f cm3 (tol 0.02)\n", fabs(1e6 * got - 319.35));
  /* the exact pins displace more than pi a^2 (reach - R), the deck's 3.05 */
  CHECK(pins > 9 * PI * 9e-6 * 12e-3);
  /* the documented start of a pin's surface, 0.8 sqrt(R^2 - a^2) */
  CHECK_REL(bm_mill_pin_base(&m), 0.8 * sqrt(25e-3 * 25e-3 - 3e-3 * 3e-3), 1e-15);
  m = disc_mill();
  CHECK_REL(bm_mill_free_volume(&m), free_volume_closed_form(&m, NULL), 1e-14);
  m = oblique_mill();
  CHECK_REL(bm_mill_free_volume(&m), want, 1e-12);
}

/* splitmix64: a small deterministic generator for the samples */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double uniform(void) {
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* Stratified Monte Carlo over the chamber cylinder: strata equal in volume
 * (uniform in r^2, angle and z), two points each. The estimate's variance is
 * estimated without bias from the pairs: sum v_h^2 (f1 - f2)^2 / 4. */
static void monte_carlo_volume(const bm_mill_def *m, double angle, int ns, int nt, int nz,
                               double *vol, double *sigma) {
  double ax[3], e1[3], e2[3];
  bm_mill_frame(m, ax, e1, e2);
  const double Rc = 0.5 * m->chamber_diameter_m, L = m->chamber_length_m;
  const double vh = PI * Rc * Rc * L / ((double)ns * nt * nz);
  double count = 0.0, var = 0.0;
  for (int is = 0; is < ns; ++is)
    for (int it = 0; it < nt; ++it)
      for (int iz = 0; iz < nz; ++iz) {
        int f[2];
        for (int s = 0; s < 2; ++s) {
          double r = Rc * sqrt((is + uniform()) / ns);
          double t = 2.0 * PI * (it + uniform()) / nt;
          double z = L * (iz + uniform()) / nz;
          double x[3];
          for (int k = 0; k < 3; ++k)
            x[k] = m->origin_m[k] + z * ax[k] + r * (cos(t) * e1[k] + sin(t) * e2[k]);
          f[s] = bm_mill_point_free(m, angle, x);
        }
        count += f[0] + f[1];
        var += (f[0] - f[1]) * (f[0] - f[1]);
      }
  *vol = vh * count / 2.0;
  *sigma = vh * sqrt(var / 4.0);
}

static void test_free_volume_monte_carlo(void) {
  printf("free volume: stratified Monte Carlo of bm_mill_point_free\n");
  const struct {
    const char *name;
    bm_mill_def m;
    double angle;
  } cases[] = {{"default", default_mill(), 0.3}, {"discs", disc_mill(), 1.0},
               {"oblique", oblique_mill(), -2.0}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    double t0 = now_s(), v, sigma;
    monte_carlo_volume(&cases[c].m, cases[c].angle, 100, 180, 60, &v, &sigma);
    double want = bm_mill_free_volume(&cases[c].m);
    printf("  %-8s MC %.4f +- %.4f cm3 (1 sigma), bm_mill_free_volume %.4f cm3, "
           "%.1f sigma, %.2f s\n", cases[c].name, 1e6 * v, 1e6 * sigma, 1e6 * want,
           fabs(v - want) / sigma, now_s() - t0);
    CHECK(fabs(v - want) <= 4.0 * sigma);
    /* the test must be able to see a pin: one pin displaces ~0.34 cm3 */
    CHECK(sigma < 0.05e-6);
  }
}

/* ---------------------------------------------------------- point tests */

static void at(const bm_mill_def *m, double z, double r, double t, double x[3]) {
  double ax[3], e1[3], e2[3];
  bm_mill_frame(m, ax, e1, e2);
  for (int k = 0; k < 3; ++k)
    x[k] = m->origin_m[k] + z * ax[k] + r * (cos(t) * e1[k] + sin(t) * e2[k]);
}

static void test_point_free(void) {
  printf("bm_mill_point_free: spot checks and agreement with the parts\n");
  bm_mill_def m = default_mill();
  double x[3];
  at(&m, 6.5e-3, 0.0, 0.0, x); /* front gap, on the axis */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 1);
  at(&m, 40e-3, 20e-3, 1.0, x); /* in the shaft */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 0);
  at(&m, 40e-3, 43e-3, 1.0, x); /* beyond the wall */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 0);
  at(&m, -1e-3, 30e-3, 1.0, x); /* before the front lid */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 0);
  at(&m, 30e-3, 31e-3, 0.0, x); /* inside pin 0 at angle 0 */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 0);
  CHECK(bm_mill_point_free(&m, 1.0, x) == 1); /* the pin has moved on */
  at(&m, 30e-3, 31e-3, 1.0, x);
  CHECK(bm_mill_point_free(&m, 1.0, x) == 0); /* ... to here */
  at(&m, 30e-3, 36.9e-3, 2.0 * PI / 3.0, x); /* pin 1, just below its tip */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 0);
  at(&m, 30e-3, 37.1e-3, 2.0 * PI / 3.0, x); /* just beyond its tip */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 1);
  at(&m, 30e-3 + 3.1e-3, 31e-3, 0.0, x); /* beside pin 0 */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 1);
  at(&m, 50e-3, 30e-3, PI / 3.0, x); /* row 1 turned by 60 deg */
  CHECK(bm_mill_point_free(&m, 0.0, x) == 0);

  /* free == in no part, on random points of a box around the chamber */
  const bm_mill_def mills[] = {default_mill(), disc_mill(), oblique_mill()};
  for (int c = 0; c < 3; ++c) {
    const bm_mill_def *mm = &mills[c];
    int n_parts = BM_SURFACE_PART_PIN0 + bm_mill_pin_count(mm) + mm->n_discs, bad = 0, n_free = 0;
    for (int i = 0; i < 200000; ++i) {
      double z = -5e-3 + 90e-3 * uniform(), r = 45e-3 * sqrt(uniform()), t = 2 * PI * uniform();
      at(mm, z, r, t, x);
      int any = 0;
      for (int p = 0; p < n_parts && !any; ++p) any = bm_mill_point_in_part(mm, 0.7, p, x);
      int fr = bm_mill_point_free(mm, 0.7, x);
      n_free += fr;
      bad += fr == any;
    }
    printf("  mill %d: %d of 200000 points free, %d disagree with the parts\n", c, n_free, bad);
    CHECK(bad == 0);
  }
}

/* ------------------------------------------------------------- surface */

static int group_of(int part) { return part <= BM_SURFACE_PART_BACK_LID ? 0 : part; }

static int cmp_i64(const void *a, const void *b) {
  int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
  return (x > y) - (x < y);
}

/* Every edge of each group used exactly twice, once in each direction (the
 * shaft closed at both ends, on a lid too). Returns the number of open
 * edges seen. */
static int check_closed(const bm_mill_def *m, const bm_surface *s) {
  /* vertices belong to one group only */
  int *vgroup = malloc(sizeof(int) * (size_t)s->n_vertices);
  for (int i = 0; i < s->n_vertices; ++i) vgroup[i] = -1;
  int shared = 0;
  for (int t = 0; t < s->n_triangles; ++t)
    for (int k = 0; k < 3; ++k) {
      int v = s->triangles[3 * t + k], g = group_of(s->part[t]);
      if (vgroup[v] >= 0 && vgroup[v] != g) ++shared;
      vgroup[v] = g;
    }
  CHECK(shared == 0);
  free(vgroup);
  /* key: min vertex * 2^32 + max vertex, doubled, + 1 for the reversed way */
  size_t ne = 3 * (size_t)s->n_triangles;
  int64_t *e = malloc(sizeof(int64_t) * ne);
  for (int t = 0; t < s->n_triangles; ++t)
    for (int k = 0; k < 3; ++k) {
      int64_t a = s->triangles[3 * t + k], b = s->triangles[3 * t + (k + 1) % 3];
      e[3 * t + k] = a < b ? ((a << 32 | b) << 1) : ((b << 32 | a) << 1 | 1);
    }
  qsort(e, ne, sizeof *e, cmp_i64);
  int bad = 0, open = 0, open_off_lid = 0;
  double lid_z = m->shaft_end_m >= m->chamber_length_m ? m->chamber_length_m : NAN;
  for (size_t i = 0; i < ne;) {
    size_t j = i;
    while (j < ne && (e[j] >> 1) == (e[i] >> 1)) ++j;
    int twice_both_ways = j - i == 2 && (e[i] & 1) != (e[i + 1] & 1);
    if (twice_both_ways) {
      /* a closed, consistently oriented edge */
    } else if (j - i == 1) {
      int a = (int)(e[i] >> 33), b = (int)((e[i] >> 1) & 0xffffffff);
      double za, zb, p, q;
      local(m, &s->vertices[3 * a], &za, &p, &q);
      local(m, &s->vertices[3 * b], &zb, &p, &q);
      ++open;
      if (!(fabs(za - lid_z) < 1e-12 && fabs(zb - lid_z) < 1e-12)) ++open_off_lid;
    } else {
      ++bad;
    }
    i = j;
  }
  free(e);
  printf("  edges: %d bad, %d open (shaft rim on the back lid), %d open elsewhere\n", bad, open,
         open_off_lid);
  CHECK(bad == 0);
  CHECK(open_off_lid == 0);
  return open;
}

/* Each vertex of a triangle of part P lies on P's analytic surfaces. */
static void check_on_surfaces(const bm_mill_def *m, double angle, const bm_surface *s) {
  const double tol = 1e-12;
  const double Rc = 0.5 * m->chamber_diameter_m, L = m->chamber_length_m;
  const double R = 0.5 * m->shaft_diameter_m, a = 0.5 * m->pin_diameter_m;
  const double tb = bm_mill_pin_base(m);
  const int n_pins = bm_mill_pin_count(m);
  int off = 0;
  double worst = 0.0;
  for (int t = 0; t < s->n_triangles; ++t)
    for (int k = 0; k < 3; ++k) {
      double z, p, q, dev;
      local(m, &s->vertices[3 * s->triangles[3 * t + k]], &z, &p, &q);
      double r = sqrt(p * p + q * q);
      int part = s->part[t];
      /* distance to the nearest of the part's rings/centres */
      double dz0, dz1, dr;
      if (part <= BM_SURFACE_PART_BACK_LID) {
        dz0 = fabs(z), dz1 = fabs(z - L);
        dr = part == BM_SURFACE_PART_WALL ? fabs(r - Rc) : fmin(fabs(r - Rc), r);
        dev = fmax(part == BM_SURFACE_PART_FRONT_LID ? dz0 : part == BM_SURFACE_PART_BACK_LID ? dz1
                                                                            : fmin(dz0, dz1),
                   dr);
      } else if (part == BM_SURFACE_PART_SHAFT) {
        dev = fmax(fmin(fabs(z - m->shaft_start_m), fabs(z - m->shaft_end_m)),
                   fmin(fabs(r - R), r));
      } else if (part < BM_SURFACE_PART_PIN0 + n_pins) {
        double axial, phi = pin_phi(m, part - BM_SURFACE_PART_PIN0, angle, &axial);
        double tt = p * cos(phi) + q * sin(phi), w = q * cos(phi) - p * sin(phi);
        double rho = sqrt(w * w + (z - axial) * (z - axial));
        dev = fmax(fmin(fabs(tt - tb), fabs(tt - m->pin_reach_m)), fmin(fabs(rho - a), rho));
      } else {
        const bm_disc_def *d = &m->discs[part - BM_SURFACE_PART_PIN0 - n_pins];
        dev = fmax(fmin(fabs(z - d->axial_m + 0.5 * d->thickness_m),
                        fabs(z - d->axial_m - 0.5 * d->thickness_m)),
                   fmin(fabs(r - 0.5 * d->diameter_m), r));
      }
      if (dev > worst) worst = dev;
      if (dev > tol) ++off;
    }
  printf("  vertices: largest distance from the analytic surface %.2e m (tol 1e-12), %d off\n",
         worst, off);
  CHECK(off == 0);
}

static void centroid_normal(const bm_surface *s, int t, double c[3], double n[3], double *area) {
  const double *v0 = &s->vertices[3 * s->triangles[3 * t]];
  const double *v1 = &s->vertices[3 * s->triangles[3 * t + 1]];
  const double *v2 = &s->vertices[3 * s->triangles[3 * t + 2]];
  double a[3], b[3];
  sub3(v1, v0, a);
  sub3(v2, v0, b);
  cross3(a, b, n);
  double len = sqrt(dot3(n, n));
  for (int k = 0; k < 3; ++k) {
    n[k] /= len;
    c[k] = (v0[k] + v1[k] + v2[k]) / 3.0;
  }
  *area = 0.5 * len;
}

/* Normals point into the bead space: a step eps against the normal lands in
 * the triangle's own solid (and not in the bead space), a step along it
 * leaves that solid and lands in the bead space or in another solid.
 * eps must beat the facets' sag Rc (1 - cos(pi/n)) and stay below the
 * thinnest half-size (the pin radius). */
static double part_radius(const bm_mill_def *m, int part) {
  int n_pins = bm_mill_pin_count(m);
  if (part <= BM_SURFACE_PART_BACK_LID) return 0.5 * m->chamber_diameter_m;
  if (part == BM_SURFACE_PART_SHAFT) return 0.5 * m->shaft_diameter_m;
  if (part < BM_SURFACE_PART_PIN0 + n_pins) return 0.5 * m->pin_diameter_m;
  return 0.5 * m->discs[part - BM_SURFACE_PART_PIN0 - n_pins].diameter_m;
}

static void check_normals(const bm_mill_def *m, double angle, int segments, const bm_surface *s) {
  const int n_parts = BM_SURFACE_PART_PIN0 + bm_mill_pin_count(m) + m->n_discs;
  int in_own = 0, out_own = 0, behind_not_free = 0, front_ok = 0, front_free = 0;
  for (int t = 0; t < s->n_triangles; ++t) {
    double c[3], n[3], area, xm[3], xp[3];
    double eps = 2.0 * part_radius(m, s->part[t]) * (1.0 - cos(PI / segments)) + 1e-9;
    centroid_normal(s, t, c, n, &area);
    for (int k = 0; k < 3; ++k) {
      xm[k] = c[k] - eps * n[k];
      xp[k] = c[k] + eps * n[k];
    }
    in_own += bm_mill_point_in_part(m, angle, s->part[t], xm);
    out_own += !bm_mill_point_in_part(m, angle, s->part[t], xp);
    behind_not_free += !bm_mill_point_free(m, angle, xm);
    int fr = bm_mill_point_free(m, angle, xp), other = 0;
    for (int p = 0; p < n_parts && !fr && !other; ++p)
      other = p != s->part[t] && bm_mill_point_in_part(m, angle, p, xp);
    front_free += fr;
    front_ok += fr || other;
  }
  printf("  normals (eps 2 r (1 - cos(pi/n)) + 1 nm): of %d triangles, behind in own solid %d, in front out of it "
         "%d, behind not free %d, in front free %d or in another solid %d\n",
         s->n_triangles, in_own, out_own, behind_not_free, front_free,
         front_ok - front_free);
  CHECK(in_own == s->n_triangles);
  CHECK(out_own == s->n_triangles);
  CHECK(behind_not_free == s->n_triangles);
  CHECK(front_ok == s->n_triangles);
  CHECK(front_free > s->n_triangles / 2);
}

/* Enclosed volume by the divergence theorem, sum (v0 - c).((v1 - c) x (v2 - c)) / 6
 * over the triangles with part in [lo, hi]. */
static double enclosed_volume(const bm_surface *s, int lo, int hi, const double c[3]) {
  double v = 0.0;
  for (int t = 0; t < s->n_triangles; ++t) {
    if (s->part[t] < lo || s->part[t] > hi) continue;
    double a[3], b[3], d[3], x[3];
    sub3(&s->vertices[3 * s->triangles[3 * t]], c, a);
    sub3(&s->vertices[3 * s->triangles[3 * t + 1]], c, b);
    sub3(&s->vertices[3 * s->triangles[3 * t + 2]], c, d);
    cross3(b, d, x);
    v += dot3(a, x) / 6.0;
  }
  return v;
}

static void check_volumes(const bm_mill_def *m, int segments, const bm_surface *s) {
  const double Rc = 0.5 * m->chamber_diameter_m, L = m->chamber_length_m;
  const double R = 0.5 * m->shaft_diameter_m, a = 0.5 * m->pin_diameter_m;
  const double tb = bm_mill_pin_base(m);
  const int n_pins = bm_mill_pin_count(m);
  /* an n-gon inscribed in a circle has area pi r^2 sin(x)/x, x = 2 pi / n:
   * every prism here is short of its cylinder by the same factor, whose
   * deficit 1 - sin(x)/x is at most x^2/6 */
  const double x = 2.0 * PI / segments, factor = sin(x) / x, bound = x * x / 6.0;
  double ax[3], e1[3], e2[3];
  bm_mill_frame(m, ax, e1, e2);
  double ref[3]; /* the centre of the back lid: any point will do for a closed surface */
  for (int k = 0; k < 3; ++k) ref[k] = m->origin_m[k] + L * ax[k];

  double v_ch = -enclosed_volume(s, 0, BM_SURFACE_PART_BACK_LID, ref); /* normals point inwards */
  double an_ch = PI * Rc * Rc * L;
  printf("  chamber: enclosed %.6f cm3, cylinder %.6f, rel. deficit %.6e (bound %.6e)\n",
         1e6 * v_ch, 1e6 * an_ch, 1.0 - v_ch / an_ch, bound);
  CHECK(an_ch - v_ch >= 0.0 && an_ch - v_ch <= bound * an_ch);
  CHECK_REL(v_ch, an_ch * factor, 1e-12);

  /* agitator: shaft, pins and discs as separate closed solids */
  double an_sep = PI * R * R * (m->shaft_end_m - m->shaft_start_m) +
                  n_pins * PI * a * a * (m->pin_reach_m - tb);
  double overlap = n_pins * (bm_mill_pin_core_volume(a, R) - PI * a * a * tb);
  for (int k = 0; k < m->n_discs; ++k) {
    double Rd = 0.5 * m->discs[k].diameter_m;
    an_sep += PI * Rd * Rd * m->discs[k].thickness_m;
    overlap += PI * R * R * m->discs[k].thickness_m;
  }
  double v_ag = enclosed_volume(s, BM_SURFACE_PART_SHAFT, INT32_MAX, ref);
  printf("  agitator: enclosed %.6f cm3, analytic %.6f, rel. deficit %.6e (bound %.6e)\n",
         1e6 * v_ag, 1e6 * an_sep, 1.0 - v_ag / an_sep, bound);
  CHECK(an_sep - v_ag >= 0.0 && an_sep - v_ag <= bound * an_sep);
  CHECK_REL(v_ag, an_sep * factor, 1e-12);
  /* the same solids less their overlap with the shaft are what the free
   * volume takes out of the chamber */
  CHECK_REL(an_sep - overlap, an_ch - bm_mill_free_volume(m), 1e-12);
  /* per pin and disc: each a closed prism of its own */
  for (int p = BM_SURFACE_PART_PIN0; p < BM_SURFACE_PART_PIN0 + n_pins + m->n_discs; ++p) {
    double want = p < BM_SURFACE_PART_PIN0 + n_pins
                      ? PI * a * a * (m->pin_reach_m - tb)
                      : PI * 0.25 * m->discs[p - BM_SURFACE_PART_PIN0 - n_pins].diameter_m *
                            m->discs[p - BM_SURFACE_PART_PIN0 - n_pins].diameter_m *
                            m->discs[p - BM_SURFACE_PART_PIN0 - n_pins].thickness_m;
    double got = enclosed_volume(s, p, p, m->origin_m);
    if (fabs(got / (want * factor) - 1.0) > 1e-11) {
      printf("  part %d: enclosed %.9g want %.9g\n", p, got, want * factor);
      CHECK(0);
    }
  }
}

/* Mean of the vertices of pin k's tip (those at distance >= reach from the
 * axis; the base ring is inside the shaft). */
static void pin_tip_centroid(const bm_mill_def *m, const bm_surface *s, int k, double c[3]) {
  char *seen = calloc((size_t)s->n_vertices, 1);
  int n = 0;
  c[0] = c[1] = c[2] = 0.0;
  for (int t = 0; t < s->n_triangles; ++t) {
    if (s->part[t] != BM_SURFACE_PART_PIN0 + k) continue;
    for (int j = 0; j < 3; ++j) {
      int v = s->triangles[3 * t + j];
      double z, p, q;
      local(m, &s->vertices[3 * v], &z, &p, &q);
      if (seen[v] || sqrt(p * p + q * q) < m->pin_reach_m - 1e-9) continue;
      seen[v] = 1;
      ++n;
      for (int d = 0; d < 3; ++d) c[d] += s->vertices[3 * v + d];
    }
  }
  for (int d = 0; d < 3; ++d) c[d] /= n;
  free(seen);
}

static void test_rotation(void) {
  printf("rotation: pin tip centroids\n");
  bm_mill_def m = default_mill();
  const struct {
    int pin;
    double angle, want[3];
  } cases[] = {
      {0, 0.0, {0.030, 0.037, 0.0}},
      {0, 1.0, {0.030, 0.037 * 0.54030230586813977, 0.037 * 0.8414709848078965}},
      /* pin 3 = row 1, pin 0 at 60 deg: cos(60 deg + 1), sin(60 deg + 1) */
      {3, 1.0, {0.050, 0.037 * -0.45858409645707765, 0.037 * 0.8886510150090674}},
      /* pin 1 = row 0 at 120 deg, angle -0.5 */
      {1, -0.5, {0.030, 0.037 * -0.023596585290909248, 0.037 * 0.9997215618173937}},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
    bm_surface s = {0};
    bm_error err = {0};
    CHECK(bm_mill_surface(&m, cases[i].angle, 72, BM_SURFACE_AGITATOR, &s, &err) == BM_OK);
    double c[3], base[3], dir[3];
    pin_tip_centroid(&m, &s, cases[i].pin, c);
    bm_mill_pin_axis(&m, cases[i].angle, cases[i].pin, base, dir);
    double dev = 0.0, dev_axis = 0.0;
    for (int k = 0; k < 3; ++k) {
      dev = fmax(dev, fabs(c[k] - cases[i].want[k]));
      dev_axis = fmax(dev_axis, fabs(base[k] + m.pin_reach_m * dir[k] - cases[i].want[k]));
    }
    printf("  pin %d at %+.1f rad: tip centroid (%.9f %.9f %.9f), want (%.9f %.9f %.9f), "
           "dev %.1e (pin_axis %.1e)\n", cases[i].pin, cases[i].angle, c[0], c[1], c[2],
           cases[i].want[0], cases[i].want[1], cases[i].want[2], dev, dev_axis);
    CHECK(dev < 1e-12);
    CHECK(dev_axis < 1e-15);
    bm_surface_free(&s);
  }
}

static void test_surface(void) {
  const struct {
    const char *name;
    bm_mill_def m;
    double angle;
    int segments;
  } cases[] = {{"default", default_mill(), 0.0, 72},  {"default", default_mill(), 1.0, 72},
               {"discs", disc_mill(), 0.4, 72},       {"oblique", oblique_mill(), 0.2, 72},
               {"default coarse", default_mill(), 0.0, 8}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    const bm_mill_def *m = &cases[c].m;
    const int n = cases[c].segments;
    printf("surface: %s mill at %.1f rad, %d segments\n", cases[c].name, cases[c].angle, n);
    bm_surface s = {0};
    bm_error err = {0};
    int rc = bm_mill_surface(m, cases[c].angle, n, BM_SURFACE_CHAMBER | BM_SURFACE_AGITATOR, &s,
                             &err);
    CHECK(rc == 0);
    if (rc) {
      printf("  %s\n", err.message);
      continue;
    }
    int n_solids = bm_mill_pin_count(m) + m->n_discs;
    const int faces = 2; /* the shaft is closed at both ends, on a lid too */
    int want_t = 4 * n + (2 + faces) * n + 4 * n * n_solids;
    int want_v = 2 * n + 2 + 2 * n + faces + (2 * n + 2) * n_solids;
    printf("  %d vertices (want %d), %d triangles (want %d)\n", s.n_vertices, want_v,
           s.n_triangles, want_t);
    CHECK(s.n_triangles == want_t && s.n_vertices == want_v);
    int max_part = -1;
    for (int t = 0; t < s.n_triangles; ++t)
      if (s.part[t] > max_part) max_part = s.part[t];
    CHECK(max_part == BM_SURFACE_PART_PIN0 + n_solids - 1);
    int open = check_closed(m, &s);
    CHECK(open == 0);
    check_on_surfaces(m, cases[c].angle, &s);
    check_normals(m, cases[c].angle, n, &s);
    check_volumes(m, n, &s);
    bm_surface_free(&s);
    CHECK(s.vertices == NULL && s.n_triangles == 0);
  }
  /* chamber alone, agitator alone: the same part ids */
  bm_mill_def m = default_mill();
  bm_surface a = {0}, b = {0};
  CHECK(bm_mill_surface(&m, 0.0, 72, BM_SURFACE_CHAMBER, &a, NULL) == 0);
  CHECK(bm_mill_surface(&m, 0.0, 72, BM_SURFACE_AGITATOR, &b, NULL) == 0);
  CHECK(a.n_triangles == 4 * 72 && a.part[a.n_triangles - 1] == BM_SURFACE_PART_BACK_LID);
  CHECK(b.part[0] == BM_SURFACE_PART_SHAFT && b.part[b.n_triangles - 1] == BM_SURFACE_PART_PIN0 + 8);
  printf("surface: chamber %d triangles, agitator %d\n", a.n_triangles, b.n_triangles);
  bm_surface_free(&a);
  bm_surface_free(&b);
  bm_surface_free(&b); /* twice is fine */
  /* bad arguments */
  bm_error err = {0};
  CHECK(bm_mill_surface(&m, 0.0, 7, BM_SURFACE_CHAMBER, &a, &err) == BM_ERR_ARGUMENT &&
        err.code == BM_ERR_ARGUMENT);
  CHECK(bm_mill_surface(&m, 0.0, 72, 0, &a, &err) == BM_ERR_ARGUMENT && err.code == BM_ERR_ARGUMENT);
  CHECK(bm_mill_surface(&m, 0.0, 72, 4, &a, &err) == BM_ERR_ARGUMENT && err.code == BM_ERR_ARGUMENT);
  m.pin_reach_m = 50e-3;
  CHECK(bm_mill_surface(&m, 0.0, 72, BM_SURFACE_CHAMBER, &a, &err) == BM_ERR_SETUP &&
        err.code == BM_ERR_SETUP);
  m = default_mill();
  /* base rim at sqrt(0.64 (R^2 - a^2) + a^2) = 23.3 mm, beyond the 8-gon's
   * flats at 25 cos(22.5 deg) = 23.1 mm, inside the 72-gon's */
  m.pin_diameter_m = 40e-3;
  m.pin_rows[0] = (bm_pin_row_def){.axial_m = 33e-3, .count = 1, .angle_deg = 0.0};
  m.pin_rows[1] = (bm_pin_row_def){.axial_m = 58e-3, .count = 1, .angle_deg = 180.0};
  m.n_pin_rows = 2;
  CHECK(bm_mill_check(&m, NULL) == 0);
  CHECK(bm_mill_surface(&m, 0.0, 8, BM_SURFACE_AGITATOR, &a, &err) == BM_ERR_SETUP &&
        err.code == BM_ERR_SETUP);
  printf("  thick pins, 8 segments: %s\n", err.message);
  CHECK(bm_mill_surface(&m, 0.0, 72, BM_SURFACE_AGITATOR, &a, &err) == 0);
  bm_surface_free(&a);
}

/* --------------------------------------------------------------- files */

static char *slurp(const char *path, long *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc((size_t)*len + 1);
  size_t got = fread(buf, 1, (size_t)*len, f);
  buf[got] = '\0';
  fclose(f);
  return buf;
}

static int file_exists(const char *path) {
  FILE *f = fopen(path, "rb");
  if (f) fclose(f);
  return f != NULL;
}

/* Value of attribute name="..." after position p, as a long (-1 if missing). */
static long attr_long(const char *p, const char *name) {
  char key[64];
  snprintf(key, sizeof key, "%s=\"", name);
  const char *a = strstr(p, key);
  return a ? strtol(a + strlen(key), NULL, 10) : -1;
}

/* The DataArray whose Name is name: number of values and a pointer past its
 * opening tag (values parsed into vals when not NULL). */
static long data_array(const char *xml, const char *name, double *vals, long max) {
  char key[96];
  snprintf(key, sizeof key, "Name=\"%s\"", name);
  const char *a = strstr(xml, key);
  if (!a) return -1;
  const char *p = strchr(a, '>'), *end = strstr(a, "</DataArray>");
  if (!p || !end) return -1;
  ++p;
  long n = 0;
  while (p < end) {
    char *q;
    double v = strtod(p, &q);
    if (q == p) break;
    if (vals && n < max) vals[n] = v;
    ++n;
    p = q;
  }
  while (p < end && (*p == ' ' || *p == '\n')) ++p;
  return p == end ? n : -2; /* -2: something other than numbers inside */
}

static void test_files(void) {
  printf("files: STL and VTP\n");
  bm_mill_def m = default_mill();
  bm_surface s = {0};
  bm_error err = {0};
  CHECK(bm_mill_surface(&m, 0.25, 72, BM_SURFACE_CHAMBER | BM_SURFACE_AGITATOR, &s, &err) == BM_OK);
  const char *stl = "test_geometry_mill.stl", *vtp = "test_geometry_mill.vtp";
  remove(stl);
  remove(vtp);
  double t0 = now_s();
  CHECK(bm_surface_write_stl(&s, stl, "mini zeta", &err) == 0);
  CHECK(bm_surface_write_vtp(&s, vtp, &err) == 0);
  printf("  wrote %d triangles twice in %.3f s\n", s.n_triangles, now_s() - t0);
  char tmp_stl[300], tmp_vtp[300];
  bm_whole_tmp_path(stl, tmp_stl, sizeof tmp_stl);
  bm_whole_tmp_path(vtp, tmp_vtp, sizeof tmp_vtp);
  CHECK(!file_exists(tmp_stl) && !file_exists(tmp_vtp));

  /* STL: facets, vertices, every coordinate back exactly */
  long len = 0;
  char *txt = slurp(stl, &len);
  CHECK(txt != NULL);
  if (txt) {
    CHECK(strncmp(txt, "solid mini_zeta\n", 16) == 0);
    CHECK(strstr(txt, "endsolid mini_zeta\n") != NULL);
    long facets = 0, vertices = 0, loops = 0, mismatched = 0;
    for (char *line = strtok(txt, "\n"); line; line = strtok(NULL, "\n")) {
      while (*line == ' ') ++line;
      if (strncmp(line, "facet normal", 12) == 0) ++facets;
      else if (strncmp(line, "outer loop", 10) == 0) ++loops;
      else if (strncmp(line, "vertex", 6) == 0) {
        double x[3];
        if (sscanf(line + 6, "%lf %lf %lf", &x[0], &x[1], &x[2]) == 3 && vertices < 3L * s.n_triangles) {
          const double *v = &s.vertices[3 * s.triangles[vertices]];
          if (x[0] != v[0] || x[1] != v[1] || x[2] != v[2]) ++mismatched;
        }
        ++vertices;
      }
    }
    printf("  STL: %ld bytes, %ld facets, %ld loops, %ld vertices (want %d facets), %ld "
           "coordinates differ\n", len, facets, loops, vertices, s.n_triangles, mismatched);
    CHECK(facets == s.n_triangles && loops == facets && vertices == 3 * facets);
    CHECK(mismatched == 0);
    free(txt);
  }

  /* VTP: tags, counts, array sizes, part ids */
  txt = slurp(vtp, &len);
  CHECK(txt != NULL);
  if (txt) {
    CHECK(strncmp(txt, "<?xml", 5) == 0);
    CHECK(strstr(txt, "<VTKFile type=\"PolyData\"") != NULL);
    CHECK(strstr(txt, "<PolyData>") && strstr(txt, "</PolyData>"));
    CHECK(strstr(txt, "<Points>") && strstr(txt, "</Points>"));
    CHECK(strstr(txt, "<Polys>") && strstr(txt, "</Polys>"));
    CHECK(strstr(txt, "<CellData Scalars=\"part\">") && strstr(txt, "</CellData>"));
    CHECK(strstr(txt, "</VTKFile>") != NULL);
    const char *piece = strstr(txt, "<Piece");
    CHECK(piece != NULL);
    long np = piece ? attr_long(piece, "NumberOfPoints") : -1;
    long npoly = piece ? attr_long(piece, "NumberOfPolys") : -1;
    double *vals = malloc(sizeof(double) * 3 * (size_t)(s.n_vertices + s.n_triangles));
    long n_pts = data_array(txt, "Points", vals, 3L * s.n_vertices);
    int pts_exact = n_pts == 3L * s.n_vertices &&
                    memcmp(vals, s.vertices, sizeof(double) * 3 * (size_t)s.n_vertices) == 0;
    long n_conn = data_array(txt, "connectivity", NULL, 0);
    long n_off = data_array(txt, "offsets", vals, s.n_triangles);
    int off_ok = n_off == s.n_triangles && vals[0] == 3.0 && vals[n_off - 1] == 3.0 * n_off;
    long n_part = data_array(txt, "part", vals, s.n_triangles);
    long part_bad = 0;
    for (long i = 0; i < n_part && i < s.n_triangles; ++i) part_bad += vals[i] != s.part[i];
    printf("  VTP: %ld bytes, NumberOfPoints %ld NumberOfPolys %ld; values: points %ld "
           "connectivity %ld offsets %ld part %ld; %ld part ids differ\n", len, np, npoly,
           n_pts, n_conn, n_off, n_part, part_bad);
    CHECK(np == s.n_vertices && npoly == s.n_triangles);
    CHECK(pts_exact);
    CHECK(n_conn == 3L * s.n_triangles);
    CHECK(off_ok);
    CHECK(n_part == s.n_triangles && part_bad == 0);
    CHECK(strstr(txt, "type=\"Int32\" Name=\"part\"") != NULL);
    free(vals);
    free(txt);
  }
  remove(stl);
  remove(vtp);

  /* a place that cannot be written: an I/O error, nothing left behind */
  err.code = BM_OK;
  CHECK(bm_surface_write_stl(&s, "no_such_dir/x.stl", NULL, &err) == BM_ERR_IO && err.code == BM_ERR_IO);
  printf("  unwritable: %s\n", err.message);
  err.code = BM_OK;
  CHECK(bm_surface_write_vtp(&s, "no_such_dir/x.vtp", &err) == BM_ERR_IO && err.code == BM_ERR_IO);
  char tmp_x[300];
  bm_whole_tmp_path("no_such_dir/x.stl", tmp_x, sizeof tmp_x);
  CHECK(!file_exists(tmp_x));
  bm_surface_free(&s);
}

int main(void) {
  double t0 = now_s();
  test_frame();
  test_check();
  test_core_volume();
  test_free_volume_analytic();
  test_free_volume_monte_carlo();
  test_point_free();
  test_surface();
  test_rotation();
  test_files();
  printf("total %.2f s CPU\n", now_s() - t0);
  return check_summary("test_geometry");
}
