/* The pictures of a run: the seed's two camera views (Fig. 3) from the bead
 * state, and plots of the probe profiles (Fig. 4), the time series and the
 * spectra from a run folder's CSV files, so `beadmill plot` can remake them. */
#include "beadmill/pictures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/geometry.h"
#include "beadmill/plot.h"
#include "core/error.h"
#include "core/json.h"
#include "core/vec.h"

/* The formats' endings, by bit (BM_PLOT_PNG, _SVG, _PDF). */
#define N_FORMATS 3
static const char *const format_ending[N_FORMATS] = {"png", "svg", "pdf"};

/* png_path with its ending "png" swapped for that of format bit k. */
static void path_as(char *out, size_t size, const char *png_path, int k) {
  const size_t n = strlen(png_path);
  snprintf(out, size, "%.*s%s", (int)(n >= 3 ? n - 3 : n), png_path, format_ending[k]);
}

/* A bead view, or a cell map, in each of the formats. */
static bm_error_code beads_out(const char *png_path, int formats, const bm_view_def *def, int n,
                               const double *u, const double *v, const double *depth,
                               const double *radius, const double *value, bm_error *err) {
  char path[4200];
  bm_error_code rc = BM_OK;
  for (int k = 0; k < N_FORMATS && !rc; ++k)
    if (formats & 1 << k) {
      path_as(path, sizeof path, png_path, k);
      rc = bm_plot_beads(path, def, n, u, v, depth, radius, value, err);
    }
  return rc;
}

static bm_error_code cells_out(const char *png_path, int formats, const bm_map_def *def,
                               const double *value, bm_error *err) {
  char path[4200];
  bm_error_code rc = BM_OK;
  for (int k = 0; k < N_FORMATS && !rc; ++k)
    if (formats & 1 << k) {
      path_as(path, sizeof path, png_path, k);
      rc = bm_plot_cells(path, def, value, err);
    }
  return rc;
}

int bm_pictures_formats(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/config.yaml", dir);
  bm_json j;
  bm_error e;
  if (bm_json_load(&j, path, &e)) return BM_PLOT_PNG;
  yaml_node_t *list = bm_json_get(&j, bm_json_get(&j, bm_json_root(&j), "output"), "picture_formats");
  int formats = 0;
  for (int i = 0; i < bm_json_count(list); ++i) {
    yaml_node_t *it = bm_json_item(&j, list, i);
    for (int k = 0; it && it->type == YAML_SCALAR_NODE && k < N_FORMATS; ++k)
      if (!strcmp((const char *)it->data.scalar.value, format_ending[k])) formats |= 1 << k;
  }
  bm_json_free(&j);
  return formats ? formats : BM_PLOT_PNG;
}

bm_error_code bm_pictures_views(const bm_sim *sim, const char *dir, bm_error *err) {
  return bm_pictures_views_as(sim, dir, bm_pictures_formats(dir), err);
}

bm_error_code bm_pictures_plots(const char *dir, bm_error *err) {
  return bm_pictures_plots_as(dir, bm_pictures_formats(dir), err);
}

/* The colour scale of a view that fits the run: 0 to the 99th percentile of
 * the shown beads' speeds (the pins' tip speed would leave nearly every bead
 * dark), and the colour bar's label that says so. */
static double speed_scale(const double *speed, int n, char *label, size_t size) {
  double hi = bm_plot_percentile(speed, n, 99.0);
  if (!(hi > 0.0)) hi = 1.0; /* no bead, or all at rest: any range will do */
  snprintf(label, size, "bead speed, m/s (scale: 0 to the 99th percentile, %.3g)", hi);
  return hi;
}

/* The pins at agitator angle phi as bands in a view: (u, v) of a point q
 * relative to the front lid's centre is (q.eu, q.ev); the band runs from the
 * shaft's surface to the tip. keep(dir) = 0 leaves a pin out. Returns the bands. */
static int pin_bands(const bm_mill_def *m, double phi, const double eu[3], const double ev[3],
                     int along_axis, const double axis[3], double max_cos_e1, const double e1[3],
                     double *bars) {
  int nb = 0;
  const double rs = 0.5 * m->shaft_diameter_m;
  for (int k = 0; k < bm_mill_pin_count(m) && nb < 64; ++k) {
    double base[3], dir[3];
    if (bm_mill_pin_axis(m, phi, k, base, dir)) continue;
    if (fabs(bm_dot(dir, e1)) > max_cos_e1) continue; /* far from the section's plane */
    double a[3], b[3];
    for (int c = 0; c < 3; ++c) {
      const double q = base[c] - m->origin_m[c];
      a[c] = q + rs * dir[c];
      b[c] = q + m->pin_reach_m * dir[c];
    }
    double *o = bars + 5 * nb++;
    o[0] = along_axis ? bm_dot(a, axis) : bm_dot(a, eu);
    o[1] = bm_dot(a, ev);
    o[2] = along_axis ? bm_dot(b, axis) : bm_dot(b, eu);
    o[3] = bm_dot(b, ev);
    o[4] = m->pin_diameter_m;
  }
  return nb;
}

/* Marks along the axis: the two lids and each pin row, labelled. */
typedef struct axial_marks {
  int n;
  double u[BM_MAX_PIN_ROWS + 2];
  char text[BM_MAX_PIN_ROWS + 2][64];
  const char *labels[BM_MAX_PIN_ROWS + 2];
} axial_marks;

