/* STL meshes: the ASCII and binary readers (stl.h). */
#include "mill/stl.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

void bm_mesh_free(bm_mesh *mesh) {
  if (!mesh) return;
  free(mesh->v);
  memset(mesh, 0, sizeof *mesh);
}

static int grow(bm_mesh *m, int *cap) {
  if (m->n_tri < *cap) return 0;
  const int c = *cap ? 2 * *cap : 256;
  void *q = realloc(m->v, sizeof *m->v * (size_t)c);
  if (!q) return -1;
  m->v = q;
  *cap = c;
  return 0;
}

/* Little-endian float and uint32 from bytes, whatever the host's order. */
static float le_float(const unsigned char *b) {
  const uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}
static uint32_t le_u32(const unsigned char *b) {
  return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static bm_error_code read_binary(FILE *f, const char *path, uint32_t n, double scale, bm_mesh *m,
                                 bm_error *err) {
  m->v = malloc(sizeof *m->v * (size_t)(n ? n : 1));
  if (!m->v) return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory for %u triangles", path, n);
  m->binary = 1;
  unsigned char rec[50];
  for (uint32_t k = 0; k < n; ++k) {
    if (fread(rec, 1, sizeof rec, f) != sizeof rec)
      return bm_error_set(err, BM_ERR_DATA, "%s: binary STL: triangle %u of %u: the file ends", path,
                          k + 1, n);
    for (int p = 0; p < 3; ++p)
      for (int c = 0; c < 3; ++c) {
        const double x = le_float(rec + 12 + 12 * p + 4 * c);
        if (!isfinite(x))
          return bm_error_set(err, BM_ERR_DATA, "%s: binary STL: triangle %u: vertex %d: a coordinate "
                              "that is not a finite number", path, k + 1, p + 1);
        m->v[k][p][c] = scale * x;
      }
    m->n_tri++;
  }
  return BM_OK;
}

/* The next whitespace-separated word of an ASCII STL, with its line; 0 at the end. */
typedef struct words {
  FILE *f;
  int line;
  char w[128];
} words;

static int next_word(words *s) {
  int c;
  while ((c = fgetc(s->f)) != EOF && isspace(c))
    if (c == '\n') s->line++;
  if (c == EOF) return 0;
  size_t n = 0;
  do {
    if (n + 1 < sizeof s->w) s->w[n++] = (char)c;
  } while ((c = fgetc(s->f)) != EOF && !isspace(c));
  if (c == '\n') ungetc(c, s->f);
  s->w[n] = '\0';
  return 1;
}

static bm_error_code expect(words *s, const char *path, const char *want, bm_error *err) {
  const int line = s->line;
  if (!next_word(s))
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: ASCII STL: the file ends where '%s' belongs", path,
                        line, want);
  if (strcmp(s->w, want))
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: ASCII STL: '%s' where '%s' belongs", path, s->line,
                        s->w, want);
  return BM_OK;
}

static bm_error_code number(words *s, const char *path, double *x, bm_error *err) {
  const int line = s->line;
  if (!next_word(s))
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: ASCII STL: the file ends where a number belongs",
                        path, line);
  char *end;
  errno = 0;
  *x = strtod(s->w, &end);
  if (*end || end == s->w || !isfinite(*x))
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: ASCII STL: '%s' is not a finite number", path,
                        s->line, s->w);
  return BM_OK;
}

static bm_error_code read_ascii(FILE *f, const char *path, double scale, bm_mesh *m, bm_error *err) {
  words s = {f, 1, ""};
  bm_error_code rc = expect(&s, path, "solid", err);
  if (rc) return rc;
  /* the solid's name: the rest of its line */
  int c;
  while ((c = fgetc(f)) != EOF && c != '\n') {}
  if (c == '\n') s.line++;
  int cap = 0;
  for (;;) {
    const int line = s.line;
    if (!next_word(&s))
      return bm_error_set(err, BM_ERR_DATA, "%s:%d: ASCII STL: the file ends before 'endsolid'", path,
                          line);
    if (!strcmp(s.w, "endsolid")) break;
    if (strcmp(s.w, "facet"))
      return bm_error_set(err, BM_ERR_DATA, "%s:%d: ASCII STL: '%s' where 'facet' or 'endsolid' belongs",
                          path, s.line, s.w);
    double ignore;
    if ((rc = expect(&s, path, "normal", err))) return rc;
    for (int k = 0; k < 3; ++k)
      if ((rc = number(&s, path, &ignore, err))) return rc;
    if ((rc = expect(&s, path, "outer", err)) || (rc = expect(&s, path, "loop", err))) return rc;
    if (grow(m, &cap)) return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
    for (int p = 0; p < 3; ++p) {
      if ((rc = expect(&s, path, "vertex", err))) return rc;
      for (int k = 0; k < 3; ++k) {
        double x;
        if ((rc = number(&s, path, &x, err))) return rc;
        m->v[m->n_tri][p][k] = scale * x;
      }
    }
    if ((rc = expect(&s, path, "endloop", err)) || (rc = expect(&s, path, "endfacet", err))) return rc;
    m->n_tri++;
  }
  return BM_OK;
}

