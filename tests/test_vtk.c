/* VTK XML writers: bead frames, a mill surface, a binned grid and a .pvd
 * collection are written into a temporary directory and read back by a
 * Python script (written there too): the XML head before the raw appended
 * data is parsed with a real XML parser (xml.etree.ElementTree), what
 * follows the data must be exactly its closing tags; it checks the root
 * (compressor, header type) and the counts, reads every array's block at
 * its offset, checks VTK's compression header (blocks, block size, the
 * partial last block) against the values' byte count, inflates every block
 * with zlib (Python's zlib module) to the size the header gives, checks that
 * the blocks tile the appended data, and prints sums and entries of every
 * array, which are compared here with what was written, and the arrays'
 * types and the active point arrays. Positions must be the input rounded to
 * BM_VTK_POSITION_BITS significant bits, and velocity, angular velocity,
 * force and impact energy to BM_VTK_VECTOR_BITS (computed here another way,
 * with edge cases: ties, a carry), within 2^-bits, the low 24 - bits
 * mantissa bits 0. Frames of 8,192
 * beads (every array a whole number of blocks: the header's last size 0)
 * and 70,000 (partial last blocks) test the block boundaries. Also: errors
 * (a missing directory gives BM_ERR_IO naming the path and leaves nothing;
 * bad arguments write nothing) and that a 70,000-bead frame is smaller
 * than its values uncompressed. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "beadmill/beadmill.h"
#include "beadmill/geometry.h"
#include "beadmill/vtk.h"
#include "check.h"
#include "core/wholefile.h"

#define PI 3.14159265358979323846

/* The reader, run as python3 check.py DIR; prints KEY<tab>VALUE lines
 * (Python repr, so floats round-trip exactly) and FAIL<tab>why lines, and
 * exits 1 on any structural problem. Its sums are plain left-to-right
 * double additions (not sum(), which compensates since Python 3.12), so
 * they equal the same sums done here bit for bit. */
