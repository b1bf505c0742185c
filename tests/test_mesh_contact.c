/* Mesh walls in the simulation, against exact answers and the analytic walls:
 *  - a bead resting on a tessellated floor, over a face, an edge and a vertex
 *    where six triangles meet, feels its weight exactly once: at the Hertz
 *    overlap of its weight the forces balance;
 *  - a bead rolling across a floor of 800 triangles keeps its rolling speed,
 *    step for step with the same bead on an analytic plane; the largest
 *    difference in force (what an edge would add) is printed and bounded;
 *  - a bead hitting a cube's face, edge and vertex head on rebounds with the
 *    plane's restitution, with one contact at a time;
 *  - a bead at rest on the bottom of a turning tessellated drum is dragged
 *    by the wall speed omega x r: the same force as from the analytic shaft
 *    turning with its surface at that radius;
 *  - 1200 beads in a mill stirred by a turning mesh paddle on a meshed shaft,
 *    run on 1 and 2 threads, end bit for bit the same, torque included. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "cube.h"
#include "core/vec.h"
#include "scene.h"
#include "sim/sim.h"

static char tmpdir[64];

typedef struct tris {
  int n, cap;
  double (*v)[3][3];
} tris;

static void add(tris *t, const double a[3], const double b[3], const double c[3]) {
  if (t->n == t->cap) {
    t->cap = t->cap ? 2 * t->cap : 64;
    t->v = realloc(t->v, sizeof *t->v * (size_t)t->cap);
  }
  memcpy(t->v[t->n][0], a, sizeof(double[3]));
  memcpy(t->v[t->n][1], b, sizeof(double[3]));
  memcpy(t->v[t->n][2], c, sizeof(double[3]));
  t->n++;
}

/* An ASCII STL in mm of t (coordinates in m). */
static const char *write_stl(const char *name, const tris *t) {
  static char path[4][128];
  static int k = 0;
  k = (k + 1) % 4;
  snprintf(path[k], sizeof path[k], "%s/%s", tmpdir, name);
  FILE *f = fopen(path[k], "w");
  fprintf(f, "solid %s\n", name);
  for (int i = 0; i < t->n; ++i) {
    fprintf(f, " facet normal 0 0 0\n  outer loop\n");
    for (int p = 0; p < 3; ++p)
      fprintf(f, "   vertex %.17g %.17g %.17g\n", 1e3 * t->v[i][p][0], 1e3 * t->v[i][p][1], 1e3 * t->v[i][p][2]);
    fprintf(f, "  endloop\n endfacet\n");
  }
  fprintf(f, "endsolid %s\n", name);
  fclose(f);
  return path[k];
}

/* A floor z = 0 of n x n squares of side h from (0, 0), two triangles each,
 * the diagonals alternating, counter-clockwise from above. */
static tris floor_mesh(int n, double h) {
  tris t = {0};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a[3] = {i * h, j * h, 0}, b[3] = {(i + 1) * h, j * h, 0}, c[3] = {(i + 1) * h, (j + 1) * h, 0},
                   d[3] = {i * h, (j + 1) * h, 0};
      if ((i + j) % 2) add(&t, a, b, c), add(&t, a, c, d);
      else add(&t, a, b, d), add(&t, b, c, d);
    }
  return t;
}

static void use_mesh(bm_sim_def *d, int k, const char *path, const char *name) {
  bm_mesh_def *m = &d->meshes[k];
  memset(m, 0, sizeof *m);
  snprintf(m->file, sizeof m->file, "%s", path);
  snprintf(m->name, sizeof m->name, "%s", name);
  m->feature_angle_deg = 30.0;
  if (d->n_meshes < k + 1) d->n_meshes = k + 1;
}

/* Hertz overlap of a 2 mm zirconia bead on a zirconia wall under its weight. */
static double weight_overlap(const bm_sim *s, double *mg) {
  const double r = s->beads.radius[0], m = 1.0 / s->beads.inv_mass[0];
  const double y = s->mat.pair[0][0].y_star;
  *mg = m * 9.81;
  return pow(*mg / (4.0 / 3.0 * y * sqrt(r)), 2.0 / 3.0);
}

