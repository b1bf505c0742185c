/* Mesh walls (src/mill/mesh_wall.h), their geometry against exact answers:
 *  - a floor of 800 triangles is one surface: a bead over it anywhere (on
 *    faces, edges and vertices) has exactly one contact, at its height, with
 *    the normal straight up;
 *  - a cube has six surfaces; a bead off an edge or a corner has one contact
 *    (not two or three), one over a face near an edge one;
 *  - in a concave corner (floor and wall) a bead touching both has two;
 *  - in a tessellated drum (the beads inside) a bead at the wall has one;
 *  - the inside test of a closed cube, rays through its edges included, and
 *    an inside-out cube turned at set-up;
 *  - the free volume of a vessel holding two overlapping cubes: the overlap
 *    counted once;
 *  - the inside of a shaft left open at one end (as on a lid) by the vote of
 *    six rays. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "cube.h"
#include "core/rng.h"
#include "core/vec.h"
#include "mill/mesh_wall.h"
#include "mill/walls.h"


static int touching(const bm_mesh_wall *w, const double x[3], double r, bm_mesh_contact *c) {
  bm_mesh_contact out[BM_MESH_MAX_CONTACTS];
  const int n = bm_mesh_wall_contacts(w, x, r, out, BM_MESH_MAX_CONTACTS);
  int t = 0;
  for (int k = 0; k < n; ++k)
    if (out[k].touching) {
      if (c) c[t] = out[k];
      ++t;
    }
  return t;
}

static void build(const bm_mesh *m, int inside, double reach, bm_mesh_wall *w) {
  const bm_mesh_wall_opts o = {.beads_inside = inside, .feature_angle = 30.0 * BM_PI / 180.0, .reach = reach};
  bm_error err;
  CHECK(bm_mesh_wall_build(m, &o, w, &err) == BM_OK);
}

static void test_floor(void) {
  /* 20 x 20 squares of 1 (each two triangles, diagonals alternating) */
  const int n = 20;
  bm_mesh m = {.n_tri = 2 * n * n, .v = malloc(sizeof(double[3][3]) * 2 * n * n)};
  int k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a[3] = {i, j, 0}, b[3] = {i + 1, j, 0}, c[3] = {i + 1, j + 1, 0}, d[3] = {i, j + 1, 0};
      const double *t[2][3];
      if ((i + j) % 2) t[0][0] = a, t[0][1] = b, t[0][2] = c, t[1][0] = a, t[1][1] = c, t[1][2] = d;
      else t[0][0] = a, t[0][1] = b, t[0][2] = d, t[1][0] = b, t[1][1] = c, t[1][2] = d;
      for (int s = 0; s < 2; ++s, ++k)
        for (int p = 0; p < 3; ++p) memcpy(m.v[k][p], t[s][p], sizeof(double[3]));
    }
  bm_mesh_wall w;
  build(&m, 0, 0.6, &w);
  CHECK(w.n_surface == 1);
  CHECK(w.n_piece == 1 && !w.piece_closed[0]);
  bm_rng rng;
  bm_rng_seed(&rng, 7);
  int bad = 0, checked = 0;
  double worst = 0.0;
  for (int s = 0; s < 4000; ++s) {
    double x[3] = {1 + 18 * bm_rng_uniform(&rng), 1 + 18 * bm_rng_uniform(&rng), 0.1 + 0.3 * bm_rng_uniform(&rng)};
    if (s % 4 == 1) x[0] = floor(x[0]); /* on an edge line */
    if (s % 4 == 2) x[0] = floor(x[0]), x[1] = floor(x[1]); /* over a vertex */
    if (s % 4 == 3) x[1] = floor(x[0]) + (x[0] - floor(x[0])); /* near a diagonal */
    bm_mesh_contact c[BM_MESH_MAX_CONTACTS];
    const int t = touching(&w, x, 0.5, c);
    ++checked;
    if (t != 1) {
      ++bad;
      continue;
    }
    const double e = fabs(c[0].dist - x[2]);
    if (e > worst) worst = e;
  }
  printf("  floor: %d beads, %d without exactly one contact; largest height error %.2e m\n", checked, bad, worst);
  CHECK(bad == 0);
  CHECK(worst < 1e-15);
  bm_mesh_wall_free(&w);
  free(m.v);
}

