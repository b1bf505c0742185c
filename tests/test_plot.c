/* PNG pictures: line plots, step histograms and bead views are written, read
 * back with cairo and looked at (size, not blank, colours where they must
 * be); the colour map is dark-to-light; failures are the documented ones. */
#define _POSIX_C_SOURCE 200809L
#include <cairo.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "beadmill/case.h"
#include "beadmill/pictures.h"
#include "beadmill/plot.h"
#include "check.h"
#include "core/wholefile.h"

/* fontconfig (under cairo's toy text) loses a few hundred bytes of its own
 * for good; LeakSanitizer, in the sanitizer build, reads this hook and skips
 * leaks allocated inside fontconfig only, so leaks of ours still fail. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

static char dir[64];

static const char *in_dir(const char *name) {
  static char buf[8][256];
  static int k = 0;
  char *b = buf[k++ % 8];
  snprintf(b, sizeof buf[0], "%s/%s", dir, name);
  return b;
}

/* The temporary name this process's whole-file writer uses for path. */
static const char *tmp_of(const char *path) {
  static char buf[400];
  bm_whole_tmp_path(path, buf, sizeof buf);
  return buf;
}

/* Small LCG (Knuth's 64-bit constants): the test's own stream in [0, 1). */
static uint64_t lcg_state = 20240611u;
static double lcg(void) {
  lcg_state = lcg_state * 6364136223846793005u + 1442695040888963407u;
  return (double)(lcg_state >> 11) * (1.0 / 9007199254740992.0);
}

static int exists(const char *path) { return access(path, F_OK) == 0; }

/* A PNG read back: size and the pixel at (x, y) as 0..255 channels. */
typedef struct picture {
  cairo_surface_t *sf;
  int w, h, stride;
  const unsigned char *data;
} picture;

static int picture_read(const char *path, picture *p) {
  p->sf = cairo_image_surface_create_from_png(path);
  cairo_status_t st = cairo_surface_status(p->sf);
  printf("  %s: read status %s\n", path, cairo_status_to_string(st));
  if (st != CAIRO_STATUS_SUCCESS) return 0;
  cairo_surface_flush(p->sf);
  p->w = cairo_image_surface_get_width(p->sf);
  p->h = cairo_image_surface_get_height(p->sf);
  p->stride = cairo_image_surface_get_stride(p->sf);
  p->data = cairo_image_surface_get_data(p->sf);
  return 1;
}

/* Opaque pictures: premultiplied = plain, and the 0xffRRGGBB word of
 * ARGB32/RGB24 in native byte order. */
static uint32_t pixel(const picture *p, int x, int y) {
  uint32_t w;
  memcpy(&w, p->data + (size_t)y * p->stride + 4 * (size_t)x, 4);
  return w & 0xffffffu;
}

/* Not blank: at least 3 distinct colours and 1 % pixels that are not white. */
static void check_not_blank(const char *name, const picture *p) {
  uint32_t seen[64];
  int n_seen = 0;
  long non_white = 0;
  for (int y = 0; y < p->h; ++y)
    for (int x = 0; x < p->w; ++x) {
      uint32_t c = pixel(p, x, y);
      if (c != 0xffffffu) ++non_white;
      int k = 0;
      while (k < n_seen && seen[k] != c) ++k;
      if (k == n_seen && n_seen < 64) seen[n_seen++] = c;
    }
  double frac = (double)non_white / ((double)p->w * p->h);
  printf("  %s: %d x %d px, %s%d distinct colours, %.2f %% not white\n", name, p->w, p->h,
         n_seen == 64 ? ">= " : "", n_seen, 100 * frac);
  CHECK(n_seen >= 3);
  CHECK(frac >= 0.01);
}

/* The pixel at picture coordinates (x, y) has colour rgb (0..1) within 2/255. */
static void check_colour_at(const char *what, const picture *p, double x, double y,
                            const double rgb[3]) {
  int ix = (int)floor(x), iy = (int)floor(y);
  CHECK(ix >= 0 && ix < p->w && iy >= 0 && iy < p->h);
  if (!(ix >= 0 && ix < p->w && iy >= 0 && iy < p->h)) return;
  uint32_t c = pixel(p, ix, iy);
  int got[3] = {(int)(c >> 16 & 255), (int)(c >> 8 & 255), (int)(c & 255)};
  int maxdiff = 0;
  for (int k = 0; k < 3; ++k) {
    int d = abs(got[k] - (int)lround(255 * rgb[k]));
    if (d > maxdiff) maxdiff = d;
  }
  printf("  %s: pixel (%d, %d) = (%d, %d, %d), want (%.1f, %.1f, %.1f): max diff %d/255 "
         "(tol 2)\n",
         what, ix, iy, got[0], got[1], got[2], 255 * rgb[0], 255 * rgb[1], 255 * rgb[2],
         maxdiff);
  CHECK(maxdiff <= 2);
}

static double srgb_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}
static double luminance(const double c[3]) {
  return 0.2126 * srgb_linear(c[0]) + 0.7152 * srgb_linear(c[1]) + 0.0722 * srgb_linear(c[2]);
}

static void test_colormap(void) {
  printf("colour map\n");
  double c0[3], c1[3], c[3];
  bm_plot_colormap(0, c0);
  bm_plot_colormap(1, c1);
  printf("  t = 0: (%.3f, %.3f, %.3f) luminance %.4f; t = 1: (%.3f, %.3f, %.3f) luminance %.4f\n",
         c0[0], c0[1], c0[2], luminance(c0), c1[0], c1[1], c1[2], luminance(c1));
  CHECK(luminance(c0) < 0.05);             /* dark */
  CHECK(c0[2] > c0[0] && c0[2] > c0[1]);   /* blue-violet */
  CHECK(luminance(c1) > 0.6);              /* bright */
  CHECK(c1[0] > 0.85 && c1[1] > 0.8 && c1[2] < 0.3); /* yellow */
  bm_plot_colormap(-1, c);
  CHECK(c[0] == c0[0] && c[1] == c0[1] && c[2] == c0[2]);
  bm_plot_colormap(NAN, c);
  CHECK(c[0] == c0[0] && c[1] == c0[1] && c[2] == c0[2]);
  bm_plot_colormap(7, c);
  CHECK(c[0] == c1[0] && c[1] == c1[1] && c[2] == c1[2]);
  double prev = -1, min_step = 1;
  int rising = 1, in_range = 1;
  for (int i = 0; i <= 1000; ++i) {
    bm_plot_colormap(i / 1000.0, c);
    for (int k = 0; k < 3; ++k) in_range &= c[k] >= 0 && c[k] <= 1;
    double l = luminance(c);
    if (i > 0) {
      rising &= l > prev;
      if (l - prev < min_step) min_step = l - prev;
    }
    prev = l;
  }
  printf("  luminance over 1001 steps: rising %d, smallest step %.2e; channels in [0, 1] %d\n",
         rising, min_step, in_range);
  CHECK(rising);
  CHECK(in_range);
}

