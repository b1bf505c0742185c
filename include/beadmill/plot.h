/* beadmill pictures: line plots (time series, spectra, histograms), views
 * of beads coloured by a value and maps of coloured cells, drawn with cairo.
 *
 * The format follows PATH's ending: ".svg" an SVG file, ".pdf" a one-page
 * PDF (both vector, 1 px = 1 pt), anything else a PNG.
 *
 * Every picture is written to PATH.tmp and renamed to PATH, so a reader never
 * sees half a file and an old picture is replaced only by a whole new one.
 * A failure leaves no file behind and its message names PATH, e.g.
 * "runs/x/speed.png.tmp: cannot write: Permission denied".
 *
 * Sizes are in pixels; text, margins and line widths scale with the picture
 * (the defaults are the 1x size). Coordinates in a bead view are metres. */
#ifndef BEADMILL_PLOT_H
#define BEADMILL_PLOT_H

#include "beadmill/export.h"

#include "beadmill/errors.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* Picture formats, as bits (a list of them is their sum). */
typedef enum bm_plot_format {
  BM_PLOT_PNG = 1,
  BM_PLOT_SVG = 2,
  BM_PLOT_PDF = 4
} bm_plot_format;
#define BM_PLOT_FORMATS_ALL 7

/* Picture sizes accepted: 0 (the default) or BM_PLOT_MIN_PX .. BM_PLOT_MAX_PX. */
#define BM_PLOT_MIN_PX 64
#define BM_PLOT_MAX_PX 16384

/* How a series is drawn. */
typedef enum bm_plot_style {
  BM_PLOT_LINE = 0,    /* a solid line */
  BM_PLOT_MARKERS = 1, /* an open circle at each point, no line (measured data) */
  BM_PLOT_DASHED = 2   /* a dashed line (bands, references) */
} bm_plot_style;

/* One curve of an XY plot. */
typedef struct bm_series {
  const char *name;      /* legend text; NULL or "" = no legend entry */
  int n;                 /* points */
  const double *x, *y;   /* n each; non-finite points are skipped (gaps) */
  const double *y_err;   /* optional: error bars (NULL = none) */
  bm_plot_style style;   /* default: line */
  int color;             /* 0: the series' place in the list picks the colour; k >= 1:
                            colour k of the 8 (so data, fit and band can share one) */
} bm_series;

typedef struct bm_plot_def {
  const char *title, *x_label, *y_label;
  int log_x, log_y;      /* logarithmic axes (points <= 0 skipped) */
  int steps;             /* draw as steps (histograms): each y holds from x[k] to x[k+1] */
  int width_px, height_px; /* 0 = 960 x 640 */
  double y_min, y_max;   /* the y range when y_min < y_max (linear y; points beyond it are
                            clipped); else from the data */
  double shade_x0, shade_x1; /* a grey band over x in [shade_x0, shade_x1] when x0 < x1
                                (e.g. the warm-up left out of the figures) */
  const char *shade_label;   /* written at the band's top, e.g. "warm-up" */
  int band;                  /* 1: a horizontal line at band_y with a light band of
                                +- band_dy (e.g. a mean and its standard error), when
                                band_y is finite; band_dy 0 = the line alone */
  double band_y, band_dy;
  const char *band_label;    /* in the legend, with the line's colour */
} bm_plot_def;

/* An XY line plot with axes, ticks with round numbers (decades on log axes),
 * axis labels, title, and a legend when more than one series is named. Axis
 * ranges come from the data (with a small margin). BM_OK, or BM_ERR_IO /
 * BM_ERR_ARGUMENT (no finite point at all) with err naming the path.
 *
 * Details:
 * - A point counts when x and y are finite (and > 0 on a log axis). A point
 *   that does not count breaks the curve; a point alone between gaps is drawn
 *   as a dot.
 * - y_err[k] (finite, > 0) draws a bar from y - y_err to y + y_err with caps;
 *   on a log axis a bar reaching 0 or below runs off the bottom. The bar ends
 *   are part of the y range.
 * - steps: x are bin edges, "steps-post": y[k] holds from x[k] to x[k+1] and
 *   the curve drops (or rises) to y[n-1] at x[n-1], which holds no further;
 *   so pass n = bins + 1 with y[n-1] = 0 (or a repeat of y[n-2]). Error bars
 *   sit in the middle of their bin (geometric middle on a log x axis).
 * - Series colours cycle through 8 distinct colours in series order.
 * - The shade (light grey) and the band (a light tint of the first series'
 *   colour, its line black and dashed) lie under the series; the band's ends
 *   count in the y range when that comes from the data; a band label makes a
 *   legend entry and the shade's label is written at its top.
 * - y_min < y_max: also BM_ERR_ARGUMENT with log_y or a non-finite range.
 * - Also BM_ERR_ARGUMENT for a NULL path or def, n_series < 0, a series with
 *   n < 0 or n > 0 and x or y NULL, a bad size; BM_ERR_MEMORY when cairo runs
 *   out of memory. */
