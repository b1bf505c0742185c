/* beadmill fit / correlate / predict: grinding kinetics from the command line.
 * The arithmetic and files are the library's (beadmill/kinetics.h); this file
 * reads options, prints tables and draws the seed's Figs. 5-7, 9 and 10. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/kinetics.h"
#include "beadmill/plot.h"
#include "cli.h"
#include "core/csv.h"
#include "core/wholefile.h"

const char bm_kinetics_usage[] =
    "  beadmill fit DATA.csv [--out DIR] [--dl Q=UM]... [--force]\n"
    "      Grinding rate constants: per condition and size quantile, K_p of\n"
    "      (D_t - D_l)/(D_0 - D_l) = exp(-K_p t^0.25) by least squares, with standard\n"
    "      error and R^2. DIR (default kinetics/fit) receives fits.csv, fits.json,\n"
    "      fit_Q_d*mm.png (normalised size vs time by speed, the seed's Fig. 5),\n"
    "      fit_Q_n*rpm.png (by bead diameter, Fig. 6) and kp_vs_speed_Q.png (Fig. 7).\n"
    "      D_l is the finest size among all rows unless --dl gives it (e.g. --dl D50=12).\n"
    "  beadmill correlate FITS.json RUN_DIR... [--out DIR] [--energy total|normal]\n"
    "                     [--relation best|linear|power] [--force]\n"
    "      Pair each condition's K_p with the E_w of the run of the same agitator speed\n"
    "      and bead diameter (from RUN_DIR/config.yaml and summary.json), fit\n"
    "      K_p = a + b E_w and K_p = a E_w^b with R^2. DIR (default kinetics/model)\n"
    "      receives model.json, correlation.csv and correlation_Q.png (Fig. 9).\n"
    "  beadmill predict MODEL.json RUN_DIR --times LIST [--time-unit s|min|h]\n"
    "                   [--data DATA.csv] [--relation linear|power] [--out DIR] [--force]\n"
    "      The sizes a simulated condition reaches: D(t) = D_l + (D_0 - D_l)\n"
    "      exp(-K_p t^0.25) with K_p from the model at the run's E_w, and the band\n"
    "      one standard error of K_p gives. LIST: 0,5,10,30 or FROM:TO:N (N points);\n"
    "      unit: the size data's (default). DIR (default kinetics/predict) receives\n"
    "      prediction.csv and prediction.png (Fig. 10, with --data's measured points\n"
    "      of the same condition).\n";

/* ------------------------------------------------------------ options */

typedef struct kopts {
  const char *out;
  const char *positional[256];
  int n_positional;
  int force;
  const char *dl[BM_KIN_MAX_QUANTILES];
  int n_dl;
  const char *energy, *relation, *times, *time_unit, *data;
} kopts;

static int usage_error(const char *cmd, const char *what) {
  fprintf(stderr, "beadmill: error: %s: %s (see beadmill --help)\n", cmd, what);
  return 2;
}

/* Options with a value take it from the next argument. 0 or an exit status. */
static int parse(const char *cmd, int argc, char **argv, kopts *o) {
  memset(o, 0, sizeof *o);
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    const char **slot = NULL;
    if (!strcmp(a, "--force")) { o->force = 1; continue; }
    if (!strcmp(a, "--out")) slot = &o->out;
    else if (!strcmp(a, "--energy")) slot = &o->energy;
    else if (!strcmp(a, "--relation")) slot = &o->relation;
    else if (!strcmp(a, "--times")) slot = &o->times;
    else if (!strcmp(a, "--time-unit")) slot = &o->time_unit;
    else if (!strcmp(a, "--data")) slot = &o->data;
    else if (!strcmp(a, "--dl")) {
      if (o->n_dl == BM_KIN_MAX_QUANTILES) return usage_error(cmd, "too many --dl");
      slot = &o->dl[o->n_dl++];
    } else if (a[0] == '-' && a[1]) {
      char msg[256];
      snprintf(msg, sizeof msg, "unknown option %s", a);
      return usage_error(cmd, msg);
    } else {
      if (o->n_positional == 256) return usage_error(cmd, "too many arguments");
      o->positional[o->n_positional++] = a;
      continue;
    }
    if (i + 1 >= argc) {
      char msg[256];
      snprintf(msg, sizeof msg, "%s needs a value", a);
      return usage_error(cmd, msg);
    }
    *slot = argv[++i];
  }
  return 0;
}

static void path_in(char *buf, size_t n, const char *dir, const char *name) {
  snprintf(buf, n, "%s/%s", dir, name);
}

static int plot_or_fail(const char *path, const bm_plot_def *d, const bm_series *s, int n) {
  bm_error err;
  if (bm_plot_lines(path, d, s, n, &err)) {
    fprintf(stderr, "beadmill: error: %s\n", err.message);
    return -1;
  }
  return 0;
}

/* ------------------------------------------------------------ fit */

#define CURVE_POINTS 121

