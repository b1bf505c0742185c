/* PNG pictures with cairo: XY line plots and coloured bead views. */
#include "beadmill/plot.h"

#ifdef BM_HAVE_CAIRO
#include <cairo.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#endif
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/wholefile.h"

#define PLOT_PI 3.14159265358979323846

/* ------------------------------------------------------------ colour map */

/* Own control points, blue-violet -> blue -> teal -> green -> yellow, chosen
 * so that CIE lightness L* rises evenly with t, 15 to 91 at the points (the
 * map reads in grey too, and equal steps in value look equal). The colour
 * bar uses the same points as a cairo gradient, which interpolates linearly
 * in the same (sRGB) space, so bar and beads agree exactly. */
static const double cmap_pts[][4] = {
    {0.00, 0.27, 0.01, 0.33}, {0.14, 0.29, 0.17, 0.49}, {0.28, 0.26, 0.32, 0.57},
    {0.42, 0.20, 0.46, 0.61}, {0.56, 0.15, 0.60, 0.61}, {0.70, 0.18, 0.73, 0.56},
    {0.84, 0.46, 0.85, 0.38}, {1.00, 0.98, 0.91, 0.14},
};
#define CMAP_N ((int)(sizeof cmap_pts / sizeof cmap_pts[0]))

void bm_plot_colormap(double t, double rgb[3]) {
  if (!(t > 0.0)) t = 0.0; /* also NaN */
  if (t > 1.0) t = 1.0;
  int k = 0;
  while (k < CMAP_N - 2 && t > cmap_pts[k + 1][0]) ++k;
  const double *a = cmap_pts[k], *b = cmap_pts[k + 1];
  double f = (t - a[0]) / (b[0] - a[0]);
  for (int c = 0; c < 3; ++c) rgb[c] = a[c + 1] + f * (b[c + 1] - a[c + 1]);
}

static int cmp_double(const void *pa, const void *pb) {
  const double a = *(const double *)pa, b = *(const double *)pb;
  return (a > b) - (a < b);
}

double bm_plot_percentile(const double *x, int n, double p) {
  if (!x || n <= 0 || !(p >= 0.0 && p <= 100.0)) return NAN;
  double *s = malloc(sizeof(double) * (size_t)n);
  if (!s) return NAN;
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (isfinite(x[i])) s[m++] = x[i];
  double q = NAN;
  if (m > 0) {
    qsort(s, (size_t)m, sizeof *s, cmp_double);
    const double rank = p / 100.0 * (m - 1);
    const int k = (int)floor(rank);
    q = k + 1 < m ? s[k] + (rank - k) * (s[k + 1] - s[k]) : s[m - 1];
  }
  free(s);
  return q;
}

int bm_plot_available(void) {
#ifdef BM_HAVE_CAIRO
  return 1;
#else
  return 0;
#endif
}

#ifdef BM_HAVE_CAIRO
/* ------------------------------------------------------------ common bits */

static int size_ok(int px) { return px == 0 || (px >= BM_PLOT_MIN_PX && px <= BM_PLOT_MAX_PX); }

/* Numbers for labels: %g, with the exponent tidied ("1e-06" -> "1e-6") and
 * rounding noise near zero shown as 0. */
static void fmt_num(double v, double unit, char *buf, size_t size) {
  if (fabs(v) < 1e-9 * unit) v = 0.0;
  snprintf(buf, size, "%g", v);
  char *e = strchr(buf, 'e');
  if (!e) return;
  char *d = e + 1; /* drop a '+' and leading zeros of the exponent, in place */
  if (*d == '+') memmove(d, d + 1, strlen(d));
  if (*d == '-') ++d;
  while (d[0] == '0' && d[1] != '\0') memmove(d, d + 1, strlen(d));
}

/* Text anchored at (x, y): ha 0/0.5/1 = left/centre/right, va 0/0.5/1 = top
 * of capitals/middle/baseline; vertical runs bottom to top. A fixed cap
 * height (not each string's ink box) keeps a row of labels on one baseline. */
static void text_at(cairo_t *cr, const char *s, double x, double y, double ha, double va,
                    int vertical) {
  if (!s || !*s) return;
  cairo_text_extents_t te;
  cairo_font_extents_t fe;
  cairo_text_extents(cr, s, &te);
  cairo_font_extents(cr, &fe);
  double cap = 0.72 * fe.ascent;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -0.5 * PLOT_PI);
  cairo_move_to(cr, -ha * te.x_advance, (1.0 - va) * cap);
  cairo_show_text(cr, s);
  cairo_restore(cr);
}

static double text_width(cairo_t *cr, const char *s) {
  cairo_text_extents_t te;
  cairo_text_extents(cr, s, &te);
  return te.x_advance;
}

static void font(cairo_t *cr, double size_px, int bold) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

/* cairo's output stream into the whole file being written. */
typedef struct png_sink {
  FILE *f;
  int failed;
} png_sink;

/* A picture being drawn: a PNG in memory (written when closed), or an SVG
 * or PDF streamed into its whole file (path.tmp, renamed when finished). */
typedef struct canvas {
  const char *path;
  int vector;
  cairo_surface_t *sf;
  cairo_t *cr;
  bm_whole_file wf;
  png_sink sink;
} canvas;

/* The file's format by its ending: .svg, .pdf, else PNG. */
static int format_of(const char *path) {
  const size_t n = strlen(path);
  if (n >= 4 && !strcmp(path + n - 4, ".svg")) return BM_PLOT_SVG;
  if (n >= 4 && !strcmp(path + n - 4, ".pdf")) return BM_PLOT_PDF;
  return BM_PLOT_PNG;
}

static cairo_status_t sink_write(void *closure, const unsigned char *data, unsigned int len) {
  png_sink *s = closure;
  if (!s->f || fwrite(data, 1, len, s->f) != len) {
    s->failed = 1;
    return CAIRO_STATUS_WRITE_ERROR;
  }
  return CAIRO_STATUS_SUCCESS;
}

/* A white canvas of w x h px (points for SVG and PDF) with its context;
 * BM_OK or an error naming path, nothing left behind. */
static bm_error_code canvas_open(canvas *cv, const char *path, int w, int h, bm_error *err) {
  memset(cv, 0, sizeof *cv);
  cv->path = path;
  const int fmt = format_of(path);
  cv->vector = fmt != BM_PLOT_PNG;
  if (cv->vector) {
    cv->sink.f = bm_whole_open(&cv->wf, path, "wb", err);
    if (!cv->sink.f) return BM_ERR_IO;
    cv->sf = fmt == BM_PLOT_SVG ? cairo_svg_surface_create_for_stream(sink_write, &cv->sink, w, h)
                                : cairo_pdf_surface_create_for_stream(sink_write, &cv->sink, w, h);
  } else {
    cv->sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  }
  cairo_status_t st = cairo_surface_status(cv->sf);
  if (st == CAIRO_STATUS_SUCCESS) {
    cv->cr = cairo_create(cv->sf);
    st = cairo_status(cv->cr);
    if (st != CAIRO_STATUS_SUCCESS) cairo_destroy(cv->cr);
  }
  if (st != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(cv->sf);
    if (cv->vector) bm_whole_close(&cv->wf, 1, NULL);
    cv->sf = NULL;
    cv->cr = NULL;
    return bm_error_set(err, st == CAIRO_STATUS_NO_MEMORY ? BM_ERR_MEMORY : BM_ERR_IO,
                        "%s: cannot make a %d x %d picture: %s", path, w, h,
                        cairo_status_to_string(st));
  }
  cairo_set_source_rgb(cv->cr, 1, 1, 1);
  cairo_paint(cv->cr);
  return BM_OK;
}

