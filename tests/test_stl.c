/* STL meshes (src/mill/stl.h): a unit cube written as ASCII and as binary
 * reads back as 12 triangles of total area 6 and enclosed volume 1 (the
 * divergence theorem: positive only if the vertex order is kept), the same
 * from both; bad files are refused naming the file and, in ASCII, the line. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "cube.h"
#include "mill/stl.h"

static char dir[64];
static const char *in_dir(const char *name) {
  static char buf[4][256];
  static int k = 0;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

static void write_ascii(const char *path, double unit) {
  FILE *f = fopen(path, "w");
  fprintf(f, "solid cube made by test_stl\n");
  for (int k = 0; k < 12; ++k) {
    fprintf(f, "  facet normal 0 0 0\n    outer loop\n");
    for (int p = 0; p < 3; ++p)
      fprintf(f, "      vertex %g %g %g\n", unit * cube[k][p][0], unit * cube[k][p][1], unit * cube[k][p][2]);
    fprintf(f, "    endloop\n  endfacet\n");
  }
  fprintf(f, "endsolid cube\n");
  fclose(f);
}

static void put_le32(unsigned char *b, uint32_t u) {
  for (int i = 0; i < 4; ++i) b[i] = (unsigned char)(u >> (8 * i));
}

static void write_binary(const char *path, double unit, int n_write) {
  FILE *f = fopen(path, "wb");
  unsigned char head[84] = {0};
  memcpy(head, "solid but binary", 16); /* a header that starts like ASCII */
  put_le32(head + 80, 12);
  fwrite(head, 1, sizeof head, f);
  for (int k = 0; k < n_write; ++k) {
    unsigned char rec[50] = {0};
    for (int p = 0; p < 3; ++p)
      for (int c = 0; c < 3; ++c) {
        float x = (float)(unit * cube[k][p][c]);
        uint32_t u;
        memcpy(&u, &x, 4);
        put_le32(rec + 12 + 12 * p + 4 * c, u);
      }
    fwrite(rec, 1, sizeof rec, f);
  }
  fclose(f);
}

static void measure(const bm_mesh *m, double *area, double *volume) {
  *area = *volume = 0.0;
  for (int k = 0; k < m->n_tri; ++k) {
    double n[3];
    *area += bm_mesh_triangle_area(m, k, n);
    double(*t)[3] = m->v[k];
    *volume += (t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) -
                t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0]) +
                t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0])) / 6.0;
  }
}

static void expect_error(const char *path, bm_error_code code, const char *want) {
  bm_mesh m;
  bm_error err = {0};
  const bm_error_code rc = bm_mesh_read_stl(path, 1.0, &m, &err);
  const int ok = rc == code && strstr(err.message, want) != NULL && m.n_tri == 0 && m.v == NULL;
  printf("  %s %s\n       want %s\n", ok ? "ok  " : "BAD ", err.message, want);
  CHECK(ok);
}

/* The closest point of a triangle: seven points with known answers (one per
 * region), then 500 random points against the best of a dense barycentric
 * sampling (the exact distance is never larger, and within the sampling's
 * spacing of it). */
