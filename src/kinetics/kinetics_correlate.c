/* The correlate job (bm_kinetics_correlate): fits.json and run folders ->
 * K_p(E_w), model.json, correlation.csv and the seed's Fig. 9. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/kinetics.h"
#include "beadmill/plot.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/wholefile.h"
#include "kinetics/kinetics_jobs.h"

bm_correlate_options bm_correlate_options_default(void) {
  return (bm_correlate_options){.fits_path = NULL, .run_dirs = NULL, .n_runs = 0,
                                .energy = BM_ENERGY_TOTAL, .relation = -1, .force = 0};
}

void bm_correlate_result_free(bm_correlate_result *res) {
  if (!res) return;
  bm_kp_model_free(&res->model);
  bm_kin_notes_free(&res->notes);
}

static bm_error_code write_correlation_csv(const char *path, const bm_kp_model *m,
                                           bm_error *err) {
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (!f) return BM_ERR_IO;
  /* one header row, then data: the columns say which E_w; each condition's
   * K_p and the fitted relations' K_p at its E_w */
  fputs(m->energy == BM_ENERGY_NORMAL
            ? "condition,run,speed_rpm,bead_diameter_mm,E_w_normal_J_per_kg_s,E_w_normal_stderr_J_per_kg_s"
            : "condition,run,speed_rpm,bead_diameter_mm,E_w_J_per_kg_s,E_w_stderr_J_per_kg_s",
        f);
  for (int q = 0; q < m->n_quantiles; ++q) {
    const char *n = m->quantile_name[q];
    fprintf(f, ",K_p_%s_per_s025,K_p_%s_stderr_per_s025,K_p_%s_linear_per_s025,K_p_%s_power_per_s025", n, n,
            n, n);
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
  return bm_whole_close(&w, ferror(f), err);
}

/* K_p vs E_w with both relations (Fig. 9). */
static bm_error_code plot_correlation(const char *path, const bm_kp_model *m, int q,
                                      bm_error *err) {
  enum { CURVE = BM_KIN_CURVE_POINTS };
  int n = m->n_points;
  double *buf = malloc(sizeof(double) * (3 * (size_t)n + 4 * CURVE));
  if (!buf) return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  double *x = buf, *y = x + n, *e = y + n, *cx = e + n, *cl = cx + CURVE, *cp = cl + CURVE;
  double lo = INFINITY, hi = 0;
  for (int i = 0; i < n; ++i) {
    x[i] = m->points[i].e_w;
    y[i] = m->points[i].k[q];
    e[i] = m->points[i].k_stderr[q];
    lo = fmin(lo, x[i]);
    hi = fmax(hi, x[i]);
  }
  for (int k = 0; k < CURVE; ++k) {
    cx[k] = 0.9 * lo + (1.1 * hi - 0.9 * lo) * k / (CURVE - 1);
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
      {.name = nl, .n = CURVE, .x = cx, .y = cl, .color = 2},
      {.name = np, .n = CURVE, .x = cx, .y = cp, .style = BM_PLOT_DASHED, .color = 3}};
  bm_plot_def def = {.title = title,
                     .x_label = m->energy == BM_ENERGY_NORMAL ? "E_w (normal), J/(kg s)"
                                                              : "E_w, J/(kg s)",
                     .y_label = yl};
  bm_error_code rc = bm_plot_lines(path, &def, s, 3, err);
  free(buf);
  return rc;
}

/* The notes after a fit: runs that match no condition, conditions without a run. */
static bm_error_code match_notes(const bm_correlate_options *o, const bm_kp_table *t,
                                 const bm_kp_run *runs, const int *unmatched,
                                 bm_kin_notes *notes, bm_error *err) {
  for (int r = 0; r < o->n_runs; ++r) {
    int any = 0;
    for (int c = 0; c < t->n_conditions; ++c) any |= bm_kp_matches(&t->conditions[c], &runs[r]);
    if (!any && bm_kin_notes_add(notes, BM_KIN_WARNING, err,
                                 "%s (%g rpm, %g mm) matches no condition of %s", runs[r].dir,
                                 runs[r].speed_rpm, runs[r].bead_diameter_m * 1e3, o->fits_path))
      return BM_ERR_MEMORY;
  }
  int n_un = 0;
  size_t len = 64;
  for (int c = 0; c < t->n_conditions; ++c)
    if (unmatched[c]) {
      ++n_un;
      len += strlen(t->conditions[c].name) + 1;
    }
  if (!n_un) return BM_OK;
  char *names = malloc(len);
  if (!names) return bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  size_t at = (size_t)snprintf(names, len, "%d condition%s without a run, left out:", n_un,
                               n_un == 1 ? "" : "s");
  for (int c = 0; c < t->n_conditions; ++c)
    if (unmatched[c]) at += (size_t)snprintf(names + at, len - at, " %s", t->conditions[c].name);
  bm_error_code rc = bm_kin_notes_add(notes, BM_KIN_NOTE, err, "%s", names);
  free(names);
  return rc;
}

bm_error_code bm_kinetics_correlate(const bm_correlate_options *o, const char *out_dir,
                                    bm_correlate_result *res, bm_error *err) {
  memset(res, 0, sizeof *res);
  bm_kp_table t;
  bm_error_code rc = bm_kp_table_read(o->fits_path, &t, err);
  if (rc) return rc;
  int nr = o->n_runs;
  bm_kp_run *runs = calloc((size_t)(nr > 0 ? nr : 1), sizeof *runs);
  int *unmatched = calloc((size_t)t.n_conditions, sizeof(int));
  if (!runs || !unmatched) rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  for (int r = 0; r < nr && !rc; ++r) {
    rc = bm_kp_run_read(o->run_dirs[r], o->energy, &runs[r], err);
    if (!rc) rc = bm_kin_run_check(&res->notes, &runs[r], err);
  }
  if (!rc) rc = bm_kp_model_fit(&t, nr, runs, o->relation, &res->model, unmatched, err);
  if (!rc) {
    snprintf(res->model.fits_path, sizeof res->model.fits_path, "%s", o->fits_path);
    rc = match_notes(o, &t, runs, unmatched, &res->notes, err);
  }
  if (!rc) rc = bm_whole_dir_prepare(out_dir, o->force, err);
  char path[4300];
  if (!rc) {
    bm_kin_path(path, sizeof path, out_dir, "model.json");
    rc = bm_kp_model_write_json(path, &res->model, err);
  }
  if (!rc) {
    bm_kin_path(path, sizeof path, out_dir, "correlation.csv");
    rc = write_correlation_csv(path, &res->model, err);
  }
  if (!rc) res->files_written = 1;
  for (int q = 0; q < res->model.n_quantiles && !rc; ++q) {
    char name[64];
    snprintf(name, sizeof name, "correlation_%s.png", res->model.quantile_name[q]);
    bm_kin_path(path, sizeof path, out_dir, name);
    rc = plot_correlation(path, &res->model, q, err);
    if (!rc && bm_plot_available()) ++res->n_pictures;
  }
  free(runs);
  free(unmatched);
  bm_kp_table_free(&t);
  return rc;
}