static void test_lines(void) {
  printf("line plots\n");
  enum { N = 60 };
  double x[N], y1[N], y2[N], e2[N];
  for (int k = 0; k < N; ++k) {
    x[k] = 1e-9 * pow(10, 6.0 * k / (N - 1)); /* 1 nJ .. 1 mJ */
    y1[k] = 1e4 * pow(x[k] / 1e-9, -0.8);
    y2[k] = 3e3 * pow(x[k] / 1e-9, -1.1) * (1 + 0.2 * lcg());
    e2[k] = 0.3 * y2[k];
  }
  y1[20] = NAN; /* a gap */
  y2[N - 1] = 0; /* skipped on a log axis */
  e2[5] = 2 * y2[5]; /* a bar reaching below 0 */
  bm_series s[2] = {{"impact", N, x, y1, NULL, BM_PLOT_LINE, 0}, {"stress", N, x, y2, e2, BM_PLOT_LINE, 0}};
  bm_plot_def def = {.title = "collision energy spectra", .x_label = "energy, J", .y_label = "collisions per bin", .log_x = 1, .log_y = 1};
  bm_error err = {0};
  const char *path = in_dir("spectra.png");
  int rc = bm_plot_lines(path, &def, s, 2, &err);
  printf("  log-log plot: rc %d (%s)\n", rc, rc ? err.message : "ok");
  CHECK(rc == BM_OK);
  CHECK(!exists(tmp_of(in_dir("spectra.png"))));
  picture p;
  int ok = picture_read(path, &p);
  CHECK(ok);
  if (ok) {
    CHECK(p.w == 960 && p.h == 640);
    check_not_blank("spectra.png", &p);
  }
  cairo_surface_destroy(p.sf);

  /* A histogram: 20 bins, edges in x, the last y closing the last bin. */
  enum { B = 20 };
  double edge[B + 1], count[B + 1], cerr[B + 1];
  for (int k = 0; k <= B; ++k) {
    edge[k] = 0.1 * k;
    double mid = 0.1 * k + 0.05;
    count[k] = k < B ? floor(500 * exp(-(mid - 0.8) * (mid - 0.8) / 0.18)) : 0;
    cerr[k] = sqrt(count[k]);
  }
  bm_series h = {"", B + 1, edge, count, cerr, BM_PLOT_LINE, 0};
  bm_plot_def hd = {.title = "bead speeds", .x_label = "speed, m/s", .y_label = "beads", .steps = 1, .width_px = 640, .height_px = 480};
  path = in_dir("hist.png");
  rc = bm_plot_lines(path, &hd, &h, 1, &err);
  printf("  step histogram: rc %d (%s)\n", rc, rc ? err.message : "ok");
  CHECK(rc == BM_OK);
  ok = picture_read(path, &p);
  CHECK(ok);
  if (ok) {
    CHECK(p.w == 640 && p.h == 480);
    check_not_blank("hist.png", &p);
  }
  cairo_surface_destroy(p.sf);

  /* Nothing to draw. */
  double nan_y[3] = {NAN, INFINITY, NAN}, neg_y[3] = {-1, 0, -2};
  bm_series bad = {"nothing", 3, x, nan_y, NULL, BM_PLOT_LINE, 0};
  path = in_dir("nothing.png");
  rc = bm_plot_lines(path, &hd, &bad, 1, &err);
  printf("  no finite point: rc %d, want %d: %s\n", rc, BM_ERR_ARGUMENT, err.message);
  CHECK(rc == BM_ERR_ARGUMENT);
  CHECK(strstr(err.message, path) != NULL);
  CHECK(!exists(path));
  bad.y = neg_y;
  rc = bm_plot_lines(path, &def, &bad, 1, &err);
  printf("  no positive point on log axes: rc %d, want %d\n", rc, BM_ERR_ARGUMENT);
  CHECK(rc == BM_ERR_ARGUMENT);
  rc = bm_plot_lines(path, &def, NULL, 0, &err);
  printf("  no series: rc %d, want %d\n", rc, BM_ERR_ARGUMENT);
  CHECK(rc == BM_ERR_ARGUMENT);
  CHECK(!exists(path));
}

/* Some pixel within r of picture coordinates (x, y) has colour rgb within 2/255. */
static int colour_near(const picture *p, double x, double y, int r, const double rgb[3]) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      int ix = (int)floor(x) + dx, iy = (int)floor(y) + dy;
      if (ix < 0 || ix >= p->w || iy < 0 || iy >= p->h) continue;
      uint32_t c = pixel(p, ix, iy);
      int got[3] = {(int)(c >> 16 & 255), (int)(c >> 8 & 255), (int)(c & 255)}, ok = 1;
      for (int k = 0; k < 3; ++k) ok &= abs(got[k] - (int)lround(255 * rgb[k])) <= 2;
      if (ok) return 1;
    }
  return 0;
}

/* Curves rising to the top right (E_w against speed): the legend goes where
 * it hides no data, so the last point of the steepest curve stays visible. */
static void test_legend_place(void) {
  printf("legend placement\n");
  enum { N = 11 };
  double x[N], ya[N], yb[N];
  for (int k = 0; k < N; ++k) x[k] = k, ya[k] = k * k, yb[k] = 0.5 * k * k;
  bm_series s[2] = {{"beads.diameter_mm = 3.0", N, x, ya, NULL, BM_PLOT_LINE, 0},
                    {"beads.diameter_mm = 2.0", N, x, yb, NULL, BM_PLOT_LINE, 0}};
  bm_plot_def def = {.title = "rising", .x_label = "speed", .y_label = "E_w", .width_px = 960, .height_px = 640};
  bm_error err = {0};
  const char *path = in_dir("legend.png");
  int rc = bm_plot_lines(path, &def, s, 2, &err);
  CHECK(rc == BM_OK);
  picture p;
  int ok = picture_read(path, &p);
  CHECK(ok);
  if (ok) {
    /* the frame of a 960 x 640 plot: x 88..932, y 48..578 px; ranges padded 5 % */
    const double px = 88 + (10 + 0.5) / 11.0 * 844, py = 578 - (100 + 5) / 110.0 * 530;
    const double blue[3] = {0.05, 0.35, 0.70};
    int seen = colour_near(&p, px, py, 3, blue);
    printf("  last point of the steep curve at (%.0f, %.0f) px: %s\n", px, py,
           seen ? "visible" : "hidden");
    CHECK(seen);
  }
  cairo_surface_destroy(p.sf);
}