/* Finish the drawing and write it as a whole file (path.tmp renamed to path,
 * core/wholefile.h); frees the canvas. */
static bm_error_code canvas_close(canvas *cv, bm_error *err) {
  const char *path = cv->path;
  cairo_surface_t *sf = cv->sf;
  cairo_status_t st = cairo_status(cv->cr);
  cairo_destroy(cv->cr);
  if (cv->vector) cairo_surface_finish(sf); /* the last of the stream */
  else cairo_surface_flush(sf);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(sf);
  if (cv->vector) {
    cairo_surface_destroy(sf);
    const int failed = st != CAIRO_STATUS_SUCCESS || cv->sink.failed;
    if (st != CAIRO_STATUS_SUCCESS && !cv->sink.failed) {
      bm_whole_close(&cv->wf, 1, NULL);
      return bm_error_set(err, st == CAIRO_STATUS_NO_MEMORY ? BM_ERR_MEMORY : BM_ERR_IO,
                          "%s: cannot draw: %s", path, cairo_status_to_string(st));
    }
    return bm_whole_close(&cv->wf, failed, err) ? BM_ERR_IO : BM_OK;
  }
  if (st != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(sf);
    return bm_error_set(err, st == CAIRO_STATUS_NO_MEMORY ? BM_ERR_MEMORY : BM_ERR_IO,
                        "%s: cannot draw: %s", path, cairo_status_to_string(st));
  }
  bm_whole_file wf;
  png_sink sink = {bm_whole_open(&wf, path, "wb", err), 0};
  if (!sink.f) {
    cairo_surface_destroy(sf);
    return BM_ERR_IO;
  }
  st = cairo_surface_write_to_png_stream(sf, sink_write, &sink);
  cairo_surface_destroy(sf);
  if (st != CAIRO_STATUS_SUCCESS && !sink.failed) { /* cairo's own failure, not a write */
    bm_whole_close(&wf, 1, NULL);
    return bm_error_set(err, st == CAIRO_STATUS_NO_MEMORY ? BM_ERR_MEMORY : BM_ERR_IO,
                        "%s: cannot write: %s", path, cairo_status_to_string(st));
  }
  return bm_whole_close(&wf, sink.failed, err) ? BM_ERR_IO : BM_OK;
}

/* ------------------------------------------------------------ ticks */

#define MAX_TICKS 128

typedef struct tick {
  double pos;    /* in axis units: the value, or log10 of it on a log axis */
  int labelled;  /* major tick with a label (and a grid line) */
  char label[32];
} tick;

typedef struct ticks {
  int n;
  tick t[MAX_TICKS];
} ticks;

static void tick_add(ticks *tk, double pos, int labelled, double value, double unit) {
  if (tk->n >= MAX_TICKS) return;
  tick *t = &tk->t[tk->n++];
  t->pos = pos;
  t->labelled = labelled;
  t->label[0] = '\0';
  if (labelled) fmt_num(value, unit, t->label, sizeof t->label);
}

/* 1, 2 or 5 times a power of ten, near raw. */
static double nice_step(double raw) {
  double mag = pow(10.0, floor(log10(raw)));
  double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

/* Round-number ticks over [lo, hi] (values), about target of them. */
static void ticks_linear(ticks *tk, double lo, double hi, int target) {
  tk->n = 0;
  if (target < 2) target = 2;
  double step = nice_step((hi - lo) / target);
  double k0 = ceil(lo / step - 1e-9), k1 = floor(hi / step + 1e-9);
  for (double k = k0; k <= k1 && tk->n < MAX_TICKS; k += 1.0)
    tick_add(tk, k * step, 1, k * step, step);
}

/* Ticks on a log axis over [lo, hi] (log10 units): labelled decades (every
 * m-th when there are many), unlabelled 2..9 in between when they fit; over
 * less than two decades also labelled 2 and 5; over a range too narrow for
 * that, round-number ticks of the values themselves. */
static void ticks_log(ticks *tk, double lo, double hi, int target) {
  tk->n = 0;
  double d0 = ceil(lo - 1e-9), d1 = floor(hi + 1e-9);
  int decades = (int)(d1 - d0) + 1;
  if (decades >= 2) {
    int every = (decades + target - 1) / (target > 0 ? target : 1);
    if (every < 1) every = 1;
    int minor = (hi - lo) <= 6.0;
    for (double d = floor(lo); d <= d1 && tk->n < MAX_TICKS; d += 1.0) {
      if (d >= d0) {
        int lab = (int)fmod(fabs(d - d0), (double)every) == 0;
        tick_add(tk, d, lab, pow(10.0, d), pow(10.0, d));
      }
      for (int m = 2; minor && m <= 9; ++m) {
        double p = d + log10((double)m);
        if (p >= lo && p <= hi) tick_add(tk, p, 0, 0, 1);
      }
    }
    return;
  }
  int labelled = 0;
  for (double d = floor(lo); d <= ceil(hi) && tk->n < MAX_TICKS; d += 1.0)
    for (int m = 1; m <= 9; ++m) {
      double p = d + log10((double)m);
      if (p < lo - 1e-12 || p > hi + 1e-12) continue;
      int lab = m == 1 || m == 2 || m == 5;
      labelled += lab;
      tick_add(tk, p, lab, m * pow(10.0, d), pow(10.0, d));
    }
  if (labelled >= 2) return;
  ticks lin;
  ticks_linear(&lin, pow(10.0, lo), pow(10.0, hi), target);
  tk->n = 0;
  for (int i = 0; i < lin.n; ++i)
    if (lin.t[i].pos > 0) {
      tk->t[tk->n] = lin.t[i];
      tk->t[tk->n++].pos = log10(lin.t[i].pos);
    }
}

/* ------------------------------------------------------------ line plots */

/* Colours of series 0..7: distinct in hue and readable on white. */
static const double series_rgb[8][3] = {
    {0.05, 0.35, 0.70}, {0.88, 0.42, 0.02}, {0.12, 0.58, 0.22}, {0.80, 0.12, 0.16},
    {0.52, 0.32, 0.72}, {0.50, 0.33, 0.22}, {0.00, 0.62, 0.66}, {0.40, 0.40, 0.40},
};

typedef struct axis {
  int log;
  double lo, hi;     /* axis units (log10 on a log axis) */
  double p0, p1;     /* pixels of lo and hi */
} axis;

static double ax_px(const axis *a, double value) {
  double q = a->log ? log10(value) : value;
  return a->p0 + (q - a->lo) / (a->hi - a->lo) * (a->p1 - a->p0);
}

static int point_ok(double x, double y, int log_x, int log_y) {
  return isfinite(x) && isfinite(y) && !(log_x && x <= 0) && !(log_y && y <= 0);
}

/* Widen [lo, hi] by 5 % a side; a single value gets a range of its own. */
static void pad_range(double *lo, double *hi, int is_log) {
  double span = *hi - *lo;
  if (!(span > 0)) {
    double d = is_log ? 0.5 : (*lo != 0 ? 0.1 * fabs(*lo) : 1.0);
    *lo -= d;
    *hi += d;
    return;
  }
  *lo -= 0.05 * span;
  *hi += 0.05 * span;
}

static void grow(double *lo, double *hi, double q) {
  if (q < *lo) *lo = q;
  if (q > *hi) *hi = q;
}

/* A colour scale's range: [given_lo, given_hi] when that is a finite, non-empty
 * range; else the finite values' min..max, widened by 5 % of |value| (or by 1 at
 * 0) when they are all equal, and 0..1 when there is none. */
static void colour_range(double given_lo, double given_hi, const double *value, int n, double *lo_out,
                         double *hi_out) {
  double lo = given_lo, hi = given_hi;
  if (!(isfinite(lo) && isfinite(hi) && lo < hi)) {
    lo = DBL_MAX;
    hi = -DBL_MAX;
    for (int i = 0; i < n; ++i)
      if (isfinite(value[i])) grow(&lo, &hi, value[i]);
    if (lo > hi) {
      lo = 0;
      hi = 1;
    } else if (lo == hi) {
      const double d = lo != 0 ? 0.05 * fabs(lo) : 1.0;
      lo -= d;
      hi += d;
    }
  }
  *lo_out = lo;
  *hi_out = hi;
}


/* The x where the error bar of point k sits: mid-bin for steps. */
static double err_x(const bm_series *s, int k, const bm_plot_def *def) {
  if (!def->steps || k + 1 >= s->n || !point_ok(s->x[k + 1], s->y[k + 1], def->log_x, def->log_y))
    return s->x[k];
  return def->log_x ? sqrt(s->x[k] * s->x[k + 1]) : 0.5 * (s->x[k] + s->x[k + 1]);
}

static const double *series_color(const bm_series *s, int i) {
  return series_rgb[(s->color >= 1 ? s->color - 1 : i) % 8];
}

static void draw_markers(cairo_t *cr, const bm_plot_def *def, const bm_series *s, const axis *ax,
                         const axis *ay, double sc) {
  for (int k = 0; k < s->n; ++k) {
    if (!point_ok(s->x[k], s->y[k], def->log_x, def->log_y)) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, ax_px(ax, s->x[k]), ax_px(ay, s->y[k]), 4.0 * sc, 0, 2 * PLOT_PI);
  }
  cairo_stroke(cr);
}