static void axial_marks_of(const bm_mill_def *m, axial_marks *am) {
  am->n = 0;
  am->u[am->n] = 0.0;
  snprintf(am->text[am->n++], 64, "front lid");
  for (int r = 0; r < m->n_pin_rows && am->n < BM_MAX_PIN_ROWS + 1; ++r) {
    am->u[am->n] = m->pin_rows[r].axial_m;
    snprintf(am->text[am->n++], 64, "pin row %d, %.4g mm", r + 1, 1e3 * m->pin_rows[r].axial_m);
  }
  am->u[am->n] = m->chamber_length_m;
  snprintf(am->text[am->n++], 64, "back lid");
  for (int i = 0; i < am->n; ++i) am->labels[i] = am->text[i];
}

bm_error_code bm_pictures_views_as(const bm_sim *sim, const char *dir, int formats, bm_error *err) {
  const bm_sim_def *sd = bm_sim_definition(sim);
  const bm_mill_def *m = &sd->mill;
  if (!m->enabled) return BM_OK;
  const int n = bm_sim_bead_count(sim);
  const double *x = bm_sim_positions(sim), *v = bm_sim_velocities(sim), *rad = bm_sim_radii(sim);
  double axis[3], e1[3], e2[3];
  bm_mill_frame(m, axis, e1, e2);
  const double R = 0.5 * m->chamber_diameter_m, L = m->chamber_length_m;
  const double *g = sd->gravity_m_s2, ga = bm_dot(g, axis);
  const double gp[3] = {g[0] - ga * axis[0], g[1] - ga * axis[1], g[2] - ga * axis[2]};
  const double th_b = bm_norm(gp) > 0.0 ? atan2(bm_dot(gp, e2), bm_dot(gp, e1)) : -0.5 * BM_PI;
  const double phi = bm_sim_agitator_angle(sim);
  const double me1[3] = {-e1[0], -e1[1], -e1[2]}; /* seen from the front, e1 points left */
  double *u = malloc(sizeof(double) * (n + 1)), *w = malloc(sizeof(double) * (n + 1)),
         *depth = malloc(sizeof(double) * (n + 1)), *speed = malloc(sizeof(double) * (n + 1)),
         *rr = malloc(sizeof(double) * (n + 1));
  bm_error_code rc;
  if (!u || !w || !depth || !speed || !rr) {
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory (pictures)");
    goto done;
  }
  char title[256], path[4200], label[160], rpm[64];
  double bars[5 * 64];
  axial_marks am;
  axial_marks_of(m, &am);
  snprintf(rpm, sizeof rpm, "agitator, %g rpm", fabs(m->speed_rpm));
  /* front view: through the front lid, looking along the axis; e1 to the
   * left, e2 up; the nearest beads last */
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const double q[3] = {x[3 * i] - m->origin_m[0], x[3 * i + 1] - m->origin_m[1], x[3 * i + 2] - m->origin_m[2]};
    const double t = bm_dot(q, axis);
    if (t > 6.0 * rad[i]) continue; /* only the layers a camera sees */
    u[k] = bm_dot(q, me1);
    w[k] = bm_dot(q, e2);
    depth[k] = t;
    rr[k] = rad[i];
    speed[k] = bm_norm(&v[3 * i]);
    ++k;
  }
  const double circles[6] = {0.0, 0.0, R, 0.0, 0.0, 0.5 * m->shaft_diameter_m};
  snprintf(title, sizeof title, "front view through the lid, %g rpm, t = %.4f s (pins outlined)", m->speed_rpm,
           bm_sim_time(sim));
  double hi = speed_scale(speed, k, label, sizeof label);
  /* right-handed about the axis, seen along it from the front: clockwise
   * (angles as seen run counterclockwise, so a positive speed runs them down) */
  const double ra = 0.6 * 0.5 * m->shaft_diameter_m, sgn = m->speed_rpm >= 0 ? -1.0 : 1.0;
  bm_view_def fv = {.title = title, .value_label = label, .u_min = -1.05 * R, .u_max = 1.05 * R,
                    .v_min = -1.05 * R, .v_max = 1.05 * R, .value_min = 0.0, .value_max = hi,
                    .n_circles = 2, .circles = circles, .scale_bar_m = 0.01, .scale_bar_label = "10 mm",
                    .n_bars = m->agitator_meshed ? 0 : pin_bands(m, phi, me1, e2, 0, axis, 2.0, e1, bars), .bars = bars,
                    .arrow = {0.0, 0.0, ra, 0.5 * BM_PI - sgn * 0.6 * BM_PI, 0.5 * BM_PI + sgn * 0.6 * BM_PI},
                    .arrow_label = m->speed_rpm != 0 ? rpm : NULL};
  if (m->speed_rpm == 0) fv.arrow[2] = 0.0;
  snprintf(path, sizeof path, "%s/front_view.png", dir);
  if ((rc = beads_out(path, formats, &fv, k, u, w, depth, rr, speed, err))) goto done;
  /* bottom view: through the chamber wall from below, the wall unrolled:
   * axial position to the right, arc length from the bottom line up */
  k = 0;
  for (int i = 0; i < n; ++i) {
    const double q[3] = {x[3 * i] - m->origin_m[0], x[3 * i + 1] - m->origin_m[1], x[3 * i + 2] - m->origin_m[2]};
    const double t = bm_dot(q, axis), a = bm_dot(q, e1), b = bm_dot(q, e2);
    const double rho = sqrt(a * a + b * b);
    double dth = atan2(b, a) - th_b;
    while (dth > BM_PI) dth -= 2.0 * BM_PI;
    while (dth <= -BM_PI) dth += 2.0 * BM_PI;
    if (fabs(dth) > 0.5 * BM_PI || R - rho > 6.0 * rad[i]) continue;
    u[k] = t;
    w[k] = R * dth;
    depth[k] = R - rho;
    rr[k] = rad[i];
    speed[k] = bm_norm(&v[3 * i]);
    ++k;
  }
  const double rects[4] = {0.0, -0.5 * BM_PI * R, L, 0.5 * BM_PI * R};
  snprintf(title, sizeof title, "bottom view through the wall (unrolled), %g rpm, t = %.4f s",
           m->speed_rpm, bm_sim_time(sim));
  hi = speed_scale(speed, k, label, sizeof label);
  bm_view_def bv = {.title = title, .value_label = label, .u_min = -0.02 * L, .u_max = 1.02 * L,
                    .v_min = -0.52 * BM_PI * R, .v_max = 0.52 * BM_PI * R, .value_min = 0.0,
                    .value_max = hi, .n_rects = 1, .rects = rects, .scale_bar_m = 0.01,
                    .scale_bar_label = "10 mm", .u_axis_label = "axial distance from the front lid, mm",
                    .u_axis_unit = 1e-3, .n_u_marks = am.n, .u_marks = am.u, .u_mark_labels = am.labels};
  snprintf(path, sizeof path, "%s/bottom_view.png", dir);
  if ((rc = beads_out(path, formats, &bv, k, u, w, depth, rr, speed, err))) goto done;
  /* side section: the beads within three radii of the plane of the axis and
   * e2 (upright), axial position to the right, e2 up, seen along -e1; where
   * the agitator's parts (pins, discs, a mesh's slots) sweep, beads are few */
  k = 0;
  for (int i = 0; i < n; ++i) {
    const double q[3] = {x[3 * i] - m->origin_m[0], x[3 * i + 1] - m->origin_m[1], x[3 * i + 2] - m->origin_m[2]};
    const double a = bm_dot(q, e1);
    if (fabs(a) > 3.0 * rad[i]) continue;
    u[k] = bm_dot(q, axis);
    w[k] = bm_dot(q, e2);
    depth[k] = -a;
    rr[k] = rad[i];
    speed[k] = bm_norm(&v[3 * i]);
    ++k;
  }
  const double rs = 0.5 * m->shaft_diameter_m;
  const double srects[8] = {0.0, -R, L, R, m->shaft_start_m, -rs, m->shaft_end_m, rs};
  snprintf(title, sizeof title, "side section through the axis, %g rpm, t = %.4f s (pins near it outlined)",
           m->speed_rpm, bm_sim_time(sim));
  hi = speed_scale(speed, k, label, sizeof label);
  /* the pins within 30 degrees of the section's plane (|dir . e1| < 1/2) */
  bm_view_def sv = {.title = title, .value_label = label, .u_min = -0.02 * L, .u_max = 1.02 * L,
                    .v_min = -1.05 * R, .v_max = 1.05 * R, .value_min = 0.0, .value_max = hi,
                    .n_rects = m->agitator_meshed ? 1 : 2, .rects = srects, .scale_bar_m = 0.01,
                    .scale_bar_label = "10 mm", .u_axis_label = "axial distance from the front lid, mm",
                    .u_axis_unit = 1e-3, .n_u_marks = am.n, .u_marks = am.u, .u_mark_labels = am.labels,
                    .n_bars = m->agitator_meshed ? 0 : pin_bands(m, phi, axis, e2, 1, axis, 0.5, e1, bars),
                    .bars = bars};
  snprintf(path, sizeof path, "%s/side_section.png", dir);
  rc = beads_out(path, formats, &sv, k, u, w, depth, rr, speed, err);