static void test_beads(void) {
  printf("bead views\n");
  enum { N = 2000 };
  static double u[N], v[N], depth[N], radius[N], value[N];
  for (int i = 0; i < N; ++i) {
    double r = 0.044 * sqrt(lcg()), phi = 2 * 3.14159265358979 * lcg();
    u[i] = r * cos(phi);
    v[i] = r * sin(phi);
    depth[i] = 0.1 * lcg();
    radius[i] = 0.8e-3 + 0.4e-3 * lcg();
    value[i] = 3.0 * r / 0.044 * (0.7 + 0.3 * lcg()); /* a speed rising outwards */
  }
  value[7] = NAN;   /* drawn grey */
  u[8] = INFINITY;  /* skipped */
  const double circles[] = {0, 0, 0.046, 0, 0, 0.012};
  const double rects[] = {0.012, -0.002, 0.036, 0.002};
  bm_view_def def = {0};
  def.title = "front view through the lid, 1200 rpm, t = 0.050 s";
  def.value_label = "speed, m/s";
  def.u_min = -0.05, def.u_max = 0.05, def.v_min = -0.05, def.v_max = 0.05;
  def.n_circles = 2, def.circles = circles;
  def.n_rects = 1, def.rects = rects;
  int W, H;
  bm_plot_view_size(&def, &W, &H);
  printf("  view size for 900 x 900: %d x %d px\n", W, H);
  CHECK(W > 900 && H >= 900);
  bm_error err = {0};
  const char *path = in_dir("view.png");
  int rc = bm_plot_beads(path, &def, N, u, v, depth, radius, value, &err);
  printf("  2000 beads: rc %d (%s)\n", rc, rc ? err.message : "ok");
  CHECK(rc == BM_OK);
  CHECK(!exists(tmp_of(in_dir("view.png"))));
  picture p;
  int ok = picture_read(path, &p);
  CHECK(ok);
  if (ok) {
    printf("  size %d x %d, want %d x %d\n", p.w, p.h, W, H);
    CHECK(p.w == W && p.h == H);
    check_not_blank("view.png", &p);
  }
  cairo_surface_destroy(p.sf);

  /* n = 0: window, outlines and colour bar only. */
  path = in_dir("empty.png");
  rc = bm_plot_beads(path, &def, 0, NULL, NULL, NULL, NULL, NULL, &err);
  printf("  no beads: rc %d (%s)\n", rc, rc ? err.message : "ok");
  CHECK(rc == BM_OK);
  CHECK(exists(path));

  /* One big bead of known value in a wide window: its colour at its centre,
   * round (1 m in u = 1 m in v), white outside. */
  bm_view_def one = {0};
  one.title = "one bead";
  one.value_label = "value";
  one.u_min = 0, one.u_max = 0.1, one.v_min = 0, one.v_max = 0.05;
  one.value_min = 0, one.value_max = 10;
  one.width_px = 600, one.height_px = 400;
  double bu = 0.03, bv = 0.02, br = 0.01, bval = 3, bdepth = 0;
  path = in_dir("one.png");
  rc = bm_plot_beads(path, &one, 1, &bu, &bv, &bdepth, &br, &bval, &err);
  CHECK(rc == BM_OK);
  ok = picture_read(path, &p);
  CHECK(ok);
  if (ok) {
    bm_plot_view_size(&one, &W, &H);
    printf("  size %d x %d, want %d x %d\n", p.w, p.h, W, H);
    CHECK(p.w == W && p.h == H);
    double want[3], white[3] = {1, 1, 1}, px, py, qx, qy;
    bm_plot_colormap(0.3, want);
    bm_plot_view_pixel(&one, bu, bv, &px, &py);
    check_colour_at("bead centre", &p, px, py, want);
    bm_plot_view_pixel(&one, bu + 0.9 * br, bv, &qx, &qy);
    check_colour_at("bead at +0.9 r in u", &p, qx, qy, want);
    double ru = (qx - px) / 0.9;
    bm_plot_view_pixel(&one, bu, bv + 0.9 * br, &qx, &qy);
    check_colour_at("bead at +0.9 r in v", &p, qx, qy, want);
    double rv = (py - qy) / 0.9;
    CHECK_REL(rv, ru, 1e-9); /* px per m the same both ways */
    bm_plot_view_pixel(&one, bu + 1.15 * br, bv, &qx, &qy);
    check_colour_at("outside at +1.15 r in u", &p, qx, qy, white);
    bm_plot_view_pixel(&one, bu, bv - 1.15 * br, &qx, &qy);
    check_colour_at("outside at -1.15 r in v", &p, qx, qy, white);
  }
  cairo_surface_destroy(p.sf);

  /* Far to near: the nearer bead (smaller depth) covers the farther one,
   * whatever their index order. */
  double tu[2] = {bu, bu}, tv[2] = {bv, bv}, tr[2] = {br, br}, tval[2] = {10, 0}, td[2] = {0, 1};
  path = in_dir("two.png");
  rc = bm_plot_beads(path, &one, 2, tu, tv, td, tr, tval, &err);
  CHECK(rc == BM_OK);
  ok = picture_read(path, &p);
  CHECK(ok);
  if (ok) {
    double want[3], px, py;
    bm_plot_colormap(1.0, want);
    bm_plot_view_pixel(&one, bu, bv, &px, &py);
    check_colour_at("nearer bead on top", &p, px, py, want);
  }
  cairo_surface_destroy(p.sf);

  /* A directory that does not exist: BM_ERR_IO naming the path, no file. */
  char missing[300];
  snprintf(missing, sizeof missing, "%s/no_such_dir/view.png", dir);
  char missing_tmp[310];
  bm_whole_tmp_path(missing, missing_tmp, sizeof missing_tmp);
  memset(&err, 0, sizeof err);
  rc = bm_plot_beads(missing, &one, 1, &bu, &bv, &bdepth, &br, &bval, &err);
  printf("  missing directory: rc %d, want %d: %s\n", rc, BM_ERR_IO, err.message);
  CHECK(rc == BM_ERR_IO);
  CHECK(err.code == BM_ERR_IO);
  CHECK(strstr(err.message, missing) != NULL);
  CHECK(!exists(missing) && !exists(missing_tmp));
  bm_plot_def ld = {.title = "t", .x_label = "x", .y_label = "y"};
  double lx[2] = {0, 1}, ly[2] = {1, 2};
  bm_series ls = {"a", 2, lx, ly, NULL, BM_PLOT_LINE, 0};
  rc = bm_plot_lines(missing, &ld, &ls, 1, &err);
  printf("  missing directory, line plot: rc %d, want %d: %s\n", rc, BM_ERR_IO, err.message);
  CHECK(rc == BM_ERR_IO);
  CHECK(strstr(err.message, missing) != NULL);
  CHECK(!exists(missing) && !exists(missing_tmp));

  /* An empty window is refused. */
  bm_view_def flat = one;
  flat.u_max = flat.u_min;
  rc = bm_plot_beads(in_dir("flat.png"), &flat, 1, &bu, &bv, &bdepth, &br, &bval, &err);
  printf("  empty window: rc %d, want %d\n", rc, BM_ERR_ARGUMENT);
  CHECK(rc == BM_ERR_ARGUMENT);
}

