/* VTK XML writers (see beadmill/vtk.h). Each array is compressed as it is
 * declared, block by block (only the compressed bytes are kept), so its
 * offset is known when its DataArray element is printed; the appended data
 * then goes out in one pass after the XML head. */
#include "beadmill/vtk.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "core/error.h"
#include "core/wholefile.h"
#include "version.h"

/* zlib's default: level 9 makes a bead frame 1 % smaller in twice the time. */
#define ZLIB_LEVEL 6

/* ------------------------------------------------------------- arrays */

typedef enum vt_type { VT_FLOAT32, VT_INT32, VT_INT64 } vt_type;

static const char *const vt_name[] = {"Float32", "Int32", "Int64"};
static const int vt_size[] = {4, 4, 8};

/* Where an array's values come from, value k of n_values (components
 * flattened):
 *   SRC_F64   scale d[k]
 *   SRC_I32   i[k]
 *   SRC_U8    u8[k]             (material indices)
 *   SRC_RAMP  a + scale k       (cell connectivity and offsets)
 * Values pass through double: exact for Int32 and for Int64 below 2^53. */
typedef enum src_kind { SRC_F64, SRC_I32, SRC_U8, SRC_RAMP } src_kind;

typedef struct vt_array {
  const char *name;
  vt_type type;
  int ncomp;
  size_t n_values;
  src_kind src;
  const double *d;
  const int32_t *i;
  const uint8_t *u8;
  double a, scale;
  int bits; /* Float32 rounded to this many significant bits (f32_round); 0: all 24 */
} vt_array;

static double vt_value(const vt_array *arr, size_t k) {
  switch (arr->src) {
  case SRC_F64: return arr->scale * arr->d[k];
  case SRC_I32: return arr->i[k];
  case SRC_U8: return arr->u8[k];
  case SRC_RAMP: return arr->a + arr->scale * (double)k;
  }
  return 0.0;
}

static size_t vt_bytes(const vt_array *arr) { return arr->n_values * (size_t)vt_size[arr->type]; }

/* Little-endian bytes whatever the host's order. */
static void le_bytes(uint64_t u, int size, unsigned char *out) {
  for (int b = 0; b < size; ++b) out[b] = (unsigned char)(u >> (8 * b));
}

/* A Float32's bits rounded to `bits` significant bits (1 .. 23), to nearest
 * (ties to even): the low 24 - bits mantissa bits become 0, which zlib then
 * squeezes out; the relative error is at most 2^-bits. A carry into the
 * exponent is the right result (the next power of two); Inf and NaN are kept
 * as they are. */
static uint32_t f32_round(uint32_t u, int bits) {
  if ((u & 0x7f800000u) == 0x7f800000u) return u;
  const int drop = 24 - bits;
  const uint32_t half = 1u << (drop - 1);
  u += (half - 1u) + ((u >> drop) & 1u);
  return u & ~((half << 1) - 1u);
}

/* Value k's little-endian bytes (vt_size of the type). */
static void vt_put(const vt_array *arr, size_t k, unsigned char *out) {
  double v = vt_value(arr, k);
  uint64_t u;
  if (arr->type == VT_FLOAT32) {
    float f = (float)v;
    uint32_t u32;
    memcpy(&u32, &f, 4);
    u = arr->bits ? f32_round(u32, arr->bits) : u32;
  } else if (arr->type == VT_INT32) {
    u = (uint32_t)(int32_t)v;
  } else {
    u = (uint64_t)(int64_t)v;
  }
  le_bytes(u, vt_size[arr->type], out);
}

/* An array's appended block: VTK's compression header (UInt64 each: the
 * number of blocks, BM_VTK_BLOCK_BYTES, the size of a partial last block or
 * 0, then every block's compressed size) and the zlib streams of its
 * blocks. */
typedef struct vt_block {
  unsigned char *bytes;
  size_t size;
} vt_block;

