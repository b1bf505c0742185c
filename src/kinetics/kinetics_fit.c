/* The fit job (bm_kinetics_fit): size data -> K_p table, fits.csv/json and
 * the seed's Figs. 5-7. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/kinetics.h"
#include "beadmill/plot.h"
#include "core/error.h"
#include "core/wholefile.h"
#include "kinetics/kinetics_jobs.h"

bm_fit_options bm_fit_options_default(void) {
  return (bm_fit_options){.data_path = NULL, .dl = NULL, .n_dl = 0, .force = 0};
}

void bm_fit_result_free(bm_fit_result *res) {
  if (!res) return;
  bm_kp_table_free(&res->table);
  bm_kin_notes_free(&res->notes);
}

/* D_l per quantile from "NAME=UM" specs; NaN where none is given. */
static bm_error_code resolve_dl(const bm_fit_options *o, const bm_size_data *d, double *dl,
                                bm_error *err) {
  for (int q = 0; q < BM_KIN_MAX_QUANTILES; ++q) dl[q] = NAN;
  for (int i = 0; i < o->n_dl; ++i) {
    const char *spec = o->dl[i];
    const char *eq = strchr(spec, '=');
    char *end;
    double v = eq ? strtod(eq + 1, &end) : NAN;
    if (!eq || !*(eq + 1) || *end || !(v > 0) || !isfinite(v))
      return bm_error_set(err, BM_ERR_ARGUMENT,
                          "fit: --dl %s: expected QUANTILE=MICROMETRES, e.g. D50=12.5", spec);
    int q = 0;
    while (q < d->n_quantiles &&
           (strncmp(spec, d->quantile_name[q], (size_t)(eq - spec)) ||
            strlen(d->quantile_name[q]) != (size_t)(eq - spec)))
      ++q;
    if (q == d->n_quantiles)
      return bm_error_set(err, BM_ERR_ARGUMENT, "fit: --dl %s: %s has no such quantile column",
                          spec, d->path);
    if (!isnan(dl[q]))
      return bm_error_set(err, BM_ERR_ARGUMENT, "fit: --dl %s: %s is given twice", spec,
                          d->quantile_name[q]);
    dl[q] = v;
  }
  return BM_OK;
}

/* Normalised size vs time of the conditions in idx[] for quantile q, points
 * and fitted curves; label_by_speed picks the legend text. */
static bm_error_code plot_group(const char *path, const bm_size_data *d, const bm_kp_table *t,
                                int q, const int *idx, int n, int label_by_speed,
                                const char *title, bm_error *err) {
  enum { CURVE = BM_KIN_CURVE_POINTS };
  bm_series *s = calloc((size_t)(2 * n), sizeof *s);
  double *buf = NULL;
  char(*names)[80] = calloc((size_t)n, sizeof *names);
  size_t need = 0;
  for (int i = 0; i < n; ++i) need += 2 * (size_t)d->conditions[idx[i]].n + 2 * CURVE;
  buf = malloc(sizeof(double) * (need ? need : 1));
  if (!s || !buf || !names) {
    free(s);
    free(buf);
    free(names);
    return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  }
  double *p = buf, t_max = 0, unit = d->time_scale_s;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d->conditions[idx[i]].n; ++k)
      t_max = fmax(t_max, d->conditions[idx[i]].points[k].t_s);
  for (int i = 0; i < n; ++i) {
    const bm_size_condition *c = &d->conditions[idx[i]];
    const bm_kp_condition *kc = &t->conditions[idx[i]];
    double d0 = kc->d0_um[q], dl = t->dl_um[q];
    double *x = p, *y = p + c->n;
    p += 2 * c->n;
    for (int k = 0; k < c->n; ++k) {
      x[k] = c->points[k].t_s / unit;
      y[k] = (c->points[k].d_um[q] - dl) / (d0 - dl);
    }
    double *cx = p, *cy = p + CURVE;
    p += 2 * CURVE;
    for (int k = 0; k < CURVE; ++k) {
      double ts = t_max * k / (CURVE - 1);
      cx[k] = ts / unit;
      cy[k] = bm_kp_normalised(kc->fit[q].k, ts);
    }
    if (label_by_speed)
      snprintf(names[i], sizeof names[i], "%g rpm, K_p %.3g", c->speed_rpm, kc->fit[q].k);
    else
      snprintf(names[i], sizeof names[i], "%g mm, K_p %.3g", c->bead_diameter_m * 1e3,
               kc->fit[q].k);
    s[2 * i] = (bm_series){.name = "", .n = c->n, .x = x, .y = y, .style = BM_PLOT_MARKERS,
                           .color = i % 8 + 1};
    s[2 * i + 1] = (bm_series){.name = names[i], .n = CURVE, .x = cx, .y = cy,
                               .color = i % 8 + 1};
  }
  char xl[64], yl[64];
  snprintf(xl, sizeof xl, "grinding time t, %s", d->time_unit);
  snprintf(yl, sizeof yl, "(%s_t - %s_l) / (%s_0 - %s_l)", d->quantile_name[q],
           d->quantile_name[q], d->quantile_name[q], d->quantile_name[q]);
  bm_plot_def def = {.title = title, .x_label = xl, .y_label = yl};
  bm_error_code rc = bm_plot_lines(path, &def, s, 2 * n, err);
  free(s);
  free(buf);
  free(names);
  return rc;
}