/* The percentile that sets a view's colour scale: linear between order
 * statistics, non-finite values left out. */
static void test_percentile(void) {
  printf("percentile\n");
  const double x[] = {3, 1, NAN, 2, 4, INFINITY};
  double p50 = bm_plot_percentile(x, 6, 50), p0 = bm_plot_percentile(x, 6, 0),
         p100 = bm_plot_percentile(x, 6, 100), p25 = bm_plot_percentile(x, 6, 25);
  printf("  of 1..4 (+ NaN, inf): p0 %g p25 %g p50 %g p100 %g, want 1 1.75 2.5 4\n", p0, p25, p50, p100);
  CHECK(p0 == 1.0 && p25 == 1.75 && p50 == 2.5 && p100 == 4.0);
  static double y[101];
  for (int i = 0; i < 101; ++i) y[i] = 100 - i; /* 0..100, in reverse */
  double p99 = bm_plot_percentile(y, 101, 99);
  printf("  99th of 0..100: %g, want 99\n", p99);
  CHECK(p99 == 99.0);
  const double none[] = {NAN, NAN};
  CHECK(isnan(bm_plot_percentile(none, 2, 50)));
  CHECK(isnan(bm_plot_percentile(x, 6, 101)));
  CHECK(isnan(bm_plot_percentile(x, 6, -1)));
  CHECK(isnan(bm_plot_percentile(x, 0, 50)));
}

/* A view's extras: the ticked axis below adds its band; the turning arrow
 * and a pin's outline are red where they must be. */
static void test_view_extras(void) {
  printf("view extras\n");
  bm_view_def def = {.title = "extras", .value_label = "speed, m/s", .u_min = -0.05, .u_max = 0.05,
                     .v_min = -0.05, .v_max = 0.05, .value_min = 0, .value_max = 1};
  int W0, H0, W, H;
  bm_plot_view_size(&def, &W0, &H0);
  const double marks[2] = {-0.03, 0.04};
  const char *labels[2] = {"front lid", NULL};
  const double bars[5] = {0.01, -0.03, 0.04, -0.03, 0.006}; /* a pin along u at v = -30 mm */
  def.u_axis_label = "axial distance, mm", def.u_axis_unit = 1e-3;
  def.n_u_marks = 2, def.u_marks = marks, def.u_mark_labels = labels;
  def.n_bars = 1, def.bars = bars;
  def.scale_bar_m = 0.01, def.scale_bar_label = "10 mm";
  def.arrow[0] = 0, def.arrow[1] = 0, def.arrow[2] = 0.02, def.arrow[3] = 0, def.arrow[4] = 1.5;
  def.arrow_label = "1200 rpm";
  bm_plot_view_size(&def, &W, &H);
  printf("  size %d x %d without the axis, %d x %d with it\n", W0, H0, W, H);
  CHECK(W == W0 && H == H0 + 60);
  bm_error err = {0};
  const char *path = in_dir("extras.png");
  int rc = bm_plot_beads(path, &def, 0, NULL, NULL, NULL, NULL, NULL, &err);
  CHECK(rc == BM_OK);
  picture p;
  if (!picture_read(path, &p)) {
    CHECK(0);
    return;
  }
  const double red[3] = {0.8, 0.1, 0.1}, white[3] = {1, 1, 1};
  double x, y;
  bm_plot_view_pixel(&def, 0.02 * cos(0.75), 0.02 * sin(0.75), &x, &y); /* mid-arc */
  check_colour_at("arrow mid-arc", &p, x, y, red);
  bm_plot_view_pixel(&def, 0.025, -0.03 + 0.003, &x, &y); /* the pin's upper edge */
  check_colour_at("pin outline", &p, x, y, red);
  bm_plot_view_pixel(&def, 0.025, -0.03, &x, &y); /* inside it: light fill on white */
  check_colour_at("pin inside", &p, x, y, white);
  bm_plot_view_pixel(&def, 0.02 * cos(3.0), 0.02 * sin(3.0), &x, &y); /* where the arc is not */
  check_colour_at("off the arc", &p, x, y, white);
  cairo_surface_destroy(p.sf);
}

/* A time series' extras: the y range given, the warm-up shade and the mean's
 * band at the pixels the axes put them (960 x 640: frame 88 .. 932 across,
 * 48 .. 578 down). */
static void test_window_band(void) {
  printf("shade and band\n");
  double x[11], y[11];
  for (int i = 0; i < 11; ++i) x[i] = i, y[i] = 1.0;
  y[0] = 50.0; /* a start-up spike, off the top */
  bm_series s = {.name = "E_w", .n = 11, .x = x, .y = y};
  bm_plot_def d = {.title = "band", .x_label = "t", .y_label = "y", .y_min = 0, .y_max = 10,
                   .shade_x0 = -1e30, .shade_x1 = 3, .shade_label = "warm-up", .band = 1,
                   .band_y = 5, .band_dy = 2, .band_label = "mean"};
  bm_error err = {0};
  const char *path = in_dir("band.png");
  int rc = bm_plot_lines(path, &d, &s, 1, &err);
  CHECK(rc == BM_OK);
  picture p;
  if (!picture_read(path, &p)) {
    CHECK(0);
    return;
  }
  /* x from the data: 0 .. 10 widened by 5 % a side */
  const double xlo = -0.5, xhi = 10.5;
#define PX(v) (88.0 + ((v) - xlo) / (xhi - xlo) * (932.0 - 88.0))
#define PY(v) (578.0 + (v) / 10.0 * (48.0 - 578.0))
  const double tint[3] = {1 - 0.22 * (1 - 0.05), 1 - 0.22 * (1 - 0.35), 1 - 0.22 * (1 - 0.70)};
  const double shade[3] = {1 - 0.18 * 0.5, 1 - 0.18 * 0.5, 1 - 0.18 * 0.5}, white[3] = {1, 1, 1};
  check_colour_at("inside the band", &p, PX(8.3), PY(6.5), tint);
  check_colour_at("above the band", &p, PX(8.3), PY(7.5), white);
  check_colour_at("in the warm-up", &p, PX(1.5), PY(8.5), shade);
  check_colour_at("in the warm-up and the band", &p, PX(1.5), PY(3.5),
                  (const double[3]){shade[0] - 0.22 * (shade[0] - 0.05), shade[1] - 0.22 * (shade[1] - 0.35),
                                    shade[2] - 0.22 * (shade[2] - 0.70)});
#undef PX
#undef PY
  cairo_surface_destroy(p.sf);
  bm_plot_def bad = {.title = "log", .log_y = 1, .y_min = 1, .y_max = 10};
  rc = bm_plot_lines(in_dir("bad.png"), &bad, &s, 1, &err);
  printf("  a y range on a log axis: rc %d, want %d\n", rc, BM_ERR_ARGUMENT);
  CHECK(rc == BM_ERR_ARGUMENT);
  CHECK(!exists(in_dir("bad.png")));
}