/* 0, or -1 when out of memory. */
static int vt_compress(const vt_array *arr, vt_block *out) {
  const size_t nbytes = vt_bytes(arr), block = BM_VTK_BLOCK_BYTES;
  const size_t nblocks = (nbytes + block - 1) / block, head = 8 * (3 + nblocks);
  const size_t bound = compressBound((uLong)block);
  unsigned char *raw = malloc(block), *z = malloc(head + nblocks * bound);
  if (!raw || !z) {
    free(raw);
    free(z);
    return -1;
  }
  le_bytes(nblocks, 8, z);
  le_bytes(block, 8, z + 8);
  le_bytes(nbytes % block, 8, z + 16);
  const int size = vt_size[arr->type];
  const size_t per_block = block / (size_t)size; /* 4 and 8 divide the block */
  size_t pos = head;
  for (size_t b = 0; b < nblocks; ++b) {
    const size_t k0 = b * per_block;
    const size_t k1 = k0 + per_block < arr->n_values ? k0 + per_block : arr->n_values;
    for (size_t k = k0; k < k1; ++k) vt_put(arr, k, raw + (k - k0) * (size_t)size);
    uLongf zlen = (uLongf)bound;
    if (compress2(z + pos, &zlen, raw, (uLong)((k1 - k0) * (size_t)size), ZLIB_LEVEL) != Z_OK) {
      free(raw);
      free(z);
      return -1; /* only Z_MEM_ERROR can happen with a full bound */
    }
    le_bytes(zlen, 8, z + 24 + 8 * b);
    pos += zlen;
  }
  free(raw);
  unsigned char *shrunk = realloc(z, pos ? pos : 1);
  out->bytes = shrunk ? shrunk : z;
  out->size = pos;
  return 0;
}

/* ------------------------------------------------------------- document */

/* A file being written: the head goes out through doc_printf, arrays are
 * compressed by doc_array (printing their element) and written by
 * doc_close. */