static void test_resting(const char *floor_path) {
  const double r = 1e-3;
  /* over a face, on an edge (x = 10 mm), at a vertex (10, 10) mm where six meet */
  const double at[3][2] = {{10.7e-3, 10.2e-3}, {10e-3, 10.5e-3}, {10e-3, 10e-3}};
  const char *what[3] = {"face", "edge", "vertex"};
  for (int c = 0; c < 3; ++c) {
    bm_sim_def d = scene_def(0.8, 0.2);
    d.gravity_m_s2[2] = -9.81;
    use_mesh(&d, 0, floor_path, "floor");
    bm_bead_def bead = {.position_m = {at[c][0], at[c][1], r}, .diameter_m = 2 * r};
    d.beads = &bead;
    d.n_beads = 1;
    d.dt_s = 1e-7;
    bm_sim *s = scene_create(&d);
    double mg;
    const double delta = weight_overlap(s, &mg);
    s->beads.x[2] = r - delta;
    bm_sim_compute_forces(s);
    int64_t bw;
    bm_sim_contact_counts(s, NULL, &bw);
    printf("  resting over a %s: %lld contacts, net force %.3g of the weight\n", what[c], (long long)bw,
           s->beads.f[2] / mg);
    CHECK(bw == 1);
    CHECK(fabs(s->beads.f[2]) < 1e-10 * mg); /* measured 2.5e-11 */
    CHECK(fabs(s->beads.f[0]) < 1e-10 * mg && fabs(s->beads.f[1]) < 1e-10 * mg);
    bm_sim_free(s);
  }
}

/* Rolls a bead across the floor from (x0, y0) at v, the mesh and an analytic
 * plane side by side; slide: it starts without spin and slides, its
 * tangential spring at the Coulomb limit (a spring that did not carry across
 * the triangles would start again from zero at each, and the force jump). */
static void test_rolling(const char *floor_path, double x0, double y0, double vx, double vy, int slide) {
  const double r = 1e-3;
  bm_sim *s[2];
  double mg = 0.0;
  for (int k = 0; k < 2; ++k) {
    bm_sim_def d = scene_def(0.8, 0.2);
    d.gravity_m_s2[2] = -9.81;
    if (k == 0) {
      use_mesh(&d, 0, floor_path, "floor");
    } else {
      d.n_planes = 1;
      d.planes[0] = (bm_plane_def){.name = "floor", .normal = {0, 0, 1}};
    }
    bm_bead_def bead = {.position_m = {x0, y0, r}, .velocity_m_s = {vx, vy, 0},
                        .angular_velocity_rad_s = {slide ? 0 : -vy / r, slide ? 0 : vx / r, 0},
                        .diameter_m = 2 * r};
    d.beads = &bead;
    d.n_beads = 1;
    d.dt_s = 5e-7;
    s[k] = scene_create(&d);
    const double delta = weight_overlap(s[k], &mg);
    s[k]->beads.x[2] = r - delta;
    bm_sim_compute_forces(s[k]);
  }
  double worst = 0.0, worst_pos = 0.0;
  const int steps = 40000; /* 20 ms: 20 mm at 1 m/s, across 10 to 20 edges */
  for (int n = 0; n < steps; ++n) {
    bm_sim_step(s[0], 1);
    bm_sim_step(s[1], 1);
    double df = 0.0;
    for (int k = 0; k < 3; ++k) df += (s[0]->beads.f[k] - s[1]->beads.f[k]) * (s[0]->beads.f[k] - s[1]->beads.f[k]);
    if (sqrt(df) > worst) worst = sqrt(df), worst_pos = s[0]->beads.x[0];
  }
  const double *v0 = s[0]->beads.v, *v1 = s[1]->beads.v;
  const double speed0 = hypot(v0[0], v0[1]), speed1 = hypot(v1[0], v1[1]), start = hypot(vx, vy);
  printf("  %s at %.3g m/s over %.1f mm: speed %.12g (plane %.12g); largest force difference "
         "%.2e of the weight (at x = %.3f mm)\n",
         slide ? "sliding" : "rolling", start, 1e3 * hypot(s[0]->beads.x[0] - x0, s[0]->beads.x[1] - y0), speed0, speed1, worst / mg, 1e3 * worst_pos);
  CHECK_REL(speed0, speed1, 1e-13); /* measured 0 */
  if (slide) /* still sliding (it would roll after 2 v / (7 mu g) = 0.15 s): v - mu g t */
    CHECK_REL(speed0, start - 0.2 * 9.81 * steps * 5e-7, 1e-10); /* measured 4.2e-12 */
  else /* rolling: friction takes nothing (measured 1.8e-6: the bead's settling onto the floor) */
    CHECK_REL(speed0, start, 1e-5);
  CHECK(worst < 1e-11 * mg); /* measured 2.6e-12 */
  CHECK(fabs(s[0]->beads.x[2] - s[1]->beads.x[2]) < 1e-12);
  bm_sim_free(s[0]);
  bm_sim_free(s[1]);
}