static void test_cube(void) {
  bm_mesh m = {.n_tri = 12, .v = malloc(sizeof cube)};
  memcpy(m.v, cube, sizeof cube);
  bm_mesh_wall w;
  build(&m, 0, 0.3, &w);
  CHECK(w.n_surface == 6);
  CHECK(w.n_piece == 1 && w.piece_closed[0]);
  CHECK_REL(w.piece_volume[0], 1.0, 1e-14);
  const double r = 0.2;
  /* off the edge x = 1, z = 1 (its exterior region) */
  double x[3] = {1.1, 0.37, 1.1};
  bm_mesh_contact c[BM_MESH_MAX_CONTACTS];
  int t = touching(&w, x, r, c);
  CHECK(t == 1);
  if (t == 1) CHECK_REL(c[0].dist, sqrt(0.02), 1e-14);
  /* off the corner (1, 1, 1): three faces, three edges meet there */
  const double xc[3] = {1.08, 1.05, 1.06};
  t = touching(&w, xc, r, c);
  CHECK(t == 1);
  if (t == 1) CHECK_REL(c[0].dist, sqrt(0.08 * 0.08 + 0.05 * 0.05 + 0.06 * 0.06), 1e-14);
  /* over the top face near the edge: the side's edge point is nearer than r too */
  const double xt[3] = {0.95, 0.5, 1.15};
  t = touching(&w, xt, r, c);
  CHECK(t == 1);
  if (t == 1) CHECK_REL(c[0].dist, 0.15, 1e-14);
  /* exactly over the edge's line in the plane of a face diagonal */
  const double xd[3] = {1.0 + 0.1 / sqrt(2.0), 0.5, 1.0 + 0.1 / sqrt(2.0)};
  CHECK(touching(&w, xd, r, NULL) == 1);
  /* inside test: the centre, rays along x through the x faces' diagonals and
   * the cube's edges, random points against the exact answer */
  const double in[3] = {0.5, 0.5, 0.5}, diag[3] = {-0.5, 0.5, 0.5}, out[3] = {1.5, 0.5, 0.5};
  CHECK(bm_mesh_wall_inside(&w, in) == 1);
  CHECK(bm_mesh_wall_inside(&w, diag) == 0);
  CHECK(bm_mesh_wall_inside(&w, out) == 0);
  bm_rng rng;
  bm_rng_seed(&rng, 11);
  int wrong = 0;
  for (int s = 0; s < 2000; ++s) {
    double p[3];
    for (int k = 0; k < 3; ++k) p[k] = -0.5 + 2.0 * bm_rng_uniform(&rng);
    if (s % 3 == 0) p[1] = 0.5, p[2] = 0.5;          /* through the diagonals */
    if (s % 3 == 1) p[1] = p[2] = bm_rng_uniform(&rng); /* in the plane of the diagonals */
    const int want = p[0] > 0 && p[0] < 1 && p[1] > 0 && p[1] < 1 && p[2] > 0 && p[2] < 1;
    if (bm_mesh_wall_inside(&w, p) != want) ++wrong;
  }
  printf("  cube: 2000 points, %d misplaced by the inside test\n", wrong);
  CHECK(wrong == 0);
  bm_mesh_wall_free(&w);
  /* inside out: turned (the volume positive, the normals out) */
  for (int k = 0; k < 12; ++k) {
    double tmp[3];
    memcpy(tmp, m.v[k][1], sizeof tmp);
    memcpy(m.v[k][1], m.v[k][2], sizeof tmp);
    memcpy(m.v[k][2], tmp, sizeof tmp);
  }
  build(&m, 0, 0.3, &w);
  CHECK_REL(w.piece_volume[0], 1.0, 1e-14);
  int outward = 1;
  for (int k = 0; k < 12; ++k) {
    const double cx = (w.v[k][0][0] + w.v[k][1][0] + w.v[k][2][0]) / 3 - 0.5,
                 cy = (w.v[k][0][1] + w.v[k][1][1] + w.v[k][2][1]) / 3 - 0.5,
                 cz = (w.v[k][0][2] + w.v[k][1][2] + w.v[k][2][2]) / 3 - 0.5;
    if (cx * w.normal[k][0] + cy * w.normal[k][1] + cz * w.normal[k][2] <= 0) outward = 0;
  }
  CHECK(outward);
  /* the bead behind a face reads a negative distance */
  const double behind[3] = {0.5, 0.5, 0.95};
  t = touching(&w, behind, r, c);
  CHECK(t >= 1 && c[0].dist < 0.0);
  bm_mesh_wall_free(&w);
  /* a vessel: the beads inside, the normals in */
  build(&m, 1, 0.3, &w);
  const double near_top[3] = {0.5, 0.5, 0.9};
  t = touching(&w, near_top, r, c);
  CHECK(t == 1);
  if (t == 1) CHECK_REL(c[0].dist, 0.1, 1e-12);
  const double near_corner[3] = {0.9, 0.9, 0.9};
  CHECK(touching(&w, near_corner, r, NULL) == 3); /* three walls of a box's corner */
  bm_mesh_wall_free(&w);
  free(m.v);
}