done:
  free(u);
  free(w);
  free(depth);
  free(speed);
  free(rr);
  return rc;
}

/* A CSV file as columns of numbers: the header line (after # comments)
 * names them. Returns the rows read, or -1 when the file cannot be read. */
typedef struct table {
  int cols, rows;
  char names[64][64];
  double *v; /* rows x cols */
} table;

static int table_read(const char *path, table *t) {
  memset(t, 0, sizeof *t);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[8192];
  int cap = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    line[strcspn(line, "\r\n")] = '\0';
    if (!t->cols) {
      for (char *s = strtok(line, ","); s && t->cols < 64; s = strtok(NULL, ","))
        snprintf(t->names[t->cols++], 64, "%s", s);
      continue;
    }
    if (t->rows == cap) {
      cap = cap ? 2 * cap : 256;
      double *q = realloc(t->v, sizeof(double) * (size_t)cap * t->cols);
      if (!q) break;
      t->v = q;
    }
    char *s = line;
    for (int c = 0; c < t->cols; ++c) {
      char *end;
      double x = strtod(s, &end);
      t->v[(size_t)t->rows * t->cols + c] = end == s ? NAN : x;
      s = strchr(end, ',');
      if (!s) {
        for (int c2 = c + 1; c2 < t->cols; ++c2) t->v[(size_t)t->rows * t->cols + c2] = NAN;
        break;
      }
      ++s;
    }
    t->rows++;
  }
  fclose(f);
  return t->rows;
}

static int table_col(const table *t, const char *name) {
  for (int c = 0; c < t->cols; ++c)
    if (!strcmp(t->names[c], name)) return c;
  return -1;
}

/* Column c as a fresh array (NaN where missing). */
static double *table_column(const table *t, int c) {
  double *x = malloc(sizeof(double) * (size_t)(t->rows ? t->rows : 1));
  if (x)
    for (int r = 0; r < t->rows; ++r) x[r] = c >= 0 ? t->v[(size_t)r * t->cols + c] : NAN;
  return x;
}