static void test_closest(void) {
  printf("closest point on a triangle\n");
  const double t[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const struct { double p[3], q[3], d2; bm_tri_region region; int index; } k[] = {
      {{0.25, 0.25, 0.5}, {0.25, 0.25, 0}, 0.25, BM_TRI_FACE, 0},
      {{0.5, -1, 0.3}, {0.5, 0, 0}, 1.09, BM_TRI_EDGE, 0},
      {{1, 1, 0}, {0.5, 0.5, 0}, 0.5, BM_TRI_EDGE, 1},
      {{-1, 0.5, 0}, {0, 0.5, 0}, 1.0, BM_TRI_EDGE, 2},
      {{-1, -1, 2}, {0, 0, 0}, 6.0, BM_TRI_VERTEX, 0},
      {{2, -0.5, 0}, {1, 0, 0}, 1.25, BM_TRI_VERTEX, 1},
      {{-0.5, 2, 0}, {0, 1, 0}, 1.25, BM_TRI_VERTEX, 2},
  };
  int ok = 0;
  for (size_t i = 0; i < sizeof k / sizeof k[0]; ++i) {
    double q[3];
    bm_tri_region r;
    int idx;
    const double d2 = bm_triangle_closest(k[i].p, t, q, &r, &idx);
    const int good = fabs(d2 - k[i].d2) < 1e-12 && r == k[i].region && idx == k[i].index &&
                     fabs(q[0] - k[i].q[0]) + fabs(q[1] - k[i].q[1]) + fabs(q[2] - k[i].q[2]) < 1e-12;
    if (!good) printf("  point %zu: d2 %g (want %g), region %d/%d (want %d/%d)\n", i, d2, k[i].d2, r, idx,
                      k[i].region, k[i].index);
    ok += good;
  }
  printf("  %d of 7 known points right\n", ok);
  CHECK(ok == 7);
  /* a tilted triangle and random points around it */
  const double u[3][3] = {{0.1, -0.2, 0.3}, {1.2, 0.4, -0.1}, {-0.3, 0.9, 0.6}};
  unsigned long long s = 99;
  int below = 0, close = 0;
  enum { G = 300 };
  for (int n = 0; n < 500; ++n) {
    double p[3];
    for (int c = 0; c < 3; ++c) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      p[c] = 3.0 * ((double)(s >> 11) / 9007199254740992.0) - 1.0;
    }
    double q[3];
    bm_tri_region r;
    int idx;
    const double d = sqrt(bm_triangle_closest(p, u, q, &r, &idx));
    double best = INFINITY;
    for (int i = 0; i <= G; ++i)
      for (int j = 0; i + j <= G; ++j) {
        const double a = (double)i / G, b = (double)j / G;
        double x2 = 0.0;
        for (int c = 0; c < 3; ++c) {
          const double x = (1 - a - b) * u[0][c] + a * u[1][c] + b * u[2][c] - p[c];
          x2 += x * x;
        }
        if (x2 < best) best = x2;
      }
    best = sqrt(best);
    below += d <= best + 1e-12;
    close += best - d <= 0.01; /* the grid's points lie within 1.5 / 300 of any point */
  }
  printf("  500 random points: exact <= sampled %d, within 0.01 of it %d\n", below, close);
  CHECK(below == 500 && close == 500);
}

/* A triangle's other side out: two corners swapped. */
static void turn(double t[3][3]) {
  double keep[3];
  memcpy(keep, t[1], sizeof keep);
  memcpy(t[1], t[2], sizeof keep);
  memcpy(t[2], keep, sizeof keep);
}

/* The topology check: the closed cube is closed with volume 1 mm3 x 1000;
 * without a triangle it has 3 open edges, around the hole; with one triangle
 * turned, 3 flipped edges, all its own; turned whole, inside out; with a fin on one edge,
 * a non-manifold edge. */
static void test_topology(void) {
  printf("mesh topology\n");
  bm_mesh m = {12, malloc(sizeof *m.v * 13), 0};
  memcpy(m.v, cube, sizeof cube);
  bm_mesh_topology t;
  bm_error err = {0};
  CHECK(bm_mesh_topology_check(&m, &t, &err) == BM_OK);
  printf("  cube: closed %d, volume %g, inside out %d\n", t.closed, t.volume_m3, t.inside_out);
  CHECK(t.closed && !t.inside_out && fabs(t.volume_m3 - 1.0) < 1e-12 && t.first_bad_triangle == -1);
  m.n_tri = 11; /* the last triangle gone */
  bm_mesh_topology_check(&m, &t, &err);
  printf("  without triangle 12: open edges %d, first bad triangle %d\n", t.open_edges, t.first_bad_triangle);
  CHECK(!t.closed && t.open_edges == 3 && t.first_bad_triangle == 2); /* the hole's first neighbour */
  m.n_tri = 12;
  turn(m.v[4]); /* triangle 5 turned */
  bm_mesh_topology_check(&m, &t, &err);
  printf("  triangle 5 turned: flipped edges %d, first bad triangle %d\n", t.flipped_edges, t.first_bad_triangle);
  CHECK(!t.closed && t.flipped_edges == 3 && t.first_bad_triangle == 4);
  memcpy(m.v, cube, sizeof cube);
  for (int k = 0; k < 12; ++k) turn(m.v[k]); /* all turned: inside out */
  bm_mesh_topology_check(&m, &t, &err);
  printf("  all turned: closed %d, volume %g, inside out %d\n", t.closed, t.volume_m3, t.inside_out);
  CHECK(t.closed && t.inside_out && fabs(t.volume_m3 + 1.0) < 1e-12);
  memcpy(m.v, cube, sizeof cube);
  const double fin[3][3] = {{0, 0, 0}, {1, 0, 0}, {0.5, -1, 0}}; /* on the edge (0,0,0)-(1,0,0) */
  memcpy(m.v[12], fin, sizeof fin);
  m.n_tri = 13;
  bm_mesh_topology_check(&m, &t, &err);
  printf("  a fin on an edge: non-manifold edges %d, open edges %d\n", t.nonmanifold_edges, t.open_edges);
  CHECK(!t.closed && t.nonmanifold_edges == 1 && t.open_edges == 2);
  bm_mesh_free(&m);
}

