/* The predict job (bm_kinetics_predict): model.json and a run folder -> the
 * sizes over grinding time, prediction.csv (with prediction.json: what it
 * rests on) and the seed's Fig. 10. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/kinetics.h"
#include "beadmill/plot.h"
#include "core/error.h"
#include "core/json.h"
#include "core/wholefile.h"
#include "kinetics/kinetics_jobs.h"

bm_predict_options bm_predict_options_default(void) {
  return (bm_predict_options){.model_path = NULL, .run_dir = NULL, .times = NULL, .n_times = 0,
                              .time_unit = NULL, .data_path = NULL, .relation = -1, .force = 0};
}

void bm_predict_result_free(bm_predict_result *res) {
  if (!res) return;
  free(res->times);
  free(res->d_um);
  free(res->d_lo_um);
  free(res->d_hi_um);
  res->times = res->d_um = res->d_lo_um = res->d_hi_um = NULL;
  bm_kin_notes_free(&res->notes);
}

static bm_error_code check_times(const bm_predict_options *o, bm_error *err) {
  int ok = o->n_times >= 1 && o->times;
  for (int i = 0; ok && i < o->n_times; ++i)
    ok = o->times[i] >= 0 && isfinite(o->times[i]) && (i == 0 || o->times[i] > o->times[i - 1]);
  return ok ? BM_OK
            : bm_error_set(err, BM_ERR_ARGUMENT, "predict: times: expected one or more rising "
                           "finite times >= 0");
}

static bm_error_code write_prediction_csv(const char *path, const bm_kp_model *m,
                                          const bm_predict_result *res, bm_error *err) {
  int Q = res->n_quantiles, nt = res->n_times;
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (!f) return BM_ERR_IO;
  fprintf(f, "time_%s", res->time_unit); /* one header row, then data: the rest is in prediction.json */
  for (int q = 0; q < Q; ++q)
    fprintf(f, ",%s_um,%s_lo_um,%s_hi_um", m->quantile_name[q], m->quantile_name[q],
            m->quantile_name[q]);
  fputc('\n', f);
  for (int i = 0; i < nt; ++i) {
    fprintf(f, "%.10g", res->times[i]);
    for (int q = 0; q < Q; ++q)
      fprintf(f, ",%.10g,%.10g,%.10g", res->d_um[q * nt + i], res->d_lo_um[q * nt + i],
              res->d_hi_um[q * nt + i]);
    fputc('\n', f);
  }
  return bm_whole_close(&w, ferror(f), err);
}

/* prediction.json: what prediction.csv rests on (the run, the model, each
 * quantile's K_p and sizes). */
static bm_error_code write_prediction_json(const char *path, const bm_predict_options *o,
                                           const bm_kp_model *m, const bm_predict_result *res,
                                           bm_error *err) {
  const bm_kp_run *r = &res->run;
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (!f) return BM_ERR_IO;
  fputs("{\n  \"format\": \"beadmill prediction 1\",\n  \"run\": ", f);
  bm_json_string(f, r->dir);
  fputs(",\n  \"speed_rpm\": ", f);
  bm_json_number(f, r->speed_rpm, 17);
  fputs(",\n  \"bead_diameter_mm\": ", f);
  bm_json_number(f, r->bead_diameter_m * 1e3, 17);
  fprintf(f, ",\n  \"energy\": \"%s\",\n  \"E_w_J_per_kg_s\": ",
          m->energy == BM_ENERGY_NORMAL ? "E_w_normal_J_per_kg_s" : "E_w_J_per_kg_s");
  bm_json_number(f, r->e_w, 17);
  fputs(",\n  \"E_w_stderr_J_per_kg_s\": ", f);
  bm_json_number(f, r->e_w_stderr, 17);
  fputs(",\n  \"model\": ", f);
  bm_json_string(f, o->model_path);
  fprintf(f, ",\n  \"time_unit\": \"%s\",\n  \"sizes\": \"D = D_l + (D_0 - D_l) exp(-K_p t^0.25), t in s; "
          "lo/hi: K_p +- one standard error\",\n  \"by_quantile\": {", res->time_unit);
  for (int q = 0; q < res->n_quantiles; ++q) {
    fprintf(f, "%s\n    \"%s\": {\"relation\": \"%s\", \"K_p_per_s025\": ", q ? "," : "",
            m->quantile_name[q], bm_relation_name(res->relation[q]));
    bm_json_number(f, res->k[q], 17);
    fputs(", \"K_p_lo_per_s025\": ", f);
    bm_json_number(f, res->k_lo[q], 17);
    fputs(", \"K_p_hi_per_s025\": ", f);
    bm_json_number(f, res->k_hi[q], 17);
    fputs(", \"D0_um\": ", f);
    bm_json_number(f, m->d0_um[q], 17);
    fputs(", \"Dl_um\": ", f);
    bm_json_number(f, m->dl_um[q], 17);
    fputs("}", f);
  }
  fputs("\n  }\n}\n", f);
  return bm_whole_close(&w, ferror(f), err);
}