/* Normalised size vs time of the conditions in idx[] for quantile q, points
 * and fitted curves; label_by_speed picks the legend text. */
static int plot_group(const char *path, const bm_size_data *d, const bm_kp_table *t, int q,
                      const int *idx, int n, int label_by_speed, const char *title) {
  bm_series *s = calloc((size_t)(2 * n), sizeof *s);
  double *buf = NULL;
  char(*names)[80] = calloc((size_t)n, sizeof *names);
  size_t need = 0;
  for (int i = 0; i < n; ++i) need += 2 * (size_t)d->conditions[idx[i]].n + 2 * CURVE_POINTS;
  buf = malloc(sizeof(double) * (need ? need : 1));
  if (!s || !buf || !names) {
    free(s);
    free(buf);
    free(names);
    fprintf(stderr, "beadmill: error: %s: out of memory\n", path);
    return -1;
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
    double *cx = p, *cy = p + CURVE_POINTS;
    p += 2 * CURVE_POINTS;
    for (int k = 0; k < CURVE_POINTS; ++k) {
      double ts = t_max * k / (CURVE_POINTS - 1);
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
    s[2 * i + 1] = (bm_series){.name = names[i], .n = CURVE_POINTS, .x = cx, .y = cy,
                               .color = i % 8 + 1};
  }
  char xl[64], yl[64];
  snprintf(xl, sizeof xl, "grinding time t, %s", d->time_unit);
  snprintf(yl, sizeof yl, "(%s_t - %s_l) / (%s_0 - %s_l)", d->quantile_name[q],
           d->quantile_name[q], d->quantile_name[q], d->quantile_name[q]);
  bm_plot_def def = {.title = title, .x_label = xl, .y_label = yl};
  int rc = plot_or_fail(path, &def, s, 2 * n);
  free(s);
  free(buf);
  free(names);
  return rc;
}

/* K_p vs speed, one series per bead diameter (Fig. 7). */
static int plot_kp_speed(const char *path, const bm_kp_table *t, int q) {
  int n = t->n_conditions;
  double *diam = malloc(sizeof(double) * (size_t)n), *buf = malloc(sizeof(double) * 3 * (size_t)n * (size_t)n);
  bm_series *s = calloc((size_t)n, sizeof *s);
  char(*names)[32] = calloc((size_t)n, sizeof *names);
  int nd = 0, rc = -1;
  if (!diam || !buf || !s || !names) goto done;
  for (int c = 0; c < n; ++c) {
    int k = 0;
    while (k < nd && fabs(diam[k] - t->conditions[c].bead_diameter_m) > 1e-9) ++k;
    if (k == nd) diam[nd++] = t->conditions[c].bead_diameter_m;
  }
  double *p = buf;
  for (int k = 0; k < nd; ++k) {
    double *x = p, *y = p + n, *e = p + 2 * n;
    int m = 0;
    /* by speed, so the line runs left to right */
    for (;;) {
      int best = -1;
      for (int c = 0; c < n; ++c) {
        const bm_kp_condition *kc = &t->conditions[c];
        if (fabs(kc->bead_diameter_m - diam[k]) > 1e-9) continue;
        if (m && kc->speed_rpm <= x[m - 1]) continue;
        if (best < 0 || kc->speed_rpm < t->conditions[best].speed_rpm) best = c;
      }
      if (best < 0) break;
      x[m] = t->conditions[best].speed_rpm;
      y[m] = t->conditions[best].fit[q].k;
      e[m] = t->conditions[best].fit[q].k_stderr;
      ++m;
    }
    p += 3 * n; /* each diameter its own arrays */
    snprintf(names[k], sizeof names[k], "d_B = %g mm", diam[k] * 1e3);
    s[k] = (bm_series){.name = names[k], .n = m, .x = x, .y = y, .y_err = e};
  }
  char title[96], yl[64];
  snprintf(title, sizeof title, "grinding rate constant of %s vs agitator speed",
           t->quantile_name[q]);
  snprintf(yl, sizeof yl, "K_p (%s), s^-0.25", t->quantile_name[q]);
  bm_plot_def def = {.title = title, .x_label = "agitator speed N, rpm", .y_label = yl};
  rc = plot_or_fail(path, &def, s, nd);
done:
  if (rc && !(diam && buf && s && names)) fprintf(stderr, "beadmill: error: %s: out of memory\n", path);
  free(diam);
  free(buf);
  free(s);
  free(names);
  return rc;
}

static int parse_dl(const kopts *o, const bm_size_data *d, double *dl) {
  for (int q = 0; q < BM_KIN_MAX_QUANTILES; ++q) dl[q] = NAN;
  for (int i = 0; i < o->n_dl; ++i) {
    const char *eq = strchr(o->dl[i], '=');
    char *end;
    double v = eq ? strtod(eq + 1, &end) : NAN;
    if (!eq || !*(eq + 1) || *end || !(v > 0) || !isfinite(v)) {
      fprintf(stderr, "beadmill: error: fit: --dl %s: expected QUANTILE=MICROMETRES, e.g. D50=12.5\n",
              o->dl[i]);
      return -1;
    }
    int q = 0;
    while (q < d->n_quantiles &&
           (strncmp(o->dl[i], d->quantile_name[q], (size_t)(eq - o->dl[i])) ||
            strlen(d->quantile_name[q]) != (size_t)(eq - o->dl[i])))
      ++q;
    if (q == d->n_quantiles) {
      fprintf(stderr, "beadmill: error: fit: --dl %s: %s has no such quantile column\n", o->dl[i],
              d->path);
      return -1;
    }
    if (!isnan(dl[q])) {
      fprintf(stderr, "beadmill: error: fit: --dl %s: %s is given twice\n", o->dl[i],
              d->quantile_name[q]);
      return -1;
    }
    dl[q] = v;
  }
  return 0;
}

int bm_cmd_fit(int argc, char **argv) {
  kopts o;
  int rc = parse("fit", argc, argv, &o);
  if (rc) return rc;
  if (o.n_positional != 1) return usage_error("fit", "usage: beadmill fit DATA.csv [--out DIR]");
  const char *out = o.out ? o.out : "kinetics/fit";
  bm_error err;
  bm_size_data d;
  if (bm_size_data_read(o.positional[0], &d, &err)) return bm_cli_fail(&err);
  double dl[BM_KIN_MAX_QUANTILES];
  if (parse_dl(&o, &d, dl)) {
    bm_size_data_free(&d);
    return 2;
  }
  bm_kp_table t;
  if (bm_kp_fit_data(&d, dl, &t, &err)) {
    bm_size_data_free(&d);
    return bm_cli_fail(&err);
  }
  if (!bm_cli_out_dir(out, o.force)) {
    bm_kp_table_free(&t);
    bm_size_data_free(&d);
    return 2;
  }
  char path[4300];
  path_in(path, sizeof path, out, "fits.csv");
  rc = bm_kp_table_write_csv(path, &t, &err);
  path_in(path, sizeof path, out, "fits.json");
  if (!rc) rc = bm_kp_table_write_json(path, &t, &err);
  if (rc) {
    bm_kp_table_free(&t);
    bm_size_data_free(&d);
    return bm_cli_fail(&err);
  }
  /* Table on stdout. */
  printf("K_p of (D_t - D_l)/(D_0 - D_l) = exp(-K_p t^0.25), t in s, K_p in s^-0.25 (%s)\n",
         d.path);
  printf("%-20s %8s %6s", "condition", "rpm", "d mm");
  for (int q = 0; q < t.n_quantiles; ++q) printf("  %-22s", t.quantile_name[q]);
  printf("\n");
  for (int c = 0; c < t.n_conditions; ++c) {
    const bm_kp_condition *kc = &t.conditions[c];
    printf("%-20s %8g %6g", kc->name, kc->speed_rpm, kc->bead_diameter_m * 1e3);
    for (int q = 0; q < t.n_quantiles; ++q) {
      char cell[64];
      snprintf(cell, sizeof cell, "%.4f +- %.4f R2 %.3f", kc->fit[q].k, kc->fit[q].k_stderr,
               kc->fit[q].r2);
      printf("  %-22s", cell);
    }
    printf("\n");
  }
  printf("D_l:");
  for (int q = 0; q < t.n_quantiles; ++q)
    printf(" %s %g um (%s)", t.quantile_name[q], t.dl_um[q], t.dl_given[q] ? "given" : "finest in the data");
  printf("\n");
  /* Pictures: groups of equal bead diameter (by speed) and of equal speed (by diameter). */
  int *idx = malloc(sizeof(int) * (size_t)t.n_conditions), *done = calloc((size_t)t.n_conditions, sizeof(int));
  int plots = 0, failed = !idx || !done;
  for (int pass = 0; pass < 2 && !failed; ++pass) {
    memset(done, 0, sizeof(int) * (size_t)t.n_conditions);
    for (int c = 0; c < t.n_conditions && !failed; ++c) {
      if (done[c]) continue;
      int n = 0;
      for (int e = c; e < t.n_conditions; ++e) {
        int same = pass == 0 ? fabs(t.conditions[e].bead_diameter_m - t.conditions[c].bead_diameter_m) < 1e-9
                             : fabs(t.conditions[e].speed_rpm - t.conditions[c].speed_rpm) < 1e-9;
        if (same && !done[e]) {
          done[e] = 1;
          idx[n++] = e;
        }
      }
      if (pass == 1 && n < 2) continue; /* one diameter at this speed: in the other plots */
      for (int q = 0; q < t.n_quantiles && !failed; ++q) {
        char name[128], title[160];
        if (pass == 0) {
          snprintf(name, sizeof name, "fit_%s_d%gmm.png", t.quantile_name[q],
                   t.conditions[c].bead_diameter_m * 1e3);
          snprintf(title, sizeof title, "%s, d_B = %g mm: measured (o) and Eq. 8 fitted",
                   t.quantile_name[q], t.conditions[c].bead_diameter_m * 1e3);
        } else {
          snprintf(name, sizeof name, "fit_%s_n%grpm.png", t.quantile_name[q], t.conditions[c].speed_rpm);
          snprintf(title, sizeof title, "%s, N = %g rpm: measured (o) and Eq. 8 fitted",
                   t.quantile_name[q], t.conditions[c].speed_rpm);
        }
        path_in(path, sizeof path, out, name);
        failed = plot_group(path, &d, &t, q, idx, n, pass == 0, title) != 0;
        ++plots;
      }
    }
  }
  for (int q = 0; q < t.n_quantiles && !failed; ++q) {
    char name[64];
    snprintf(name, sizeof name, "kp_vs_speed_%s.png", t.quantile_name[q]);
    path_in(path, sizeof path, out, name);
    failed = plot_kp_speed(path, &t, q) != 0;
    ++plots;
  }
  free(idx);
  free(done);
  fflush(stdout);
  if (!failed)
    fprintf(stderr, "beadmill: wrote %s/fits.csv, fits.json and %d pictures\n", out, plots);
  bm_kp_table_free(&t);
  bm_size_data_free(&d);
  return failed ? 2 : 0;
}

/* ------------------------------------------------------------ correlate */

static int write_correlation_csv(const char *path, const bm_kp_model *m, bm_error *err) {
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (!f) return BM_ERR_IO;
  fprintf(f, "# K_p (s^-0.25) of each condition against the %s of its run; the fitted relations' "
          "K_p at that E_w\n", m->energy == BM_ENERGY_NORMAL ? "E_w_normal" : "E_w");
  fputs("condition,run,speed_rpm,bead_diameter_mm,E_w_J_per_kg_s,E_w_stderr", f);
  for (int q = 0; q < m->n_quantiles; ++q) {
    const char *n = m->quantile_name[q];
    fprintf(f, ",K_p_%s,K_p_%s_stderr,K_p_%s_linear,K_p_%s_power", n, n, n, n);
  }
  fputc('\n', f);
  for (int i = 0; i < m->n_points; ++i) {
    const bm_kp_point *p = &m->points[i];
    bm_csv_text(f, p->condition);
    fputc(',', f);
    bm_csv_text(f, p->run);
    fprintf(f, ",%.10g,%.10g,%.10g,%.10g", p->speed_rpm, p->bead_diameter_m * 1e3, p->e_w,
            p->e_w_stderr);
    for (int q = 0; q < m->n_quantiles; ++q)
      fprintf(f, ",%.10g,%.10g,%.10g,%.10g", p->k[q], p->k_stderr[q],
              bm_relation_eval(&m->linear[q], p->e_w), bm_relation_eval(&m->power[q], p->e_w));
    fputc('\n', f);
  }
  return bm_whole_close(&w, ferror(f), err) ? BM_ERR_IO : BM_OK;
}

/* K_p vs E_w with both relations (Fig. 9). */
static int plot_correlation(const char *path, const bm_kp_model *m, int q) {
  int n = m->n_points;
  double *buf = malloc(sizeof(double) * (3 * (size_t)n + 4 * CURVE_POINTS));
  if (!buf) {
    fprintf(stderr, "beadmill: error: %s: out of memory\n", path);
    return -1;
  }
  double *x = buf, *y = x + n, *e = y + n, *cx = e + n, *cl = cx + CURVE_POINTS,
         *cp = cl + CURVE_POINTS;
  double lo = INFINITY, hi = 0;
  for (int i = 0; i < n; ++i) {
    x[i] = m->points[i].e_w;
    y[i] = m->points[i].k[q];
    e[i] = m->points[i].k_stderr[q];
    lo = fmin(lo, x[i]);
    hi = fmax(hi, x[i]);
  }
  for (int k = 0; k < CURVE_POINTS; ++k) {
    cx[k] = 0.9 * lo + (1.1 * hi - 0.9 * lo) * k / (CURVE_POINTS - 1);
    cl[k] = bm_relation_eval(&m->linear[q], cx[k]);
    cp[k] = bm_relation_eval(&m->power[q], cx[k]);
  }
  char nl[96], np[96], title[128], yl[64];
  snprintf(nl, sizeof nl, "linear, R2 %.3f%s", m->linear[q].r2,
           m->chosen[q] == BM_RELATION_LINEAR ? " (chosen)" : "");
  snprintf(np, sizeof np, "power, exponent %.3g, R2 %.3f%s", m->power[q].b, m->power[q].r2,
           m->chosen[q] == BM_RELATION_POWER ? " (chosen)" : "");
  snprintf(title, sizeof title, "grinding rate constant of %s vs specific impact energy",
           m->quantile_name[q]);
  snprintf(yl, sizeof yl, "K_p (%s), s^-0.25", m->quantile_name[q]);
  bm_series s[3] = {
      {.name = "conditions", .n = n, .x = x, .y = y, .y_err = e, .style = BM_PLOT_MARKERS, .color = 1},
      {.name = nl, .n = CURVE_POINTS, .x = cx, .y = cl, .color = 2},
      {.name = np, .n = CURVE_POINTS, .x = cx, .y = cp, .style = BM_PLOT_DASHED, .color = 3}};
  bm_plot_def def = {.title = title,
                     .x_label = m->energy == BM_ENERGY_NORMAL ? "E_w (normal), J/(kg s)"
                                                              : "E_w, J/(kg s)",
                     .y_label = yl};
  int rc = plot_or_fail(path, &def, s, 3);
  free(buf);
  return rc;
}

static int parse_relation(const char *cmd, const char *s, int allow_best, int *choose) {
  if (!s || (allow_best && !strcmp(s, "best"))) *choose = -1;
  else if (!strcmp(s, "linear")) *choose = BM_RELATION_LINEAR;
  else if (!strcmp(s, "power")) *choose = BM_RELATION_POWER;
  else return usage_error(cmd, allow_best ? "--relation: best, linear or power"
                                          : "--relation: linear or power");
  return 0;
}

static int parse_energy(const char *cmd, const char *s, bm_energy_kind *e) {
  if (!s || !strcmp(s, "total")) *e = BM_ENERGY_TOTAL;
  else if (!strcmp(s, "normal")) *e = BM_ENERGY_NORMAL;
  else return usage_error(cmd, "--energy: total (every impact) or normal (the normal part)");
  return 0;
}

/* Warnings a user must see about a run's E_w. */
static void check_run(const bm_kp_run *r) {
  if (strcmp(r->status, "finished"))
    fprintf(stderr, "beadmill: warning: %s: status '%s': E_w over a run that did not finish\n",
            r->dir, r->status);
  double h1 = r->e_w_first_half, h2 = r->e_w_second_half;
  if (isfinite(h1) && isfinite(h2) && r->e_w_stderr > 0 && fabs(h1 - h2) > 4 * r->e_w_stderr)
    fprintf(stderr, "beadmill: warning: %s: E_w is not steady (halves %.4g and %.4g, standard "
            "error %.2g); a longer run or a later statistics.warmup_s gives a firmer value\n",
            r->dir, h1, h2, r->e_w_stderr);
}

int bm_cmd_correlate(int argc, char **argv) {
  kopts o;
  int rc = parse("correlate", argc, argv, &o);
  if (rc) return rc;
  if (o.n_positional < 2)
    return usage_error("correlate", "usage: beadmill correlate FITS.json RUN_DIR...");
  int choose;
  bm_energy_kind energy;
  if ((rc = parse_relation("correlate", o.relation, 1, &choose))) return rc;
  if ((rc = parse_energy("correlate", o.energy, &energy))) return rc;
  const char *out = o.out ? o.out : "kinetics/model";
  bm_error err;
  bm_kp_table t;
  if (bm_kp_table_read(o.positional[0], &t, &err)) return bm_cli_fail(&err);
  int nr = o.n_positional - 1;
  bm_kp_run *runs = calloc((size_t)nr, sizeof *runs);
  int *unmatched = calloc((size_t)t.n_conditions, sizeof(int));
  if (!runs || !unmatched) {
    free(runs);
    free(unmatched);
    bm_kp_table_free(&t);
    fprintf(stderr, "beadmill: error: out of memory\n");
    return 2;
  }
  for (int r = 0; r < nr && !rc; ++r) {
    if (bm_kp_run_read(o.positional[r + 1], energy, &runs[r], &err)) rc = bm_cli_fail(&err);
    else check_run(&runs[r]);
  }
  bm_kp_model m;
  memset(&m, 0, sizeof m);
  if (!rc && bm_kp_model_fit(&t, nr, runs, choose, &m, unmatched, &err)) rc = bm_cli_fail(&err);
  if (!rc) snprintf(m.fits_path, sizeof m.fits_path, "%s", o.positional[0]);
  for (int r = 0; r < nr && !rc; ++r) {
    int any = 0;
    for (int c = 0; c < t.n_conditions; ++c) any |= bm_kp_matches(&t.conditions[c], &runs[r]);
    if (!any)
      fprintf(stderr, "beadmill: warning: %s (%g rpm, %g mm) matches no condition of %s\n",
              runs[r].dir, runs[r].speed_rpm, runs[r].bead_diameter_m * 1e3, o.positional[0]);
  }
  int n_un = 0;
  for (int c = 0; c < t.n_conditions && !rc; ++c) n_un += unmatched[c];
  if (n_un) {
    fprintf(stderr, "beadmill: note: %d condition%s without a run, left out:", n_un,
            n_un == 1 ? "" : "s");
    for (int c = 0; c < t.n_conditions; ++c)
      if (unmatched[c]) fprintf(stderr, " %s", t.conditions[c].name);
    fputc('\n', stderr);
  }
  if (!rc && !bm_cli_out_dir(out, o.force)) rc = 2;
  char path[4300];
  if (!rc) {
    path_in(path, sizeof path, out, "model.json");
    if (bm_kp_model_write_json(path, &m, &err)) rc = bm_cli_fail(&err);
  }
  if (!rc) {
    path_in(path, sizeof path, out, "correlation.csv");
    if (write_correlation_csv(path, &m, &err)) rc = bm_cli_fail(&err);
  }
  if (!rc) {
    printf("K_p (s^-0.25) against %s (J/(kg s)) over %d conditions\n",
           energy == BM_ENERGY_NORMAL ? "E_w_normal" : "E_w", m.n_points);
    printf("%-20s %-40s %12s", "condition", "run", "E_w");
    for (int q = 0; q < m.n_quantiles; ++q) printf(" %10s", m.quantile_name[q]);
    printf("\n");
    for (int i = 0; i < m.n_points; ++i) {
      printf("%-20s %-40s %12.5g", m.points[i].condition, m.points[i].run, m.points[i].e_w);
      for (int q = 0; q < m.n_quantiles; ++q) printf(" %10.4f", m.points[i].k[q]);
      printf("\n");
    }
    for (int q = 0; q < m.n_quantiles && !rc; ++q) {
      const bm_relation *l = &m.linear[q], *p = &m.power[q];
      printf("%s: linear K_p = %.5g + %.5g E_w (R2 %.4f); power K_p = %.5g E_w^%.4f (R2 %.4f, "
             "log-log %.4f); chosen: %s\n",
             m.quantile_name[q], l->a, l->b, l->r2, p->a, p->b, p->r2, p->r2_fit,
             bm_relation_name(m.chosen[q]));
      char name[64];
      snprintf(name, sizeof name, "correlation_%s.png", m.quantile_name[q]);
      path_in(path, sizeof path, out, name);
      if (plot_correlation(path, &m, q)) rc = 2;
    }
  }
  fflush(stdout);
  if (!rc) fprintf(stderr, "beadmill: wrote %s/model.json, correlation.csv and correlation_*.png\n", out);
  bm_kp_model_free(&m);
  free(runs);
  free(unmatched);
  bm_kp_table_free(&t);
  return rc;
}

/* ------------------------------------------------------------ predict */

/* "0,5,10" or "FROM:TO:N"; times in the unit given; n or -1 after a message. */
static int parse_times(const char *s, double **out) {
  int n = 0;
  double *t = NULL;
  char *end;
  if (strchr(s, ':')) {
    double a = strtod(s, &end), b;
    long k;
    if (*end != ':') goto bad;
    b = strtod(end + 1, &end);
    if (*end != ':') goto bad;
    k = strtol(end + 1, &end, 10);
    if (*end || k < 2 || k > 100000 || !(a >= 0) || !(b > a) || !isfinite(b)) goto bad;
    n = (int)k;
    t = malloc(sizeof(double) * (size_t)n);
    if (!t) goto bad;
    for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / (n - 1);
  } else {
    for (const char *p = s; *p; ++p) n += *p == ',';
    ++n;
    t = malloc(sizeof(double) * (size_t)n);
    if (!t) goto bad;
    const char *p = s;
    for (int i = 0; i < n; ++i) {
      t[i] = strtod(p, &end);
      if (end == p || (*end && *end != ',') || !(t[i] >= 0) || !isfinite(t[i])) goto bad;
      if (i > 0 && !(t[i] > t[i - 1])) goto bad;
      p = end + (*end == ',');
    }
  }
  *out = t;
  return n;
bad:
  free(t);
  fprintf(stderr, "beadmill: error: predict: --times %s: expected rising finite times >= 0 as "
          "0,5,10,30 or FROM:TO:N (N >= 2 points)\n", s);
  return -1;
}

int bm_cmd_predict(int argc, char **argv) {
  kopts o;
  int rc = parse("predict", argc, argv, &o);
  if (rc) return rc;
  if (o.n_positional != 2)
    return usage_error("predict", "usage: beadmill predict MODEL.json RUN_DIR --times LIST");
  if (!o.times) return usage_error("predict", "--times LIST is needed, e.g. --times 0:60:61");
  int force_rel = -1;
  if (o.relation && (rc = parse_relation("predict", o.relation, 0, &force_rel))) return rc;
  const char *out = o.out ? o.out : "kinetics/predict";
  bm_error err;
  bm_kp_model m;
  if (bm_kp_model_read(o.positional[0], &m, &err)) return bm_cli_fail(&err);
  char unit[8];
  snprintf(unit, sizeof unit, "%s", o.time_unit ? o.time_unit : m.time_unit);
  double scale = bm_time_unit_s(unit);
  if (scale == 0) {
    bm_kp_model_free(&m);
    return usage_error("predict", "--time-unit: s, min or h");
  }
  double *times = NULL;
  int nt = parse_times(o.times, &times);
  bm_kp_run r;
  memset(&r, 0, sizeof r);
  bm_size_data d;
  memset(&d, 0, sizeof d);
  int have_data = 0, dc = -1;
  if (nt < 0) rc = 2;
  if (!rc && bm_kp_run_read(o.positional[1], m.energy, &r, &err)) rc = bm_cli_fail(&err);
  if (!rc) check_run(&r);
  if (!rc && o.data) {
    if (bm_size_data_read(o.data, &d, &err)) rc = bm_cli_fail(&err);
    else have_data = 1;
    for (int c = 0; !rc && c < d.n_conditions; ++c) {
      bm_kp_condition kc = {.speed_rpm = d.conditions[c].speed_rpm,
                            .bead_diameter_m = d.conditions[c].bead_diameter_m};
      if (bm_kp_matches(&kc, &r)) dc = c;
    }
    if (!rc && dc < 0)
      fprintf(stderr, "beadmill: warning: %s has no condition at %g rpm and %g mm; no measured "
              "points to compare\n", o.data, r.speed_rpm, r.bead_diameter_m * 1e3);
  }
  double lo_e = INFINITY, hi_e = 0;
  for (int i = 0; i < m.n_points; ++i) {
    lo_e = fmin(lo_e, m.points[i].e_w);
    hi_e = fmax(hi_e, m.points[i].e_w);
  }
  if (!rc && (r.e_w < lo_e || r.e_w > hi_e))
    fprintf(stderr, "beadmill: warning: E_w %.4g of %s is outside the correlated range %.4g to "
            "%.4g: the prediction extrapolates\n", r.e_w, r.dir, lo_e, hi_e);
  int Q = m.n_quantiles;
  double k[BM_KIN_MAX_QUANTILES], k_lo[BM_KIN_MAX_QUANTILES], k_hi[BM_KIN_MAX_QUANTILES];
  bm_relation_kind kind[BM_KIN_MAX_QUANTILES];
  for (int q = 0; q < Q && !rc; ++q) {
    kind[q] = force_rel >= 0 ? (bm_relation_kind)force_rel : m.chosen[q];
    const bm_relation *rel = kind[q] == BM_RELATION_POWER ? &m.power[q] : &m.linear[q];
    k[q] = bm_relation_eval(rel, r.e_w);
    bm_relation_band(rel, r.e_w, r.e_w_stderr, &k_lo[q], &k_hi[q]);
    if (!(k[q] > 0 && isfinite(k[q]) && isfinite(k_lo[q]) && isfinite(k_hi[q]))) {
      fprintf(stderr, "beadmill: error: %s: %s, %s relation: K_p = %g at E_w %g; Eq. 8 needs a "
              "finite K_p > 0 (try the other relation with --relation)\n", o.positional[0],
              m.quantile_name[q], bm_relation_name(kind[q]), k[q], r.e_w);
      rc = 2;
    }
    if (k_lo[q] < 0) k_lo[q] = 0; /* the band's end: a grinding rate is not negative */
  }
  double *buf = NULL;
  if (!rc && !(buf = malloc(sizeof(double) * (size_t)nt * (size_t)(3 * Q + 1)))) {
    fprintf(stderr, "beadmill: error: out of memory\n");
    rc = 2;
  }
  if (!rc && !bm_cli_out_dir(out, o.force)) rc = 2;
  char path[4300];
  if (!rc) {
    double *tt = buf;
    for (int i = 0; i < nt; ++i) tt[i] = times[i];
    for (int q = 0; q < Q; ++q) {
      double *D = buf + nt * (1 + 3 * q), *Dlo = D + nt, *Dhi = Dlo + nt;
      for (int i = 0; i < nt; ++i) {
        double ts = times[i] * scale;
        D[i] = bm_kp_size(m.d0_um[q], m.dl_um[q], k[q], ts);
        Dlo[i] = bm_kp_size(m.d0_um[q], m.dl_um[q], k_hi[q], ts);
        Dhi[i] = bm_kp_size(m.d0_um[q], m.dl_um[q], k_lo[q], ts);
      }
    }
    path_in(path, sizeof path, out, "prediction.csv");
    bm_whole_file w;
    FILE *f = bm_whole_open(&w, path, "w", &err);
    if (!f) rc = bm_cli_fail(&err);
    if (f) {
      fprintf(f, "# predicted sizes for %s: %g rpm, %g mm beads, E_w %.6g +- %.3g J/(kg s)\n",
              r.dir, r.speed_rpm, r.bead_diameter_m * 1e3, r.e_w, r.e_w_stderr);
      fprintf(f, "# model %s; D = D_l + (D_0 - D_l) exp(-K_p t^0.25), t in s; lo/hi: K_p +- one "
              "standard error\n", o.positional[0]);
      for (int q = 0; q < Q; ++q)
        fprintf(f, "# %s: %s relation, K_p %.6g (%.6g to %.6g) s^-0.25, D_0 %.6g um, D_l %.6g um\n",
                m.quantile_name[q], bm_relation_name(kind[q]), k[q], k_lo[q], k_hi[q],
                m.d0_um[q], m.dl_um[q]);
      fprintf(f, "time_%s", unit);
      for (int q = 0; q < Q; ++q)
        fprintf(f, ",%s_um,%s_lo_um,%s_hi_um", m.quantile_name[q], m.quantile_name[q],
                m.quantile_name[q]);
      fputc('\n', f);
      for (int i = 0; i < nt; ++i) {
        fprintf(f, "%.10g", times[i]);
        for (int q = 0; q < Q; ++q) {
          double *D = buf + nt * (1 + 3 * q);
          fprintf(f, ",%.10g,%.10g,%.10g", D[i], D[i + nt], D[i + 2 * nt]);
        }
        fputc('\n', f);
      }
      if (bm_whole_close(&w, ferror(f), &err)) rc = bm_cli_fail(&err);
    }
  }
  if (!rc) {
    printf("%s: %g rpm, %g mm, E_w %.5g +- %.2g J/(kg s)\n", r.dir, r.speed_rpm,
           r.bead_diameter_m * 1e3, r.e_w, r.e_w_stderr);
    for (int q = 0; q < Q; ++q) {
      double *D = buf + nt * (1 + 3 * q);
      printf("%s: K_p %.4f (%.4f to %.4f) s^-0.25 (%s); %s at %g %s: %.4g um (%.4g to %.4g)\n",
             m.quantile_name[q], k[q], k_lo[q], k_hi[q], bm_relation_name(kind[q]),
             m.quantile_name[q], times[nt - 1], unit, D[nt - 1], D[2 * nt - 1], D[3 * nt - 1]);
    }
  }
  if (!rc) {
    /* The picture: each quantile's line, its band dashed, measured points. */
    bm_series s[4 * BM_KIN_MAX_QUANTILES];
    char names[BM_KIN_MAX_QUANTILES][32];
    double *mx = NULL;
    int ns = 0, nm = dc >= 0 ? d.conditions[dc].n : 0;
    if (nm) mx = malloc(sizeof(double) * (size_t)nm * (size_t)(1 + Q));
    for (int q = 0; q < Q; ++q) {
      double *D = buf + nt * (1 + 3 * q);
      snprintf(names[q], sizeof names[q], "%s", m.quantile_name[q]);
      s[ns++] = (bm_series){.name = names[q], .n = nt, .x = buf, .y = D, .color = q + 1};
      s[ns++] = (bm_series){.name = "", .n = nt, .x = buf, .y = D + nt, .style = BM_PLOT_DASHED, .color = q + 1};
      s[ns++] = (bm_series){.name = "", .n = nt, .x = buf, .y = D + 2 * nt, .style = BM_PLOT_DASHED, .color = q + 1};
    }
    if (mx) {
      const bm_size_condition *c = &d.conditions[dc];
      for (int i = 0; i < nm; ++i) mx[i] = c->points[i].t_s / scale;
      for (int q = 0; q < Q; ++q) {
        int dq = -1;
        for (int e = 0; e < d.n_quantiles; ++e)
          if (d.quantile_pct[e] == m.quantile_pct[q]) dq = e;
        if (dq < 0) continue;
        double *my = mx + nm * (1 + q), ss = 0;
        for (int i = 0; i < nm; ++i) {
          my[i] = c->points[i].d_um[dq];
          double pr = bm_kp_size(m.d0_um[q], m.dl_um[q], k[q], c->points[i].t_s);
          ss += (pr - my[i]) * (pr - my[i]);
        }
        printf("%s: measured '%s' (%s) vs predicted: RMS difference %.3g um over %d points\n",
               m.quantile_name[q], c->name, o.data, sqrt(ss / nm), nm);
        s[ns++] = (bm_series){.name = "", .n = nm, .x = mx, .y = my, .style = BM_PLOT_MARKERS, .color = q + 1};
      }
    }
    char title[160], xl[64];
    snprintf(title, sizeof title, "predicted sizes, %g rpm, %g mm beads (dashed: K_p +- 1 s.e.%s)",
             r.speed_rpm, r.bead_diameter_m * 1e3, mx ? "; o measured" : "");
    snprintf(xl, sizeof xl, "grinding time t, %s", unit);
    bm_plot_def def = {.title = title, .x_label = xl, .y_label = "particle size, um"};
    path_in(path, sizeof path, out, "prediction.png");
    if (plot_or_fail(path, &def, s, ns)) rc = 2;
    free(mx);
  }
  fflush(stdout);
  if (!rc) fprintf(stderr, "beadmill: wrote %s/prediction.csv and prediction.png\n", out);
  free(buf);
  free(times);
  if (have_data) bm_size_data_free(&d);
  bm_kp_model_free(&m);
  return rc;
}