int main(void) {
  test_closest();
  test_topology();
  snprintf(dir, sizeof dir, "/tmp/test_stl.XXXXXX");
  if (!mkdtemp(dir)) return 1;

  /* a 10 mm cube, read in mm: area 600 mm2, volume 1000 mm3 */
  write_ascii(in_dir("cube.stl"), 10.0);
  write_binary(in_dir("cube_bin.stl"), 10.0, 12);
  bm_mesh a, b;
  bm_error err = {0};
  CHECK(bm_mesh_read_stl(in_dir("cube.stl"), 1e-3, &a, &err) == BM_OK);
  CHECK(bm_mesh_read_stl(in_dir("cube_bin.stl"), 1e-3, &b, &err) == BM_OK);
  printf("ASCII: %d triangles (binary %d); binary: %d triangles (binary %d)\n", a.n_tri, a.binary,
         b.n_tri, b.binary);
  CHECK(a.n_tri == 12 && !a.binary && b.n_tri == 12 && b.binary);
  double area, volume;
  measure(&a, &area, &volume);
  CHECK_REL(area, 6e-4, 1e-12);
  CHECK_REL(volume, 1e-6, 1e-12);
  double maxdiff = 0.0;
  for (int k = 0; k < 12 && b.n_tri == 12; ++k)
    for (int p = 0; p < 3; ++p)
      for (int c = 0; c < 3; ++c) maxdiff = fmax(maxdiff, fabs(a.v[k][p][c] - b.v[k][p][c]));
  printf("ASCII and binary vertices differ by at most %g m\n", maxdiff);
  CHECK(maxdiff <= 1e-9); /* binary holds floats: 10 mm to 1e-7 relative */
  double n[3];
  bm_mesh_triangle_area(&a, 0, n); /* the z = 0 face points down, out of the cube */
  CHECK(fabs(n[0]) < 1e-12 && fabs(n[1]) < 1e-12 && fabs(n[2] + 1.0) < 1e-12);
  bm_mesh_free(&a);
  bm_mesh_free(&b);

  printf("bad files\n");
  FILE *f = fopen(in_dir("bad_vertex.stl"), "w");
  fprintf(f, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertx 1 0 0\nvertex 0 1 0\n"
             "endloop\nendfacet\nendsolid x\n");
  fclose(f);
  expect_error(in_dir("bad_vertex.stl"), BM_ERR_DATA, "bad_vertex.stl:5: ASCII STL: 'vertx' where 'vertex' belongs");
  f = fopen(in_dir("bad_number.stl"), "w");
  fprintf(f, "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 nan 0\n");
  fclose(f);
  expect_error(in_dir("bad_number.stl"), BM_ERR_DATA, "bad_number.stl:5: ASCII STL: 'nan' is not a finite number");
  f = fopen(in_dir("cut.stl"), "w");
  fprintf(f, "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n");
  fclose(f);
  expect_error(in_dir("cut.stl"), BM_ERR_DATA, "cut.stl:4: ASCII STL: the file ends where 'vertex' belongs");
  f = fopen(in_dir("empty.stl"), "w");
  fprintf(f, "solid nothing\nendsolid nothing\n");
  fclose(f);
  expect_error(in_dir("empty.stl"), BM_ERR_DATA, "empty.stl: STL: no triangle");
  /* a binary file cut short: its size does not match its count */
  write_binary(in_dir("short.stl"), 10.0, 11);
  expect_error(in_dir("short.stl"), BM_ERR_DATA,
               "short.stl: binary STL: its header counts 12 triangles (684 bytes), the file has 634");
  expect_error(in_dir("missing.stl"), BM_ERR_IO, "missing.stl: cannot read");

  const char *files[] = {"cube.stl", "cube_bin.stl", "bad_vertex.stl", "bad_number.stl", "cut.stl",
                         "empty.stl", "short.stl"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) remove(in_dir(files[i]));
  rmdir(dir);

  return check_summary("test_stl");
}