bm_error_code bm_mesh_read_stl(const char *path, double scale, bm_mesh *mesh, bm_error *err) {
  memset(mesh, 0, sizeof *mesh);
  FILE *f = fopen(path, "rb");
  if (!f) return bm_error_set(err, BM_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
  unsigned char head[84];
  const size_t got = fread(head, 1, sizeof head, f);
  long size = -1;
  if (!fseek(f, 0, SEEK_END)) size = ftell(f);
  bm_error_code rc;
  const uint32_t n = got == sizeof head ? le_u32(head + 80) : 0;
  /* binary: the size fits the count; a header with a NUL byte or without
   * "solid" is binary too, and then a size that does not fit is an error */
  const int looks_binary = got == sizeof head && (memchr(head, 0, sizeof head) || memcmp(head, "solid", 5));
  if (got == sizeof head && size == 84 + 50 * (long)n) {
    fseek(f, 84, SEEK_SET);
    rc = read_binary(f, path, n, scale, mesh, err);
  } else if (looks_binary) {
    rc = bm_error_set(err, BM_ERR_DATA, "%s: binary STL: its header counts %u triangles (%ld bytes), "
                      "the file has %ld", path, n, 84 + 50 * (long)n, size);
  } else {
    rewind(f);
    rc = read_ascii(f, path, scale, mesh, err);
  }
  fclose(f);
  if (!rc && mesh->n_tri == 0) rc = bm_error_set(err, BM_ERR_DATA, "%s: STL: no triangle", path);
  if (rc) bm_mesh_free(mesh);
  return rc;
}

double bm_mesh_triangle_area(const bm_mesh *mesh, int k, double normal[3]) {
  double(*t)[3] = mesh->v[k];
  double a[3], b[3], n[3];
  for (int c = 0; c < 3; ++c) {
    a[c] = t[1][c] - t[0][c];
    b[c] = t[2][c] - t[0][c];
  }
  n[0] = a[1] * b[2] - a[2] * b[1];
  n[1] = a[2] * b[0] - a[0] * b[2];
  n[2] = a[0] * b[1] - a[1] * b[0];
  const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int c = 0; c < 3; ++c) normal[c] = len > 0.0 ? n[c] / len : 0.0;
  return 0.5 * len;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* q = a + s (b - a), in region r number i; returns |p - q|^2. */
static double found(const double p[3], const double a[3], const double b[3], double s,
                    bm_tri_region r, int i, double q[3], bm_tri_region *region, int *index) {
  double d2 = 0.0;
  for (int c = 0; c < 3; ++c) {
    q[c] = a[c] + s * (b[c] - a[c]);
    d2 += (p[c] - q[c]) * (p[c] - q[c]);
  }
  *region = r;
  *index = i;
  return d2;
}

double bm_triangle_closest(const double p[3], const double t[3][3], double q[3], bm_tri_region *region,
                           int *index) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  for (int c = 0; c < 3; ++c) {
    ab[c] = t[1][c] - t[0][c];
    ac[c] = t[2][c] - t[0][c];
    ap[c] = p[c] - t[0][c];
    bp[c] = p[c] - t[1][c];
    cp[c] = p[c] - t[2][c];
  }
  const double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return found(p, t[0], t[0], 0.0, BM_TRI_VERTEX, 0, q, region, index);
  const double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return found(p, t[1], t[1], 0.0, BM_TRI_VERTEX, 1, q, region, index);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return found(p, t[0], t[1], d1 / (d1 - d3), BM_TRI_EDGE, 0, q, region, index);
  const double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return found(p, t[2], t[2], 0.0, BM_TRI_VERTEX, 2, q, region, index);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return found(p, t[0], t[2], d2 / (d2 - d6), BM_TRI_EDGE, 2, q, region, index);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return found(p, t[1], t[2], (d4 - d3) / ((d4 - d3) + (d5 - d6)), BM_TRI_EDGE, 1, q, region, index);
  const double den = 1.0 / (va + vb + vc), v = vb * den, w = vc * den;
  double f[3];
  for (int c = 0; c < 3; ++c) f[c] = t[0][c] + v * ab[c] + w * ac[c];
  return found(p, f, f, 0.0, BM_TRI_FACE, 0, q, region, index);
}