typedef struct vt_doc {
  const char *path;
  bm_whole_file wf; /* PATH.tmp, renamed into place by doc_close */
  FILE *fp;         /* wf.f */
  int bad;
  bm_error_code code; /* first failure other than a write error */
  vt_block *blocks;
  int n_blocks, cap_blocks;
  size_t offset; /* bytes of the blocks so far */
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

/* Compress an array and print its DataArray element at the given indent. */
static void doc_array(vt_doc *doc, int indent, const vt_array *arr) {
  if (doc->code) return;
  if (doc->n_blocks == doc->cap_blocks) {
    int cap = doc->cap_blocks ? 2 * doc->cap_blocks : 16;
    vt_block *a = realloc(doc->blocks, (size_t)cap * sizeof *a);
    if (!a) {
      doc->code = BM_ERR_MEMORY;
      return;
    }
    doc->blocks = a;
    doc->cap_blocks = cap;
  }
  vt_block *blk = &doc->blocks[doc->n_blocks];
  if (vt_compress(arr, blk)) {
    doc->code = BM_ERR_MEMORY;
    return;
  }
  doc->n_blocks++;
  doc_printf(doc, "%*s<DataArray type=\"%s\" Name=\"", indent, "", vt_name[arr->type]);
  doc_escaped(doc, arr->name);
  doc_printf(doc, "\" NumberOfComponents=\"%d\" format=\"appended\" offset=\"%zu\"/>\n",
             arr->ncomp, doc->offset);
  doc->offset += blk->size;
}

/* Strings as an ASCII String array (each string's character codes, then 0:
 * VTK's XML form of a string array), e.g. the names of the material indices. */
static void doc_strings(vt_doc *doc, int indent, const char *name, int n, const char *const *s) {
  doc_printf(doc, "%*s<DataArray type=\"String\" Name=\"", indent, "");
  doc_escaped(doc, name);
  doc_printf(doc, "\" NumberOfTuples=\"%d\" format=\"ascii\">\n%*s", n, indent + 2, "");
  for (int k = 0; k < n; ++k) {
    for (const unsigned char *c = (const unsigned char *)s[k]; *c; ++c) doc_printf(doc, "%d ", *c);
    doc_printf(doc, "0%s", k + 1 < n ? " " : "");
  }
  doc_printf(doc, "\n%*s</DataArray>\n", indent, "");
}

/* The root element; compressed files name their compressor. */
static void doc_head(vt_doc *doc, const char *type, int compressed) {
  doc_printf(doc,
             "<?xml version=\"1.0\"?>\n"
             "<!-- beadmill %s (%s) -->\n"
             "<VTKFile type=\"%s\" version=\"1.0\" byte_order=\"LittleEndian\" "
             "header_type=\"UInt64\"%s>\n",
             BM_VERSION_STRING, BM_GIT_HASH_STRING, type,
             compressed ? " compressor=\"vtkZLibDataCompressor\"" : "");
}

/* Finish: appended data (when any array was declared), close, rename into
 * place (core/wholefile.h); on any failure the temporary file is removed. */
static bm_error_code doc_close(vt_doc *doc, const char *tail, bm_error *err) {
  doc_printf(doc, "%s", tail);
  if (doc->n_blocks && !doc->code) {
    doc_printf(doc, "  <AppendedData encoding=\"raw\">\n   _");
    for (int a = 0; a < doc->n_blocks && !doc->bad; ++a)
      if (doc->blocks[a].size &&
          fwrite(doc->blocks[a].bytes, 1, doc->blocks[a].size, doc->fp) != doc->blocks[a].size)
        doc->bad = 1;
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
  for (int a = 0; a < doc->n_blocks; ++a) free(doc->blocks[a].bytes);
  free(doc->blocks);
  return rc;
}

static vt_array f64_array(const char *name, int ncomp, size_t n_values, const double *d,
                          double scale) {
  return (vt_array){.name = name, .type = VT_FLOAT32, .ncomp = ncomp, .n_values = n_values,
                    .src = SRC_F64, .d = d, .scale = scale};
}

static vt_array ramp_array(const char *name, vt_type type, size_t n_values, double a,
                           double step) {
  return (vt_array){.name = name, .type = type, .ncomp = 1, .n_values = n_values,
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
  if (b->n_materials < 0 || (b->n_materials > 0 && !b->material_names))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: bad material names (%d)", path, b->n_materials);
  for (int k = 0; k < b->n_materials; ++k)
    if (!b->material_names[k])
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: material %d has no name", path, k);
  size_t n = (size_t)b->n;
  vt_doc doc;
  bm_error_code rc = doc_open(&doc, path, err);
  if (rc) return rc;
  doc_head(&doc, "PolyData", 1);
  doc_printf(&doc, "  <PolyData>\n");
  if (b->n_materials) {
    doc_printf(&doc, "    <FieldData>\n");
    doc_strings(&doc, 6, "material_names", b->n_materials, b->material_names);
    doc_printf(&doc, "    </FieldData>\n");
  }
  doc_printf(&doc,
             "    <Piece NumberOfPoints=\"%d\" NumberOfVerts=\"%d\" " EMPTY_POLY_CELLS
             " NumberOfPolys=\"0\">\n"
             "      <Points>\n",
             b->n, b->n);
  vt_array pts = f64_array("Points", 3, 3 * n, b->x, 1.0);
  pts.bits = BM_VTK_POSITION_BITS;
  doc_array(&doc, 8, &pts);
  doc_printf(&doc, "      </Points>\n      <Verts>\n");
  /* Int32: n <= INT_MAX, and a quarter of Int64's bytes before zlib. */
  vt_array conn = ramp_array("connectivity", VT_INT32, n, 0.0, 1.0);
  vt_array offs = ramp_array("offsets", VT_INT32, n, 1.0, 1.0);
  doc_array(&doc, 8, &conn);
  doc_array(&doc, 8, &offs);
  doc_printf(&doc, "      </Verts>\n"
                   "      <PointData Vectors=\"velocity\">\n");
  /* Rounded (BM_VTK_POSITION_BITS, BM_VTK_VECTOR_BITS): random low bits,
   * which zlib cannot compress, would make a third of the frame. */
  vt_array vel = f64_array("velocity", 3, 3 * n, b->v, 1.0);
  vt_array omega = f64_array("angular_velocity", 3, 3 * n, b->w, 1.0);
  vel.bits = omega.bits = BM_VTK_VECTOR_BITS;
  vt_array radius = f64_array("radius", 1, n, b->radius, 1.0);
  vt_array id = {.name = "id", .type = VT_INT32, .ncomp = 1, .n_values = n, .src = SRC_I32,
                 .i = b->id};
  doc_array(&doc, 8, &vel);
  doc_array(&doc, 8, &omega);
  doc_array(&doc, 8, &radius);
  doc_array(&doc, 8, &id);
  if (b->material) {
    vt_array m = {.name = "material", .type = VT_INT32, .ncomp = 1, .n_values = n, .src = SRC_U8,
                  .u8 = b->material};
    doc_array(&doc, 8, &m);
  }
  if (b->coordination) {
    vt_array c = {.name = "coordination", .type = VT_INT32, .ncomp = 1, .n_values = n,
                  .src = SRC_I32, .i = b->coordination};
    doc_array(&doc, 8, &c);
  }
  if (b->force) {
    vt_array f = f64_array("force", 3, 3 * n, b->force, 1.0);
    f.bits = BM_VTK_VECTOR_BITS;
    doc_array(&doc, 8, &f);
  }
  if (b->impact_energy) {
    vt_array e = f64_array("impact_energy", 1, n, b->impact_energy, 1.0);
    e.bits = BM_VTK_VECTOR_BITS;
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
  doc_head(&doc, "PolyData", 1);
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
  vt_array offs = ramp_array("offsets", VT_INT64, nt, 3.0, 3.0);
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
  doc_head(&doc, "StructuredGrid", 1);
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
  doc_head(&doc, "Collection", 0);
  doc_printf(&doc, "  <Collection>\n");
  for (int k = 0; k < n; ++k) {
    doc_printf(&doc, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"%d\" file=\"", times[k],
               parts[k]);
    doc_escaped(&doc, files[k]);
    doc_printf(&doc, "\"/>\n");
  }
  return doc_close(&doc, "  </Collection>\n", err);
}