/* A cell map: each cell's colour at its centre pixel, grey for no value,
 * equal scales, and the refusals. */
static void test_cells(void) {
  printf("cell map\n");
  const double xe[4] = {0, 10, 20, 40}, ye[3] = {0, 5, 10}; /* mm: unequal widths */
  const double val[6] = {0.0, 0.5, 1.0, /* bottom row */ 0.25, NAN, 2.0 /* above the range */};
  bm_map_def d = {.title = "map", .x_label = "axial, mm", .y_label = "r, mm", .value_label = "speed",
                  .nx = 3, .ny = 2, .x_edges = xe, .y_edges = ye, .value_min = 0, .value_max = 1};
  int W, H;
  bm_plot_map_size(&d, &W, &H);
  double xa, ya, xb, yb;
  bm_plot_map_pixel(&d, 0, 0, &xa, &ya);
  bm_plot_map_pixel(&d, 40, 10, &xb, &yb);
  printf("  %d x %d px; frame (%.1f, %.1f) .. (%.1f, %.1f)\n", W, H, xa, ya, xb, yb);
  CHECK(W == 960 && H > 0 && H < 640);
  CHECK_REL((xb - xa) / 40.0, (ya - yb) / 10.0, 1e-12); /* 1 mm across = 1 mm up */
  bm_error err = {0};
  const char *path = in_dir("cells.png");
  int rc = bm_plot_cells(path, &d, val, &err);
  printf("  rc %d (%s)\n", rc, rc ? err.message : "ok");
  CHECK(rc == BM_OK);
  CHECK(!exists(tmp_of(in_dir("cells.png"))));
  picture p;
  if (!picture_read(path, &p)) {
    CHECK(0);
    return;
  }
  CHECK(p.w == W && p.h == H);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      double c[3] = {0.82, 0.82, 0.82}, x, y;
      if (isfinite(val[3 * j + i])) bm_plot_colormap(val[3 * j + i], c);
      bm_plot_map_pixel(&d, 0.5 * (xe[i] + xe[i + 1]), 0.5 * (ye[j] + ye[j + 1]), &x, &y);
      char what[64];
      snprintf(what, sizeof what, "cell (%d, %d) = %g", i, j, val[3 * j + i]);
      check_colour_at(what, &p, x, y, c);
    }
  cairo_surface_destroy(p.sf);
  const double bad_e[4] = {0, 10, 10, 40};
  bm_map_def bad = d;
  bad.x_edges = bad_e;
  rc = bm_plot_cells(in_dir("bad_cells.png"), &bad, val, &err);
  printf("  edges that do not rise: rc %d, want %d\n", rc, BM_ERR_ARGUMENT);
  CHECK(rc == BM_ERR_ARGUMENT && !exists(in_dir("bad_cells.png")));
  bad = d;
  bad.nx = 0;
  CHECK(bm_plot_cells(in_dir("bad_cells.png"), &bad, val, &err) == BM_ERR_ARGUMENT);
}

/* The whole of a small file, NUL-terminated (NULL when unreadable). */
static char *slurp(const char *path, long *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *len = ftell(f);
  rewind(f);
  char *b = malloc((size_t)*len + 1);
  if (b && fread(b, 1, (size_t)*len, f) != (size_t)*len) *len = -1;
  fclose(f);
  if (b) b[*len > 0 ? *len : 0] = '\0';
  return b;
}

/* Well-formed XML, as far as tags go: every element closed in order,
 * attribute values quoted, one root; counts the elements named want[k].
 * Returns the root's name's first letters in root (or "" when not
 * well-formed). */
static int xml_well_formed(const char *s, char *root, size_t root_size, const char *const *want,
                           int n_want, int *counts) {
  enum { DEPTH = 256 };
  char stack[DEPTH][32];
  int depth = 0, roots = 0;
  root[0] = '\0';
  for (const char *c = s; *c; ++c) {
    if (*c != '<') continue;
    if (!strncmp(c, "<?", 2)) { c = strstr(c, "?>"); if (!c) return 0; ++c; continue; }
    if (!strncmp(c, "<!--", 4)) { c = strstr(c, "-->"); if (!c) return 0; c += 2; continue; }
    if (!strncmp(c, "<![CDATA[", 9)) { c = strstr(c, "]]>"); if (!c) return 0; c += 2; continue; }
    if (!strncmp(c, "<!", 2)) { c = strchr(c, '>'); if (!c) return 0; continue; } /* a DOCTYPE */
    const int closing = c[1] == '/';
    const char *n0 = c + 1 + closing, *n1 = n0;
    while (*n1 && !strchr(" \t\r\n/>", *n1)) ++n1;
    if (n1 == n0 || n1 - n0 >= 32) return 0;
    char name[32];
    memcpy(name, n0, (size_t)(n1 - n0));
    name[n1 - n0] = '\0';
    const char *e = n1; /* to the tag's end, past quoted values */
    char q = 0;
    while (*e && (q || *e != '>')) {
      if (q && *e == q) q = 0;
      else if (!q && (*e == '"' || *e == '\'')) q = *e;
      else if (!q && *e == '<') return 0;
      ++e;
    }
    if (!*e) return 0;
    const int self = e[-1] == '/';
    if (closing) {
      if (depth == 0 || strcmp(stack[depth - 1], name)) return 0;
      --depth;
    } else {
      if (depth == 0 && ++roots == 1) snprintf(root, root_size, "%s", name);
      if (depth == 0 && roots > 1) return 0;
      for (int k = 0; k < n_want; ++k) counts[k] += !strcmp(name, want[k]);
      if (!self) {
        if (depth == DEPTH) return 0;
        snprintf(stack[depth++], 32, "%s", name);
      }
    }
    c = e;
  }
  return depth == 0 && roots == 1;
}

/* The same picture as SVG and PDF, by the path's ending: whole files (no
 * .tmp left), an SVG of well-formed XML with an svg root, paths and
 * glyphs, a PDF that starts %PDF-; and the well-formedness check itself
 * fails on broken XML. */