/* Conditions in order of bead diameter group, then speed, then index. */
typedef struct by_speed {
  int group;
  double speed;
  int c;
} by_speed;

static int by_speed_order(const void *pa, const void *pb) {
  const by_speed *a = pa, *b = pb;
  if (a->group != b->group) return a->group < b->group ? -1 : 1;
  if (a->speed != b->speed) return a->speed < b->speed ? -1 : 1;
  return (a->c > b->c) - (a->c < b->c);
}

/* K_p vs speed, one series per bead diameter (Fig. 7), the points of each
 * by speed so that the line runs left to right, one per speed (the first
 * condition of a speed). Memory linear in the conditions: one array of each
 * kind, the diameters' series sharing it (each diameter had arrays for every
 * condition before, 3 n^2 numbers: 96 MB for 2,000 conditions, 9.6 GB for
 * 20,000). */
static bm_error_code plot_kp_speed(const char *path, const bm_kp_table *t, int q, bm_error *err) {
  int n = t->n_conditions;
  const size_t nn = (size_t)(n > 0 ? n : 1);
  double *diam = malloc(sizeof(double) * nn);
  double *buf = malloc(sizeof(double) * 3 * nn);
  by_speed *order = malloc(sizeof *order * nn);
  int *group_of = malloc(sizeof(int) * nn);
  bm_series *s = calloc(nn, sizeof *s);
  char(*names)[32] = calloc(nn, sizeof *names);
  int nd = 0;
  bm_error_code rc;
  if (!diam || !buf || !order || !group_of || !s || !names) {
    rc = bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
    goto done;
  }
  for (int c = 0; c < n; ++c) {
    int k = 0;
    while (k < nd && fabs(diam[k] - t->conditions[c].bead_diameter_m) > 1e-9) ++k;
    if (k == nd) diam[nd++] = t->conditions[c].bead_diameter_m;
    group_of[c] = k;
  }
  for (int c = 0; c < n; ++c)
    order[c] = (by_speed){.group = group_of[c], .speed = t->conditions[c].speed_rpm, .c = c};
  qsort(order, (size_t)n, sizeof *order, by_speed_order);
  double *x = buf, *y = buf + n, *e = buf + 2 * (size_t)n;
  int m = 0;
  for (int k = 0, i = 0; k < nd; ++k) {
    const int first = m;
    for (; i < n && order[i].group == k; ++i) {
      if (m > first && order[i].speed <= x[m - 1]) continue;
      const bm_kp_condition *kc = &t->conditions[order[i].c];
      x[m] = kc->speed_rpm;
      y[m] = kc->fit[q].k;
      e[m] = kc->fit[q].k_stderr;
      ++m;
    }
    snprintf(names[k], sizeof names[k], "d_B = %g mm", diam[k] * 1e3);
    s[k] = (bm_series){.name = names[k], .n = m - first, .x = x + first, .y = y + first, .y_err = e + first};
  }
  char title[96], yl[64];
  snprintf(title, sizeof title, "grinding rate constant of %s vs agitator speed",
           t->quantile_name[q]);
  snprintf(yl, sizeof yl, "K_p (%s), s^-0.25", t->quantile_name[q]);
  bm_plot_def def = {.title = title, .x_label = "agitator speed N, rpm", .y_label = yl};
  rc = bm_plot_lines(path, &def, s, nd, err);
done:
  free(diam);
  free(buf);
  free(order);
  free(group_of);
  free(s);
  free(names);
  return rc;
}

/* The pictures of Figs. 5 and 6 (groups of equal bead diameter, by speed;
 * of equal speed, by diameter), then Fig. 7; res->n_pictures counts them. */