/* The picture: each quantile's line, its band dashed, the measured points of
 * condition dc of d (dc < 0: none); res->rms_um on the way. */
static bm_error_code plot_prediction(const char *path, const bm_kp_model *m, const bm_size_data *d,
                                     int dc, double scale, bm_predict_result *res,
                                     bm_error *err) {
  int Q = res->n_quantiles, nt = res->n_times;
  bm_series s[4 * BM_KIN_MAX_QUANTILES];
  char names[BM_KIN_MAX_QUANTILES][32];
  double *mx = NULL;
  int ns = 0, nm = dc >= 0 ? d->conditions[dc].n : 0;
  if (nm && !(mx = malloc(sizeof(double) * (size_t)nm * (size_t)(1 + Q))))
    return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  for (int q = 0; q < Q; ++q) {
    snprintf(names[q], sizeof names[q], "%s", m->quantile_name[q]);
    s[ns++] = (bm_series){.name = names[q], .n = nt, .x = res->times, .y = res->d_um + q * nt,
                          .color = q + 1};
    s[ns++] = (bm_series){.name = "", .n = nt, .x = res->times, .y = res->d_lo_um + q * nt,
                          .style = BM_PLOT_DASHED, .color = q + 1};
    s[ns++] = (bm_series){.name = "", .n = nt, .x = res->times, .y = res->d_hi_um + q * nt,
                          .style = BM_PLOT_DASHED, .color = q + 1};
  }
  if (mx) {
    const bm_size_condition *c = &d->conditions[dc];
    res->measured_points = nm;
    snprintf(res->measured_condition, sizeof res->measured_condition, "%s", c->name);
    for (int i = 0; i < nm; ++i) mx[i] = c->points[i].t_s / scale;
    for (int q = 0; q < Q; ++q) {
      int dq = -1;
      for (int e = 0; e < d->n_quantiles; ++e)
        if (d->quantile_pct[e] == m->quantile_pct[q]) dq = e;
      if (dq < 0) continue;
      double *my = mx + nm * (1 + q), ss = 0;
      for (int i = 0; i < nm; ++i) {
        my[i] = c->points[i].d_um[dq];
        double pr = bm_kp_size(m->d0_um[q], m->dl_um[q], res->k[q], c->points[i].t_s);
        ss += (pr - my[i]) * (pr - my[i]);
      }
      res->has_rms[q] = 1;
      res->rms_um[q] = sqrt(ss / nm);
      s[ns++] = (bm_series){.name = "", .n = nm, .x = mx, .y = my, .style = BM_PLOT_MARKERS,
                            .color = q + 1};
    }
  }
  char title[160], xl[64];
  snprintf(title, sizeof title, "predicted sizes, %g rpm, %g mm beads (dashed: K_p +- 1 s.e.%s)",
           res->run.speed_rpm, res->run.bead_diameter_m * 1e3, mx ? "; o measured" : "");
  snprintf(xl, sizeof xl, "grinding time t, %s", res->time_unit);
  bm_plot_def def = {.title = title, .x_label = xl, .y_label = "particle size, um"};
  bm_error_code rc = bm_plot_lines(path, &def, s, ns, err);
  free(mx);
  return rc;
}

/* K_p and its band per quantile at the run's E_w. */
static bm_error_code rates(const bm_predict_options *o, const bm_kp_model *m,
                           bm_predict_result *res, bm_error *err) {
  const bm_kp_run *r = &res->run;
  for (int q = 0; q < m->n_quantiles; ++q) {
    bm_relation_kind kind = o->relation >= 0 ? (bm_relation_kind)o->relation : m->chosen[q];
    const bm_relation *rel = kind == BM_RELATION_POWER ? &m->power[q] : &m->linear[q];
    res->relation[q] = kind;
    res->k[q] = bm_relation_eval(rel, r->e_w);
    bm_relation_band(rel, r->e_w, r->e_w_stderr, &res->k_lo[q], &res->k_hi[q]);
    if (!(res->k[q] > 0 && isfinite(res->k[q]) && isfinite(res->k_lo[q]) &&
          isfinite(res->k_hi[q])))
      return bm_error_set(err, BM_ERR_DATA, "%s: %s, %s relation: K_p = %g at E_w %g; Eq. 8 needs "
                          "a finite K_p > 0 (try the other relation with --relation)",
                          o->model_path, m->quantile_name[q], bm_relation_name(kind), res->k[q],
                          r->e_w);
    if (res->k_lo[q] < 0) res->k_lo[q] = 0; /* the band's end: a grinding rate is not negative */
  }
  return BM_OK;
}