static void test_formats(void) {
  printf("formats\n");
  const char *const want[3] = {"svg", "path", "g"};
  int counts[3] = {0, 0, 0};
  char root[32];
  CHECK(!xml_well_formed("<svg><g></svg></g>", root, sizeof root, want, 3, counts));
  CHECK(!xml_well_formed("<svg a=\"1\"><g>", root, sizeof root, want, 3, counts));
  CHECK(!xml_well_formed("<svg/><svg/>", root, sizeof root, want, 3, counts));
  CHECK(xml_well_formed("<?xml version=\"1.0\"?><svg a=\"x>y\"><g/></svg>", root, sizeof root, want, 3,
                        counts));
  double x[20], y[20];
  for (int i = 0; i < 20; ++i) x[i] = i, y[i] = sin(0.3 * i);
  bm_series s = {.name = "sine", .n = 20, .x = x, .y = y};
  bm_plot_def d = {.title = "formats", .x_label = "x", .y_label = "y", .band = 1, .band_y = 0, .band_dy = 0.2};
  const double xe[3] = {0, 1, 2}, ye[2] = {0, 1}, val[2] = {0.2, 0.8};
  bm_map_def md = {.title = "map", .x_label = "x", .y_label = "y", .value_label = "v", .nx = 2, .ny = 1,
                   .x_edges = xe, .y_edges = ye};
  const double bu[2] = {0, 0.01}, bv[2] = {0, 0}, br[2] = {0.004, 0.004}, bval[2] = {0, 1};
  bm_view_def vd = {.title = "view", .value_label = "v", .u_min = -0.02, .u_max = 0.03, .v_min = -0.02,
                    .v_max = 0.02};
  const char *names[3] = {"lines", "map", "view"};
  for (int k = 0; k < 3; ++k) {
    char svg[300], pdf[300], tmp[310];
    snprintf(svg, sizeof svg, "%s", in_dir(names[k]));
    strcat(svg, ".svg");
    snprintf(pdf, sizeof pdf, "%s", in_dir(names[k]));
    strcat(pdf, ".pdf");
    bm_error err = {0};
    int rc1, rc2;
    if (k == 0) rc1 = bm_plot_lines(svg, &d, &s, 1, &err), rc2 = bm_plot_lines(pdf, &d, &s, 1, &err);
    else if (k == 1) rc1 = bm_plot_cells(svg, &md, val, &err), rc2 = bm_plot_cells(pdf, &md, val, &err);
    else rc1 = bm_plot_beads(svg, &vd, 2, bu, bv, NULL, br, bval, &err),
         rc2 = bm_plot_beads(pdf, &vd, 2, bu, bv, NULL, br, bval, &err);
    CHECK(rc1 == BM_OK && rc2 == BM_OK);
    bm_whole_tmp_path(svg, tmp, sizeof tmp);
    CHECK(!exists(tmp));
    bm_whole_tmp_path(pdf, tmp, sizeof tmp);
    CHECK(!exists(tmp));
    long n = 0;
    char *b = slurp(svg, &n);
    int c[3] = {0, 0, 0};
    const int ok = b && xml_well_formed(b, root, sizeof root, want, 3, c);
    printf("  %s.svg: %ld bytes, well-formed %d, root <%s>, %d path, %d g\n", names[k], n, ok, root, c[1], c[2]);
    CHECK(ok && !strcmp(root, "svg") && c[0] == 1 && c[1] >= 1 && c[2] >= 1);
    free(b);
    b = slurp(pdf, &n);
    printf("  %s.pdf: %ld bytes, starts %.8s\n", names[k], n, b ? b : "(unreadable)");
    CHECK(b && n > 100 && !strncmp(b, "%PDF-", 5));
    CHECK(b && n > 16 && strstr(b + n - 16, "%%EOF") != NULL); /* finished, not cut off */
    free(b);
    remove(svg);
    remove(pdf);
  }
  bm_error err = {0};
  int rc = bm_plot_lines(in_dir("no_such_dir/x.svg"), &d, &s, 1, &err);
  printf("  missing directory, SVG: rc %d, want %d: %s\n", rc, BM_ERR_IO, err.message);
  CHECK(rc == BM_ERR_IO);
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f) return;
  fputs(text, f);
  fclose(f);
}

/* Same bytes (two pictures drawn alike)? */
static int same_file(const char *a, const char *b) {
  long na = 0, nb = 0;
  char *x = slurp(a, &na), *y = slurp(b, &nb);
  const int same = x && y && na == nb && na > 0 && !memcmp(x, y, (size_t)na);
  free(x);
  free(y);
  return same;
}

/* A run folder's plots from its files (bm_pictures_plots_as): the rules
 * that pick what is drawn. */