/* A plot, or none when there is nothing to draw yet (a run that ended in its
 * warm-up): only real failures (I/O, memory) count. */
static bm_error_code plot(const char *png_path, int formats, const bm_plot_def *d, const bm_series *s,
                          int n, bm_error *err) {
  char path[4200];
  for (int k = 0; k < N_FORMATS; ++k) {
    if (!(formats & 1 << k)) continue;
    path_as(path, sizeof path, png_path, k);
    bm_error e;
    bm_error_code rc = bm_plot_lines(path, d, s, n, &e);
    if (rc == BM_ERR_ARGUMENT) return BM_OK;
    if (rc) {
      if (err) *err = e;
      return rc;
    }
  }
  return BM_OK;
}

/* dir/name as a table: its rows, or 0 (nothing kept) when it is missing or empty. */
static int table_read_in(const char *dir, const char *name, table *t) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  if (table_read(path, t) > 0) return t->rows;
  free(t->v);
  t->v = NULL;
  return 0;
}

/* One probe profile: its CSV, picture and labels. */
typedef struct profile_plot {
  const char *csv, *png, *series, *title, *x_label, *y_label;
} profile_plot;

static const profile_plot profile_plots[2] = {
    {"probe_bottom.csv", "profile_bottom.png", "beads at the wall",
     "bottom view: bead speed along the chamber bottom (seed Fig. 4)", "distance from the front lid, mm",
     "mean speed along the wall, m/s"},
    {"probe_front.csv", "profile_front.png", "beads at the lid",
     "front view: bead speed along the lid's radius (seed Fig. 4)", "radius, mm",
     "mean speed in the lid's plane, m/s"}};

/* Bins with fewer samples than this are drawn apart (open markers): their
 * mean is noisy. */
#define FEW_SAMPLES 30

static bm_error_code plot_profiles(const char *dir, int formats, bm_error *err) {
  bm_error_code rc = BM_OK;
  for (int k = 0; k < 2 && !rc; ++k) {
    const profile_plot *pp = &profile_plots[k];
    table t;
    if (!table_read_in(dir, pp->csv, &t)) continue;
    const int c_sd = table_col(&t, "speed_sd_m_s"); /* written by newer runs only */
    double *x = table_column(&t, table_col(&t, "position_m")), *y = table_column(&t, table_col(&t, "view_speed_m_s")),
           *n = table_column(&t, table_col(&t, "bead_samples")), *sd = table_column(&t, c_sd),
           *y_few = table_column(&t, -1);
    double n_lo = INFINITY, n_hi = -INFINITY;
    int n_few = 0;
    for (int r = 0; r < t.rows; ++r) {
      x[r] *= 1e3;
      if (isfinite(n[r])) n_lo = fmin(n_lo, n[r]), n_hi = fmax(n_hi, n[r]);
      if (isfinite(n[r]) && n[r] < FEW_SAMPLES) { /* apart, without a bar */
        y_few[r] = y[r];
        y[r] = NAN;
        ++n_few;
      }
    }
    char name[160], few[96], title[320];
    snprintf(name, sizeof name, "%s: mean%s", pp->series,
             c_sd >= 0 ? ", bars: \u00b1 1 SD of bead speed" : "");
    snprintf(few, sizeof few, "bins with under %d samples (%d)", FEW_SAMPLES, n_few);
    bm_series s[2] = {{.name = name, .n = t.rows, .x = x, .y = y, .y_err = c_sd >= 0 ? sd : NULL},
                      {.name = few, .n = t.rows, .x = x, .y = y_few, .style = BM_PLOT_MARKERS, .color = 4}};
    if (n_lo <= n_hi)
      snprintf(title, sizeof title, "%s; %.0f to %.0f samples per bin", pp->title, n_lo, n_hi);
    else
      snprintf(title, sizeof title, "%s", pp->title);
    bm_plot_def d = {.title = title, .x_label = pp->x_label, .y_label = pp->y_label};
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, pp->png);
    rc = plot(path, formats, &d, s, n_few ? 2 : 1, err);
    free(x);
    free(y);
    free(n);
    free(sd);
    free(y_few);
    free(t.v);
  }
  return rc;
}

/* The figures of summary.json the plots use; NaN where one is missing (a run
 * folder from before a figure existed, or no summary at all). */
typedef struct summary_figs {
  double ew, ew_se, power, power_se, warmup, rpm;
} summary_figs;

static double summary_num(bm_json *j, const char *key) {
  bm_error e;
  double x = NAN;
  if (bm_json_num(j, bm_json_root(j), key, &x, &e)) return NAN;
  return x;
}

/* E_w's standard error: E_w_stderr_J_per_kg_s, or E_w_stderr, its name in
 * run folders written before the rename (drop it once none are left). */
static double summary_ew_stderr(bm_json *j) {
  const double x = summary_num(j, "E_w_stderr_J_per_kg_s");
  return isfinite(x) ? x : summary_num(j, "E_w_stderr");
}

static void summary_read(const char *dir, summary_figs *f) {
  f->ew = f->ew_se = f->power = f->power_se = f->warmup = f->rpm = NAN;
  char path[4200];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  bm_json j;
  bm_error e;
  if (bm_json_load(&j, path, &e)) return;
  f->ew = summary_num(&j, "E_w_J_per_kg_s");
  f->ew_se = summary_ew_stderr(&j);
  f->power = summary_num(&j, "power_W");
  f->power_se = summary_num(&j, "power_stderr_W");
  f->warmup = summary_num(&j, "warmup_s");
  f->rpm = summary_num(&j, "agitator_speed_rpm");
  bm_json_free(&j);
}