static void draw_series(cairo_t *cr, const bm_plot_def *def, const bm_series *s, const axis *ax,
                        const axis *ay, double sc) {
  double dash[2] = {7.0 * sc, 4.0 * sc};
  cairo_set_dash(cr, dash, s->style == BM_PLOT_DASHED ? 2 : 0, 0);
  if (s->style == BM_PLOT_MARKERS) draw_markers(cr, def, s, ax, ay, sc);
  int run = 0; /* points in the current unbroken piece */
  double last_px = 0, last_py = 0;
  for (int k = 0; k <= s->n && s->style != BM_PLOT_MARKERS; ++k) {
    int ok = k < s->n && point_ok(s->x[k], s->y[k], def->log_x, def->log_y);
    if (!ok) {
      if (run == 1) { /* a point alone: a dot, or it would not show */
        cairo_stroke(cr);
        cairo_arc(cr, last_px, last_py, 2.5 * sc, 0, 2 * PLOT_PI);
        cairo_fill(cr);
      }
      run = 0;
      continue;
    }
    double px = ax_px(ax, s->x[k]), py = ax_px(ay, s->y[k]);
    if (run == 0) {
      cairo_move_to(cr, px, py);
    } else {
      if (def->steps) cairo_line_to(cr, px, last_py);
      cairo_line_to(cr, px, py);
    }
    ++run;
    last_px = px;
    last_py = py;
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  if (!s->y_err) return;
  double cap = 3.0 * sc;
  for (int k = 0; k < s->n; ++k) {
    double e = s->y_err[k];
    if (!point_ok(s->x[k], s->y[k], def->log_x, def->log_y) || !isfinite(e) || !(e > 0)) continue;
    double px = ax_px(ax, err_x(s, k, def));
    double top = ax_px(ay, s->y[k] + e);
    double lo = s->y[k] - e;
    int off = ay->log && !(lo > 0);
    double bot = off ? ay->p0 + 20.0 * sc : ax_px(ay, lo);
    cairo_move_to(cr, px, bot);
    cairo_line_to(cr, px, top);
    cairo_move_to(cr, px - cap, top);
    cairo_line_to(cr, px + cap, top);
    if (!off) {
      cairo_move_to(cr, px - cap, bot);
      cairo_line_to(cr, px + cap, bot);
    }
  }
  cairo_stroke(cr);
}

/* How much of the series' lines lie in the box [x0, x1] x [y0, y1] (pixels):
 * points sampled along every segment, 16 to a segment. */
static int covered(const bm_plot_def *def, const bm_series *series, int n_series, const axis *ax,
                   const axis *ay, double x0, double y0, double x1, double y1) {
  int hits = 0;
  for (int i = 0; i < n_series; ++i) {
    const bm_series *s = &series[i];
    for (int k = 0; k < s->n; ++k) {
      if (!point_ok(s->x[k], s->y[k], def->log_x, def->log_y)) continue;
      const double px = ax_px(ax, s->x[k]), py = ax_px(ay, s->y[k]);
      int next = k + 1 < s->n && point_ok(s->x[k + 1], s->y[k + 1], def->log_x, def->log_y);
      const double qx = next ? ax_px(ax, s->x[k + 1]) : px, qy = next ? ax_px(ay, s->y[k + 1]) : py;
      for (int j = 0; j < (next ? 16 : 1); ++j) {
        const double u = j / 16.0, x = px + u * (qx - px), y = py + u * (qy - py);
        hits += x >= x0 && x <= x1 && y >= y0 && y <= y1;
      }
    }
  }
  return hits;
}

/* The legend box's top-left corner: top right, top left, bottom right or
 * bottom left inside the frame, the first that covers the least data. */
static void legend_corner(const bm_plot_def *def, const bm_series *series, int n_series,
                          const axis *ax, const axis *ay, double bw, double bh, double gap,
                          double *bx, double *by) {
  const double l = ax->p0, r = ax->p1, t = ay->p1, b = ay->p0;
  const double cx[4] = {r - gap - bw, l + gap, r - gap - bw, l + gap};
  const double cy[4] = {t + gap, t + gap, b - gap - bh, b - gap - bh};
  int best = 0, best_hits = -1;
  for (int c = 0; c < 4; ++c) {
    const int h = covered(def, series, n_series, ax, ay, cx[c], cy[c], cx[c] + bw, cy[c] + bh);
    if (best_hits < 0 || h < best_hits) best = c, best_hits = h;
  }
  *bx = cx[best];
  *by = cy[best];
}

bm_error_code bm_plot_lines(const char *path, const bm_plot_def *def, const bm_series *series,
                            int n_series, bm_error *err) {
  if (!path || !def)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: plot: no path or no definition",
                        path ? path : "(null)");
  if (n_series < 0 || (n_series > 0 && !series))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: plot: bad series list (%d)", path, n_series);
  if (!size_ok(def->width_px) || !size_ok(def->height_px))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: plot: size %d x %d px out of range", path,
                        def->width_px, def->height_px);
  for (int i = 0; i < n_series; ++i)
    if (series[i].n < 0 || (series[i].n > 0 && (!series[i].x || !series[i].y)))
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: plot: series %d: bad points (n = %d)", path,
                          i, series[i].n);

  /* Ranges in axis units from the points that count (and their bars). */
  double xlo = DBL_MAX, xhi = -DBL_MAX, ylo = DBL_MAX, yhi = -DBL_MAX;
  int n_ok = 0;
  for (int i = 0; i < n_series; ++i) {
    const bm_series *s = &series[i];
    for (int k = 0; k < s->n; ++k) {
      if (!point_ok(s->x[k], s->y[k], def->log_x, def->log_y)) continue;
      ++n_ok;
      grow(&xlo, &xhi, def->log_x ? log10(s->x[k]) : s->x[k]);
      grow(&ylo, &yhi, def->log_y ? log10(s->y[k]) : s->y[k]);
      double e = s->y_err ? s->y_err[k] : 0;
      if (!isfinite(e) || !(e > 0)) continue;
      double a = s->y[k] + e, b = s->y[k] - e;
      if (isfinite(a)) grow(&ylo, &yhi, def->log_y ? log10(a) : a);
      if (isfinite(b) && !(def->log_y && b <= 0)) grow(&ylo, &yhi, def->log_y ? log10(b) : b);
    }
  }
  if (!n_ok)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: plot: no finite%s point to draw", path,
                        def->log_x || def->log_y ? " (positive on log axes)" : "");
  const int band = def->band && isfinite(def->band_y) && !(def->log_y && def->band_y <= 0);
  const double bdy = isfinite(def->band_dy) ? fabs(def->band_dy) : 0.0;
  if (band) {
    grow(&ylo, &yhi, def->log_y ? log10(def->band_y) : def->band_y + bdy);
    if (!def->log_y) grow(&ylo, &yhi, def->band_y - bdy);
  }
  pad_range(&xlo, &xhi, def->log_x);
  pad_range(&ylo, &yhi, def->log_y);
  if (def->y_min < def->y_max) {
    if (def->log_y || !isfinite(def->y_min) || !isfinite(def->y_max))
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s: plot: bad y range %g .. %g", path, def->y_min,
                          def->y_max);
    ylo = def->y_min;
    yhi = def->y_max;
  }

  int W = def->width_px ? def->width_px : 960, H = def->height_px ? def->height_px : 640;
  double sc = fmin(W / 960.0, H / 640.0);
  if (sc < 0.5) sc = 0.5;
  double left = 88 * sc, right = W - 28 * sc, top = 48 * sc, bottom = H - 62 * sc;
  axis ax = {def->log_x, xlo, xhi, left, right};
  axis ay = {def->log_y, ylo, yhi, bottom, top};

  canvas cv;
  bm_error_code rc = canvas_open(&cv, path, W, H, err);
  cairo_t *cr = cv.cr;
  if (rc) return rc;

  ticks tx, ty;
  int tgt_x = (int)((right - left) / (110 * sc)), tgt_y = (int)((bottom - top) / (70 * sc));
  if (def->log_x) ticks_log(&tx, xlo, xhi, tgt_x + 2); else ticks_linear(&tx, xlo, xhi, tgt_x);
  if (def->log_y) ticks_log(&ty, ylo, yhi, tgt_y + 2); else ticks_linear(&ty, ylo, yhi, tgt_y);

  /* Grid first, so data and frame lie on top. */
  cairo_set_line_width(cr, 1.0 * sc);
  cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
  for (int i = 0; i < tx.n; ++i)
    if (tx.t[i].labelled) {
      double p = ax.p0 + (tx.t[i].pos - xlo) / (xhi - xlo) * (ax.p1 - ax.p0);
      cairo_move_to(cr, p, top);
      cairo_line_to(cr, p, bottom);
    }
  for (int i = 0; i < ty.n; ++i)
    if (ty.t[i].labelled) {
      double p = ay.p0 + (ty.t[i].pos - ylo) / (yhi - ylo) * (ay.p1 - ay.p0);
      cairo_move_to(cr, left, p);
      cairo_line_to(cr, right, p);
    }
  cairo_stroke(cr);

  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  if (def->shade_x0 < def->shade_x1 && !(def->log_x && def->shade_x0 <= 0)) {
    const double x0 = fmax(ax_px(&ax, def->shade_x0), left), x1 = fmin(ax_px(&ax, def->shade_x1), right);
    cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.18);
    cairo_rectangle(cr, x0, top, x1 - x0, bottom - top);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    font(cr, 13 * sc, 0);
    if (def->shade_label && x1 > x0) text_at(cr, def->shade_label, 0.5 * (x0 + x1), top + 8 * sc, 0.5, 0, 0);
  }
  if (band) {
    const double *c = series_rgb[0];
    const double yb = ax_px(&ay, def->band_y);
    if (bdy > 0) {
      const double ya = ax_px(&ay, def->band_y + bdy);
      const double yc = def->log_y && def->band_y - bdy <= 0 ? bottom : ax_px(&ay, def->band_y - bdy);
      cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.22);
      cairo_rectangle(cr, left, fmin(ya, yc), right - left, fmax(fabs(yc - ya), 1.0 * sc));
      cairo_fill(cr);
    }
    const double dash[2] = {7.0 * sc, 4.0 * sc};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.5 * sc);
    cairo_move_to(cr, left, yb);
    cairo_line_to(cr, right, yb);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (int i = 0; i < n_series; ++i) {
    const double *c = series_color(&series[i], i);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 1.8 * sc);
    draw_series(cr, def, &series[i], &ax, &ay, sc);
  }
  cairo_restore(cr);

  /* Frame, ticks, labels. */
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0 * sc);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);
  font(cr, 13 * sc, 0);
  for (int i = 0; i < tx.n; ++i) {
    double p = ax.p0 + (tx.t[i].pos - xlo) / (xhi - xlo) * (ax.p1 - ax.p0);
    double len = (tx.t[i].labelled ? 6 : 3.5) * sc;
    cairo_move_to(cr, p, bottom);
    cairo_line_to(cr, p, bottom + len);
    cairo_stroke(cr);
    text_at(cr, tx.t[i].label, p, bottom + 9 * sc, 0.5, 0, 0);
  }
  for (int i = 0; i < ty.n; ++i) {
    double p = ay.p0 + (ty.t[i].pos - ylo) / (yhi - ylo) * (ay.p1 - ay.p0);
    double len = (ty.t[i].labelled ? 6 : 3.5) * sc;
    cairo_move_to(cr, left, p);
    cairo_line_to(cr, left - len, p);
    cairo_stroke(cr);
    text_at(cr, ty.t[i].label, left - 9 * sc, p, 1, 0.5, 0);
  }
  font(cr, 15 * sc, 0);
  text_at(cr, def->x_label, 0.5 * (left + right), H - 12 * sc, 0.5, 1, 0);
  text_at(cr, def->y_label, 18 * sc, 0.5 * (top + bottom), 0.5, 0.5, 1);
  font(cr, 17 * sc, 1);
  text_at(cr, def->title, 0.5 * W, 0.5 * top, 0.5, 0.5, 0);

  /* Legend, in the corner of the frame that hides the least of the data. */
  int named = 0;
  double wmax = 0;
  font(cr, 13 * sc, 0);
  for (int i = 0; i < n_series; ++i)
    if (series[i].name && *series[i].name) {
      ++named;
      wmax = fmax(wmax, text_width(cr, series[i].name));
    }
  const int band_named = band && def->band_label && *def->band_label;
  if (band_named) {
    ++named;
    wmax = fmax(wmax, text_width(cr, def->band_label));
  }
  if (named > 1) {
    double row = 19 * sc, pad = 8 * sc, line = 26 * sc;
    double bw = pad + line + 8 * sc + wmax + pad, bh = 2 * pad + named * row - 4 * sc;
    double bx, by;
    legend_corner(def, series, n_series, &ax, &ay, bw, bh, 10 * sc, &bx, &by);
    cairo_rectangle(cr, bx, by, bw, bh);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1.0 * sc);
    cairo_stroke(cr);
    int r = 0;
    for (int i = 0; i < n_series; ++i) {
      if (!series[i].name || !*series[i].name) continue;
      double y = by + pad + (r++ + 0.5) * row - 2 * sc;
      const double *c = series_color(&series[i], i);
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_set_line_width(cr, 2.2 * sc);
      if (series[i].style == BM_PLOT_MARKERS) {
        cairo_new_path(cr); /* the text left a current point: no line from it */
        cairo_arc(cr, bx + pad + 0.5 * line, y, 4.0 * sc, 0, 2 * PLOT_PI);
      } else {
        double dash[2] = {7.0 * sc, 4.0 * sc};
        cairo_set_dash(cr, dash, series[i].style == BM_PLOT_DASHED ? 2 : 0, 0);
        cairo_move_to(cr, bx + pad, y);
        cairo_line_to(cr, bx + pad + line, y);
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
      cairo_set_source_rgb(cr, 0, 0, 0);
      text_at(cr, series[i].name, bx + pad + line + 8 * sc, y, 0, 0.5, 0);
    }
    if (band_named) { /* the band's entry: its tint with the dashed line through it */
      const double y = by + pad + (r + 0.5) * row - 2 * sc;
      const double *c = series_rgb[0];
      cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.22);
      cairo_rectangle(cr, bx + pad, y - 5 * sc, line, 10 * sc);
      cairo_fill(cr);
      const double dash[2] = {7.0 * sc, 4.0 * sc};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1.5 * sc);
      cairo_move_to(cr, bx + pad, y);
      cairo_line_to(cr, bx + pad + line, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, NULL, 0, 0);
      text_at(cr, def->band_label, bx + pad + line + 8 * sc, y, 0, 0.5, 0);
    }
  }
  return canvas_close(&cv, err);
}