bm_error_code bm_plot_lines(const char *path, const bm_plot_def *def, const bm_series *series,
                            int n_series, bm_error *err);

/* A view of beads as filled circles, coloured by value. */
typedef struct bm_view_def {
  const char *title;          /* e.g. "front view through the lid, 1200 rpm, t = 0.050 s" */
  const char *value_label;    /* colour bar label, e.g. "speed, m/s" */
  double u_min, u_max, v_min, v_max; /* the window shown, m (u to the right, v up) */
  double value_min, value_max;/* colour range; value_min >= value_max = from the data (min..max) */
  int width_px, height_px;    /* 0 = 900 x 900 (plus room for the colour bar) */
  int n_circles;              /* outlines drawn on top as thin lines: circles (u, v, r), m */
  const double *circles;      /* 3 per circle */
  int n_rects;                /* and rectangles (u0, v0, u1, v1), m */
  const double *rects;        /* 4 per rectangle */
  int n_bars;                 /* and bands (u0, v0, u1, v1, width), m: a pin seen side-on, */
  const double *bars;         /* 5 per band, drawn as a filled light outline on the beads */
  double scale_bar_m;         /* a length scale bar at the bottom left, m; 0 = none */
  const char *scale_bar_label;/* its text, e.g. "10 mm" */
  double arrow[5];            /* a curved arrow: centre (u, v), m, radius, m, and the angles
                                 it runs from and to, rad, counterclockwise from +u as seen;
                                 radius <= 0 = none (e.g. the agitator's turning) */
  const char *arrow_label;    /* beside the arrow; NULL = none */
  const char *u_axis_label;   /* non-NULL: a ticked axis under the view along u, with this
                                 label, showing u / u_axis_unit (e.g. "... , mm" and 1e-3) */
  double u_axis_unit;         /* m per axis unit; 0 = 1 */
  int n_u_marks;              /* dashed lines across the window at u = u_marks[k], m, */
  const double *u_marks;      /* labelled u_mark_labels[k] at the window's top edge */
  const char *const *u_mark_labels; /* NULL or an entry NULL = unlabelled */
} bm_view_def;

/* Beads at (u[i], v[i]) with radius[i] (m), drawn far to near (largest
 * depth[i] first; depth NULL = in index order), filled with the colour of
 * value[i] on a perceptually uniform blue-green-yellow map (your own control
 * points, viridis-like), with a colour bar (ticks, label) at the right and
 * the title on top. Keeps the aspect ratio (1 m in u = 1 m in v).
 *
 * Details:
 * - The picture is bm_plot_view_size() pixels: width_px x height_px for the
 *   view, a strip at the right for the colour bar and a band on top for the
 *   title. The window is fitted into the view (less a small margin) and
 *   centred; bm_plot_view_pixel() tells where a point lands.
 * - Values outside the colour range take the end colours. From the data, the
 *   range is the finite values' min..max, widened by 5 % of |value| (or by 1
 *   at 0) when they are all equal, 0..1 when there is none.
 * - Beads with a non-finite u, v or radius, or radius <= 0, are skipped; a
 *   non-finite value is drawn grey. Ties in depth keep index order, and a
 *   non-finite depth counts as farthest. Beads are drawn at least half a
 *   pixel in radius, so none vanishes; beads over 2.5 px in radius get a thin
 *   darker rim, so touching beads of one colour stay apart.
 * - n = 0 (arrays may be NULL) draws the window, outlines and colour bar.
 * - BM_OK; BM_ERR_ARGUMENT for a NULL path or def, an empty or non-finite
 *   window, n < 0, missing arrays, a bad size; BM_ERR_IO when the file cannot
 *   be written (err names the path); BM_ERR_MEMORY. */