/* The sizes at every time with K_p and with both ends of its band. */
static bm_error_code sizes(const bm_kp_model *m, double scale, bm_predict_result *res,
                           bm_error *err) {
  int Q = res->n_quantiles, nt = res->n_times;
  size_t n = (size_t)nt * (size_t)(Q > 0 ? Q : 1);
  res->d_um = malloc(sizeof(double) * n);
  res->d_lo_um = malloc(sizeof(double) * n);
  res->d_hi_um = malloc(sizeof(double) * n);
  if (!res->d_um || !res->d_lo_um || !res->d_hi_um)
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  for (int q = 0; q < Q; ++q) {
    double *D = res->d_um + q * nt, *Dlo = res->d_lo_um + q * nt, *Dhi = res->d_hi_um + q * nt;
    for (int i = 0; i < nt; ++i) {
      double ts = res->times[i] * scale;
      D[i] = bm_kp_size(m->d0_um[q], m->dl_um[q], res->k[q], ts);
      Dlo[i] = bm_kp_size(m->d0_um[q], m->dl_um[q], res->k_hi[q], ts);
      Dhi[i] = bm_kp_size(m->d0_um[q], m->dl_um[q], res->k_lo[q], ts);
    }
  }
  return BM_OK;
}

bm_error_code bm_kinetics_predict(const bm_predict_options *o, const char *out_dir,
                                  bm_predict_result *res, bm_error *err) {
  memset(res, 0, sizeof *res);
  bm_kp_model m;
  bm_error_code rc = bm_kp_model_read(o->model_path, &m, err);
  if (rc) return rc;
  res->n_quantiles = m.n_quantiles;
  memcpy(res->quantile_name, m.quantile_name, sizeof res->quantile_name);
  snprintf(res->time_unit, sizeof res->time_unit, "%s", o->time_unit ? o->time_unit : m.time_unit);
  double scale = bm_time_unit_s(res->time_unit);
  if (scale == 0 || (o->time_unit && strcmp(res->time_unit, o->time_unit)))
    rc = bm_error_set(err, BM_ERR_ARGUMENT, "predict: time unit '%s': expected s, min or h",
                      o->time_unit ? o->time_unit : res->time_unit);
  if (!rc) rc = check_times(o, err);
  if (!rc && !(res->times = malloc(sizeof(double) * (size_t)o->n_times)))
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  if (!rc) {
    memcpy(res->times, o->times, sizeof(double) * (size_t)o->n_times);
    res->n_times = o->n_times;
  }
  bm_size_data d;
  memset(&d, 0, sizeof d);
  int dc = -1, have_data = 0;
  if (!rc) rc = bm_kp_run_read(o->run_dir, m.energy, &res->run, err);
  if (!rc) rc = bm_kin_run_check(&res->notes, &res->run, err);
  if (!rc && o->data_path) {
    rc = bm_size_data_read(o->data_path, &d, err);
    have_data = !rc;
    for (int c = 0; !rc && c < d.n_conditions; ++c) {
      bm_kp_condition kc = {.speed_rpm = d.conditions[c].speed_rpm,
                            .bead_diameter_m = d.conditions[c].bead_diameter_m};
      if (bm_kp_matches(&kc, &res->run)) dc = c;
    }
    if (!rc && dc < 0)
      rc = bm_kin_notes_add(&res->notes, BM_KIN_WARNING, err,
                            "%s has no condition at %g rpm and %g mm; no measured points to "
                            "compare", o->data_path, res->run.speed_rpm,
                            res->run.bead_diameter_m * 1e3);
  }
  double lo_e = INFINITY, hi_e = 0;
  for (int i = 0; i < m.n_points; ++i) {
    lo_e = fmin(lo_e, m.points[i].e_w);
    hi_e = fmax(hi_e, m.points[i].e_w);
  }
  if (!rc && (res->run.e_w < lo_e || res->run.e_w > hi_e))
    rc = bm_kin_notes_add(&res->notes, BM_KIN_WARNING, err,
                          "E_w %.4g of %s is outside the correlated range %.4g to %.4g: the "
                          "prediction extrapolates", res->run.e_w, res->run.dir, lo_e, hi_e);
  if (!rc) rc = rates(o, &m, res, err);
  if (!rc) rc = sizes(&m, scale, res, err);
  if (!rc) rc = bm_whole_dir_prepare(out_dir, o->force, err);
  char path[4300];
  if (!rc) {
    bm_kin_path(path, sizeof path, out_dir, "prediction.csv");
    rc = write_prediction_csv(path, &m, res, err);
  }
  if (!rc) {
    bm_kin_path(path, sizeof path, out_dir, "prediction.json");
    rc = write_prediction_json(path, o, &m, res, err);
  }
  if (!rc) {
    res->csv_written = 1;
    bm_kin_path(path, sizeof path, out_dir, "prediction.png");
    rc = plot_prediction(path, &m, &d, dc, scale, res, err);
  }
  if (have_data) bm_size_data_free(&d);
  bm_kp_model_free(&m);
  return rc;
}