#endif /* BM_HAVE_CAIRO */

/* ------------------------------------------------------------ bead views */

typedef struct view_layout {
  double sc;              /* scale of text and lines, 1 at 900 x 900 */
  int W, H;               /* the whole picture */
  double top;             /* title band height */
  double vx0, vy0, vw, vh; /* the view area */
  double k;               /* px per m */
  double cx, cy, uc, vc;  /* the window's centre in px and in m */
} view_layout;

static void view_layout_of(const bm_view_def *def, view_layout *L) {
  int w = def->width_px > 0 ? def->width_px : 900, h = def->height_px > 0 ? def->height_px : 900;
  L->sc = fmax(0.5, fmin(w, h) / 900.0);
  L->top = floor(40 * L->sc);
  L->W = w + (int)floor(170 * L->sc);
  L->H = h + (int)L->top + (def->u_axis_label ? (int)floor(60 * L->sc) : 0);
  L->vx0 = 0;
  L->vy0 = L->top;
  L->vw = w;
  L->vh = h;
  double m = 12 * L->sc;
  double du = def->u_max - def->u_min, dv = def->v_max - def->v_min;
  double ku = du > 0 ? (w - 2 * m) / du : 0, kv = dv > 0 ? (h - 2 * m) / dv : 0;
  L->k = fmin(ku, kv);
  L->cx = L->vx0 + 0.5 * w;
  L->cy = L->vy0 + 0.5 * h;
  L->uc = 0.5 * (def->u_min + def->u_max);
  L->vc = 0.5 * (def->v_min + def->v_max);
}

