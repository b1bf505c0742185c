/* VTK XML writers (see beadmill/vtk.h): the XML head is printed first with
 * every array's offset already known (a block's base64 length depends only
 * on its byte count), then the blocks are streamed through a base64 encoder,
 * so no frame is ever held in memory whole. */
#include "beadmill/vtk.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/wholefile.h"
#include "version.h"

/* ------------------------------------------------------------- base64 */

static const char b64_alphabet[] =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/* n (1 .. 3) bytes into 4 characters, '=' for the missing ones. */
static void b64_group(const unsigned char *in, int n, char *out) {
  unsigned long g = (unsigned long)in[0] << 16;
  if (n > 1) g |= (unsigned long)in[1] << 8;
  if (n > 2) g |= in[2];
  out[0] = b64_alphabet[(g >> 18) & 63];
  out[1] = b64_alphabet[(g >> 12) & 63];
  out[2] = n > 1 ? b64_alphabet[(g >> 6) & 63] : '=';
  out[3] = n > 2 ? b64_alphabet[g & 63] : '=';
}

size_t bm_vtk_base64_length(size_t n) { return 4 * ((n + 2) / 3); }

size_t bm_vtk_base64(const void *in, size_t n, char *out) {
  const unsigned char *p = in;
  size_t k = 0;
  for (size_t i = 0; i < n; i += 3, k += 4) b64_group(p + i, n - i < 3 ? (int)(n - i) : 3, out + k);
  return k;
}

/* Streaming encoder: bytes go in one at a time, whole groups come out
 * through a buffer; b64_end pads the last group. */
typedef struct b64_stream {
  FILE *fp;
  unsigned char pend[3];
  int npend;
  size_t nout;
  int bad;
  char out[4096];
} b64_stream;

static void b64_flush(b64_stream *s) {
  if (s->nout && fwrite(s->out, 1, s->nout, s->fp) != s->nout) s->bad = 1;
  s->nout = 0;
}

static void b64_put(b64_stream *s, const unsigned char *bytes, int n) {
  for (int i = 0; i < n; ++i) {
    s->pend[s->npend++] = bytes[i];
    if (s->npend == 3) {
      b64_group(s->pend, 3, s->out + s->nout);
      s->nout += 4;
      s->npend = 0;
      if (s->nout == sizeof s->out) b64_flush(s);
    }
  }
}

static void b64_end(b64_stream *s) {
  if (s->npend) {
    b64_group(s->pend, s->npend, s->out + s->nout);
    s->nout += 4;
    s->npend = 0;
  }
  b64_flush(s);
}

/* ------------------------------------------------------------- arrays */

typedef enum vt_type { VT_FLOAT32, VT_INT32, VT_INT64 } vt_type;

static const char *const vt_name[] = {"Float32", "Int32", "Int64"};
static const int vt_size[] = {4, 4, 8};

/* Where an array's values come from, value k of n_values (components
 * flattened):
 *   SRC_F64   scale d[k]
 *   SRC_I32   i[k]
 *   SRC_RAMP  a + scale k       (vertex connectivity and offsets)
 *   SRC_NORM3 |d[3k .. 3k+2]|   (speed)
 * Values pass through double: exact for Int32 and for Int64 below 2^53. */
typedef enum src_kind { SRC_F64, SRC_I32, SRC_RAMP, SRC_NORM3 } src_kind;

typedef struct vt_array {
  const char *name;
  vt_type type;
  int ncomp;
  size_t n_values;
  src_kind src;
  const double *d;
  const int32_t *i;
  double a, scale;
} vt_array;

static double vt_value(const vt_array *arr, size_t k) {
  switch (arr->src) {
  case SRC_F64: return arr->scale * arr->d[k];
  case SRC_I32: return arr->i[k];
  case SRC_RAMP: return arr->a + arr->scale * (double)k;
  case SRC_NORM3: {
    const double *p = arr->d + 3 * k;
    return sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  }
  }
  return 0.0;
}

static size_t vt_bytes(const vt_array *arr) { return arr->n_values * (size_t)vt_size[arr->type]; }

/* Little-endian bytes whatever the host's order. */
static void le_bytes(uint64_t u, int size, unsigned char *out) {
  for (int b = 0; b < size; ++b) out[b] = (unsigned char)(u >> (8 * b));
}