/* The y range that shows the measured window (t >= warm-up): its points and
 * the mean's band, widened by 15 % a side; the start-up spike runs off the
 * top. 0 when the window has no finite point. */
static int window_range(const double *t, const double *y, int n, double warmup, double mean,
                        double se, double *lo, double *hi) {
  double a = INFINITY, b = -INFINITY;
  for (int i = 0; i < n; ++i)
    if (isfinite(t[i]) && isfinite(y[i]) && t[i] > warmup) {
      a = fmin(a, y[i]);
      b = fmax(b, y[i]);
    }
  if (!(a <= b)) return 0;
  if (isfinite(mean)) {
    const double d = isfinite(se) ? fabs(se) : 0.0;
    a = fmin(a, mean - d);
    b = fmax(b, mean + d);
  }
  double span = b - a;
  if (!(span > 0)) span = a != 0 ? 0.1 * fabs(a) : 1.0;
  *lo = a - 0.15 * span;
  *hi = b + 0.15 * span;
  return 1;
}

/* One time series with its warm-up shaded and the window's mean +- standard
 * error as a line and band, the y range fitted to the window. */
static bm_error_code plot_series_in_window(const char *path, int formats, bm_plot_def *d, const char *name,
                                           const double *t, const double *y, int n, double warmup,
                                           double mean, double se, const char *unit, bm_error *err) {
  char band[160];
  bm_series s = {.name = name, .n = n, .x = t, .y = y};
  if (isfinite(warmup) && warmup > 0) {
    d->shade_x0 = -1e30; /* from the left edge */
    d->shade_x1 = warmup;
    d->shade_label = "warm-up (not measured)";
  }
  if (isfinite(mean)) {
    d->band = 1;
    d->band_y = mean;
    d->band_dy = isfinite(se) ? se : 0.0;
    /* the mean to the standard error's second significant digit */
    const int dec = isfinite(se) && se > 0 ? (int)fmax(0.0, 1.0 - floor(log10(se))) : 3;
    snprintf(band, sizeof band, "window mean %.*f \u00b1 %.*f %s (standard error)", dec, mean, dec,
             isfinite(se) ? se : 0.0, unit);
    d->band_label = band;
  }
  if (isfinite(warmup)) window_range(t, y, n, warmup, mean, se, &d->y_min, &d->y_max);
  return plot(path, formats, d, &s, 1, err);
}

static bm_error_code plot_timeseries(const char *dir, int formats, bm_error *err) {
  char path[4200];
  table t;
  if (!table_read_in(dir, "timeseries.csv", &t)) return BM_OK;
  summary_figs f;
  summary_read(dir, &f);
  double *x = table_column(&t, table_col(&t, "t_end_s")), *ew = table_column(&t, table_col(&t, "E_w_J_per_kg_s")),
         *pw = table_column(&t, table_col(&t, "power_W"));
  bm_error_code rc = BM_OK;
  bm_plot_def d1 = {.title = "specific impact energy per sample interval (seed Eq. 9)", .x_label = "time, s",
                    .y_label = "E_w, J/(kg s)"};
  snprintf(path, sizeof path, "%s/ew.png", dir);
  if (table_col(&t, "E_w_J_per_kg_s") >= 0)
    rc = plot_series_in_window(path, formats, &d1, "E_w per interval", x, ew, t.rows, f.warmup, f.ew, f.ew_se,
                               "J/(kg s)", err);
  /* no agitator (no mill, or standing still), or no power measured: no plot */
  int any_power = 0;
  for (int r = 0; r < t.rows; ++r) any_power |= isfinite(pw[r]) && pw[r] != 0.0;
  bm_plot_def d2 = {.title = "agitator power draw per sample interval", .x_label = "time, s", .y_label = "power, W"};
  snprintf(path, sizeof path, "%s/power.png", dir);
  if (!rc && any_power && f.rpm != 0.0)
    rc = plot_series_in_window(path, formats, &d2, "power per interval", x, pw, t.rows, f.warmup, f.power, f.power_se,
                               "W", err);
  free(x);
  free(ew);
  free(pw);
  free(t.v);
  return rc;
}

static bm_error_code plot_spectra(const char *dir, int formats, bm_error *err) {
  char path[4200];
  table t;
  if (!table_read_in(dir, "spectra.csv", &t)) return BM_OK;
  /* impact energy spectra, one curve per kind, against the bin's centre */
  bm_series s[16];
  double *col[16], *x = malloc(sizeof(double) * (size_t)t.rows);
  int ns = 0;
  const int lo = table_col(&t, "E_low_J"), hi = table_col(&t, "E_high_J");
  for (int r = 0; r < t.rows; ++r) {
    const double a = t.v[(size_t)r * t.cols + lo], b = t.v[(size_t)r * t.cols + hi];
    x[r] = isfinite(a) && isfinite(b) ? sqrt(a * b) : NAN; /* the open end bins are left out */
  }
  for (int c = 0; c < t.cols && ns < 16; ++c)
    if (!strncmp(t.names[c], "impact_", 7) && strncmp(t.names[c], "impact_normal", 13)) {
      col[ns] = table_column(&t, c);
      for (int r = 0; r < t.rows; ++r)
        if (col[ns][r] <= 0.0) col[ns][r] = NAN;
      s[ns] = (bm_series){.name = t.names[c] + 7, .n = t.rows, .x = x, .y = col[ns]};
      ++ns;
    }
  bm_plot_def d = {.title = "collision energy spectra of the measured window, by what the bead hit",
                   .x_label = "impact energy 1/2 m v^2, J", .y_label = "events per bin", .log_x = 1, .log_y = 1};
  snprintf(path, sizeof path, "%s/spectra.png", dir);
  bm_error_code rc = ns ? plot(path, formats, &d, s, ns, err) : BM_OK;
  for (int k = 0; k < ns; ++k) free(col[k]);
  free(x);
  free(t.v);
  return rc;
}