void bm_plot_view_size(const bm_view_def *def, int *width_px, int *height_px) {
  view_layout L;
  view_layout_of(def, &L);
  if (width_px) *width_px = L.W;
  if (height_px) *height_px = L.H;
}

void bm_plot_view_pixel(const bm_view_def *def, double u, double v, double *x_px, double *y_px) {
  view_layout L;
  view_layout_of(def, &L);
  if (x_px) *x_px = L.cx + (u - L.uc) * L.k;
  if (y_px) *y_px = L.cy - (v - L.vc) * L.k;
}

#ifdef BM_HAVE_CAIRO
typedef struct draw_order {
  double depth;
  int index;
} draw_order;

/* Farthest first; equal depths in index order, so the picture never depends
 * on how qsort breaks ties. */
static int order_cmp(const void *pa, const void *pb) {
  const draw_order *a = pa, *b = pb;
  if (a->depth > b->depth) return -1;
  if (a->depth < b->depth) return 1;
  return (a->index > b->index) - (a->index < b->index);
}

/* A colour bar with its left edge at x, from y0 (hi) down to y1 (lo), its
 * label no further right than x_max. */
static void color_bar(cairo_t *cr, double sc, double x, double y0, double y1, double x_max, double lo,
                      double hi, const char *label) {
  double w = 22 * sc;
  cairo_pattern_t *g = cairo_pattern_create_linear(0, y1, 0, y0);
  for (int i = 0; i < CMAP_N; ++i)
    cairo_pattern_add_color_stop_rgb(g, cmap_pts[i][0], cmap_pts[i][1], cmap_pts[i][2],
                                     cmap_pts[i][3]);
  cairo_rectangle(cr, x, y0, w, y1 - y0);
  cairo_set_source(cr, g);
  cairo_fill(cr);
  cairo_pattern_destroy(g);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0 * sc);
  cairo_rectangle(cr, x, y0, w, y1 - y0);
  cairo_stroke(cr);
  ticks tk;
  ticks_linear(&tk, lo, hi, (int)((y1 - y0) / (80 * sc)));
  font(cr, 13 * sc, 0);
  double wmax = 0;
  for (int i = 0; i < tk.n; ++i) {
    double p = y1 + (tk.t[i].pos - lo) / (hi - lo) * (y0 - y1);
    cairo_move_to(cr, x + w, p);
    cairo_line_to(cr, x + w + 5 * sc, p);
    cairo_stroke(cr);
    text_at(cr, tk.t[i].label, x + w + 8 * sc, p, 0, 0.5, 0);
    wmax = fmax(wmax, text_width(cr, tk.t[i].label));
  }
  font(cr, 15 * sc, 0);
  double lx = fmin(x + w + 8 * sc + wmax + 20 * sc, x_max);
  text_at(cr, label, lx, 0.5 * (y0 + y1), 0.5, 0.5, 1);
}