static void vt_encode(const vt_array *arr, b64_stream *s) {
  unsigned char buf[8];
  le_bytes((uint64_t)vt_bytes(arr), 8, buf);
  b64_put(s, buf, 8);
  for (size_t k = 0; k < arr->n_values && !s->bad; ++k) {
    double v = vt_value(arr, k);
    uint64_t u;
    if (arr->type == VT_FLOAT32) {
      float f = (float)v;
      uint32_t u32;
      memcpy(&u32, &f, 4);
      u = u32;
    } else if (arr->type == VT_INT32) {
      u = (uint32_t)(int32_t)v;
    } else {
      u = (uint64_t)(int64_t)v;
    }
    le_bytes(u, vt_size[arr->type], buf);
    b64_put(s, buf, vt_size[arr->type]);
  }
  b64_end(s);
}

/* ------------------------------------------------------------- document */

/* A file being written: the head goes out through doc_printf, arrays are
 * declared with doc_array (printing their element) and encoded by doc_close. */
typedef struct vt_doc {
  const char *path;
  bm_whole_file wf; /* PATH.tmp, renamed into place by doc_close */
  FILE *fp;         /* wf.f */
  int bad;
  bm_error_code code; /* first failure other than a write error */
  vt_array *arrays;
  int n_arrays, cap_arrays;
  size_t offset; /* base64 characters of the arrays declared so far */
} vt_doc;

static bm_error_code doc_open(vt_doc *doc, const char *path, bm_error *err) {
  memset(doc, 0, sizeof *doc);
  doc->path = path;
  doc->fp = bm_whole_open(&doc->wf, path, "wb", err);
  return doc->fp ? BM_OK : BM_ERR_IO;
}