/* The distinct values of column c (bin centres), sorted; their count. */
static int distinct_sorted(const table *t, int c, double *out, int max) {
  int n = 0;
  for (int r = 0; r < t->rows; ++r) {
    const double x = t->v[(size_t)r * t->cols + c];
    if (!isfinite(x)) continue;
    int k = 0;
    while (k < n && out[k] != x) ++k;
    if (k < n) continue;
    if (n == max) return -1;
    for (k = n++; k > 0 && out[k - 1] > x; --k) out[k] = out[k - 1];
    out[k] = x;
  }
  return n;
}

/* Edges of bins from their centres (halfway between, the ends as far out
 * again), in mm; a single bin starts at 0 (the axis, the front lid), where
 * the field's bins start, or is 2 mm wide when its centre is not above 0. */
static void edges_of(const double *c, int n, double *e) {
  for (int i = 1; i < n; ++i) e[i] = 0.5e3 * (c[i - 1] + c[i]);
  if (n == 1) {
    e[0] = c[0] > 0 ? 0.0 : 1e3 * c[0] - 1.0;
    e[1] = c[0] > 0 ? 2e3 * c[0] : 1e3 * c[0] + 1.0;
    return;
  }
  e[0] = 1e3 * c[0] - (e[1] - 1e3 * c[0]);
  e[n] = 1e3 * c[n - 1] + (1e3 * c[n - 1] - e[n - 1]);
}

#define MAP_MAX_BINS 1024

/* field_map_speed.png and field_map_solid.png: field.csv's bins averaged
 * over the angle on the (axial, r) plane, as papers on stirred mills show
 * them. The speed is weighted by bead_samples (a mean over the beads seen);
 * the solid fraction is a plain mean (the bins of a ring hold equal volumes). */
static bm_error_code plot_field_map(const char *dir, int formats, bm_error *err) {
  table t;
  if (!table_read_in(dir, "field.csv", &t)) return BM_OK;
  const int cr = table_col(&t, "r_m"), ct = table_col(&t, "t_m"), cf = table_col(&t, "solid_fraction"),
            cn = table_col(&t, "bead_samples"), cv = table_col(&t, "speed_m_s");
  static double rc_[MAP_MAX_BINS], tc_[MAP_MAX_BINS], re[MAP_MAX_BINS + 1], te[MAP_MAX_BINS + 1];
  const int nr = cr >= 0 ? distinct_sorted(&t, cr, rc_, MAP_MAX_BINS) : 0;
  const int nt = ct >= 0 ? distinct_sorted(&t, ct, tc_, MAP_MAX_BINS) : 0;
  bm_error_code rc = BM_OK;
  if (nr < 1 || nt < 1 || cf < 0 || cn < 0 || cv < 0) goto done; /* not a field we know */
  double *sw = calloc((size_t)nr * nt, sizeof *sw), *swv = calloc((size_t)nr * nt, sizeof *swv),
         *sf = calloc((size_t)nr * nt, sizeof *sf), *nf = calloc((size_t)nr * nt, sizeof *nf);
  if (!sw || !swv || !sf || !nf) {
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory (field map)");
    goto freed;
  }
  for (int r = 0; r < t.rows; ++r) {
    const double *row = t.v + (size_t)r * t.cols;
    int i = 0, j = 0;
    while (i < nt && tc_[i] != row[ct]) ++i;
    while (j < nr && rc_[j] != row[cr]) ++j;
    if (i == nt || j == nr) continue;
    const int k = j * nt + i;
    if (isfinite(row[cf])) sf[k] += row[cf], nf[k] += 1.0;
    if (isfinite(row[cn]) && row[cn] > 0 && isfinite(row[cv])) sw[k] += row[cn], swv[k] += row[cn] * row[cv];
  }
  double hi_v = 0.0, hi_f = 0.0;
  for (int k = 0; k < nr * nt; ++k) {
    swv[k] = sw[k] > 0 ? swv[k] / sw[k] : NAN; /* no bead seen: no speed */
    sf[k] = nf[k] > 0 && sw[k] > 0 ? sf[k] / nf[k] : NAN; /* no bead ever: in the shaft */
    if (isfinite(swv[k])) hi_v = fmax(hi_v, swv[k]);
    if (isfinite(sf[k])) hi_f = fmax(hi_f, sf[k]);
  }
  edges_of(tc_, nt, te);
  edges_of(rc_, nr, re);
  char path[4200];
  bm_map_def d = {.title = "bead speed averaged over the angle (by bead samples), (axial, r) plane", .x_label = "axial distance from the front lid, mm",
                  .y_label = "radius, mm", .value_label = "bead speed, m/s (grey: no bead)",
                  .nx = nt, .ny = nr, .x_edges = te, .y_edges = re, .value_min = 0.0, .value_max = hi_v > 0 ? hi_v : 1.0};
  snprintf(path, sizeof path, "%s/field_map_speed.png", dir);
  if ((rc = cells_out(path, formats, &d, swv, err))) goto freed;
  d.title = "solid fraction averaged over the angle, (axial, r) plane";
  d.value_label = "solid fraction (bead volume / bin volume; grey: no bead)";
  d.value_max = hi_f > 0 ? hi_f : 1.0;
  snprintf(path, sizeof path, "%s/field_map_solid.png", dir);
  rc = cells_out(path, formats, &d, sf, err);
freed:
  free(sw);
  free(swv);
  free(sf);
  free(nf);
done:
  free(t.v);
  return rc;
}