static double view_x(const view_layout *L, double u) { return L->cx + (u - L->uc) * L->k; }
static double view_y(const view_layout *L, double v) { return L->cy - (v - L->vc) * L->k; }

/* Text on a white box, so it reads on top of beads of any colour. */
static void text_boxed(cairo_t *cr, const char *s, double x, double y, double ha, double va,
                       double sc) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = text_width(cr, s), cap = 0.72 * fe.ascent, pad = 3 * sc;
  const double x0 = x - ha * w - pad, y0 = y - va * cap - pad;
  cairo_rectangle(cr, x0, y0, w + 2 * pad, cap + 2 * pad + 0.25 * cap);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text_at(cr, s, x, y, ha, va, 0);
}

/* What a view shows besides the beads: pins (bands), marked positions, the
 * turning arrow and the length scale, on top of the beads. */
static void view_extras(cairo_t *cr, const bm_view_def *def, const view_layout *L) {
  const double sc = L->sc;
  for (int i = 0; i < def->n_bars; ++i) { /* a band of the given width along (u0,v0)-(u1,v1) */
    const double *b = def->bars + 5 * i;
    const double x0 = view_x(L, b[0]), y0 = view_y(L, b[1]), x1 = view_x(L, b[2]), y1 = view_y(L, b[3]);
    const double len = hypot(x1 - x0, y1 - y0), hw = 0.5 * b[4] * L->k;
    if (!(len > 0) || !(hw > 0) || !isfinite(len) || !isfinite(hw)) continue;
    const double nx = -(y1 - y0) / len * hw, ny = (x1 - x0) / len * hw;
    cairo_move_to(cr, x0 + nx, y0 + ny);
    cairo_line_to(cr, x1 + nx, y1 + ny);
    cairo_line_to(cr, x1 - nx, y1 - ny);
    cairo_line_to(cr, x0 - nx, y0 - ny);
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.4);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
    cairo_set_line_width(cr, 1.5 * sc);
    cairo_stroke(cr);
  }
  font(cr, 13 * sc, 0);
  const double dash[2] = {6 * sc, 4 * sc};
  for (int i = 0; i < def->n_u_marks; ++i) {
    const double x = view_x(L, def->u_marks[i]);
    const double yt = view_y(L, def->v_max), yb = view_y(L, def->v_min);
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
    cairo_set_line_width(cr, 1.2 * sc);
    cairo_move_to(cr, x, yt);
    cairo_line_to(cr, x, yb);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    const char *lab = def->u_mark_labels ? def->u_mark_labels[i] : NULL;
    /* labels alternate between two rows, so neighbours do not overlap */
    if (lab) {
      const double ha = x < L->vx0 + 0.15 * L->vw ? 0.0 : x > L->vx0 + 0.85 * L->vw ? 1.0 : 0.5;
      text_boxed(cr, lab, x, yt + (6 + 20 * (i % 2)) * sc, ha, 0, sc);
    }
  }
  const double *a = def->arrow;
  if (a[2] > 0 && isfinite(a[0] + a[1] + a[2] + a[3] + a[4]) && a[3] != a[4]) {
    /* in pixels y runs down, so a counterclockwise angle as seen is -angle */
    const double cx = view_x(L, a[0]), cy = view_y(L, a[1]), r = a[2] * L->k;
    const double t0 = -a[3], t1 = -a[4];
    for (int pass = 0; pass < 2; ++pass) { /* a white halo first, then the arrow */
      cairo_set_line_width(cr, (pass ? 3.0 : 7.0) * sc);
      cairo_set_source_rgb(cr, pass ? 0.8 : 1, pass ? 0.1 : 1, pass ? 0.1 : 1);
      cairo_new_path(cr);
      if (t1 > t0) cairo_arc(cr, cx, cy, r, t0, t1); else cairo_arc_negative(cr, cx, cy, r, t0, t1);
      cairo_stroke(cr);
      /* the head: a triangle at the end, pointing along the arc */
      const double ex = cx + r * cos(t1), ey = cy + r * sin(t1), s = t1 > t0 ? 1.0 : -1.0;
      const double tx = -sin(t1) * s, ty = cos(t1) * s, hl = (pass ? 14.0 : 17.0) * sc, hw = (pass ? 7.0 : 9.0) * sc;
      cairo_move_to(cr, ex + tx * hl * 0.6, ey + ty * hl * 0.6);
      cairo_line_to(cr, ex - tx * hl * 0.4 + ty * hw, ey - ty * hl * 0.4 - tx * hw);
      cairo_line_to(cr, ex - tx * hl * 0.4 - ty * hw, ey - ty * hl * 0.4 + tx * hw);
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    if (def->arrow_label) {
      font(cr, 13 * sc, 0);
      text_boxed(cr, def->arrow_label, cx, cy, 0.5, 0.5, sc); /* in the arrow's middle */
    }
  }
  if (def->scale_bar_m > 0 && isfinite(def->scale_bar_m)) {
    /* at the window's bottom left corner, inside it */
    const double len = def->scale_bar_m * L->k, x0 = fmax(view_x(L, def->u_min), L->vx0) + 14 * sc;
    const double y = fmin(view_y(L, def->v_min), L->vy0 + L->vh) - 12 * sc;
    cairo_rectangle(cr, x0 - 6 * sc, y - 26 * sc, fmax(len, 60 * sc) + 12 * sc, 34 * sc);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 3 * sc);
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x0 + len, y);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 1.5 * sc);
    cairo_move_to(cr, x0, y - 5 * sc);
    cairo_line_to(cr, x0, y + 5 * sc);
    cairo_move_to(cr, x0 + len, y - 5 * sc);
    cairo_line_to(cr, x0 + len, y + 5 * sc);
    cairo_stroke(cr);
    font(cr, 13 * sc, 0);
    text_at(cr, def->scale_bar_label, x0 + 0.5 * len, y - 10 * sc, 0.5, 1, 0);
  }
}

/* The ticked axis under the view along u, in u_axis_unit. */
static void u_axis(cairo_t *cr, const bm_view_def *def, const view_layout *L) {
  const double sc = L->sc, unit = def->u_axis_unit > 0 ? def->u_axis_unit : 1.0;
  const double x0 = view_x(L, def->u_min), x1 = view_x(L, def->u_max);
  const double y = fmin(view_y(L, def->v_min) + 2 * sc, L->vy0 + L->vh);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0 * sc);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_stroke(cr);
  ticks tk;
  ticks_linear(&tk, def->u_min / unit, def->u_max / unit, (int)((x1 - x0) / (90 * sc)));
  font(cr, 13 * sc, 0);
  for (int i = 0; i < tk.n; ++i) {
    const double x = view_x(L, tk.t[i].pos * unit);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x, y + 6 * sc);
    cairo_stroke(cr);
    text_at(cr, tk.t[i].label, x, y + 9 * sc, 0.5, 0, 0);
  }
  font(cr, 15 * sc, 0);
  text_at(cr, def->u_axis_label, 0.5 * (x0 + x1), y + 50 * sc, 0.5, 1, 0);
}