static void test_corner(void) {
  /* floor z = 0 (x 0..2, y 0..2) and wall x = 0 (z 0..2), joined at x = z = 0 */
  const double t[4][3][3] = {
      {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}}, {{0, 0, 0}, {2, 2, 0}, {0, 2, 0}},
      {{0, 0, 0}, {0, 2, 0}, {0, 2, 2}}, {{0, 0, 0}, {0, 2, 2}, {0, 0, 2}},
  };
  bm_mesh m = {.n_tri = 4, .v = malloc(sizeof t)};
  memcpy(m.v, t, sizeof t);
  bm_mesh_wall w;
  build(&m, 0, 0.3, &w);
  CHECK(w.n_surface == 2);
  const double both[3] = {0.15, 1.0, 0.15}, floor_only[3] = {0.25, 1.0, 0.15};
  CHECK(touching(&w, both, 0.2, NULL) == 2);
  CHECK(touching(&w, floor_only, 0.2, NULL) == 1);
  bm_mesh_wall_free(&w);
  free(m.v);
}

static void test_drum(void) {
  /* a tube of radius 1, 48 facets around and 10 along (length 2), the
   * normals pointing in (towards the axis) */
  const int na = 48, nl = 10;
  bm_mesh m = {.n_tri = 2 * na * nl, .v = malloc(sizeof(double[3][3]) * 2 * na * nl)};
  int k = 0;
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nl; ++j) {
      const double a0 = 2 * BM_PI * i / na, a1 = 2 * BM_PI * (i + 1) / na, z0 = 0.2 * j, z1 = 0.2 * (j + 1);
      const double p00[3] = {cos(a0), sin(a0), z0}, p10[3] = {cos(a1), sin(a1), z0}, p01[3] = {cos(a0), sin(a0), z1},
                   p11[3] = {cos(a1), sin(a1), z1};
      /* counter-clockwise seen from the axis */
      const double *tr[2][3] = {{p00, p01, p11}, {p00, p11, p10}};
      for (int s = 0; s < 2; ++s, ++k)
        for (int p = 0; p < 3; ++p) memcpy(m.v[k][p], tr[s][p], sizeof(double[3]));
    }
  bm_mesh_wall w;
  build(&m, 0, 0.2, &w);
  CHECK(w.n_surface == 1);
  bm_rng rng;
  bm_rng_seed(&rng, 3);
  int bad = 0;
  for (int s = 0; s < 2000; ++s) {
    const double a = 2 * BM_PI * bm_rng_uniform(&rng), rho = 0.88 + 0.1 * bm_rng_uniform(&rng);
    const double x[3] = {rho * cos(a), rho * sin(a), 0.3 + 1.4 * bm_rng_uniform(&rng)};
    if (touching(&w, x, 0.15, NULL) != 1) ++bad;
  }
  printf("  drum: 2000 beads at the wall, %d without exactly one contact\n", bad);
  CHECK(bad == 0);
  bm_mesh_wall_free(&w);
  free(m.v);
}