/* wear.csv's pin side bins, one row each (the part's number among the pins). */
typedef struct wear_row {
  int pin;
  double along_mm, angle_deg, area_m2, w_m2[2]; /* tangential, impact */
} wear_row;

#define WEAR_MAX_ALONG 64
#define WEAR_MAX_AROUND 64

/* The pins' rows of dir/wear.csv (and their tips' power and area summed in
 * tip[0..2]: tangential W, impact W, m2); their count, 0 without a pin or a
 * file, -1 out of memory. Its own reader: the part, kind and surface columns
 * are names, which table_read cannot keep. */
static int wear_read(const char *dir, wear_row **out, double tip[3]) {
  char path[4200], line[1024], last[64] = "";
  snprintf(path, sizeof path, "%s/wear.csv", dir);
  *out = NULL;
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  const char *want[7] = {"part", "part_kind", "surface", "along_mm", "angle_deg", "area_m2", "tangential_W_m2"};
  int col[8], n = 0, cap = 0, pins = -1;
  for (int k = 0; k < 8; ++k) col[k] = -1;
  if (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\r\n")] = '\0';
    int c = 0;
    for (char *s = strtok(line, ","); s; s = strtok(NULL, ","), ++c) {
      for (int k = 0; k < 7; ++k)
        if (!strcmp(s, want[k])) col[k] = c;
      if (!strcmp(s, "impact_W_m2")) col[7] = c;
    }
  }
  for (int k = 0; k < 8; ++k)
    if (col[k] < 0) goto done; /* not a wear file we know */
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\r\n")] = '\0';
    char *cell[32] = {0};
    int nc = 0;
    for (char *s = line, *e; nc < 32; s = e + 1) {
      cell[nc++] = s;
      if (!(e = strchr(s, ','))) break;
      *e = '\0';
    }
    int short_row = 0;
    for (int k = 0; k < 8; ++k) short_row |= col[k] >= nc;
    if (short_row || strcmp(cell[col[1]], "pin")) continue;
    if (strcmp(cell[col[0]], last)) ++pins, snprintf(last, sizeof last, "%s", cell[col[0]]);
    const double area = strtod(cell[col[5]], NULL), t = strtod(cell[col[6]], NULL), i = strtod(cell[col[7]], NULL);
    if (!strcmp(cell[col[2]], "tip")) {
      if (isfinite(t) && isfinite(i) && area > 0) tip[0] += t * area, tip[1] += i * area, tip[2] += area;
      continue;
    }
    if (strcmp(cell[col[2]], "side")) continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 256;
      wear_row *q = realloc(*out, sizeof *q * (size_t)cap);
      if (!q) {
        n = -1;
        goto done;
      }
      *out = q;
    }
    (*out)[n++] = (wear_row){pins, strtod(cell[col[3]], NULL), strtod(cell[col[4]], NULL), area, {t, i}};
  }
done:
  fclose(f);
  if (n <= 0) free(*out), *out = NULL;
  return n;
}

/* wear.png and wear_impact.png: the pins' tangential and impact power per
 * area, averaged over all pins (power over area, bin by bin: the pins are
 * alike and a mean reads at a glance), by the distance from the pin's root
 * up and the angle from its leading face across, the leading face in the
 * middle (-180..180, the 180 deg bin split over both edges). No pin rows:
 * no picture (a disc mill, no mill). */
