/* beadmill fit / correlate / predict: grinding kinetics from the command line.
 * The work is the library's (bm_kinetics_fit, _correlate, _predict in
 * beadmill/kinetics.h); this file reads options and prints what came back. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/kinetics.h"
#include "beadmill/plot.h"
#include "beadmill/study.h"
#include "cli.h"

const char bm_kinetics_usage[] =
    "  beadmill fit DATA.csv [--out DIR] [--dl Q=UM]... [--force]\n"
    "      Grinding rate constants: per condition and size quantile, K_p of\n"
    "      (D_t - D_l)/(D_0 - D_l) = exp(-K_p t^0.25) by least squares, with standard\n"
    "      error and R^2. DIR (default kinetics/fit) receives fits.csv, fits.json,\n"
    "      fit_Q_d*mm.png (normalised size vs time by speed, the seed's Fig. 5),\n"
    "      fit_Q_n*rpm.png (by bead diameter, Fig. 6) and kp_vs_speed_Q.png (Fig. 7).\n"
    "      D_l is the finest size among all rows unless --dl gives it (e.g. --dl D50=12).\n"
    "  beadmill correlate FITS.json RUN_DIR|STUDY_DIR... [--out DIR] [--energy total|normal]\n"
    "                     [--relation best|linear|power] [--force]\n"
    "      Pair each condition's K_p with the E_w of the run of the same agitator speed\n"
    "      and bead diameter (from RUN_DIR/config.yaml and summary.json; a study\n"
    "      folder stands for its finished conditions), fit\n"
    "      K_p = a + b E_w and K_p = a E_w^b with R^2. DIR (default kinetics/model)\n"
    "      receives model.json, correlation.csv and correlation_Q.png (Fig. 9).\n"
    "  beadmill predict MODEL.json RUN_DIR --times LIST [--time-unit s|min|h]\n"
    "                   [--data DATA.csv] [--relation linear|power] [--out DIR] [--force]\n"
    "      The sizes a simulated condition reaches: D(t) = D_l + (D_0 - D_l)\n"
    "      exp(-K_p t^0.25) with K_p from the model at the run's E_w, and the band\n"
    "      one standard error of K_p gives. LIST: 0,5,10,30 or FROM:TO:N (N points);\n"
    "      unit: the size data's (default). DIR (default kinetics/predict) receives\n"
    "      prediction.csv, prediction.json (the run, model and K_p it rests on) and\n"
    "      prediction.png (Fig. 10, with --data's measured points of the same condition).\n";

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

/* The notes a job handed back, then its error (the order they arose in). */
static void print_notes(const bm_kin_notes *n) {
  for (int i = 0; i < n->n; ++i)
    fprintf(stderr, "beadmill: %s: %s\n", n->list[i].kind == BM_KIN_NOTE ? "note" : "warning",
            n->list[i].text);
}

/* ------------------------------------------------------------ fit */

int bm_cmd_fit(int argc, char **argv) {
  kopts o;
  int rc = parse("fit", argc, argv, &o);
  if (rc) return rc;
  if (o.n_positional != 1) return usage_error("fit", "usage: beadmill fit DATA.csv [--out DIR]");
  const char *out = o.out ? o.out : "kinetics/fit";
  bm_fit_options fo = bm_fit_options_default();
  fo.data_path = o.positional[0];
  fo.dl = o.dl;
  fo.n_dl = o.n_dl;
  fo.force = o.force;
  bm_error err;
  bm_fit_result res;
  bm_error_code code = bm_kinetics_fit(&fo, out, &res, &err);
  print_notes(&res.notes);
  if (res.tables_written) {
    const bm_kp_table *t = &res.table;
    printf("K_p of (D_t - D_l)/(D_0 - D_l) = exp(-K_p t^0.25), t in s, K_p in s^-0.25 (%s)\n",
           t->data_path);
    printf("%-20s %8s %6s", "condition", "rpm", "d mm");
    for (int q = 0; q < t->n_quantiles; ++q) printf("  %-22s", t->quantile_name[q]);
    printf("\n");
    for (int c = 0; c < t->n_conditions; ++c) {
      const bm_kp_condition *kc = &t->conditions[c];
      printf("%-20s %8g %6g", kc->name, kc->speed_rpm, kc->bead_diameter_m * 1e3);
      for (int q = 0; q < t->n_quantiles; ++q) {
        char cell[64];
        snprintf(cell, sizeof cell, "%.4f +- %.4f R2 %.3f", kc->fit[q].k, kc->fit[q].k_stderr,
                 kc->fit[q].r2);
        printf("  %-22s", cell);
      }
      printf("\n");
    }
    printf("D_l:");
    for (int q = 0; q < t->n_quantiles; ++q)
      printf(" %s %g um (%s)", t->quantile_name[q], t->dl_um[q],
             t->dl_given[q] ? "given" : "finest in the data");
    printf("\n");
  }
  rc = code ? bm_cli_fail(&err) : 0;
  fflush(stdout);
  if (!rc) fprintf(stderr, "beadmill: wrote %s/fits.csv, fits.json and %d pictures\n", out,
                   res.n_pictures);
  bm_fit_result_free(&res);
  return rc;
}

/* ------------------------------------------------------------ correlate */