bm_error_code bm_plot_beads(const char *path, const bm_view_def *def, int n, const double *u,
                            const double *v, const double *depth, const double *radius,
                            const double *value, bm_error *err);

/* A map of cells coloured by value: nx x ny cells between the edges given,
 * in axis units (e.g. mm), x across and y up, on equal scales unless
 * free_aspect. */
typedef struct bm_map_def {
  const char *title, *x_label, *y_label;
  const char *value_label;    /* colour bar label */
  int nx, ny;                 /* cells across and up, >= 1 */
  const double *x_edges;      /* nx + 1, rising */
  const double *y_edges;      /* ny + 1, rising */
  double value_min, value_max;/* colour range; value_min >= value_max = from the data */
  int width_px, height_px;    /* 0 = 960 wide, and as high as equal scales need */
  int free_aspect;            /* 1: x and y on their own scales (e.g. deg across, mm up), the
                                 frame as high as height_px, or 640 px in all when 0 */
  int n_x_marks;              /* dashed lines up the frame at x = x_marks[k], axis units, */
  const double *x_marks;      /* labelled x_mark_labels[k] above the frame's top edge */
  const char *const *x_mark_labels; /* NULL or an entry NULL = unlabelled */
} bm_map_def;

/* Cell (i, j) (i across, j up) filled with the colour of value[j nx + i]
 * on the map of bm_plot_colormap (a non-finite value: light grey, e.g. a
 * cell no bead visited), edge to edge without seams; a frame with ticked
 * axes, the axis labels, a colour bar at the right and the title on top.
 * The colour range from the data is as in bm_plot_beads. BM_OK;
 * BM_ERR_ARGUMENT for a NULL argument, nx or ny < 1, edges that do not
 * rise or are not finite, a bad size; BM_ERR_IO (err names the path),
 * BM_ERR_MEMORY. */
bm_error_code bm_plot_cells(const char *path, const bm_map_def *def, const double *value,
                            bm_error *err);

/* The size of that picture, and where the point (x, y), axis units, lands
 * in it (pixels from the top-left corner, as bm_plot_view_pixel); 0 x 0 and
 * (0, 0)-based nonsense for a def bm_plot_cells refuses. */
void bm_plot_map_size(const bm_map_def *def, int *width_px, int *height_px);
void bm_plot_map_pixel(const bm_map_def *def, double x, double y, double *x_px, double *y_px);

/* The p-th percentile (0 <= p <= 100) of the finite values of x[0..n-1]:
 * linear between the order statistics (x sorted, rank p/100 (m - 1) of the
 * m finite values, as numpy's default). NaN when none is finite or p is out
 * of range. Colour scales that fit a run use it (0 to the 99th percentile of
 * the shown speeds), so a few fast beads do not darken all the others. */
double bm_plot_percentile(const double *x, int n, double p);

/* 1 when this build draws pictures (cairo); 0 when it was built without
 * (cmake -DBM_CAIRO=OFF): bm_plot_lines and bm_plot_beads then write no file
 * and return BM_OK, and runs, studies and the kinetics commands say that they
 * drew none. */
int bm_plot_available(void);
/* What a build without cairo says instead of drawing. */
#define BM_PLOT_UNAVAILABLE \
  "no pictures: this beadmill was built without cairo (rebuild with Debian's libcairo2-dev and cmake -DBM_CAIRO=ON)"

/* The colour of t in [0, 1] on that map (r, g, b in [0, 1]); t is clamped
 * (NaN counts as 0). Dark blue-violet at 0 through blue, teal and green to
 * yellow at 1; the lightness rises all the way and about evenly (CIE L*
 * about 15 at 0, 91 at 1). */
void bm_plot_colormap(double t, double rgb[3]);

/* The size in pixels of the picture bm_plot_beads draws for def (view plus
 * colour bar strip plus title band). */
void bm_plot_view_size(const bm_view_def *def, int *width_px, int *height_px);

/* Where the point (u, v), m, lands in that picture: pixel coordinates from the
 * top-left corner (x right, y down; pixel (i, j) covers x in [i, i + 1)). */
void bm_plot_view_pixel(const bm_view_def *def, double u, double v, double *x_px,
                        double *y_px);

BM_API_END
#ifdef __cplusplus
}
#endif

#endif