static bm_error_code plot_wear(const char *dir, int formats, bm_error *err) {
  wear_row *r;
  double tip[3] = {0, 0, 0};
  const int n = wear_read(dir, &r, tip);
  if (n < 0) return bm_error_set(err, BM_ERR_MEMORY, "out of memory (wear map)");
  if (n == 0) return BM_OK;
  /* each pin's bins by rank along it (its root half a bin below the first
   * centre); the angles shared by all */
  int n_pins = r[n - 1].pin + 1, n_along = 0, n_around = 0;
  double around[WEAR_MAX_AROUND], len_mm = 0.0;
  bm_error_code rc = BM_OK;
  double *p = calloc((size_t)2 * WEAR_MAX_ALONG * WEAR_MAX_AROUND, sizeof *p),
         *a = calloc((size_t)WEAR_MAX_ALONG * WEAR_MAX_AROUND, sizeof *a);
  int *rank = calloc((size_t)n, sizeof *rank);
  if (!p || !a || !rank) {
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory (wear map)");
    goto freed;
  }
  for (int k = 0; k < n; ++k) {
    int j = 0;
    while (j < n_around && around[j] != r[k].angle_deg) ++j;
    if (j == n_around) {
      if (n_around == WEAR_MAX_AROUND || !isfinite(r[k].angle_deg)) goto freed; /* not a map we know */
      around[n_around++] = r[k].angle_deg;
    }
  }
  for (int k = 1; k < n_around; ++k) /* sorted, so the bins go round in order */
    for (int j = k; j > 0 && around[j - 1] > around[j]; --j) {
      const double x = around[j];
      around[j] = around[j - 1], around[j - 1] = x;
    }
  for (int pin = 0, k0 = 0; pin < n_pins; ++pin) {
    int k1 = k0;
    while (k1 < n && r[k1].pin == pin) ++k1;
    double along[WEAR_MAX_ALONG];
    int m = 0;
    for (int k = k0; k < k1; ++k) {
      int i = 0;
      while (i < m && along[i] != r[k].along_mm) ++i;
      if (i == m) {
        if (m == WEAR_MAX_ALONG) goto freed;
        along[m++] = r[k].along_mm;
      }
    }
    for (int k = k0; k < k1; ++k) {
      int below = 0;
      for (int i = 0; i < m; ++i) below += along[i] < r[k].along_mm;
      rank[k] = below;
    }
    if (m > n_along) n_along = m;
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < m; ++i) lo = fmin(lo, along[i]), hi = fmax(hi, along[i]);
    if (m > 0) len_mm += m > 1 ? (hi - lo) * m / (m - 1) : 2.0 * lo; /* a lone bin: from the axis */
    k0 = k1;
  }
  len_mm /= n_pins;
  if (!(len_mm > 0) || n_along < 1 || n_around < 1) goto freed;
  for (int k = 0; k < n; ++k) {
    int j = 0;
    while (around[j] != r[k].angle_deg) ++j;
    const int c = rank[k] * n_around + j;
    if (!(r[k].area_m2 > 0)) continue;
    for (int q = 0; q < 2; ++q)
      if (isfinite(r[k].w_m2[q])) p[2 * c + q] += r[k].w_m2[q] * r[k].area_m2;
    a[c] += r[k].area_m2;
  }
  /* across: the bins centred on the angles put into -180..180; the one at
   * 180 (when there is one) shown at both edges */
  const double span = 360.0 / n_around;
  double xe[WEAR_MAX_AROUND + 2], ye[WEAR_MAX_ALONG + 1];
  int col_bin[WEAR_MAX_AROUND + 1], nx = 0;
  xe[0] = -180.0;
  for (int s = 0; s <= n_around; ++s) { /* by angle from -180 up */
    const double lo = -180.0 + s * span - 0.5 * span, hi = lo + span;
    const double c = fmod(lo + 0.5 * span + 360.0, 360.0);
    int j = 0;
    while (j < n_around && fabs(around[j] - c) > 1e-6 * span) ++j;
    if (j == n_around) continue;
    col_bin[nx] = j;
    xe[nx + 1] = fmin(hi, 180.0);
    if (lo < -180.0) xe[nx] = -180.0;
    else xe[nx] = lo;
    ++nx;
  }
  if (nx < 1) goto freed;
  xe[0] = fmax(xe[0], -180.0);
  for (int i = 0; i <= n_along; ++i) ye[i] = len_mm * i / n_along;
  double *v = calloc((size_t)2 * nx * n_along, sizeof *v);
  if (!v) {
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory (wear map)");
    goto freed;
  }
  double hi[2] = {0.0, 0.0};
  for (int i = 0; i < n_along; ++i)
    for (int x = 0; x < nx; ++x)
      for (int q = 0; q < 2; ++q) {
        const int c = i * n_around + col_bin[x];
        const double w = a[c] > 0 ? p[2 * c + q] / a[c] : NAN;
        v[q * nx * n_along + i * nx + x] = w;
        if (isfinite(w)) hi[q] = fmax(hi[q], w);
      }
  const double mark[1] = {0.0};
  const char *const mark_label[1] = {"leading face"};
  static const char *const what[2] = {"tangential (sliding)", "impact"};
  static const char *const stem[2] = {"wear.png", "wear_impact.png"};
  for (int q = 0; q < 2 && !rc; ++q) {
    char title[200], path[4200];
    if (tip[2] > 0)
      snprintf(title, sizeof title, "pins' %s power per area, mean of %d pins (flat tip: %.3g W/m2)", what[q], n_pins,
               tip[q] / tip[2]);
    else
      snprintf(title, sizeof title, "pins' %s power per area, mean of %d pins", what[q], n_pins);
    char value_label[96];
    snprintf(value_label, sizeof value_label, "%s power per area, W/m2", what[q]);
    bm_map_def d = {.title = title,
                    .x_label = "angle around the pin from its leading face, deg (90: towards the back lid)",
                    .y_label = "along the pin from its root, mm",
                    .value_label = value_label,
                    .nx = nx, .ny = n_along, .x_edges = xe, .y_edges = ye,
                    .value_min = 0.0, .value_max = hi[q] > 0 ? hi[q] : 1.0,
                    .free_aspect = 1, .height_px = 560,
                    .n_x_marks = 1, .x_marks = mark, .x_mark_labels = mark_label};
    snprintf(path, sizeof path, "%s/%s", dir, stem[q]);
    rc = cells_out(path, formats, &d, v + q * nx * n_along, err);
  }
  free(v);
freed:
  free(p);
  free(a);
  free(rank);
  free(r);
  return rc;
}

bm_error_code bm_pictures_plots_as(const char *dir, int formats, bm_error *err) {
  /* each is tried: one that cannot be written (a full disk) costs no other;
   * the first error comes back */
  bm_error_code (*const plots[])(const char *, int, bm_error *) = {plot_profiles, plot_timeseries, plot_spectra,
                                                                   plot_field_map, plot_wear};
  bm_error_code rc = BM_OK;
  for (size_t k = 0; k < sizeof plots / sizeof plots[0]; ++k) {
    bm_error e;
    const bm_error_code got = plots[k](dir, formats, &e);
    if (got && !rc) {
      rc = got;
      if (err) *err = e;
    }
  }
  return rc;
}