/* A cube [0, L]^3, two triangles a face, counter-clockwise from outside. */
static tris cube_mesh(double L) {
  tris t = {0};
  for (int k = 0; k < 12; ++k) {
    double p[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) p[a][b] = L * cube[k][a][b];
    add(&t, p[0], p[1], p[2]);
  }
  return t;
}

/* Rebound speed over approach speed of a bead sent at v along unit dir to
 * hit point target (of the cube mesh, or of an analytic plane through it
 * with normal -dir when plane); the most wall contacts at once. */
static double rebound(const char *cube_path, const double target[3], const double dir[3], int plane, int *most) {
  const double r = 1e-3, v = 1.0, gap = 2e-6;
  bm_sim_def d = scene_def(0.8, 0.0);
  if (plane) {
    d.n_planes = 1;
    d.planes[0] = (bm_plane_def){.name = "wall"};
    for (int k = 0; k < 3; ++k) d.planes[0].point_m[k] = target[k], d.planes[0].normal[k] = -dir[k];
  } else {
    use_mesh(&d, 0, cube_path, "cube");
  }
  bm_bead_def bead = {.diameter_m = 2 * r};
  for (int k = 0; k < 3; ++k) bead.position_m[k] = target[k] - (r + gap) * dir[k], bead.velocity_m_s[k] = v * dir[k];
  d.beads = &bead;
  d.n_beads = 1;
  d.dt_s = 2e-8;
  bm_sim *s = scene_create(&d);
  *most = 0;
  for (int n = 0; n < 3000; ++n) {
    bm_sim_step(s, 1);
    int64_t bw;
    bm_sim_contact_counts(s, NULL, &bw);
    if (bw > *most) *most = (int)bw;

  }
  const double out = -bm_dot(s->beads.v, dir) / v;
  bm_sim_free(s);
  return out;
}

static void test_rebound(const char *cube_path) {
  const double L = 10e-3, s3 = 1.0 / sqrt(3.0), s2 = 1.0 / sqrt(2.0);
  /* head on: the top face's centre, the middle of the top front edge, the top corner */
  const double target[3][3] = {{0.5 * L, 0.37 * L, L}, {0.43 * L, 0, L}, {L, L, L}};
  const double dir[3][3] = {{0, 0, -1}, {0, s2, -s2}, {-s3, -s3, -s3}};
  const char *what[3] = {"face", "edge", "vertex"};
  int most;
  for (int c = 0; c < 3; ++c) {
    /* the plane through the same point, facing the bead: the same start, step for step */
    const double e_plane = rebound(cube_path, target[c], dir[c], 1, &most);
    const double e = rebound(cube_path, target[c], dir[c], 0, &most);
    printf("  rebound off a %s: e = %.12g (plane %.12g, set 0.8), at most %d contacts\n", what[c], e, e_plane, most);
    CHECK_REL(e, e_plane, 1e-12); /* measured 9.7e-14 */
    CHECK_REL(e, 0.8, 1e-4);     /* measured 2.8e-5 */
    CHECK(most == 1);
  }
}