int bm_cmd_correlate(int argc, char **argv) {
  kopts o;
  int rc = parse("correlate", argc, argv, &o);
  if (rc) return rc;
  if (o.n_positional < 2)
    return usage_error("correlate", "usage: beadmill correlate FITS.json RUN_DIR...");
  bm_correlate_options co = bm_correlate_options_default();
  if ((rc = parse_relation("correlate", o.relation, 1, &co.relation))) return rc;
  if ((rc = parse_energy("correlate", o.energy, &co.energy))) return rc;
  const char *out = o.out ? o.out : "kinetics/model";
  co.fits_path = o.positional[0];
  /* a study folder stands for its finished conditions' run folders */
  const char *dirs[4096];
  char **blocks[64];
  int n_dirs = 0, n_blocks = 0;
  for (int i = 1; i < o.n_positional; ++i) {
    char **found;
    int n_found;
    bm_error serr;
    if (bm_study_folder_runs(o.positional[i], &found, &n_found, &serr)) return bm_cli_fail(&serr);
    if (!found) {
      if (n_dirs < 4096) dirs[n_dirs++] = o.positional[i];
      continue;
    }
    if (n_blocks < 64) blocks[n_blocks++] = found;
    for (int k = 0; k < n_found && n_dirs < 4096; ++k) dirs[n_dirs++] = found[k];
    fprintf(stderr, "beadmill: %s: a study, %d finished conditions\n", o.positional[i], n_found);
  }
  co.run_dirs = dirs;
  co.n_runs = n_dirs;
  co.force = o.force;
  bm_error err;
  bm_correlate_result res;
  bm_error_code code = bm_kinetics_correlate(&co, out, &res, &err);
  print_notes(&res.notes);
  if (res.files_written) {
    const bm_kp_model *m = &res.model;
    printf("K_p (s^-0.25) against %s (J/(kg s)) over %d conditions\n",
           m->energy == BM_ENERGY_NORMAL ? "E_w_normal" : "E_w", m->n_points);
    printf("%-20s %-40s %12s", "condition", "run", "E_w");
    for (int q = 0; q < m->n_quantiles; ++q) printf(" %10s", m->quantile_name[q]);
    printf("\n");
    for (int i = 0; i < m->n_points; ++i) {
      printf("%-20s %-40s %12.5g", m->points[i].condition, m->points[i].run, m->points[i].e_w);
      for (int q = 0; q < m->n_quantiles; ++q) printf(" %10.4f", m->points[i].k[q]);
      printf("\n");
    }
    /* each quantile's line before its picture: up to the one that failed */
    int shown = code ? res.n_pictures + 1 : m->n_quantiles;
    for (int q = 0; q < m->n_quantiles && q < shown; ++q) {
      const bm_relation *l = &m->linear[q], *p = &m->power[q];
      printf("%s: linear K_p = %.5g + %.5g E_w (R2 %.4f); power K_p = %.5g E_w^%.4f (R2 %.4f, "
             "log-log %.4f); chosen: %s\n",
             m->quantile_name[q], l->a, l->b, l->r2, p->a, p->b, p->r2, p->r2_fit,
             bm_relation_name(m->chosen[q]));
    }
  }
  rc = code ? bm_cli_fail(&err) : 0;
  fflush(stdout);
  if (!rc) fprintf(stderr, "beadmill: wrote %s/model.json, correlation.csv%s\n", out,
                   bm_plot_available() ? " and correlation_*.png" : "");
  bm_correlate_result_free(&res);
  for (int b = 0; b < n_blocks; ++b) free(blocks[b]);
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
  bm_predict_options po = bm_predict_options_default();
  if (o.relation && (rc = parse_relation("predict", o.relation, 0, &po.relation))) return rc;
  if (o.time_unit && bm_time_unit_s(o.time_unit) == 0)
    return usage_error("predict", "--time-unit: s, min or h");
  double *times = NULL;
  int nt = parse_times(o.times, &times);
  if (nt < 0) return 2;
  const char *out = o.out ? o.out : "kinetics/predict";
  po.model_path = o.positional[0];
  po.run_dir = o.positional[1];
  po.times = times;
  po.n_times = nt;
  po.time_unit = o.time_unit;
  po.data_path = o.data;
  po.force = o.force;
  bm_error err;
  bm_predict_result res;
  bm_error_code code = bm_kinetics_predict(&po, out, &res, &err);
  print_notes(&res.notes);
  if (res.csv_written) {
    const bm_kp_run *r = &res.run;
    int n = res.n_times;
    printf("%s: %g rpm, %g mm, E_w %.5g +- %.2g J/(kg s)\n", r->dir, r->speed_rpm,
           r->bead_diameter_m * 1e3, r->e_w, r->e_w_stderr);
    for (int q = 0; q < res.n_quantiles; ++q) {
      int last = q * n + n - 1;
      printf("%s: K_p %.4f (%.4f to %.4f) s^-0.25 (%s); %s at %g %s: %.4g um (%.4g to %.4g)\n",
             res.quantile_name[q], res.k[q], res.k_lo[q], res.k_hi[q],
             bm_relation_name(res.relation[q]), res.quantile_name[q], res.times[n - 1],
             res.time_unit, res.d_um[last], res.d_lo_um[last], res.d_hi_um[last]);
    }
    for (int q = 0; q < res.n_quantiles; ++q)
      if (res.has_rms[q])
        printf("%s: measured '%s' (%s) vs predicted: RMS difference %.3g um over %d points\n",
               res.quantile_name[q], res.measured_condition, o.data, res.rms_um[q],
               res.measured_points);
  }
  rc = code ? bm_cli_fail(&err) : 0;
  fflush(stdout);
  if (!rc) fprintf(stderr, "beadmill: wrote %s/prediction.csv, prediction.json%s\n", out, bm_plot_available() ? " and prediction.png" : "");
  bm_predict_result_free(&res);
  free(times);
  return rc;
}