bm_error_code bm_plot_beads(const char *path, const bm_view_def *def, int n, const double *u,
                            const double *v, const double *depth, const double *radius,
                            const double *value, bm_error *err) {
  if (!path || !def)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: bead view: no path or no definition",
                        path ? path : "(null)");
  if (!(isfinite(def->u_min) && isfinite(def->u_max) && isfinite(def->v_min) &&
        isfinite(def->v_max) && def->u_max > def->u_min && def->v_max > def->v_min))
    return bm_error_set(err, BM_ERR_ARGUMENT,
                        "%s: bead view: bad window u %g .. %g, v %g .. %g m", path, def->u_min,
                        def->u_max, def->v_min, def->v_max);
  if (n < 0 || (n > 0 && (!u || !v || !radius || !value)))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: bead view: bad beads (n = %d)", path, n);
  if (def->n_circles < 0 || (def->n_circles > 0 && !def->circles) || def->n_rects < 0 ||
      (def->n_rects > 0 && !def->rects) || def->n_bars < 0 || (def->n_bars > 0 && !def->bars) ||
      def->n_u_marks < 0 || (def->n_u_marks > 0 && !def->u_marks))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: bead view: bad outlines", path);
  if (!size_ok(def->width_px) || !size_ok(def->height_px))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: bead view: size %d x %d px out of range",
                        path, def->width_px, def->height_px);

  double lo, hi;
  colour_range(def->value_min, def->value_max, value, n, &lo, &hi);

  draw_order *order = NULL;
  if (n > 0) {
    order = malloc((size_t)n * sizeof *order);
    if (!order) return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory for %d beads", path, n);
    for (int i = 0; i < n; ++i) {
      order[i].index = i;
      order[i].depth = !depth ? 0.0 : isfinite(depth[i]) ? depth[i] : HUGE_VAL;
    }
    if (depth) qsort(order, (size_t)n, sizeof *order, order_cmp);
  }

  view_layout L;
  view_layout_of(def, &L);
  canvas cv;
  bm_error_code rc = canvas_open(&cv, path, L.W, L.H, err);
  cairo_t *cr = cv.cr;
  if (rc) {
    free(order);
    return rc;
  }
  const double sc = L.sc;

  cairo_save(cr);
  cairo_rectangle(cr, L.vx0, L.vy0, L.vw, L.vh);
  cairo_clip(cr);
  for (int j = 0; j < n; ++j) {
    int i = order[j].index;
    if (!isfinite(u[i]) || !isfinite(v[i]) || !isfinite(radius[i]) || !(radius[i] > 0)) continue;
    double px = L.cx + (u[i] - L.uc) * L.k, py = L.cy - (v[i] - L.vc) * L.k;
    double pr = fmax(radius[i] * L.k, 0.5);
    if (px + pr < L.vx0 || px - pr > L.vx0 + L.vw || py + pr < L.vy0 || py - pr > L.vy0 + L.vh)
      continue; /* outside: spare cairo the work */
    double c[3] = {0.6, 0.6, 0.6};
    if (isfinite(value[i])) bm_plot_colormap((value[i] - lo) / (hi - lo), c);
    cairo_new_sub_path(cr);
    cairo_arc(cr, px, py, pr, 0, 2 * PLOT_PI);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    if (pr > 2.5) {
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.55 * c[0], 0.55 * c[1], 0.55 * c[2]);
      cairo_set_line_width(cr, fmin(0.8 * sc, 0.15 * pr));
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  free(order);

  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_set_line_width(cr, 1.0 * sc);
  for (int i = 0; i < def->n_circles; ++i) {
    const double *c = def->circles + 3 * i;
    if (!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]) || !(c[2] > 0)) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, L.cx + (c[0] - L.uc) * L.k, L.cy - (c[1] - L.vc) * L.k, c[2] * L.k, 0,
              2 * PLOT_PI);
  }
  for (int i = 0; i < def->n_rects; ++i) {
    const double *r = def->rects + 4 * i;
    if (!isfinite(r[0]) || !isfinite(r[1]) || !isfinite(r[2]) || !isfinite(r[3])) continue;
    double x0 = L.cx + (r[0] - L.uc) * L.k, y0 = L.cy - (r[1] - L.vc) * L.k;
    double x1 = L.cx + (r[2] - L.uc) * L.k, y1 = L.cy - (r[3] - L.vc) * L.k;
    cairo_rectangle(cr, fmin(x0, x1), fmin(y0, y1), fabs(x1 - x0), fabs(y1 - y0));
  }
  cairo_stroke(cr);
  view_extras(cr, def, &L);
  cairo_restore(cr);
  if (def->u_axis_label) u_axis(cr, def, &L);

  /* A light frame shows where the window ends. */
  double fx0 = L.cx - 0.5 * (def->u_max - def->u_min) * L.k;
  double fy0 = L.cy - 0.5 * (def->v_max - def->v_min) * L.k;
  cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
  cairo_set_line_width(cr, 1.0 * sc);
  cairo_rectangle(cr, fx0, fy0, (def->u_max - def->u_min) * L.k, (def->v_max - def->v_min) * L.k);
  cairo_stroke(cr);

  color_bar(cr, sc, L.vx0 + L.vw + 22 * sc, L.vy0 + 30 * sc, L.vy0 + L.vh - 30 * sc, L.W - 8 * sc, lo, hi,
            def->value_label);
  cairo_set_source_rgb(cr, 0, 0, 0);
  font(cr, 17 * sc, 1);
  text_at(cr, def->title, 0.5 * L.W, 0.55 * L.top, 0.5, 0.5, 0);
  return canvas_close(&cv, err);
}
/* ------------------------------------------------------------ cell maps */
#endif /* BM_HAVE_CAIRO */

typedef struct map_layout {
  double sc;
  int W, H;
  double x0, y0, k, ky; /* the frame's top-left corner, px; px per axis unit across, and up */
  double xlo, ylo, xhi, yhi;
} map_layout;

static void map_layout_of(const bm_map_def *def, map_layout *M) {
  const int W = def->width_px > 0 ? def->width_px : 960;
  M->sc = fmax(0.5, W / 960.0);
  const double sc = M->sc, left = 88 * sc, right = 170 * sc, top = 48 * sc, bottom = 62 * sc;
  M->xlo = def->x_edges[0], M->xhi = def->x_edges[def->nx];
  M->ylo = def->y_edges[0], M->yhi = def->y_edges[def->ny];
  const double dx = M->xhi - M->xlo, dy = M->yhi - M->ylo;
  double aw = W - left - right, k = aw / dx;
  double ky = k;
  if (def->free_aspect) /* each axis fills its side of the frame */
    ky = ((def->height_px > 0 ? def->height_px : 640) - top - bottom) / dy;
  else if (def->height_px > 0)
    ky = k = fmin(k, (def->height_px - top - bottom) / dy); /* equal scales */
  M->k = k;
  M->ky = ky;
  M->W = W;
  M->H = def->height_px > 0 ? def->height_px
       : def->free_aspect   ? 640
                            : (int)ceil(top + bottom + dy * ky);
  M->x0 = left;
  M->y0 = top;
}