/* A bead at rest on the bottom of a turning drum (agitator speed, about +x,
 * radius R) and below the analytic shaft of radius R: the forces, the
 * tangential one from the wall speed omega x r at the contact point. */
static void test_drum(void) {
  const double R = 20e-3, r = 1e-3, L = 80e-3, overlap = 2e-6;
  const int na = 72;
  /* facets centred on the angles 2 pi (i + 1/2) / na from the bottom, the
   * vertices at R / cos(pi / na) so the facets' mid-lines lie at R */
  const double Rv = R / cos(BM_PI / na);
  tris t = {0};
  for (int i = 0; i < na; ++i) {
    /* each vertex from its own index, so neighbours share it exactly */
    const double a0 = BM_PI * (2 * i - 1) / na, a1 = BM_PI * (2 * ((i + 1) % na) - 1) / na;
    /* angle from -z (the bottom) towards +y: (y, z) = Rv (sin a, -cos a) */
    const double p00[3] = {0, Rv * sin(a0), -Rv * cos(a0)}, p10[3] = {0, Rv * sin(a1), -Rv * cos(a1)};
    const double p01[3] = {L, Rv * sin(a0), -Rv * cos(a0)}, p11[3] = {L, Rv * sin(a1), -Rv * cos(a1)};
    add(&t, p00, p10, p11), add(&t, p00, p11, p01);
    const double c0[3] = {0, 0, 0}, c1[3] = {L, 0, 0};
    add(&t, c0, p10, p00), add(&t, c1, p01, p11); /* end caps: closed */
  }
  const char *path = write_stl("drum.stl", &t);
  free(t.v);
  double f[2][3];
  const double mu = 50.0; /* no sliding: the force follows the wall's speed */
  for (int k = 0; k < 2; ++k) {
    bm_sim_def d = scene_def(0.8, mu);
    d.mill.enabled = 1;
    d.mill.speed_rpm = 600.0;
    d.mill.n_pin_rows = 0;
    d.mill.shaft_diameter_m = 2 * R;
    d.mill.shaft_start_m = 0.0;
    bm_bead_def bead = {.position_m = {40e-3, 0, -(R - r + overlap)}, .diameter_m = 2 * r};
    if (k == 0) {
      d.mill.chamber_meshed = d.mill.agitator_meshed = 1;
      use_mesh(&d, 0, path, "drum");
      d.meshes[0].turning = 1;
      d.meshes[0].inside = 1;
    } else {
      bead.position_m[2] = -(R + r - overlap);
    }
    d.beads = &bead;
    d.n_beads = 1;
    d.dt_s = 1e-8;
    bm_sim *s = scene_create(&d); /* its forces at the start: the bead at rest, the wall moving */
    for (int a = 0; a < 3; ++a) f[k][a] = s->beads.f[a];
    bm_sim_free(s);
  }
  printf("  drum: force (%.6g, %.6g, %.6g) N; analytic shaft (%.6g, %.6g, %.6g) N\n", f[0][0], f[0][1], f[0][2],
         f[1][0], f[1][1], f[1][2]);
  /* the wall moves +y at the bottom (omega x r, omega along +x): it drags the bead +y */
  CHECK(f[0][1] > 0.0 && f[0][1] < 0.5 * mu * f[0][2]);
  CHECK_REL(f[0][1], f[1][1], 1e-12);
  CHECK_REL(f[0][2], -f[1][2], 1e-12);
  CHECK(fabs(f[0][0]) < 1e-9 * fabs(f[0][2]));
}

/* Two closed boxes turning about +x: a shaft (radius 12 mm as a square)
 * and a paddle across it, in the default chamber; the analytic agitator
 * off. */