static void doc_printf(vt_doc *doc, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void doc_printf(vt_doc *doc, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (vfprintf(doc->fp, fmt, ap) < 0) doc->bad = 1;
  va_end(ap);
}

/* s with & < > " escaped, for attribute values. */
static void doc_escaped(vt_doc *doc, const char *s) {
  for (; *s; ++s) {
    const char *rep = NULL;
    switch (*s) {
    case '&': rep = "&amp;"; break;
    case '<': rep = "&lt;"; break;
    case '>': rep = "&gt;"; break;
    case '"': rep = "&quot;"; break;
    default: break;
    }
    if (rep ? fputs(rep, doc->fp) < 0 : fputc(*s, doc->fp) == EOF) doc->bad = 1;
  }
}

/* Declare an array and print its DataArray element at the given indent. */
static void doc_array(vt_doc *doc, int indent, const vt_array *arr) {
  if (doc->n_arrays == doc->cap_arrays) {
    int cap = doc->cap_arrays ? 2 * doc->cap_arrays : 16;
    vt_array *a = realloc(doc->arrays, (size_t)cap * sizeof *a);
    if (!a) {
      doc->code = BM_ERR_MEMORY;
      return;
    }
    doc->arrays = a;
    doc->cap_arrays = cap;
  }
  doc->arrays[doc->n_arrays++] = *arr;
  doc_printf(doc, "%*s<DataArray type=\"%s\" Name=\"", indent, "", vt_name[arr->type]);
  doc_escaped(doc, arr->name);
  doc_printf(doc, "\" NumberOfComponents=\"%d\" format=\"appended\" offset=\"%zu\"/>\n",
             arr->ncomp, doc->offset);
  doc->offset += bm_vtk_base64_length(8 + vt_bytes(arr));
}

static void doc_head(vt_doc *doc, const char *type) {
  doc_printf(doc,
             "<?xml version=\"1.0\"?>\n"
             "<!-- beadmill %s (%s) -->\n"
             "<VTKFile type=\"%s\" version=\"1.0\" byte_order=\"LittleEndian\" "
             "header_type=\"UInt64\">\n",
             BM_VERSION_STRING, BM_GIT_HASH_STRING, type);
}

/* Finish: appended data (when any array was declared), close, rename into
 * place (core/wholefile.h); on any failure the temporary file is removed. */
static bm_error_code doc_close(vt_doc *doc, const char *tail, bm_error *err) {
  doc_printf(doc, "%s", tail);
  if (doc->n_arrays && !doc->code) {
    doc_printf(doc, "  <AppendedData encoding=\"base64\">\n   _");
    b64_stream s = {.fp = doc->fp};
    for (int a = 0; a < doc->n_arrays && !s.bad; ++a) vt_encode(&doc->arrays[a], &s);
    doc->bad |= s.bad;
    doc_printf(doc, "\n  </AppendedData>\n");
  }
  doc_printf(doc, "</VTKFile>\n");
  bm_error_code rc = BM_OK;
  if (doc->code) { /* the file is incomplete: removed, and the message says why */
    bm_whole_close(&doc->wf, 1, NULL);
    rc = bm_error_set(err, doc->code, "%s: out of memory", doc->path);
  } else if (bm_whole_close(&doc->wf, doc->bad, err)) {
    rc = BM_ERR_IO;
  }
  free(doc->arrays);
  return rc;
}

static vt_array f64_array(const char *name, int ncomp, size_t n_values, const double *d,
                          double scale) {
  return (vt_array){.name = name, .type = VT_FLOAT32, .ncomp = ncomp, .n_values = n_values,
                    .src = SRC_F64, .d = d, .scale = scale};
}

static vt_array ramp_array(const char *name, size_t n_values, double a, double step) {
  return (vt_array){.name = name, .type = VT_INT64, .ncomp = 1, .n_values = n_values,
                    .src = SRC_RAMP, .a = a, .scale = step};
}

/* ------------------------------------------------------------- writers */

#define EMPTY_POLY_CELLS "NumberOfLines=\"0\" NumberOfStrips=\"0\""

bm_error_code bm_vtk_write_beads(const char *path, const bm_vtk_beads *b, bm_error *err) {
  if (!path) return bm_error_set(err, BM_ERR_ARGUMENT, "bm_vtk_write_beads: no path");
  if (!b || b->n < 0)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: %s", path, b ? "negative bead count" : "no beads");
  if (b->n > 0 && (!b->x || !b->v || !b->w || !b->radius || !b->id))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: missing bead arrays", path);
  size_t n = (size_t)b->n;
  vt_doc doc;
  bm_error_code rc = doc_open(&doc, path, err);
  if (rc) return rc;
  doc_head(&doc, "PolyData");
  doc_printf(&doc,
             "  <PolyData>\n"
             "    <Piece NumberOfPoints=\"%d\" NumberOfVerts=\"%d\" " EMPTY_POLY_CELLS
             " NumberOfPolys=\"0\">\n"
             "      <Points>\n",
             b->n, b->n);
  vt_array pts = f64_array("Points", 3, 3 * n, b->x, 1.0);
  doc_array(&doc, 8, &pts);
  doc_printf(&doc, "      </Points>\n      <Verts>\n");
  vt_array conn = ramp_array("connectivity", n, 0.0, 1.0);
  vt_array offs = ramp_array("offsets", n, 1.0, 1.0);
  doc_array(&doc, 8, &conn);
  doc_array(&doc, 8, &offs);
  doc_printf(&doc, "      </Verts>\n"
                   "      <PointData Scalars=\"speed\" Vectors=\"velocity\">\n");
  vt_array vel = f64_array("velocity", 3, 3 * n, b->v, 1.0);
  vt_array speed = {.name = "speed", .type = VT_FLOAT32, .ncomp = 1, .n_values = n,
                    .src = SRC_NORM3, .d = b->v};
  vt_array omega = f64_array("angular_velocity", 3, 3 * n, b->w, 1.0);
  vt_array diam = f64_array("diameter", 1, n, b->radius, 2.0);
  vt_array id = {.name = "id", .type = VT_INT32, .ncomp = 1, .n_values = n, .src = SRC_I32,
                 .i = b->id};
  doc_array(&doc, 8, &vel);
  doc_array(&doc, 8, &speed);
  doc_array(&doc, 8, &omega);
  doc_array(&doc, 8, &diam);
  doc_array(&doc, 8, &id);
  if (b->impact_energy) {
    vt_array e = f64_array("impact_energy", 1, n, b->impact_energy, 1.0);
    doc_array(&doc, 8, &e);
  }
  return doc_close(&doc, "      </PointData>\n    </Piece>\n  </PolyData>\n", err);
}

bm_error_code bm_vtk_write_surface(const char *path, const bm_surface *s, bm_error *err) {
  if (!path) return bm_error_set(err, BM_ERR_ARGUMENT, "bm_vtk_write_surface: no path");
  if (!s || s->n_vertices < 0 || s->n_triangles < 0)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: %s", path, s ? "negative count" : "no surface");
  if ((s->n_vertices > 0 && !s->vertices) ||
      (s->n_triangles > 0 && (!s->triangles || !s->part)))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: missing surface arrays", path);
  size_t nt = (size_t)s->n_triangles;
  for (size_t k = 0; k < 3 * nt; ++k)
    if (s->triangles[k] < 0 || s->triangles[k] >= s->n_vertices)
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: triangle %zu has vertex %d of %d", path,
                          k / 3, (int)s->triangles[k], s->n_vertices);
  vt_doc doc;
  bm_error_code rc = doc_open(&doc, path, err);
  if (rc) return rc;
  doc_head(&doc, "PolyData");
  doc_printf(&doc,
             "  <PolyData>\n"
             "    <Piece NumberOfPoints=\"%d\" NumberOfVerts=\"0\" " EMPTY_POLY_CELLS
             " NumberOfPolys=\"%d\">\n"
             "      <Points>\n",
             s->n_vertices, s->n_triangles);
  vt_array pts = f64_array("Points", 3, 3 * (size_t)s->n_vertices, s->vertices, 1.0);
  doc_array(&doc, 8, &pts);
  doc_printf(&doc, "      </Points>\n      <Polys>\n");
  vt_array conn = {.name = "connectivity", .type = VT_INT64, .ncomp = 1, .n_values = 3 * nt,
                   .src = SRC_I32, .i = s->triangles};
  vt_array offs = ramp_array("offsets", nt, 3.0, 3.0);
  doc_array(&doc, 8, &conn);
  doc_array(&doc, 8, &offs);
  doc_printf(&doc, "      </Polys>\n      <CellData Scalars=\"part\">\n");
  vt_array part = {.name = "part", .type = VT_INT32, .ncomp = 1, .n_values = nt, .src = SRC_I32,
                   .i = s->part};
  doc_array(&doc, 8, &part);
  return doc_close(&doc, "      </CellData>\n    </Piece>\n  </PolyData>\n", err);
}