/* The cube scaled by s and moved by (dx, 0, 0) into m's triangles from k on. */
static void put_cube(bm_mesh *m, int k, double s, double o, double dx) {
  for (int t = 0; t < 12; ++t)
    for (int p = 0; p < 3; ++p)
      for (int c = 0; c < 3; ++c) m->v[k + t][p][c] = o + s * cube[t][p][c] + (c == 0 ? dx : 0.0);
}

static void test_free_volume(void) {
  /* a vessel [-1, 3]^3 (volume 64), and two unit cubes overlapping by half */
  bm_mesh vessel = {.n_tri = 12, .v = malloc(sizeof cube)}, parts = {.n_tri = 24, .v = malloc(2 * sizeof cube)};
  put_cube(&vessel, 0, 4.0, -1.0, 0.0);
  put_cube(&parts, 0, 1.0, 0.0, 0.0);
  put_cube(&parts, 12, 1.0, 0.0, 0.5);
  bm_mesh_wall w[2];
  build(&vessel, 1, 0.2, &w[0]);
  build(&parts, 0, 0.2, &w[1]);
  CHECK(w[1].n_piece == 2);
  const bm_mill_def no_mill = {0};
  double overlap;
  const double v = bm_walls_free_volume(&no_mill, w, 2, &overlap);
  CHECK_REL(overlap, 0.5, 1e-12);
  CHECK_REL(v, 64.0 - 1.5, 1e-12);
  bm_mesh_wall_free(&w[0]);
  bm_mesh_wall_free(&w[1]);
  free(vessel.v);
  free(parts.v);
}

static void test_open_shaft(void) {
  /* radius 1, x from 0 to 4, 36 facets, the cap at x = 0 only */
  const int na = 36;
  bm_mesh m = {.n_tri = 3 * na, .v = malloc(sizeof(double[3][3]) * 3 * na)};
  int k = 0;
  for (int i = 0; i < na; ++i) {
    const double a0 = 2 * BM_PI * i / na, a1 = 2 * BM_PI * ((i + 1) % na) / na;
    const double p00[3] = {0, cos(a0), sin(a0)}, p10[3] = {0, cos(a1), sin(a1)};
    const double p01[3] = {4, cos(a0), sin(a0)}, p11[3] = {4, cos(a1), sin(a1)}, c0[3] = {0, 0, 0};
    const double *tr[3][3] = {{p00, p10, p11}, {p00, p11, p01}, {c0, p10, p00}};
    for (int s = 0; s < 3; ++s, ++k)
      for (int p = 0; p < 3; ++p) memcpy(m.v[k][p], tr[s][p], sizeof(double[3]));
  }
  bm_mesh_wall w;
  build(&m, 0, 0.2, &w);
  CHECK(w.n_piece == 1 && !w.piece_closed[0]);
  bm_rng rng;
  bm_rng_seed(&rng, 5);
  int wrong = 0, near = 0;
  const double apothem = cos(BM_PI / na);
  for (int s = 0; s < 4000; ++s) {
    const double p[3] = {-1 + 6 * bm_rng_uniform(&rng), -1.5 + 3 * bm_rng_uniform(&rng), -1.5 + 3 * bm_rng_uniform(&rng)};
    const double rho = hypot(p[1], p[2]);
    if (fabs(rho - apothem) < 0.05 || fabs(rho - 1.0) < 0.05 || fabs(p[0]) < 0.05 || fabs(p[0] - 4) < 0.05) {
      ++near; /* within the facets' sag or at an end: no clear answer */
      continue;
    }
    const int want = p[0] > 0 && p[0] < 4 && rho < apothem;
    if (bm_mesh_wall_inside(&w, p) != want) ++wrong;
  }
  printf("  open shaft: %d points (%d at its surface left out), %d misplaced by six rays\n", 4000 - near, near, wrong);
  CHECK(wrong == 0);
  bm_mesh_wall_free(&w);
  free(m.v);
}

int main(void) {
  test_floor();
  test_cube();
  test_corner();
  test_drum();
  test_free_volume();
  test_open_shaft();
  return check_summary("test_mesh_wall");
}