static bm_sim *stirred(const char *path, int threads, double *torque_sum) {
  bm_sim_def d = scene_def(0.5, 0.3);
  d.gravity_m_s2[2] = -9.81;
  d.threads = threads;
  d.mill.enabled = 1;
  d.mill.agitator_meshed = 1;
  d.mill.speed_rpm = 900.0;
  use_mesh(&d, 0, path, "paddle");
  d.meshes[0].turning = 1;
  d.fill = (bm_fill_def){.count = 1200, .diameter_m = 2e-3, .region = BM_FILL_MILL, .packing_fraction = 0.6};
  d.dt_s = 1e-6;
  d.stats.warmup_s = 0.0;
  bm_sim *s = scene_create(&d);
  *torque_sum = 0.0;
  for (int k = 0; k < 20; ++k) {
    const bm_status st = bm_sim_step(s, 1500); /* 30 ms in all: the beads settle and the paddle sweeps them */
    if (st != BM_STATUS_RUNNING) printf("  status %d: %s\n", (int)st, bm_sim_status_detail(s));
    CHECK(st == BM_STATUS_RUNNING);
    *torque_sum += bm_sim_agitator_torque(s);
  }
  return s;
}

static void box(tris *t, const double lo[3], const double hi[3]) {
  tris c = cube_mesh(1.0);
  for (int k = 0; k < c.n; ++k) {
    double p[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) p[a][b] = lo[b] + c.v[k][a][b] * (hi[b] - lo[b]);
    add(t, p[0], p[1], p[2]);
  }
  free(c.v);
}

static void test_threads(void) {
  tris t = {0};
  const double s_lo[3] = {5e-3, -12e-3, -12e-3}, s_hi[3] = {75e-3, 12e-3, 12e-3};
  const double p_lo[3] = {30e-3, -40e-3, -3e-3}, p_hi[3] = {42e-3, 40e-3, 3e-3};
  box(&t, s_lo, s_hi);
  box(&t, p_lo, p_hi);
  const char *path = write_stl("paddle.stl", &t);
  free(t.v);
  double ta, tb;
  bm_sim *a = stirred(path, 1, &ta), *b = stirred(path, 2, &tb);
  const int n = bm_sim_bead_count(a);
  const size_t bytes = sizeof(double) * 3 * (size_t)n;
  int64_t bw;
  bm_sim_contact_counts(a, NULL, &bw);
  printf("  stirred by a mesh: %d beads, %lld touching the walls at the end, torque sum %.9g and %.9g N m\n", n,
         (long long)bw, ta, tb);
  CHECK(n == 1200 && bw > 100);
  CHECK(ta != 0.0 && memcmp(&ta, &tb, sizeof ta) == 0);
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(b), bytes) == 0);
  CHECK(memcmp(bm_sim_velocities(a), bm_sim_velocities(b), bytes) == 0);
  CHECK(memcmp(bm_sim_angular_velocities(a), bm_sim_angular_velocities(b), bytes) == 0);
  bm_sim_free(a);
  bm_sim_free(b);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_mesh_contact.XXXXXX");
  if (!mkdtemp(tmpdir)) return 2;
  tris fl = floor_mesh(20, 2e-3); /* 40 mm square, 800 triangles */
  const char *floor_path = write_stl("floor.stl", &fl);
  free(fl.v);
  test_resting(floor_path);
  test_rolling(floor_path, 6e-3, 10.3e-3, 1.0, 0.0, 0);   /* across edges */
  test_rolling(floor_path, 6e-3, 6e-3, 0.7, 0.7, 0);      /* over vertices and diagonals */
  test_rolling(floor_path, 6e-3, 7.1e-3, 1.0, 0.3731, 0); /* anywhere */
  test_rolling(floor_path, 6e-3, 10.3e-3, 1.0, 0.0, 1);   /* sliding across edges */
  tris cm = cube_mesh(10e-3);
  const char *cube_path = write_stl("cube.stl", &cm);
  free(cm.v);
  test_rebound(cube_path);
  test_drum();
  test_threads();
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (system(cmd)) return 2;
  return check_summary("test_mesh_contact");
}