/* Keeps every count (and 9 components of it) far inside size_t and int64. */
#define MAX_GRID_CELLS 1000000000LL

bm_error_code bm_vtk_write_grid(const char *path, const int dims[3], const double *points,
                                int n_fields, const char *const *names, const int *components,
                                const double *const *data, bm_error *err) {
  if (!path) return bm_error_set(err, BM_ERR_ARGUMENT, "bm_vtk_write_grid: no path");
  if (!dims || !points)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: no %s", path, dims ? "points" : "dims");
  long long cells = 1, npts = 1;
  for (int d = 0; d < 3; ++d) {
    if (dims[d] < 1 || dims[d] > MAX_GRID_CELLS)
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: dims[%d] = %d, want >= 1", path, d, dims[d]);
    cells *= dims[d];
    npts *= dims[d] + 1LL;
    if (npts > 8 * MAX_GRID_CELLS)
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: grid too large", path);
  }
  if (n_fields < 0 || (n_fields > 0 && (!names || !components || !data)))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: bad field list (n_fields %d)", path, n_fields);
  for (int f = 0; f < n_fields; ++f) {
    if (!names[f] || !names[f][0] || !data[f])
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: field %d has no %s", path, f,
                          data[f] ? "name" : "data");
    if (components[f] < 1 || components[f] > 9)
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: field %s has %d components, want 1 .. 9",
                          path, names[f], components[f]);
  }
  vt_doc doc;
  bm_error_code rc = doc_open(&doc, path, err);
  if (rc) return rc;
  doc_head(&doc, "StructuredGrid");
  doc_printf(&doc,
             "  <StructuredGrid WholeExtent=\"0 %d 0 %d 0 %d\">\n"
             "    <Piece Extent=\"0 %d 0 %d 0 %d\">\n"
             "      <Points>\n",
             dims[0], dims[1], dims[2], dims[0], dims[1], dims[2]);
  vt_array pts = f64_array("Points", 3, 3 * (size_t)npts, points, 1.0);
  doc_array(&doc, 8, &pts);
  doc_printf(&doc, "      </Points>\n      <CellData>\n");
  for (int f = 0; f < n_fields; ++f) {
    vt_array a = f64_array(names[f], components[f], (size_t)cells * (size_t)components[f],
                           data[f], 1.0);
    doc_array(&doc, 8, &a);
  }
  return doc_close(&doc, "      </CellData>\n    </Piece>\n  </StructuredGrid>\n", err);
}

bm_error_code bm_vtk_write_pvd(const char *path, int n, const double *times, const int *parts,
                               const char *const *files, bm_error *err) {
  if (!path) return bm_error_set(err, BM_ERR_ARGUMENT, "bm_vtk_write_pvd: no path");
  if (n < 0 || (n > 0 && (!times || !parts || !files)))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: bad dataset list (n %d)", path, n);
  for (int k = 0; k < n; ++k)
    if (!isfinite(times[k]) || !files[k] || !files[k][0])
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: dataset %d has %s", path, k,
                          isfinite(times[k]) ? "no file" : "a non-finite time");
  vt_doc doc;
  bm_error_code rc = doc_open(&doc, path, err);
  if (rc) return rc;
  doc_head(&doc, "Collection");
  doc_printf(&doc, "  <Collection>\n");
  for (int k = 0; k < n; ++k) {
    doc_printf(&doc, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"%d\" file=\"", times[k],
               parts[k]);
    doc_escaped(&doc, files[k]);
    doc_printf(&doc, "\"/>\n");
  }
  return doc_close(&doc, "  </Collection>\n", err);
}