static const char *const script[] = {
    "import math, os, struct, sys, zlib\n",
    "import xml.etree.ElementTree as ET\n",
    "D = sys.argv[1]\n",
    "TAB = chr(9)\n",
    "bad = []\n",
    "def fail(msg):\n",
    "    bad.append(msg)\n",
    "    print('FAIL' + TAB + msg)\n",
    "def out(key, val):\n",
    "    print(key + TAB + repr(val))\n",
    "SIZE = {'Float32': ('f', 4), 'Int32': ('i', 4), 'Int64': ('q', 8)}\n",
    "RAW = {}\n",
    "TAIL = b'\\n  </AppendedData>\\n</VTKFile>\\n'\n",
    "def parse(name, want, compressed=True):\n",
    "    data = open(os.path.join(D, name), 'rb').read()\n",
    "    i = data.find(b'<AppendedData')\n",
    "    if i < 0:\n",
    "        head = data\n",
    "    else:\n",
    "        gt = data.index(b'>', i)\n",
    "        if data[i:gt + 1] != b'<AppendedData encoding=\"raw\">':\n",
    "            fail(name + ': ' + repr(data[i:gt + 1]))\n",
    "        u = data.index(b'_', gt)\n",
    "        if data[gt + 1:u].strip():\n",
    "            fail(name + ': text before _')\n",
    "        if not data.endswith(TAIL):\n",
    "            fail(name + ': does not end with the closing tags')\n",
    "        RAW[name] = data[u + 1:len(data) - len(TAIL)]\n",
    "        head = data[:u] + b'</AppendedData></VTKFile>'\n",
    "    root = ET.fromstring(head)\n",
    "    if root.tag != 'VTKFile':\n",
    "        fail(name + ': root ' + root.tag)\n",
    "    want_attr = (('type', want), ('version', '1.0'), ('byte_order', 'LittleEndian'), ('header_type', 'UInt64'),\n",
    "                 ('compressor', 'vtkZLibDataCompressor' if compressed else None))\n",
    "    for k, v in want_attr:\n",
    "        if root.get(k) != v:\n",
    "            fail('%s: %s=%r, want %r' % (name, k, root.get(k), v))\n",
    "    return root\n",
    "def appended(root, name):\n",
    "    if name not in RAW:\n",
    "        fail(name + ': no raw AppendedData')\n",
    "        return b''\n",
    "    return RAW[name]\n",
    "BLOCK = 32768\n",
    "def read(raw, da, tuples, key, used, ncomp=None):\n",
    "    code, size = SIZE[da.get('type')]\n",
    "    nc = int(da.get('NumberOfComponents', '1'))\n",
    "    if ncomp is not None and nc != ncomp:\n",
    "        fail('%s: %d components, want %d' % (key, nc, ncomp))\n",
    "    if da.get('format') != 'appended':\n",
    "        fail(key + ': not appended')\n",
    "    off = int(da.get('offset'))\n",
    "    nb, bs, last = struct.unpack_from('<3Q', raw, off)\n",
    "    want = tuples * nc * size\n",
    "    if bs != BLOCK or nb != (want + bs - 1) // bs or last != want % bs:\n",
    "        fail('%s: header %d blocks of %d, last %d; want %d bytes' % (key, nb, bs, last, want))\n",
    "        return ()\n",
    "    sizes = struct.unpack_from('<%dQ' % nb, raw, off + 24)\n",
    "    pos = off + 24 + 8 * nb\n",
    "    parts = []\n",
    "    for b, c in enumerate(sizes):\n",
    "        d = zlib.decompress(raw[pos:pos + c])\n",
    "        expect = last if b == nb - 1 and last else bs\n",
    "        if len(d) != expect:\n",
    "            fail('%s: block %d inflates to %d bytes, want %d' % (key, b, len(d), expect))\n",
    "        parts.append(d)\n",
    "        pos += c\n",
    "    blk = b''.join(parts)\n",
    "    used.append((off, pos - off))\n",
    "    print(key + '.type' + TAB + da.get('type'))\n",
    "    out(key + '.blocks', nb)\n",
    "    out(key + '.zbytes', pos - off)\n",
    "    vals = struct.unpack('<%d%s' % (len(blk) // size, code), blk)\n",
    "    s = 0.0 if code == 'f' else 0\n",
    "    ws = s\n",
    "    for k, x in enumerate(vals):\n",
    "        s += x\n",
    "        ws += x * (k % 7 + 1)\n",
    "    out(key + '.n', len(vals))\n",
    "    out(key + '.nc', nc)\n",
    "    out(key + '.sum', s)\n",
    "    out(key + '.wsum', ws)\n",
    "    for k in range(min(8, len(vals))):\n",
    "        out(key + '.v%d' % k, vals[k])\n",
    "    if code == 'f':\n",
    "        low = 0\n",
    "        for w in struct.unpack('<%dI' % len(vals), blk):\n",
    "            low |= w & 0x7fffff\n",
    "        out(key + '.mantissa_or', low)\n",
    "    if vals:\n",
    "        out(key + '.first', vals[0])\n",
    "        out(key + '.last', vals[-1])\n",
    "    return vals\n",
    "def coverage(raw, used, name):\n",
    "    pos = 0\n",
    "    for off, n in sorted(used):\n",
    "        if off != pos:\n",
    "            fail('%s: block at %d, want %d' % (name, off, pos))\n",
    "        pos = off + n\n",
    "    if pos != len(raw):\n",
    "        fail('%s: blocks end at %d of %d bytes' % (name, pos, len(raw)))\n",
    "def cells(raw, piece, sec, ncell, label, used, arrays):\n",
    "    el = piece.find(sec)\n",
    "    if el is None:\n",
    "        if ncell:\n",
    "            fail(label + sec + ' missing')\n",
    "        return\n",
    "    offs = read(raw, el.find(\"DataArray[@Name='offsets']\"), ncell, label + sec + '.offsets', used)\n",
    "    if any(b <= a for a, b in zip((0,) + offs, offs)):\n",
    "        fail(label + sec + ': offsets not increasing')\n",
    "    conn = read(raw, el.find(\"DataArray[@Name='connectivity']\"), offs[-1] if offs else 0, label + sec + '.connectivity', used)\n",
    "    arrays[sec] = (offs, conn)\n",
    "def polydata(name, label):\n",
    "    root = parse(name, 'PolyData')\n",
    "    raw = appended(root, name)\n",
    "    piece = root.find('PolyData/Piece')\n",
    "    cnt = {}\n",
    "    for k in ('NumberOfPoints', 'NumberOfVerts', 'NumberOfLines', 'NumberOfStrips', 'NumberOfPolys'):\n",
    "        cnt[k] = int(piece.get(k))\n",
    "        out(label + k, cnt[k])\n",
    "    if cnt['NumberOfLines'] or cnt['NumberOfStrips']:\n",
    "        fail(name + ': lines or strips')\n",
    "    used = []\n",
    "    arrays = {}\n",
    "    pts = piece.findall('Points/DataArray')\n",
    "    if len(pts) != 1:\n",
    "        fail(name + ': Points has %d arrays' % len(pts))\n",
    "    arrays['Points'] = read(raw, pts[0], cnt['NumberOfPoints'], label + 'Points', used, 3)\n",
    "    cells(raw, piece, 'Verts', cnt['NumberOfVerts'], label, used, arrays)\n",
    "    cells(raw, piece, 'Polys', cnt['NumberOfPolys'], label, used, arrays)\n",
    "    names = []\n",
    "    for sec, n in (('PointData', cnt['NumberOfPoints']), ('CellData', cnt['NumberOfVerts'] + cnt['NumberOfPolys'])):\n",
    "        for da in piece.findall(sec + '/DataArray'):\n",
    "            names.append(da.get('Name'))\n",
    "            arrays[da.get('Name')] = read(raw, da, n, label + da.get('Name'), used)\n",
    "    print(label + 'arrays' + TAB + ','.join(names))\n",
    "    coverage(raw, used, name)\n",
    "    fd = root.find(\"PolyData/FieldData/DataArray[@Name='material_names']\")\n",
    "    if fd is not None:\n",
    "        codes = [int(t) for t in fd.text.split()]\n",
    "        if fd.get('type') != 'String' or fd.get('format') != 'ascii' or not codes or codes[-1] != 0:\n",
    "            fail(name + ': material_names not an ASCII String array')\n",
    "        names = ''.join(chr(c) if c else TAB for c in codes).split(TAB)[:-1]\n",
    "        if len(names) != int(fd.get('NumberOfTuples')):\n",
    "            fail(name + ': material_names NumberOfTuples')\n",
    "        print(label + 'material_names' + TAB + ','.join(names))\n",
    "    return arrays\n",
    "def beads(name, label):\n",
    "    b = polydata(name, label)\n",
    "    offs, conn = b['Verts']\n",
    "    if list(conn) != list(range(len(conn))) or list(offs) != list(range(1, len(offs) + 1)):\n",
    "        fail(name + ': vertex cells not 0, 1, 2, ...')\n",
    "    pd = ET.fromstring(open(os.path.join(D, name), 'rb').read().split(b'<AppendedData')[0] + b'</VTKFile>').find('PolyData/Piece/PointData')\n",
    "    print(label + 'active' + TAB + '%s,%s' % (pd.get('Scalars'), pd.get('Vectors')))\n",
    "beads('beads.vtp', 'beads:')\n",
    "beads('empty.vtp', 'empty:')\n",
    "beads('big.vtp', 'big:')\n",
    "beads('full.vtp', 'full:')\n",
    "s = polydata('surface.vtp', 'surface:')\n",
    "if list(s['Polys'][0]) != list(range(3, 3 * len(s['Polys'][0]) + 1, 3)):\n",
    "    fail('surface.vtp: offsets not 3, 6, 9, ...')\n",
    "root = parse('grid.vts', 'StructuredGrid')\n",
    "raw = appended(root, 'grid.vts')\n",
    "sg = root.find('StructuredGrid')\n",
    "piece = sg.find('Piece')\n",
    "ext = [int(t) for t in sg.get('WholeExtent').split()]\n",
    "if piece.get('Extent') != sg.get('WholeExtent'):\n",
    "    fail('grid.vts: Piece Extent differs from WholeExtent')\n",
    "dims = [ext[1] - ext[0], ext[3] - ext[2], ext[5] - ext[4]]\n",
    "for i in range(3):\n",
    "    out('grid:dims%d' % i, dims[i])\n",
    "used = []\n",
    "read(raw, piece.find('Points/DataArray'), (dims[0] + 1) * (dims[1] + 1) * (dims[2] + 1), 'grid:Points', used, 3)\n",
    "names = []\n",
    "for da in piece.findall('CellData/DataArray'):\n",
    "    names.append(da.get('Name'))\n",
    "    read(raw, da, dims[0] * dims[1] * dims[2], 'grid:' + da.get('Name'), used)\n",
    "print('grid:arrays' + TAB + ','.join(names))\n",
    "coverage(raw, used, 'grid.vts')\n",
    "root = parse('frames.pvd', 'Collection', False)\n",
    "if root.find('AppendedData') is not None:\n",
    "    fail('frames.pvd: AppendedData')\n",
    "ds = root.findall('Collection/DataSet')\n",
    "out('pvd:n', len(ds))\n",
    "for k, e in enumerate(ds):\n",
    "    out('pvd:%d.timestep' % k, float(e.get('timestep')))\n",
    "    out('pvd:%d.part' % k, int(e.get('part')))\n",
    "    print('pvd:%d.file' % k + TAB + e.get('file'))\n",
    "print('checked' + TAB + '%d problems' % len(bad))\n",
    "sys.exit(1 if bad else 0)\n",
    NULL};