/* The edges must rise and the map be non-empty; 0 when not. */
static int map_def_ok(const bm_map_def *def) {
  if (!def || def->nx < 1 || def->ny < 1 || !def->x_edges || !def->y_edges) return 0;
  for (int i = 0; i < def->nx; ++i)
    if (!(def->x_edges[i] < def->x_edges[i + 1]) || !isfinite(def->x_edges[i + 1] - def->x_edges[i])) return 0;
  for (int j = 0; j < def->ny; ++j)
    if (!(def->y_edges[j] < def->y_edges[j + 1]) || !isfinite(def->y_edges[j + 1] - def->y_edges[j])) return 0;
  return 1;
}

void bm_plot_map_size(const bm_map_def *def, int *width_px, int *height_px) {
  map_layout M = {0};
  if (map_def_ok(def)) map_layout_of(def, &M);
  if (width_px) *width_px = M.W;
  if (height_px) *height_px = M.H;
}

void bm_plot_map_pixel(const bm_map_def *def, double x, double y, double *x_px, double *y_px) {
  map_layout M = {0};
  if (map_def_ok(def)) map_layout_of(def, &M);
  if (x_px) *x_px = M.x0 + (x - M.xlo) * M.k;
  if (y_px) *y_px = M.y0 + (M.yhi - y) * M.ky;
}

#ifdef BM_HAVE_CAIRO
bm_error_code bm_plot_cells(const char *path, const bm_map_def *def, const double *value,
                            bm_error *err) {
  if (!path || !def || !value)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: map: no path, definition or values",
                        path ? path : "(null)");
  if (!map_def_ok(def))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: map: bad cells (%d x %d, edges must rise)", path,
                        def->nx, def->ny);
  if (!size_ok(def->width_px) || !size_ok(def->height_px))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: map: size %d x %d px out of range", path,
                        def->width_px, def->height_px);
  const int n = def->nx * def->ny;
  double lo, hi;
  colour_range(def->value_min, def->value_max, value, n, &lo, &hi);
  map_layout M;
  map_layout_of(def, &M);
  if (!(M.k > 0) || !(M.ky > 0) || M.H > BM_PLOT_MAX_PX)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s: map: no room for %d x %d cells", path, def->nx,
                        def->ny);
  canvas cv;
  bm_error_code rc = canvas_open(&cv, path, M.W, M.H, err);
  cairo_t *cr = cv.cr;
  if (rc) return rc;
  const double sc = M.sc, fw = (M.xhi - M.xlo) * M.k, fh = (M.yhi - M.ylo) * M.ky;
  /* cells edge to edge, without antialiasing, so no seam shows between them */
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int j = 0; j < def->ny; ++j)
    for (int i = 0; i < def->nx; ++i) {
      double c[3] = {0.82, 0.82, 0.82}; /* no value: light grey */
      const double q = value[j * def->nx + i];
      if (isfinite(q)) bm_plot_colormap((q - lo) / (hi - lo), c);
      const double xa = M.x0 + (def->x_edges[i] - M.xlo) * M.k, xb = M.x0 + (def->x_edges[i + 1] - M.xlo) * M.k;
      const double ya = M.y0 + (M.yhi - def->y_edges[j + 1]) * M.ky, yb = M.y0 + (M.yhi - def->y_edges[j]) * M.ky;
      cairo_rectangle(cr, xa, ya, xb - xa, yb - ya);
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_fill(cr);
    }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  /* the marks: white under black dashes, so they show on dark and light cells */
  font(cr, 12 * sc, 0);
  for (int k = 0; k < def->n_x_marks && def->x_marks; ++k) {
    const double x = def->x_marks[k];
    if (!(x >= M.xlo && x <= M.xhi)) continue;
    const double p = M.x0 + (x - M.xlo) * M.k, dash[2] = {6 * sc, 4 * sc};
    cairo_set_line_width(cr, 1.5 * sc);
    for (int pass = 0; pass < 2; ++pass) {
      cairo_set_source_rgb(cr, pass ? 0 : 1, pass ? 0 : 1, pass ? 0 : 1);
      cairo_set_dash(cr, dash, pass ? 2 : 0, 0);
      cairo_move_to(cr, p, M.y0);
      cairo_line_to(cr, p, M.y0 + fh);
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, NULL, 0, 0);
    if (def->x_mark_labels && def->x_mark_labels[k]) text_at(cr, def->x_mark_labels[k], p, M.y0 - 3 * sc, 0.5, 1, 0);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0 * sc);
  cairo_rectangle(cr, M.x0, M.y0, fw, fh);
  cairo_stroke(cr);
  ticks tx, ty;
  ticks_linear(&tx, M.xlo, M.xhi, (int)(fw / (90 * sc)));
  ticks_linear(&ty, M.ylo, M.yhi, (int)fmax(2, fh / (60 * sc)));
  font(cr, 13 * sc, 0);
  for (int i = 0; i < tx.n; ++i) {
    const double p = M.x0 + (tx.t[i].pos - M.xlo) * M.k;
    cairo_move_to(cr, p, M.y0 + fh);
    cairo_line_to(cr, p, M.y0 + fh + 6 * sc);
    cairo_stroke(cr);
    text_at(cr, tx.t[i].label, p, M.y0 + fh + 9 * sc, 0.5, 0, 0);
  }
  for (int i = 0; i < ty.n; ++i) {
    const double p = M.y0 + (M.yhi - ty.t[i].pos) * M.ky;
    cairo_move_to(cr, M.x0, p);
    cairo_line_to(cr, M.x0 - 6 * sc, p);
    cairo_stroke(cr);
    text_at(cr, ty.t[i].label, M.x0 - 9 * sc, p, 1, 0.5, 0);
  }
  font(cr, 15 * sc, 0);
  text_at(cr, def->x_label, M.x0 + 0.5 * fw, M.y0 + fh + 50 * sc, 0.5, 1, 0);
  text_at(cr, def->y_label, 18 * sc, M.y0 + 0.5 * fh, 0.5, 0.5, 1);
  color_bar(cr, sc, M.x0 + fw + 22 * sc, M.y0, M.y0 + fh, M.W - 8 * sc, lo, hi, def->value_label);
  font(cr, 17 * sc, 1);
  text_at(cr, def->title, 0.5 * M.W, 24 * sc, 0.5, 0.5, 0);
  return canvas_close(&cv, err);
}

#else /* without cairo: nothing is drawn (bm_plot_available) */

bm_error_code bm_plot_cells(const char *path, const bm_map_def *def, const double *value,
                            bm_error *err) {
  (void)path, (void)def, (void)value, (void)err;
  return BM_OK;
}


bm_error_code bm_plot_lines(const char *path, const bm_plot_def *def, const bm_series *series,
                            int n_series, bm_error *err) {
  (void)path, (void)def, (void)series, (void)n_series, (void)err;
  return BM_OK;
}

bm_error_code bm_plot_beads(const char *path, const bm_view_def *def, int n, const double *u,
                            const double *v, const double *depth, const double *radius,
                            const double *value, bm_error *err) {
  (void)path, (void)def, (void)n, (void)u, (void)v, (void)depth, (void)radius, (void)value, (void)err;
  return BM_OK;
}
#endif /* BM_HAVE_CAIRO */