/* ---- topology ---- */

typedef struct vkey { double x[3]; int slot; } vkey; /* slot = 3 k + corner */
typedef struct ekey { int a, b, tri, forward; } ekey;  /* a < b; forward: a -> b in the triangle */

static int vkey_cmp(const void *pa, const void *pb) {
  const vkey *a = pa, *b = pb;
  for (int c = 0; c < 3; ++c)
    if (a->x[c] != b->x[c]) return a->x[c] < b->x[c] ? -1 : 1;
  return 0;
}

static int ekey_cmp(const void *pa, const void *pb) {
  const ekey *a = pa, *b = pb;
  if (a->a != b->a) return a->a < b->a ? -1 : 1;
  if (a->b != b->b) return a->b < b->b ? -1 : 1;
  return a->tri < b->tri ? -1 : a->tri > b->tri;
}

/* Vertex ids by equal coordinates, ascending in coordinate order; vk is
 * scratch of 3 n. Returns the count. */
static int weld(const bm_mesh *mesh, vkey *vk, int *id) {
  const int n = mesh->n_tri;
  for (int k = 0; k < n; ++k)
    for (int p = 0; p < 3; ++p) {
      memcpy(vk[3 * k + p].x, mesh->v[k][p], sizeof vk[0].x);
      vk[3 * k + p].slot = 3 * k + p;
    }
  qsort(vk, (size_t)(3 * n), sizeof *vk, vkey_cmp);
  int next = -1;
  for (int i = 0; i < 3 * n; ++i) {
    if (i == 0 || vkey_cmp(&vk[i - 1], &vk[i])) next++;
    id[vk[i].slot] = next;
  }
  return next + 1;
}

int bm_mesh_weld(const bm_mesh *mesh, int *id) {
  vkey *vk = malloc(sizeof *vk * (size_t)(3 * mesh->n_tri + 1));
  if (!vk) return -1;
  const int n = weld(mesh, vk, id);
  free(vk);
  return n;
}

bm_error_code bm_mesh_topology_check(const bm_mesh *mesh, bm_mesh_topology *topo, bm_error *err) {
  memset(topo, 0, sizeof *topo);
  topo->first_bad_triangle = -1;
  const int n = mesh->n_tri;
  vkey *vk = malloc(sizeof *vk * (size_t)(3 * n + 1));
  int *id = malloc(sizeof *id * (size_t)(3 * n + 1));
  ekey *ek = malloc(sizeof *ek * (size_t)(3 * n + 1));
  if (!vk || !id || !ek) {
    free(vk), free(id), free(ek);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory (mesh check, %d triangles)", n);
  }
  weld(mesh, vk, id);
  for (int k = 0; k < n; ++k)
    for (int p = 0; p < 3; ++p) {
      const int u = id[3 * k + p], w = id[3 * k + (p + 1) % 3];
      ek[3 * k + p] = (ekey){u < w ? u : w, u < w ? w : u, k, u < w};
    }
  qsort(ek, (size_t)(3 * n), sizeof *ek, ekey_cmp);
  memset(id, 0, sizeof *id * (size_t)n);
  for (int i = 0; i < 3 * n;) {
    int j = i;
    while (j < 3 * n && ek[j].a == ek[i].a && ek[j].b == ek[i].b) ++j;
    const int uses = j - i;
    int bad = 0;
    if (uses == 1) topo->open_edges++, bad = 1;
    else if (uses > 2) topo->nonmanifold_edges++, bad = 1;
    else if (ek[i].forward == ek[i + 1].forward) topo->flipped_edges++, bad = 1;
    if (bad)
      for (int q = i; q < j; ++q) id[ek[q].tri]++; /* id is free now: bad edges per triangle */
    i = j;
  }
  int most = 0;
  for (int k = 0; k < n; ++k)
    if (id[k] > most) most = id[k], topo->first_bad_triangle = k;
  double vol = 0.0;
  for (int k = 0; k < n; ++k) {
    double(*t)[3] = mesh->v[k];
    vol += (t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0]) +
            t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0])) / 6.0;
  }
  topo->volume_m3 = vol;
  topo->closed = !topo->open_edges && !topo->nonmanifold_edges && !topo->flipped_edges;
  topo->inside_out = topo->closed && vol < 0.0;
  free(vk), free(id), free(ek);
  return BM_OK;
}