static void test_run_plots(void) {
  printf("a run folder's plots\n");
  char a[300], b[300], c[300];
  snprintf(a, sizeof a, "%s/run_a", dir);
  snprintf(b, sizeof b, "%s/run_b", dir);
  snprintf(c, sizeof c, "%s/run_c", dir);
  CHECK(mkdir(a, 0755) == 0 && mkdir(b, 0755) == 0 && mkdir(c, 0755) == 0);
  char path[400];
  /* the time series: power all zero (the agitator stands) */
  const char *ts = "t_end_s,in_window,E_w_J_per_kg_s,power_W\n0.01,0,900,0\n0.02,0,300,0\n0.03,1,110,0\n"
                   "0.04,1,90,0\n0.05,1,105,0\n0.06,1,95,0\n";
  const char *const dirs[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    snprintf(path, sizeof path, "%s/timeseries.csv", dirs[k]);
    write_text(path, ts);
  }
  /* E_w's standard error under its new name (a), its old one (b), none (c) */
  snprintf(path, sizeof path, "%s/summary.json", a);
  write_text(path, "{\"warmup_s\": 0.025, \"E_w_J_per_kg_s\": 100, \"E_w_stderr_J_per_kg_s\": 4, "
                   "\"agitator_speed_rpm\": 0}\n");
  snprintf(path, sizeof path, "%s/summary.json", b);
  write_text(path, "{\"warmup_s\": 0.025, \"E_w_J_per_kg_s\": 100, \"E_w_stderr\": 4, \"agitator_speed_rpm\": 0}\n");
  snprintf(path, sizeof path, "%s/summary.json", c);
  write_text(path, "{\"warmup_s\": 0.025, \"E_w_J_per_kg_s\": 100, \"agitator_speed_rpm\": 0}\n");
  /* profiles with the SD column (a, b) and without (c) */
  const char *probe_sd = "position_m,bead_samples,speed_m_s,view_speed_m_s,speed_sd_m_s\n0.001,100,0.2,0.2,0.05\n"
                         "0.003,120,0.4,0.4,0.1\n0.005,10,0.5,0.5,0.2\n0.007,90,0.3,0.3,0.08\n";
  const char *probe = "position_m,bead_samples,speed_m_s,view_speed_m_s\n0.001,100,0.2,0.2\n"
                      "0.003,120,0.4,0.4\n0.005,10,0.5,0.5\n0.007,90,0.3,0.3\n";
  for (int k = 0; k < 3; ++k) {
    snprintf(path, sizeof path, "%s/probe_bottom.csv", dirs[k]);
    write_text(path, k < 2 ? probe_sd : probe);
  }
  /* a field of 1 radius x 2 axial x 2 angle bins: at t = 5 mm speeds 1 (3
   * samples) and 3 (1 sample), weighted mean 1.5 (plain: 2); at t = 15 mm
   * 3 and 3; solid fractions 0.2 and 0.4 (mean 0.3), 0.6 and 0.6 */
  snprintf(path, sizeof path, "%s/field.csv", a);
  write_text(path, "# field\nr_m,theta_rad,t_m,solid_fraction,bead_samples,speed_m_s\n"
                   "0.005,0,0.005,0.2,3,1\n0.005,3,0.005,0.4,1,3\n0.005,0,0.015,0.6,5,3\n0.005,3,0.015,0.6,5,3\n");
  snprintf(path, sizeof path, "%s/config.yaml", a);
  write_text(path, "# a run's configuration\noutput:\n  pictures: true\n  picture_formats: [png, pdf]\n");
  const int fa = bm_pictures_formats(a), fb = bm_pictures_formats(b);
  printf("  formats: %d from [png, pdf], %d with no config.yaml (want %d, %d)\n", fa, fb,
         BM_PLOT_PNG | BM_PLOT_PDF, BM_PLOT_PNG);
  CHECK(fa == (BM_PLOT_PNG | BM_PLOT_PDF) && fb == BM_PLOT_PNG);
  bm_error err = {0};
  for (int k = 0; k < 3; ++k) {
    const int rc = bm_pictures_plots_as(dirs[k], BM_PLOT_PNG, &err);
    printf("  %s: rc %d (%s)\n", dirs[k], rc, rc ? err.message : "ok");
    CHECK(rc == BM_OK);
  }
  char pa[400], pb[400], pc[400];
#define IN3(name)                                                                                  \
  (snprintf(pa, sizeof pa, "%s/%s", a, name), snprintf(pb, sizeof pb, "%s/%s", b, name),          \
   snprintf(pc, sizeof pc, "%s/%s", c, name))
  IN3("ew.png");
  CHECK(exists(pa) && exists(pb) && exists(pc));
  printf("  ew.png: new name = old name %d (want 1), = without a standard error %d (want 0)\n",
         same_file(pa, pb), same_file(pa, pc));
  CHECK(same_file(pa, pb));
  CHECK(!same_file(pa, pc));
  IN3("power.png");
  printf("  power.png with the agitator standing: %d (want 0)\n", exists(pa));
  CHECK(!exists(pa) && !exists(pc));
  IN3("profile_bottom.png");
  printf("  profile_bottom.png: with SD bars = without %d (want 0)\n", same_file(pa, pc));
  CHECK(exists(pa) && exists(pc) && !same_file(pa, pc));
  IN3("field_map_speed.png");
  CHECK(!exists(pb)); /* no field.csv, no map */
  picture p;
  if (picture_read(pa, &p)) {
    const double xe[3] = {0, 10, 20}, ye[2] = {0, 10}; /* mm */
    bm_map_def md = {.nx = 2, .ny = 1, .x_edges = xe, .y_edges = ye};
    double x, y, want[3];
    bm_plot_map_pixel(&md, 5, 5, &x, &y);
    bm_plot_colormap(1.5 / 3.0, want);
    check_colour_at("speed at 5 mm: 1.5 of 0..3", &p, x, y, want);
    bm_plot_map_pixel(&md, 15, 5, &x, &y);
    bm_plot_colormap(1.0, want);
    check_colour_at("speed at 15 mm: 3 of 0..3", &p, x, y, want);
    cairo_surface_destroy(p.sf);
  } else {
    CHECK(0);
  }
  IN3("field_map_solid.png");
  if (picture_read(pa, &p)) {
    const double xe[3] = {0, 10, 20}, ye[2] = {0, 10};
    bm_map_def md = {.nx = 2, .ny = 1, .x_edges = xe, .y_edges = ye};
    double x, y, want[3];
    bm_plot_map_pixel(&md, 5, 5, &x, &y);
    bm_plot_colormap(0.3 / 0.6, want);
    check_colour_at("solid fraction at 5 mm: 0.3 of 0..0.6", &p, x, y, want);
    cairo_surface_destroy(p.sf);
  } else {
    CHECK(0);
  }
#undef IN3
  if (!check_failures && !getenv("BM_KEEP_PICTURES")) {
    const char *const names[] = {"timeseries.csv", "summary.json", "probe_bottom.csv", "field.csv",
                                 "config.yaml", "ew.png", "profile_bottom.png", "field_map_speed.png",
                                 "field_map_solid.png"};
    for (int k = 0; k < 3; ++k) {
      for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", dirs[k], names[i]);
        remove(path);
      }
      rmdir(dirs[k]);
    }
  }
}

/* wear.png and wear_impact.png from a hand-made wear.csv: two pins of six
 * 1 mm bins from a root 5 mm off the axis x 12 of 30 deg, all cold but one
 * tangential bin of pin0 (3.5 mm up, 60 deg: the mean of the pins there is
 * the map's top) and one impact bin of pin1 (0.5 mm up, 330 deg = -30); the
 * shaft's hot rows must not count. A disc mill's file (no pin rows): no
 * picture. */