static bm_error_code fit_pictures(const char *out_dir, const bm_size_data *d,
                                  const bm_kp_table *t, bm_fit_result *res, bm_error *err) {
  int *idx = malloc(sizeof(int) * (size_t)(t->n_conditions > 0 ? t->n_conditions : 1));
  int *done = calloc((size_t)(t->n_conditions > 0 ? t->n_conditions : 1), sizeof(int));
  bm_error_code rc = BM_OK;
  char path[4300];
  if (!idx || !done) rc = bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", out_dir);
  for (int pass = 0; pass < 2 && !rc; ++pass) {
    memset(done, 0, sizeof(int) * (size_t)t->n_conditions);
    for (int c = 0; c < t->n_conditions && !rc; ++c) {
      if (done[c]) continue;
      int n = 0;
      for (int e = c; e < t->n_conditions; ++e) {
        int same = pass == 0 ? fabs(t->conditions[e].bead_diameter_m -
                                    t->conditions[c].bead_diameter_m) < 1e-9
                             : fabs(t->conditions[e].speed_rpm - t->conditions[c].speed_rpm) < 1e-9;
        if (same && !done[e]) {
          done[e] = 1;
          idx[n++] = e;
        }
      }
      if (pass == 1 && n < 2) continue; /* one diameter at this speed: in the other plots */
      for (int q = 0; q < t->n_quantiles && !rc; ++q) {
        char name[128], title[160];
        if (pass == 0) {
          snprintf(name, sizeof name, "fit_%s_d%gmm.png", t->quantile_name[q],
                   t->conditions[c].bead_diameter_m * 1e3);
          snprintf(title, sizeof title, "%s, d_B = %g mm: measured (o) and Eq. 8 fitted",
                   t->quantile_name[q], t->conditions[c].bead_diameter_m * 1e3);
        } else {
          snprintf(name, sizeof name, "fit_%s_n%grpm.png", t->quantile_name[q],
                   t->conditions[c].speed_rpm);
          snprintf(title, sizeof title, "%s, N = %g rpm: measured (o) and Eq. 8 fitted",
                   t->quantile_name[q], t->conditions[c].speed_rpm);
        }
        bm_kin_path(path, sizeof path, out_dir, name);
        rc = plot_group(path, d, t, q, idx, n, pass == 0, title, err);
        if (!rc && bm_plot_available()) ++res->n_pictures;
      }
    }
  }
  for (int q = 0; q < t->n_quantiles && !rc; ++q) {
    char name[64];
    snprintf(name, sizeof name, "kp_vs_speed_%s.png", t->quantile_name[q]);
    bm_kin_path(path, sizeof path, out_dir, name);
    rc = plot_kp_speed(path, t, q, err);
    if (!rc && bm_plot_available()) ++res->n_pictures;
  }
  free(idx);
  free(done);
  return rc;
}

/* A failure after files were written: the message says which the folder
 * holds from this fit (each whole: files are written to a temporary name
 * and renamed), so that nothing half-done passes for a result. */
static void say_left(bm_error *err, const char *out_dir, int csv, int json, int n_pictures) {
  if (!err || !csv) return;
  size_t k = strlen(err->message);
  if (k >= sizeof err->message - 1) return;
  if (!json)
    snprintf(err->message + k, sizeof err->message - k,
             " (%s holds fits.csv of this fit, whole; fits.json and the pictures were not written)", out_dir);
  else
    snprintf(err->message + k, sizeof err->message - k,
             " (%s holds fits.csv and fits.json of this fit, whole, and %d picture%s; the other "
             "pictures were not drawn)", out_dir, n_pictures, n_pictures == 1 ? "" : "s");
}

bm_error_code bm_kinetics_fit(const bm_fit_options *o, const char *out_dir, bm_fit_result *res,
                              bm_error *err) {
  memset(res, 0, sizeof *res);
  bm_size_data d;
  bm_error_code rc = bm_size_data_read(o->data_path, &d, err);
  if (rc) return rc;
  double dl[BM_KIN_MAX_QUANTILES];
  rc = resolve_dl(o, &d, dl, err);
  if (!rc) rc = bm_kp_fit_data(&d, dl, &res->table, err);
  /* The folder only now: bad data leave none behind. */
  if (!rc) rc = bm_whole_dir_prepare(out_dir, o->force, err);
  char path[4300];
  int csv = 0;
  if (!rc) {
    bm_kin_path(path, sizeof path, out_dir, "fits.csv");
    rc = bm_kp_table_write_csv(path, &res->table, err);
    csv = !rc;
  }
  if (!rc) {
    bm_kin_path(path, sizeof path, out_dir, "fits.json");
    rc = bm_kp_table_write_json(path, &res->table, err);
  }
  if (!rc) {
    res->tables_written = 1;
    rc = fit_pictures(out_dir, &d, &res->table, res, err);
  }
  if (rc) say_left(err, out_dir, csv, res->tables_written, res->n_pictures);
  bm_size_data_free(&d);
  return rc;
}