static char dir[64];

static void path_of(char *buf, size_t size, const char *name) {
  snprintf(buf, size, "%s/%s", dir, name);
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* ------------------------------------------------------------- reader output */

#define MAX_KEYS 2048
static char keys[MAX_KEYS][96];
static char vals[MAX_KEYS][160];
static int n_keys = 0;

static const char *lookup(const char *key) {
  for (int i = 0; i < n_keys; ++i)
    if (!strcmp(keys[i], key)) return vals[i];
  fprintf(stderr, "reader printed no %s\n", key);
  return NULL;
}

static double num(const char *key) {
  const char *v = lookup(key);
  return v ? strtod(v, NULL) : NAN;
}

/* got == want up to rel (exact for rel 0; zero want needs zero got). */
static void check_close(const char *what, double got, double want, double rel) {
  int ok = fabs(got - want) <= rel * fabs(want);
  ++check_count;
  if (!ok) {
    ++check_failures;
    fprintf(stderr, "FAILED: %s = %.17g, want %.17g within %.1e\n", what, got, want, rel);
  }
}

/* Count, sum, weighted sum (weights k % 7 + 1), first and last of the n
 * values the file should hold, against what the reader decoded. */
static void check_array(const char *key, const double *v, size_t n, int ncomp) {
  double s = 0.0, ws = 0.0;
  for (size_t k = 0; k < n; ++k) {
    s += v[k];
    ws += v[k] * (double)(k % 7 + 1);
  }
  char k2[128];
  snprintf(k2, sizeof k2, "%s.n", key);
  check_close(k2, num(k2), (double)n, 0.0);
  snprintf(k2, sizeof k2, "%s.nc", key);
  check_close(k2, num(k2), ncomp, 0.0);
  snprintf(k2, sizeof k2, "%s.sum", key);
  check_close(k2, num(k2), s, 1e-14);
  snprintf(k2, sizeof k2, "%s.wsum", key);
  check_close(k2, num(k2), ws, 1e-14);
  for (size_t k = 0; k < n && k < 8; ++k) {
    snprintf(k2, sizeof k2, "%s.v%zu", key, k);
    check_close(k2, num(k2), v[k], 0.0);
  }
  if (n) {
    snprintf(k2, sizeof k2, "%s.first", key);
    check_close(k2, num(k2), v[0], 0.0);
    snprintf(k2, sizeof k2, "%s.last", key);
    check_close(k2, num(k2), v[n - 1], 0.0);
  }
  printf("  %-32s %8zu values, sum %.9g: as written\n", key, n, s);
}

/* Values as stored: Float32 rounding of scale d[k]. */
static double *as_f32(const double *d, size_t n, double scale) {
  double *out = malloc((n ? n : 1) * sizeof *out);
  for (size_t k = 0; k < n; ++k) out[k] = (float)(scale * d[k]);
  return out;
}

static double *as_dbl_i32(const int32_t *d, size_t n) {
  double *out = malloc((n ? n : 1) * sizeof *out);
  for (size_t k = 0; k < n; ++k) out[k] = d[k];
  return out;
}

static double *ramp(size_t n, double a, double step) {
  double *out = malloc((n ? n : 1) * sizeof *out);
  for (size_t k = 0; k < n; ++k) out[k] = a + step * (double)k;
  return out;
}

static void check_f32(const char *key, const double *d, size_t n, int ncomp, double scale) {
  double *v = as_f32(d, n, scale);
  check_array(key, v, n, ncomp);
  free(v);
}

/* The header's rule, done another way: the Float32 value's significand
 * (frexp: [0.5, 1)) rounded to `bits` bits by nearbyint (ties to even). */
static double round_bits(double x, int bits) {
  int e;
  double m = frexp((float)x, &e);
  return ldexp(nearbyint(ldexp(m, bits)), e - bits);
}

/* An array stored at `bits` significant bits: every value the file holds is
 * round_bits of the input (count, sums, the first 8, the last), no stored
 * value has any of the low 24 - bits mantissa bits set (and, for large
 * arrays, some value has the lowest kept bit set: no more was dropped), and
 * each is within 2^-bits of the Float32 input. */
static void check_rounded(const char *key, const double *d, size_t n, int ncomp, int bits) {
  double *v = calloc(n ? n : 1, sizeof *v), worst = 0.0;
  for (size_t k = 0; k < n; ++k) {
    v[k] = round_bits(d[k], bits);
    double f = (float)d[k];
    if (f != 0.0) worst = fmax(worst, fabs(v[k] - f) / fabs(f));
  }
  check_array(key, v, n, ncomp);
  char k2[128];
  snprintf(k2, sizeof k2, "%s.mantissa_or", key);
  const unsigned long low = (unsigned long)num(k2), dropped = (1ul << (24 - bits)) - 1ul;
  CHECK((low & dropped) == 0);
  if (n >= 1000) CHECK((low >> (24 - bits)) & 1ul);
  printf("  %-32s rounded to %d bits: max rel. change %.3g (2^-%d = %.3g)\n", key, bits, worst,
         bits, ldexp(1.0, -bits));
  CHECK(worst <= ldexp(1.0, -bits));
  if (n >= 1000) CHECK(worst > ldexp(1.0, -bits - 1)); /* it did round */
  free(v);
}

/* ------------------------------------------------------------- data */

static uint64_t lcg_state = 0x2545F4914F6CDD1DULL;

/* Uniform in [lo, hi): Knuth's MMIX LCG, top 53 bits. */
static double lcg(double lo, double hi) {
  lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
  return lo + (hi - lo) * (double)(lcg_state >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct frame {
  bm_vtk_beads b;
  double *x, *v, *w, *r, *e, *f;
  int32_t *id, *coord;
  uint8_t *mat;
} frame;

static const char *const material_names[3] = {"zirconia", "glass & <steel>", "x"};

/* n random beads; with_extras: also impact energy, force, material (of 3,
 * named) and coordination. */
static frame make_frame(int n, int with_extras) {
  frame f;
  size_t m = n ? (size_t)n : 1;
  f.x = malloc(3 * m * sizeof(double));
  f.v = malloc(3 * m * sizeof(double));
  f.w = malloc(3 * m * sizeof(double));
  f.r = malloc(m * sizeof(double));
  f.e = malloc(m * sizeof(double));
  f.id = malloc(m * sizeof(int32_t));
  f.f = malloc(3 * m * sizeof(double));
  f.coord = malloc(m * sizeof(int32_t));
  f.mat = malloc(m);
  for (int i = 0; i < n; ++i) {
    f.x[3 * i] = lcg(0.0, 0.08);
    f.x[3 * i + 1] = lcg(-0.0425, 0.0425);
    f.x[3 * i + 2] = lcg(-0.0425, 0.0425);
    for (int c = 0; c < 3; ++c) {
      f.v[3 * i + c] = lcg(-3.0, 3.0);
      f.w[3 * i + c] = lcg(-3000.0, 3000.0);
      f.f[3 * i + c] = lcg(-0.5, 0.5);
    }
    f.coord[i] = (int32_t)lcg(0.0, 13.0);
    f.mat[i] = (uint8_t)lcg(0.0, 3.0);
    f.r[i] = lcg(0.2e-3, 0.5e-3);
    f.e[i] = lcg(0.0, 1e-6);
    f.id[i] = (int32_t)lcg(0.0, 2147483647.0);
  }
  f.b = (bm_vtk_beads){.n = n, .x = f.x, .v = f.v, .w = f.w, .radius = f.r, .id = f.id};
  if (with_extras) {
    f.b.impact_energy = f.e;
    f.b.force = f.f;
    f.b.material = f.mat;
    f.b.coordination = f.coord;
    f.b.n_materials = 3;
    f.b.material_names = material_names;
  }
  return f;
}

static void free_frame(frame *f) {
  free(f->x);
  free(f->v);
  free(f->w);
  free(f->r);
  free(f->e);
  free(f->id);
  free(f->f);
  free(f->coord);
  free(f->mat);
}

static void check_frame(const char *label, const frame *f) {
  size_t n = (size_t)f->b.n;
  char key[96];
  snprintf(key, sizeof key, "%s:NumberOfPoints", label);
  check_close(key, num(key), (double)n, 0.0);
  snprintf(key, sizeof key, "%s:NumberOfVerts", label);
  check_close(key, num(key), (double)n, 0.0);
  snprintf(key, sizeof key, "%s:NumberOfPolys", label);
  check_close(key, num(key), 0.0, 0.0);
  snprintf(key, sizeof key, "%s:Points", label);
  check_rounded(key, f->x, 3 * n, 3, BM_VTK_POSITION_BITS);
  double *r = ramp(n, 0.0, 1.0);
  snprintf(key, sizeof key, "%s:Verts.connectivity", label);
  check_array(key, r, n, 1);
  free(r);
  r = ramp(n, 1.0, 1.0);
  snprintf(key, sizeof key, "%s:Verts.offsets", label);
  check_array(key, r, n, 1);
  free(r);
  snprintf(key, sizeof key, "%s:velocity", label);
  check_rounded(key, f->v, 3 * n, 3, BM_VTK_VECTOR_BITS);
  snprintf(key, sizeof key, "%s:angular_velocity", label);
  check_rounded(key, f->w, 3 * n, 3, BM_VTK_VECTOR_BITS);
  snprintf(key, sizeof key, "%s:radius", label);
  check_f32(key, f->r, n, 1, 1.0);
  double *id = as_dbl_i32(f->id, n);
  snprintf(key, sizeof key, "%s:id", label);
  check_array(key, id, n, 1);
  free(id);
  snprintf(key, sizeof key, "%s:arrays", label);
  const char *arrays = lookup(key);
  const char *want = f->b.impact_energy ? "velocity,angular_velocity,radius,id,"
                                          "material,coordination,force,impact_energy"
                                        : "velocity,angular_velocity,radius,id";
  CHECK(arrays && !strcmp(arrays, want));
  /* no active scalars (speed is velocity's Magnitude in ParaView) */
  snprintf(key, sizeof key, "%s:active", label);
  const char *active = lookup(key);
  CHECK(active && !strcmp(active, "None,velocity"));
  /* vertex cells in Int32 (VTK converts them to vtkIdType on reading) */
  static const char *const int32_arrays[] = {"Verts.connectivity", "Verts.offsets", "id"};
  for (int a = 0; a < 3; ++a) {
    snprintf(key, sizeof key, "%s:%s.type", label, int32_arrays[a]);
    const char *type = lookup(key);
    CHECK(type && !strcmp(type, "Int32"));
  }
  if (f->b.impact_energy) {
    snprintf(key, sizeof key, "%s:impact_energy", label);
    check_rounded(key, f->e, n, 1, BM_VTK_VECTOR_BITS);
    snprintf(key, sizeof key, "%s:force", label);
    check_rounded(key, f->f, 3 * n, 3, BM_VTK_VECTOR_BITS);
    double *c = as_dbl_i32(f->coord, n);
    snprintf(key, sizeof key, "%s:coordination", label);
    check_array(key, c, n, 1);
    for (size_t i = 0; i < n; ++i) c[i] = f->mat[i];
    snprintf(key, sizeof key, "%s:material", label);
    check_array(key, c, n, 1);
    free(c);
    snprintf(key, sizeof key, "%s:material_names", label);
    const char *mn = lookup(key);
    CHECK(mn && !strcmp(mn, "zirconia,glass & <steel>,x"));
  }
  /* the compression header: ceil(bytes / 32768) blocks */
  snprintf(key, sizeof key, "%s:Points.blocks", label);
  check_close(key, num(key), (double)((12 * n + BM_VTK_BLOCK_BYTES - 1) / BM_VTK_BLOCK_BYTES), 0.0);
}

/* ------------------------------------------------------------- tests */

static void test_errors(void) {
  frame f = make_frame(10, 1);
  char path[128], tmp[160];
  snprintf(path, sizeof path, "%s/no_such_dir/beads.vtp", dir);
  bm_whole_tmp_path(path, tmp, sizeof tmp);
  bm_error err = {0};
  int rc = bm_vtk_write_beads(path, &f.b, &err);
  printf("errors: missing directory: %s\n", err.message);
  CHECK(rc == BM_ERR_IO && err.code == BM_ERR_IO);
  CHECK(strstr(err.message, path) != NULL);
  CHECK(!exists(path) && !exists(tmp));

  bm_surface s = {0};
  const int dims[3] = {1, 1, 1};
  double pts[24] = {0};
  double t = 0.0;
  int part = 0;
  const char *file = "a.vtp";
  err = (bm_error){0};
  CHECK(bm_vtk_write_surface(path, &s, &err) == BM_ERR_IO && strstr(err.message, path));
  err = (bm_error){0};
  CHECK(bm_vtk_write_grid(path, dims, pts, 0, NULL, NULL, NULL, &err) == BM_ERR_IO &&
        strstr(err.message, path));
  err = (bm_error){0};
  CHECK(bm_vtk_write_pvd(path, 1, &t, &part, &file, &err) == BM_ERR_IO &&
        strstr(err.message, path));
  CHECK(!exists(path) && !exists(tmp));
  CHECK(bm_vtk_write_beads(path, &f.b, NULL) == BM_ERR_IO); /* err may be NULL */

  /* Bad arguments: refused before anything is created. */
  path_of(path, sizeof path, "bad.vtp");
  bm_whole_tmp_path(path, tmp, sizeof tmp);
  err = (bm_error){0};
  CHECK(bm_vtk_write_beads(path, NULL, &err) == BM_ERR_ARGUMENT && strstr(err.message, path));
  bm_vtk_beads nb = f.b;
  nb.n = -1;
  CHECK(bm_vtk_write_beads(path, &nb, &err) == BM_ERR_ARGUMENT);
  nb = f.b;
  nb.id = NULL;
  CHECK(bm_vtk_write_beads(path, &nb, &err) == BM_ERR_ARGUMENT);
  CHECK(bm_vtk_write_beads(NULL, &f.b, &err) == BM_ERR_ARGUMENT);
  double v3[9] = {0};
  int32_t tri[3] = {0, 1, 3}, tpart[1] = {0};
  bm_surface bad_s = {.n_vertices = 3, .n_triangles = 1, .vertices = v3, .triangles = tri,
                      .part = tpart};
  err = (bm_error){0};
  CHECK(bm_vtk_write_surface(path, &bad_s, &err) == BM_ERR_ARGUMENT);
  printf("errors: bad vertex: %s\n", err.message);
  const int dims0[3] = {2, 0, 2};
  CHECK(bm_vtk_write_grid(path, dims0, pts, 0, NULL, NULL, NULL, &err) == BM_ERR_ARGUMENT);
  const char *names[1] = {"x"};
  const int comps[1] = {0};
  const double *data[1] = {pts};
  CHECK(bm_vtk_write_grid(path, dims, pts, 1, names, comps, data, &err) == BM_ERR_ARGUMENT);
  t = NAN;
  CHECK(bm_vtk_write_pvd(path, 1, &t, &part, &file, &err) == BM_ERR_ARGUMENT);
  CHECK(!exists(path) && !exists(tmp));
  free_frame(&f);
}

static long file_size(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/bm_vtk_XXXXXX");
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 1;
  }
  printf("test_vtk in %s\n", dir);
  test_errors();

  char path[128];
  bm_error err = {0};

  /* Beads: 1000 with impact energy, an empty frame without, 70,000. */
  frame f = make_frame(1000, 1), f0 = make_frame(0, 0), big = make_frame(70000, 1),
        full = make_frame(8192, 0);
  /* Velocities at the rounding's edges (the file's first 8 are checked one
   * by one): ties go to even, just above a tie rounds up, a carry into the
   * exponent, a negative tie, zero, a large value. */
  const int vb = BM_VTK_VECTOR_BITS;
  const double edge[8] = {1.0 + ldexp(1, -vb), 1.0 + 3 * ldexp(1, -vb),
                          1.0 + ldexp(1, -vb) + 0x1p-23, 2.0 - ldexp(1, -vb - 1),
                          -(1.0 + 3 * ldexp(1, -vb)), 0.0, 1e30, 0.1};
  const double edge_want[8] = {1.0, 1.0 + ldexp(1, 2 - vb), 1.0 + ldexp(1, 1 - vb), 2.0,
                               -(1.0 + ldexp(1, 2 - vb)), 0.0, -1.0, -1.0};
  for (int k = 0; k < 8; ++k) {
    f.v[k] = edge[k];
    if (edge_want[k] != -1.0) CHECK(round_bits(edge[k], vb) == edge_want[k]); /* the test's rule */
  }
  path_of(path, sizeof path, "full.vtp");
  CHECK(bm_vtk_write_beads(path, &full.b, &err) == BM_OK);
  path_of(path, sizeof path, "beads.vtp");
  CHECK(bm_vtk_write_beads(path, &f.b, &err) == BM_OK);
  path_of(path, sizeof path, "empty.vtp");
  CHECK(bm_vtk_write_beads(path, &f0.b, &err) == BM_OK);
  path_of(path, sizeof path, "big.vtp");
  CHECK(bm_vtk_write_beads(path, &big.b, &err) == BM_OK);
  long size = file_size(path);
  /* uncompressed: 14 Float32 and 5 Int32 values per bead */
  const long raw = (14 * 4 + 5 * 4) * 70000L;
  printf("70,000-bead frame: %ld bytes, %.1f bytes per bead (%.1f uncompressed)\n", size,
         size / 70000.0, raw / 70000.0);
  CHECK(size > 0 && size < raw);

  /* Surface: the default mill, chamber and agitator. */
  bm_sim_def def = bm_sim_def_default();
  def.mill.enabled = 1;
  bm_surface s = {0};
  CHECK(bm_mill_surface(&def.mill, 0.3, 48, BM_SURFACE_CHAMBER | BM_SURFACE_AGITATOR, &s, &err) ==
        0);
  path_of(path, sizeof path, "surface.vtp");
  CHECK(bm_vtk_write_surface(path, &s, &err) == BM_OK);
  printf("surface: %d vertices, %d triangles, %ld bytes\n", s.n_vertices, s.n_triangles,
         file_size(path));

  /* Grid: 4 x 6 x 3 cells in (r, theta, z) of an annulus, mapped to
   * Cartesian points about the x axis; a scalar and a 3-vector. */
  const int dims[3] = {4, 6, 3};
  const int np = 5 * 7 * 4, nc = 4 * 6 * 3;
  double pts[3 * 5 * 7 * 4], count[4 * 6 * 3], vel[3 * 4 * 6 * 3];
  for (int k = 0, p = 0; k <= dims[2]; ++k)
    for (int j = 0; j <= dims[1]; ++j)
      for (int i = 0; i <= dims[0]; ++i, ++p) {
        double r = 0.025 + 0.0175 * i / dims[0], th = 2.0 * PI * j / dims[1];
        pts[3 * p] = 0.08 * k / dims[2];
        pts[3 * p + 1] = r * cos(th);
        pts[3 * p + 2] = r * sin(th);
      }
  for (int c = 0; c < nc; ++c) {
    count[c] = c + 0.25;
    for (int d = 0; d < 3; ++d) vel[3 * c + d] = lcg(-1.0, 1.0);
  }
  const char *names[2] = {"count", "mean_velocity"};
  const int comps[2] = {1, 3};
  const double *data[2] = {count, vel};
  path_of(path, sizeof path, "grid.vts");
  CHECK(bm_vtk_write_grid(path, dims, pts, 2, names, comps, data, &err) == BM_OK);

  /* Collection: written with 2 datasets, then rewritten with 6 (3 times x
   * 2 parts); one file name needs XML escaping. */
  double times[6];
  int parts[6];
  char fbuf[6][64];
  const char *files[6];
  for (int k = 0; k < 6; ++k) {
    times[k] = 1e-3 * (k / 2) + 1e-4 / 3.0;
    parts[k] = k % 2;
    if (k == 5)
      snprintf(fbuf[k], sizeof fbuf[k], "frames/surface \"&<2>'.vtp");
    else
      snprintf(fbuf[k], sizeof fbuf[k], "frames/%s_%04d.vtp", k % 2 ? "surface" : "beads",
               k / 2);
    files[k] = fbuf[k];
  }
  path_of(path, sizeof path, "frames.pvd");
  CHECK(bm_vtk_write_pvd(path, 2, times, parts, files, &err) == BM_OK);
  CHECK(bm_vtk_write_pvd(path, 6, times, parts, files, &err) == BM_OK);
  if (err.code) printf("unexpected error: %s\n", err.message);

  /* No temporary file left behind. */
  static const char *const written[] = {"beads.vtp",   "empty.vtp", "big.vtp",   "full.vtp",
                                        "surface.vtp", "grid.vts",  "frames.pvd"};
  for (int i = 0; i < 7; ++i) {
    char tmp[160];
    path_of(path, sizeof path, written[i]);
    bm_whole_tmp_path(path, tmp, sizeof tmp);
    CHECK(exists(path) && !exists(tmp));
  }

  /* Read everything back with Python's XML parser. */
  path_of(path, sizeof path, "check.py");
  FILE *fp = fopen(path, "w");
  CHECK(fp != NULL);
  if (fp) {
    for (int i = 0; script[i]; ++i) fputs(script[i], fp);
    CHECK(fclose(fp) == 0);
  }
  char cmd[256];
  snprintf(cmd, sizeof cmd, "python3 '%s' '%s' 2>&1", path, dir);
  FILE *py = popen(cmd, "r");
  CHECK(py != NULL);
  char line[512];
  while (py && fgets(line, sizeof line, py)) {
    line[strcspn(line, "\n")] = 0;
    char *tab = strchr(line, '\t');
    if (!tab || !strncmp(line, "FAIL", 4) || !strncmp(line, "checked", 7)) {
      printf("  reader: %s\n", line); /* problems, tracebacks, the summary */
      if (!tab) continue;
    }
    *tab = 0;
    size_t kl = strlen(line), vl = strlen(tab + 1);
    if (n_keys < MAX_KEYS && kl < sizeof keys[0] && vl < sizeof vals[0]) {
      memcpy(keys[n_keys], line, kl + 1);
      memcpy(vals[n_keys], tab + 1, vl + 1);
      ++n_keys;
    } else {
      printf("  reader: line dropped: %s\n", line);
    }
  }
  int status = py ? pclose(py) : -1;
  printf("reader: exit status %d, %d values\n", status, n_keys);
  CHECK(status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0);

  check_frame("beads", &f);
  check_frame("empty", &f0);
  check_frame("big", &big);
  check_frame("full", &full);

  check_close("surface:NumberOfPoints", num("surface:NumberOfPoints"), s.n_vertices, 0.0);
  check_close("surface:NumberOfPolys", num("surface:NumberOfPolys"), s.n_triangles, 0.0);
  check_close("surface:NumberOfVerts", num("surface:NumberOfVerts"), 0.0, 0.0);
  check_f32("surface:Points", s.vertices, 3 * (size_t)s.n_vertices, 3, 1.0);
  double *tmpv = as_dbl_i32(s.triangles, 3 * (size_t)s.n_triangles);
  check_array("surface:Polys.connectivity", tmpv, 3 * (size_t)s.n_triangles, 1);
  free(tmpv);
  tmpv = ramp((size_t)s.n_triangles, 3.0, 3.0);
  check_array("surface:Polys.offsets", tmpv, (size_t)s.n_triangles, 1);
  free(tmpv);
  tmpv = as_dbl_i32(s.part, (size_t)s.n_triangles);
  check_array("surface:part", tmpv, (size_t)s.n_triangles, 1);
  free(tmpv);
  const char *sa = lookup("surface:arrays");
  CHECK(sa && !strcmp(sa, "part"));

  for (int d = 0; d < 3; ++d) {
    char key[32];
    snprintf(key, sizeof key, "grid:dims%d", d);
    check_close(key, num(key), dims[d], 0.0);
  }
  check_f32("grid:Points", pts, 3 * (size_t)np, 3, 1.0);
  check_f32("grid:count", count, (size_t)nc, 1, 1.0);
  check_f32("grid:mean_velocity", vel, 3 * (size_t)nc, 3, 1.0);
  const char *ga = lookup("grid:arrays");
  CHECK(ga && !strcmp(ga, "count,mean_velocity"));

  check_close("pvd:n", num("pvd:n"), 6, 0.0);
  for (int k = 0; k < 6; ++k) {
    char key[32];
    snprintf(key, sizeof key, "pvd:%d.timestep", k);
    check_close(key, num(key), times[k], 0.0);
    snprintf(key, sizeof key, "pvd:%d.part", k);
    check_close(key, num(key), parts[k], 0.0);
    snprintf(key, sizeof key, "pvd:%d.file", k);
    const char *fl = lookup(key);
    CHECK(fl && !strcmp(fl, files[k]));
  }
  printf("pvd: 6 datasets, timestep/part/file as written (file 5: %s)\n",
         lookup("pvd:5.file") ? lookup("pvd:5.file") : "?");

  /* Clean up unless something failed (then keep the files to look at). */
  if (!check_failures) {
    static const char *const all[] = {"beads.vtp",  "empty.vtp", "big.vtp",    "full.vtp",
                                      "surface.vtp", "grid.vts", "frames.pvd", "check.py",
                                      "no_such_dir"};
    for (int i = 0; i < 9; ++i) {
      path_of(path, sizeof path, all[i]);
      remove(path);
    }
    rmdir(dir);
  } else {
    printf("files kept in %s\n", dir);
  }
  bm_surface_free(&s);
  free_frame(&f);
  free_frame(&f0);
  free_frame(&big);
  free_frame(&full);
  return check_summary("test_vtk");
}