static void test_wear_map(void) {
  printf("wear map of the pins\n");
  char a[300], b[300], path[400];
  snprintf(a, sizeof a, "%s/wear_pins", dir);
  snprintf(b, sizeof b, "%s/wear_discs", dir);
  CHECK(mkdir(a, 0755) == 0 && mkdir(b, 0755) == 0);
  const char *head = "part,part_kind,surface,along_mm,angle_deg,area_m2,onsets,impact_J,tangential_J,impact_W_m2,"
                     "tangential_W_m2\n";
  size_t cap = 64000, len = 0;
  char *csv = malloc(cap);
  CHECK(csv != NULL);
  if (!csv) return;
  len += (size_t)snprintf(csv + len, cap - len, "%s", head);
  for (int j = 0; j < 12; ++j) /* the shaft: hot everywhere */
    len += (size_t)snprintf(csv + len, cap - len, "shaft,shaft,side,10,%d,1e-5,1,1,1,9e9,9e9\n", 30 * j);
  for (int pin = 0; pin < 2; ++pin) {
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 12; ++j) {
        const int hot_t = pin == 0 && i == 3 && j == 2, hot_i = pin == 1 && i == 0 && j == 11;
        len += (size_t)snprintf(csv + len, cap - len, "pin%d,pin,side,%.1f,%d,1e-6,0,0,0,%g,%g\n", pin, 5.5 + i,
                                30 * j, hot_i ? 200.0 : 0.0, hot_t ? 1000.0 : 0.0);
      }
    len += (size_t)snprintf(csv + len, cap - len, "pin%d,pin,tip,11,0,2e-6,0,0,0,7,7\n", pin);
  }
  snprintf(path, sizeof path, "%s/wear.csv", a);
  write_text(path, csv);
  snprintf(path, sizeof path, "%s/wear.csv", b);
  write_text(path, "part,part_kind,surface,along_mm,angle_deg,area_m2,onsets,impact_J,tangential_J,impact_W_m2,"
                   "tangential_W_m2\nshaft,shaft,side,10,0,1e-5,1,1,1,5,5\ndisc0,disc,rim,20,0,1e-5,1,1,1,5,5\n");
  free(csv);
  bm_error err = {0};
  CHECK(bm_pictures_plots_as(a, BM_PLOT_PNG, &err) == BM_OK);
  CHECK(bm_pictures_plots_as(b, BM_PLOT_PNG, &err) == BM_OK);
  snprintf(path, sizeof path, "%s/wear.png", b);
  printf("  no pin rows: wear.png %d (want 0)\n", exists(path));
  CHECK(!exists(path));
  snprintf(path, sizeof path, "%s/wear_impact.png", b);
  CHECK(!exists(path));
  /* where a point lands depends only on the frame: -180..180 deg x 0..6 mm */
  const double xe[2] = {-180, 180}, ye[2] = {0, 6};
  const bm_map_def md = {.nx = 1, .ny = 1, .x_edges = xe, .y_edges = ye, .free_aspect = 1, .height_px = 560};
  double top[3], bottom[3], x, y;
  bm_plot_colormap(1.0, top);
  bm_plot_colormap(0.0, bottom);
  picture p;
  snprintf(path, sizeof path, "%s/wear.png", a);
  if (picture_read(path, &p)) {
    bm_plot_map_pixel(&md, 60, 3.5, &x, &y);
    check_colour_at("tangential, hot bin (60 deg, 3.5 mm)", &p, x, y, top);
    bm_plot_map_pixel(&md, -30, 0.5, &x, &y);
    check_colour_at("tangential, the impact's bin (-30 deg, 0.5 mm)", &p, x, y, bottom);
    bm_plot_map_pixel(&md, 175, 5.5, &x, &y);
    check_colour_at("tangential, 180 deg bin at the right edge", &p, x, y, bottom);
    bm_plot_map_pixel(&md, 60, 2.5, &x, &y);
    check_colour_at("tangential, below the hot bin", &p, x, y, bottom);
    cairo_surface_destroy(p.sf);
  } else {
    CHECK(0);
  }
  snprintf(path, sizeof path, "%s/wear_impact.png", a);
  if (picture_read(path, &p)) {
    bm_plot_map_pixel(&md, -30, 0.5, &x, &y);
    check_colour_at("impact, hot bin (-30 deg, 0.5 mm)", &p, x, y, top);
    bm_plot_map_pixel(&md, 60, 3.5, &x, &y);
    check_colour_at("impact, the tangential's bin", &p, x, y, bottom);
    cairo_surface_destroy(p.sf);
  } else {
    CHECK(0);
  }
  if (!check_failures && !getenv("BM_KEEP_PICTURES")) {
    const char *const names[] = {"wear.csv", "wear.png", "wear_impact.png"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
      snprintf(path, sizeof path, "%s/%s", a, names[i]);
      remove(path);
      snprintf(path, sizeof path, "%s/%s", b, names[i]);
      remove(path);
    }
    rmdir(a);
    rmdir(b);
  }
}

/* output.picture_formats: a list of png, svg, pdf as BM_PLOT_* bits, [png]
 * by default, written to the effective configuration so that the run's
 * pictures (bm_pictures_formats) and a reload read it back; a bad or empty
 * list is refused with the names allowed. */
static void test_formats_key(void) {
  printf("output.picture_formats\n");
  bm_error err = {0};
  bm_case *c = bm_case_load(NULL, NULL, 0, &err);
  CHECK(c && bm_case_output(c)->picture_formats == BM_PLOT_PNG);
  bm_case_free(c);
  const char *set[] = {"output.picture_formats=[svg, pdf]"};
  c = bm_case_load(NULL, set, 1, &err);
  CHECK(c != NULL);
  if (c) {
    printf("  [svg, pdf]: %d, want %d\n", bm_case_output(c)->picture_formats, BM_PLOT_SVG | BM_PLOT_PDF);
    CHECK(bm_case_output(c)->picture_formats == (BM_PLOT_SVG | BM_PLOT_PDF));
    char sub[300], cfg[320];
    snprintf(sub, sizeof sub, "%s/key", dir);
    CHECK(mkdir(sub, 0755) == 0);
    snprintf(cfg, sizeof cfg, "%s/config.yaml", sub);
    CHECK(bm_case_write_effective(c, cfg, &err) == BM_OK);
    const int f = bm_pictures_formats(sub);
    printf("  read back from config.yaml: %d\n", f);
    CHECK(f == (BM_PLOT_SVG | BM_PLOT_PDF));
    bm_case *back = bm_case_load(cfg, NULL, 0, &err);
    CHECK(back && bm_case_output(back)->picture_formats == (BM_PLOT_SVG | BM_PLOT_PDF));
    bm_case_free(back);
    remove(cfg);
    rmdir(sub);
  }
  bm_case_free(c);
  const char *bad[] = {"output.picture_formats=[png, gif]", "output.picture_formats=[]"};
  for (int k = 0; k < 2; ++k) {
    c = bm_case_load(NULL, &bad[k], 1, &err);
    printf("  %s: %s\n", bad[k], c ? "accepted" : err.message);
    CHECK(c == NULL && strstr(err.message, "png, svg, pdf") != NULL);
    bm_case_free(c);
  }
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/test_plot.XXXXXX");
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 1;
  }
  printf("pictures in %s\n", dir);
  test_colormap();
  test_lines();
  test_legend_place();
  test_beads();
  test_percentile();
  test_view_extras();
  test_window_band();
  test_cells();
  test_formats();
  test_run_plots();
  test_wear_map();
  test_formats_key();
  /* Keep the pictures of a failed run (or with BM_KEEP_PICTURES set) to look at. */
  if (!check_failures && !getenv("BM_KEEP_PICTURES")) {
    const char *names[] = {"spectra.png", "hist.png", "view.png", "empty.png", "one.png", "two.png", "extras.png", "band.png", "cells.png"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) remove(in_dir(names[i]));
    rmdir(dir);
  }
  cairo_debug_reset_static_data();
  return check_summary("test_plot");
}
